#include <catch2/catch.hpp>

#include "mesh/mesh_test_util.hpp"
#include "mlod/mesh/bind_graph_mesh.hpp"
#include "mlod/mesh/mesh_lod.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

// Two quads side by side sharing the edge x = 1; the right quad's copies of that edge's
// vertices carry other uvs (a UV seam), as glTF stores it.
void makeSeamedStrip(Asset& a) {
    test::setupTwoJointRig(a);
    SkinnedMesh& m = a.mesh;
    m.resizeVertices(8, true, true);
    const Vec3 p[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}};
    for (uint32_t v = 0; v < 8; ++v) {
        m.positions[v] = p[v];
        m.normals[v] = Vec3(0, 0, 1);
        m.uv0[v] = Vec2(p[v].x * 0.1f + (v >= 4 ? 0.5f : 0.0f), p[v].y);
        m.weights[v * kMaxInfluences] = 1.0f;
    }
    m.indices.assign({0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7});
}

}  // namespace

TEST_CASE("BindGraphMesh welds by position and keeps seam wedges", "[mesh]") {
    Asset a;
    makeSeamedStrip(a);
    REQUIRE(ok(validateAsset(a, "strip", Logger{})));
    BindGraphMesh g;
    REQUIRE(ok(buildBindGraphMesh(a.mesh, "strip", Logger{}, g)));
    CHECK(g.weldedCount() == 6);
    CHECK(g.welded_of_source[1] == g.welded_of_source[4]);
    CHECK(g.welded_of_source[2] == g.welded_of_source[7]);
    const uint32_t w = g.welded_of_source[1];
    CHECK(g.wedge_first[w + 1] - g.wedge_first[w] == 2);
    CHECK((g.vertex_flags[w] & kVertexSeam) != 0);
    CHECK(g.seam_edges == 1);
    CHECK(g.boundary_edges == 6);
    CHECK(g.non_manifold_edges == 0);
    // Dual graph: triangle 1 (0,2,3) neighbours triangle 0 across edge (0,2); triangle 2 neighbours 1 across the seam.
    CHECK(g.adjacency[1 * 3 + 0] == 0);
    CHECK(g.adjacency[0 * 3 + 1] == 3);  // (1,2) meets its seam copy (7,4) on the right quad
    CHECK((g.edge_flags[0 * 3 + 1] & kEdgeSeam) != 0);
    CHECK((g.edge_flags[1 * 3 + 0] & kEdgeSeam) == 0);
}

TEST_CASE("BindGraphMesh: closed mesh has no boundary and every vertex is free", "[mesh]") {
    Asset a;
    test::makeIcosphere(a, 2);
    BindGraphMesh g;
    REQUIRE(ok(buildBindGraphMesh(a.mesh, "ico", Logger{}, g)));
    CHECK(g.weldedCount() == a.mesh.vertexCount());
    CHECK(g.boundary_edges == 0);
    CHECK(g.seam_edges == 0);
    for (uint8_t f : g.vertex_flags) CHECK(f == 0);
    for (uint32_t t = 0; t < g.triangleCount(); ++t)
        for (uint32_t i = 0; i < 3; ++i) {
            const uint32_t u = g.adjacency[t * 3 + i];
            REQUIRE(u != kNoTriangle);
            bool back = false;
            for (uint32_t k = 0; k < 3; ++k) back |= g.adjacency[u * 3 + k] == t;
            CHECK(back);
        }
    for (uint32_t w = 0; w < g.weldedCount(); ++w) {
        float sum = 0.0f;
        for (uint32_t k = g.influence_first[w]; k < g.influence_first[w + 1]; ++k) sum += g.influence_weights[k];
        CHECK(sum == Approx(1.0f).margin(1e-6));
    }
}

TEST_CASE("BindGraphMesh: material borders lock their vertices", "[mesh]") {
    Asset a;
    test::makeGrid(a, 4);
    const uint32_t half = a.mesh.triangleCount() / 2;
    a.mesh.materials.push_back({0, half, 0});
    a.mesh.materials.push_back({half, a.mesh.triangleCount() - half, 1});
    BindGraphMesh g;
    REQUIRE(ok(buildBindGraphMesh(a.mesh, "grid", Logger{}, g)));
    CHECK(g.material_border_edges == 4);
    uint32_t border_vertices = 0;
    for (uint8_t f : g.vertex_flags) border_vertices += (f & kVertexMaterialBorder) != 0;
    CHECK(border_vertices == 5);
    CHECK(g.boundary_edges == 16);
}

TEST_CASE("BindGraphMesh: non-manifold input builds with a warning and locks its vertices", "[mesh]") {
    Asset a;
    test::makeGrid(a, 8);
    // A fin: a third triangle on the grid's inner edge (v20, v21), at a new vertex.
    SkinnedMesh& m = a.mesh;
    const uint32_t apex = m.vertexCount();
    const uint32_t nv = apex + 1;
    m.positions.push_back(Vec3(0, 0, 1));
    m.normals.push_back(Vec3(0, 0, 1));
    m.uv0.push_back(Vec2(0));
    m.joints.resize(nv * kMaxInfluences, 0);
    m.weights.resize(nv * kMaxInfluences, 0.0f);
    m.weights[apex * kMaxInfluences] = 1.0f;
    m.indices.insert(m.indices.end(), {20, 21, apex});
    REQUIRE(ok(validateAsset(a, "fin", Logger{})));
    test::CapturedLog log;
    BindGraphMesh g;
    REQUIRE(ok(buildBindGraphMesh(m, "fin", log.logger(), g)));
    CHECK(g.non_manifold_edges == 1);
    CHECK((g.vertex_flags[20] & kVertexNonManifold) != 0);
    CHECK((g.vertex_flags[21] & kVertexNonManifold) != 0);
    CHECK(log.count(LogLevel::Warning) == 1);
    CHECK(log.contains("fin"));
    CHECK(log.contains("non-manifold"));

    MeshLod lod;
    test::CapturedLog log2;
    MeshLodOptions o;
    o.eligibility = EligibilityRule::All;
    REQUIRE(ok(buildMeshLod(a, o, "fin", log2.logger(), lod)));
    CHECK(log2.contains("non-manifold"));
    MeshLodState s;
    s.init(lod);
    REQUIRE(ok(s.setLevel(lod.recordCount())));
    CHECK(test::checkMeshInvariants(lod, s, lod.stats.boundary_edges, 1) == "");
    CHECK(lod.recordCount() > 0);
}

TEST_CASE("BindGraphMesh: an empty mesh is refused", "[mesh]") {
    SkinnedMesh m;
    BindGraphMesh g;
    test::CapturedLog log;
    CHECK(buildBindGraphMesh(m, "empty.glb", log.logger(), g) == Result::InvalidData);
    CHECK(log.contains("empty.glb"));
}
