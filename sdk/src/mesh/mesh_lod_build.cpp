// buildMeshLod: the collapse sequence over the BindGraphMesh: edge collapses (half-edge onto
// a neighbour, or full-edge into a Power-Skinned new vertex) ordered by pose-space quadric
// error plus attribute terms, or the paper's triangle collapses (ALGORITHMS.md 2.3) ordered
// by compactness or by pose-space quadric error.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory_resource>
#include <vector>

#include "mesh/aggressive_stage.hpp"
#include "mesh/bind_graph_mesh_parts.hpp"
#include "mesh/boundary_quadrics.hpp"
#include "mesh/candidate_heap.hpp"
#include "mesh/component_removal.hpp"
#include "mesh/near_tie_rule.hpp"
#include "mesh/patch_surface_error.hpp"
#include "mesh/pose_quadrics.hpp"
#include "mlod/mesh/bind_graph_mesh.hpp"
#include "mlod/mesh/mesh_lod.hpp"
#include "mlod/mesh/power_skinning.hpp"

namespace mlod {
namespace {

constexpr uint32_t kNone = 0xFFFFFFFFu;

// Triangles that exist at some level (and triangles removed): 2 to 3.2 times the source's
// on the bundled assets with the default options. Reserved once, so nothing regrows.
size_t triangleRoom(uint32_t source_triangles) { return static_cast<size_t>(source_triangles) * 7 / 2; }

// Records (and new nodes) reserved for: a step removes 2 triangles (edge) or 4 (triangle).
uint32_t recordRoom(uint32_t source_triangles, bool edge_step) { return source_triangles / (edge_step ? 2 : 4); }

// Bytes the build's scratch (the BindGraphMesh and the builder's arrays) reserves, so that
// one block holds all of it: a single upstream allocation, no regrowth. The per-edge arrays
// exist for the edge step only: the triangle step's block is under a third of the size
// (Tube100k: 20 MB against 70 MB).
size_t scratchBytes(uint32_t source_vertices, uint32_t source_triangles, bool edge_step) {
    const size_t nv = source_vertices, nt = source_triangles, records = recordRoom(source_triangles, edge_step);
    const size_t nodes = nv + records + 1, triangles = triangleRoom(source_triangles);
    const size_t bind_graph = nv * (4 + 4 + 4 + 12 + 1 + 4) + nt * (12 + 4 + 12);
    const size_t per_node = nodes * (sizeof(Vec3) + 1 + 4 + 8 + 12 + 4);  // + 4: quadric version
    // 3 * 9: per edge key; 3 * 36: per edge cached cost parts (EdgeCostCache); 16: plane
    const size_t per_edge_step_triangle = edge_step ? 3 * 9 + 3 * 36 + 16 : 0;
    const size_t per_triangle = triangles * (12 + 1 + 1 + 4 + 8 + 4 + per_edge_step_triangle) + nt * 12;
    const size_t per_vertex = (nv + records * 2) * 8 + nv;
    constexpr size_t kSmallScratch = 16 * 1024;  // patch lists, wedge groups, alignment
    return bind_graph + per_node + per_triangle + per_vertex + records * 16 + kSmallScratch;
}

template <class T>
using Scratch = std::pmr::vector<T>;

float compactness(const Vec3& a, const Vec3& b, const Vec3& c) {
    const float l = glm::dot(b - a, b - a) + glm::dot(c - b, c - b) + glm::dot(a - c, a - c);
    if (!(l > 0.0f)) return 0.0f;
    return 4.0f * std::sqrt(3.0f) * 0.5f * glm::length(glm::cross(b - a, c - a)) / l;
}

Result checkOptions(const MeshLodOptions& o, const char* context, const Logger& log) {
    if (static_cast<uint32_t>(o.step) > 1)
        return fail(log, Result::InvalidArgument, "%s: unknown collapse step %u", context, static_cast<uint32_t>(o.step));
    if (o.step == CollapseStep::Edge && o.cost == CollapseCost::Compactness)
        return fail(log, Result::InvalidArgument,
                    "%s: the compactness cost orders triangle steps only (use step Triangle, or the pose quadric)",
                    context);
    if (static_cast<uint32_t>(o.cost) > 1)
        return fail(log, Result::InvalidArgument, "%s: unknown collapse cost mode %u", context,
                    static_cast<uint32_t>(o.cost));
    if (static_cast<uint32_t>(o.eligibility) > 2)
        return fail(log, Result::InvalidArgument, "%s: unknown eligibility rule %u", context,
                    static_cast<uint32_t>(o.eligibility));
    if (!(o.tau > 0.0f) || !isFinite(o.tau))
        return fail(log, Result::InvalidArgument, "%s: tau must be a positive finite number (got %g)", context, o.tau);
    if (o.max_influences < 1 || o.max_influences > kMaxInfluences)
        return fail(log, Result::InvalidArgument, "%s: max_influences must be in 1..%u (got %u)", context,
                    kMaxInfluences, o.max_influences);
    if (!(o.max_normal_change_degrees > 0.0f && o.max_normal_change_degrees <= 180.0f))
        return fail(log, Result::InvalidArgument, "%s: max_normal_change_degrees must be in (0, 180] (got %g)", context,
                    o.max_normal_change_degrees);
    if ((o.cost == CollapseCost::PoseQuadric && o.pose_samples < 1) || o.pose_samples > 4096)
        return fail(log, Result::InvalidArgument, "%s: pose_samples must be in 1..4096 (got %u)", context,
                    o.pose_samples);
    return Result::Ok;
}

// A non-negative float's bits order like the float (NaN and negatives map to 0).
uint32_t keyBits(float cost) {
    const float key = cost > 0.0f ? cost : 0.0f;
    uint32_t bits;
    std::memcpy(&bits, &key, sizeof bits);
    return bits;
}

constexpr uint32_t kNextCorner[3] = {1, 2, 0};
constexpr uint32_t kPrevCorner[3] = {2, 0, 1};

class CollapseBuilder {
public:
    CollapseBuilder(const Asset& asset, const BindGraphMesh& bgm, const MeshLodOptions& options, MeshLod& out,
                    MemoryResource* scratch)
        : asset_(asset), bgm_(bgm), options_(options), out_(out), scratch_(scratch), heap_(scratch) {}

    void run();

private:
    // Key bits (non-negative floats order like their bit patterns) above the triangle id:
    // one integer compare orders by key, ties by triangle id (deterministic).
    using Candidate = uint64_t;

    const uint32_t* tri(uint32_t t) const { return &out_.triangles[static_cast<size_t>(t) * 3]; }
    // The welded node of each corner, kept beside the triangles (saves the vertex -> node hop).
    const uint32_t* triNodes(uint32_t t) const { return &tri_nodes_[static_cast<size_t>(t) * 3]; }
    // 1 for the nodes of the collapse being tried (compares, no load: no branch; an edge
    // collapse leaves merged_[2] = kNone, which no node equals).
    uint32_t isMerged(uint32_t n) const { return (n == merged_[0]) | (n == merged_[1]) | (n == merged_[2]); }
    void setupNodes();
    void pushCandidate(uint32_t t);
    bool tryCollapse(uint32_t t);
    // Edge steps (edge id = 3 * triangle + corner: the edge from that corner to the next).
    struct EdgeChoice {
        uint32_t from = kNone, to = kNone;  // half-edge from -> to; to == kNone: full-edge into p
        uint32_t option = 0;                // its bit in the refused mask (evaluateEdge)
        Vec3 p{0.0f};
        float cost = INFINITY;
    };
    // Full-edge ways: Estimate (a key while the edge waits in the heap) or Exact (when it is popped).
    enum class FullEdge { Estimate, Exact };
    static constexpr uint32_t kNoKey = 0xFFFFFFFFu;  // a negative NaN: no key is ever that
    EdgeChoice evaluateEdge(uint32_t t, uint32_t i, uint32_t refused, FullEdge full_edge);
    void pushEdge(uint32_t t, uint32_t i, uint32_t refused);
    void enterEdge(uint32_t id, uint32_t bits, uint32_t refused);
    void pushEdgesAround(uint32_t node);
    bool tryEdge(uint32_t t, uint32_t i, uint32_t popped_bits);
    // Pops the heap's top edge entry: false for a stale one (its triangle died or its key was
    // superseded); a live one is returned with its key and has no entry until pushed again.
    bool popLiveEdge(uint32_t* id, uint32_t* bits) {
        const Candidate e = heap_.pop();
        *id = static_cast<uint32_t>(e);
        *bits = static_cast<uint32_t>(e >> 32);
        --edge_entries_[*id];
        if (!alive_[*id / 3] || *bits != edge_key_[*id]) {
            stale_keys_ -= stale_keys_ > 0;
            return false;
        }
        edge_key_[*id] = kNoKey;
        return true;
    }
    void tryTiedEdges(uint32_t id, uint32_t popped_bits);
    bool tryHalfEdge(uint32_t from, uint32_t to);
    bool tryFullEdge(uint32_t t, uint32_t i, const Vec3& p);
    void commitHalfEdge(uint32_t from, uint32_t to);
    float attributeCost(uint32_t from_vertex, uint32_t to_vertex, uint32_t from_node) const;
    void gatherPatch(uint32_t fans);
    bool normalsHold(const Vec3& p);
    bool ringIsOneCycle();
    bool groupWedgesByChart();
    uint32_t localWedge(uint32_t vertex, uint32_t vertex_node);
    uint32_t wedgeOf(uint32_t vertex) const { return vertex_wedge_[vertex]; }
    uint32_t findWedge(uint32_t i);
    void mergedInfluences(const uint32_t* corners, const uint32_t* nodes, uint32_t n, const Vec3& p, float* w,
                          uint16_t* joints, float* weights) const;
    void commit(const uint32_t* corners, const uint32_t* nodes, uint32_t n, const Vec3& p);
    void addNewVertices(const uint32_t* corners, const uint32_t* nodes, uint32_t n, const Vec3& p);
    void addBounds(CollapseRecord& rec);
    CollapseRecord beginRecord();
    void addRemapped(CollapseRecord& rec, uint32_t node, bool half_edge);
    void dropDeadFromRing();

    const Asset& asset_;
    const BindGraphMesh& bgm_;
    const MeshLodOptions& options_;
    MeshLod& out_;
    MemoryResource* scratch_;  // every array below lives there
    PoseQuadrics quadrics_;

    // Nodes: the welded source vertices, then one per new vertex.
    Scratch<Vec3> node_position_{scratch_};
    Scratch<uint8_t> node_free_{scratch_};
    Scratch<uint8_t> node_target_{scratch_};  // may receive a half-edge collapse (any manifold node)
    Scratch<uint8_t> node_boundary_{scratch_};  // on a boundary of the source (never of a new node)
    Scratch<uint32_t> node_vertex_count_{scratch_};  // vertices welded to the node (1: no seam can meet there)
    // A node's live triangles: fan_pool_[first, first + count) (count never exceeds the room
    // it started with; a new node gets exactly its own).
    struct Fan {
        uint32_t first, count;
    };
    Scratch<Fan> fan_{scratch_};
    Scratch<uint32_t> fan_pool_{scratch_};
    // Ring check scratch per node (stamped): an edge leaves it, one enters it, where it goes.
    struct RingLink {
        uint32_t out_stamp, in_stamp, next;
    };
    Scratch<RingLink> ring_link_{scratch_};
    uint32_t merged_[3] = {kNone, kNone, kNone};
    uint32_t node_stamp_ = 0;

