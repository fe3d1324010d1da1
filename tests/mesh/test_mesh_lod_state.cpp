#include <catch2/catch.hpp>

#include <algorithm>
#include <set>
#include <vector>

#include "mesh/mesh_test_util.hpp"
#include "mlod/mesh/mesh_lod_state.hpp"
#include "mlod/mesh/shared_mesh_levels.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

// Triangle area facing +Z (toward an eye far out on +Z) vs facing -Z, in the current mesh.
void facingCounts(const MeshLod& lod, const MeshLodState& s, uint32_t& front, uint32_t& back) {
    front = back = 0;
    for (uint32_t t : test::activeTriangles(s)) {
        const uint32_t* k = &lod.triangles[t * 3];
        const Vec3 a = lod.vertices.positions[k[0]], b = lod.vertices.positions[k[1]], c = lod.vertices.positions[k[2]];
        const float nz = glm::cross(b - a, c - a).z;
        if (nz > 0.0f) ++front;
        else ++back;
    }
}

}  // namespace

TEST_CASE("View-dependent LoD collapses back-facing and off-screen patches first", "[mesh]") {
    Asset a;
    test::makeIcosphere(a, 4);
    MeshLodOptions o;
    o.eligibility = EligibilityRule::All;
    MeshLod lod;
    REQUIRE(ok(buildMeshLod(a, o, "ico", Logger{}, lod)));
    MeshLodState full;
    full.init(lod);
    uint32_t f0, b0;
    facingCounts(lod, full, f0, b0);

    // A mild reduction comes entirely from the far side: the near side stays as it was.
    const uint32_t mild = a.mesh.triangleCount() * 3 / 4;
    MeshLodState s;
    s.init(lod);
    MeshLodView view;
    view.eye = Vec3(0, 0, 20);
    REQUIRE(ok(s.setViewDependent(mild, view)));
    CHECK(s.triangleCount() <= mild);
    CHECK(s.triangleCount() + 4 > mild);
    CHECK(test::checkMeshInvariants(lod, s, 0) == "");
    uint32_t vf, vb;
    facingCounts(lod, s, vf, vb);
    CHECK(vf >= f0 * 95 / 100);
    CHECK(vb <= b0 * 60 / 100);

    // Halving: still more detail toward the eye than plain progressive LoD keeps.
    const uint32_t half = a.mesh.triangleCount() / 2;
    MeshLodState progressive;
    progressive.init(lod);
    REQUIRE(ok(progressive.setTriangleCount(half)));
    REQUIRE(ok(s.setViewDependent(half, view)));
    CHECK(s.triangleCount() <= half);
    uint32_t pf, pb;
    facingCounts(lod, progressive, pf, pb);
    facingCounts(lod, s, vf, vb);
    CHECK(vf > pf);
    CHECK(vf > vb);

    // The eye moves to the other side: detail follows it (refine near, coarsen far).
    view.eye = Vec3(0, 0, -20);
    REQUIRE(ok(s.setViewDependent(mild, view)));
    CHECK(s.triangleCount() <= mild);
    CHECK(test::checkMeshInvariants(lod, s, 0) == "");
    facingCounts(lod, s, vf, vb);
    CHECK(vb >= b0 * 90 / 100);  // a few patches stay coarse: their children straddle the silhouette
    CHECK(vf <= f0 * 60 / 100);

    // Frustum: only the half x > 0 is inside. Among the triangles facing the eye, the
    // off-screen ones (x < 0) go coarse while the on-screen ones keep their detail.
    MeshLodView frustum;
    frustum.eye = Vec3(0, 0, 20);
    frustum.use_frustum = true;
    for (Vec4& p : frustum.planes) p = Vec4(0, 0, 0, 1);  // always inside
    frustum.planes[0] = Vec4(1, 0, 0, 0);                  // x >= 0
    MeshLodState fs;
    fs.init(lod);
    auto frontHalves = [&](const MeshLodState& st, uint32_t& left, uint32_t& right) {
        left = right = 0;
        for (uint32_t t : test::activeTriangles(st)) {
            const uint32_t* k = &lod.triangles[t * 3];
            const Vec3 p0 = lod.vertices.positions[k[0]], p1 = lod.vertices.positions[k[1]], p2 = lod.vertices.positions[k[2]];
            if (glm::cross(p1 - p0, p2 - p0).z <= 0.0f) continue;
            (p0.x + p1.x + p2.x > 0.0f ? right : left)++;
        }
    };
    uint32_t l0, r0, l1, r1;
    frontHalves(fs, l0, r0);
    REQUIRE(ok(fs.setViewDependent(a.mesh.triangleCount() * 6 / 10, frustum)));
    frontHalves(fs, l1, r1);
    CHECK(r1 >= r0 * 95 / 100);
    CHECK(l1 <= l0 * 80 / 100);

    // Back to full detail.
    REQUIRE(ok(s.setViewDependent(a.mesh.triangleCount(), view)));
    CHECK(s.triangleCount() == a.mesh.triangleCount());
    MeshLodView bad;
    bad.eye = Vec3(NAN);
    CHECK(s.setViewDependent(half, bad) == Result::InvalidArgument);
}

