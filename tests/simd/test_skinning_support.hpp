// Shared by the skinning tests: the bundled assets, a deterministic pose for each, and
// comparison helpers (tolerance relative to the posed bounding-box diagonal).
#pragma once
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

// Runs `kernels` on `stream` into packed arrays in original order.
inline Result runSkinning(const SkinningKernels& kernels, const SkinningStream& stream, const std::vector<Mat4>& palette,
                          SkinnedResult& out, SkinOutputOrder order = SkinOutputOrder::Original) {
    out.positions.assign(stream.vertexCount(), Vec3(NAN));
    out.normals.assign(stream.hasNormals() ? stream.vertexCount() : 0, Vec3(NAN));
    std::vector<float> scratch(paletteScratchFloats(stream));
    SkinningJob job;
    job.stream = &stream;
    job.palette = palette.data();
    job.palette_size = static_cast<uint32_t>(palette.size());
    job.palette_scratch = scratch.data();
    job.output.positions = &out.positions[0].x;
    job.output.normals = stream.hasNormals() ? &out.normals[0].x : nullptr;
    job.output.order = order;
    return skinWith(kernels, job, Logger{});
}

inline std::vector<Isa> availableIsas() {
    std::vector<Isa> isas;
    for (uint32_t i = 0; i < kIsaCount; ++i)
        if (isaAvailable(static_cast<Isa>(i))) isas.push_back(static_cast<Isa>(i));
    return isas;
}

inline SkinningKernels forcedKernels(Isa isa) { return selectKernels(static_cast<IsaPreference>(static_cast<uint32_t>(isa) + 1)); }

}  // namespace mlod::test
