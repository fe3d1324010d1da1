// Test-only LoD levels for the glTF writer, until the mesh layer's collapse records feed it:
// level l keeps every 2^l-th triangle of each material range (at least one per range), over
// the asset's own vertices. A legitimate input for a writer, not a simplifier.
#pragma once
#include <algorithm>
#include <cstdint>

#include "mlod/io/export.hpp"

namespace mlod::test {

inline void makeDroppedTriangleLevels(const Asset& asset, uint32_t level_count, LodExportData& out) {
    fillExportVertices(asset.mesh, out);
    out.levels.clear();
    const SkinnedMesh& mesh = asset.mesh;
    Array<MaterialRange> ranges(mesh.materials.begin(), mesh.materials.end());
    if (ranges.empty()) ranges.push_back(MaterialRange{0, mesh.triangleCount(), -1});
    for (uint32_t l = 0; l < level_count; ++l) {
        LodExportLevel level;
        const uint32_t stride = 1u << std::min<uint32_t>(l, 16);
        for (const MaterialRange& r : ranges) {
            MaterialRange kept{static_cast<uint32_t>(level.indices.size() / 3), 0, r.material};
            for (uint32_t t = 0; t < r.triangle_count; t += stride) {
                const uint32_t* tri = &mesh.indices[static_cast<size_t>(r.first_triangle + t) * 3];
                level.indices.insert(level.indices.end(), tri, tri + 3);
                ++kept.triangle_count;
            }
            if (kept.triangle_count > 0) level.materials.push_back(kept);
        }
        level.ratio = static_cast<float>(level.indices.size() / 3) / static_cast<float>(mesh.triangleCount());
        // Halve the switch threshold per level; the coarsest level is never culled.
        level.screen_coverage = l + 1 == level_count ? 0.0f : 0.5f / static_cast<float>(1u << std::min<uint32_t>(l, 16));
        out.levels.push_back(std::move(level));
    }
}

// Makes the skeleton a forest: appends a second root joint "prop" (1 m to the side, no
// vertex bound to it) that every clip moves up and down.
inline void addSecondRoot(Asset& asset) {
    Transform local;
    local.translation = Vec3(1.0f, 0.0f, 0.0f);
    Mat4 inverse_bind(1.0f);
    inverse_bind[3] = Vec4(-1.0f, 0.0f, 0.0f, 1.0f);
    const uint32_t old_count = asset.skeleton.jointCount();
    asset.skeleton.addJoint("prop", kNoParent, local, inverse_bind);
    for (Clip& clip : asset.clips) {
        Array<Transform> keys(asset.resource);
        for (uint32_t k = 0; k < clip.key_count; ++k) {
            for (uint32_t j = 0; j < old_count; ++j) keys.push_back(clip.key(k, j, old_count));
            Transform t = local;
            t.translation.y = 0.1f * static_cast<float>(k);
            keys.push_back(t);
        }
        clip.keys = std::move(keys);
    }
}

}  // namespace mlod::test