TEST_CASE("Shared levels: crowds share precomputed index buffers", "[mesh]") {
    Asset a;
    test::makeIcosphere(a, 3);
    MeshLodOptions o;
    o.eligibility = EligibilityRule::All;
    MeshLod lod;
    REQUIRE(ok(buildMeshLod(a, o, "ico", Logger{}, lod)));
    SharedMeshLevels levels;
    REQUIRE(ok(buildSharedMeshLevels(lod, 5, Logger{}, levels)));
    REQUIRE(levels.levelCount() == 5);
    CHECK(levels.levelTriangleCount(0) == a.mesh.triangleCount());
    CHECK(levels.levelTriangleCount(4) == lod.triangleCountAtLevel(lod.recordCount()));
    for (uint32_t l = 0; l + 1 < 5; ++l) CHECK(levels.levelTriangleCount(l + 1) < levels.levelTriangleCount(l));
    // Level 0 is the source index buffer; every level equals the per-character state at that level.
    CHECK(std::vector<uint32_t>(levels.levelIndices(0), levels.levelIndices(0) + a.mesh.indices.size()) ==
          std::vector<uint32_t>(a.mesh.indices.begin(), a.mesh.indices.end()));
    MeshLodState s;
    s.init(lod);
    for (uint32_t l = 0; l < 5; ++l) {
        REQUIRE(ok(s.setLevel(levels.record_level[l])));
        CHECK(s.triangleCount() == levels.levelTriangleCount(l));
    }
    uint32_t level = 0;
    REQUIRE(ok(levels.levelForRatio(0.6f, &level)));
    CHECK(levels.levelTriangleCount(level) <= 0.6f * a.mesh.triangleCount() + 0.5f);
    CHECK(levels.levelForRatio(0.0f, &level) == Result::InvalidArgument);
    CHECK(levels.levelForRatio(NAN, &level) == Result::InvalidArgument);
    test::CapturedLog log;
    CHECK(buildSharedMeshLevels(lod, 0, log.logger(), levels) == Result::InvalidArgument);
    CHECK(log.contains("level_count"));
}

TEST_CASE("Mesh LoD state: 16-bit index output and the active vertex list", "[mesh]") {
    Asset a;
    test::makeIcosphere(a, 2);
    MeshLodOptions o;
    o.eligibility = EligibilityRule::All;
    MeshLod lod;
    REQUIRE(ok(buildMeshLod(a, o, "ico", Logger{}, lod)));
    MeshLodState s;
    s.init(lod);
    REQUIRE(ok(s.setTriangleRatio(0.5f)));
    std::vector<uint16_t> i16(s.triangleCount() * 3);
    std::vector<uint32_t> i32(s.triangleCount() * 3);
    REQUIRE(ok(s.writeIndices(i16.data(), i16.size(), nullptr)));
    REQUIRE(ok(s.writeIndices(i32.data(), i32.size(), nullptr)));
    for (size_t i = 0; i < i32.size(); ++i) CHECK(i16[i] == i32[i]);
    // The active vertex list is exactly the set of vertices the index buffer uses.
    std::vector<uint8_t> used(lod.vertexCount(), 0), listed(lod.vertexCount(), 0);
    for (uint32_t v : i32) used[v] = 1;
    for (uint32_t v : test::activeVertices(s)) listed[v]++;
    CHECK(used == listed);
}

