#include "mlod/motion/motion_level_error.hpp"

#include <utility>

#include "mlod/core/level_error_sampling.hpp"
#include "mlod/core/pose.hpp"

namespace mlod {

Result measureMotionLevelErrors(const Asset& asset, uint32_t clip, const ClipMotionLod& lod, RotationBlend rotation,
                                const Logger& log, MotionLevelErrors& out) {
    const uint32_t joints = asset.skeleton.jointCount();
    const uint32_t vertices = asset.mesh.vertexCount();
    if (vertices == 0) return fail(log, Result::InvalidArgument, "motion level error: the asset has no mesh to skin");
    if (clip >= asset.clips.size())
        return fail(log, Result::InvalidArgument, "motion level error: clip %u out of range (%zu clips)", clip,
                    asset.clips.size());
    if (lod.levels.empty() || lod.levels[0].joint_count != joints || lod.tree.key_count != asset.clips[clip].key_count)
        return fail(log, Result::InvalidArgument, "motion level error: the motion LoD is not clip %u's", clip);
    MemoryResource* r = out.levels.get_allocator().resource();
    const Clip& source = asset.clips[clip];
    const uint32_t level_count = static_cast<uint32_t>(lod.levels.size());
    Array<Transform> locals(joints, r);
    Array<Mat4> model(joints, r), palette(joints, r);
    Array<Vec3> reference(vertices, r), previous(vertices, r), candidate(vertices, r);
    Array<LevelErrorSum> sums(level_count, r);
    VertexSpeed speed;
    MotionSampleOptions sample;
    sample.loop = false;
    sample.rotation = rotation;
    auto skinAt = [&](const MotionKeys& keys, float time, Vec3* positions) {
        const Result res = sampleMotion(keys, time, sample, nullptr, locals.data(), joints, log);
        if (!ok(res)) return res;
        localToModel(asset.skeleton, locals.data(), model.data());
        skinningPalette(asset.skeleton, model.data(), palette.data());
        skinMesh(asset.mesh, palette.data(), positions, nullptr);
        return Result::Ok;
    };
    const uint32_t samples = levelErrorSampleCount(source);
    float previous_time = 0.0f;
    for (uint32_t s = 0; s < samples; ++s) {
        const float t = levelErrorSampleTime(source, s);
        Result res = skinAt(lod.levels[0], t, reference.data());
        if (!ok(res)) return res;
        if (s > 0) speed.add(previous.data(), previous_time, reference.data(), t, vertices);
        for (uint32_t l = 1; l < level_count; ++l) {
            res = skinAt(lod.levels[l], t, candidate.data());
            if (!ok(res)) return res;
            sums[l].add(reference.data(), candidate.data(), vertices);
        }
        std::swap(previous, reference);
        previous_time = t;
    }
    out.levels.resize(level_count);
    for (uint32_t l = 0; l < level_count; ++l) out.levels[l] = sums[l].result();
    out.vertex_speed = static_cast<float>(speed.max_per_second);
    return Result::Ok;
}

}  // namespace mlod
