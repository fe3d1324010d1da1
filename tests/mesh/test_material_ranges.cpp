// Several material ranges of one source material (a file's primitives, or meshes sharing one
// skin, split for the exporter's sake) are one surface: no border between them locks vertices,
// so the mesh simplifies as far as the single-range mesh. Ranges of different materials keep
// their border.
#include <catch2/catch.hpp>

#include "mlod/io/import.hpp"
#include "mlod/mesh/bind_graph_mesh.hpp"
#include "mlod/mesh/mesh_lod.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

// The mesh's triangles cut into three consecutive ranges, of `material` each (-2: 0, 1, 2).
void splitRanges(Asset& a, int32_t material) {
    const uint32_t nt = a.mesh.triangleCount();
    a.mesh.materials.clear();
    for (uint32_t k = 0; k < 3; ++k) {
        MaterialRange r;
        r.first_triangle = nt * k / 3;
        r.triangle_count = nt * (k + 1) / 3 - r.first_triangle;
        r.material = material == -2 ? static_cast<int32_t>(k) : material;
        a.mesh.materials.push_back(r);
    }
}

uint32_t coarsestTriangles(const Asset& a) {
    MeshLod lod;
    REQUIRE(ok(buildMeshLod(a, MeshLodOptions{}, "ranges", Logger{}, lod)));
    return lod.triangles_at_level.back();
}

}  // namespace

TEST_CASE("mesh: ranges of one material have no border between them and simplify as one", "[mesh]") {
    Asset one, same, different;
    const std::string path = test::assetPath("cesium-man/CesiumMan.glb");
    for (Asset* a : {&one, &same, &different}) REQUIRE(ok(loadAsset(path.c_str(), ImportOptions{}, Logger{}, *a)));
    REQUIRE(one.mesh.materials.size() == 1);
    splitRanges(same, one.mesh.materials[0].material);
    splitRanges(different, -2);
    BindGraphMesh g_one, g_same, g_different;
    REQUIRE(ok(buildBindGraphMesh(one.mesh, "one", Logger{}, g_one)));
    REQUIRE(ok(buildBindGraphMesh(same.mesh, "same", Logger{}, g_same)));
    REQUIRE(ok(buildBindGraphMesh(different.mesh, "different", Logger{}, g_different)));
    CHECK(g_one.material_border_edges == 0);
    CHECK(g_same.material_border_edges == 0);  // was the cut's edges: its vertices locked
    CHECK(g_different.material_border_edges > 0);
    CHECK(std::equal(g_one.vertex_flags.begin(), g_one.vertex_flags.end(), g_same.vertex_flags.begin(),
                     g_same.vertex_flags.end()));
    // CesiumMan in three ranges of its one material stopped at 838 triangles (72 as one range).
    CHECK(coarsestTriangles(same) == coarsestTriangles(one));
}
