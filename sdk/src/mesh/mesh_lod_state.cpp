// Per-character mesh LoD state: incremental apply/undo of collapse records.
#include "mlod/mesh/mesh_lod_state.hpp"

#include <algorithm>

namespace mlod {

void MeshLodState::init(const MeshLod& lod) {
    lod_ = &lod;
    const uint32_t total = lod.totalTriangleCount();
    const uint32_t vertices = lod.vertexCount();
    applied_.assign(lod.recordCount(), 0);
    active_triangles_.assign(total, 0);
    triangle_slot_.assign(total, 0);
    active_vertices_.assign(vertices, 0);
    vertex_slot_.assign(vertices, 0);
    vertex_refs_.assign(vertices, 0);
    triangle_count_ = vertex_count_ = applied_count_ = prefix_ = 0;
    for (uint32_t t = 0; t < lod.source_triangle_count; ++t) addTriangle(t);
}

void MeshLodState::refVertex(uint32_t v) noexcept {
    if (vertex_refs_[v]++ == 0) {
        vertex_slot_[v] = vertex_count_;
        active_vertices_[vertex_count_++] = v;
    }
}

void MeshLodState::unrefVertex(uint32_t v) noexcept {
    if (--vertex_refs_[v] != 0) return;
    const uint32_t slot = vertex_slot_[v];
    const uint32_t last = active_vertices_[--vertex_count_];
    active_vertices_[slot] = last;
    vertex_slot_[last] = slot;
}

void MeshLodState::addTriangle(uint32_t t) noexcept {
    triangle_slot_[t] = triangle_count_;
    active_triangles_[triangle_count_++] = t;
    const uint32_t* k = &lod_->triangles[static_cast<size_t>(t) * 3];
    refVertex(k[0]);
    refVertex(k[1]);
    refVertex(k[2]);
}

// Swap-with-last removal; the slot stays recorded so reinsertTriangle can reverse it exactly.
void MeshLodState::removeTriangle(uint32_t t) noexcept {
    const uint32_t* k = &lod_->triangles[static_cast<size_t>(t) * 3];
    unrefVertex(k[2]);
    unrefVertex(k[1]);
    unrefVertex(k[0]);
    const uint32_t slot = triangle_slot_[t];
    const uint32_t last = active_triangles_[--triangle_count_];
    active_triangles_[slot] = last;
    triangle_slot_[last] = slot;
    triangle_slot_[t] = slot;
}

// Exact inverse of removeTriangle when nothing else changed in between (LIFO undo); still a
// correct insertion (a permutation of the active list) otherwise.
void MeshLodState::reinsertTriangle(uint32_t t) noexcept {
    const uint32_t slot = triangle_slot_[t];
    if (slot < triangle_count_) {
        const uint32_t moved = active_triangles_[slot];
        active_triangles_[triangle_count_] = moved;
        triangle_slot_[moved] = triangle_count_;
        active_triangles_[slot] = t;
        triangle_slot_[t] = slot;
        ++triangle_count_;
    } else {
        triangle_slot_[t] = triangle_count_;
        active_triangles_[triangle_count_++] = t;
    }
    const uint32_t* k = &lod_->triangles[static_cast<size_t>(t) * 3];
    // Vertex list: same exact-reversal idea (refVertex appends, unrefVertex swaps with last).
    for (uint32_t i = 0; i < 3; ++i) {
        const uint32_t v = k[i];
        if (vertex_refs_[v]++ != 0) continue;
        const uint32_t vslot = vertex_slot_[v];
        if (vslot < vertex_count_ && active_vertices_[vslot] != v) {
            const uint32_t moved = active_vertices_[vslot];
            active_vertices_[vertex_count_] = moved;
            vertex_slot_[moved] = vertex_count_;
            active_vertices_[vslot] = v;
        } else {
            vertex_slot_[v] = vertex_count_;
            active_vertices_[vertex_count_] = v;
        }
        ++vertex_count_;
    }
}

void MeshLodState::applyRecord(uint32_t r) noexcept {
    const CollapseRecord& rec = lod_->records[r];
    const uint32_t* removed = &lod_->removed_triangles[rec.removed_first];
    for (uint32_t i = 0; i < rec.removed_count; ++i) removeTriangle(removed[i]);
    for (uint32_t i = 0; i < rec.added_count; ++i) addTriangle(rec.added_first + i);
    applied_[r] = 1;
    ++applied_count_;
    if (r == prefix_)
        while (prefix_ < applied_.size() && applied_[prefix_]) ++prefix_;
}

void MeshLodState::undoRecord(uint32_t r) noexcept {
    const CollapseRecord& rec = lod_->records[r];
    for (uint32_t i = rec.added_count; i-- > 0;) removeTriangle(rec.added_first + i);
    const uint32_t* removed = &lod_->removed_triangles[rec.removed_first];
    for (uint32_t i = rec.removed_count; i-- > 0;) reinsertTriangle(removed[i]);
    applied_[r] = 0;
    --applied_count_;
    if (r < prefix_) prefix_ = r;
}

bool MeshLodState::canApply(uint32_t r) const noexcept {
    if (!lod_ || r >= applied_.size() || applied_[r]) return false;
    const CollapseRecord& rec = lod_->records[r];
    for (uint32_t i = 0; i < rec.parents_count; ++i)
        if (!applied_[lod_->dependencies[rec.parents_first + i]]) return false;
    return true;
}

bool MeshLodState::canUndo(uint32_t r) const noexcept {
    if (!lod_ || r >= applied_.size() || !applied_[r]) return false;
    const CollapseRecord& rec = lod_->records[r];
    for (uint32_t i = 0; i < rec.children_count; ++i)
        if (applied_[lod_->dependencies[rec.children_first + i]]) return false;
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
            if (applied_[r]) undoRecord(r);
        for (uint32_t r = 0; r < level; ++r)
            if (!applied_[r]) applyRecord(r);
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

Result MeshLodState::writeIndices(uint32_t* out, size_t capacity, size_t* out_written) const noexcept {
    const size_t need = static_cast<size_t>(triangle_count_) * 3;
    if (!lod_ || !out || capacity < need) return Result::InvalidArgument;
    for (uint32_t i = 0; i < triangle_count_; ++i) {
        const uint32_t* k = &lod_->triangles[static_cast<size_t>(active_triangles_[i]) * 3];
        out[i * 3] = k[0];
        out[i * 3 + 1] = k[1];
        out[i * 3 + 2] = k[2];
    }
    if (out_written) *out_written = need;
    return Result::Ok;
}

// Counting sort by material range: one pass counts into the caller's ranges, one places
// (first_triangle serves as the cursor, then is restored from the counts).
template <class Index>
Result MeshLodState::writeGrouped(Index* out, size_t capacity, MaterialRange* out_ranges, uint32_t range_capacity,
                                  size_t* out_written) const noexcept {
    if (!lod_) return Result::InvalidArgument;
    const uint32_t range_count = static_cast<uint32_t>(lod_->materials.size());
    if (range_count == 0) return writeIndices(out, capacity, out_written);
    const size_t need = static_cast<size_t>(triangle_count_) * 3;
    if (!out || capacity < need || !out_ranges || range_capacity < range_count) return Result::InvalidArgument;
    if (sizeof(Index) == 2)
        for (uint32_t i = 0; i < vertex_count_; ++i)
            if (active_vertices_[i] > 0xFFFFu) return Result::InvalidArgument;
    for (uint32_t m = 0; m < range_count; ++m) out_ranges[m] = {0, 0, lod_->materials[m].material};
    for (uint32_t i = 0; i < triangle_count_; ++i) ++out_ranges[lod_->triangle_material[active_triangles_[i]]].triangle_count;
    uint32_t first = 0;
    for (uint32_t m = 0; m < range_count; ++m) {
        out_ranges[m].first_triangle = first;
        first += out_ranges[m].triangle_count;
    }
    for (uint32_t i = 0; i < triangle_count_; ++i) {
        const uint32_t t = active_triangles_[i];
        const size_t at = static_cast<size_t>(out_ranges[lod_->triangle_material[t]].first_triangle++) * 3;
        const uint32_t* k = &lod_->triangles[static_cast<size_t>(t) * 3];
        for (uint32_t j = 0; j < 3; ++j) out[at + j] = static_cast<Index>(k[j]);
    }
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

Result MeshLodState::writeIndices(uint16_t* out, size_t capacity, size_t* out_written) const noexcept {
    const size_t need = static_cast<size_t>(triangle_count_) * 3;
    if (!lod_ || !out || capacity < need) return Result::InvalidArgument;
    for (uint32_t i = 0; i < vertex_count_; ++i)
        if (active_vertices_[i] > 0xFFFFu) return Result::InvalidArgument;
    for (uint32_t i = 0; i < triangle_count_; ++i) {
        const uint32_t* k = &lod_->triangles[static_cast<size_t>(active_triangles_[i]) * 3];
        out[i * 3] = static_cast<uint16_t>(k[0]);
        out[i * 3 + 1] = static_cast<uint16_t>(k[1]);
        out[i * 3 + 2] = static_cast<uint16_t>(k[2]);
    }
    if (out_written) *out_written = need;
    return Result::Ok;
}

}  // namespace mlod
