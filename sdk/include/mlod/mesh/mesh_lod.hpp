// The skinned-mesh LoD of one asset (paper 4.2, ALGORITHMS.md 2): a sequence of triangle
// collapses with Power-Skinned new vertices, recorded with their dependency DAG. Built once
// per asset (allocates), then immutable and shared by every character.
//
// OUTPUTS (what the glTF writer, the fidelity metric and the run-time consume):
//   vertices   ONE vertex buffer for every level: the source vertices as stored (ids
//              0 .. source_vertex_count-1, bit-identical to the asset's), then the new
//              vertices of each record in record order (record r owns ids [vertex_first,
//              vertex_first + vertex_count): one wedge per UV/normal chart that met at the
//              merged triangle, all at the same position with the same weights, so seams
//              stay closed). Same layout as SkinnedMesh: kMaxInfluences joint/weight slots
//              per vertex (a new vertex uses at most options.max_influences of them, sorted,
//              summing to 1). vertices.indices and vertices.materials are left empty:
//              triangles live in `triangles`.
//   triangles  every triangle that exists at some level, 3 vertex ids each. The first
//              source_triangle_count are the source's triangles in their order; record r
//              adds the contiguous run [added_first, added_first + added_count).
//   level L    (progressive) = the first L records applied, L in [0, recordCount()]. Its
//              triangle count is triangleCountAtLevel(L); extractLevelIndices() writes its
//              index buffer over `vertices`, grouped by material range.
// Selective LoD: any set of applied records closed under dependencies (a record's parents
// applied before it, its children undone before it) is a valid crack-free manifold mesh;
// MeshLodState (mesh_lod_state.hpp) drives that per character.
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"
#include "mlod/mesh/eligibility.hpp"

