#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "fidelity/shapes.hpp"
#include "mlod/fidelity/point_triangle.hpp"
#include "mlod/fidelity/surface_distance.hpp"
#include "support/test_support.hpp"

using namespace mlod;
using mlod::test::Soup;

namespace {

constexpr float kTwoPi = 6.28318530717958647692f;

SurfaceDistance distance(const Soup& a, const Soup& b, uint32_t samples = 2048) {
    test::CapturedLog log;
    SamplingOptions o;
    o.samples = samples;
    SurfaceDistance d;
    REQUIRE(symmetricDistance(a.view(), b.view(), o, log.logger(), d) == Result::Ok);
    return d;
}

bool sameBits(double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; }

// Deterministic points for brute-force comparisons (not the sampler under test).
Vec3 hashPoint(uint32_t i, float scale) {
    auto h = [](uint32_t x) {
        x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
        return static_cast<float>(x) / 4294967296.0f;
    };
    return Vec3(h(3 * i), h(3 * i + 1), h(3 * i + 2)) * scale;
}

}  // namespace

TEST_CASE("closest point on a triangle is on it and no farther than any point of it", "[fidelity]") {
    const Vec3 a(0, 0, 0), b(2, 0, 0), c(0.5f, 1.5f, 0.3f);
    for (uint32_t i = 0; i < 200; ++i) {
        const Vec3 p = hashPoint(i, 4.0f) - Vec3(1.0f);
        const Vec3 q = closestPointOnTriangle(p, a, b, c);
        // On the triangle: barycentric coordinates in [0, 1].
        const Vec3 n = glm::cross(b - a, c - a);
        const float area2 = glm::dot(n, n);
        const float u = glm::dot(glm::cross(c - b, q - b), n) / area2;
        const float v = glm::dot(glm::cross(a - c, q - c), n) / area2;
        CHECK(u >= -1e-5f);
        CHECK(v >= -1e-5f);
        CHECK(1.0f - u - v >= -1e-5f);
        const float best = glm::length(p - q);
        for (uint32_t k = 0; k <= 20; ++k)
            for (uint32_t l = 0; k + l <= 20; ++l) {
                const Vec3 x = a + (b - a) * (k / 20.0f) + (c - a) * (l / 20.0f);
                CHECK(best <= glm::length(p - x) + 1e-5f);
            }
    }
}

TEST_CASE("degenerate triangles give the distance to their segment", "[fidelity]") {
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(2, 0, 0);  // collinear
    CHECK(pointTriangleDistanceSquared(Vec3(0.5f, 1, 0), a, b, c) == Approx(1.0f));
    CHECK(pointTriangleDistanceSquared(Vec3(3, 0, 0), a, b, c) == Approx(1.0f));
    CHECK(pointTriangleDistanceSquared(Vec3(1, 1, 1), a, a, a) == Approx(3.0f));  // a point
}

namespace {

// The nearest point of a segment by dense sampling: independent of the code under test.
float sampledSegmentDistanceSquared(const Vec3& p, const Vec3& a, const Vec3& b) {
    float best = INFINITY;
    for (uint32_t k = 0; k <= 2000; ++k) {
        const Vec3 d = p - (a + (b - a) * (k / 2000.0f));
        best = std::min(best, glm::dot(d, d));
    }
    return best;
}

}  // namespace

TEST_CASE("zero-area triangles (coincident or collinear corners, in every order) give a finite distance to their edges",
          "[fidelity]") {
    // Two coincident corners made the edge-region divisions 0/0 (NaN) before; every corner order.
    const Vec3 o(0.3f, -0.2f, 0.1f), q(1.7f, 0.4f, -0.5f), m = o + (q - o) * 0.4f, far = o + (q - o) * 2.5f;
    const Vec3 shapes[][3] = {{o, o, q}, {o, q, o}, {q, o, o}, {o, o, o},   // coincident
                              {o, m, q}, {m, o, q}, {o, q, m}, {q, far, o}, {far, o, m}};  // collinear
    for (const auto& t : shapes)
        for (uint32_t i = 0; i < 300; ++i) {
            const Vec3 p = hashPoint(20000 + i, 5.0f) - Vec3(2.0f);
            const float got = pointTriangleDistanceSquared(p, t[0], t[1], t[2]);
            REQUIRE(std::isfinite(got));
            const float want = std::min({sampledSegmentDistanceSquared(p, t[0], t[1]),
                                         sampledSegmentDistanceSquared(p, t[1], t[2]),
                                         sampledSegmentDistanceSquared(p, t[2], t[0])});
            CHECK(got <= want + 1e-5f);  // the sampled segment can only be farther
            CHECK(got >= want - 1e-3f * (1.0f + want));
        }
    // A point on the line, past the ends and between them.
    CHECK(pointTriangleDistanceSquared(q + (q - o), o, o, q) == Approx(glm::dot(q - o, q - o)));
    CHECK(pointTriangleDistanceSquared(m, q, o, o) == Approx(0.0f).margin(1e-6));
}

