// Per-character mesh LoD state over one shared, immutable MeshLod: which records are
// applied, and from them which triangles and vertices are in use, kept up to date
// incrementally as three bit sets (one bit per record, per triangle of any level, per
// vertex of the build's buffer; docs/mesh_lod.md "Per-character state"): everything else
// it reads is the LoD's (its derived topology). init() allocates; every other call
// allocates nothing and costs O(records applied or undone), except where noted.
//
// Progressive use: setLevel / setTriangleRatio / setTriangleCount apply or undo only the
// records between the current level and the new one. Selective use: apply(r) / undo(r) on
// any record whose dependencies hold, or setViewDependent() which collapses back-facing /
// off-screen patches first. The outputs depend only on the set of applied records, never on
// the order they were applied in: triangles come in ascending id order (level 0 reproduces
// the source index buffer; any progressive level, the shared level's order within a range).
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
        : applied_(r), triangles_(r), vertices_(r) {}

    // Binds to `lod` (which must outlive the state, its topology indexed) at level 0. Within
    // the capacity an earlier init() reserved (a larger LoD), allocates nothing.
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
    bool isApplied(uint32_t record) const noexcept { return testBit(applied_, record); }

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
    uint32_t vertexCount() const noexcept { return vertex_count_; }
    bool triangleActive(uint32_t t) const noexcept { return testBit(triangles_, t); }  // t < lod.totalTriangleCount()
    bool vertexActive(uint32_t v) const noexcept { return testBit(vertices_, v); }     // v < lod.vertexCount()
    // Bit v % 64 of word v / 64 is set when vertex v is in use (lod.vertexCount() bits).
    const uint64_t* activeVertexBits() const noexcept { return vertices_.data(); }
    // The ids of the active triangles / vertices, ascending, into `out` (room for
    // triangleCount() / vertexCount() entries); returns how many. O(what the LoD holds / 64 + written).
    uint32_t writeActiveTriangles(uint32_t* out) const noexcept;
    uint32_t writeActiveVertices(uint32_t* out) const noexcept;

    // Index buffer of the current mesh over lod.vertices (3 * triangleCount() entries), the
    // active triangles in ascending id order.
    // InvalidArgument if capacity is too small, or (16-bit) a used vertex id exceeds 65535.
    Result writeIndices(uint32_t* out, size_t capacity, size_t* out_written) const noexcept;
    Result writeIndices(uint16_t* out, size_t capacity, size_t* out_written) const noexcept;
    // The same buffer grouped by material range, for a multi-material host: the active
    // triangles of range 0 first (ascending ids), then range 1, ...; out_ranges gets one
    // MaterialRange per lod.materials entry (its material, and first_triangle /
    // triangle_count of its run in this buffer; the runs follow each other and cover it).
    // Without ranges it equals writeIndices and writes no range. O(triangleCount() + the
    // LoD's triangles / 64), no allocation. InvalidArgument as writeIndices, or when
    // range_capacity is below lod.materials.size() (out_ranges null included); nothing is written then.
    Result writeIndicesByMaterial(uint32_t* out, size_t capacity, MaterialRange* out_ranges, uint32_t range_capacity,
                                  size_t* out_written) const noexcept;
    Result writeIndicesByMaterial(uint16_t* out, size_t capacity, MaterialRange* out_ranges, uint32_t range_capacity,
                                  size_t* out_written) const noexcept;

    const MeshLod* lod() const noexcept { return lod_; }
    // Bytes of the arrays init() reserved (what one character's state costs besides the object).
    size_t arrayBytes() const noexcept {
        return (applied_.capacity() + triangles_.capacity() + vertices_.capacity()) * sizeof(uint64_t);
    }

private:
    using Bits = Array<uint64_t>;
    static bool testBit(const Bits& b, uint32_t i) noexcept { return (b[i >> 6] >> (i & 63)) & 1u; }
    static void setBit(Bits& b, uint32_t i) noexcept { b[i >> 6] |= uint64_t{1} << (i & 63); }
    static void clearBit(Bits& b, uint32_t i) noexcept { b[i >> 6] &= ~(uint64_t{1} << (i & 63)); }
    void applyRecord(uint32_t record) noexcept;
    void undoRecord(uint32_t record) noexcept;
    void useVertex(uint32_t v) noexcept;
    void recheckVertex(uint32_t v) noexcept;  // clears v's bit when no active triangle uses it
    bool fitsIndex16() const noexcept;        // every active vertex id <= 65535
    uint32_t recordVisibility(uint32_t record, const MeshLodView& view) const noexcept;
    template <class Index>
    Result writeGrouped(Index* out, size_t capacity, MaterialRange* out_ranges, uint32_t range_capacity,
                        size_t* out_written) const noexcept;
    template <class Index>
    Result writeAll(Index* out, size_t capacity, size_t* out_written) const noexcept;

    const MeshLod* lod_ = nullptr;
    Bits applied_;    // per record
    Bits triangles_;  // per triangle of lod.triangles: active
    Bits vertices_;   // per vertex of lod.vertices: used by an active triangle
    uint32_t triangle_count_ = 0;
    uint32_t vertex_count_ = 0;
    uint32_t applied_count_ = 0;
    uint32_t prefix_ = 0;
};

}  // namespace mlod
