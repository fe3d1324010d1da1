// Build of a character type's baked palettes (baked_palettes.hpp) and their measured error,
// and the run-time lookup. The bake reads only the type (level 0 of the skeleton and motion
// layers, the mesh), so it is the same for a built type and a loaded one.
#include <algorithm>
#include <cmath>

#include "mlod/core/pose.hpp"
#include "mlod/offline/character_type.hpp"
#include "mlod/skeleton/skeleton_pose.hpp"
#include "motion/timeline.hpp"

namespace mlod {

void CharacterType::exactPalette(uint32_t clip, float time, bool loop, Transform* locals, Mat4* model,
                                 Mat4* out) const noexcept {
    const ReducedSkeleton& full = reducedSkeleton(clip, 0);
    MotionSampleOptions sample;
    sample.loop = loop;
    sample.rotation = RotationBlend::Slerp;  // what every level's error is measured against
    sampleMotionJoints(motionKeys(clip, 0), time, sample, nullptr, full.kept.data(), full.kept_count, locals);
    reducedLocalToModel(skeleton_.graph(), full, locals, model);
    reducedSkinningPalette(skeleton_data_, full, model, out);
}

uint32_t bakedKeyStride(float key_rate, uint32_t key_count) noexcept {
    const uint32_t most = key_count > 2 ? key_count - 1 : 1u;
    if (!(key_rate > kMaxBakeRate)) return 1u;
    const float k = std::ceil(key_rate / kMaxBakeRate);
    return k >= static_cast<float>(most) ? most : static_cast<uint32_t>(k);
}

uint32_t bakedSampleCount(uint32_t key_count, uint32_t key_stride) noexcept {
    if (key_count <= 1 || key_stride == 0) return 1u;
    return (key_count - 1 + key_stride - 1) / key_stride + 1;
}

void CharacterType::bakedPalette(uint32_t clip, float time, bool loop, Mat4* out) const noexcept {
    MLOD_ASSERT(baked(clip));
    const MotionKeys& keys = motionKeys(clip, 0);  // the timing the pose path samples with
    const float u = motion_detail::keyPosition(time, keys.first_key_time, keys.sample_rate, keys.duration, loop);
    const BakedSample at = locateBakedSample(baked_clips_[clip], u);
    lerpBakedRows(bakedRows(clip, at.sample), bakedRows(clip, at.next), at.t, jointCount(), out);
}

Result CharacterType::bakePalettes() {
    MemoryResource* r = baked_rows_.get_allocator().resource();
    const uint32_t clips = clipCount();
    const uint32_t joints = jointCount();
    baked_clips_.assign(clips, BakedClip{});
    baked_rows_.clear();
    if (options_.baked_bytes_limit == 0 || joints == 0) return Result::Ok;
    const size_t row_floats = size_t{joints} * kBakedFloatsPerJoint;
    // Which clips fit, in clip order, and their sample layout.
    uint64_t total_samples = 0;
    for (uint32_t c = 0; c < clips; ++c) {
        const MotionKeys& keys = motionKeys(c, 0);
        BakedClip& b = baked_clips_[c];
        b.key_count = std::max(1u, clips_[c].key_count);
        b.key_stride = bakedKeyStride(keys.sample_rate, b.key_count);
        const uint32_t samples = bakedSampleCount(b.key_count, b.key_stride);
        const uint64_t bytes = (total_samples + samples) * row_floats * sizeof(float);
        if (bytes > options_.baked_bytes_limit || total_samples + samples > UINT32_MAX) continue;
        b.first_sample = static_cast<uint32_t>(total_samples);
        b.sample_count = samples;
        total_samples += samples;
    }
    baked_rows_.resize(total_samples * row_floats);
    Array<Transform> locals(r);
    Array<Mat4> model(r), exact(r), lerped(r);
    locals.resize(joints);
    model.resize(joints);
    exact.resize(joints);
    lerped.resize(joints);
    for (uint32_t c = 0; c < clips; ++c) {
        BakedClip& b = baked_clips_[c];
        if (b.sample_count == 0) continue;
        const MotionKeys& keys = motionKeys(c, 0);
        for (uint32_t i = 0; i < b.sample_count; ++i) {
            const float key = static_cast<float>(bakedSampleKey(b, i));
            exactPalette(c, keys.first_key_time + key / keys.sample_rate, false, locals.data(),
                         model.data(), exact.data());
            float* rows = baked_rows_.data() + (size_t{b.first_sample} + i) * row_floats;
            for (uint32_t j = 0; j < joints; ++j) packBakedRows(exact[j], rows + size_t{j} * kBakedFloatsPerJoint);
        }
    }
    // The error: skinned vertices of the lerped palette against the exact pose at every midpoint
    // between two samples (the lerp's worst place), max and RMS over vertices and midpoints.
    const SkinnedMesh& mesh = mesh_.vertices;
    const uint32_t nv = mesh.vertexCount();
    Array<Vec3> at_exact(r), at_baked(r);
    at_exact.resize(nv);
    at_baked.resize(nv);
    for (uint32_t c = 0; c < clips; ++c) {
        BakedClip& b = baked_clips_[c];
        if (b.sample_count < 2 || nv == 0) continue;
        const MotionKeys& keys = motionKeys(c, 0);
        double max_d = 0.0, sum_sq = 0.0;
        for (uint32_t i = 0; i + 1 < b.sample_count; ++i) {
            const float u = 0.5f * static_cast<float>(bakedSampleKey(b, i) + bakedSampleKey(b, i + 1));
            const float time = keys.first_key_time + u / keys.sample_rate;
            exactPalette(c, time, false, locals.data(), model.data(), exact.data());
            bakedPalette(c, time, false, lerped.data());  // as the run time looks it up
            skinMesh(mesh, exact.data(), at_exact.data(), nullptr);
            skinMesh(mesh, lerped.data(), at_baked.data(), nullptr);
            for (uint32_t v = 0; v < nv; ++v) {
                const double d = static_cast<double>(glm::length(at_exact[v] - at_baked[v]));
                max_d = std::max(max_d, d);
                sum_sq += d * d;
            }
        }
        b.error.max_m = static_cast<float>(max_d);
        if (static_cast<double>(b.error.max_m) < max_d) b.error.max_m = std::nextafter(b.error.max_m, INFINITY);  // a bound
        b.error.rms_m = std::min(b.error.max_m, static_cast<float>(std::sqrt(sum_sq / (double(nv) * (b.sample_count - 1)))));
    }
    return Result::Ok;
}

}  // namespace mlod
