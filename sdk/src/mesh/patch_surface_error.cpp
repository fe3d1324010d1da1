#include "mesh/patch_surface_error.hpp"

#include <cmath>

#include "mlod/fidelity/point_triangle.hpp"

namespace mlod {
namespace {

// Barycentric sample points of a triangle: its corners, edge midpoints, centroid and three
// interior points (a fixed set: deterministic, and fine enough for a patch of a few triangles).
constexpr float kSamples[10][2] = {{0.0f, 0.0f},         {1.0f, 0.0f},         {0.0f, 1.0f},        {0.5f, 0.0f},
                                   {0.5f, 0.5f},         {0.0f, 0.5f},         {1.0f / 3, 1.0f / 3}, {2.0f / 3, 1.0f / 6},
                                   {1.0f / 6, 2.0f / 3}, {1.0f / 6, 1.0f / 6}};
constexpr uint32_t kSampleCount = 10;

// Area-weighted squared distance of `from`'s samples to the nearest triangle of `to` (one pose).
double directed(const Vec3* from, uint32_t from_count, const Vec3* to, uint32_t to_count) noexcept {
    double sum = 0.0;
    for (uint32_t t = 0; t < from_count; ++t) {
        const Vec3 &a = from[t * 3], &b = from[t * 3 + 1], &c = from[t * 3 + 2];
        const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
        if (!(area > 0.0)) continue;
        double part = 0.0;
        for (const auto& s : kSamples) {
            const Vec3 p = a + (b - a) * s[0] + (c - a) * s[1];
            float best = INFINITY;
            for (uint32_t u = 0; u < to_count; ++u) {
                const float d = pointTriangleDistanceSquared(p, to[u * 3], to[u * 3 + 1], to[u * 3 + 2]);
                best = d < best ? d : best;
            }
            part += best < INFINITY ? best : 0.0f;
        }
        sum += area * part / kSampleCount;
    }
    return sum;
}

}  // namespace

double patchReplacementError(const Vec3* removed, uint32_t removed_count, const Vec3* added, uint32_t added_count,
                             uint32_t poses) noexcept {
    double total = 0.0;
    for (uint32_t p = 0; p < poses; ++p) {
        const Vec3* r = removed + static_cast<size_t>(p) * removed_count * 3;
        const Vec3* a = added + static_cast<size_t>(p) * added_count * 3;
        total += directed(r, removed_count, a, added_count) + directed(a, added_count, r, removed_count);
    }
    return total;
}

}  // namespace mlod
