// Level errors of the skeleton layer: skin sampled keys at full detail and at each level.
#include "mlod/skeleton/skeleton_error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include <glm/gtc/matrix_inverse.hpp>

#include "mlod/core/pose.hpp"
#include "mlod/skeleton/held_pose.hpp"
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

// The vertices that skin differently, in file order: a vertex whose position, joints and
// weights repeat an earlier one's bit for bit (a copy split off at a UV or normal seam, or an
// unwelded file's corner) skins to the same point in every pose, so it is measured once. Errors
// and the removal order then do not depend on how the file splits its vertices.
std::vector<uint32_t> distinctSkinnedVertices(const SkinnedMesh& m) {
    // Each vertex's key, bit for bit: 3 position words, then its joints and weights per slot.
    using Key = std::array<uint32_t, 3 + 2 * kMaxInfluences>;
    const uint32_t n = m.vertexCount();
    std::vector<Key> keys(n);
    for (uint32_t v = 0; v < n; ++v) {
        const size_t base = static_cast<size_t>(v) * kMaxInfluences;
        std::memcpy(&keys[v][0], &m.positions[v], sizeof(Vec3));
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            keys[v][3 + s] = m.joints[base + s];
            std::memcpy(&keys[v][3 + kMaxInfluences + s], &m.weights[base + s], sizeof(float));
        }
    }
    std::vector<uint32_t> order(n);
    for (uint32_t v = 0; v < n; ++v) order[v] = v;
    // Ties by index: the first copy leads its run.
    std::sort(order.begin(), order.end(), [&keys](uint32_t a, uint32_t b) {
        return keys[a] != keys[b] ? keys[a] < keys[b] : a < b;
    });
    std::vector<uint8_t> repeat(n, 0);
    for (uint32_t i = 1; i < n; ++i)
        if (keys[order[i]] == keys[order[i - 1]]) repeat[order[i]] = 1;
    std::vector<uint32_t> kept;
    kept.reserve(n);
    for (uint32_t v = 0; v < n; ++v)
        if (!repeat[v]) kept.push_back(v);
    return kept;
}

}  // namespace

void buildErrorPoints(const Asset& asset, ErrorPoints& out) {
    const uint32_t nj = asset.skeleton.jointCount();
    if (asset.hasMesh()) {
        const SkinnedMesh& m = asset.mesh;
        out.slots = std::max(1u, std::min(m.max_influences, kMaxInfluences));
        const std::vector<uint32_t> kept = distinctSkinnedVertices(m);
        out.positions.resize(kept.size());
        out.joints.resize(kept.size() * kMaxInfluences);
        out.weights.resize(kept.size() * kMaxInfluences);
        for (size_t i = 0; i < kept.size(); ++i) {
            const size_t from = static_cast<size_t>(kept[i]) * kMaxInfluences, to = i * kMaxInfluences;
            out.positions[i] = m.positions[kept[i]];
            std::copy_n(m.joints.begin() + from, kMaxInfluences, out.joints.begin() + to);
            std::copy_n(m.weights.begin() + from, kMaxInfluences, out.weights.begin() + to);
        }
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
                        const void* extract_context, MemoryResource* scratch, LevelError* out, uint32_t windows) {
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
            const uint32_t window = holdWindow(clip, time, false, windows);
            for (uint32_t level = 1; level < level_count; ++level) {  // level 0 is full detail: zero
                extract(extract_context, level, window, reduced);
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
