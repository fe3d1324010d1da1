// The aggressive stage of the edge step (docs/mesh_lod.md, "Step kinds"; in the spirit of
// gltfpack's -sa, but every record stays a manifold, crack-free half-edge or full-edge
// collapse in the same DAG). It starts where the safe stage stops (no allowed collapse is
// left above the floor) and relaxes only rules that keep the surface closed:
//  - a vertex's wedge that does not meet the kept end on the edge (a flat-shaded face, a
//    normal or uv chart that ends at the vertex) gets a new wedge at the kept end: its
//    position and weights, the moved wedge's normal and uv (the chart keeps its attributes,
//    the texture stretches); refused where the kept end's own wedges differ in weights;
//  - vertices on a material border move along it onto another vertex of that border (the
//    edge's two triangles have different materials, the vertex touches exactly two);
//  - seam vertices whose wedges differ in weights may move (a half-edge creates no vertex
//    of their weights, so no seam opens that the source does not open already);
//  - the normal limit and the valence cap widen (kAggressiveNormalDegrees, kAggressiveValence).
// Non-manifold vertices, the link condition and zero-area triangles stay as strict as in the
// safe stage. Internal to the mesh module.
#pragma once
#include <algorithm>
#include <cstdint>

namespace mlod {

// A triangle normal may turn this far (degrees) in the aggressive stage (or the option's
// limit, when wider): folds past 90 degrees stay refused.
constexpr float kAggressiveNormalDegrees = 90.0f;

// The valence cap of the aggressive stage: twice the option's (0 stays "no limit").
inline uint32_t aggressiveValence(uint32_t max_valence) { return max_valence ? 2 * max_valence : 0; }

inline float aggressiveNormalDegrees(float max_normal_change_degrees) {
    return std::max(max_normal_change_degrees, kAggressiveNormalDegrees);
}

}  // namespace mlod
