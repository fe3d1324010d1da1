#include "mesh/component_removal.hpp"

#include <algorithm>
#include <cmath>

namespace mlod {
namespace {

constexpr uint32_t kNone = 0xFFFFFFFFu;

uint32_t findRoot(std::pmr::vector<uint32_t>& parent, uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
}

struct Piece {
    double area = 0.0;
    Vec3 centroid_sum{0.0f};  // area-weighted triangle centroids (plain centroids when the area is 0)
    uint32_t triangles = 0;
    uint32_t first_triangle = kNone;
};

}  // namespace

void planComponentRemovals(const std::pmr::vector<uint32_t>& live, const uint32_t* tri_nodes, const Vec3* node_positions,
                           uint32_t node_count, ComponentPlan& out) {
    std::pmr::memory_resource* r = out.triangles.get_allocator().resource();
    out.triangles.clear();
    out.removals.clear();
    std::pmr::vector<uint32_t> parent(node_count, r);
    for (uint32_t i = 0; i < node_count; ++i) parent[i] = i;
    for (const uint32_t t : live) {
        const uint32_t* k = &tri_nodes[static_cast<size_t>(t) * 3];
        const uint32_t a = findRoot(parent, k[0]);
        parent[findRoot(parent, k[1])] = a;
        parent[findRoot(parent, k[2])] = a;
    }
    // One piece per root, numbered in the order their first live triangle comes.
    std::pmr::vector<uint32_t> piece_of_root(node_count, kNone, r);
    std::pmr::vector<Piece> pieces(r);
    std::pmr::vector<uint32_t> piece_of_triangle(live.size(), r);
    for (size_t i = 0; i < live.size(); ++i) {
        const uint32_t* k = &tri_nodes[static_cast<size_t>(live[i]) * 3];
        const uint32_t root = findRoot(parent, k[0]);
        if (piece_of_root[root] == kNone) {
            piece_of_root[root] = static_cast<uint32_t>(pieces.size());
            pieces.push_back(Piece{});
        }
        Piece& p = pieces[piece_of_root[root]];
        const Vec3 &q0 = node_positions[k[0]], &q1 = node_positions[k[1]], &q2 = node_positions[k[2]];
        const float area = 0.5f * glm::length(glm::cross(q1 - q0, q2 - q0));
        p.area += area;
        p.centroid_sum += (q0 + q1 + q2) * (area > 0.0f ? area / 3.0f : 1.0f / 3.0f);
        ++p.triangles;
        p.first_triangle = std::min(p.first_triangle, live[i]);
        piece_of_triangle[i] = piece_of_root[root];
    }
    if (pieces.size() < 2) return;
    uint32_t largest = 0;
    for (uint32_t i = 1; i < pieces.size(); ++i) {
        const Piece &p = pieces[i], &l = pieces[largest];
        if (p.area > l.area || (p.area == l.area && p.triangles > l.triangles)) largest = i;
    }
    // The largest piece's nodes (each once), for the representatives.
    std::pmr::vector<uint8_t> seen(node_count, 0, r);
    std::pmr::vector<uint32_t> anchor(r);
    for (size_t i = 0; i < live.size(); ++i) {
        if (piece_of_triangle[i] != largest) continue;
        const uint32_t* k = &tri_nodes[static_cast<size_t>(live[i]) * 3];
        for (uint32_t c = 0; c < 3; ++c)
            if (!seen[k[c]]) {
                seen[k[c]] = 1;
                anchor.push_back(k[c]);
            }
    }
    std::sort(anchor.begin(), anchor.end());
    // Triangles grouped by piece (counting sort; ascending ids inside a piece as `live` is).
    std::pmr::vector<uint32_t> start(pieces.size() + 1, 0, r);
    for (const uint32_t p : piece_of_triangle) ++start[p + 1];
    for (size_t p = 0; p < pieces.size(); ++p) start[p + 1] += start[p];
    out.triangles.resize(live.size());
    std::pmr::vector<uint32_t> fill(start.begin(), start.end() - 1, r);
    for (size_t i = 0; i < live.size(); ++i) out.triangles[fill[piece_of_triangle[i]]++] = live[i];
    for (uint32_t p = 0; p < pieces.size(); ++p) {
        if (p == largest) continue;
        const Piece& piece = pieces[p];
        const double weight = piece.area > 0.0 ? piece.area : static_cast<double>(piece.triangles);
        const Vec3 centroid = piece.centroid_sum / static_cast<float>(weight);
        uint32_t best = anchor.front();
        float best_d2 = INFINITY;
        for (const uint32_t n : anchor) {
            const Vec3 d = node_positions[n] - centroid;
            const float d2 = glm::dot(d, d);
            if (d2 < best_d2) {
                best_d2 = d2;
                best = n;
            }
        }
        out.removals.push_back({start[p], start[p + 1] - start[p], best, static_cast<float>(piece.area) * best_d2});
    }
    std::sort(out.removals.begin(), out.removals.end(), [&](const ComponentRemoval& a, const ComponentRemoval& b) {
        if (a.cost != b.cost) return a.cost < b.cost;
        return out.triangles[a.first] < out.triangles[b.first];
    });
}

}  // namespace mlod