TEST_CASE("Mesh LoD state: per-material index ranges at any cut, both step kinds", "[mesh]") {
    Asset a;
    test::makeIcosphere(a, 3);
    const uint32_t third = a.mesh.triangleCount() / 3;
    a.mesh.materials.push_back({0, third, 4});
    a.mesh.materials.push_back({third, a.mesh.triangleCount() - third, 7});
    for (const CollapseStep kind : {CollapseStep::Edge, CollapseStep::Triangle}) {
        MeshLodOptions o;
        o.step = kind;
        o.eligibility = EligibilityRule::All;
        MeshLod lod;
        REQUIRE(ok(buildMeshLod(a, o, "ico2", Logger{}, lod)));
        REQUIRE(lod.recordCount() > 10);
        MeshLodState s;
        s.init(lod);
        std::vector<uint32_t> idx(a.mesh.indices.size());
        std::vector<uint16_t> idx16(a.mesh.indices.size());
        MaterialRange ranges[2], ranges16[2];
        const auto check = [&]() {
            size_t n = 0, n16 = 0;
            REQUIRE(ok(s.writeIndicesByMaterial(idx.data(), idx.size(), ranges, 2, &n)));
            REQUIRE(ok(s.writeIndicesByMaterial(idx16.data(), idx16.size(), ranges16, 2, &n16)));
            REQUIRE(n == static_cast<size_t>(s.triangleCount()) * 3);
            CHECK(n16 == n);
            CHECK(std::equal(idx.begin(), idx.begin() + n, idx16.begin()));
            CHECK(ranges[0].material == 4);
            CHECK(ranges[1].material == 7);
            CHECK(ranges[0].first_triangle == 0);
            CHECK(ranges[1].first_triangle == ranges[0].triangle_count);
            CHECK(ranges[0].triangle_count + ranges[1].triangle_count == s.triangleCount());
            // Each run holds exactly the active triangles of its material (as a multiset).
            for (uint32_t m = 0; m < 2; ++m) {
                std::multiset<std::vector<uint32_t>> want, got;
                for (uint32_t t : test::activeTriangles(s)) {
                    if (lod.triangle_material[t] == m)
                        want.insert({lod.triangles[t * 3], lod.triangles[t * 3 + 1], lod.triangles[t * 3 + 2]});
                }
                for (uint32_t i = ranges[m].first_triangle; i < ranges[m].first_triangle + ranges[m].triangle_count; ++i)
                    got.insert({idx[i * 3], idx[i * 3 + 1], idx[i * 3 + 2]});
                CHECK(want == got);
            }
        };
        check();
        CHECK(ranges[0].triangle_count == third);
        for (uint32_t level : {lod.recordCount() / 3, lod.recordCount()}) {
            REQUIRE(ok(s.setLevel(level)));
            check();
        }
        // A selective cut: undo a few records that have no applied child, none of them the last.
        uint32_t undone = 0;
        for (uint32_t r = lod.recordCount() - 1; r-- > 0 && undone < 5;)
            if (s.canUndo(r)) {
                REQUIRE(ok(s.undo(r)));
                ++undone;
            }
        REQUIRE(undone > 0);
        CHECK_FALSE(s.isProgressive());
        check();
        // Too few ranges, no ranges, short buffer: refused.
        size_t n = 0;
        CHECK(s.writeIndicesByMaterial(idx.data(), idx.size(), ranges, 1, &n) == Result::InvalidArgument);
        CHECK(s.writeIndicesByMaterial(idx.data(), idx.size(), nullptr, 2, &n) == Result::InvalidArgument);
        CHECK(s.writeIndicesByMaterial(idx.data(), 3, ranges, 2, &n) == Result::InvalidArgument);
    }
}
