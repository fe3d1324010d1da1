// The measured error of mesh levels (mlod::LevelError): zero at full detail, bounded below
// by the distance from each lost vertex to the nearest vertex the level keeps, and in the
// model's units (it scales with the model).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "mesh/mesh_test_util.hpp"
#include "mlod/mesh/mesh_level_error.hpp"
#include "mlod/mesh/mesh_lod_state.hpp"
#include "mlod/mesh/shared_mesh_levels.hpp"

using namespace mlod;

namespace {

// Bind pose: the largest distance from a source vertex to the nearest vertex active at the
// state's level. Whatever stands in for a lost vertex is one of those, so the level's max
// error (which includes the bind pose) is at least this.
float nearestKeptDistance(const MeshLod& lod, const MeshLodState& s) {
    float worst = 0.0f;
    const std::vector<uint32_t> active = test::activeVertices(s);
    for (uint32_t v = 0; v < lod.source_vertex_count; ++v) {
        float best = INFINITY;
        for (uint32_t a : active)
            best = std::min(best, glm::length(lod.vertices.positions[a] - lod.vertices.positions[v]));
        worst = std::max(worst, best);
    }
    return worst;
}

}  // namespace

TEST_CASE("Mesh level error: zero at full detail, at least the distance to the kept vertices", "[mesh]") {
    Asset a;
    test::makeIcosphere(a, 3);
    MeshLodOptions o;
    o.eligibility = EligibilityRule::All;
    MeshLod lod;
    REQUIRE(ok(buildMeshLod(a, o, "ico", Logger{}, lod)));
    REQUIRE(lod.pose_count == 1 + o.pose_samples);
    SharedMeshLevels levels;
    REQUIRE(ok(buildSharedMeshLevels(lod, 5, Logger{}, levels)));
    REQUIRE(levels.errors.size() == 5);
    CHECK(levels.levelError(0).max_m == 0.0f);
    CHECK(levels.levelError(0).rms_m == 0.0f);
    MeshLodState s;
    s.init(lod);
    for (uint32_t l = 1; l < 5; ++l) {
        const LevelError& e = levels.levelError(l);
        CHECK(e.rms_m > 0.0f);
        CHECK(e.rms_m <= e.max_m);
        CHECK(e.max_m < 2.5f);  // a unit sphere bent at its equator: no vertex moves that far
        REQUIRE(ok(s.setLevel(levels.record_level[l])));
        CHECK(e.max_m >= nearestKeptDistance(lod, s) * (1.0f - 1e-5f));
        // The same as measuring the progressive level directly.
        const LevelError d = measureMeshLevelError(lod, levels.record_level[l]);
        CHECK(d.max_m == e.max_m);
        CHECK(d.rms_m == e.rms_m);
    }
    // Coarser is worse on the whole: the last level's RMS exceeds the first reduced one's.
    CHECK(levels.levelError(4).rms_m > levels.levelError(1).rms_m);
}

TEST_CASE("Mesh level error is in model units: doubling the model doubles it", "[mesh]") {
    Asset a, b;
    test::makeIcosphere(a, 2);
    test::makeIcosphere(b, 2);
    for (Vec3& p : b.mesh.positions) p *= 2.0f;  // joints sit at the origin: skinning commutes with the scale
    MeshLodOptions o;
    o.eligibility = EligibilityRule::All;
    MeshLod la, lb;
    REQUIRE(ok(buildMeshLod(a, o, "ico", Logger{}, la)));
    REQUIRE(ok(buildMeshLod(b, o, "ico2", Logger{}, lb)));
    REQUIRE(la.recordCount() == lb.recordCount());
    REQUIRE(la.recordCount() > 0);
    const LevelError ea = measureMeshLevelError(la, la.recordCount());
    const LevelError eb = measureMeshLevelError(lb, lb.recordCount());
    CHECK(ea.max_m > 0.0f);
    CHECK(eb.max_m == Approx(2.0f * ea.max_m).epsilon(1e-5));
    CHECK(eb.rms_m == Approx(2.0f * ea.rms_m).epsilon(1e-5));
}

TEST_CASE("Mesh level error of a clip-less asset uses the bind pose alone", "[mesh]") {
    Asset a;
    test::makeIcosphere(a, 2);
    a.clips.clear();
    MeshLodOptions o;
    o.eligibility = EligibilityRule::All;
    MeshLod lod;
    REQUIRE(ok(buildMeshLod(a, o, "ico", Logger{}, lod)));
    CHECK(lod.pose_count == 1);
    MeshLodState s;
    s.init(lod);
    REQUIRE(ok(s.setLevel(lod.recordCount())));
    const LevelError e = measureMeshLevelError(lod, lod.recordCount());
    CHECK(e.max_m >= nearestKeptDistance(lod, s) * (1.0f - 1e-5f));
    CHECK(e.max_m < 2.0f);
}
