#include "mlod/fidelity/point_triangle.hpp"

namespace mlod {
namespace {

// A triangle whose height over its longest edge is at most this is "thin": Ericson's region
// tests and barycentric weights lose their precision there (they subtract products of nearly
// equal size), so the edges are asked too and the nearer answer of the two kept.
constexpr float kThinHeight = 1e-2f;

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

// A degenerate triangle (coincident or collinear corners) is the union of its edges: the nearest
// of the three segments, each of which handles a zero length (its point).
Vec3 closestPointOnEdges(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) noexcept {
    const Vec3 e0 = closestPointOnSegment(p, a, b), e1 = closestPointOnSegment(p, b, c),
               e2 = closestPointOnSegment(p, c, a);
    const float q0 = distanceSquared(p, e0), q1 = distanceSquared(p, e1), q2 = distanceSquared(p, e2);
    return q0 <= q1 ? (q0 <= q2 ? e0 : e2) : (q1 <= q2 ? e1 : e2);
}

// Ericson's closest point. Every division is guarded: a zero denominator only happens on a
// degenerate triangle (a == b makes d1 == d3 == 0 in the ab region), where `exact` is cleared
// instead of dividing 0 by 0; so it is when the interior weights fall outside the triangle.
Vec3 regionClosestPoint(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, bool& exact) noexcept {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0f && d2 <= 0.0f) return a;

    const Vec3 bp = p - b;
    const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0f && d4 <= d3) return b;

    const float vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) {
        const float den = d1 - d3;
        exact = den > 0.0f;
        return exact ? a + ab * (d1 / den) : a;
    }

    const Vec3 cp = p - c;
    const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0f && d5 <= d6) return c;

    const float vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) {
        const float den = d2 - d6;
        exact = den > 0.0f;
        return exact ? a + ac * (d2 / den) : a;
    }

    const float va = d3 * d6 - d5 * d4;
    if (va <= 0.0f && (d4 - d3) >= 0.0f && (d5 - d6) >= 0.0f) {
        const float den = (d4 - d3) + (d5 - d6);
        exact = den > 0.0f;
        return exact ? b + (c - b) * ((d4 - d3) / den) : b;
    }

    const float denom = va + vb + vc;  // |ab x ac|^2: zero for collinear corners
    exact = denom > 0.0f;
    if (!exact) return a;
    const float v = vb / denom, w = vc / denom;
    exact = v >= 0.0f && w >= 0.0f && v + w <= 1.0f;
    return a + ab * v + ac * w;
}

bool isThin(const Vec3& a, const Vec3& b, const Vec3& c) noexcept {
    const Vec3 n = glm::cross(b - a, c - a);
    const float longest2 = glm::max(glm::max(glm::dot(b - a, b - a), glm::dot(c - b, c - b)), glm::dot(a - c, a - c));
    // height = |n| / longest; thin when height <= kThinHeight x longest (squared, no root).
    return glm::dot(n, n) <= kThinHeight * kThinHeight * longest2 * longest2;
}

}  // namespace

// A well-shaped triangle takes Ericson's answer as it is (bit-identical to before the thin
// rule). A thin or degenerate one (zero area, coincident or collinear corners) is never NaN:
// the nearer of its edges' answer and Ericson's when that one is a point of the triangle.
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) noexcept {
    bool exact = true;
    const Vec3 q = regionClosestPoint(p, a, b, c, exact);
    if (!isThin(a, b, c)) return q;
    const Vec3 e = closestPointOnEdges(p, a, b, c);
    return exact && distanceSquared(p, q) <= distanceSquared(p, e) ? q : e;
}

}  // namespace mlod
