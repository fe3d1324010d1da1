// indexMeshLodTopology on hand-made triangle lists: every vertex lists each triangle that uses
// it once, in ascending order, also a degenerate source triangle that repeats a vertex (the
// index then closes the slots its repeated corners left; the bundled meshes have none).
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "mlod/mesh/mesh_lod.hpp"

using namespace mlod;

namespace {

// The reference: for each vertex, the distinct triangles that use it, ascending.
std::vector<std::vector<uint32_t>> usesOf(const std::vector<uint32_t>& triangles, uint32_t vertices) {
    std::vector<std::vector<uint32_t>> out(vertices);
    for (uint32_t t = 0; t < triangles.size() / 3; ++t)
        for (uint32_t k = 0; k < 3; ++k) {
            std::vector<uint32_t>& list = out[triangles[t * 3 + k]];
            if (list.empty() || list.back() != t) list.push_back(t);
        }
    return out;
}

void checkIndex(const std::vector<uint32_t>& triangles, uint32_t vertices) {
    MeshLod lod;
    lod.vertices.positions.assign(vertices, Vec3(0.0f));
    lod.triangles.assign(triangles.begin(), triangles.end());
    indexMeshLodTopology(lod);
    const std::vector<std::vector<uint32_t>> expected = usesOf(triangles, vertices);
    REQUIRE(lod.vertex_triangle_first.size() == vertices + 1);
    size_t total = 0;
    for (uint32_t v = 0; v < vertices; ++v) {
        const uint32_t first = lod.vertex_triangle_first[v], last = lod.vertex_triangle_first[v + 1];
        INFO("vertex " << v);
        REQUIRE(last >= first);
        CHECK(std::vector<uint32_t>(lod.vertex_triangles.begin() + first, lod.vertex_triangles.begin() + last) ==
              expected[v]);
        total += expected[v].size();
    }
    CHECK(lod.vertex_triangles.size() == total);  // no gap left
    CHECK(lod.record_vertex_first.size() == 1);   // no records
}

}  // namespace

TEST_CASE("mesh topology index lists each triangle once per vertex, also one that repeats a vertex", "[mesh]") {
    // A strip of four triangles, no repeated vertex: the lists end where the next begin.
    checkIndex({0, 1, 2, 2, 1, 3, 2, 3, 4, 4, 3, 5}, 6);
    // Degenerate source triangles: corner 1 repeats corner 0, corner 2 repeats corner 0,
    // corner 2 repeats corner 1, and all three the same; between and after ordinary ones.
    checkIndex({0, 1, 2, 1, 1, 3, 3, 4, 3, 2, 4, 4, 5, 5, 5, 0, 4, 5}, 6);
}
