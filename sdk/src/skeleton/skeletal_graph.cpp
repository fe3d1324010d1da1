// Sub-chains, transitive closure with fold transforms, drop order and the MST cross-check.
#include "mlod/skeleton/skeletal_graph.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include <glm/gtc/matrix_inverse.hpp>

namespace mlod {
namespace {

// True when m = T * R * (s I) with s > 0 (to float precision), returning that as a Transform.
bool asSimilarity(const Mat4& m, Transform& out) noexcept {
    out = fromMatrix(m);
    const Vec3 s = out.scale;
    if (!(s.x > 0.0f) || std::fabs(s.x - s.y) > 1e-5f * s.x || std::fabs(s.x - s.z) > 1e-5f * s.x) return false;
    out.scale = Vec3(s.x);
    const Mat4 back = toMatrix(out);
    float largest = 1.0f, diff = 0.0f;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) {
            largest = std::max(largest, std::fabs(m[c][r]));
            diff = std::max(diff, std::fabs(m[c][r] - back[c][r]));
        }
    return diff <= 1e-5f * largest;
}

}  // namespace

SkeletalGraph::SkeletalGraph(MemoryResource* r)
    : resource_(r), stats_(r), labels_(r), parents_(r), chains_(r), chain_members_(r), edges_(r), edge_base_(r),
      folds_(r), fold_trs_(r), fold_similarity_(r) {}

Result SkeletalGraph::build(const Skeleton& skeleton, const Logger& log) {
    const uint32_t n = skeleton.jointCount();
    if (n == 0) return fail(log, Result::InvalidArgument, "skeletal graph: the skeleton has no joints");
    if (n > 65535 || skeleton.inverse_bind.size() != n)
        return fail(log, Result::InvalidArgument, "skeletal graph: %u joints with %zu inverse binds (at most 65535)",
                    n, skeleton.inverse_bind.size());
    parents_.assign(skeleton.parents.begin(), skeleton.parents.end());
    computeSkeletonStats(skeleton, stats_);
    labels_.resize(n);
    labelJoints(stats_, labels_.data());

    // Bind model matrices from the inverse binds (not from bind_local): the fold must make
    // a removed joint's palette equal its kept ancestor's, and the palette uses inverse_bind.
    Array<glm::dmat4> bind_model(n, resource_);
    for (uint32_t j = 0; j < n; ++j) bind_model[j] = glm::affineInverse(glm::dmat4(skeleton.inverse_bind[j]));

    // Closure: every joint links to each ancestor up to and including the first non-MINOR one.
    edge_base_.resize(n + 1);
    uint32_t edge_count = 0;
    for (uint32_t j = 0; j < n; ++j) {
        edge_base_[j] = edge_count;
        if (parents_[j] == kNoParent) continue;
        int32_t a = parents_[j];
        ++edge_count;
        while (labels_[a] == JointLabel::Minor) {  // a MINOR joint is never a root
            a = parents_[a];
            ++edge_count;
        }
    }
    edge_base_[n] = edge_count;
    edges_.resize(edge_count);
    folds_.resize(edge_count);
    fold_trs_.resize(edge_count);
    fold_similarity_.resize(edge_count);
    for (uint32_t j = 0; j < n; ++j) {
        const int32_t p = parents_[j];
        if (p == kNoParent) continue;
        const glm::dvec3 pos_j(bind_model[j][3]);
        int32_t a = p;
        for (uint32_t hops = 1;; ++hops) {
            const uint32_t e = edge_base_[j] + hops - 1;
            edges_[e].ancestor = static_cast<uint16_t>(a);
            edges_[e].descendant = static_cast<uint16_t>(j);
            edges_[e].hops = static_cast<uint16_t>(hops);
            edges_[e].length = static_cast<float>(glm::length(pos_j - glm::dvec3(bind_model[a][3])));
            // rel_bind(a -> p) = invBind(a) * bindModel(p), in double so long chains stay exact to float.
            folds_[e] = hops == 1 ? Mat4(1.0f) : Mat4(glm::dmat4(skeleton.inverse_bind[a]) * bind_model[p]);
            fold_similarity_[e] = hops == 1 ? 1 : asSimilarity(folds_[e], fold_trs_[e]);
            if (hops == 1) fold_trs_[e] = Transform{};
            if (labels_[a] != JointLabel::Minor) break;
            a = parents_[a];
        }
    }

    // Sub-chains: one per non-MINOR joint whose parent is MINOR (its path up to the next non-MINOR).
    chains_.clear();
    chain_members_.clear();
    for (uint32_t b = 0; b < n; ++b) {
        if (labels_[b] == JointLabel::Minor || parents_[b] == kNoParent) continue;
        if (labels_[parents_[b]] != JointLabel::Minor) continue;
        SubChain c;
        c.bottom = static_cast<uint16_t>(b);
        c.first_member = static_cast<uint32_t>(chain_members_.size());
        int32_t a = parents_[b];
        while (labels_[a] == JointLabel::Minor) {
            chain_members_.push_back(static_cast<uint16_t>(a));
            a = parents_[a];
        }
        c.top = static_cast<uint16_t>(a);
        c.member_count = static_cast<uint32_t>(chain_members_.size()) - c.first_member;
        std::reverse(chain_members_.begin() + c.first_member, chain_members_.end());
        chains_.push_back(c);
    }
    return Result::Ok;
}

DropOrder::DropOrder(MemoryResource* r) : normalized_(r), order_(r), rank_(r), level_removed_(r), level_threshold_(r) {}

Result DropOrder::build(const SkeletalGraph& graph, const float* energies, const Logger& log) {
    const uint32_t n = graph.jointCount();
    for (uint32_t j = 0; j < n; ++j)
        if (!isFinite(energies[j]) || energies[j] < 0.0f)
            return fail(log, Result::InvalidArgument, "drop order: joint %u has energy %g (must be finite and >= 0)",
                        j, static_cast<double>(energies[j]));
    max_minor_energy_ = 0.0f;
    for (uint32_t j = 0; j < n; ++j)
        if (graph.removable(j)) max_minor_energy_ = std::max(max_minor_energy_, energies[j]);
    normalized_.resize(n);
    for (uint32_t j = 0; j < n; ++j)
        normalized_[j] = max_minor_energy_ > 0.0f ? energies[j] / max_minor_energy_ : 0.0f;

    order_.clear();
    for (uint32_t j = 0; j < n; ++j)
        if (graph.removable(j)) order_.push_back(static_cast<uint16_t>(j));
    std::sort(order_.begin(), order_.end(), [this](uint16_t a, uint16_t b) {
        return normalized_[a] != normalized_[b] ? normalized_[a] < normalized_[b] : a < b;
    });
    rank_.assign(n, kNever);
    for (uint32_t i = 0; i < order_.size(); ++i) rank_[order_[i]] = i;

    // A level per distinct normalized energy: a threshold removes whole groups of equals.
    level_removed_.assign(1, 0);
    level_threshold_.assign(1, 0.0f);
    for (uint32_t i = 0; i < order_.size(); ++i) {
        const float value = normalized_[order_[i]];
        if (i + 1 < order_.size() && normalized_[order_[i + 1]] == value) continue;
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
    const Array<ClosureEdge>& edges = graph.closureEdges();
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
