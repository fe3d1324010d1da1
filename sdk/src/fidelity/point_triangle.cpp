#include "mlod/fidelity/point_triangle.hpp"

namespace mlod {
namespace {

Vec3 closestPointOnSegment(const Vec3& p, const Vec3& a, const Vec3& b) noexcept {
    const Vec3 ab = b - a;
    const float len2 = glm::dot(ab, ab);
    if (!(len2 > 0.0f)) return a;
    const float t = glm::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f);
    return a + ab * t;
}

float distanceSquared(const Vec3& p, const Vec3& q) noexcept {
    const Vec3 d = p - q;
    return glm::dot(d, d);
}

}  // namespace

Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) noexcept {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0f && d2 <= 0.0f) return a;

    const Vec3 bp = p - b;
    const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0f && d4 <= d3) return b;

    const float vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) return a + ab * (d1 / (d1 - d3));

    const Vec3 cp = p - c;
    const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0f && d5 <= d6) return c;

    const float vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) return a + ac * (d2 / (d2 - d6));

    const float va = d3 * d6 - d5 * d4;
    if (va <= 0.0f && (d4 - d3) >= 0.0f && (d5 - d6) >= 0.0f) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));

    const float denom = va + vb + vc;
    if (!(denom > 0.0f)) {
        // Degenerate (collinear corners): the nearest of the three edges.
        const Vec3 e0 = closestPointOnSegment(p, a, b), e1 = closestPointOnSegment(p, b, c),
                   e2 = closestPointOnSegment(p, c, a);
        const float q0 = distanceSquared(p, e0), q1 = distanceSquared(p, e1), q2 = distanceSquared(p, e2);
        return q0 <= q1 ? (q0 <= q2 ? e0 : e2) : (q1 <= q2 ? e1 : e2);
    }
    const float v = vb / denom, w = vc / denom;
    return a + ab * v + ac * w;
}

}  // namespace mlod
