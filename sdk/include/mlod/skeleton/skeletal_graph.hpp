// Multiresolution skeletal graph (ALGORITHMS.md 1.3, paper 4.1.3).
//
// SkeletalGraph (energy independent, one per skeleton): labels, kinematic sub-chains,
// the transitive closure of each sub-chain with bind-pose edge lengths, and for every
// closure edge the bind transform that folds the removed joints it skips.
// DropOrder (one per energy vector: a clip, or the max over all clips): the order in
// which MINOR joints drop as the threshold rises and the distinct levels it passes.
// Both are built once at load (they allocate), then immutable and shareable.
#pragma once
#include <cstdint>

#include "mlod/core/log.hpp"
#include "mlod/core/model.hpp"
#include "mlod/skeleton/labeling.hpp"

namespace mlod {

// A path of MINOR joints between two non-MINOR ends (top is an ancestor of bottom).
// Members are listed top-down in SkeletalGraph::chainMembers(). When a MINOR joint has
// several children, the chains through it share it (each chain is still a path).
struct SubChain {
    uint16_t top = 0;
    uint16_t bottom = 0;
    uint32_t first_member = 0;
    uint32_t member_count = 0;  // >= 1: direct non-MINOR -> non-MINOR links are not chains
};

// One ancestor/descendant pair of a sub-chain (or a direct link between two non-MINOR
// joints). Edges of one descendant are contiguous, nearest ancestor first.
struct ClosureEdge {
    uint16_t ancestor = 0;
    uint16_t descendant = 0;
    uint16_t hops = 0;    // depth(descendant) - depth(ancestor), >= 1
    float length = 0.0f;  // bind-pose distance of the two joints
};

class SkeletalGraph {
public:
    explicit SkeletalGraph(MemoryResource* r = std::pmr::get_default_resource());

    // Builds everything from the skeleton (which must pass validateAsset). Allocates.
    // InvalidArgument for an empty skeleton.
    Result build(const Skeleton& skeleton, const Logger& log);

    uint32_t jointCount() const noexcept { return static_cast<uint32_t>(parents_.size()); }
    const SkeletonStats& stats() const noexcept { return stats_; }
    JointLabel label(uint32_t joint) const noexcept { return labels_[joint]; }
    const JointLabel* labels() const noexcept { return labels_.data(); }
    const int32_t* parents() const noexcept { return parents_.data(); }
    bool removable(uint32_t joint) const noexcept { return labels_[joint] == JointLabel::Minor; }

    const Array<SubChain>& subChains() const noexcept { return chains_; }
    const Array<uint16_t>& chainMembers() const noexcept { return chain_members_; }
    const Array<ClosureEdge>& closureEdges() const noexcept { return edges_; }
    // Closure edge from `descendant` up to the ancestor `hops` edges above it
    // (1 <= hops <= upEdgeCount(descendant)).
    uint32_t edgeIndex(uint32_t descendant, uint32_t hops) const noexcept { return edge_base_[descendant] + hops - 1; }
    uint32_t upEdgeCount(uint32_t joint) const noexcept { return edge_base_[joint + 1] - edge_base_[joint]; }
    // rel_bind(ancestor -> parent(descendant)) of an edge: the bind transform of the
    // removed joints it skips, so local' = fold * local. Identity when hops == 1.
    const Mat4& fold(uint32_t edge) const noexcept { return folds_[edge]; }
    // The same fold as translation, rotation and one uniform scale, when it is one (bind
    // transforms almost always are): composing TRS is cheaper than a matrix product.
    bool foldIsSimilarity(uint32_t edge) const noexcept { return fold_similarity_[edge] != 0; }
    const Transform& foldTransform(uint32_t edge) const noexcept { return fold_trs_[edge]; }

private:
    MemoryResource* resource_;
    SkeletonStats stats_;
    Array<JointLabel> labels_;
    Array<int32_t> parents_;
    Array<SubChain> chains_;
    Array<uint16_t> chain_members_;
    Array<ClosureEdge> edges_;
    Array<uint32_t> edge_base_;  // jointCount() + 1 entries
    Array<Mat4> folds_;
    Array<Transform> fold_trs_;
    Array<uint8_t> fold_similarity_;
};

// The order MINOR joints drop for one energy vector, and the levels it passes.
// normalized(j) = E(j) / max over MINOR joints of E (0 for all when that max is 0).
// At threshold t, a MINOR joint is removed iff t > 0 and normalized(j) <= t, so t = 0
// keeps every joint and t = 1 keeps exactly the non-MINOR ones; kept sets are nested.
class DropOrder {
public:
    static constexpr uint32_t kNever = 0xFFFFFFFFu;  // dropRank of a non-MINOR joint

    explicit DropOrder(MemoryResource* r = std::pmr::get_default_resource());

    // energies: graph.jointCount() non-negative finite values (a clip's, or the max over
    // clips). InvalidArgument naming the joint otherwise. Allocates.
    Result build(const SkeletalGraph& graph, const float* energies, const Logger& log);

    float maxMinorEnergy() const noexcept { return max_minor_energy_; }
    float normalized(uint32_t joint) const noexcept { return normalized_[joint]; }
    // MINOR joints, least energetic first (ties: lower joint index first).
    const Array<uint16_t>& order() const noexcept { return order_; }
    // Position of the joint in order(), or kNever.
    uint32_t dropRank(uint32_t joint) const noexcept { return rank_[joint]; }
    const uint32_t* dropRanks() const noexcept { return rank_.data(); }

    // Levels: 0 keeps everything; level L >= 1 removes removedCount(L) joints and is
    // reached from threshold levelThreshold(L) up (levels exist only where the kept set changes).
    uint32_t levelCount() const noexcept { return static_cast<uint32_t>(level_removed_.size()); }
    uint32_t removedCount(uint32_t level) const noexcept { return level_removed_[level]; }
    float levelThreshold(uint32_t level) const noexcept { return level_threshold_[level]; }
    // Level at threshold t (t in [0, 1]; not validated here). No allocation.
    uint32_t levelFor(float threshold) const noexcept;

private:
    float max_minor_energy_ = 0.0f;
    Array<float> normalized_;
    Array<uint16_t> order_;
    Array<uint32_t> rank_;
    Array<uint32_t> level_removed_;
    Array<float> level_threshold_;  // level 0: 0
};

// The minimum spanning tree of the enabled closure graph (joints with kept[j] != 0 and
// the closure edges between them), Kruskal on (length, descendant, ancestor), rooted at
// the skeleton's roots. out_parents[j]: the MST neighbour towards the root, kNoParent for
// roots and for disabled joints. The paper's extraction rule; reduced skeletons use the
// nearest kept ancestor instead (see docs/skeleton_lod.md), which this cross-checks.
// Load-time / test use: allocates.
void minimumSpanningTreeParents(const SkeletalGraph& graph, const uint8_t* kept, int32_t* out_parents);

}  // namespace mlod
