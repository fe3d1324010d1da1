// Multiresolution motion tree of one clip (ALGORITHMS.md 3, paper 4.3): keyframes are
// removed one at a time by greedily merging the closest neighbouring pair, where the
// distance is the joint energy of ALGORITHMS.md 1.2 (sum over joints of depth_weight
// times the per-axis change of the continuous Euler angles over the rotation range).
// Level L is the clip without the first L removed keys; every level keeps the original
// key times and the first and last key, so the clip keeps its duration.
#pragma once
#include <cstdint>
#include <limits>

#include "mlod/core/model.hpp"

namespace mlod {

// What orders the removals. Zero is the default (the C ABI's zero-means-default rule).
enum class MergeCost : uint32_t {
    // The spec (ALGORITHMS.md 3): the adjacent kept pair with the smallest energy between
    // them merges first (energy summed over the source steps between the two keys, so a
    // joint that swings out and back between them is not counted as still). Of the pair,
    // the key the straight line through its neighbours predicts best is the one dropped.
    PairEnergy = 1,
    // Beyond the paper: the key whose removal makes the largest deviation (same energy
    // units) of any source key from the line between the kept neighbours is the smallest
    // (Visvalingam-style curve simplification in joint-energy space).
    Deviation = 2,
    // Beyond the paper: as Deviation, measured where the error is measured: the model-space
    // points at `point_distance` along each joint's axes (lerped between the neighbours),
    // the largest over all joints. Sees root translation and leaf joints, which the energy
    // ignores (depth_weight of the deepest joints is 0).
    ModelSpace = 0,
};

struct MotionTreeOptions {
    MergeCost cost = MergeCost::ModelSpace;
    // ModelSpace only: the virtual-vertex distance, in the skeleton's units. 0 (the default):
    // kPointDistanceOfExtent of the diagonal of the joints' bind positions (3 cm on a 1.5 m
    // span), so the key order does not depend on the units a rig is stored in (before 0.03
    // units, which on a centimetre rig or a CMU BVH is a fraction of a millimetre);
    // negative or non-finite is InvalidArgument.
    float point_distance = 0.0f;
};

// The default virtual-vertex distance as a fraction of the skeleton's bind extent.
constexpr float kPointDistanceOfExtent = 1.0f / 50.0f;

constexpr uint32_t kKeyNeverRemoved = std::numeric_limits<uint32_t>::max();

struct MotionTree {
    explicit MotionTree(MemoryResource* r = std::pmr::get_default_resource())
        : removal_order(r), removal_cost(r), removed_at(r) {}

    uint32_t key_count = 0;    // source keys
    uint32_t joint_count = 0;
    Array<uint32_t> removal_order;  // removal_order[s]: the key level s + 1 drops
    Array<float> removal_cost;      // the merge cost of that step (MergeCost units)
    Array<uint32_t> removed_at;     // per key: the first level without it (kKeyNeverRemoved for kept ends)

    // Levels 0 (every key) .. levelCount() - 1 (two keys; one when the clip has one).
    uint32_t levelCount() const noexcept { return static_cast<uint32_t>(removal_order.size()) + 1u; }
    uint32_t keyCountAt(uint32_t level) const noexcept { return key_count - level; }
    bool keptAt(uint32_t key, uint32_t level) const noexcept { return removed_at[key] > level; }
};

// Builds the tree of `clip` on `skeleton` (the clip must pass validateAsset with it).
// Returns InvalidArgument (logged, naming the clip) when the clip has no keys or does
// not match the skeleton. Allocates from out's memory resource; O(K log K) for the
// PairEnergy cost.
Result buildMotionTree(const Skeleton& skeleton, const Clip& clip, const MotionTreeOptions& options,
                       const Logger& log, MotionTree& out);

}  // namespace mlod
