// The error a character type's controller reads for each shared mesh level: what the level
// changes on screen, the symmetric surface distance between the level and full detail
// (fidelity module: area samples on both surfaces plus every vertex for the max), skinned
// at every pose the mesh build sampled (MeshLod::pose_palettes), max over the poses; RMS:
// over the samples of every pose. This is the metric the fidelity checks measure, and it
// composes with the skeleton and motion layers' vertex displacements by the triangle
// inequality (a displacement of at most e moves the surface by at most e).
// The mesh layer's own measure (measureMeshLevelError: each vertex to the vertex standing
// for it) stays with SharedMeshLevels: a per-vertex correspondence, far larger on meshes
// whose collapses slide vertices along flat regions.
// Cost: O(poses * (T log T + levels * (S + t_l) log T)) for T source triangles, S samples
// and t_l triangles of level l (sum of t_l at most 3.42 T with the geometric defaults).
#pragma once
#include <cstdint>

#include "mlod/core/level_error.hpp"
#include "mlod/core/log.hpp"
#include "mlod/mesh/mesh_lod.hpp"
#include "mlod/mesh/shared_mesh_levels.hpp"

namespace mlod {

constexpr uint32_t kMeshSurfaceSamples = 2048;  // per surface per pose

// One LevelError per shared level into `out` (level 0: zero). Allocates.
Result measureMeshSurfaceErrors(const MeshLod& lod, const SharedMeshLevels& shared, const Logger& log,
                                Array<LevelError>& out);

}  // namespace mlod