    Scratch<uint32_t> tri_nodes_{scratch_};
    Scratch<uint8_t> alive_{scratch_};
    Scratch<uint32_t> creator_{scratch_};
    uint32_t stamp_ = 0;
    CandidateHeap heap_;
    // Lazy deletion: a triangle that dies keeps its key in the heap. Once these stale keys
    // are half the heap, they are dropped at once (cheaper than popping each).
    Scratch<uint8_t> in_heap_{scratch_};
    // Edge steps: per edge id, its heap entries and the key of the current one (a node's
    // quadric grows under a half-edge collapse, so an edge's key can change while it lives).
    Scratch<uint32_t> edge_entries_{scratch_}, edge_key_{scratch_};
    Scratch<uint8_t> edge_refused_{scratch_};  // options already refused (evaluateEdge's bits)
    // Per edge id: the parts of its cost that read only its two nodes' quadrics, their positions
    // and the edge's corner vertices, not the live fans (the current-surface term and the
    // border rules are read afresh each time). Valid while the sum of the two nodes' quadric
    // versions is the one stored (versions only grow, so an equal sum means both are unchanged).
    struct EdgeCostCache {
        float half[2];   // pairCostAt + attributeCost: a -> b, b -> a
        float full;      // the cheapest full-edge spot's pairCost (the first of equal ones)
        Vec3 full_p;     // that spot
        float full_estimate;  // pairCostBetween the two corners (FullEdge::Estimate)
        uint32_t version;
        uint8_t valid;   // bits: 1 half a -> b, 2 half b -> a, 4 full (evaluateEdge's option bits), 8 full_estimate
    };
    Scratch<EdgeCostCache> edge_cache_{scratch_};
    Scratch<uint32_t> quadric_version_{scratch_};  // per node: bumped when its quadric grows (absorb)
    // A ring edge of an added triangle is the same edge (nodes, corner vertices) as in the
    // triangle it replaced: its cached parts go with it, where this triangle is the one the
    // edge enters the heap from (pushEdge: the lower node first, or a boundary edge; else the
    // twin outside the patch holds them). The old entry is cold: a move is a cache miss.
    void moveEdgeCache(uint32_t old_t, uint32_t t, uint32_t i) {
        const uint32_t a = triNodes(t)[i], b = triNodes(t)[kNextCorner[i]];
        if (a < b || (node_boundary_[a] & node_boundary_[b]))
            edge_cache_[static_cast<size_t>(t) * 3 + i] = edge_cache_[static_cast<size_t>(old_t) * 3 + i];
    }
    bool edge_step_ = false;
    uint32_t triangles_left_ = 0;  // of the progressive level the records built so far
    size_t stale_keys_ = 0;
    bool heap_ready_ = false;  // false while the initial candidates are gathered (heapified at once)
    Scratch<uint32_t> patch_{scratch_}, degenerate_{scratch_}, remapped_{scratch_}, ring_{scratch_}, parents_{scratch_};
    Scratch<uint8_t> remapped_corner_{scratch_};  // per remapped triangle: its one merged corner
    // Per patch triangle: where it sits in the patch (remapped_slot_, degenerate_slot_), and its
    // bind-space cross product and its length (from the normal check, reused by the bounds).
    Scratch<uint32_t> remapped_slot_{scratch_}, degenerate_slot_{scratch_};
    Scratch<Vec3> patch_cross_{scratch_};
    Scratch<float> patch_cross_len_{scratch_};
    // Wedges of the merged vertices met in the patch (in the order met), grouped into
    // charts (union-find); skipped when every merged node has one vertex (one chart: t's
    // corners). Per vertex: its wedge index, valid while its stamp is the current one.
    bool single_chart_ = false;
    Scratch<uint32_t> wedge_vertex_{scratch_}, wedge_node_{scratch_}, wedge_parent_{scratch_};
    Scratch<uint32_t> wedge_root_{scratch_}, wedge_new_vertex_{scratch_};
    Scratch<uint32_t> vertex_wedge_{scratch_}, vertex_wedge_stamp_{scratch_};
    float area_epsilon_ = 0.0f;
    float inv_diag_ = 1.0f;  // the current-surface term's normalization (the diagonal is 1)
    float currentFanCost(uint32_t from, uint32_t to);
    // Per triangle (immutable once made): its bind-space unit normal and cross-product length in
    // the current-surface term's units, computed on first use (len < 0: not yet).
    struct TrianglePlane {
        Vec3 n;
        float len;
    };
    Scratch<TrianglePlane> plane_{scratch_};
    const TrianglePlane& planeOf(uint32_t t);
    // Live triangles holding both nodes (2 inside the mesh, 1 on a boundary edge).
    uint32_t trianglesOnEdge(uint32_t a, uint32_t b) const {
        const Fan f = fan_[a];
        uint32_t n = 0;
        for (uint32_t j = f.first; j < f.first + f.count; ++j) {
            const uint32_t* k = triNodes(fan_pool_[j]);
            n += (k[0] == b) | (k[1] == b) | (k[2] == b);
        }
        return n;
    }
    float cos_limit_ = 0.0f;
    uint32_t max_valence_ = 0;  // the edge step's cap: options_.max_valence, wider in the aggressive stage
    // The aggressive stage (aggressive_stage.hpp): started once the safe one has no collapse left.
    bool aggressive_ = false;
    Scratch<uint8_t> node_material_border_{scratch_};  // on a material border (moves along it, aggressive)
    Scratch<uint8_t> node_weight_seam_{scratch_};      // its wedges differ in weights
    Scratch<uint8_t> eligible_source_{scratch_};       // per source vertex (the eligibility rule)
    Scratch<uint32_t> new_wedges_{scratch_};  // half-edge, aggressive: moved wedges that get a copy at the kept end
    uint32_t half_to_vertex_ = 0;              // half-edge: a wedge of the kept end (its weights)
    void startAggressiveStage();
    // The near-tie rule (near_tie_rule.hpp): the tied edges popped together, and the scratch of
    // one way's patch positions in every pose.
    double stepSurfaceError(uint32_t t, uint32_t i, const EdgeChoice& c);
    Scratch<uint32_t> ties_{scratch_};
    Scratch<Vec3> tie_removed_{scratch_}, tie_added_{scratch_}, tie_poses_{scratch_};
    void removeComponents(uint32_t floor, uint32_t max_records);
    void removeComponent(const ComponentPlan& plan, const ComponentRemoval& c);
    bool onMaterialBorder(uint32_t from, uint32_t to) const;
};

void CollapseBuilder::setupNodes() {
    const SkinnedMesh& mesh = asset_.mesh;
    const uint32_t nw = bgm_.weldedCount();
    eligible_source_.assign(mesh.vertexCount(), 0);
    Scratch<uint8_t>& eligible_source = eligible_source_;
    sourceEligibility(mesh, asset_.skeleton.jointCount(), options_.eligibility, options_.tau, eligible_source.data());
    node_position_.assign(bgm_.positions.begin(), bgm_.positions.end());
    node_free_.assign(nw, 0);
    node_target_.assign(nw, 0);
    node_boundary_.assign(nw, 0);
    node_material_border_.assign(nw, 0);
    node_weight_seam_.assign(nw, 0);
    node_vertex_count_.resize(nw);
    quadric_version_.assign(nw, 0);
    MeshLodStats& st = out_.stats;
    for (uint32_t w = 0; w < nw; ++w) {
        node_vertex_count_[w] = bgm_.wedge_first[w + 1] - bgm_.wedge_first[w];
        bool eligible = true;
        for (uint32_t k = bgm_.wedge_first[w]; k < bgm_.wedge_first[w + 1]; ++k) eligible &= eligible_source[bgm_.wedges[k]] != 0;
        // Seams may merge (one new wedge per chart) unless their wedges differ in weights,
        // which would tear the seam open under animation.
        uint8_t blocking = bgm_.vertex_flags[w] & static_cast<uint8_t>(~kVertexSeam);
        if (options_.lock_seams) blocking |= bgm_.vertex_flags[w] & kVertexSeam;
        // Edge steps move a boundary vertex along its boundary (boundary_quadrics.hpp).
        node_boundary_[w] = (bgm_.vertex_flags[w] & kVertexBoundary) != 0;
        if (edge_step_) blocking &= static_cast<uint8_t>(~kVertexBoundary);
        const size_t w0 = static_cast<size_t>(bgm_.wedges[bgm_.wedge_first[w]]) * kMaxInfluences;
        for (uint32_t k = bgm_.wedge_first[w] + 1; k < bgm_.wedge_first[w + 1]; ++k) {
            const size_t wk = static_cast<size_t>(bgm_.wedges[k]) * kMaxInfluences;
            if (std::memcmp(&mesh.joints[w0], &mesh.joints[wk], sizeof(uint16_t) * kMaxInfluences) != 0 ||
                std::memcmp(&mesh.weights[w0], &mesh.weights[wk], sizeof(float) * kMaxInfluences) != 0) {
                blocking |= kVertexSeam;
                node_weight_seam_[w] = 1;
            }
        }
        node_material_border_[w] = (bgm_.vertex_flags[w] & kVertexMaterialBorder) != 0;
        node_target_[w] = (bgm_.vertex_flags[w] & kVertexNonManifold) == 0;
        if (!eligible) ++st.locked_by_rule;
        else if (blocking) ++st.locked_by_topology;
        else node_free_[w] = 1;
        st.eligible_vertices += node_free_[w];
    }
    fan_.resize(nw);
    for (uint32_t w = 0; w < nw; ++w) fan_[w] = {bgm_.fan_first[w], bgm_.fan_first[w + 1] - bgm_.fan_first[w]};
    fan_pool_.assign(bgm_.fan.begin(), bgm_.fan.end());

    Vec3 lo(INFINITY), hi(-INFINITY);
    for (const Vec3& p : bgm_.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const float diag = glm::length(hi - lo);
    area_epsilon_ = 1e-10f * diag * diag;
    inv_diag_ = diag > 0.0f ? 1.0f / diag : 1.0f;
    cos_limit_ = std::cos(options_.max_normal_change_degrees * kPi / 180.0f);
    max_valence_ = options_.max_valence;
}

void CollapseBuilder::mergedInfluences(const uint32_t* corners, const uint32_t* nodes, uint32_t n, const Vec3& p,
                                       float* w, uint16_t* joints, float* weights) const {
    Vec3 src[3];
    for (uint32_t i = 0; i < n; ++i) src[i] = node_position_[nodes[i]];
    powerWeights(p, src, n, w);
    const SkinnedMesh& v = out_.vertices;
    const uint16_t* sj[3];
    const float* sw[3];
    for (uint32_t i = 0; i < n; ++i) {
        sj[i] = &v.joints[static_cast<size_t>(corners[i]) * kMaxInfluences];
        sw[i] = &v.weights[static_cast<size_t>(corners[i]) * kMaxInfluences];
    }
    blendInfluences(sj, sw, w, n, options_.max_influences, joints, weights);
}

void CollapseBuilder::pushCandidate(uint32_t t) {
    const uint32_t* n = triNodes(t);
    const uint32_t a = n[0], b = n[1], d = n[2];
    if (!(node_free_[a] & node_free_[b] & node_free_[d])) return;
    // The new vertex would get fan(a) + fan(b) + fan(c) - 9 neighbours: skip hopeless candidates.
    if (options_.max_valence && fan_[a].count + fan_[b].count + fan_[d].count > options_.max_valence + 9) {
        ++out_.stats.refused_valence;
        return;
    }
    float key;
    if (options_.cost == CollapseCost::Compactness) {
        key = compactness(node_position_[a], node_position_[b], node_position_[d]);
    } else {
        const Vec3 p = (node_position_[a] + node_position_[b] + node_position_[d]) / 3.0f;
        float w[3], weights[kMaxInfluences];
        uint16_t joints[kMaxInfluences];
        mergedInfluences(tri(t), n, 3, p, w, joints, weights);
        key = quadrics_.mergeCost(n, 3, p, joints, weights);
    }
    uint32_t bits;
    key = key > 0.0f ? key : 0.0f;  // also maps NaN to 0
    std::memcpy(&bits, &key, sizeof bits);
    const Candidate c = static_cast<uint64_t>(bits) << 32 | t;
    in_heap_[t] = 1;
    if (heap_ready_) heap_.push(c);
    else heap_.pushUnordered(c);
}

// Every remapped triangle (x, y, z) with x merged adds the directed edge y -> z around the
// new vertex; the result is manifold iff these edges form exactly one cycle of length >= 3.
bool CollapseBuilder::ringIsOneCycle() {
    ++node_stamp_;
    ring_.clear();
    for (size_t i = 0; i < remapped_.size(); ++i) {
        const uint32_t* k = triNodes(remapped_[i]);
        const uint32_t m = remapped_corner_[i];
        const uint32_t y = k[kNextCorner[m]], z = k[kPrevCorner[m]];
        if (ring_link_[y].out_stamp == node_stamp_ || ring_link_[z].in_stamp == node_stamp_) return false;
        ring_link_[y].out_stamp = ring_link_[z].in_stamp = node_stamp_;
        ring_link_[y].next = z;
        ring_.push_back(y);
    }
    if (ring_.size() < 3) return false;
    uint32_t cur = ring_[0];
    size_t steps = 0;
    do {
        if (ring_link_[cur].out_stamp != node_stamp_ || ++steps > ring_.size()) return false;
        cur = ring_link_[cur].next;
    } while (cur != ring_[0]);
    return steps == ring_.size();
}

uint32_t CollapseBuilder::localWedge(uint32_t vertex, uint32_t vertex_node) {
    if (vertex_wedge_stamp_[vertex] == stamp_) return vertex_wedge_[vertex];
    const uint32_t l = static_cast<uint32_t>(wedge_vertex_.size());
    vertex_wedge_stamp_[vertex] = stamp_;
    vertex_wedge_[vertex] = l;
    wedge_vertex_.push_back(vertex);
    wedge_node_.push_back(vertex_node);
    wedge_parent_.push_back(l);
    return l;
}

uint32_t CollapseBuilder::findWedge(uint32_t i) {
    while (wedge_parent_[i] != i) i = wedge_parent_[i] = wedge_parent_[wedge_parent_[i]];
    return i;
}

// Charts around the new vertex: t's three corner wedges are one chart, and so are the two
// merged corners of each removed edge neighbour. Refused when one chart would join two
// wedges of the same vertex whose normal or uv differ (that would erase a seam).
bool CollapseBuilder::groupWedgesByChart() {
    wedge_vertex_.clear();
    wedge_node_.clear();
    wedge_parent_.clear();
    for (uint32_t u : degenerate_) {
        const uint32_t* k = tri(u);
        const uint32_t* kn = triNodes(u);
        uint32_t first = kNone;
        for (uint32_t i = 0; i < 3; ++i) {
            if (!isMerged(kn[i])) continue;
            const uint32_t l = localWedge(k[i], kn[i]);
            if (first == kNone) first = l;
            else wedge_parent_[findWedge(l)] = findWedge(first);
        }
    }
    for (size_t r = 0; r < remapped_.size(); ++r) {
        const uint32_t m = remapped_corner_[r];
        localWedge(tri(remapped_[r])[m], triNodes(remapped_[r])[m]);
    }
    const uint32_t nw = static_cast<uint32_t>(wedge_vertex_.size());
    wedge_root_.resize(nw);
    for (uint32_t i = 0; i < nw; ++i) wedge_root_[i] = findWedge(i);
    const SkinnedMesh& v = out_.vertices;
    for (uint32_t i = 0; i < nw; ++i)
        for (uint32_t j = i + 1; j < nw; ++j) {
            const uint32_t a = wedge_vertex_[i], b = wedge_vertex_[j];
            if (wedge_node_[i] != wedge_node_[j] || wedge_root_[i] != wedge_root_[j]) continue;
            if ((v.hasNormals() && std::memcmp(&v.normals[a], &v.normals[b], sizeof(Vec3)) != 0) ||
                (v.hasUv0() && std::memcmp(&v.uv0[a], &v.uv0[b], sizeof(Vec2)) != 0))
                return false;
        }
    return true;
}

// The patch: the fans of merged_[0 .. fans), each without the triangles of an earlier one
// (a node's fan holds exactly the live triangles that use it). Triangles with two or more
// merged corners are removed (degenerate_); those with one are rebuilt around the new (or
// kept) vertex (remapped_). Written to both lists, kept by the count (no branch).
void CollapseBuilder::gatherPatch(uint32_t fans) {
    size_t room = 0;
    for (uint32_t k = 0; k < fans; ++k) room += fan_[merged_[k]].count;
    patch_.resize(room);
    uint32_t* patch = patch_.data();
    size_t np = 0;
    const uint32_t na = merged_[0], nb = merged_[1];
    const Fan fa = fan_[na];
    for (uint32_t f = fa.first; f < fa.first + fa.count; ++f) patch[np++] = fan_pool_[f];
    if (fans > 1) {
        const Fan fb = fan_[nb];
        for (uint32_t f = fb.first; f < fb.first + fb.count; ++f) {
            const uint32_t u = fan_pool_[f];
            const uint32_t* ku = triNodes(u);
            patch[np] = u;
            np += (ku[0] != na) & (ku[1] != na) & (ku[2] != na);
        }
    }
    if (fans > 2) {
        const Fan fc = fan_[merged_[2]];
        for (uint32_t f = fc.first; f < fc.first + fc.count; ++f) {
            const uint32_t u = fan_pool_[f];
            const uint32_t* ku = triNodes(u);
            patch[np] = u;
            np += (ku[0] != na) & (ku[1] != na) & (ku[2] != na) & (ku[0] != nb) & (ku[1] != nb) & (ku[2] != nb);
        }
    }
    patch_.resize(np);
    degenerate_.resize(np);
    remapped_.resize(np);
    remapped_corner_.resize(np);
    remapped_slot_.resize(np);
    degenerate_slot_.resize(np);
    size_t nd = 0, nr = 0;
    for (uint32_t i = 0; i < np; ++i) {
        const uint32_t u = patch[i];
        const uint32_t* ku = triNodes(u);
        const uint32_t m0 = isMerged(ku[0]), m1 = isMerged(ku[1]), m2 = isMerged(ku[2]);
        const uint32_t hits = m0 + m1 + m2;
        degenerate_[nd] = u;
        degenerate_slot_[nd] = i;
        remapped_[nr] = u;
        remapped_slot_[nr] = i;
        remapped_corner_[nr] = static_cast<uint8_t>((m0 ^ 1u) * (2u - m1));  // the first merged corner
        nd += hits >= 2;
        nr += hits < 2;
    }
    degenerate_.resize(nd);
    remapped_.resize(nr);
    remapped_corner_.resize(nr);
    degenerate_slot_.resize(nd);
}

// Every remapped triangle, its merged corner moved to p: refused when one would get (near)
// zero area or turn its normal past the limit. Keeps the bind-space cross products for the bounds.
bool CollapseBuilder::normalsHold(const Vec3& p) {
    const size_t nr = remapped_.size();
    patch_cross_.resize(patch_.size());
    patch_cross_len_.resize(patch_.size());
    for (size_t i = 0; i < nr; ++i) {
        const uint32_t* ku = triNodes(remapped_[i]);
        const Vec3* q[3] = {&node_position_[ku[0]], &node_position_[ku[1]], &node_position_[ku[2]]};
        const Vec3* r[3] = {q[0], q[1], q[2]};
        r[remapped_corner_[i]] = &p;
        const Vec3 before = glm::cross(*q[1] - *q[0], *q[2] - *q[0]);
        const Vec3 after = glm::cross(*r[1] - *r[0], *r[2] - *r[0]);
        const float len_after = glm::length(after);
        if (!(len_after > area_epsilon_)) {
            ++out_.stats.refused_area;
            return false;
        }
        const float len_before = glm::length(before);
        patch_cross_[remapped_slot_[i]] = before;
        patch_cross_len_[remapped_slot_[i]] = len_before;
        if (len_before > area_epsilon_ && glm::dot(before, after) < cos_limit_ * len_before * len_after) {
            ++out_.stats.refused_normal;
            return false;
        }
    }
    return true;
}

bool CollapseBuilder::tryCollapse(uint32_t t) {
    const uint32_t* kt = triNodes(t);
    const uint32_t na = kt[0], nb = kt[1], nc = kt[2];
    ++stamp_;
    merged_[0] = na;
    merged_[1] = nb;
    merged_[2] = nc;
    gatherPatch(3);
    const size_t nd = degenerate_.size(), nr = remapped_.size();
    if (options_.max_valence && nr > options_.max_valence) {
        ++out_.stats.refused_valence;
        return false;
    }
    if (nd != 4 || !ringIsOneCycle()) {
        ++out_.stats.refused_topology;
        return false;
    }
    single_chart_ = node_vertex_count_[na] == 1 && node_vertex_count_[nb] == 1 && node_vertex_count_[nc] == 1;
    if (!single_chart_ && !groupWedgesByChart()) {
        ++out_.stats.refused_seam;
        return false;
    }
    const Vec3 p = (node_position_[na] + node_position_[nb] + node_position_[nc]) / 3.0f;
    if (!normalsHold(p)) return false;
    const uint32_t corners[3] = {tri(t)[0], tri(t)[1], tri(t)[2]};
    const uint32_t nodes[3] = {na, nb, nc};
    commit(corners, nodes, 3, p);
    for (uint32_t i = 0; i < out_.records.back().added_count; ++i) pushCandidate(out_.records.back().added_first + i);
    return true;
}

// The new vertex: barycenter and Power-Skinned weights (shared by every wedge: the merged
// vertices' wedges agree on weights), normal and uv blended with the same W per chart.
// One wedge per chart, created in the order the remapped triangles meet the charts.
void CollapseBuilder::addNewVertices(const uint32_t* corners, const uint32_t* nodes, uint32_t n, const Vec3& p) {
    SkinnedMesh& v = out_.vertices;
    const uint32_t new_node = static_cast<uint32_t>(node_position_.size());
    float w[3], weights[kMaxInfluences];
    uint16_t joints[kMaxInfluences];
    mergedInfluences(corners, nodes, n, p, w, joints, weights);
    const auto addWedge = [&](float share, const Vec3& normal, const Vec2& uv, uint32_t fallback) {
        v.positions.push_back(p);
        if (v.hasNormals()) {
            const float len = glm::length(normal);
            v.normals.push_back(len > 0.0f ? normal / len : v.normals[fallback]);
        }
        if (v.hasUv0()) v.uv0.push_back(share > 0.0f ? uv / share : v.uv0[fallback]);
        v.joints.insert(v.joints.end(), joints, joints + kMaxInfluences);
        v.weights.insert(v.weights.end(), weights, weights + kMaxInfluences);
        out_.welded_of_vertex.push_back(new_node);
        vertex_wedge_.push_back(0);
        vertex_wedge_stamp_.push_back(0);
        if (options_.cost == CollapseCost::PoseQuadric) quadrics_.addVertex(p, joints, weights);
    };
    if (single_chart_) {  // each merged node's one vertex is t's corner
        float share = 0.0f;
        Vec3 normal(0.0f);
        Vec2 uv(0.0f);
        for (uint32_t m = 0; m < n; ++m) {
            share += w[m];
            if (v.hasNormals()) normal += v.normals[corners[m]] * w[m];
            if (v.hasUv0()) uv += v.uv0[corners[m]] * w[m];
        }
        addWedge(share, normal, uv, tri(remapped_[0])[remapped_corner_[0]]);
        return;
    }
    wedge_new_vertex_.assign(wedge_vertex_.size(), kNone);
    for (size_t r = 0; r < remapped_.size(); ++r) {
        const uint32_t corner = tri(remapped_[r])[remapped_corner_[r]];
        const uint32_t root = wedge_root_[wedgeOf(corner)];
        if (wedge_new_vertex_[root] != kNone) continue;
        wedge_new_vertex_[root] = v.vertexCount();
        // Members of this chart: at most one attribute set per merged vertex.
        // One pass finds each merged node's first wedge in the chart; summed in node order.
        uint32_t member[3] = {kNone, kNone, kNone};
        const uint32_t nw = static_cast<uint32_t>(wedge_vertex_.size());
        for (uint32_t l = 0; l < nw; ++l) {
            if (wedge_root_[l] != root) continue;
            const uint32_t m = wedge_node_[l] == nodes[0] ? 0 : wedge_node_[l] == nodes[1] ? 1 : 2;  // < n
            if (member[m] == kNone) member[m] = wedge_vertex_[l];
        }
        float share = 0.0f;
        Vec3 normal(0.0f);
        Vec2 uv(0.0f);
        for (uint32_t m = 0; m < n; ++m) {
            if (member[m] == kNone) continue;
            share += w[m];
            if (v.hasNormals()) normal += v.normals[member[m]] * w[m];
            if (v.hasUv0()) uv += v.uv0[member[m]] * w[m];
        }
        addWedge(share, normal, uv, corner);
    }
}

// Bounds of the patch for view-dependent selection; also retires the patch triangles.
void CollapseBuilder::addBounds(CollapseRecord& rec) {
    RecordBounds bounds;
    Vec3 normal_sum(0.0f), centroid(0.0f);
    const size_t np = patch_.size();
    for (const uint32_t i : degenerate_slot_) {  // the remapped ones are known from the normal check
        const uint32_t* k = triNodes(patch_[i]);
        const Vec3 &q0 = node_position_[k[0]], &q1 = node_position_[k[1]], &q2 = node_position_[k[2]];
        patch_cross_[i] = glm::cross(q1 - q0, q2 - q0);
        patch_cross_len_[i] = glm::length(patch_cross_[i]);
    }
    out_.removed_triangles.insert(out_.removed_triangles.end(), patch_.begin(), patch_.end());
    for (size_t i = 0; i < np; ++i) {
        const uint32_t u = patch_[i];
        alive_[u] = 0;
        stale_keys_ += in_heap_[u];
        if (edge_step_)
            for (uint32_t j = 0; j < 3; ++j) stale_keys_ += edge_entries_[static_cast<size_t>(u) * 3 + j];
        const uint32_t c = creator_[u];
        if (c != kNone && std::find(parents_.begin() + rec.parents_first, parents_.end(), c) == parents_.end())
            parents_.push_back(c);
        // References, not copies: copied Vec3s go through the stack and stall on reload.
        const uint32_t* k = triNodes(u);
        const Vec3 &q0 = node_position_[k[0]], &q1 = node_position_[k[1]], &q2 = node_position_[k[2]];
        normal_sum += patch_cross_[i];
        centroid += q0 + q1 + q2;
    }
    rec.parents_count = static_cast<uint32_t>(parents_.size()) - rec.parents_first;
    bounds.center = centroid / (3.0f * static_cast<float>(np));
    const float axis_len = glm::length(normal_sum);
    float min_cos = 1.0f, radius2 = 0.0f;
    // The patch's nodes, each met at least once: the removed triangles' corners (the merged
    // nodes and those opposite them) and the ring (the remapped triangles' other corners).
    const auto reach = [&](uint32_t node) {
        const Vec3& q = node_position_[node];
        radius2 = std::max(radius2, glm::dot(q - bounds.center, q - bounds.center));
    };
    for (const uint32_t u : degenerate_)
        for (uint32_t j = 0; j < 3; ++j) reach(triNodes(u)[j]);
    for (const uint32_t y : ring_) reach(y);
    for (size_t i = 0; i < np; ++i) {
        const Vec3& n = patch_cross_[i];
        const float len = patch_cross_len_[i];
        if (len > 0.0f && axis_len > 0.0f) min_cos = std::min(min_cos, glm::dot(n, normal_sum) / (len * axis_len));
    }
    bounds.radius = std::sqrt(radius2);
    if (axis_len > 0.0f && min_cos > 0.0f) {
        bounds.cone_axis = normal_sum / axis_len;
        bounds.cone_sin = std::sqrt(std::max(0.0f, 1.0f - min_cos * min_cos));
    }
    out_.bounds.push_back(bounds);
}

// A record over the gathered patch: removed triangles, bounds, parents (added ones follow).
CollapseRecord CollapseBuilder::beginRecord() {
    CollapseRecord rec;
    rec.vertex_first = out_.vertices.vertexCount();
    rec.removed_first = static_cast<uint32_t>(out_.removed_triangles.size());
    rec.removed_count = static_cast<uint32_t>(patch_.size());
    rec.added_first = out_.totalTriangleCount();
    rec.added_count = static_cast<uint32_t>(remapped_.size());
    rec.parents_first = static_cast<uint32_t>(parents_.size());
    addBounds(rec);
    return rec;
}

// Added triangles: the patch rebuilt around `node` (grown once, then filled). The merged
// corner takes the new vertex of its chart, or (half-edge) the kept end's wedge it maps to.
void CollapseBuilder::addRemapped(CollapseRecord& rec, uint32_t node, bool half_edge) {
    const uint32_t record = out_.recordCount();
    const size_t na = remapped_.size(), first_added = rec.added_first;
    out_.triangles.resize((first_added + na) * 3);
    tri_nodes_.resize((first_added + na) * 3);
    out_.triangle_material.resize(first_added + na);
    alive_.resize(first_added + na, 1);
    in_heap_.resize(first_added + na, 0);
    creator_.resize(first_added + na, record);
    if (edge_step_) {
        edge_entries_.resize((first_added + na) * 3, 0);
        edge_key_.resize((first_added + na) * 3, kNoKey);
        edge_refused_.resize((first_added + na) * 3, 0);
        edge_cache_.resize((first_added + na) * 3, EdgeCostCache{{0.0f, 0.0f}, 0.0f, Vec3(0.0f), 0.0f, 0, 0});
        plane_.resize(first_added + na, TrianglePlane{Vec3(0.0f), -1.0f});
    }
    uint32_t* added = &out_.triangles[first_added * 3];
    uint32_t* added_nodes = &tri_nodes_[first_added * 3];
    uint32_t* added_material = &out_.triangle_material[first_added];
    for (size_t r = 0; r < na; ++r) {
        const uint32_t u = remapped_[r];
        const uint32_t m = remapped_corner_[r];
        const uint32_t* k = tri(u);
        const uint32_t* kn = triNodes(u);
        for (uint32_t j = 0; j < 3; ++j) {
            added[r * 3 + j] = k[j];
            added_nodes[r * 3 + j] = kn[j];
        }
        added[r * 3 + m] = half_edge       ? vertex_wedge_[k[m]]
                           : single_chart_ ? rec.vertex_first
                                           : wedge_new_vertex_[wedge_root_[wedgeOf(k[m])]];
        added_nodes[r * 3 + m] = node;
        added_material[r] = out_.triangle_material[u];
    }
    out_.records.push_back(rec);
    triangles_left_ -= rec.removed_count - rec.added_count;
}

// Fans: ring nodes drop their dead triangles (before they take the new ones: never grow).
void CollapseBuilder::dropDeadFromRing() {
    for (uint32_t y : ring_) {
        uint32_t* f = &fan_pool_[fan_[y].first];
        const uint32_t count = fan_[y].count;
        uint32_t kept = 0;
        for (uint32_t i = 0; i < count; ++i) {
            const uint32_t u = f[i];
            f[kept] = u;
            kept += alive_[u];
        }
        fan_[y].count = kept;
    }
}

// The `n` merged nodes (their corners in the collapsed triangle or edge) become one new node at p.
void CollapseBuilder::commit(const uint32_t* corners, const uint32_t* nodes, uint32_t n, const Vec3& p) {
    SkinnedMesh& v = out_.vertices;
    const uint32_t record = out_.recordCount();
    const uint32_t new_node = static_cast<uint32_t>(node_position_.size());
    const uint32_t vertex_first = v.vertexCount();
    addNewVertices(corners, nodes, n, p);
    CollapseRecord rec = beginRecord();
    rec.vertex_first = vertex_first;
    rec.vertex_count = v.vertexCount() - vertex_first;
    addRemapped(rec, new_node, false);
    dropDeadFromRing();
    node_position_.push_back(p);
    node_free_.push_back(1);
    node_target_.push_back(1);
    node_boundary_.push_back(0);
    node_material_border_.push_back(0);
    node_weight_seam_.push_back(0);  // every wedge of a new vertex has its weights
    node_vertex_count_.push_back(rec.vertex_count);
    quadric_version_.push_back(0);
    fan_.push_back({static_cast<uint32_t>(fan_pool_.size()), rec.added_count});
    for (uint32_t i = 0; i < rec.added_count; ++i) {
        const uint32_t nt = rec.added_first + i;
        fan_pool_.push_back(nt);
        // Its two ring corners (the third is the new node); each fan takes nt in nt order.
        const uint32_t m = remapped_corner_[i];
        for (const uint32_t y : {triNodes(nt)[kNextCorner[m]], triNodes(nt)[kPrevCorner[m]]})
            fan_pool_[fan_[y].first + fan_[y].count++] = nt;
    }
    for (uint32_t m = 0; m < n; ++m) {
        out_.node_successor[nodes[m]] = new_node;
        out_.node_merge_record[nodes[m]] = record;
    }
    out_.node_successor.push_back(kNoRecord);
    out_.node_merge_record.push_back(kNoRecord);
    if (options_.cost == CollapseCost::PoseQuadric) quadrics_.addMergedNode(new_node, nodes, n);
}

// `from` onto `to`: from's fan is removed, rebuilt around `to` with to's wedges (vertex_wedge_
// maps each of from's wedges to one of to's); to keeps its place and takes from's quadric.
void CollapseBuilder::commitHalfEdge(uint32_t from, uint32_t to) {
    const uint32_t record = out_.recordCount();
    CollapseRecord rec = beginRecord();
    // Aggressive stage: the moved wedges that met no wedge of `to` get one there (tryHalfEdge
    // gave them the ids from vertex_first on): to's position and weights, their own attributes.
    SkinnedMesh& v = out_.vertices;
    for (const uint32_t vf : new_wedges_) {
        const size_t s = static_cast<size_t>(half_to_vertex_) * kMaxInfluences;
        v.positions.push_back(v.positions[half_to_vertex_]);
        if (v.hasNormals()) v.normals.push_back(v.normals[vf]);
        if (v.hasUv0()) v.uv0.push_back(v.uv0[vf]);
        for (uint32_t k = 0; k < kMaxInfluences; ++k) {
            v.joints.push_back(v.joints[s + k]);
            v.weights.push_back(v.weights[s + k]);
        }
        out_.welded_of_vertex.push_back(to);
        vertex_wedge_.push_back(0);
        vertex_wedge_stamp_.push_back(0);
        // Its skinned positions for later half-edge costs (the pose quadrics' vertex ids follow the mesh's).
        if (options_.cost == CollapseCost::PoseQuadric)
            quadrics_.addVertex(v.positions[half_to_vertex_], &v.joints[s], &v.weights[s]);
    }
    rec.vertex_count = static_cast<uint32_t>(new_wedges_.size());
    node_vertex_count_[to] += rec.vertex_count;
    addRemapped(rec, to, true);
    dropDeadFromRing();
    // to's fan: its live triangles, then the added ones, moved to the end of the pool (it grows).
    const Fan old = fan_[to];
    const uint32_t first = static_cast<uint32_t>(fan_pool_.size());
    for (uint32_t f = old.first; f < old.first + old.count; ++f)
        if (alive_[fan_pool_[f]]) fan_pool_.push_back(fan_pool_[f]);
    for (uint32_t i = 0; i < rec.added_count; ++i) fan_pool_.push_back(rec.added_first + i);
    fan_[to] = {first, static_cast<uint32_t>(fan_pool_.size()) - first};
    for (uint32_t i = 0; i < rec.added_count; ++i) {
        const uint32_t nt = rec.added_first + i;
        const uint32_t m = remapped_corner_[i];
        for (const uint32_t y : {triNodes(nt)[kNextCorner[m]], triNodes(nt)[kPrevCorner[m]]})
            fan_pool_[fan_[y].first + fan_[y].count++] = nt;
    }
    fan_[from].count = 0;
    node_free_[from] = 0;
    out_.node_successor[from] = to;
    out_.node_merge_record[from] = record;
    quadrics_.absorb(to, from);
    ++quadric_version_[to];
}

// ---- Edge steps ----------------------------------------------------------------------------

// A material-border vertex moves only along its border: the edge's two triangles have
// different materials, and `from` touches exactly two (a corner of three stays).
bool CollapseBuilder::onMaterialBorder(uint32_t from, uint32_t to) const {
    const Fan f = fan_[from];
    uint32_t first = kNone, second = kNone, on_edge[2] = {kNone, kNone}, n = 0;
    for (uint32_t j = f.first; j < f.first + f.count; ++j) {
        const uint32_t u = fan_pool_[j];
        const uint32_t m = bgm_.range_material_key[out_.triangle_material[u]];
        if (first == kNone || m == first) first = m;
        else if (second == kNone || m == second) second = m;
        else return false;
        const uint32_t* k = triNodes(u);
        if (((k[0] == to) | (k[1] == to) | (k[2] == to)) && n < 2) on_edge[n++] = m;
    }
    return n == 2 && on_edge[0] != on_edge[1];
}

// The safe stage is done: relax its rules (aggressive_stage.hpp) and offer every live edge again.
void CollapseBuilder::startAggressiveStage() {
    aggressive_ = true;
    out_.safe_record_count = out_.recordCount();
    cos_limit_ = std::cos(aggressiveNormalDegrees(options_.max_normal_change_degrees) * kPi / 180.0f);
    max_valence_ = aggressiveValence(options_.max_valence);
    const uint32_t nw = bgm_.weldedCount();
    for (uint32_t w = 0; w < nw; ++w) {
        if (node_free_[w] || !node_target_[w] || out_.node_merge_record[w] != kNoRecord) continue;
        // Free now: eligible vertices held only by a material border or a seam of differing weights.
        const uint8_t held = bgm_.vertex_flags[w] & static_cast<uint8_t>(~(kVertexBoundary | kVertexSeam | kVertexMaterialBorder));
        if (held || options_.lock_seams) continue;
        bool eligible = true;
        for (uint32_t k = bgm_.wedge_first[w]; k < bgm_.wedge_first[w + 1]; ++k) eligible &= eligible_source_[bgm_.wedges[k]] != 0;
        node_free_[w] = eligible;
    }
    // The heap is empty (the safe stage ran dry): every live edge enters afresh, no way refused.
    std::fill(edge_key_.begin(), edge_key_.end(), kNoKey);
    std::fill(edge_entries_.begin(), edge_entries_.end(), 0u);
    stale_keys_ = 0;
    const uint32_t nt = out_.totalTriangleCount();
    for (uint32_t t = 0; t < nt; ++t)
        if (alive_[t])
            for (uint32_t i = 0; i < 3; ++i) pushEdge(t, i, 0);
}


// The aggressive stage ran dry above the floor: whole pieces go, one record each (removed
// triangles, none added), until the floor is reached; their nodes stand for the nearest node
// of the largest piece (the measured level error follows node_successor there).
void CollapseBuilder::removeComponents(uint32_t floor, uint32_t max_records) {
    Scratch<uint32_t> live(scratch_);
    const uint32_t nt = out_.totalTriangleCount();
    for (uint32_t t = 0; t < nt; ++t)
        if (alive_[t]) live.push_back(t);
    ComponentPlan plan(scratch_);
    planComponentRemovals(live, tri_nodes_.data(), node_position_.data(), static_cast<uint32_t>(node_position_.size()),
                          plan);
    // Cheapest first, skipping a piece that would pass the floor; if none fits, the smallest
    // remaining piece goes (the floor is passed by less than its size).
    Scratch<uint8_t> done(plan.removals.size(), 0, scratch_);
    for (size_t i = 0; i < plan.removals.size(); ++i) {
        if (triangles_left_ <= floor || out_.recordCount() >= max_records) return;
        if (triangles_left_ - plan.removals[i].count < floor) continue;
        removeComponent(plan, plan.removals[i]);
        done[i] = 1;
    }
    size_t smallest = plan.removals.size();
    for (size_t i = 0; i < plan.removals.size(); ++i)
        if (!done[i] && (smallest == plan.removals.size() || plan.removals[i].count < plan.removals[smallest].count))
            smallest = i;
    if (smallest < plan.removals.size() && triangles_left_ > floor && out_.recordCount() < max_records)
        removeComponent(plan, plan.removals[smallest]);
}

void CollapseBuilder::removeComponent(const ComponentPlan& plan, const ComponentRemoval& c) {
    const uint32_t record = out_.recordCount();
    patch_.assign(plan.triangles.begin() + c.first, plan.triangles.begin() + c.first + c.count);
    degenerate_.assign(patch_.begin(), patch_.end());
    degenerate_slot_.resize(patch_.size());
    for (uint32_t i = 0; i < c.count; ++i) degenerate_slot_[i] = i;
    remapped_.clear();
    remapped_corner_.clear();
    remapped_slot_.clear();
    ring_.clear();
    patch_cross_.resize(patch_.size());
    patch_cross_len_.resize(patch_.size());
    CollapseRecord rec = beginRecord();
    addRemapped(rec, c.representative, true);
    for (const uint32_t u : patch_)
        for (uint32_t j = 0; j < 3; ++j) {
            const uint32_t n = triNodes(u)[j];
            if (out_.node_merge_record[n] != kNoRecord) continue;  // met already (or merged before)
            out_.node_successor[n] = c.representative;
            out_.node_merge_record[n] = record;
            fan_[n].count = 0;
            node_free_[n] = 0;
            node_target_[n] = 0;
        }
    ++out_.stats.removed_components;
}

// Attribute terms of a half-edge collapse (in the spirit of Garland & Heckbert's extended
// quadrics and meshoptimizer's attribute-aware simplifier): the moved vertex's normal and uv
// are replaced by the kept end's, weighted by the area around it and the number of poses so
// they add to the summed pose quadric in its units (normalized: the model's diagonal is 1).
// Small weights: the geometric (pose-space) error leads, the attributes break near-ties.
constexpr float kNormalWeight = 1e-4f;
constexpr float kUvWeight = 1e-4f;

float CollapseBuilder::attributeCost(uint32_t from_vertex, uint32_t to_vertex, uint32_t from_node) const {
    const SkinnedMesh& v = out_.vertices;
    float d = 0.0f;
    if (v.hasNormals()) {
        const Vec3 dn = v.normals[from_vertex] - v.normals[to_vertex];
        d += kNormalWeight * glm::dot(dn, dn);
    }
    if (v.hasUv0()) {
        const Vec2 du = v.uv0[from_vertex] - v.uv0[to_vertex];
        d += kUvWeight * glm::dot(du, du);
    }
    return d * quadrics_.bindArea(from_node) * static_cast<float>(quadrics_.poseCount());
}

// The current surface's term of a half-edge (Lindstrom & Turk's memoryless error, beside the
// accumulated quadrics): the planes of from's live triangles, bind pose, at to's position. The
// accumulated quadrics hold the source's planes only, so a vertex next to one already moved
// looks as cheap to move as a fresh one: on a curved strip the greedy order then removes
// neighbours in a row (a chord over three edges) instead of every other vertex. Times the pose
// count, as the pose-summed quadric it is added to.
constexpr float kCurrentSurfaceWeight = 1.0f;

const CollapseBuilder::TrianglePlane& CollapseBuilder::planeOf(uint32_t t) {
    TrianglePlane& pl = plane_[t];
    if (pl.len < 0.0f) {
        const uint32_t* k = triNodes(t);
        const Vec3 a = node_position_[k[0]] * inv_diag_, b = node_position_[k[1]] * inv_diag_, c = node_position_[k[2]] * inv_diag_;
        const Vec3 cr = glm::cross(b - a, c - a);
        const float len = glm::length(cr);
        pl = len > 0.0f ? TrianglePlane{cr / len, len} : TrianglePlane{Vec3(0.0f), 0.0f};
    }
    return pl;
}

float CollapseBuilder::currentFanCost(uint32_t from, uint32_t to) {
    const Fan f = fan_[from];
    double sum = 0.0;
    const Vec3 x = node_position_[to] * inv_diag_;
    for (uint32_t j = f.first; j < f.first + f.count; ++j) {
        const uint32_t u = fan_pool_[j];
        const uint32_t* k = triNodes(u);
        if (k[0] == to || k[1] == to || k[2] == to) continue;
        const TrianglePlane& pl = planeOf(u);
        if (!(pl.len > 0.0f)) continue;
        const float d = glm::dot(pl.n, x - node_position_[k[0]] * inv_diag_);
        sum += 0.5 * pl.len * d * d;
    }
    return kCurrentSurfaceWeight * static_cast<float>(sum) * static_cast<float>(quadrics_.poseCount());
}

// A full-edge collapse adds a vertex per chart and a node: it must beat the best half-edge
// by this factor (its key is its cost over the factor, so it keeps its place among the others).
constexpr float kFullEdgeGain = 0.5f;

// The cheapest allowed way to collapse edge (t, i) whose options are not in `refused`
// (bit 1: half-edge a -> b, 2: b -> a, 4: full-edge). Half-edges first: a full-edge must be
// cheaper by kFullEdgeGain to win. A full-edge's spots need their blended influences and
// their own skinning in every pose, most of an edge's cost: while the edge waits in the heap
// (FullEdge::Estimate) its key takes the pair's quadric at the midpoint of the two corners'
// kept skinned positions instead, and the spots are solved when it is popped (Exact; the
// main loop puts it back if its key rose past the heap's top).
CollapseBuilder::EdgeChoice CollapseBuilder::evaluateEdge(uint32_t t, uint32_t i, uint32_t refused,
                                                          FullEdge full_edge) {
    const uint32_t* kn = triNodes(t);
    const uint32_t* k = tri(t);
    const uint32_t a = kn[i], b = kn[kNextCorner[i]], va = k[i], vb = k[kNextCorner[i]];
    EdgeChoice best;
    const bool ab = !(refused & 1) && node_free_[a] && node_target_[b];
    const bool ba = !(refused & 2) && node_free_[b] && node_target_[a];
    const bool full = !(refused & 4) && node_free_[a] && node_free_[b] && !(node_boundary_[a] | node_boundary_[b]) &&
                      !(node_material_border_[a] | node_material_border_[b]);
    if (!(ab | ba | full)) return best;
    EdgeCostCache& cache = edge_cache_[static_cast<size_t>(t) * 3 + i];
    const uint32_t version = quadric_version_[a] + quadric_version_[b];
    if (cache.version != version) {
        cache.version = version;
        cache.valid = 0;
    }
    bool summed = false;  // every way below costs the same pair: summed once, when a part is missing
    const auto sumPair = [&]() {
        if (!summed) quadrics_.sumPair(a, b);
        summed = true;
    };
    // A half-edge's cached part (INFINITY where the way is not allowed); its live-fan term is
    // added only where it can still win (the term is never negative).
    const auto halfPart = [&](uint32_t from, uint32_t to, uint32_t vf, uint32_t vt, uint32_t bit) {
        if (node_boundary_[from] && !(node_boundary_[to] && trianglesOnEdge(from, to) == 1)) return INFINITY;
        if (node_material_border_[from] && !onMaterialBorder(from, to)) return INFINITY;
        float& part = cache.half[bit - 1];
        if (!(cache.valid & bit)) {
            sumPair();
            part = quadrics_.pairCostAt(vt, node_position_[to]) + attributeCost(vf, vt, from);
            cache.valid |= bit;
        }
        return part;
    };
    const float part_ab = ab ? halfPart(a, b, va, vb, 1) : INFINITY;
    const float part_ba = ba ? halfPart(b, a, vb, va, 2) : INFINITY;
    // The full-edge way's cost (INFINITY where not allowed) and its spot.
    float full_cost = INFINITY;
    if (full && full_edge == FullEdge::Estimate && !(cache.valid & 4)) {
        if (!(cache.valid & 8)) {
            sumPair();
            const Vec3 mid = (node_position_[a] + node_position_[b]) * 0.5f;
            float at_mid;
            float estimate = quadrics_.pairCostBetween(va, vb, mid, &at_mid);
            // The optimum's cost guessed from the midpoint's, scaled as the bind pose's quadric
            // falls from the midpoint to the optimum (the poses' planes follow the bind pose's).
            Vec3 x;
            const float half_length = 0.5f * glm::length(node_position_[b] - node_position_[a]);
            if (at_mid > 0.0f && quadrics_.pairOptimum(mid, &x) && glm::length(x - mid) <= half_length)
                estimate = std::min(estimate, estimate * (quadrics_.pairBindCostAt(x) / at_mid));
            cache.full_estimate = estimate;
            cache.valid |= 8;
        }
        full_cost = cache.full_estimate;
    } else if (full) {
        if (!(cache.valid & 4)) {
            sumPair();
            const uint32_t nodes[2] = {a, b}, corners[2] = {va, vb};
            const Vec3 mid = (node_position_[a] + node_position_[b]) * 0.5f;
            Vec3 spots[2] = {mid, mid};
            uint32_t n = 1;
            // The quadric's own optimum, when it lies near the edge (far off, it is a fold's artefact).
            Vec3 x;
            const float half_length = 0.5f * glm::length(node_position_[b] - node_position_[a]);
            if (quadrics_.pairOptimum(mid, &x) && glm::length(x - mid) <= half_length) spots[n++] = x;
            cache.full = INFINITY;
            for (uint32_t s = 0; s < n; ++s) {
                float w[3], weights[kMaxInfluences];
                uint16_t joints[kMaxInfluences];
                mergedInfluences(corners, nodes, 2, spots[s], w, joints, weights);
                const float c = quadrics_.pairCost(spots[s], joints, weights);
                if (c < cache.full) cache.full = c, cache.full_p = spots[s];
            }
            cache.valid |= 4;
        }
        full_cost = cache.full;
    }
    // The full-edge way wins when it is under kFullEdgeGain x the best half-edge: certainly so
    // when under that factor of both half-edges' parts, with no live-fan term needed. Otherwise
    // the half-edges in order (a -> b wins ties); one whose part alone cannot win is skipped.
    const auto fullWay = [&]() { return EdgeChoice{a, kNone, 4, cache.full_p, full_cost / kFullEdgeGain}; };
    if (full_cost < kFullEdgeGain * std::min(part_ab, part_ba)) return fullWay();
    const auto half = [&](uint32_t from, uint32_t to, float part, uint32_t bit) {
        const float c = part + currentFanCost(from, to);
        if (c < best.cost) best = {from, to, bit, node_position_[to], c};
    };
    if (part_ba < part_ab) {  // b -> a first: a -> b still wins where its cost equals b -> a's
        half(b, a, part_ba, 2);
        if (part_ab < INFINITY && !(part_ab > best.cost)) {
            const float c = part_ab + currentFanCost(a, b);
            if (c <= best.cost) best = {a, b, 1, node_position_[b], c};
        }
    } else {
        if (part_ab < INFINITY) half(a, b, part_ab, 1);
        if (part_ba < INFINITY && part_ba < best.cost) half(b, a, part_ba, 2);
    }
    // The first spot under kFullEdgeGain x the best half-edge that no later spot undercuts:
    // the cheapest spot, the first of equals (gain x (c / gain) is c: a power of two).
    if (full_cost < kFullEdgeGain * best.cost) return fullWay();
    return best;
}

// Edge (t, i) enters the heap once per undirected edge: from the triangle where it runs from
// the lower node to the higher (its twin runs the other way), or from its one triangle.
void CollapseBuilder::pushEdge(uint32_t t, uint32_t i, uint32_t refused) {
    const uint32_t* kn = triNodes(t);
    const uint32_t a = kn[i], b = kn[kNextCorner[i]];
    if (!(node_free_[a] | node_free_[b])) return;
    // A boundary edge has no twin: it enters from its one triangle, whichever way it runs there.
    if (a > b && !(node_boundary_[a] & node_boundary_[b] && trianglesOnEdge(a, b) == 1)) return;
    const EdgeChoice c = evaluateEdge(t, i, refused, FullEdge::Estimate);
    const uint32_t id = t * 3 + i;
    if (!(c.cost < INFINITY)) {  // no way left: its current entry goes stale
        if (edge_key_[id] != kNoKey) {
            edge_key_[id] = kNoKey;
            ++stale_keys_;
        }
        return;
    }
    enterEdge(id, keyBits(c.cost), refused);
}

// Edge `id`'s entry with key `bits` (the current one stays if it is the same).
void CollapseBuilder::enterEdge(uint32_t id, uint32_t bits, uint32_t refused) {
    if (edge_key_[id] != kNoKey) {
        if (edge_key_[id] == bits && edge_refused_[id] == refused) return;  // its current entry stands
        ++stale_keys_;  // the current entry is superseded
    }
    edge_key_[id] = bits;
    edge_refused_[id] = static_cast<uint8_t>(refused);
    ++edge_entries_[id];
    const Candidate e = static_cast<uint64_t>(bits) << 32 | id;
    if (heap_ready_) heap_.push(e);
    else heap_.pushUnordered(e);
}

// Every edge at `node` (its quadric or fan changed): each live triangle's two edges through it.
void CollapseBuilder::pushEdgesAround(uint32_t node) {
    const Fan f = fan_[node];
    for (uint32_t j = f.first; j < f.first + f.count; ++j) {
        const uint32_t u = fan_pool_[j];
        const uint32_t* ku = triNodes(u);
        for (uint32_t c = 0; c < 3; ++c)
            if (ku[c] == node || ku[kNextCorner[c]] == node) pushEdge(u, c, 0);
    }
}

bool CollapseBuilder::tryEdge(uint32_t t, uint32_t i, uint32_t popped_bits) {
    const uint32_t id = t * 3 + i;
    const uint32_t refused = edge_refused_[id];
    // Costed again, not taken from the entry: the current-surface term and the material-border
    // rule read the live fans, which can change while the entry stands, and the full-edge
    // spots are solved now. A key that rose past the next entry goes back (lazy update).
    const EdgeChoice c = evaluateEdge(t, i, refused, FullEdge::Exact);
    if (!(c.cost < INFINITY)) return false;
    const uint32_t bits = keyBits(c.cost);
    if (bits > popped_bits && !heap_.empty() && (static_cast<uint64_t>(bits) << 32 | id) > heap_.top()) {
        enterEdge(id, bits, refused);
        return false;
    }
    const bool done = c.to != kNone ? tryHalfEdge(c.from, c.to) : tryFullEdge(t, i, c.p);
    if (!done) pushEdge(t, i, refused | c.option);  // the next-best way, at its own cost
    return done;
}

// The patch of way `c` of edge (t, i) before and after, in every sampled pose (normalized
// coordinates), and its surface error (patch_surface_error.hpp).
double CollapseBuilder::stepSurfaceError(uint32_t t, uint32_t i, const EdgeChoice& c) {
    const uint32_t poses = quadrics_.poseCount();
    const uint32_t a = triNodes(t)[i], b = triNodes(t)[kNextCorner[i]];
    const bool half_edge = c.to != kNone;
    merged_[0] = half_edge ? c.from : a;
    merged_[1] = half_edge ? c.to : b;
    merged_[2] = kNone;
    gatherPatch(half_edge ? 1 : 2);
    const SkinnedMesh& v = out_.vertices;
    // Where the merged corner goes, in every pose: the kept end's vertex on the edge, or the new
    // vertex with its Power-Skinned influences.
    tie_poses_.resize(poses);
    if (half_edge) {
        const uint32_t kept = a == c.to ? tri(t)[i] : tri(t)[kNextCorner[i]];
        for (uint32_t p = 0; p < poses; ++p) tie_poses_[p] = quadrics_.sourcePosition(kept, v.positions[kept], p);
    } else {
        const uint32_t corners[2] = {tri(t)[i], tri(t)[kNextCorner[i]]}, nodes[2] = {a, b};
        float w[3], weights[kMaxInfluences];
        uint16_t joints[kMaxInfluences];
        mergedInfluences(corners, nodes, 2, c.p, w, joints, weights);
        quadrics_.skinPoses(c.p, joints, weights, tie_poses_.data());
    }
    const size_t nr = patch_.size(), na = remapped_.size();
    tie_removed_.resize(poses * nr * 3);
    tie_added_.resize(poses * na * 3);
    for (uint32_t p = 0; p < poses; ++p) {
        Vec3* removed = tie_removed_.data() + p * nr * 3;  // not &v[i]: a patch may add no triangle (na = 0)
        for (size_t k = 0; k < nr; ++k)
            for (uint32_t j = 0; j < 3; ++j) {
                const uint32_t x = tri(patch_[k])[j];
                removed[k * 3 + j] = quadrics_.sourcePosition(x, v.positions[x], p);
            }
        Vec3* added = tie_added_.data() + p * na * 3;
        for (size_t r = 0; r < na; ++r) {
            const uint32_t slot = remapped_slot_[r];
            for (uint32_t j = 0; j < 3; ++j)
                added[r * 3 + j] = j == remapped_corner_[r] ? tie_poses_[p] : removed[slot * 3 + j];
        }
    }
    return patchReplacementError(tie_removed_.data(), static_cast<uint32_t>(nr), tie_added_.data(),
                                 static_cast<uint32_t>(na), poses);
}

// The popped edge `id` and the edges whose keys lie within kTieMargin of its own (at most
// kTieCandidates, in heap order) are costed exactly; of those whose exact keys are still
// within the margin, the way with the lowest patch surface error is tried (the first of
// equals), and every other goes back with its exact key.
void CollapseBuilder::tryTiedEdges(uint32_t id, uint32_t popped_bits) {
    float popped;
    std::memcpy(&popped, &popped_bits, sizeof popped);
    const uint32_t limit = keyBits(popped * (1.0f + kTieMargin));
    ties_.clear();
    ties_.push_back(id);
    while (ties_.size() < kTieCandidates && !heap_.empty() && static_cast<uint32_t>(heap_.top() >> 32) <= limit) {
        uint32_t eid, bits;
        if (popLiveEdge(&eid, &bits)) ties_.push_back(eid);
    }
    if (ties_.size() == 1) {
        tryEdge(id / 3, id % 3, popped_bits);
        return;
    }
    uint32_t best = kNone;
    double best_error = 0.0;
    EdgeChoice chosen;
    for (uint32_t k = 0; k < ties_.size(); ++k) {
        const uint32_t e = ties_[k];
        const EdgeChoice c = evaluateEdge(e / 3, e % 3, edge_refused_[e], FullEdge::Exact);
        if (!(c.cost < INFINITY)) continue;  // no way left: no entry (as tryEdge)
        const uint32_t bits = keyBits(c.cost);
        if (bits > limit) {  // its exact key left the margin
            enterEdge(e, bits, edge_refused_[e]);
            continue;
        }
        const double error = stepSurfaceError(e / 3, e % 3, c);
        if (best != kNone && !(error < best_error)) {
            enterEdge(e, bits, edge_refused_[e]);
            continue;
        }
        if (best != kNone) enterEdge(ties_[best], keyBits(chosen.cost), edge_refused_[ties_[best]]);
        best = k;
        best_error = error;
        chosen = c;
    }
    if (best == kNone) return;
    const uint32_t e = ties_[best], t = e / 3, i = e % 3;
    const bool done = chosen.to != kNone ? tryHalfEdge(chosen.from, chosen.to) : tryFullEdge(t, i, chosen.p);
    if (!done) pushEdge(t, i, edge_refused_[e] | chosen.option);
}

bool CollapseBuilder::tryHalfEdge(uint32_t from, uint32_t to) {
    ++stamp_;
    merged_[0] = from;
    merged_[1] = to;
    merged_[2] = kNone;
    gatherPatch(1);  // from's fan: the triangles on the edge die (two, one on a boundary), the others turn to `to`
    const size_t nd = degenerate_.size(), nr = remapped_.size();
    if (nd != (node_boundary_[from] ? 1u : 2u) || nr == 0) {
        ++out_.stats.refused_topology;
        return false;
    }
    if (max_valence_ && fan_[to].count - nd + nr > max_valence_) {
        ++out_.stats.refused_valence;
        return false;
    }
    // Link condition: from and to share exactly the neighbours opposite the edge.
    uint32_t opposite[2] = {kNone, kNone};
    for (size_t d = 0; d < nd; ++d) {
        const uint32_t* ku = triNodes(degenerate_[d]);
        opposite[d] = isMerged(ku[0]) ? (isMerged(ku[1]) ? ku[2] : ku[1]) : ku[0];
    }
    ++node_stamp_;
    const Fan ft = fan_[to];
    for (uint32_t f = ft.first; f < ft.first + ft.count; ++f)
        for (uint32_t j = 0; j < 3; ++j) ring_link_[triNodes(fan_pool_[f])[j]].out_stamp = node_stamp_;
    ring_.clear();
    for (size_t r = 0; r < nr; ++r) {
        const uint32_t* ku = triNodes(remapped_[r]);
        const uint32_t m = remapped_corner_[r];
        for (const uint32_t x : {ku[kNextCorner[m]], ku[kPrevCorner[m]]}) {
            if (ring_link_[x].out_stamp == node_stamp_ && x != opposite[0] && x != opposite[1]) {
                ++out_.stats.refused_topology;
                return false;
            }
            if (ring_link_[x].in_stamp != node_stamp_) {
                ring_link_[x].in_stamp = node_stamp_;
                ring_.push_back(x);
            }
        }
    }
    if (nr == 1 && nd == 2) {  // from has three neighbours: (to, y, z) must not exist already (a tetrahedron)
        for (uint32_t f = ft.first; f < ft.first + ft.count; ++f) {
            const uint32_t* ku = triNodes(fan_pool_[f]);
            const uint32_t hits = (ku[0] == opposite[0] || ku[0] == opposite[1]) +
                                  (ku[1] == opposite[0] || ku[1] == opposite[1]) +
                                  (ku[2] == opposite[0] || ku[2] == opposite[1]);
            if (hits == 2) {
                ++out_.stats.refused_topology;
                return false;
            }
        }
    }
    // Wedges: each of from's wedges goes to the wedge of `to` it meets on the edge; one that
    // meets two (a seam of `to` crossing from's chart) or none (a seam of `from` leaving the
    // edge) would tear a chart: refused.
    for (const uint32_t u : degenerate_) {
        const uint32_t* k = tri(u);
        const uint32_t* ku = triNodes(u);
        uint32_t vf = kNone, vt = kNone;
        for (uint32_t j = 0; j < 3; ++j) {
            if (ku[j] == from) vf = k[j];
            if (ku[j] == to) vt = k[j];
        }
        if (vertex_wedge_stamp_[vf] == stamp_ && vertex_wedge_[vf] != vt) {
            ++out_.stats.refused_seam;
            return false;
        }
        vertex_wedge_stamp_[vf] = stamp_;
        vertex_wedge_[vf] = vt;
        half_to_vertex_ = vt;
    }
    // A wedge of from that is not on the edge: refused, or (aggressive) copied to `to`.
    new_wedges_.clear();
    for (size_t r = 0; r < nr; ++r) {
        const uint32_t vf = tri(remapped_[r])[remapped_corner_[r]];
        if (vertex_wedge_stamp_[vf] == stamp_) continue;
        if (!aggressive_ || node_weight_seam_[to]) {
            ++out_.stats.refused_seam;
            return false;
        }
        vertex_wedge_stamp_[vf] = stamp_;
        vertex_wedge_[vf] = out_.vertices.vertexCount() + static_cast<uint32_t>(new_wedges_.size());
        new_wedges_.push_back(vf);
    }
    if (!normalsHold(node_position_[to])) return false;
    commitHalfEdge(from, to);
    const CollapseRecord& rec = out_.records.back();
    pushEdgesAround(to);
    for (uint32_t i = 0; i < rec.added_count; ++i) {  // the ring edge of each added triangle
        moveEdgeCache(remapped_[i], rec.added_first + i, kNextCorner[remapped_corner_[i]]);
        pushEdge(rec.added_first + i, kNextCorner[remapped_corner_[i]], 0);
    }
    return true;
}

bool CollapseBuilder::tryFullEdge(uint32_t t, uint32_t i, const Vec3& p) {
    const uint32_t a = triNodes(t)[i], b = triNodes(t)[kNextCorner[i]];
    ++stamp_;
    merged_[0] = a;
    merged_[1] = b;
    merged_[2] = kNone;
    gatherPatch(2);
    const size_t nd = degenerate_.size(), nr = remapped_.size();
    if (max_valence_ && nr > max_valence_) {
        ++out_.stats.refused_valence;
        return false;
    }
    if (nd != 2 || !ringIsOneCycle()) {
        ++out_.stats.refused_topology;
        return false;
    }
    single_chart_ = node_vertex_count_[a] == 1 && node_vertex_count_[b] == 1;
    if (!single_chart_ && !groupWedgesByChart()) {
        ++out_.stats.refused_seam;
        return false;
    }
    if (!normalsHold(p)) return false;
    const uint32_t corners[2] = {tri(t)[i], tri(t)[kNextCorner[i]]};
    const uint32_t nodes[2] = {a, b};
    commit(corners, nodes, 2, p);
    const CollapseRecord& rec = out_.records.back();
    // Every edge of the added triangles costed afresh (a ring edge's ends changed fans; its
    // quadric parts stand).
    for (uint32_t r = 0; r < rec.added_count; ++r) {
        moveEdgeCache(remapped_[r], rec.added_first + r, kNextCorner[remapped_corner_[r]]);
        for (uint32_t c = 0; c < 3; ++c) pushEdge(rec.added_first + r, c, 0);
    }
    return true;
}

void CollapseBuilder::run() {
    const SkinnedMesh& mesh = asset_.mesh;
    const uint32_t nt = mesh.triangleCount();
    const uint32_t nw = bgm_.weldedCount();
    edge_step_ = options_.step == CollapseStep::Edge;
    triangles_left_ = nt;
    // Each step removes 2 (edge; 1 along a boundary) or 4 (triangle) triangles; new nodes come
    // from full-edge (2) and triangle (4) steps only.
    const uint32_t most = edge_step_ ? nt : nt / 4;
    const uint32_t max_records = options_.max_records ? std::min(options_.max_records, most) : most;
    const uint32_t max_new_nodes = std::min(max_records, recordRoom(nt, edge_step_));
    // Reserved before setupNodes() fills them: in the scratch block, a regrown array would
    // leave its first copy behind.
    const uint32_t node_capacity = nw + max_new_nodes + 1;
    node_position_.reserve(node_capacity);
    node_free_.reserve(node_capacity);
    node_target_.reserve(node_capacity);
    node_boundary_.reserve(node_capacity);
    node_material_border_.reserve(node_capacity);
    node_weight_seam_.reserve(node_capacity);
    node_vertex_count_.reserve(node_capacity);
    quadric_version_.reserve(node_capacity);
    fan_.reserve(node_capacity);
    const size_t triangle_guess = triangleRoom(nt);
    // A half-edge collapse moves the kept end's fan to the pool's end (about 8 entries each).
    fan_pool_.reserve(bgm_.fan.size() + triangle_guess - nt + (edge_step_ ? static_cast<size_t>(max_new_nodes) * 8 : 0));
    setupNodes();
    out_.node_successor.reserve(node_capacity);
    out_.node_successor.assign(nw, kNoRecord);
    out_.node_merge_record.reserve(node_capacity);
    out_.node_merge_record.assign(nw, kNoRecord);
    ring_link_.assign(node_capacity, RingLink{0, 0, 0});
    vertex_wedge_.reserve(mesh.vertexCount() + static_cast<size_t>(max_new_nodes) * 2);
    vertex_wedge_.assign(mesh.vertexCount(), 0);
    vertex_wedge_stamp_.reserve(vertex_wedge_.capacity());
    vertex_wedge_stamp_.assign(mesh.vertexCount(), 0);
    tri_nodes_.reserve(triangle_guess * 3);
    tri_nodes_.assign(bgm_.welded_indices.begin(), bgm_.welded_indices.end());
    alive_.reserve(triangle_guess);
    alive_.assign(nt, 1);
    in_heap_.reserve(triangle_guess);
    in_heap_.assign(nt, 0);
    creator_.reserve(triangle_guess);
    creator_.assign(nt, kNone);
    if (edge_step_) {
        edge_entries_.reserve(triangle_guess * 3);
        edge_entries_.assign(static_cast<size_t>(nt) * 3, 0);
        edge_key_.reserve(triangle_guess * 3);
        edge_key_.assign(static_cast<size_t>(nt) * 3, kNoKey);
        edge_refused_.reserve(triangle_guess * 3);
        edge_refused_.assign(static_cast<size_t>(nt) * 3, 0);
        edge_cache_.reserve(triangle_guess * 3);
        edge_cache_.assign(static_cast<size_t>(nt) * 3, EdgeCostCache{{0.0f, 0.0f}, 0.0f, Vec3(0.0f), 0.0f, 0, 0});
        plane_.reserve(triangle_guess);
        plane_.assign(nt, TrianglePlane{Vec3(0.0f), -1.0f});
    }
    heap_.reserve(triangle_guess);
    parents_.reserve(static_cast<size_t>(max_records) * 4);
    if (options_.cost == CollapseCost::PoseQuadric)
        quadrics_.init(asset_, bgm_, out_.pose_palettes, node_capacity, vertex_wedge_.capacity());
    if (options_.cost == CollapseCost::PoseQuadric && edge_step_) addBoundaryQuadrics(mesh, bgm_, quadrics_);
    for (uint32_t t = 0; t < nt; ++t) {
        const uint32_t* w = &bgm_.welded_indices[static_cast<size_t>(t) * 3];
        if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;
        if (!edge_step_) pushCandidate(t);
        else
            for (uint32_t i = 0; i < 3; ++i) pushEdge(t, i, 0);
    }
    heap_.heapify();
    heap_ready_ = true;
    // The floor (MeshLodOptions::min_triangles) and the triangles left (each record's net removal).
    const uint32_t floor = options_.min_triangles ? options_.min_triangles : std::max(64u, (nt + 63) / 64);
    const auto above = [&]() { return triangles_left_ > floor; };
    // The safe stage, then (where it runs dry above the floor) the aggressive one.
    while (edge_step_) {
        while (!heap_.empty() && out_.recordCount() < max_records && above()) {
            uint32_t id, bits;
            if (!popLiveEdge(&id, &bits)) continue;
            if (triangles_left_ <= kTieRuleTriangles) tryTiedEdges(id, bits);
            else tryEdge(id / 3, id % 3, bits);
            if (stale_keys_ * 2 > heap_.size() && heap_.size() > 256) {
                heap_.removeIf([&](uint64_t key) {
                    const uint32_t k = static_cast<uint32_t>(key);
                    const bool stale = !alive_[k / 3] || static_cast<uint32_t>(key >> 32) != edge_key_[k];
                    edge_entries_[k] -= stale;
                    return stale;
                });
                stale_keys_ = 0;
            }
        }
        if (aggressive_ || !options_.aggressive || !heap_.empty() || out_.recordCount() >= max_records || !above())
            break;
        startAggressiveStage();
    }
    // Pieces the collapses cannot reduce further go last, cheapest first (component_removal.hpp).
    if (aggressive_ && above() && out_.recordCount() < max_records) removeComponents(floor, max_records);
    while (!edge_step_ && !heap_.empty() && out_.recordCount() < max_records && above()) {
        const uint32_t t = static_cast<uint32_t>(heap_.pop());
        in_heap_[t] = 0;
        if (!alive_[t]) {
            --stale_keys_;
            continue;
        }
        tryCollapse(t);
        if (stale_keys_ * 2 > heap_.size() && heap_.size() > 256) {
            heap_.removeIf([&](uint64_t key) { return !alive_[static_cast<uint32_t>(key)]; });
            stale_keys_ = 0;
        }
    }

    if (!aggressive_) out_.safe_record_count = out_.recordCount();  // every record is the safe stage's

    // Triangles of every progressive level.
    const uint32_t nr = out_.recordCount();
    out_.triangles_at_level.resize(static_cast<size_t>(nr) + 1);
    out_.triangles_at_level[0] = nt;
    for (uint32_t r = 0; r < nr; ++r)
        out_.triangles_at_level[r + 1] =
            out_.triangles_at_level[r] - out_.records[r].removed_count + out_.records[r].added_count;

    // Children: the inverse of the parent lists; dependencies = parents then children.
    std::vector<uint32_t> child_count(nr + 1, 0);
    for (uint32_t p : parents_) ++child_count[p + 1];
    for (uint32_t r = 0; r < nr; ++r) child_count[r + 1] += child_count[r];
    const uint32_t base = static_cast<uint32_t>(parents_.size());
    out_.dependencies.assign(parents_.begin(), parents_.end());
    out_.dependencies.resize(static_cast<size_t>(base) * 2);
    std::vector<uint32_t> fill(child_count.begin(), child_count.end() - 1);
    for (uint32_t r = 0; r < nr; ++r) {
        CollapseRecord& rec = out_.records[r];
        rec.children_first = base + child_count[r];
        rec.children_count = child_count[r + 1] - child_count[r];
        for (uint32_t i = 0; i < rec.parents_count; ++i) {
            const uint32_t p = parents_[rec.parents_first + i];
            out_.dependencies[base + fill[p]++] = r;
        }
    }
}

}  // namespace

Result buildMeshLod(const Asset& asset, const MeshLodOptions& options, const char* context, const Logger& log,
                    MeshLod& out) {
    if (!context) context = "(mesh)";
    Result r = checkOptions(options, context, log);
    if (!ok(r)) return r;
    const SkinnedMesh& mesh = asset.mesh;
    MemoryResource* res = out.records.get_allocator().resource();
    // One block of the caller's resource for all the scratch, released at once on return.
    std::pmr::monotonic_buffer_resource scratch(
        scratchBytes(mesh.vertexCount(), mesh.triangleCount(), options.step == CollapseStep::Edge), res);
    BindGraphMesh bgm(&scratch);
    r = buildBindGraphMeshParts(mesh, context, log, false, bgm);  // no dual graph: never read here
    if (!ok(r)) return r;

    out.options = options;
    out.stats = MeshLodStats{};
    out.stats.welded_vertices = bgm.weldedCount();
    out.stats.boundary_edges = bgm.boundary_edges;
    out.stats.non_manifold_edges = bgm.non_manifold_edges;
    out.source_vertex_count = mesh.vertexCount();
    out.source_triangle_count = mesh.triangleCount();
    const uint32_t reserve_records = recordRoom(mesh.triangleCount(), options.step == CollapseStep::Edge);
    SkinnedMesh& v = out.vertices;
    // Room reserved before filling, so nothing is copied again as it grows: a record adds
    // one vertex per chart, about two on the bundled assets.
    const size_t vertex_room = mesh.vertexCount() + static_cast<size_t>(reserve_records) * 2;
    const size_t triangle_room = triangleRoom(mesh.triangleCount());
    v.positions.reserve(vertex_room);
    v.normals.reserve(mesh.hasNormals() ? vertex_room : 0);
    v.uv0.reserve(mesh.hasUv0() ? vertex_room : 0);
    v.joints.reserve(vertex_room * kMaxInfluences);
    v.weights.reserve(vertex_room * kMaxInfluences);
    v.positions.assign(mesh.positions.begin(), mesh.positions.end());
    v.normals.assign(mesh.normals.begin(), mesh.normals.end());
    v.uv0.assign(mesh.uv0.begin(), mesh.uv0.end());
    v.joints.assign(mesh.joints.begin(), mesh.joints.end());
    v.weights.assign(mesh.weights.begin(), mesh.weights.end());
    v.indices.clear();
    v.materials.clear();
    out.welded_of_vertex.reserve(vertex_room);
    out.welded_of_vertex.assign(bgm.welded_of_source.begin(), bgm.welded_of_source.end());
    out.triangles.reserve(triangle_room * 3);
    out.triangles.assign(mesh.indices.begin(), mesh.indices.end());
    out.triangle_material.reserve(triangle_room);
    out.triangle_material.assign(bgm.triangle_material.begin(), bgm.triangle_material.end());
    out.materials.assign(mesh.materials.begin(), mesh.materials.end());
    out.records.clear();
    out.records.reserve(reserve_records);
    out.removed_triangles.clear();
    out.removed_triangles.reserve(triangle_room);
    out.dependencies.clear();
    out.bounds.clear();
    out.bounds.reserve(reserve_records);

    // The poses sampled once: the PoseQuadric cost and every level's measured error read them.
    samplePosePalettes(asset, options.pose_samples, out.pose_palettes);
    out.pose_joint_count = asset.skeleton.jointCount();
    out.pose_count = out.pose_joint_count ? static_cast<uint32_t>(out.pose_palettes.size() / out.pose_joint_count) : 1;
    CollapseBuilder builder(asset, bgm, options, out, &scratch);
    builder.run();
    uint32_t widest = 0;
    for (uint32_t i = 0; i < v.vertexCount(); ++i) {
        uint32_t n = 0;
        while (n < kMaxInfluences && v.weights[static_cast<size_t>(i) * kMaxInfluences + n] > 0.0f) ++n;
        widest = std::max(widest, n);
    }
    v.max_influences = widest;
    indexMeshLodTopology(out);

    if (out.stats.eligible_vertices == 0)
        logf(log, LogLevel::Warning, "%s: no vertex is eligible for collapse (rule %u, tau %g): the mesh LoD has one level",
             context, static_cast<uint32_t>(options.eligibility), options.tau);
    logf(log, LogLevel::Info,
         "%s: mesh LoD: %u collapses, %u -> %u triangles (%.1f%%); %u of %u welded vertices free", context,
         out.recordCount(), out.source_triangle_count, out.triangleCountAtLevel(out.recordCount()),
         100.0 * out.reachableRatio(), out.stats.eligible_vertices, out.stats.welded_vertices);
    if (out.safe_record_count < out.recordCount())
        logf(log, LogLevel::Info, "%s: mesh LoD: the safe stage stops at %u triangles, the aggressive one at %u (%u pieces removed)",
             context, out.triangleCountAtLevel(out.safe_record_count), out.triangleCountAtLevel(out.recordCount()),
             out.stats.removed_components);
    return Result::Ok;
}

}  // namespace mlod