TEST_CASE("a mesh with a zero-area triangle has a finite surface distance, as if the triangle were not there",
          "[fidelity]") {
    const Soup square = test::makeSquare();
    // First (the nearest-triangle search starts from triangle 0): a sliver whose first two
    // corners coincide, on the square's edge, and a collinear one; then the square.
    Soup with;
    with.positions = {Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 0, 0), Vec3(0.5f, 0.5f, 0), Vec3(1, 1, 0)};
    for (uint32_t v = 0; v < 6; ++v) with.indices.push_back(v);
    for (const uint32_t i : square.indices) with.indices.push_back(i + 6);
    with.positions.insert(with.positions.end(), square.positions.begin(), square.positions.end());
    const Soup lifted = test::makeSquare(0.25f);
    for (const SurfaceDistance& d : {distance(with, lifted), distance(lifted, with), distance(with, with)}) {
        CHECK(std::isfinite(d.rms));
        CHECK(std::isfinite(d.max));
    }
    CHECK(distance(with, lifted).rms == Approx(0.25).epsilon(1e-5));
    CHECK(distance(with, lifted).max == Approx(0.25).epsilon(1e-5));
    CHECK(distance(with, square).max < 1e-6);
}

TEST_CASE("the BVH finds the same nearest distance as brute force", "[fidelity]") {
    Soup soup;
    for (uint32_t t = 0; t < 300; ++t) {
        const Vec3 base = hashPoint(1000 + t, 10.0f);
        for (uint32_t k = 0; k < 3; ++k) {
            soup.positions.push_back(base + hashPoint(5000 + 3 * t + k, 1.0f));
            soup.indices.push_back(3 * t + k);
        }
    }
    TriangleBvh bvh;
    bvh.build(soup.view());
    REQUIRE(bvh.triangleCount() == 300);
    for (uint32_t i = 0; i < 300; ++i) {
        const Vec3 p = hashPoint(9000 + i, 12.0f) - Vec3(1.0f);
        float brute = INFINITY;
        for (uint32_t t = 0; t < 300; ++t)
            brute = std::min(brute, pointTriangleDistanceSquared(p, soup.positions[3 * t], soup.positions[3 * t + 1],
                                                                 soup.positions[3 * t + 2]));
        CHECK(bvh.nearest(p).distance_squared == brute);
        CHECK(bvh.nearest(p, i % 300).distance_squared == brute);  // any hint, same answer
    }
}

TEST_CASE("samples are area-weighted, on the surface, and as many as asked", "[fidelity]") {
    // Two triangles: the second has three times the area of the first.
    Soup s;
    s.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(5, 0, 0), Vec3(8, 0, 0), Vec3(5, 1, 0)};
    s.indices = {0, 1, 2, 3, 4, 5};
    SamplingOptions o;
    o.samples = 1000;
    Array<Vec3> pts;
    sampleSurface(s.view(), o, pts);
    REQUIRE(pts.size() == 1000);
    uint32_t on_second = 0;
    for (const Vec3& p : pts) {
        const bool first = pointTriangleDistanceSquared(p, s.positions[0], s.positions[1], s.positions[2]) < 1e-10f;
        const bool second = pointTriangleDistanceSquared(p, s.positions[3], s.positions[4], s.positions[5]) < 1e-10f;
        CHECK((first || second));
        on_second += second;
    }
    // Stratified: the split matches the area fraction to within one sample.
    CHECK(on_second >= 749);
    CHECK(on_second <= 751);
}

TEST_CASE("a surface's distance to itself is zero", "[fidelity]") {
    const Soup bumpy = test::makeGrid(30, 2.0f, [](float x, float y) { return 0.2f * std::sin(3 * x) * std::cos(2 * y); });
    const SurfaceDistance d = distance(bumpy, bumpy);
    CHECK(d.max < 1e-6);
    CHECK(d.rms < 1e-6);
    CHECK(d.a_to_b.samples == 2048);
    CHECK(d.b_to_a.samples == 2048);
}

TEST_CASE("a unit square against the same square offset by h: rms = max = h", "[fidelity]") {
    for (float h : {0.001f, 0.1f, 2.5f}) {
        const SurfaceDistance d = distance(test::makeSquare(0.0f), test::makeSquare(h));
        CHECK(d.rms == Approx(h).epsilon(1e-5));
        CHECK(d.max == Approx(h).epsilon(1e-5));
        CHECK(d.a_to_b.rms() == Approx(h).epsilon(1e-5));
        CHECK(d.b_to_a.max == Approx(h).epsilon(1e-5));
    }
}

TEST_CASE("a cube translated by t is t away at most (Hausdorff = t)", "[fidelity]") {
    for (float t : {0.05f, 0.3f}) {
        const Soup a = test::makeCube();
        const SurfaceDistance d = distance(a, test::translated(a, Vec3(t, 0, 0)), 4096);
        CHECK(d.max == Approx(t).epsilon(1e-3));
        CHECK(d.max <= t * (1 + 1e-5));
        CHECK(d.rms > 0.0);
        CHECK(d.rms < t);  // the side faces overlap
    }
}

