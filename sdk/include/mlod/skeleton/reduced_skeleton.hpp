// The LoD skeleton at one level (ALGORITHMS.md 1.3, docs/skeleton_lod.md): kept joints,
// their new parents, the folds for kept children of removed joints, the palette of removed
// joints and the influence merge of the CPU path.
//
// A removed joint R holds its HeldPose local (the clip mean by default, the bind pose in the
// paper's mode), so M_R = M_A * F_R with A its nearest kept ancestor and F_R the held locals
// from A (exclusive) down to R composed. A kept child K of a removed parent P takes A as
// parent and F_P * local(K) as local. R's palette entry is M_A * (F_R * invBind(R)); where that
// constant equals invBind(A) (always in the bind mode, to float precision) the entry is A's
// own and the CPU path merges R's weights onto A (`merge`); elsewhere R keeps its influence
// with its own matrix, so both paths skin the same mesh.
// Parents are the nearest kept ancestor (ancestry is preserved, see docs/skeleton_lod.md).
#pragma once
#include <cstdint>

#include "mlod/core/log.hpp"
#include "mlod/skeleton/held_pose.hpp"
#include "mlod/skeleton/skeletal_graph.hpp"

namespace mlod {

// Caller-owned result storage: resize() once (allocates), then every extraction
// overwrites it without allocating. Compact index k = position in `kept`.
struct ReducedSkeleton {
    explicit ReducedSkeleton(MemoryResource* r = std::pmr::get_default_resource())
        : kept(r), kept_parent(r), kept_fold(r), removed(r), remap(r), compact(r), merge(r), fold_matrix(r),
          fold_trs(r), fold_similar(r), removed_bind(r), slot_compact(r), slot_joint(r), slot_parent(r), slot_depth(r), kept_group(r) {}

    uint32_t joint_count = 0;   // of the original skeleton
    uint32_t kept_count = 0;
    uint32_t level = 0;         // DropOrder level it was extracted at
    Array<uint16_t> kept;       // [kept_count]: original index, ascending (so parents first)
    Array<int32_t> kept_parent; // [kept_count]: compact index of the new parent, kNoParent for roots
    Array<int32_t> kept_fold;   // [kept_count]: the removed parent whose fold premultiplies the local, -1 for none
    Array<uint16_t> removed;    // [joint_count - kept_count]: original index, ascending
    Array<uint16_t> remap;      // [joint_count]: original joint -> its nearest kept ancestor (itself when kept)
    Array<uint16_t> compact;    // [joint_count]: original joint -> compact index of remap[j]
    Array<uint16_t> merge;      // [joint_count]: the joint whose palette entry equals j's (remap[j] or j itself);
                                // under a Curve hold, in every window (a varying hold keeps its own entry)
    // Per original joint, meaningful for removed ones: F_j (held locals from the nearest kept
    // ancestor down to j) as a matrix and, when every factor is a similarity, as TRS.
    Array<Mat4> fold_matrix;
    Array<Transform> fold_trs;
    Array<uint8_t> fold_similar;
    Array<Mat4> removed_bind;   // [joint_count]: F_j * invBind(j) for removed j (palette = M_A * this)
    // Local-to-model's schedule, derived from kept, kept_parent and kept_fold by every
    // extraction and by a cache load (the cache does not store it): the kept joints in slots,
    // four a group, ordered by depth below their root, then compact index. A parent is in an
    // earlier slot, and a group's lanes seldom depend on each other, so the parent-to-child
    // chains of four lanes overlap instead of waiting on each other (in compact order a
    // chain's joints sit side by side). 10 bytes a joint and one a group of four.
    Array<uint16_t> slot_compact;  // [joint_count]: the compact index slot s computes
    Array<uint16_t> slot_joint;    // [joint_count]: kept[slot_compact[s]] (its local's index)
    Array<int32_t> slot_parent;    // [joint_count]: kept_parent[slot_compact[s]]
    Array<uint16_t> slot_depth;    // [joint_count]: the plan's scratch, depth of compact k
    // Per group of four slots, what local-to-model must handle: kGroupPlain (four lanes, no
    // root, no fold: no per-lane test), kGroupRoot (a root or a short group), kGroupFold.
    Array<uint8_t> kept_group;  // [(joint_count + 3) / 4]
    static constexpr uint8_t kGroupPlain = 0, kGroupRoot = 1, kGroupFold = 2;

    // Sizes every array for a skeleton of `joints` joints (the only allocation).
    void resize(uint32_t joints);
    // Sizes the schedule's arrays alone (resize() does; so does a cache load, whose other arrays come from the file).
    void resizeGroups();
    // Fills the schedule from kept_count, kept, kept_parent and kept_fold (no allocation;
    // a counting sort, O(kept)).
    void planGroups() noexcept;
    bool isKept(uint32_t joint) const noexcept { return remap[joint] == joint; }
    int32_t parentOriginal(uint32_t k) const noexcept {  // new parent of kept[k] as an original index
        return kept_parent[k] == kNoParent ? kNoParent : static_cast<int32_t>(kept[kept_parent[k]]);
    }
    // The fold named by kept_fold[k] (a removed joint's index).
    const Mat4& fold(uint32_t joint) const noexcept { return fold_matrix[joint]; }
    bool foldIsSimilarity(uint32_t joint) const noexcept { return fold_similar[joint] != 0; }
    const Transform& foldTransform(uint32_t joint) const noexcept { return fold_trs[joint]; }
};

// Extracts `level` of `order` into `out`, which must have been resize()d to the graph's
// joint count; removed joints hold `held`. One pass over the joints (parents first): O(joints),
// no search, no allocation.
void extractReducedSkeleton(const SkeletalGraph& graph, const DropOrder& order, const HeldPose& held, uint32_t level,
                            ReducedSkeleton& out) noexcept;

// Validating entry point: InvalidArgument (with a message) when the threshold is outside
// [0, 1] or NaN, or when `out` is not sized for the graph; `out` is untouched on failure.
Result extractReducedSkeleton(const SkeletalGraph& graph, const DropOrder& order, const HeldPose& held,
                              float threshold, ReducedSkeleton& out, const Logger& log) noexcept;

}  // namespace mlod
