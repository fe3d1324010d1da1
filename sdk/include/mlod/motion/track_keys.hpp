// Per-track key selection (beyond the paper): keys are kept per joint track instead of
// per whole frame. The same greedy merge and cost as the motion tree, with the distance of
// one joint per track and one queue over all tracks, so a still finger loses its keys long
// before a swinging arm does. With MergeCost::ModelSpace a track's deviation is measured on
// points of its own local transform at its lever arm (the farthest bind-pose descendant,
// at least point_distance): a joint's track alone decides only its local transform. Removal r of the order is
// one (joint, key); "level" r keeps every track key but the first r removed.
#pragma once
#include <cstdint>

#include "mlod/motion/motion_sampler.hpp"
#include "mlod/motion/motion_tree.hpp"

namespace mlod {

struct TrackKeyTree {
    explicit TrackKeyTree(MemoryResource* r = std::pmr::get_default_resource())
        : removal_joint(r), removal_key(r), removal_cost(r) {}
    uint32_t key_count = 0;
    uint32_t joint_count = 0;
    Array<uint32_t> removal_joint;  // removal s drops key removal_key[s] of joint removal_joint[s]
    Array<uint32_t> removal_key;
    Array<float> removal_cost;

    uint32_t removalCount() const noexcept { return static_cast<uint32_t>(removal_key.size()); }
    // Track keys (joint x key) kept after `removals` removals.
    uint64_t trackKeysAfter(uint32_t removals) const noexcept {
        return static_cast<uint64_t>(key_count) * joint_count - removals;
    }
};

// InvalidArgument (logged) as buildMotionTree.
Result buildTrackKeyTree(const Skeleton& skeleton, const Clip& clip, const MotionTreeOptions& options,
                         const Logger& log, TrackKeyTree& out);

// The kept keys of every joint after `removals` removals, joint-major.
struct TrackKeys {
    explicit TrackKeys(MemoryResource* r = std::pmr::get_default_resource()) : track_begin(r), positions(r), keys(r) {}
    uint32_t joint_count = 0;
    float first_key_time = 0.0f;
    float sample_rate = 30.0f;
    float duration = 0.0f;
    Array<uint32_t> track_begin;  // joint j's keys are [track_begin[j], track_begin[j + 1])
    Array<float> positions;       // in source key units, per kept track key
    Array<Transform> keys;        // the joint's local transform at that key

    uint32_t storedKeys() const noexcept { return static_cast<uint32_t>(positions.size()); }
};

// InvalidArgument (logged) when `removals` exceeds the tree's removal count or the clip is
// not the tree's.
Result buildTrackKeys(const TrackKeyTree& tree, const Clip& clip, uint32_t removals, const Logger& log,
                      TrackKeys& out);

// Samples every joint at `time` into out; `cursors` (one per joint, caller memory; null for
// random access) play the role of MotionCursor per track. Same time rules and errors as
// sampleMotion. Allocation: none.
Result sampleTrackKeys(const TrackKeys& keys, float time, const MotionSampleOptions& options, uint32_t* cursors,
                       Transform* out, uint32_t out_count, const Logger& log) noexcept;

}  // namespace mlod
