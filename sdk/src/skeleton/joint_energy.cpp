#include "mlod/skeleton/joint_energy.hpp"

#include <algorithm>
#include <cmath>

#include "mlod/core/euler.hpp"

namespace mlod {
namespace {

float l1(const Vec3& a, const Vec3& b) noexcept {
    return std::fabs(a.x - b.x) + std::fabs(a.y - b.y) + std::fabs(a.z - b.z);
}

}  // namespace

void computeDepthWeights(const SkeletonStats& stats, float* out) noexcept {
    const size_t n = stats.depth.size();
    const float h = static_cast<float>(stats.max_depth);
    for (size_t j = 0; j < n; ++j)
        out[j] = stats.max_depth == 0 ? 1.0f : (h - static_cast<float>(stats.depth[j])) / h;
}

Result buildClipEulerTable(const Skeleton& skeleton, const Clip& clip, const Logger& log, ClipEulerTable& out) {
    const uint32_t nj = skeleton.jointCount();
    if (clip.keys.size() != static_cast<size_t>(clip.key_count) * nj)
        return fail(log, Result::InvalidArgument, "clip '%s': %zu keys stored, expected %u keys x %u joints",
                    clip.name.c_str(), clip.keys.size(), clip.key_count, nj);
    SkeletonStats stats(out.depth_weight.get_allocator().resource());
    computeSkeletonStats(skeleton, stats);
    out.joint_count = nj;
    out.key_count = clip.key_count;
    out.depth_weight.resize(nj);
    computeDepthWeights(stats, out.depth_weight.data());
    out.scaled_angles.resize(clip.keys.size());
    // Unwrap in radians first, then scale: continuity is a property of the raw angles.
    for (uint32_t j = 0; j < nj; ++j) {
        const Vec3 range = skeleton.rotation_range.size() == nj ? skeleton.rotation_range[j] : Vec3(kPi);
        const Vec3 inv_range(1.0f / range.x, 1.0f / range.y, 1.0f / range.z);
        Vec3 previous(0.0f);
        for (uint32_t k = 0; k < clip.key_count; ++k) {
            const Quat& q = clip.key(k, j, nj).rotation;
            const Vec3 angles = k == 0 ? eulerXYZ(q) : eulerXYZNear(q, previous);
            previous = angles;
            out.scaled_angles[static_cast<size_t>(k) * nj + j] = angles * inv_range;
        }
    }
    return Result::Ok;
}

float jointStepEnergy(const ClipEulerTable& t, uint32_t joint, uint32_t key_a, uint32_t key_b) noexcept {
    return t.depth_weight[joint] * l1(t.key(key_b)[joint], t.key(key_a)[joint]);
}

float keyStepEnergy(const ClipEulerTable& t, uint32_t key_a, uint32_t key_b) noexcept {
    const Vec3* a = t.key(key_a);
    const Vec3* b = t.key(key_b);
    float sum = 0.0f;
    for (uint32_t j = 0; j < t.joint_count; ++j) sum += t.depth_weight[j] * l1(b[j], a[j]);
    return sum;
}

void clipJointEnergies(const ClipEulerTable& t, float* out) noexcept {
    for (uint32_t j = 0; j < t.joint_count; ++j) {
        double variation = 0.0;  // double: long mocap clips sum thousands of small steps
        for (uint32_t k = 1; k < t.key_count; ++k) variation += l1(t.key(k)[j], t.key(k - 1)[j]);
        out[j] = static_cast<float>(t.depth_weight[j] * variation);
    }
}

Result computeJointEnergies(const Asset& asset, const Logger& log, JointEnergies& out) {
    const uint32_t nj = asset.skeleton.jointCount();
    const uint32_t nc = static_cast<uint32_t>(asset.clips.size());
    out.joint_count = nj;
    out.clip_count = nc;
    out.per_clip.assign(static_cast<size_t>(nc) * nj, 0.0f);
    out.max_over_clips.assign(nj, 0.0f);
    if (nc == 0) {
        logf(log, LogLevel::Warning, "%s: the asset has no clips: every joint energy is zero",
             asset.source_path.empty() ? "(asset)" : asset.source_path.c_str());
        return Result::Ok;
    }
    ClipEulerTable table(out.per_clip.get_allocator().resource());
    for (uint32_t c = 0; c < nc; ++c) {
        const Result r = buildClipEulerTable(asset.skeleton, asset.clips[c], log, table);
        if (!ok(r)) {  // no half-made result
            out.joint_count = out.clip_count = 0;
            out.per_clip.clear();
            out.max_over_clips.clear();
            return r;
        }
        float* energies = out.per_clip.data() + static_cast<size_t>(c) * nj;
        clipJointEnergies(table, energies);
        for (uint32_t j = 0; j < nj; ++j) out.max_over_clips[j] = std::max(out.max_over_clips[j], energies[j]);
    }
    return Result::Ok;
}

}  // namespace mlod
