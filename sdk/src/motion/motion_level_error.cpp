#include "mlod/motion/motion_level_error.hpp"

#include <utility>

#include "mlod/core/level_error_sampling.hpp"
#include "mlod/core/pose.hpp"

namespace mlod {

Result measureMotionKeyErrors(const Asset& asset, uint32_t clip, const MotionKeys* levels, uint32_t count,
                              RotationBlend rotation, const Logger& log, LevelError* out_errors,
                              float* out_vertex_speed, float* out_drift_prefix) {
    const uint32_t joints = asset.skeleton.jointCount();
    const bool mesh = asset.hasMesh();
    const uint32_t points = mesh ? asset.mesh.vertexCount() : joints;
    if (clip >= asset.clips.size())
        return fail(log, Result::InvalidArgument, "motion level error: clip %u out of range (%zu clips)", clip,
                    asset.clips.size());
    const Clip& source = asset.clips[clip];
    if (count == 0 || !levels || !out_errors)
        return fail(log, Result::InvalidArgument, "motion level error: no levels to measure");
    for (uint32_t l = 0; l < count; ++l)
        if (levels[l].joint_count != joints || levels[l].keyCount() == 0)
            return fail(log, Result::InvalidArgument, "motion level error: level %u is not clip %u's", l, clip);
    if (levels[0].keyCount() != source.key_count)
        return fail(log, Result::InvalidArgument, "motion level error: level 0 is not the full clip %u", clip);
    MemoryResource* r = asset.resource;
    Array<Transform> locals(joints, r);
    Array<Mat4> model(joints, r), palette(joints, r);
    Array<Vec3> reference(points, r), previous(points, r), candidate(points, r);
    Array<LevelErrorSum> sums(count, r);
    VertexSpeed speed;
    DriftProfileBuilder drift(source.key_count ? source.keyTime(0) : 0.0f,
                              source.key_count ? source.keyTime(source.key_count - 1) : 0.0f);
    MotionSampleOptions sample;
    sample.loop = false;
    sample.rotation = rotation;
    auto poseAt = [&](const MotionKeys& keys, float time, Vec3* positions) {
        const Result res = sampleMotion(keys, time, sample, nullptr, locals.data(), joints, log);
        if (!ok(res)) return res;
        localToModel(asset.skeleton, locals.data(), model.data());
        if (mesh) {
            skinningPalette(asset.skeleton, model.data(), palette.data());
            skinMesh(asset.mesh, palette.data(), positions, nullptr);
        } else {
            for (uint32_t j = 0; j < joints; ++j) positions[j] = Vec3(model[j][3]);
        }
        return Result::Ok;
    };
    const uint32_t samples = levelErrorSampleCount(source);
    float previous_time = 0.0f;
    for (uint32_t s = 0; s < samples; ++s) {
        const float t = levelErrorSampleTime(source, s);
        Result res = poseAt(levels[0], t, reference.data());
        if (!ok(res)) return res;
        if (s > 0) drift.addStep(previous_time, t, speed.add(previous.data(), previous_time, reference.data(), t, points));
        for (uint32_t l = 1; l < count; ++l) {
            res = poseAt(levels[l], t, candidate.data());
            if (!ok(res)) return res;
            sums[l].add(reference.data(), candidate.data(), points);
        }
        std::swap(previous, reference);
        previous_time = t;
    }
    for (uint32_t l = 0; l < count; ++l) out_errors[l] = sums[l].result();
    if (out_vertex_speed) *out_vertex_speed = static_cast<float>(speed.max_per_second);
    if (out_drift_prefix) drift.finish(out_drift_prefix);
    return Result::Ok;
}

Result measureMotionLevelErrors(const Asset& asset, uint32_t clip, const ClipMotionLod& lod, RotationBlend rotation,
                                const Logger& log, MotionLevelErrors& out) {
    if (clip < asset.clips.size() && lod.tree.key_count != asset.clips[clip].key_count)
        return fail(log, Result::InvalidArgument, "motion level error: the motion LoD is not clip %u's", clip);
    out.levels.assign(lod.levels.size(), LevelError{});
    return measureMotionKeyErrors(asset, clip, lod.levels.data(), static_cast<uint32_t>(lod.levels.size()), rotation,
                                  log, out.levels.data(), &out.vertex_speed, out.drift_prefix);
}

}  // namespace mlod
