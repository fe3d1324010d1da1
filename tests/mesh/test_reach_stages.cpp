// Reach of the edge step: boundary collapses (open meshes) and the aggressive stage
// (flat-shaded corners, material borders), each checked against the invariants every record
// keeps (manifold, no crack, boundary never grows, Power-Skinned weights, exact undo).
#include <catch2/catch.hpp>

#include <vector>

#include "mesh/mesh_test_util.hpp"
#include "mlod/mesh/mesh_level_error.hpp"
#include "mlod/mesh/mesh_lod.hpp"
#include "mlod/mesh/mesh_lod_state.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

void buildOrFail(const Asset& a, const MeshLodOptions& o, MeshLod& lod) {
    test::CapturedLog log;
    REQUIRE(ok(buildMeshLod(a, o, "test", log.logger(), lod)));
}

std::vector<uint32_t> currentIndices(const MeshLodState& s) {
    std::vector<uint32_t> idx(static_cast<size_t>(s.triangleCount()) * 3);
    size_t n = 0;
    REQUIRE(ok(s.writeIndices(idx.data(), idx.size(), &n)));
    return idx;
}

// Every level's invariants, then undo-all back to the source buffer bit for bit.
void checkEveryLevel(const Asset& a, const MeshLod& lod, uint32_t step = 1) {
    MeshLodState s;
    s.init(lod);
    for (uint32_t level = 0; level <= lod.recordCount(); level += step) {
        REQUIRE(ok(s.setLevel(level)));
        REQUIRE(s.triangleCount() == lod.triangleCountAtLevel(level));
        REQUIRE(test::checkMeshInvariants(lod, s, lod.stats.boundary_edges, lod.stats.non_manifold_edges) == "");
    }
    REQUIRE(ok(s.setLevel(lod.recordCount())));
    REQUIRE(test::checkMeshInvariants(lod, s, lod.stats.boundary_edges, lod.stats.non_manifold_edges) == "");
    REQUIRE(ok(s.setLevel(0)));
    CHECK(currentIndices(s) == std::vector<uint32_t>(a.mesh.indices.begin(), a.mesh.indices.end()));
}

// `smooth` with every triangle on its own three vertices and its face normal (flat shading:
// every vertex is a seam whose wedges agree in weights).
void makeFlat(const Asset& smooth, Asset& a) {
    test::setupTwoJointRig(a);
    const SkinnedMesh& src = smooth.mesh;
    SkinnedMesh& m = a.mesh;
    m.resizeVertices(src.triangleCount() * 3, true, true);
    for (uint32_t t = 0; t < src.triangleCount(); ++t) {
        const uint32_t* k = &src.indices[static_cast<size_t>(t) * 3];
        const Vec3 n = glm::normalize(glm::cross(src.positions[k[1]] - src.positions[k[0]],
                                                 src.positions[k[2]] - src.positions[k[0]]));
        for (uint32_t c = 0; c < 3; ++c) {
            const uint32_t v = t * 3 + c;
            m.positions[v] = src.positions[k[c]];
            m.normals[v] = n;
            m.uv0[v] = src.uv0[k[c]];
            for (uint32_t s = 0; s < kMaxInfluences; ++s) {
                m.joints[static_cast<size_t>(v) * kMaxInfluences + s] = src.joints[static_cast<size_t>(k[c]) * kMaxInfluences + s];
                m.weights[static_cast<size_t>(v) * kMaxInfluences + s] = src.weights[static_cast<size_t>(k[c]) * kMaxInfluences + s];
            }
            m.indices.push_back(v);
        }
    }
    m.max_influences = src.max_influences;
}

}  // namespace

TEST_CASE("Mesh LoD: open boundaries collapse along themselves; the corners stay", "[mesh]") {
    Asset a;
    test::makeGrid(a, 6);  // 72 triangles, every border vertex on the boundary
    MeshLodOptions o;
    o.eligibility = EligibilityRule::All;
    o.min_triangles = 2;
    MeshLod lod;
    buildOrFail(a, o, lod);
    // Interior collapses alone end with every border vertex kept (24 of them: 22 triangles
    // at least); along the boundary the grid goes down to its four corners.
    CHECK(lod.triangleCountAtLevel(lod.recordCount()) == 2);
    uint32_t boundary_steps = 0;
    for (const CollapseRecord& r : lod.records) {
        CHECK(r.removed_count - r.added_count >= 1);
        CHECK(r.removed_count - r.added_count <= 2);
        boundary_steps += r.removed_count - r.added_count == 1;
    }
    CHECK(boundary_steps > 0);
    checkEveryLevel(a, lod);
    // The boundary planes hold the corners: the last level keeps the grid's four corners.
    Array<uint32_t> idx;
    Array<MaterialRange> ranges;
    extractLevelIndices(lod, lod.recordCount(), idx, ranges);
    for (const Vec2 corner : {Vec2(-1, -1), Vec2(1, -1), Vec2(-1, 1), Vec2(1, 1)}) {
        bool kept = false;
        for (const uint32_t v : idx) kept |= Vec2(lod.vertices.positions[v]) == corner;
        CHECK(kept);
    }
}

