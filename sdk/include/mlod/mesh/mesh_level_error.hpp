// Measured error of a progressive mesh level (mlod::LevelError): over the poses the build
// sampled (MeshLod::pose_palettes), the displacement between each welded source vertex
// skinned at full detail and the vertex that stands for it at the level (the one its
// collapses merged it into, with its Power-Skinned weights), in model-space units (metres
// for glTF). The distance from an original vertex to the level's surface is at most this.
#pragma once
#include <cstdint>

#include "mlod/core/level_error.hpp"
#include "mlod/mesh/mesh_lod.hpp"

namespace mlod {

// Max and RMS over welded source vertices and sampled poses; level clamped to recordCount().
// Level 0 measures 0. Costs O(vertices * poses); allocates scratch (build time only).
LevelError measureMeshLevelError(const MeshLod& lod, uint32_t level);

}  // namespace mlod
