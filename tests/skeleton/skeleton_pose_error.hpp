// Pose-space error of the skeleton layer alone (ALGORITHMS.md 6): the full mesh skinned by
// the full skeleton vs by a reduced skeleton through the unchanged weights. The layer keeps
// vertices 1:1, so the error is the per-vertex distance, RMS and max over every key of a
// clip, relative to the diagonal of the bind shape's bounding box.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "mlod/core/pose.hpp"
#include "mlod/skeleton/skeleton_lod.hpp"
#include "mlod/skeleton/skeleton_pose.hpp"

namespace mlod::test {

struct PoseError {
    double rms = 0.0;  // relative to the bind-shape diagonal
    double max = 0.0;
};

inline double bindDiagonal(const SkinnedMesh& mesh) {
    Vec3 lo(INFINITY), hi(-INFINITY);
    for (const Vec3& p : mesh.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return mesh.positions.empty() ? 0.0 : static_cast<double>(glm::length(hi - lo));
}

// The error over every key of `clip`, the reduced skeleton of each key from reducedAt(time).
template <class ReducedAt>
PoseError poseErrorOverKeys(const Asset& a, const SkeletalGraph& g, const Clip& clip, ReducedAt&& reducedAt) {
    const uint32_t nj = a.skeleton.jointCount(), nv = a.mesh.vertexCount();
    std::vector<Transform> locals(nj), reduced_locals(a.skeleton.bind_local.begin(), a.skeleton.bind_local.end());
    std::vector<Mat4> model(nj), palette(nj), reduced_model(nj), reduced_palette(nj);
    std::vector<Vec3> full(nv), lod(nv);
    double sum = 0.0, worst = 0.0;
    for (uint32_t k = 0; k < clip.key_count; ++k) {
        const float time = clip.keyTime(k);
        const ReducedSkeleton& r = reducedAt(time);
        sampleClip(clip, nj, time, false, locals.data());
        localToModel(a.skeleton, locals.data(), model.data());
        skinningPalette(a.skeleton, model.data(), palette.data());
        skinMesh(a.mesh, palette.data(), full.data(), nullptr);
        sampleKeptJoints(clip, r, time, false, reduced_locals.data());
        reducedLocalToModel(g, r, reduced_locals.data(), reduced_model.data());
        reducedSkinningPalette(a.skeleton, r, reduced_model.data(), reduced_palette.data());
        skinMesh(a.mesh, reduced_palette.data(), lod.data(), nullptr);
        for (uint32_t v = 0; v < nv; ++v) {
            const double d = glm::length(glm::dvec3(full[v]) - glm::dvec3(lod[v]));
            sum += d * d;
            worst = std::max(worst, d);
        }
    }
    const double diag = bindDiagonal(a.mesh);
    const double samples = static_cast<double>(nv) * clip.key_count;
    PoseError e;
    if (diag > 0.0 && samples > 0.0) {
        e.rms = std::sqrt(sum / samples) / diag;
        e.max = worst / diag;
    }
    return e;
}

inline PoseError skeletonPoseError(const Asset& a, const SkeletalGraph& g, const ReducedSkeleton& r, const Clip& clip) {
    return poseErrorOverKeys(a, g, clip, [&r](float) -> const ReducedSkeleton& { return r; });
}

// skeletonPoseError for a level of `lod`, extracted at every key in that key's hold window
// (SkeletonHold::Curve; one window for the other holds).
inline PoseError skeletonLevelPoseError(const Asset& a, const SkeletonLod& lod, uint32_t clip, uint32_t level) {
    const Clip& c = a.clips[clip];
    ReducedSkeleton r;
    r.resize(a.skeleton.jointCount());
    return poseErrorOverKeys(a, lod.graph(), c, [&](float time) -> const ReducedSkeleton& {
        lod.extractLevel(static_cast<int32_t>(clip), level, r, holdWindow(c, time, false, lod.holdWindows()));
        return r;
    });
}

}  // namespace mlod::test
