#include "mlod/mesh/bind_graph_mesh.hpp"

#include "mesh/bind_graph_mesh_parts.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <vector>

namespace mlod {
namespace {

uint32_t floatBits(float f) {
    if (f == 0.0f) f = 0.0f;  // -0 welds with +0
    uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
}

uint32_t hashPosition(const uint32_t k[3]) {
    uint32_t h = k[0] * 73856093u ^ k[1] * 19349663u ^ k[2] * 83492791u;
    h ^= h >> 15;
    h *= 0x2c1b3c6dU;
    h ^= h >> 12;
    return h;
}

// Welds by exact position with an open-addressing table; welded ids follow first occurrence.
void weldPositions(const SkinnedMesh& mesh, BindGraphMesh& out) {
    const uint32_t nv = mesh.vertexCount();
    uint32_t capacity = 16;
    while (capacity < nv * 2) capacity *= 2;
    std::vector<uint32_t> table(capacity, kNoTriangle);
    out.welded_of_source.resize(nv);
    out.positions.clear();
    out.positions.reserve(nv);  // one allocation (no copies left behind in an arena)
    for (uint32_t v = 0; v < nv; ++v) {
        const Vec3 p = mesh.positions[v];
        const uint32_t key[3] = {floatBits(p.x), floatBits(p.y), floatBits(p.z)};
        uint32_t slot = hashPosition(key) & (capacity - 1);
        for (;;) {
            const uint32_t w = table[slot];
            if (w == kNoTriangle) {
                table[slot] = out.weldedCount();
                out.welded_of_source[v] = out.weldedCount();
                out.positions.push_back(p);
                break;
            }
            if (out.positions[w] == p) {
                out.welded_of_source[v] = w;
                break;
            }
            slot = (slot + 1) & (capacity - 1);
        }
    }
}

// Counting sort of `items` by key into CSR (first has keys + 1 entries).
void buildCsr(uint32_t keys, uint32_t item_count, const uint32_t* key_of, const uint32_t* item_of, Array<uint32_t>& first,
              Array<uint32_t>& items) {
    first.assign(keys + 1, 0);
    for (uint32_t i = 0; i < item_count; ++i)
        if (key_of[i] != kNoTriangle) ++first[key_of[i] + 1];
    for (uint32_t k = 0; k < keys; ++k) first[k + 1] += first[k];
    items.resize(first[keys]);
    std::vector<uint32_t> fill(first.begin(), first.end() - 1);
    for (uint32_t i = 0; i < item_count; ++i)
        if (key_of[i] != kNoTriangle) items[fill[key_of[i]]++] = item_of ? item_of[i] : i;
}

bool sameAttributes(const SkinnedMesh& m, uint32_t a, uint32_t b) {
    if (a == b) return true;
    if (m.hasNormals() && std::memcmp(&m.normals[a], &m.normals[b], sizeof(Vec3)) != 0) return false;
    if (m.hasUv0() && std::memcmp(&m.uv0[a], &m.uv0[b], sizeof(Vec2)) != 0) return false;
    const size_t sa = static_cast<size_t>(a) * kMaxInfluences, sb = static_cast<size_t>(b) * kMaxInfluences;
    return std::memcmp(&m.joints[sa], &m.joints[sb], sizeof(uint16_t) * kMaxInfluences) == 0 &&
           std::memcmp(&m.weights[sa], &m.weights[sb], sizeof(float) * kMaxInfluences) == 0;
}

constexpr uint32_t kNextCorner[3] = {1, 2, 0};
constexpr uint32_t kPrevCorner[3] = {2, 0, 1};

}  // namespace

Result buildBindGraphMesh(const SkinnedMesh& mesh, const char* context, const Logger& log, BindGraphMesh& out) {
    return buildBindGraphMeshParts(mesh, context, log, true, out);
}

Result buildBindGraphMeshParts(const SkinnedMesh& mesh, const char* context, const Logger& log, bool dual_graph,
                               BindGraphMesh& out) {
    const uint32_t nv = mesh.vertexCount();
    const uint32_t nt = mesh.triangleCount();
    if (nv == 0 || nt == 0) return fail(log, Result::InvalidData, "%s: the mesh has no triangles", context);

    weldPositions(mesh, out);
    const uint32_t nw = out.weldedCount();
    buildCsr(nw, nv, out.welded_of_source.data(), nullptr, out.wedge_first, out.wedges);

    out.triangle_material.assign(nt, 0);
    for (uint32_t r = 0; r < mesh.materials.size(); ++r)
        for (uint32_t t = 0; t < mesh.materials[r].triangle_count; ++t)
            out.triangle_material[mesh.materials[r].first_triangle + t] = r;
    out.range_material_key.assign(std::max<size_t>(1, mesh.materials.size()), 0);
    std::map<int32_t, uint32_t> first_of_material;  // O(ranges log ranges)
    for (uint32_t r = 0; r < mesh.materials.size(); ++r)
        out.range_material_key[r] = first_of_material.emplace(mesh.materials[r].material, r).first->second;
    const uint32_t* key = out.range_material_key.data();

    out.welded_indices.resize(static_cast<size_t>(nt) * 3);
    out.vertex_flags.assign(nw, 0);
    out.degenerate_triangles = 0;
    std::vector<uint32_t> corner_key(static_cast<size_t>(nt) * 3);
    for (uint32_t t = 0; t < nt; ++t) {
        uint32_t* w = &out.welded_indices[static_cast<size_t>(t) * 3];
        for (uint32_t i = 0; i < 3; ++i) w[i] = out.welded_of_source[mesh.indices[static_cast<size_t>(t) * 3 + i]];
        const bool degenerate = w[0] == w[1] || w[1] == w[2] || w[2] == w[0];
        for (uint32_t i = 0; i < 3; ++i) {
            corner_key[t * 3 + i] = degenerate ? kNoTriangle : w[i];
            if (degenerate) out.vertex_flags[w[i]] |= kVertexNonManifold;
        }
        out.degenerate_triangles += degenerate;
    }
    // Fans of corner ids (t * 3 + corner), ascending, then split into the triangle and, per
    // fan entry, the welded vertices after and before the fan's vertex in that triangle.
    buildCsr(nw, nt * 3, corner_key.data(), nullptr, out.fan_first, out.fan);
    const size_t fan_size = out.fan.size();
    std::vector<uint32_t> fan_next(fan_size), fan_prev(fan_size);
    std::vector<uint8_t> fan_corner(fan_size);
    for (size_t f = 0; f < fan_size; ++f) {
        const uint32_t corner_id = out.fan[f];
        const uint32_t t = corner_id / 3, c = corner_id % 3;
        const uint32_t* w = &out.welded_indices[static_cast<size_t>(t) * 3];
        fan_next[f] = w[kNextCorner[c]];
        fan_prev[f] = w[kPrevCorner[c]];
        fan_corner[f] = static_cast<uint8_t>(c);
        out.fan[f] = t;
    }

    // Dual graph and edge classes, from the fans (no global edge sort): edge i of t runs
    // from p = w[i] to q = w[i + 1]; the other triangles of p's fan that contain q share it.
    // Per p, each q met in its fan gets the count and the sum of the fan entries holding it
    // (count 2: the other entry is the sum minus this one). The links also give the fan's
    // connected pieces (union-find over its entries): more than one is a bow-tie.
    out.adjacency.assign(dual_graph ? static_cast<size_t>(nt) * 3 : 0, kNoTriangle);
    out.edge_flags.assign(dual_graph ? static_cast<size_t>(nt) * 3 : 0, 0);
    out.boundary_edges = out.seam_edges = out.material_border_edges = out.non_manifold_edges = 0;
    // Per q: the p whose fan last met it, then the count and the sum for that p (one record:
    // one cache line per visit).
    struct Neighbour {
        uint32_t owner, count, sum;
    };
    std::vector<Neighbour> neighbour(nw, Neighbour{kNoTriangle, 0, 0});
    std::vector<uint32_t> piece;
    for (uint32_t p = 0; p < nw; ++p) {
        const uint32_t f0 = out.fan_first[p], f1 = out.fan_first[p + 1];
        if (f0 == f1) continue;
        for (uint32_t f = f0; f < f1; ++f)
            for (const uint32_t q : {fan_next[f], fan_prev[f]}) {
                Neighbour& nq = neighbour[q];
                if (nq.owner != p) nq = Neighbour{p, 0, 0};
                ++nq.count;
                nq.sum += f;
            }
        piece.resize(f1 - f0);
        for (uint32_t k = 0; k < f1 - f0; ++k) piece[k] = k;
        const auto root = [&](uint32_t k) {
            while (piece[k] != k) k = piece[k] = piece[piece[k]];
            return k;
        };
        uint32_t pieces = f1 - f0;
        bool mixed_material = false;
        for (uint32_t e = f0; e < f1; ++e) {
            const uint32_t t = out.fan[e], i = fan_corner[e], q = fan_next[e];
            mixed_material |= key[out.triangle_material[t]] != key[out.triangle_material[out.fan[f0]]];
            const uint32_t matches = neighbour[q].count - 1;  // t itself holds q once
            uint8_t flags = 0;
            if (matches == 0) {
                flags = kEdgeBoundary;
                ++out.boundary_edges;
            } else if (matches > 1) {
                flags = kEdgeNonManifold;
                uint32_t smallest = t;
                for (uint32_t f = f0; f < f1; ++f)
                    if (f != e && (fan_next[f] == q || fan_prev[f] == q)) smallest = std::min(smallest, out.fan[f]);
                out.non_manifold_edges += smallest == t;
            } else {
                const uint32_t other_entry = neighbour[q].sum - e;
                const uint32_t other = out.fan[other_entry];
                if (fan_prev[other_entry] != q) {  // same direction in both: orientation flips here
                    flags = kEdgeNonManifold;
                    out.non_manifold_edges += t < other;
                } else {
                    const uint32_t cp = fan_corner[other_entry], cq = kPrevCorner[cp];
                    if (dual_graph) out.adjacency[t * 3 + i] = other;
                    const uint32_t ra = root(e - f0), rb = root(other_entry - f0);
                    if (ra != rb) {
                        piece[ra] = rb;
                        --pieces;
                    }
                    const uint32_t sp = mesh.indices[t * 3 + i], sq = mesh.indices[t * 3 + kNextCorner[i]];
                    const uint32_t up = mesh.indices[other * 3 + cp], uq = mesh.indices[other * 3 + cq];
                    if (!sameAttributes(mesh, sp, up) || !sameAttributes(mesh, sq, uq)) {
                        flags |= kEdgeSeam;
                        out.seam_edges += t < other;
                    }
                    if (key[out.triangle_material[t]] != key[out.triangle_material[other]]) {
                        flags |= kEdgeMaterialBorder;
                        out.material_border_edges += t < other;
                    }
                }
            }
            if (dual_graph) out.edge_flags[t * 3 + i] = flags;
            uint8_t vflags = 0;
            if (flags & kEdgeBoundary) vflags |= kVertexBoundary;
            if (flags & kEdgeNonManifold) vflags |= kVertexNonManifold;
            if (flags & kEdgeSeam) vflags |= kVertexSeam;
            if (flags & kEdgeMaterialBorder) vflags |= kVertexMaterialBorder;
            out.vertex_flags[p] |= vflags;
            out.vertex_flags[q] |= vflags;
        }
        if (mixed_material) out.vertex_flags[p] |= kVertexMaterialBorder;
        if (pieces != 1) out.vertex_flags[p] |= kVertexNonManifold;  // not one disk (bow-tie)
    }

    // Vertex classes: differing wedges (mixed materials and bow-ties are flagged above).
    out.non_manifold_vertices = 0;
    for (uint32_t w = 0; w < nw; ++w) {
        for (uint32_t k = out.wedge_first[w] + 1; k < out.wedge_first[w + 1]; ++k)
            if (!sameAttributes(mesh, out.wedges[out.wedge_first[w]], out.wedges[k])) out.vertex_flags[w] |= kVertexSeam;
        if (out.fan_first[w] == out.fan_first[w + 1]) continue;
        out.non_manifold_vertices += (out.vertex_flags[w] & kVertexNonManifold) != 0;
    }

    // Influence set per welded vertex (first wedge; differing wedges already lock it as a seam).
    out.influence_first.assign(dual_graph ? nw + 1 : 0, 0);
    out.influence_joints.clear();
    out.influence_weights.clear();
    for (uint32_t w = 0; w < nw && dual_graph; ++w) {
        const size_t base = static_cast<size_t>(out.wedges[out.wedge_first[w]]) * kMaxInfluences;
        for (uint32_t s = 0; s < kMaxInfluences && mesh.weights[base + s] > 0.0f; ++s) {
            out.influence_joints.push_back(mesh.joints[base + s]);
            out.influence_weights.push_back(mesh.weights[base + s]);
        }
        out.influence_first[w + 1] = static_cast<uint32_t>(out.influence_joints.size());
    }

    if (out.non_manifold_edges || out.non_manifold_vertices || out.degenerate_triangles)
        logf(log, LogLevel::Warning,
             "%s: non-manifold mesh (%u non-manifold edges, %u non-manifold vertices, %u degenerate triangles); "
             "their vertices are locked",
             context, out.non_manifold_edges, out.non_manifold_vertices, out.degenerate_triangles);
    return Result::Ok;
}

uint32_t countBoundaryEdges(const uint32_t* indices, uint32_t triangle_count, const uint32_t* welded_of) {
    std::vector<uint64_t> edges;
    edges.reserve(static_cast<size_t>(triangle_count) * 3);
    for (uint32_t t = 0; t < triangle_count; ++t) {
        const uint64_t w[3] = {welded_of[indices[t * 3]], welded_of[indices[t * 3 + 1]], welded_of[indices[t * 3 + 2]]};
        if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;  // degenerate: no edges (as in the BindGraphMesh)
        for (uint32_t i = 0; i < 3; ++i) {
            const uint64_t a = w[i], b = w[(i + 1) % 3];
            edges.push_back(a < b ? (a << 32 | b) : (b << 32 | a));
        }
    }
    std::sort(edges.begin(), edges.end());
    uint32_t boundary = 0;
    for (size_t i = 0; i < edges.size();) {
        size_t j = i;
        while (j < edges.size() && edges[j] == edges[i]) ++j;
        boundary += j - i == 1;
        i = j;
    }
    return boundary;
}

}  // namespace mlod
