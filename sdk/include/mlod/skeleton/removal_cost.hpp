// Measured removal order (issue 10, the default): joints ranked by the skinned displacement
// that holding them at their HeldPose causes, over sampled keys of the clip(s), weighted by
// the vertices they move, given the joints already removed.
//
// Greedy: with the set S already removed (each at its held local), removing j moves the
// share of every point skinned through j's subtree by the rigid delta
// E = M_parent * H_j * M_j^-1 of the S-reduced pose. Its added error is measured exactly on
// the skinned points (at most kGreedyPoints of them, an even stride): the sum over points of
// |p_after - p_full|^2 - |p_now - p_full|^2, over the sampled keys (over several clips each
// sampled key weighted by its clip's key count / its sampled keys, so every clip counts by its
// length: the estimate of the sum over every key). Each step removes the
// joint adding least (ties: lowest index); its score is the running total (non-decreasing),
// which the DropOrder ranks by.
// Cost: per step and sampled key, O(joints + point influences * depth). The greedy runs when
// removable * keys * that walk fits kGreedyBudget at 2 keys per clip (at most
// kGreedyKeysPerClip keys, fewer to stay within the budget); otherwise one step
// (every joint against full detail alone). Memory O(keys * (joints + points)).
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"
#include "mlod/skeleton/held_pose.hpp"
#include "mlod/skeleton/skeleton_error.hpp"

namespace mlod {

constexpr uint64_t kGreedyBudget = uint64_t{1} << 26;  // removable * sampled keys * (joints + point-influence walks)
constexpr uint32_t kGreedyPoints = 1024;  // points (an even stride of them) the greedy measures
constexpr uint32_t kGreedyKeysPerClip = 32;  // keys per clip the greedy ranks on (an even subset of the error keys)

// out_moves[j]: 1 when some point has weight on j or a descendant (the joint moves a vertex).
void computeMovingJoints(const Asset& asset, const ErrorPoints& points, MemoryResource* scratch, uint8_t* out_moves);

struct RemovalOptions {
    // SkeletonHold::Fitted: each step also fits every candidate's held local (rotation and
    // translation, the held scale kept) by weighted least squares against the skinned points it
    // moves, given the joints already removed (rigid_fit.hpp), and measures both; the removed
    // joint keeps whichever adds less error. Otherwise held locals are used as given.
    bool fit_hold = false;
    // Non-null: remove exactly these joints in this order (the paper's energy order with a
    // fitted hold) instead of the greedy choice; scores are still written.
    const uint16_t* sequence = nullptr;
    uint32_t sequence_length = 0;
    // SkeletonHold::Curve (with fit_hold, one clip): windows > 1 equal parts of the clip's keys
    // (holdWindow). Each candidate is also fitted per window (the sampled keys in it) and takes
    // that step curve where it measures better than the constant; held_trs / held_local then
    // hold `windows` arrays of jointCount() (window-major) and `varies` (per joint, if non-null)
    // is 1 where the windows differ.
    uint32_t windows = 1;
    uint8_t* varies = nullptr;
};

// out_score[j] for every joint with removable[j] != 0: non-decreasing in the greedy removal
// order (weighted mean over sampled keys of the summed squared displacement, square metres); 0 for the
// others. Clips [clip_first, clip_first + clip_count); no clip: all 0. Allocates scratch.
// held_trs / held_local: the held local of every joint (as a Transform and a matrix), per window
// (options.windows); with options.fit_hold the removed joints' are replaced by their fitted holds.
void computeRemovalScores(const Asset& asset, const ErrorPoints& points, Transform* held_trs, Mat4* held_local,
                          const uint8_t* removable, uint32_t clip_first, uint32_t clip_count,
                          const RemovalOptions& options, MemoryResource* scratch, float* out_score);

}  // namespace mlod
