// BindGraphMesh (paper 4.2.1, ALGORITHMS.md 2.1): the skinned mesh welded by position,
// its dual graph (triangle adjacency across welded edges), the influence set of every
// welded vertex, and the classification of the edges and vertices a collapse must keep.
//
// Welding: source vertices with exactly equal positions (-0 == +0) become one welded
// vertex; the source vertices it gathers are its wedges (glTF splits vertices at UV and
// normal seams, so a welded vertex may own several wedges with different attributes).
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"

namespace mlod {

constexpr uint32_t kNoTriangle = 0xFFFFFFFFu;

// Per triangle edge (edge i joins corners i and (i + 1) % 3).
enum EdgeFlag : uint8_t {
    kEdgeBoundary = 1,        // one triangle only
    kEdgeSeam = 2,            // the two triangles use wedges with different attributes at an end
    kEdgeMaterialBorder = 4,  // the two triangles belong to different material ranges
    kEdgeNonManifold = 8,     // in more than two triangles, or the two disagree on orientation
};

// Per welded vertex: any flag locks the vertex (no collapse may merge it).
enum VertexFlag : uint8_t {
    kVertexBoundary = 1,        // on a boundary edge
    kVertexSeam = 2,            // owns wedges whose attributes differ (normal, uv, joints, weights)
    kVertexMaterialBorder = 4,  // its triangles belong to more than one material range
    kVertexNonManifold = 8,     // on a non-manifold edge, in a degenerate triangle, or its fan is not one disk
};

struct BindGraphMesh {
    explicit BindGraphMesh(MemoryResource* r = std::pmr::get_default_resource())
        : welded_of_source(r), wedge_first(r), wedges(r), positions(r), welded_indices(r), adjacency(r),
          edge_flags(r), vertex_flags(r), triangle_material(r), range_material_key(r), fan_first(r), fan(r), influence_first(r),
          influence_joints(r), influence_weights(r) {}

    Array<uint32_t> welded_of_source;   // source vertex -> welded vertex
    Array<uint32_t> wedge_first;        // welded w owns wedges[wedge_first[w] .. wedge_first[w + 1])
    Array<uint32_t> wedges;             // source vertex ids, grouped by welded vertex, ascending
    Array<Vec3> positions;              // per welded vertex
    Array<uint32_t> welded_indices;     // 3 per triangle
    Array<uint32_t> adjacency;          // 3 per triangle: neighbour across edge i, kNoTriangle if none/non-manifold
    Array<uint8_t> edge_flags;          // 3 per triangle, EdgeFlag bits
    Array<uint8_t> vertex_flags;        // per welded vertex, VertexFlag bits
    Array<uint32_t> triangle_material;  // material range index per triangle (0 when the mesh has no ranges)
    // Per material range: the first range with the same source material. Ranges of one material
    // (a file's several primitives or meshes on one skin) are one surface: no border between them.
    Array<uint32_t> range_material_key;
    Array<uint32_t> fan_first;          // welded w's triangles: fan[fan_first[w] .. fan_first[w + 1])
    Array<uint32_t> fan;
    // Influence set per welded vertex (its first wedge's non-zero influences, largest first).
    Array<uint32_t> influence_first;
    Array<uint16_t> influence_joints;
    Array<float> influence_weights;

    uint32_t boundary_edges = 0;       // welded edges with one triangle
    uint32_t seam_edges = 0;
    uint32_t material_border_edges = 0;
    uint32_t non_manifold_edges = 0;   // welded edges in more than two triangles (or misoriented)
    uint32_t non_manifold_vertices = 0;
    uint32_t degenerate_triangles = 0; // two corners on one welded vertex

    uint32_t weldedCount() const noexcept { return static_cast<uint32_t>(positions.size()); }
    uint32_t triangleCount() const noexcept { return static_cast<uint32_t>(welded_indices.size() / 3); }
};

// Builds the BindGraphMesh of `mesh` (which must pass validateAsset). Non-manifold input
// builds: its vertices are locked and a warning names `context` and the counts.
// Returns InvalidData for an empty mesh.
Result buildBindGraphMesh(const SkinnedMesh& mesh, const char* context, const Logger& log, BindGraphMesh& out);

// Number of welded edges with exactly one triangle among `triangle_count` triangles of
// `indices` (vertex ids mapped through `welded_of`; degenerate triangles have no edges).
// Used to check that LoD never opens cracks.
uint32_t countBoundaryEdges(const uint32_t* indices, uint32_t triangle_count, const uint32_t* welded_of);

}  // namespace mlod
