// Boundary terms of the pose quadrics (Garland & Heckbert 1997, section 6.2; meshoptimizer's
// border edge quadrics). The face planes only measure how far a vertex leaves the surface;
// a boundary vertex can slide off its boundary's line inside the surface at no cost. So for
// every boundary edge, in every sampled pose, the plane through the edge perpendicular to
// its triangle is added to both ends, weighted kBoundaryWeight x the edge's squared length
// (the face planes weigh by area: the same units). Internal to the mesh module.
#pragma once
#include "mesh/pose_quadrics.hpp"
#include "mlod/core/model.hpp"
#include "mlod/mesh/bind_graph_mesh.hpp"

namespace mlod {

// Weight of a boundary edge's plane against the face planes (meshoptimizer uses 10 for borders).
constexpr float kBoundaryWeight = 10.0f;

// Adds the boundary planes of every boundary edge of `bgm` (an edge in exactly one triangle)
// to `quadrics` (initialized over the same mesh: its kept skinned positions of the source
// vertices in every pose). O(boundary edges x poses) after one pass over the fans.
void addBoundaryQuadrics(const SkinnedMesh& mesh, const BindGraphMesh& bgm, PoseQuadrics& quadrics);

}  // namespace mlod
