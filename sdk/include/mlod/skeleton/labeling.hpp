// Skeleton labeling (ALGORITHMS.md 1.1, paper 4.1.1): topology statistics of a joint
// tree and the label each joint gets from them. Only MINOR joints may ever be removed.
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"

namespace mlod {

enum class JointLabel : uint8_t {
    Root = 0,         // zeta: depth 0 (every root of a forest)
    EndEffector = 1,  // chi: no children
    Major = 2,        // psi: a hub above the average depth
    Extreme = 3,      // mu: a hub below the average depth
    Minor = 4,        // kappa: everything else; the only removable kind
};

// "root", "end_effector", "major", "extreme", "minor" (the CLI and JSON spelling).
const char* jointLabelName(JointLabel label) noexcept;

// The statistics the labels come from, kept queryable (the CLI and the docs report them).
struct SkeletonStats {
    explicit SkeletonStats(MemoryResource* r = std::pmr::get_default_resource())
        : depth(r), children(r), neighbors(r) {}

    Array<uint32_t> depth;      // edges from the joint's root
    Array<uint32_t> children;   // direct children
    Array<uint32_t> neighbors;  // children + 1 for a parent
    float avg_neighbors = 0.0f; // sum(neighbors) / |J|
    float avg_depth = 0.0f;     // sum(depth) / |J|
    uint32_t max_depth = 0;     // h: depth of the deepest joint
};

// Fills `out` (resized to the joint count). The skeleton must be topological
// (parents[j] < j), as validateAsset guarantees. Allocates only through out's arrays.
void computeSkeletonStats(const Skeleton& skeleton, SkeletonStats& out);

// The five rules of ALGORITHMS.md 1.1, in order; out_labels has jointCount() entries.
// A hub exactly at the average depth falls through to MINOR, as the rules read.
void labelJoints(const SkeletonStats& stats, JointLabel* out_labels) noexcept;

}  // namespace mlod
