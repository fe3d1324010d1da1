// Level errors of the skeleton layer: skin sampled keys at full detail and at each level.
#include "mlod/skeleton/skeleton_error.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/gtc/matrix_inverse.hpp>

#include "mlod/core/pose.hpp"
#include "mlod/skeleton/skeleton_pose.hpp"

namespace mlod {
namespace {

// sum_s w_s * (palette[j_s] * p): linear blend skinning of one point, as skinMesh does it.
Vec3 skinPoint(const ErrorPoints& pts, uint32_t i, const Mat4* palette) noexcept {
    const size_t base = static_cast<size_t>(i) * kMaxInfluences;
    const Vec4 p(pts.positions[i], 1.0f);
    Vec4 sum(0.0f);
    for (uint32_t s = 0; s < pts.slots; ++s) {
        const float w = pts.weights[base + s];
        if (w != 0.0f) sum += w * (palette[pts.joints[base + s]] * p);
    }
    return Vec3(sum);
}

// True when a weighted influence of point i is a joint flagged in `changed`. A point whose
// joints all have the same palette entry at the level as at full detail skins to the same
// position by the same operations: its displacement is exactly 0, so it is not skinned again.
bool movesAtLevel(const ErrorPoints& pts, uint32_t i, const uint8_t* changed) noexcept {
    const size_t base = static_cast<size_t>(i) * kMaxInfluences;
    for (uint32_t s = 0; s < pts.slots; ++s)
        if (pts.weights[base + s] != 0.0f && changed[pts.joints[base + s]]) return true;
    return false;
}

}  // namespace

void buildErrorPoints(const Asset& asset, ErrorPoints& out) {
    const uint32_t nj = asset.skeleton.jointCount();
    if (asset.hasMesh()) {
        const SkinnedMesh& m = asset.mesh;
        out.slots = std::max(1u, std::min(m.max_influences, kMaxInfluences));
        out.positions.assign(m.positions.begin(), m.positions.end());
        out.joints.assign(m.joints.begin(), m.joints.end());
        out.weights.assign(m.weights.begin(), m.weights.end());
        return;
    }
    out.slots = 1;
    out.positions.resize(nj);
    out.joints.assign(static_cast<size_t>(nj) * kMaxInfluences, 0);
    out.weights.assign(static_cast<size_t>(nj) * kMaxInfluences, 0.0f);
    for (uint32_t j = 0; j < nj; ++j) {
        out.positions[j] = Vec3(glm::affineInverse(asset.skeleton.inverse_bind[j])[3]);
        out.joints[static_cast<size_t>(j) * kMaxInfluences] = static_cast<uint16_t>(j);
        out.weights[static_cast<size_t>(j) * kMaxInfluences] = 1.0f;
    }
}

uint32_t errorSampleKeys(const Clip& clip, uint32_t levels, uint32_t joints, uint64_t point_influences,
                         uint32_t clip_share, uint32_t* out_keys) noexcept {
    if (clip.key_count == 0) return 0;
    const uint64_t per_key =
        std::max<uint64_t>(1, uint64_t{std::max(levels, 1u)} * (joints + point_influences) * std::max(clip_share, 1u));
    const uint64_t affordable = std::max<uint64_t>(2, kErrorWorkBudget / per_key);
    const uint32_t m = static_cast<uint32_t>(
        std::min<uint64_t>({uint64_t{clip.key_count}, uint64_t{kMaxErrorKeysPerClip}, affordable}));
    if (m == 1) {
        out_keys[0] = 0;
        return 1;
    }
    for (uint32_t i = 0; i < m; ++i)  // first and last key always, the rest evenly between
        out_keys[i] = static_cast<uint32_t>((static_cast<uint64_t>(i) * (clip.key_count - 1) + (m - 1) / 2) / (m - 1));
    return m;
}

void measureLevelErrors(const Asset& asset, const SkeletalGraph& graph, const ErrorPoints& points,
                        uint32_t level_count, uint32_t clip_first, uint32_t clip_count, ExtractLevelFn extract,
                        const void* extract_context, MemoryResource* scratch, LevelError* out) {
    const Skeleton& sk = asset.skeleton;
    const uint32_t nj = sk.jointCount(), np = points.count();
    Array<Transform> locals(nj, scratch), reduced_locals(sk.bind_local.begin(), sk.bind_local.end(),
                                                                   scratch);
    Array<Mat4> model(nj, scratch), palette(nj, scratch), reduced_palette(nj, scratch);
    Array<Vec3> full(np, scratch);
    Array<uint8_t> changed(nj, scratch);
    Array<double> sum_sq(level_count, 0.0, scratch);
    Array<float> worst(level_count, 0.0f, scratch);
    ReducedSkeleton reduced(scratch);
    reduced.resize(nj);
    uint32_t keys[kMaxErrorKeysPerClip];
    uint64_t samples = 0;
    const uint64_t point_influences = static_cast<uint64_t>(np) * points.slots;
    for (uint32_t c = clip_first; c < clip_first + clip_count; ++c) {
        const Clip& clip = asset.clips[c];
        const uint32_t m = errorSampleKeys(clip, level_count, nj, point_influences, clip_count, keys);
        for (uint32_t i = 0; i < m; ++i) {
            const float time = clip.keyTime(keys[i]);
            sampleClip(clip, nj, time, false, locals.data());
            localToModel(sk, locals.data(), model.data());
            skinningPalette(sk, model.data(), palette.data());
            for (uint32_t p = 0; p < np; ++p) full[p] = skinPoint(points, p, palette.data());
            for (uint32_t level = 1; level < level_count; ++level) {  // level 0 is full detail: zero
                extract(extract_context, level, reduced);
                sampleKeptJoints(clip, reduced, time, false, reduced_locals.data());
                reducedLocalToModel(graph, reduced, reduced_locals.data(), model.data());
                reducedSkinningPalette(sk, reduced, model.data(), reduced_palette.data());
                for (uint32_t j = 0; j < nj; ++j)
                    changed[j] = std::memcmp(&reduced_palette[j], &palette[j], sizeof(Mat4)) != 0;
                double sq = 0.0;
                float w = worst[level];
                for (uint32_t p = 0; p < np; ++p) {
                    if (!movesAtLevel(points, p, changed.data())) continue;
                    const float d = glm::length(skinPoint(points, p, reduced_palette.data()) - full[p]);
                    sq += static_cast<double>(d) * d;
                    w = std::max(w, d);
                }
                sum_sq[level] += sq;
                worst[level] = w;
            }
        }
        samples += static_cast<uint64_t>(m) * np;
    }
    for (uint32_t level = 0; level < level_count; ++level) {
        out[level].max_m = worst[level];
        out[level].rms_m = samples ? static_cast<float>(std::sqrt(sum_sq[level] / static_cast<double>(samples))) : 0.0f;
    }
}

void makeNonDecreasing(LevelError* errors, uint32_t count) noexcept {
    for (uint32_t l = 1; l < count; ++l) {
        errors[l].max_m = std::max(errors[l].max_m, errors[l - 1].max_m);
        errors[l].rms_m = std::max(errors[l].rms_m, errors[l - 1].rms_m);
    }
}

}  // namespace mlod