TEST_CASE("Mesh LoD: the aggressive stage goes on where the safe one stops, as a continuation", "[mesh]") {
    Asset grid, a;
    test::makeGrid(grid, 6);
    makeFlat(grid, a);  // 72 triangles, no two faces share a wedge
    MeshLodOptions o;
    o.eligibility = EligibilityRule::All;
    o.min_triangles = 2;
    o.aggressive = false;
    MeshLod safe;
    buildOrFail(a, o, safe);
    CHECK(safe.safe_record_count == safe.recordCount());
    o.aggressive = true;
    MeshLod lod;
    buildOrFail(a, o, lod);
    // Full-edge collapses reduce the inside (one new wedge per face); a boundary vertex moves
    // only by half-edge, which flat shading refuses in the safe stage: the border stays
    // (24 vertices, 22 triangles at least). The aggressive stage reduces it to the corners.
    REQUIRE(lod.safe_record_count == safe.recordCount());
    CHECK(safe.triangleCountAtLevel(safe.recordCount()) >= 22);
    CHECK(lod.recordCount() > lod.safe_record_count);
    CHECK(lod.triangleCountAtLevel(lod.recordCount()) == 2);
    // The safe stage's records are the same with or without the aggressive one.
    for (uint32_t r = 0; r < safe.recordCount(); ++r) {
        CHECK(lod.records[r].removed_count == safe.records[r].removed_count);
        CHECK(lod.records[r].added_first == safe.records[r].added_first);
    }
    checkEveryLevel(a, lod, 3);
    // New wedges of the aggressive half-edges sit on their kept node: same position and weights.
    for (uint32_t r = lod.safe_record_count; r < lod.recordCount(); ++r) {
        const CollapseRecord& rec = lod.records[r];
        for (uint32_t v = rec.vertex_first; v < rec.vertex_first + rec.vertex_count; ++v) {
            bool twin = false;
            for (uint32_t u = 0; u < a.mesh.vertexCount() && !twin; ++u)
                twin = lod.welded_of_vertex[u] == lod.welded_of_vertex[v] &&
                       lod.vertices.positions[u] == lod.vertices.positions[v];
            if (lod.welded_of_vertex[v] < lod.stats.welded_vertices) CHECK(twin);
        }
    }
}

TEST_CASE("Mesh LoD: the aggressive stage moves material borders only along themselves", "[mesh]") {
    Asset a;
    test::makeGrid(a, 8);
    // Left and right halves in two materials (triangles of a row: left half first).
    SkinnedMesh& m = a.mesh;
    std::vector<uint32_t> left, right;
    for (uint32_t t = 0; t < m.triangleCount(); ++t) {
        const uint32_t* k = &m.indices[static_cast<size_t>(t) * 3];
        const float x = (m.positions[k[0]].x + m.positions[k[1]].x + m.positions[k[2]].x) / 3.0f;
        for (uint32_t c = 0; c < 3; ++c) (x < 0.0f ? left : right).push_back(k[c]);
    }
    m.indices.assign(left.begin(), left.end());
    m.indices.insert(m.indices.end(), right.begin(), right.end());
    m.materials.push_back({0, static_cast<uint32_t>(left.size() / 3), 0});
    m.materials.push_back({static_cast<uint32_t>(left.size() / 3), static_cast<uint32_t>(right.size() / 3), 1});
    MeshLodOptions o;
    o.eligibility = EligibilityRule::All;
    o.min_triangles = 1;
    MeshLod lod;
    buildOrFail(a, o, lod);
    REQUIRE(lod.recordCount() > lod.safe_record_count);
    checkEveryLevel(a, lod);
    // Every level keeps the border on x = 0: no triangle of either material crosses it.
    MeshLodState s;
    s.init(lod);
    for (uint32_t level = 0; level <= lod.recordCount(); ++level) {
        REQUIRE(ok(s.setLevel(level)));
        for (uint32_t t = 0; t < lod.totalTriangleCount(); ++t) {
            if (!s.triangleActive(t)) continue;
            const uint32_t* k = &lod.triangles[static_cast<size_t>(t) * 3];
            for (uint32_t c = 0; c < 3; ++c) {
                const float x = lod.vertices.positions[k[c]].x;
                if (lod.triangle_material[t] == 0) REQUIRE(x <= 0.0f);
                else REQUIRE(x >= 0.0f);
            }
        }
    }
}

