// The edge step's near-tie rule (docs/mesh_lod.md, "Near-tie rule"). The pose-summed quadric
// orders collapses by an estimate of their error; where the best keys are nearly equal
// (kTieMargin, relative 1e-5: about 85 float ulps, a tolerance chosen by measurement, not the
// rounding itself; SimpleSkin's tied keys are about 27 ulps apart and 1e-3 made RiggedSimple
// and RiggedFigure worse) the estimate has no opinion, and the choice fell to rounding and to
// edge ids. That happens where the quadric is degenerate: a flat part bent in its own
// plane (every plane quadric is 0 and only the boundary planes cost: SimpleSkin's boundary
// keys are all 0.0317236-0.0317237) or mirror-symmetric candidates, whose true pose-space
// errors differ. There the tied candidates are ranked by what the fidelity table measures,
// the sampled surface distance of the collapse's patch before and after in every sampled
// pose (patch_surface_error.hpp), lowest first.
//
// It runs only on coarse levels, where one collapse is a large share of a level's error: at
// most kTieRuleTriangles triangles left (every step there removes at least 1/256 of the
// surface; a small mesh's table levels are a handful of collapses). Above, a tie's choice is
// one of hundreds of collapses per level, and the rule's cost would grow with the mesh.
// Bounded: at most kTieCandidates candidates per pop, each costing O(poses x patch^2), on at
// most the pops of the last kTieRuleTriangles triangles. The patch is held by the valence cap,
// and without one (max_valence = 0) by the level's at most kTieRuleTriangles triangles.
// Internal to the mesh module.
#pragma once
#include <cstdint>

namespace mlod {

constexpr float kTieMargin = 1e-5f;          // keys within this relative margin of the best are tied (measured choice)
constexpr uint32_t kTieCandidates = 8;       // at most this many tied candidates ranked per pop
constexpr uint32_t kTieRuleTriangles = 256;  // the rule runs while the level has at most this many

}  // namespace mlod
