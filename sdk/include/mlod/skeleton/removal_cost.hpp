// Measured removal order (issue 10, the default): joints ranked by the skinned displacement
// that holding them at their HeldPose causes, over sampled keys of the clip(s), weighted by
// the vertices they move, given the joints already removed.
//
// Greedy: with the set S already removed (each held), removing j moves every point skinned
// to j's subtree by the rigid delta E = M_parent * H_j * M_j^-1 of the S-reduced pose. The
// added error of j is sum over (point, influence i in the subtree) of
// w * (|E p_i - p_full|^2 - |p_i - p_full|^2), p_i the point through joint i alone in the
// reduced pose (by Jensen the summed terms bound the squared displacement of the blended
// point). It is a quadratic form in per-subtree weighted moments (of p and of its current
// displacement), so one step costs O(joints) per sampled key and the next joint removed is
// the one adding least. A joint's score is the running total (non-decreasing), which the
// DropOrder ranks by. The joint removed at a step holds the local fitted to its subtree's
// points by weighted least squares (Horn's closed form, translation and rotation; the held
// scale stays), starting from the clip mean; the fit is what the step's error is measured at.
// Cost: O(points * influences) once, then O(removable * joints * keys) for the greedy. When
// removable * joints * keys would exceed kGreedyBudget even at 2 keys, one step is taken
// (every joint costed against full detail alone): O(joints * keys).
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"
#include "mlod/skeleton/held_pose.hpp"
#include "mlod/skeleton/skeleton_error.hpp"

namespace mlod {

constexpr uint64_t kGreedyBudget = uint64_t{1} << 25;  // removable * joints * sampled keys

// out_moves[j]: 1 when some point has weight on j or a descendant (the joint moves a vertex).
void computeMovingJoints(const Asset& asset, const ErrorPoints& points, uint8_t* out_moves);

// out_score[j] for every joint with removable[j] != 0: non-decreasing in the greedy removal
// order (mean over sampled keys of the summed squared displacement, square metres); 0 for the
// others. Clips [clip_first, clip_first + clip_count); no clip: all 0. Allocates scratch.
// held_trs / held_local (jointCount() each): the held pose in, refit for every removed joint out.
void computeRemovalScores(const Asset& asset, const ErrorPoints& points, Transform* held_trs, Mat4* held_local,
                          const uint8_t* removable, uint32_t clip_first, uint32_t clip_count, float* out_score);

}  // namespace mlod
