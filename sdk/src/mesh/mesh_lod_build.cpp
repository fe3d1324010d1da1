// buildMeshLod: the triangle-collapse sequence (ALGORITHMS.md 2.3) over the BindGraphMesh,
// ordered by compactness or by pose-space quadric error, with Power-Skinned new vertices.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory_resource>
#include <vector>

#include "mesh/bind_graph_mesh_parts.hpp"
#include "mesh/candidate_heap.hpp"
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

// Bytes the build's scratch (the BindGraphMesh and the builder's arrays) reserves, so that
// one block holds all of it: a single upstream allocation, no regrowth.
size_t scratchBytes(uint32_t source_vertices, uint32_t source_triangles) {
    const size_t nv = source_vertices, nt = source_triangles, records = nt / 4;
    const size_t nodes = nv + records + 1, triangles = triangleRoom(source_triangles);
    const size_t bind_graph = nv * (4 + 4 + 4 + 12 + 1 + 4) + nt * (12 + 4 + 12);
    const size_t per_node = nodes * (sizeof(Vec3) + 1 + 4 + 8 + 12);
    const size_t per_triangle = triangles * (12 + 1 + 1 + 4 + 8 + 4) + nt * 12;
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
    // 1 for the three nodes of the collapse being tried (compares, no load: no branch).
    uint32_t isMerged(uint32_t n) const { return (n == merged_[0]) | (n == merged_[1]) | (n == merged_[2]); }
    void setupNodes();
    void pushCandidate(uint32_t t);
    bool tryCollapse(uint32_t t);
    bool ringIsOneCycle();
    bool groupWedgesByChart();
    uint32_t localWedge(uint32_t vertex, uint32_t vertex_node);
    uint32_t wedgeOf(uint32_t vertex) const { return vertex_wedge_[vertex]; }
    uint32_t findWedge(uint32_t i);
    void mergedInfluences(const uint32_t* corners, const uint32_t* nodes, const Vec3& p, float* w, uint16_t* joints,
                          float* weights) const;
    void commit(uint32_t t, const Vec3& p);
    void addNewVertices(const uint32_t* corners, const uint32_t* nodes, const Vec3& p);
    void addBounds(CollapseRecord& rec);

    const Asset& asset_;
    const BindGraphMesh& bgm_;
    const MeshLodOptions& options_;
    MeshLod& out_;
    MemoryResource* scratch_;  // every array below lives there
    PoseQuadrics quadrics_;

    // Nodes: the welded source vertices, then one per new vertex.
    Scratch<Vec3> node_position_{scratch_};
    Scratch<uint8_t> node_free_{scratch_};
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
    float cos_limit_ = 0.0f;
};