namespace mlod {

enum class CollapseCost : uint32_t {
    Compactness = 0,  // paper 4.2.3: 4*sqrt(3)*area / (l1^2+l2^2+l3^2), lowest first (bind pose)
    PoseQuadric = 1,  // Mohr & Gleicher 2003: quadric error summed over poses sampled from the clips
};

// The kind of step each record makes (docs/mesh_lod.md, "Step kinds").
enum class CollapseStep : uint32_t {
    // Edge collapse: a free vertex onto a neighbour (half-edge: no new vertex; the neighbour
    // may be locked, a boundary or a seam, and stays in place), or both ends of an edge into
    // one new Power-Skinned vertex (full-edge) where that is lower error. Removes 2 triangles.
    // PoseQuadric cost (plus normal and uv terms) picks the edge and the kind.
    Edge = 0,
    Triangle = 1,  // the paper's triangle collapse (4.2.3): 3 vertices into one, removes 4
};

struct MeshLodOptions {
    CollapseStep step = CollapseStep::Edge;  // lower pose-space error per triangle removed (docs/mesh_lod.md)
    CollapseCost cost = CollapseCost::PoseQuadric;  // measured 3-17x lower pose-space error (docs/mesh_lod.md);
                                                    // Compactness orders triangle steps only
    EligibilityRule eligibility = EligibilityRule::BlendZoneLock;  // chosen by measurement (docs/mesh_lod.md)
    float tau = 0.5f;                       // eligibility threshold factor, > 0 (0.5: measured, docs/mesh_lod.md)
    uint32_t max_influences = 4;            // K for new vertices, 1..kMaxInfluences
    float max_normal_change_degrees = 60.f; // refuse a collapse that turns a triangle normal more, (0, 180]
    uint32_t max_valence = 12;              // refuse a collapse whose new vertex gets more neighbours; 0 = no limit
    bool lock_seams = false;                // true: never merge a seam vertex (one wedge per new vertex)
    uint32_t pose_samples = 8;              // poses sampled over all clips (bind pose added), <= 4096: the
                                            // PoseQuadric cost (>= 1 there) and the levels' measured error
    uint32_t max_records = 0;               // stop after this many collapses; 0 = until none is possible
    // Stop at this many triangles. 0: max(64, source / 64), the reach a dense character
    // needs; below it the pose error of a level grows faster than its triangles fall (and a
    // closed mesh ends as a tetrahedron). 1: as far as a manifold, crack-free mesh allows.
    uint32_t min_triangles = 0;
    // Edge step: where the safe stage stops above the floor, go on with the aggressive stage
    // (docs/mesh_lod.md: flat-shaded and uv-chart corners, material borders, wider normal and
    // valence limits; still manifold and crack-free). false: the safe stage only.
    bool aggressive = true;
};

constexpr uint32_t kNoRecord = 0xFFFFFFFFu;

// One step: a triangle collapse (t = (a, b, c) merged into the new vertex, one wedge per
// chart), a full-edge collapse (both ends into the new vertex), a half-edge collapse (one
// end onto the other: the added triangles use the kept end's vertices; vertex_count 0, or in
// the aggressive stage copies of the kept end for the moved end's other charts), or (the
// aggressive stage's last kind) a whole piece removed (added_count 0).
struct CollapseRecord {
    uint32_t vertex_first = 0;    // the new vertex's wedges: vertex ids [vertex_first, vertex_first + vertex_count)
    uint32_t vertex_count = 0;
    uint32_t removed_first = 0;   // into MeshLod::removed_triangles
    uint32_t removed_count = 0;   // t, its edge neighbours, and every patch triangle rebuilt around v
    uint32_t added_first = 0;     // triangle id of the first added triangle
    uint32_t added_count = 0;     // removed_count - added_count: 4 (triangle), 2 (edge; 1 on a boundary), the piece
    uint32_t parents_first = 0;   // into MeshLod::dependencies: records that created a removed triangle
    uint32_t parents_count = 0;
    uint32_t children_first = 0;  // into MeshLod::dependencies: records that remove an added triangle
    uint32_t children_count = 0;
};

// Bind-space bounds of a record's patch, for view-dependent selection.
struct RecordBounds {
    Vec3 center{0.0f};
    float radius = 0.0f;
    Vec3 cone_axis{0.0f};     // area-weighted mean normal of the removed triangles (unit, or 0)
    float cone_sin = 1.0f;    // sin of the half-angle around cone_axis containing every normal (1: any)
};

struct MeshLodStats {
    uint32_t welded_vertices = 0;
    uint32_t eligible_vertices = 0;  // welded vertices free to merge (eligible and unflagged)
    uint32_t locked_by_rule = 0;     // welded vertices the eligibility rule locks
    uint32_t locked_by_topology = 0; // eligible but on a boundary, material border, non-manifold, or a seam
                                     // whose wedges differ in weights (or any seam with lock_seams)
    uint32_t refused_topology = 0;   // collapses refused by the link condition
    uint32_t refused_valence = 0;    // refused: the new vertex would exceed max_valence
    uint32_t refused_seam = 0;       // refused: one chart would get two different wedges of one vertex
    uint32_t refused_normal = 0;     // refused: a normal would turn past the limit
    uint32_t refused_area = 0;       // refused: a zero-area triangle would appear
    uint32_t boundary_edges = 0;     // of the welded source mesh (never grows at any level)
    uint32_t non_manifold_edges = 0;
    uint32_t removed_components = 0; // aggressive stage: pieces removed whole (records that add no triangle)
};

struct MeshLod {
    explicit MeshLod(MemoryResource* r = std::pmr::get_default_resource())
        : vertices(r), welded_of_vertex(r), triangles(r), triangle_material(r), materials(r), records(r),
          removed_triangles(r), dependencies(r), bounds(r), triangles_at_level(r), node_successor(r),
          node_merge_record(r), pose_palettes(r), vertex_triangle_first(r), vertex_triangles(r),
          record_vertex_first(r), record_vertices(r) {}
    MeshLod(const MeshLod&) = delete;
    MeshLod& operator=(const MeshLod&) = delete;
    MeshLod(MeshLod&&) = default;

