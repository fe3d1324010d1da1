#include "mlod/fidelity/triangle_bvh.hpp"

#include <algorithm>
#include <limits>

#include "mlod/fidelity/point_triangle.hpp"

namespace mlod {
namespace {

constexpr uint32_t kLeafSize = 4;
constexpr uint32_t kMaxDepth = 64;  // a median split halves the count: depth stays near log2(n)

float boxDistanceSquared(const Vec3& p, const Vec3& lo, const Vec3& hi) noexcept {
    const Vec3 d = glm::max(glm::max(lo - p, p - hi), Vec3(0.0f));
    return glm::dot(d, d);
}

}  // namespace

void TriangleBvh::build(const PosedMesh& mesh) {
    const uint32_t n = mesh.triangle_count;
    corners_.resize(static_cast<size_t>(n) * 3);
    order_.resize(n);
    slot_of_.resize(n);
    nodes_.clear();
    nodes_.reserve(n > 0 ? 2 * ((n + kLeafSize - 1) / kLeafSize) : 1);
    Array<Vec3> centroids(corners_.get_allocator().resource());
    centroids.resize(n);
    for (uint32_t t = 0; t < n; ++t) {
        order_[t] = t;
        centroids[t] = (mesh.positions[mesh.indices[3 * t]] + mesh.positions[mesh.indices[3 * t + 1]] +
                        mesh.positions[mesh.indices[3 * t + 2]]) * (1.0f / 3.0f);
    }
    // Corners first in original order; the split reorders order_, corners are gathered after.
    Array<Vec3> original(corners_.get_allocator().resource());
    original.resize(static_cast<size_t>(n) * 3);
    for (uint32_t i = 0; i < 3 * n; ++i) original[i] = mesh.positions[mesh.indices[i]];

    nodes_.push_back(Node{Vec3(0.0f), Vec3(0.0f), 0, n});
    // Explicit stack of nodes to split (no recursion).
    uint32_t stack[kMaxDepth * 2];
    uint32_t top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const uint32_t node = stack[--top];
        Node& nd = nodes_[node];
        Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
        Vec3 clo = lo, chi = hi;
        for (uint32_t i = nd.first; i < nd.first + nd.count; ++i) {
            const uint32_t t = order_[i];
            for (uint32_t k = 0; k < 3; ++k) {
                lo = glm::min(lo, original[3 * t + k]);
                hi = glm::max(hi, original[3 * t + k]);
            }
            clo = glm::min(clo, centroids[t]);
            chi = glm::max(chi, centroids[t]);
        }
        nd.lo = lo;
        nd.hi = hi;
        if (nd.count <= kLeafSize || top + 2 > kMaxDepth * 2) continue;
        const Vec3 extent = chi - clo;
        const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
        const uint32_t first = nd.first, count = nd.count, half = count / 2;
        // Median by centroid, ties broken by triangle index: deterministic across libraries.
        std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                         [&](uint32_t x, uint32_t y) {
                             const float cx = centroids[x][axis], cy = centroids[y][axis];
                             return cx < cy || (cx == cy && x < y);
                         });
        const uint32_t left = static_cast<uint32_t>(nodes_.size());
        nodes_[node].first = left;
        nodes_[node].count = 0;
        nodes_.push_back(Node{Vec3(0.0f), Vec3(0.0f), first, half});
        nodes_.push_back(Node{Vec3(0.0f), Vec3(0.0f), first + half, count - half});
        stack[top++] = left;
        stack[top++] = left + 1;
    }
    for (uint32_t i = 0; i < n; ++i) {
        const uint32_t t = order_[i];
        slot_of_[t] = i;
        for (uint32_t k = 0; k < 3; ++k) corners_[3 * i + k] = original[3 * t + k];
    }
}

TriangleBvh::Nearest TriangleBvh::nearest(const Vec3& p, uint32_t hint) const noexcept {
    Nearest best{std::numeric_limits<float>::infinity(), 0};
    if (nodes_.empty() || corners_.empty()) return best;
    if (hint < slot_of_.size()) {
        const uint32_t s = slot_of_[hint];
        best = {pointTriangleDistanceSquared(p, corners_[3 * s], corners_[3 * s + 1], corners_[3 * s + 2]), hint};
    }
    uint32_t stack[kMaxDepth * 2 + 2];
    uint32_t top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& nd = nodes_[stack[--top]];
        if (boxDistanceSquared(p, nd.lo, nd.hi) >= best.distance_squared) continue;
        if (nd.count > 0) {
            for (uint32_t s = nd.first; s < nd.first + nd.count; ++s) {
                const float d = pointTriangleDistanceSquared(p, corners_[3 * s], corners_[3 * s + 1], corners_[3 * s + 2]);
                // The distance found is the true minimum whatever the hint; only a tie's triangle may differ.
                if (d < best.distance_squared) best = {d, order_[s]};
            }
            continue;
        }
        // Nearer child last on the stack, so it is visited first.
        const Node& l = nodes_[nd.first];
        const Node& r = nodes_[nd.first + 1];
        const float dl = boxDistanceSquared(p, l.lo, l.hi), dr = boxDistanceSquared(p, r.lo, r.hi);
        if (dl < dr) {
            stack[top++] = nd.first + 1;
            stack[top++] = nd.first;
        } else {
            stack[top++] = nd.first;
            stack[top++] = nd.first + 1;
        }
    }
    return best;
}

}  // namespace mlod
