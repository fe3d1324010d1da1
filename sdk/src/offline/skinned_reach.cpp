// Bounding reach of a character (skinned_reach.hpp).
#include "mlod/offline/skinned_reach.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mlod/core/pose.hpp"

namespace mlod {
namespace {

float orOne(float reach) { return reach > 0.0f && std::isfinite(reach) ? reach : 1.0f; }

}  // namespace

float skinnedReach(const MeshLod& lod) {
    const uint32_t nv = lod.vertexCount();
    std::vector<Vec3> positions(nv);
    float reach = 0.0f;
    const uint32_t poses = lod.pose_palettes.empty() ? 1u : std::max(1u, lod.pose_count);
    for (uint32_t p = 0; p < poses; ++p) {
        if (lod.pose_palettes.empty())
            std::copy(lod.vertices.positions.begin(), lod.vertices.positions.begin() + nv, positions.begin());
        else
            skinMesh(lod.vertices, &lod.pose_palettes[static_cast<size_t>(p) * lod.pose_joint_count], positions.data(),
                     nullptr);
        for (const Vec3& q : positions) reach = std::max(reach, glm::length(q));
    }
    return orOne(reach);
}

float jointReach(const Asset& asset) {
    const uint32_t n = asset.skeleton.jointCount();
    std::vector<Mat4> model(n);
    float reach = 0.0f;
    const auto measure = [&](const Transform* locals) {
        localToModel(asset.skeleton, locals, model.data());
        for (const Mat4& m : model) reach = std::max(reach, glm::length(Vec3(m[3])));
    };
    if (n == 0) return 1.0f;
    measure(asset.skeleton.bind_local.data());
    for (const Clip& c : asset.clips)
        for (uint32_t k = 0; k < c.key_count; ++k) measure(&c.keys[static_cast<size_t>(k) * n]);
    return orOne(reach);
}

}  // namespace mlod
