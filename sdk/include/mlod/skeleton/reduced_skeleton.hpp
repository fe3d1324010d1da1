// The LoD skeleton at one threshold (ALGORITHMS.md 1.3): kept joints, their new parents,
// the folds for kept children of removed joints, and the joint remap under which vertex
// weights move exactly.
//
// A removed joint R is frozen at its bind pose relative to its nearest kept ancestor A, so
// its skinning matrix is A's: weights on R move onto A, no new inverse binds. A kept child K
// whose parent was removed takes A as parent and fold(A -> parent(K)) * local(K) as local.
// Parents are the nearest kept ancestor (ancestry is preserved, see docs/skeleton_lod.md).
#pragma once
#include <cstdint>

#include "mlod/core/log.hpp"
#include "mlod/skeleton/skeletal_graph.hpp"

namespace mlod {

// Caller-owned result storage: resize() once (allocates), then every extraction
// overwrites it without allocating. Compact index k = position in `kept`.
struct ReducedSkeleton {
    explicit ReducedSkeleton(MemoryResource* r = std::pmr::get_default_resource())
        : kept(r), kept_parent(r), kept_fold(r), removed(r), remap(r), compact(r) {}

    uint32_t joint_count = 0;   // of the original skeleton
    uint32_t kept_count = 0;
    uint32_t level = 0;         // DropOrder level it was extracted at
    Array<uint16_t> kept;       // [kept_count]: original index, ascending (so parents first)
    Array<int32_t> kept_parent; // [kept_count]: compact index of the new parent, kNoParent for roots
    Array<int32_t> kept_fold;   // [kept_count]: closure edge whose fold premultiplies the local, -1 for none
    Array<uint16_t> removed;    // [joint_count - kept_count]: original index, ascending
    Array<uint16_t> remap;      // [joint_count]: original joint -> the original index of the joint that carries it
    Array<uint16_t> compact;    // [joint_count]: original joint -> compact index of remap[j]

    // Sizes every array for a skeleton of `joints` joints (the only allocation).
    void resize(uint32_t joints);
    bool isKept(uint32_t joint) const noexcept { return remap[joint] == joint; }
    int32_t parentOriginal(uint32_t k) const noexcept {  // new parent of kept[k] as an original index
        return kept_parent[k] == kNoParent ? kNoParent : static_cast<int32_t>(kept[kept_parent[k]]);
    }
};

// Extracts `level` of `order` into `out`, which must have been resize()d to the graph's
// joint count. A lookup plus one parent-remap pass over the joints: no search, no allocation.
void extractReducedSkeleton(const SkeletalGraph& graph, const DropOrder& order, uint32_t level,
                            ReducedSkeleton& out) noexcept;

// Validating entry point: InvalidArgument (with a message) when the threshold is outside
// [0, 1] or NaN, or when `out` is not sized for the graph; `out` is untouched on failure.
Result extractReducedSkeleton(const SkeletalGraph& graph, const DropOrder& order, float threshold,
                              ReducedSkeleton& out, const Logger& log) noexcept;

}  // namespace mlod