    SkinnedMesh vertices;              // see OUTPUTS above
    Array<uint32_t> welded_of_vertex;  // per vertex: welded id (new vertices get ids past the source's)
    Array<uint32_t> triangles;         // 3 vertex ids per triangle
    Array<uint32_t> triangle_material; // material range index per triangle
    Array<MaterialRange> materials;    // the source's ranges (empty when it has none)
    Array<CollapseRecord> records;     // in build order: record r depends only on records < r
    Array<uint32_t> removed_triangles;
    Array<uint32_t> dependencies;
    Array<RecordBounds> bounds;        // per record
    Array<uint32_t> triangles_at_level; // recordCount() + 1 entries: triangles of each progressive level
    // Per welded node (welded_of_vertex ids): the node it was merged into and the record that
    // merged it (kNoRecord for both when no record does). Record ids grow along a chain, so a
    // source vertex's node at progressive level L is found by following successors while
    // the merging record is below L (the level's measured error reads it).
    Array<uint32_t> node_successor;
    Array<uint32_t> node_merge_record;
    // The poses the build sampled (samplePosePalettes): pose-major skinning palettes,
    // pose_joint_count matrices each; pose 0 is the skeleton's bind pose (the stored bind shape
    // skinned: inverse binds may scale it); the simplifier's quadrics read it as stored.
    Array<Mat4> pose_palettes;
    uint32_t pose_count = 0;
    uint32_t pose_joint_count = 0;
    // Derived from the fields above by indexMeshLodTopology (buildMeshLod calls it; a loader
    // that fills the fields itself calls it after), read by MeshLodState so that a
    // character's state holds only bits (docs/mesh_lod.md, "Per-character state"):
    //   vertex v: the triangles (of every level, ascending ids) that use it, at
    //     vertex_triangles[vertex_triangle_first[v] .. vertex_triangle_first[v + 1]);
    //   record r: the vertices of its removed triangles that no added triangle uses (they
    //     may fall out of use when r is applied), at record_vertices[record_vertex_first[2r]
    //     .. [2r + 1]), then those of its added triangles that no removed one uses (they may
    //     fall out of use when r is undone), up to record_vertex_first[2r + 2].
    Array<uint32_t> vertex_triangle_first;  // vertexCount() + 1 entries
    Array<uint32_t> vertex_triangles;
    Array<uint32_t> record_vertex_first;    // 2 * recordCount() + 1 entries
    Array<uint32_t> record_vertices;
    uint32_t source_vertex_count = 0;
    uint32_t source_triangle_count = 0;
    // Records of the safe stage; the rest (edge step with options.aggressive) are the
    // aggressive stage's. The safe stage's records are the same with or without it.
    uint32_t safe_record_count = 0;
    MeshLodOptions options;            // as built
    MeshLodStats stats;

    uint32_t recordCount() const noexcept { return static_cast<uint32_t>(records.size()); }
    uint32_t totalTriangleCount() const noexcept { return static_cast<uint32_t>(triangles.size() / 3); }
    uint32_t vertexCount() const noexcept { return vertices.vertexCount(); }
    // Triangles of progressive level `level` (clamped to recordCount()).
    uint32_t triangleCountAtLevel(uint32_t level) const noexcept;
    // The smallest level whose triangle count is <= count (recordCount() if none reaches it).
    uint32_t levelForTriangleCount(uint32_t count) const noexcept;
    // Same for round(ratio * source_triangle_count); InvalidArgument unless 0 < ratio <= 1.
    Result levelForTriangleRatio(float ratio, uint32_t* out_level) const noexcept;
    // Smallest triangle count / source triangle count reachable (all records applied).
    float reachableRatio() const noexcept;
};

// Builds the LoD of asset.mesh (the asset must pass validateAsset). `context` names the
// asset in messages. Fails with InvalidArgument on bad options, InvalidData on an empty
// mesh. Non-manifold input and a mesh with no eligible vertex build (with a warning).
// The result lives in out's memory resource; out is emptied first.
Result buildMeshLod(const Asset& asset, const MeshLodOptions& options, const char* context, const Logger& log,
                    MeshLod& out);

// Index buffer of progressive level `level` over lod.vertices, triangles grouped by material
// range (in range order, triangle ids ascending inside one), plus one MaterialRange per
// source range (empty when the source has none). Level 0 reproduces the source indices.
void extractLevelIndices(const MeshLod& lod, uint32_t level, Array<uint32_t>& out_indices,
                         Array<MaterialRange>& out_ranges);

// The same level as a stand-alone SkinnedMesh holding only the vertices it uses (in
// ascending id order), for writers and metrics that take an ordinary mesh.
void extractLevelMesh(const MeshLod& lod, uint32_t level, SkinnedMesh& out);

// Fills the derived topology arrays of `lod` (see MeshLod) from its triangles and records.
// Allocates; O(triangles + records).
void indexMeshLodTopology(MeshLod& lod);

struct MeshLodMemory {
    size_t source_bytes = 0;      // source vertices (all attributes, 8 slots) + source index bytes
    size_t record_bytes = 0;      // records, removed ids, dependencies, bounds, added triangles + materials
    size_t new_vertex_bytes = 0;  // the vertices the records create
    size_t topology_bytes = 0;    // the derived arrays MeshLodState reads (indexMeshLodTopology)
};
MeshLodMemory meshLodMemory(const MeshLod& lod) noexcept;

}  // namespace mlod
