// The greedy engine behind the motion tree and per-track key selection: one or many
// tracks of keys (a track is the whole frame, or one joint), each a linked list of its
// kept keys, one priority queue over all of them with lazy invalidation.
#pragma once
#include <cstdint>

#include "mlod/motion/motion_tree.hpp"
#include "motion/frame_distance.hpp"

namespace mlod::motion_detail {

struct Removal {
    uint32_t track;
    uint32_t key;
    float cost;
};

// per_track false: one track whose distance sums over every joint; true: one track per
// joint. Removes every key but each track's first and last, in order, into `out`.
void reduceKeys(const FrameDistance& distance, bool per_track, MergeCost cost, MemoryResource* r,
                Array<Removal>& out);

// The option checks the tree and per-track selection share; `what` names the caller in the
// message ("motion tree", "track keys").
Result validateMergeOptions(const MotionTreeOptions& options, const Clip& clip, const char* what, const Logger& log);

// The virtual-point distance the model-space cost uses: the option, or for 0 (the default)
// kPointDistanceOfExtent of the skeleton's bind extent, so a rig stored in centimetres or a BVH
// in its own units orders its keys as the same rig in metres does (3 cm on a 1.5 m span).
float mergePointDistance(const MotionTreeOptions& options, const Skeleton& skeleton);

}  // namespace mlod::motion_detail
