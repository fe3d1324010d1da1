// Closest point of a triangle to a point (Ericson, Real-Time Collision Detection 5.1.5),
// robust to degenerate (zero-area: coincident or collinear corners) and thin triangles: never NaN.
#pragma once
#include "mlod/core/math.hpp"

namespace mlod {

Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) noexcept;

inline float pointTriangleDistanceSquared(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) noexcept {
    const Vec3 d = p - closestPointOnTriangle(p, a, b, c);
    return glm::dot(d, d);
}

}  // namespace mlod
