// Shared by the skinning tests: the bundled assets, a deterministic pose for each, and
// comparison helpers (tolerance relative to the posed bounding-box diagonal).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mlod/core/pose.hpp"
#include "mlod/io/import.hpp"
#include "mlod/simd/skinning_kernels.hpp"
#include "support/test_support.hpp"

namespace mlod::test {

inline const std::vector<std::string>& skinningAssets() {
    static const std::vector<std::string> kAssets = {
        "cesium-man/CesiumMan.glb",          "rigged-figure/RiggedFigure.glb", "rigged-simple/RiggedSimple.glb",
        "fox/Fox.glb",                       "simple-skin/SimpleSkin.gltf",    "robot-expressive/RobotExpressive.glb",
        "quaternius-wizard/Wizard.glb",      "male-base-mesh/male_base_mesh.glb"};
    return kAssets;
}

inline bool loadSkinningAsset(const std::string& relative, Asset& out) {
    const std::string path = assetPath(relative);
    return ok(loadAsset(path.c_str(), ImportOptions{}, Logger{}, out));
}

// Palette of a clip frame between keys (first clip at 37% of its duration), or, for an
// asset without clips, a synthetic pose: every joint turned about its own axis.
inline std::vector<Mat4> posedPalette(const Asset& a) {
    const uint32_t n = a.skeleton.jointCount();
    std::vector<Transform> locals(a.skeleton.bind_local.begin(), a.skeleton.bind_local.end());
    if (!a.clips.empty() && a.clips[0].key_count > 0) {
        const Clip& clip = a.clips[0];
        sampleClip(clip, n, 0.37f * clip.duration, true, locals.data());
    } else {
        for (uint32_t j = 0; j < n; ++j) {
            const float golden = std::fmod(0.6180339f * static_cast<float>(j + 1), 1.0f);
            const Vec3 axis = glm::normalize(Vec3(1.0f, golden, 1.0f - golden));
            locals[j].rotation = glm::normalize(locals[j].rotation * glm::angleAxis(0.1f + 0.6f * golden, axis));
        }
    }
    std::vector<Mat4> model(n), palette(n);
    localToModel(a.skeleton, locals.data(), model.data());
    skinningPalette(a.skeleton, model.data(), palette.data());
    return palette;
}

inline float bboxDiagonal(const std::vector<Vec3>& p) {
    Vec3 lo(INFINITY), hi(-INFINITY);
    for (const Vec3& v : p) {
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
    }
    return glm::length(hi - lo);
}

inline float maxDistance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    float worst = a.size() == b.size() ? 0.0f : INFINITY;
    for (size_t i = 0; i < a.size() && i < b.size(); ++i) {
        const float d = glm::length(a[i] - b[i]);
        worst = d == d ? std::max(worst, d) : INFINITY;  // NaN counts as a failure
    }
    return worst;
}

struct SkinnedResult {
    std::vector<Vec3> positions, normals;
};

// Runs `kernels` on `stream` into packed arrays (`size` entries, default the stream's
// vertex count; NaN where nothing was written).
inline Result runSkinning(const SkinningKernels& kernels, const SkinningStream& stream, const std::vector<Mat4>& palette,
                          SkinnedResult& out, SkinOutputOrder order = SkinOutputOrder::Original,
                          bool unit_normals = false, uint32_t size = 0) {
    if (size == 0) size = stream.vertexCount();
    out.positions.assign(size, Vec3(NAN));
    out.normals.assign(stream.hasNormals() ? size : 0, Vec3(NAN));
    SkinningJob job;
    job.stream = &stream;
    job.palette = palette.data();
    job.palette_size = static_cast<uint32_t>(palette.size());
    job.output.positions = &out.positions[0].x;
    job.output.normals = stream.hasNormals() ? &out.normals[0].x : nullptr;
    job.output.order = order;
    job.output.unit_normals = unit_normals;
    return skinWith(kernels, job, Logger{});
}

// docs/skinning.md's bound between two implementations of the blend (any ISA, skinMesh):
// per coordinate r of vertex v, |a - b| <= 2 gamma(K + 4) S, where
// S = sum_s w_s sum_c |M_s[c][r]| |p~_c| with p~ = (p, 1) for positions, (n, 0) for
// blended normals, and gamma(n) = n u / (1 - n u), u = 2^-24. Returns the largest
// |a - b| / bound over the mesh (<= 1 when the bound holds); unit normals compare
// through their own bound, 4 gamma(K + 4) |S| / |n| + 6u per coordinate.
enum class BoundKind { Position, BlendedNormal, UnitNormal };
inline double boundRatio(const SkinnedMesh& mesh, uint32_t k, const std::vector<Mat4>& palette,
                         const std::vector<Vec3>& a, const std::vector<Vec3>& b, BoundKind kind) {
    const double u = std::ldexp(1.0, -24), n = static_cast<double>(k) + 4.0, gamma = n * u / (1.0 - n * u);
    double worst = 0.0;
    for (uint32_t v = 0; v < mesh.vertexCount() && v < a.size() && v < b.size(); ++v) {
        const Vec3 x = kind == BoundKind::Position ? mesh.positions[v] : mesh.normals[v];
        const double w4 = kind == BoundKind::Position ? 1.0 : 0.0;
        double s[3] = {0.0, 0.0, 0.0}, blended[3] = {0.0, 0.0, 0.0};
        for (uint32_t slot = 0; slot < kMaxInfluences; ++slot) {
            const size_t i = static_cast<size_t>(v) * kMaxInfluences + slot;
            const double w = mesh.weights[i];
            if (!(w > 0.0)) continue;
            const Mat4& m = palette[mesh.joints[i]];
            for (int r = 0; r < 3; ++r) {
                s[r] += w * (std::fabs(m[0][r] * x.x) + std::fabs(m[1][r] * x.y) + std::fabs(m[2][r] * x.z) +
                             std::fabs(m[3][r]) * w4);
                blended[r] += w * (m[0][r] * x.x + m[1][r] * x.y + m[2][r] * x.z);
            }
        }
        const double len = std::sqrt(blended[0] * blended[0] + blended[1] * blended[1] + blended[2] * blended[2]);
        const double slen = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
        for (int r = 0; r < 3; ++r) {
            const double d = std::fabs(static_cast<double>(a[v][r]) - static_cast<double>(b[v][r]));
            if (!(d == d)) return INFINITY;  // NaN: a missing or broken value
            double bound = 2.0 * gamma * s[r];
            if (kind == BoundKind::UnitNormal) {
                if (!(len > 1e-6)) continue;  // a degenerate normal keeps its bind value: compared elsewhere
                bound = 4.0 * gamma * slen / len + 6.0 * u;
            }
            const double ratio = bound > 0.0 ? d / bound : (d > 0.0 ? INFINITY : 0.0);
            worst = std::max(worst, ratio);
        }
    }
    return worst;
}

inline std::vector<Isa> availableIsas() {
    std::vector<Isa> isas;
    for (uint32_t i = 0; i < kIsaCount; ++i)
        if (isaAvailable(static_cast<Isa>(i))) isas.push_back(static_cast<Isa>(i));
    return isas;
}

inline SkinningKernels forcedKernels(Isa isa) { return selectKernels(static_cast<IsaPreference>(static_cast<uint32_t>(isa) + 1)); }

}  // namespace mlod::test