void CollapseBuilder::setupNodes() {
    const SkinnedMesh& mesh = asset_.mesh;
    const uint32_t nw = bgm_.weldedCount();
    Scratch<uint8_t> eligible_source(mesh.vertexCount(), scratch_);
    sourceEligibility(mesh, asset_.skeleton.jointCount(), options_.eligibility, options_.tau, eligible_source.data());
    node_position_.assign(bgm_.positions.begin(), bgm_.positions.end());
    node_free_.assign(nw, 0);
    node_vertex_count_.resize(nw);
    MeshLodStats& st = out_.stats;
    for (uint32_t w = 0; w < nw; ++w) {
        node_vertex_count_[w] = bgm_.wedge_first[w + 1] - bgm_.wedge_first[w];
        bool eligible = true;
        for (uint32_t k = bgm_.wedge_first[w]; k < bgm_.wedge_first[w + 1]; ++k) eligible &= eligible_source[bgm_.wedges[k]] != 0;
        // Seams may merge (one new wedge per chart) unless their wedges differ in weights,
        // which would tear the seam open under animation.
        uint8_t blocking = bgm_.vertex_flags[w] & static_cast<uint8_t>(~kVertexSeam);
        if (options_.lock_seams) blocking |= bgm_.vertex_flags[w] & kVertexSeam;
        const size_t w0 = static_cast<size_t>(bgm_.wedges[bgm_.wedge_first[w]]) * kMaxInfluences;
        for (uint32_t k = bgm_.wedge_first[w] + 1; k < bgm_.wedge_first[w + 1]; ++k) {
            const size_t wk = static_cast<size_t>(bgm_.wedges[k]) * kMaxInfluences;
            if (std::memcmp(&mesh.joints[w0], &mesh.joints[wk], sizeof(uint16_t) * kMaxInfluences) != 0 ||
                std::memcmp(&mesh.weights[w0], &mesh.weights[wk], sizeof(float) * kMaxInfluences) != 0)
                blocking |= kVertexSeam;
        }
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
    cos_limit_ = std::cos(options_.max_normal_change_degrees * kPi / 180.0f);
}

void CollapseBuilder::mergedInfluences(const uint32_t* corners, const uint32_t* nodes, const Vec3& p, float* w,
                                       uint16_t* joints, float* weights) const {
    const Vec3 src[3] = {node_position_[nodes[0]], node_position_[nodes[1]], node_position_[nodes[2]]};
    powerWeights(p, src, 3, w);
    const SkinnedMesh& v = out_.vertices;
    const uint16_t* sj[3];
    const float* sw[3];
    for (uint32_t i = 0; i < 3; ++i) {
        sj[i] = &v.joints[static_cast<size_t>(corners[i]) * kMaxInfluences];
        sw[i] = &v.weights[static_cast<size_t>(corners[i]) * kMaxInfluences];
    }
    blendInfluences(sj, sw, w, 3, options_.max_influences, joints, weights);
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
        mergedInfluences(tri(t), n, p, w, joints, weights);
        key = static_cast<float>(quadrics_.mergeCost(a, b, d, p, joints, weights));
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

bool CollapseBuilder::tryCollapse(uint32_t t) {
    const uint32_t* kt = triNodes(t);
    const uint32_t na = kt[0], nb = kt[1], nc = kt[2];
    ++stamp_;
    merged_[0] = na;
    merged_[1] = nb;
    merged_[2] = nc;
    // The patch: fan(a), then the triangles of fan(b) without a, then those of fan(c) with
    // neither (a node's fan holds exactly the live triangles that use it).
    const Fan fa = fan_[na], fb = fan_[nb], fc = fan_[nc];
    patch_.resize(fa.count + fb.count + fc.count);
    uint32_t* patch = patch_.data();
    size_t np = 0;
    for (uint32_t f = fa.first; f < fa.first + fa.count; ++f) patch[np++] = fan_pool_[f];
    for (uint32_t f = fb.first; f < fb.first + fb.count; ++f) {
        const uint32_t u = fan_pool_[f];
        const uint32_t* ku = triNodes(u);
        patch[np] = u;
        np += (ku[0] != na) & (ku[1] != na) & (ku[2] != na);
    }
    for (uint32_t f = fc.first; f < fc.first + fc.count; ++f) {
        const uint32_t u = fan_pool_[f];
        const uint32_t* ku = triNodes(u);
        patch[np] = u;
        np += (ku[0] != na) & (ku[1] != na) & (ku[2] != na) & (ku[0] != nb) & (ku[1] != nb) & (ku[2] != nb);
    }
    patch_.resize(np);
    // Two or more merged corners: removed with t (t and its edge neighbours); one: rebuilt
    // around the new vertex. Written to both lists, kept by the count (no branch).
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
    patch_cross_.resize(np);
    patch_cross_len_.resize(np);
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
    commit(t, p);
    return true;
}

// The new vertex: barycenter and Power-Skinned weights (shared by every wedge: the merged
// vertices' wedges agree on weights), normal and uv blended with the same W per chart.
// One wedge per chart, created in the order the remapped triangles meet the charts.
void CollapseBuilder::addNewVertices(const uint32_t* corners, const uint32_t* nodes, const Vec3& p) {
    SkinnedMesh& v = out_.vertices;
    const uint32_t new_node = static_cast<uint32_t>(node_position_.size());
    float w[3], weights[kMaxInfluences];
    uint16_t joints[kMaxInfluences];
    mergedInfluences(corners, nodes, p, w, joints, weights);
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
    };
    if (single_chart_) {  // each merged node's one vertex is t's corner
        float share = 0.0f;
        Vec3 normal(0.0f);
        Vec2 uv(0.0f);
        for (uint32_t m = 0; m < 3; ++m) {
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
            const uint32_t m = wedge_node_[l] == nodes[0] ? 0 : wedge_node_[l] == nodes[1] ? 1 : 2;
            if (member[m] == kNone) member[m] = wedge_vertex_[l];
        }
        float share = 0.0f;
        Vec3 normal(0.0f);
        Vec2 uv(0.0f);
        for (uint32_t m = 0; m < 3; ++m) {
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

void CollapseBuilder::commit(uint32_t t, const Vec3& p) {
    SkinnedMesh& v = out_.vertices;
    const uint32_t record = out_.recordCount();
    const uint32_t new_node = static_cast<uint32_t>(node_position_.size());
    const uint32_t corners[3] = {tri(t)[0], tri(t)[1], tri(t)[2]};
    const uint32_t nodes[3] = {triNodes(t)[0], triNodes(t)[1], triNodes(t)[2]};

    const uint32_t vertex_first = v.vertexCount();
    addNewVertices(corners, nodes, p);

    CollapseRecord rec;
    rec.vertex_first = vertex_first;
    rec.vertex_count = v.vertexCount() - vertex_first;
    rec.removed_first = static_cast<uint32_t>(out_.removed_triangles.size());
    rec.removed_count = static_cast<uint32_t>(patch_.size());
    rec.added_first = out_.totalTriangleCount();
    rec.added_count = static_cast<uint32_t>(remapped_.size());
    rec.parents_first = static_cast<uint32_t>(parents_.size());
    addBounds(rec);

    // Added triangles: the patch rebuilt around the new vertex (grown once, then filled).
    const size_t na = remapped_.size(), first_added = rec.added_first;
    out_.triangles.resize((first_added + na) * 3);
    tri_nodes_.resize((first_added + na) * 3);
    out_.triangle_material.resize(first_added + na);
    alive_.resize(first_added + na, 1);
    in_heap_.resize(first_added + na, 0);
    creator_.resize(first_added + na, record);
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
        added[r * 3 + m] = single_chart_ ? vertex_first : wedge_new_vertex_[wedge_root_[wedgeOf(k[m])]];
        added_nodes[r * 3 + m] = new_node;
        added_material[r] = out_.triangle_material[u];
    }
    out_.records.push_back(rec);

    // Fans: ring nodes drop their dead triangles, then take the new ones (they never grow).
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
    node_position_.push_back(p);
    node_free_.push_back(1);
    node_vertex_count_.push_back(rec.vertex_count);
    fan_.push_back({static_cast<uint32_t>(fan_pool_.size()), rec.added_count});
    for (uint32_t i = 0; i < rec.added_count; ++i) {
        const uint32_t nt = rec.added_first + i;
        fan_pool_.push_back(nt);
        // Its two ring corners (the third is the new node); each fan takes nt in nt order.
        const uint32_t m = remapped_corner_[i];
        for (const uint32_t n : {triNodes(nt)[kNextCorner[m]], triNodes(nt)[kPrevCorner[m]]})
            fan_pool_[fan_[n].first + fan_[n].count++] = nt;
    }
    for (const uint32_t n : nodes) {
        out_.node_successor[n] = new_node;
        out_.node_merge_record[n] = record;
    }
    out_.node_successor.push_back(kNoRecord);
    out_.node_merge_record.push_back(kNoRecord);
    if (options_.cost == CollapseCost::PoseQuadric) quadrics_.addMergedNode(new_node, nodes[0], nodes[1], nodes[2]);
    for (uint32_t i = 0; i < rec.added_count; ++i) pushCandidate(rec.added_first + i);
}

void CollapseBuilder::run() {
    const SkinnedMesh& mesh = asset_.mesh;
    const uint32_t nt = mesh.triangleCount();
    const uint32_t nw = bgm_.weldedCount();
    const uint32_t max_records = options_.max_records ? std::min(options_.max_records, nt / 4) : nt / 4;
    // Reserved before setupNodes() fills them: in the scratch block, a regrown array would
    // leave its first copy behind.
    const uint32_t node_capacity = nw + max_records + 1;
    node_position_.reserve(node_capacity);
    node_free_.reserve(node_capacity);
    node_vertex_count_.reserve(node_capacity);
    fan_.reserve(node_capacity);
    const size_t triangle_guess = triangleRoom(nt);
    fan_pool_.reserve(bgm_.fan.size() + triangle_guess - nt);
    setupNodes();
    out_.node_successor.reserve(node_capacity);
    out_.node_successor.assign(nw, kNoRecord);
    out_.node_merge_record.reserve(node_capacity);
    out_.node_merge_record.assign(nw, kNoRecord);
    ring_link_.assign(node_capacity, RingLink{0, 0, 0});
    vertex_wedge_.reserve(mesh.vertexCount() + static_cast<size_t>(max_records) * 2);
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
    heap_.reserve(triangle_guess);
    parents_.reserve(static_cast<size_t>(max_records) * 4);
    if (options_.cost == CollapseCost::PoseQuadric)
        quadrics_.init(asset_, bgm_, out_.pose_palettes, node_capacity);
    for (uint32_t t = 0; t < nt; ++t) {
        const uint32_t* w = &bgm_.welded_indices[static_cast<size_t>(t) * 3];
        if (w[0] != w[1] && w[1] != w[2] && w[2] != w[0]) pushCandidate(t);
    }
    heap_.heapify();
    heap_ready_ = true;
    while (!heap_.empty() && out_.recordCount() < max_records) {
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

    // Children: the inverse of the parent lists; dependencies = parents then children.
    const uint32_t nr = out_.recordCount();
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
    std::pmr::monotonic_buffer_resource scratch(scratchBytes(mesh.vertexCount(), mesh.triangleCount()), res);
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
    const uint32_t reserve_records = mesh.triangleCount() / 4;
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

    if (out.stats.eligible_vertices == 0)
        logf(log, LogLevel::Warning, "%s: no vertex is eligible for collapse (rule %u, tau %g): the mesh LoD has one level",
             context, static_cast<uint32_t>(options.eligibility), options.tau);
    logf(log, LogLevel::Info,
         "%s: mesh LoD: %u collapses, %u -> %u triangles (%.1f%%); %u of %u welded vertices free", context,
         out.recordCount(), out.source_triangle_count, out.triangleCountAtLevel(out.recordCount()),
         100.0 * out.reachableRatio(), out.stats.eligible_vertices, out.stats.welded_vertices);
    return Result::Ok;
}

}  // namespace mlod
