// Labels and sub-chains, the drop order with its levels, and the MST cross-check.
#include "mlod/skeleton/skeletal_graph.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include <glm/gtc/matrix_inverse.hpp>

namespace mlod {

SkeletalGraph::SkeletalGraph(MemoryResource* r)
    : stats_(r), labels_(r), parents_(r), inverse_bind_(r), chain_top_(r), chains_(r) {}

Result SkeletalGraph::build(const Skeleton& skeleton, const Logger& log) {
    const uint32_t n = skeleton.jointCount();
    if (n == 0) return fail(log, Result::InvalidArgument, "skeletal graph: the skeleton has no joints");
    if (n > 65535 || skeleton.inverse_bind.size() != n)
        return fail(log, Result::InvalidArgument, "skeletal graph: %u joints with %zu inverse binds (at most 65535)",
                    n, skeleton.inverse_bind.size());
    parents_.assign(skeleton.parents.begin(), skeleton.parents.end());
    inverse_bind_.assign(skeleton.inverse_bind.begin(), skeleton.inverse_bind.end());
    computeSkeletonStats(skeleton, stats_);
    labels_.resize(n);
    labelJoints(stats_, labels_.data());

    // First non-MINOR proper ancestor of every joint, parents first: O(joints).
    chain_top_.assign(n, kNoParent);
    for (uint32_t j = 0; j < n; ++j) {
        const int32_t p = parents_[j];
        if (p != kNoParent) chain_top_[j] = labels_[p] == JointLabel::Minor ? chain_top_[p] : p;
    }
    // Sub-chains: one per non-MINOR joint whose parent is MINOR (its path up to the next
    // non-MINOR). Ends and length only: listing members would be quadratic where chains share joints.
    chains_.clear();
    for (uint32_t b = 0; b < n; ++b) {
        if (labels_[b] == JointLabel::Minor || parents_[b] == kNoParent) continue;
        if (labels_[parents_[b]] != JointLabel::Minor) continue;
        SubChain c;
        c.bottom = static_cast<uint16_t>(b);
        c.top = static_cast<uint16_t>(chain_top_[b]);
        c.member_count = upEdgeCount(b) - 1;
        chains_.push_back(c);
    }
    return Result::Ok;
}

uint32_t SkeletalGraph::upEdgeCount(uint32_t joint) const noexcept {
    const int32_t top = chain_top_[joint];
    return top == kNoParent ? 0 : stats_.depth[joint] - stats_.depth[static_cast<uint32_t>(top)];
}

void closureEdges(const SkeletalGraph& graph, std::vector<ClosureEdge>& out) {
    const uint32_t n = graph.jointCount();
    const int32_t* parents = graph.parents();
    out.clear();
    std::vector<glm::dvec3> position(n);
    for (uint32_t j = 0; j < n; ++j) position[j] = glm::dvec3(glm::affineInverse(glm::dmat4(graph.inverseBind(j)))[3]);
    for (uint32_t j = 0; j < n; ++j) {
        if (parents[j] == kNoParent) continue;
        int32_t a = parents[j];
        for (uint32_t hops = 1;; ++hops) {
            ClosureEdge e;
            e.ancestor = static_cast<uint16_t>(a);
            e.descendant = static_cast<uint16_t>(j);
            e.hops = static_cast<uint16_t>(std::min<uint32_t>(hops, 0xFFFFu));
            e.length = static_cast<float>(glm::length(position[j] - position[a]));
            out.push_back(e);
            if (graph.label(static_cast<uint32_t>(a)) != JointLabel::Minor) break;
            a = parents[a];
        }
    }
}

DropOrder::DropOrder(MemoryResource* r) : normalized_(r), order_(r), rank_(r), level_removed_(r), level_threshold_(r) {}

Result DropOrder::build(const SkeletalGraph& graph, const float* energies, const Logger& log,
                        const uint8_t* removable_mask) {
    const uint32_t n = graph.jointCount();
    for (uint32_t j = 0; j < n; ++j)
        if (!isFinite(energies[j]) || energies[j] < 0.0f)
            return fail(log, Result::InvalidArgument, "drop order: joint %u has energy %g (must be finite and >= 0)",
                        j, static_cast<double>(energies[j]));
    auto removable = [&](uint32_t j) { return removable_mask ? removable_mask[j] != 0 : graph.removable(j); };
    for (uint32_t j = 0; j < n; ++j)
        if (removable(j) && graph.parents()[j] == kNoParent)
            return fail(log, Result::InvalidArgument, "drop order: joint %u is a root and cannot be removed", j);
    max_minor_energy_ = 0.0f;
    for (uint32_t j = 0; j < n; ++j)
        if (removable(j)) max_minor_energy_ = std::max(max_minor_energy_, energies[j]);
    normalized_.resize(n);
    for (uint32_t j = 0; j < n; ++j)
        normalized_[j] = max_minor_energy_ > 0.0f ? energies[j] / max_minor_energy_ : 0.0f;

    order_.clear();
    for (uint32_t j = 0; j < n; ++j)
        if (removable(j)) order_.push_back(static_cast<uint16_t>(j));
    std::sort(order_.begin(), order_.end(), [this](uint16_t a, uint16_t b) {
        return normalized_[a] != normalized_[b] ? normalized_[a] < normalized_[b] : a < b;
    });
    rank_.assign(n, kNever);
    for (uint32_t i = 0; i < order_.size(); ++i) rank_[order_[i]] = i;

    // A level per distinct normalized energy: a threshold removes whole groups of equals.
    uint32_t distinct = 0;
    for (uint32_t i = 0; i < order_.size(); ++i)
        distinct += i + 1 == order_.size() || normalized_[order_[i + 1]] != normalized_[order_[i]];
    // Past the cap, group: keep the ends of kMaxSkeletonLevels - 1 evenly spaced groups of values.
    const uint32_t levels = std::min(distinct, kMaxSkeletonLevels - 1);
    level_removed_.assign(1, 0);
    level_threshold_.assign(1, 0.0f);
    for (uint32_t i = 0, seen = 0; i < order_.size(); ++i) {
        const float value = normalized_[order_[i]];
        if (i + 1 < order_.size() && normalized_[order_[i + 1]] == value) continue;
        ++seen;  // distinct values passed so far; a level ends at every distinct/levels of them
        if (static_cast<uint64_t>(seen) * levels / distinct == static_cast<uint64_t>(seen - 1) * levels / distinct)
            continue;
        level_removed_.push_back(i + 1);
        level_threshold_.push_back(value);
    }
    return Result::Ok;
}

uint32_t DropOrder::levelFor(float threshold) const noexcept {
    if (!(threshold > 0.0f)) return 0;
    // Levels >= 1 have ascending thresholds; the level is the count of those <= t.
    const float* first = level_threshold_.data() + 1;
    const float* last = level_threshold_.data() + level_threshold_.size();
    return static_cast<uint32_t>(std::upper_bound(first, last, threshold) - first);
}

void minimumSpanningTreeParents(const SkeletalGraph& graph, const uint8_t* kept, int32_t* out_parents) {
    const uint32_t n = graph.jointCount();
    std::vector<ClosureEdge> edges;
    closureEdges(graph, edges);
    std::vector<uint32_t> candidates;
    for (uint32_t e = 0; e < edges.size(); ++e)
        if (kept[edges[e].ancestor] && kept[edges[e].descendant]) candidates.push_back(e);
    std::sort(candidates.begin(), candidates.end(), [&](uint32_t a, uint32_t b) {
        const ClosureEdge &x = edges[a], &y = edges[b];
        if (x.length != y.length) return x.length < y.length;
        if (x.descendant != y.descendant) return x.descendant < y.descendant;
        return x.ancestor < y.ancestor;
    });
    std::vector<uint32_t> set(n);
    std::iota(set.begin(), set.end(), 0u);
    auto find = [&](uint32_t x) {
        while (set[x] != x) x = set[x] = set[set[x]];
        return x;
    };
    std::vector<std::vector<uint32_t>> adjacent(n);
    for (uint32_t e : candidates) {
        const uint32_t a = find(edges[e].ancestor), d = find(edges[e].descendant);
        if (a == d) continue;
        set[a] = d;
        adjacent[edges[e].ancestor].push_back(edges[e].descendant);
        adjacent[edges[e].descendant].push_back(edges[e].ancestor);
    }
    // Root the tree at the skeleton's roots (never disabled) by a breadth-first walk.
    for (uint32_t j = 0; j < n; ++j) out_parents[j] = kNoParent;
    std::vector<uint8_t> seen(n, 0);
    std::vector<uint32_t> queue;
    for (uint32_t r = 0; r < n; ++r) {
        if (graph.parents()[r] != kNoParent) continue;
        queue.assign(1, r);
        seen[r] = 1;
        for (size_t i = 0; i < queue.size(); ++i)
            for (uint32_t next : adjacent[queue[i]])
                if (!seen[next]) {
                    seen[next] = 1;
                    out_parents[next] = static_cast<int32_t>(queue[i]);
                    queue.push_back(next);
                }
    }
}

}  // namespace mlod