TEST_CASE("a plane against a finely tessellated bumpy plane", "[fidelity]") {
    // z = A sin(2 pi k x) sin(2 pi k y) over whole periods: from the bumps to the plane the
    // distance is |z| exactly, so its RMS is A / 2 and its max A. The other way is at most |z|.
    const float amplitude = 0.01f;
    const float k = 2.0f;
    const Soup flat = test::makeGrid(4, 1.0f, [](float, float) { return 0.0f; });
    const Soup bumpy = test::makeGrid(160, 1.0f, [&](float x, float y) {
        return amplitude * std::sin(kTwoPi * k * x) * std::sin(kTwoPi * k * y);
    });
    const SurfaceDistance d = distance(bumpy, flat, 8192);
    CHECK(d.a_to_b.rms() == Approx(amplitude / 2).epsilon(0.02));
    CHECK(d.a_to_b.max == Approx(amplitude).epsilon(0.01));
    CHECK(d.b_to_a.max <= amplitude * 1.0001);
    CHECK(d.b_to_a.rms() == Approx(amplitude / 2).epsilon(0.03));
    CHECK(d.max == Approx(amplitude).epsilon(0.01));
}

TEST_CASE("the surface distance is symmetric and deterministic to the bit", "[fidelity]") {
    const Soup a = test::makeGrid(20, 1.0f, [](float x, float y) { return 0.1f * std::sin(5 * x + y); });
    const Soup b = test::translated(test::makeCube(), Vec3(0.2f, -0.1f, 0.05f));
    const SurfaceDistance ab = distance(a, b), ba = distance(b, a), ab2 = distance(a, b);
    CHECK(sameBits(ab.rms, ba.rms));
    CHECK(sameBits(ab.max, ba.max));
    CHECK(sameBits(ab.a_to_b.sum_squared, ba.b_to_a.sum_squared));
    CHECK(sameBits(ab.rms, ab2.rms));
    CHECK(sameBits(ab.max, ab2.max));
    CHECK(ab.rms > 0.0);
}

TEST_CASE("more samples do not change a converged distance much", "[fidelity]") {
    const Soup a = test::makeGrid(20, 1.0f, [](float x, float) { return 0.05f * x * x; });
    const Soup b = test::makeSquare(0.0f);
    const double coarse = distance(a, b, 512).rms, fine = distance(a, b, 8192).rms;
    CHECK(coarse == Approx(fine).epsilon(0.02));
}

TEST_CASE("bad meshes are refused with a message", "[fidelity]") {
    const Soup good = test::makeSquare();
    SamplingOptions o;
    SurfaceDistance d;
    {
        test::CapturedLog log;
        CHECK(symmetricDistance(PosedMesh{}, good.view(), o, log.logger(), d) == Result::InvalidArgument);
        CHECK(log.contains("a: the mesh has no vertices"));
    }
    {
        Soup bad = good;
        bad.indices[4] = 9;
        test::CapturedLog log;
        CHECK(symmetricDistance(good.view(), bad.view(), o, log.logger(), d) == Result::InvalidArgument);
        CHECK(log.contains("b: index 4 is 9"));
    }
    {
        Soup bad = good;
        bad.positions[2].y = NAN;
        test::CapturedLog log;
        CHECK(symmetricDistance(good.view(), bad.view(), o, log.logger(), d) == Result::InvalidArgument);
        CHECK(log.contains("non-finite"));
    }
    {
        PosedMesh no_triangles = good.view();
        no_triangles.triangle_count = 0;
        test::CapturedLog log;
        CHECK(symmetricDistance(good.view(), no_triangles, o, log.logger(), d) == Result::InvalidArgument);
        CHECK(log.contains("no triangles"));
    }
}

TEST_CASE("a surface of zero area is measured from its corners", "[fidelity]") {
    Soup flat;
    flat.positions = {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(2, 0, 1)};  // collinear: no area
    flat.indices = {0, 1, 2};
    const Soup square = test::makeGrid(2, 2.0f, [](float, float) { return 0.0f; });
    const SurfaceDistance d = distance(flat, square, 64);
    CHECK(d.a_to_b.max == Approx(1.0));
    CHECK(d.a_to_b.rms() == Approx(1.0));
}

TEST_CASE("the max includes the vertices, so a spike's tip is never missed", "[fidelity]") {
    // A four-sided pyramid of height 1 over the unit square, against the square itself.
    Soup spike;
    spike.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0.5f, 0.5f, 1.0f)};
    spike.indices = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
    const Soup square = test::makeSquare();
    test::CapturedLog log;
    SamplingOptions o;
    o.samples = 64;
    SurfaceDistance with_vertices, without;
    REQUIRE(symmetricDistance(spike.view(), square.view(), o, log.logger(), with_vertices) == Result::Ok);
    o.vertices_in_max = false;
    REQUIRE(symmetricDistance(spike.view(), square.view(), o, log.logger(), without) == Result::Ok);
    CHECK(with_vertices.max == Approx(1.0).epsilon(1e-6));
    CHECK(without.max < 1.0);
    CHECK(with_vertices.rms == without.rms);  // the RMS stays over the area samples only
}
