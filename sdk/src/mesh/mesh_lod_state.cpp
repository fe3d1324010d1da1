// Per-character mesh LoD state: incremental apply/undo of collapse records over three bit
// sets (records applied, triangles active, vertices used); the LoD's topology says which
// vertices a record may take out of use.
#include "mlod/mesh/mesh_lod_state.hpp"

#include <algorithm>

#include "mlod/core/assert.hpp"
#include "mlod/core/bits.hpp"

namespace mlod {

namespace {

size_t wordsFor(uint32_t bits) noexcept { return bitWords(bits); }

}  // namespace

void MeshLodState::init(const MeshLod& lod) {
    MLOD_ASSERT(lod.vertex_triangle_first.size() == static_cast<size_t>(lod.vertexCount()) + 1 &&
                lod.record_vertex_first.size() == 2 * static_cast<size_t>(lod.recordCount()) + 1);
    lod_ = &lod;
    applied_.assign(wordsFor(lod.recordCount()), 0);
    triangles_.assign(wordsFor(lod.totalTriangleCount()), 0);
    vertices_.assign(wordsFor(lod.vertexCount()), 0);
    triangle_count_ = vertex_count_ = applied_count_ = prefix_ = 0;
    for (uint32_t t = 0; t < lod.source_triangle_count; ++t) {
        setBit(triangles_, t);
        for (uint32_t k = 0; k < 3; ++k) useVertex(lod.triangles[static_cast<size_t>(t) * 3 + k]);
    }
    triangle_count_ = lod.source_triangle_count;
}

void MeshLodState::useVertex(uint32_t v) noexcept {
    if (testBit(vertices_, v)) return;
    setBit(vertices_, v);
    ++vertex_count_;
}

void MeshLodState::recheckVertex(uint32_t v) noexcept {
    if (!testBit(vertices_, v)) return;
    const uint32_t* t = lod_->vertex_triangles.data();
    for (uint32_t i = lod_->vertex_triangle_first[v]; i < lod_->vertex_triangle_first[v + 1]; ++i)
        if (testBit(triangles_, t[i])) return;
    clearBit(vertices_, v);
    --vertex_count_;
}

// Triangle bits first, then the vertices: those only the removed triangles used are
// rechecked against the triangles now active, those only the added ones use are in use.
void MeshLodState::applyRecord(uint32_t r) noexcept {
    const CollapseRecord& rec = lod_->records[r];
    const uint32_t* removed = &lod_->removed_triangles[rec.removed_first];
    for (uint32_t i = 0; i < rec.removed_count; ++i) clearBit(triangles_, removed[i]);
    for (uint32_t i = 0; i < rec.added_count; ++i) setBit(triangles_, rec.added_first + i);
    triangle_count_ = triangle_count_ - rec.removed_count + rec.added_count;
    const uint32_t* first = &lod_->record_vertex_first[2 * static_cast<size_t>(r)];
    const uint32_t* v = lod_->record_vertices.data();
    for (uint32_t i = first[0]; i < first[1]; ++i) recheckVertex(v[i]);
    for (uint32_t i = first[1]; i < first[2]; ++i) useVertex(v[i]);
    setBit(applied_, r);
    ++applied_count_;
    if (r == prefix_)
        while (prefix_ < lod_->recordCount() && testBit(applied_, prefix_)) ++prefix_;
}

void MeshLodState::undoRecord(uint32_t r) noexcept {
    const CollapseRecord& rec = lod_->records[r];
    for (uint32_t i = 0; i < rec.added_count; ++i) clearBit(triangles_, rec.added_first + i);
    const uint32_t* removed = &lod_->removed_triangles[rec.removed_first];
    for (uint32_t i = 0; i < rec.removed_count; ++i) setBit(triangles_, removed[i]);
    triangle_count_ = triangle_count_ + rec.removed_count - rec.added_count;
    const uint32_t* first = &lod_->record_vertex_first[2 * static_cast<size_t>(r)];
    const uint32_t* v = lod_->record_vertices.data();
    for (uint32_t i = first[1]; i < first[2]; ++i) recheckVertex(v[i]);
    for (uint32_t i = first[0]; i < first[1]; ++i) useVertex(v[i]);
    clearBit(applied_, r);
    --applied_count_;
    if (r < prefix_) prefix_ = r;
}

bool MeshLodState::canApply(uint32_t r) const noexcept {
    if (!lod_ || r >= lod_->recordCount() || testBit(applied_, r)) return false;
    const CollapseRecord& rec = lod_->records[r];
    for (uint32_t i = 0; i < rec.parents_count; ++i)
        if (!testBit(applied_, lod_->dependencies[rec.parents_first + i])) return false;
    return true;
}

bool MeshLodState::canUndo(uint32_t r) const noexcept {
    if (!lod_ || r >= lod_->recordCount() || !testBit(applied_, r)) return false;
    const CollapseRecord& rec = lod_->records[r];
    for (uint32_t i = 0; i < rec.children_count; ++i)
        if (testBit(applied_, lod_->dependencies[rec.children_first + i])) return false;
    return true;
}

Result MeshLodState::apply(uint32_t r) noexcept {
    if (!canApply(r)) return Result::InvalidArgument;
    applyRecord(r);
    return Result::Ok;
}

Result MeshLodState::undo(uint32_t r) noexcept {
    if (!canUndo(r)) return Result::InvalidArgument;
    undoRecord(r);
    return Result::Ok;
}

Result MeshLodState::setLevel(uint32_t level) noexcept {
    if (!lod_ || level > lod_->recordCount()) return Result::InvalidArgument;
    if (!isProgressive()) {
        // Leave a selective cut: children always follow parents in build order, so undoing
        // from the end and applying from the start respects every dependency.
        for (uint32_t r = lod_->recordCount(); r-- > level;)
            if (testBit(applied_, r)) undoRecord(r);
        for (uint32_t r = 0; r < level; ++r)
            if (!testBit(applied_, r)) applyRecord(r);
        return Result::Ok;
    }
    while (prefix_ < level) applyRecord(prefix_);
    while (prefix_ > level) undoRecord(prefix_ - 1);
    return Result::Ok;
}

Result MeshLodState::setTriangleRatio(float ratio) noexcept {
    if (!lod_) return Result::InvalidArgument;
    uint32_t level = 0;
    const Result r = lod_->levelForTriangleRatio(ratio, &level);
    if (!ok(r)) return r;
    return setLevel(level);
}

Result MeshLodState::setTriangleCount(uint32_t count) noexcept {
    if (!lod_) return Result::InvalidArgument;
    return setLevel(lod_->levelForTriangleCount(count));
}

uint32_t MeshLodState::writeActiveTriangles(uint32_t* out) const noexcept {
    uint32_t n = 0;
    if (lod_) forEachSetBit(triangles_.data(), wordsFor(lod_->totalTriangleCount()), [&](uint32_t t) { out[n++] = t; });
    return n;
}

uint32_t MeshLodState::writeActiveVertices(uint32_t* out) const noexcept {
    uint32_t n = 0;
    if (lod_) forEachSetBit(vertices_.data(), wordsFor(lod_->vertexCount()), [&](uint32_t v) { out[n++] = v; });
    return n;
}

// The highest used vertex is in the last nonzero word: no vertex past 65535 is used when
// every word from 65536 / 64 on is zero.
bool MeshLodState::fitsIndex16() const noexcept {
    for (size_t w = 65536 / 64; w < wordsFor(lod_->vertexCount()); ++w)
        if (vertices_[w]) return false;
    return true;
}

template <class Index>
Result MeshLodState::writeAll(Index* out, size_t capacity, size_t* out_written) const noexcept {
    const size_t need = static_cast<size_t>(triangle_count_) * 3;
    if (!lod_ || !out || capacity < need) return Result::InvalidArgument;
    if (sizeof(Index) == 2 && !fitsIndex16()) return Result::InvalidArgument;
    const uint32_t* tri = lod_->triangles.data();
    Index* o = out;
    for (size_t w = 0; w < wordsFor(lod_->totalTriangleCount()); ++w) {
        uint64_t bits = triangles_[w];
        if (bits == ~uint64_t{0}) {  // 64 active triangles in a row (most words near full detail): one copy
            const uint32_t* k = tri + w * 64 * 3;
            for (uint32_t i = 0; i < 64 * 3; ++i) o[i] = static_cast<Index>(k[i]);
            o += 64 * 3;
            continue;
        }
        for (; bits; bits &= bits - 1) {
            const uint32_t* k = tri + (w * 64 + lowestSetBit(bits)) * 3;
            o[0] = static_cast<Index>(k[0]);
            o[1] = static_cast<Index>(k[1]);
            o[2] = static_cast<Index>(k[2]);
            o += 3;
        }
    }
    if (out_written) *out_written = need;
    return Result::Ok;
}

Result MeshLodState::writeIndices(uint32_t* out, size_t capacity, size_t* out_written) const noexcept {
    return writeAll(out, capacity, out_written);
}

Result MeshLodState::writeIndices(uint16_t* out, size_t capacity, size_t* out_written) const noexcept {
    return writeAll(out, capacity, out_written);
}

// Counting sort by material range: one pass counts into the caller's ranges, one places
// (first_triangle serves as the cursor, then is restored from the counts).
template <class Index>
Result MeshLodState::writeGrouped(Index* out, size_t capacity, MaterialRange* out_ranges, uint32_t range_capacity,
                                  size_t* out_written) const noexcept {
    if (!lod_) return Result::InvalidArgument;
    const uint32_t range_count = static_cast<uint32_t>(lod_->materials.size());
    if (range_count == 0) return writeAll(out, capacity, out_written);
    const size_t need = static_cast<size_t>(triangle_count_) * 3;
    if (!out || capacity < need || !out_ranges || range_capacity < range_count) return Result::InvalidArgument;
    if (sizeof(Index) == 2 && !fitsIndex16()) return Result::InvalidArgument;
    const size_t words = wordsFor(lod_->totalTriangleCount());
    const uint32_t* material = lod_->triangle_material.data();
    for (uint32_t m = 0; m < range_count; ++m) out_ranges[m] = {0, 0, lod_->materials[m].material};
    forEachSetBit(triangles_.data(), words, [&](uint32_t t) { ++out_ranges[material[t]].triangle_count; });
    uint32_t first = 0;
    for (uint32_t m = 0; m < range_count; ++m) {
        out_ranges[m].first_triangle = first;
        first += out_ranges[m].triangle_count;
    }
    const uint32_t* tri = lod_->triangles.data();
    forEachSetBit(triangles_.data(), words, [&](uint32_t t) {
        const size_t at = static_cast<size_t>(out_ranges[material[t]].first_triangle++) * 3;
        const uint32_t* k = tri + static_cast<size_t>(t) * 3;
        for (uint32_t j = 0; j < 3; ++j) out[at + j] = static_cast<Index>(k[j]);
    });
    for (uint32_t m = 0; m < range_count; ++m) out_ranges[m].first_triangle -= out_ranges[m].triangle_count;
    if (out_written) *out_written = need;
    return Result::Ok;
}

Result MeshLodState::writeIndicesByMaterial(uint32_t* out, size_t capacity, MaterialRange* out_ranges,
                                            uint32_t range_capacity, size_t* out_written) const noexcept {
    return writeGrouped(out, capacity, out_ranges, range_capacity, out_written);
}

Result MeshLodState::writeIndicesByMaterial(uint16_t* out, size_t capacity, MaterialRange* out_ranges,
                                            uint32_t range_capacity, size_t* out_written) const noexcept {
    return writeGrouped(out, capacity, out_ranges, range_capacity, out_written);
}

}  // namespace mlod