TEST_CASE("Mesh LoD: pieces the collapses cannot reduce are removed whole, cheapest first", "[mesh]") {
    Asset grid, a;
    test::makeGrid(grid, 4);  // 32 triangles
    test::makeGrid(a, 4);
    // Two loose pieces of two triangles (near the grid, and far from it), not welded to it.
    SkinnedMesh& m = a.mesh;
    const uint32_t grid_vertices = m.vertexCount();
    const Vec3 offsets[2] = {Vec3(0.0f, 0.0f, 0.3f), Vec3(0.0f, 0.0f, 3.0f)};
    const uint32_t first = m.vertexCount();
    m.resizeVertices(first + 8, true, true);
    for (uint32_t v = 0; v < first; ++v) {  // resizing leaves the arrays to be filled again
        m.positions[v] = grid.mesh.positions[v];
        m.normals[v] = grid.mesh.normals[v];
        m.uv0[v] = grid.mesh.uv0[v];
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            m.joints[static_cast<size_t>(v) * kMaxInfluences + s] = grid.mesh.joints[static_cast<size_t>(v) * kMaxInfluences + s];
            m.weights[static_cast<size_t>(v) * kMaxInfluences + s] = grid.mesh.weights[static_cast<size_t>(v) * kMaxInfluences + s];
        }
    }
    for (uint32_t piece = 0; piece < 2; ++piece)
        for (uint32_t c = 0; c < 4; ++c) {
            const uint32_t v = first + piece * 4 + c, src = c == 0 ? 0 : c == 1 ? 1 : c == 2 ? 6 : 5;  // a grid quad
            m.positions[v] = m.positions[src] * 0.2f + offsets[piece];
            m.normals[v] = m.normals[src];
            m.uv0[v] = m.uv0[src];
            for (uint32_t s = 0; s < kMaxInfluences; ++s) {
                m.joints[static_cast<size_t>(v) * kMaxInfluences + s] = m.joints[static_cast<size_t>(src) * kMaxInfluences + s];
                m.weights[static_cast<size_t>(v) * kMaxInfluences + s] = m.weights[static_cast<size_t>(src) * kMaxInfluences + s];
            }
        }
    for (uint32_t piece = 0; piece < 2; ++piece) {
        const uint32_t b = first + piece * 4;
        m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
    }
    REQUIRE(grid_vertices == 25);
    MeshLodOptions o;
    o.eligibility = EligibilityRule::All;
    o.min_triangles = 1;
    MeshLod lod;
    buildOrFail(a, o, lod);
    // Collapses take the grid and each piece to one triangle; then the near piece goes first
    // (it is cheaper), then the far one; the grid (the largest) stays.
    CHECK(lod.stats.removed_components == 2);
    CHECK(lod.triangleCountAtLevel(lod.recordCount()) == 1);
    std::vector<uint32_t> removals;
    for (uint32_t r = 0; r < lod.recordCount(); ++r)
        if (lod.records[r].added_count == 0) removals.push_back(r);
    REQUIRE(removals.size() == 2);
    for (const uint32_t r : removals) {
        CHECK(r >= lod.safe_record_count);
        CHECK(lod.records[r].vertex_count == 0);
        CHECK(lod.records[r].removed_count == 1);
    }
    // The near piece (z about 0.3) goes before the far one (z about 3).
    const uint32_t near_t = lod.removed_triangles[lod.records[removals[0]].removed_first];
    const uint32_t far_t = lod.removed_triangles[lod.records[removals[1]].removed_first];
    CHECK(lod.vertices.positions[lod.triangles[static_cast<size_t>(near_t) * 3]].z < 1.0f);
    CHECK(lod.vertices.positions[lod.triangles[static_cast<size_t>(far_t) * 3]].z > 2.0f);
    checkEveryLevel(a, lod);
    // The removed piece's vertices stand for a grid vertex in the measured error: about 3 away.
    const LevelError e = measureMeshLevelError(lod, lod.recordCount());
    CHECK(e.max_m > 2.5f);
    // Removals stop at the floor: at 2, the far piece stays.
    o.min_triangles = 2;
    MeshLod floored;
    buildOrFail(a, o, floored);
    CHECK(floored.stats.removed_components == 1);
    CHECK(floored.triangleCountAtLevel(floored.recordCount()) == 2);
}
