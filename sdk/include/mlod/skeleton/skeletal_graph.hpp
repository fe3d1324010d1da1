// Multiresolution skeletal graph (ALGORITHMS.md 1.3, paper 4.1.3).
//
// SkeletalGraph (energy independent, one per skeleton): labels, parents, inverse binds and
// the kinematic sub-chains. The transitive closure of a sub-chain is implicit (an ancestor
// walk; closureEdges() lists it for the paper's MST cross-check only): it is quadratic in a
// chain's length, so no build stage stores it. The folds of removed joints are composed
// per extraction from the held pose (reduced_skeleton.hpp).
// DropOrder (one per cost vector: a clip, or all clips): the order in which removable
// joints drop as the threshold rises and the distinct levels it passes.
// Both are built once at load (they allocate), then immutable and shareable.
// Cost: O(joints) time and memory each.
#pragma once
#include <cstdint>
#include <vector>

#include "mlod/core/log.hpp"
#include "mlod/core/model.hpp"
#include "mlod/skeleton/labeling.hpp"

namespace mlod {

// A path of MINOR joints between two non-MINOR ends (top is an ancestor of bottom). Its
// members are the parents walked up from bottom, member_count of them, until top. When a
// MINOR joint has several children, the chains through it share it (each is still a path).
struct SubChain {
    uint16_t top = 0;
    uint16_t bottom = 0;
    uint32_t member_count = 0;  // >= 1: direct non-MINOR -> non-MINOR links are not chains
};

// One ancestor/descendant pair of a sub-chain (or a direct link between two non-MINOR
// joints): the paper's transitive closure, listed only by closureEdges().
struct ClosureEdge {
    uint16_t ancestor = 0;
    uint16_t descendant = 0;
    uint16_t hops = 0;    // depth(descendant) - depth(ancestor), >= 1
    float length = 0.0f;  // bind-pose distance of the two joints
};

class SkeletalGraph {
public:
    explicit SkeletalGraph(MemoryResource* r = std::pmr::get_default_resource());

    // Builds everything from the skeleton (which must pass validateAsset). Allocates
    // O(joints). InvalidArgument for an empty skeleton or one of more than 65535 joints.
    Result build(const Skeleton& skeleton, const Logger& log);

    uint32_t jointCount() const noexcept { return static_cast<uint32_t>(parents_.size()); }
    const SkeletonStats& stats() const noexcept { return stats_; }
    JointLabel label(uint32_t joint) const noexcept { return labels_[joint]; }
    const JointLabel* labels() const noexcept { return labels_.data(); }
    const int32_t* parents() const noexcept { return parents_.data(); }
    // MINOR by its label (the paper's rule). A drop order may also remove joints that move
    // no vertex (DropOrder::removable).
    bool removable(uint32_t joint) const noexcept { return labels_[joint] == JointLabel::Minor; }
    const Mat4& inverseBind(uint32_t joint) const noexcept { return inverse_bind_[joint]; }

    const Array<SubChain>& subChains() const noexcept { return chains_; }
    // Edges of the closure from `joint` up to the first non-MINOR ancestor (inclusive).
    uint32_t upEdgeCount(uint32_t joint) const noexcept;

private:
    friend struct CacheAccess;  // the type cache file (sdk/src/offline/cache_fields.hpp)
    SkeletonStats stats_;
    Array<JointLabel> labels_;
    Array<int32_t> parents_;
    Array<Mat4> inverse_bind_;
    Array<int32_t> chain_top_;  // first non-MINOR proper ancestor, kNoParent for roots
    Array<SubChain> chains_;
};

// The paper's transitive closure of every sub-chain, each descendant's edges contiguous,
// nearest ancestor first, with bind-pose lengths (from the inverse binds). O(closure size),
// which is quadratic in a MINOR chain's length: for the MST cross-check and tests only.
void closureEdges(const SkeletalGraph& graph, std::vector<ClosureEdge>& out);

// Most levels one drop order has (level 0 included): past kMaxSkeletonLevels distinct
// values, consecutive values are grouped into one level so every per-level cost (errors,
// reduced skeletons) stays bounded.
constexpr uint32_t kMaxSkeletonLevels = 64;

// The order removable joints drop for one cost vector (energies in the paper's mode,
// measured removal costs by default), and the levels it passes.
// normalized(j) = E(j) / max over removable joints of E (0 for all when that max is 0).
// At threshold t, a removable joint is removed iff t > 0 and normalized(j) <= t (when the
// levels are grouped: iff normalized(j) <= the threshold of the level t reaches), so t = 0
// keeps every joint and t = 1 keeps exactly the others; kept sets are nested.
class DropOrder {
public:
    static constexpr uint32_t kNever = 0xFFFFFFFFu;  // dropRank of a joint that stays

    explicit DropOrder(MemoryResource* r = std::pmr::get_default_resource());

    // energies: graph.jointCount() non-negative finite values (a clip's, or the max over
    // clips). removable: per joint, 1 when it may drop (null: the graph's MINOR joints);
    // never a root. InvalidArgument naming the joint otherwise. Allocates O(joints).
    Result build(const SkeletalGraph& graph, const float* energies, const Logger& log,
                 const uint8_t* removable = nullptr);

    float maxMinorEnergy() const noexcept { return max_minor_energy_; }
    float normalized(uint32_t joint) const noexcept { return normalized_[joint]; }
    bool removable(uint32_t joint) const noexcept { return rank_[joint] != kNever; }
    // Removable joints, least costly first (ties: lower joint index first).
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
    friend struct CacheAccess;  // the type cache file (sdk/src/offline/cache_fields.hpp)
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
// Test use (builds closureEdges(): quadratic in a chain's length): allocates.
void minimumSpanningTreeParents(const SkeletalGraph& graph, const uint8_t* kept, int32_t* out_parents);

}  // namespace mlod
