// Per-character mesh LoD state over one shared, immutable MeshLod: which records are
// applied, the active triangles and the active vertices, kept up to date incrementally.
// init() allocates (O(triangles + vertices) of the LoD); every other call allocates nothing
// and costs O(number of records applied or undone), except where noted.
//
// Progressive use: setLevel / setTriangleRatio / setTriangleCount apply or undo only the
// records between the current level and the new one. Undoing in reverse order of applying
// restores the active triangle order exactly (level 0 reproduces the source index buffer).
// Selective use: apply(r) / undo(r) on any record whose dependencies hold, or
// setViewDependent() which collapses back-facing / off-screen patches first.
#pragma once
#include <cstdint>

#include "mlod/mesh/mesh_lod.hpp"

namespace mlod {

// Everything in the LoD's bind (model) space: transform the eye and frustum by the inverse of
// the character's model matrix first.
struct MeshLodView {
    Vec3 eye{0.0f};
    bool use_frustum = false;
    Vec4 planes[6];  // inside: dot(xyz, p) + w >= 0
};

class MeshLodState {
public:
    explicit MeshLodState(MemoryResource* r = std::pmr::get_default_resource())
        : applied_(r), active_triangles_(r), triangle_slot_(r), active_vertices_(r), vertex_slot_(r),
          vertex_refs_(r) {}

    // Binds to `lod` (which must outlive the state) at level 0.
    void init(const MeshLod& lod);
    bool valid() const noexcept { return lod_ != nullptr; }

    // Progressive level = number of records applied in build order; InvalidArgument past recordCount().
    Result setLevel(uint32_t level) noexcept;
    // InvalidArgument unless 0 < ratio <= 1 (NaN included).
    Result setTriangleRatio(float ratio) noexcept;
    Result setTriangleCount(uint32_t count) noexcept;

    // Selective LoD. canApply: not applied and every parent applied. canUndo: applied and
    // no child applied. apply/undo return InvalidArgument when that does not hold.
    bool canApply(uint32_t record) const noexcept;
    bool canUndo(uint32_t record) const noexcept;
    Result apply(uint32_t record) noexcept;
    Result undo(uint32_t record) noexcept;
    bool isApplied(uint32_t record) const noexcept { return applied_[record] != 0; }

    // Reaches at most `count` triangles (as close as the records allow), collapsing first the
    // records whose patch lies outside the frustum or is back-facing, then those turned away
    // from view.eye, then the rest (build order within each class); refines the patches facing
    // the eye first. Costs O(recordCount()) per call; allocates nothing.
    Result setViewDependent(uint32_t count, const MeshLodView& view) noexcept;

    // True when the applied records are exactly a prefix of the build order.
    bool isProgressive() const noexcept { return applied_count_ == prefix_; }
    uint32_t level() const noexcept { return prefix_; }  // progressive level (length of the applied prefix)
    uint32_t appliedCount() const noexcept { return applied_count_; }

    uint32_t triangleCount() const noexcept { return triangle_count_; }
    const uint32_t* activeTriangles() const noexcept { return active_triangles_.data(); }  // triangle ids
    uint32_t vertexCount() const noexcept { return vertex_count_; }
    const uint32_t* activeVertices() const noexcept { return active_vertices_.data(); }  // vertex ids in use

    // Index buffer of the current mesh over lod.vertices (3 * triangleCount() entries).
    // InvalidArgument if capacity is too small, or (16-bit) a used vertex id exceeds 65535.
    Result writeIndices(uint32_t* out, size_t capacity, size_t* out_written) const noexcept;
    Result writeIndices(uint16_t* out, size_t capacity, size_t* out_written) const noexcept;
    // The same buffer grouped by material range, for a multi-material host: the active
    // triangles of range 0 first (in active order), then range 1, ...; out_ranges gets one
    // MaterialRange per lod.materials entry (its material, and first_triangle /
    // triangle_count of its run in this buffer; the runs follow each other and cover it).
    // Without ranges it equals writeIndices and writes no range. O(triangleCount()), no
    // allocation. InvalidArgument as writeIndices, or when range_capacity is below
    // lod.materials.size() (out_ranges null included); nothing is written then.
    Result writeIndicesByMaterial(uint32_t* out, size_t capacity, MaterialRange* out_ranges, uint32_t range_capacity,
                                  size_t* out_written) const noexcept;
    Result writeIndicesByMaterial(uint16_t* out, size_t capacity, MaterialRange* out_ranges, uint32_t range_capacity,
                                  size_t* out_written) const noexcept;

    const MeshLod* lod() const noexcept { return lod_; }
    // Bytes of the arrays init() sized (what one character's state costs besides the object).
    size_t arrayBytes() const noexcept {
        return applied_.size() * sizeof(uint8_t) +
               (active_triangles_.size() + triangle_slot_.size() + active_vertices_.size() + vertex_slot_.size() +
                vertex_refs_.size()) * sizeof(uint32_t);
    }

private:
    void applyRecord(uint32_t record) noexcept;
    void undoRecord(uint32_t record) noexcept;
    void addTriangle(uint32_t t) noexcept;
    void removeTriangle(uint32_t t) noexcept;
    void reinsertTriangle(uint32_t t) noexcept;
    void refVertex(uint32_t v) noexcept;
    void unrefVertex(uint32_t v) noexcept;
    uint32_t recordVisibility(uint32_t record, const MeshLodView& view) const noexcept;
    template <class Index>
    Result writeGrouped(Index* out, size_t capacity, MaterialRange* out_ranges, uint32_t range_capacity,
                        size_t* out_written) const noexcept;

    const MeshLod* lod_ = nullptr;
    Array<uint8_t> applied_;
    Array<uint32_t> active_triangles_;
    Array<uint32_t> triangle_slot_;  // position in active_triangles_ (kept after removal to undo exactly)
    Array<uint32_t> active_vertices_;
    Array<uint32_t> vertex_slot_;
    Array<uint32_t> vertex_refs_;
    uint32_t triangle_count_ = 0;
    uint32_t vertex_count_ = 0;
    uint32_t applied_count_ = 0;
    uint32_t prefix_ = 0;
};

}  // namespace mlod
