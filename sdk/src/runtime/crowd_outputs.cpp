// What a crowd frame hands the host: per-character LoD, palettes, index buffers, CPU
// Power-Skinned vertices, and crowd-wide totals. Reads only; no allocation.
#include <algorithm>
#include <cmath>

#include "mlod/core/pose.hpp"
#include "mlod/runtime/crowd_context.hpp"
#include "mlod/simd/skinning_selection.hpp"

namespace mlod {

namespace {

constexpr uint32_t kMesh = static_cast<uint32_t>(LodLayer::Mesh);

template <typename Index>
Result writeLevelIndices(const uint32_t* indices, size_t count, Index* out, size_t capacity, size_t* out_written,
                         uint32_t vertex_count, const Logger& log) noexcept {
    if (!out || capacity < count)
        return fail(log, Result::InvalidArgument, "crowd indices: capacity %zu below %zu", out ? capacity : size_t{0},
                    count);
    if (sizeof(Index) == 2 && vertex_count > 65536)
        return fail(log, Result::InvalidArgument, "crowd indices: %u vertices do not fit 16-bit indices", vertex_count);
    for (size_t i = 0; i < count; ++i) out[i] = static_cast<Index>(indices[i]);
    if (out_written) *out_written = count;
    return Result::Ok;
}

}  // namespace

Result CrowdContext::characterLod(CharacterId id, CharacterLod* out) const noexcept {
    uint32_t slot = 0;
    Result res = slotOf(id, &slot);
    if (!ok(res)) return res;
    if (!out) return fail(log_, Result::InvalidArgument, "crowd context: character LoD: output is null");
    const Slot& s = slots_[slot];
    for (uint32_t l = 0; l < kLodLayerCount; ++l) {
        out->level[l] = s.posed_level[l];
        out->alpha[l] = s.alpha[l];
    }
    const CharacterType& type = typeOf(s);
    out->kept_joints =
        type.reducedSkeleton(s.posed_clip, s.posed_level[static_cast<uint32_t>(LodLayer::Skeleton)]).kept_count;
    out->motion_keys = type.motionKeys(s.posed_clip, s.posed_level[static_cast<uint32_t>(LodLayer::Motion)]).keyCount();
    out->triangles = s.triangles;
    out->vertices = s.vertices;
    out->mesh_records = s.mesh_records;
    out->update_interval = s.interval;
    out->extrapolated = s.extrapolated != 0 && s.updated == 0;
    out->baked = s.posed_baked != 0;
    // The palette changed (re-posed, extrapolated, or put back to the posed one): fetch or skin it again.
    out->updated = s.updated != 0 || out->extrapolated || s.restored != 0;
    out->error_px = projectedErrorPx(s);
    return Result::Ok;
}

Result CrowdContext::palette(CharacterId id, const Mat4** out_palette) const noexcept {
    uint32_t slot = 0;
    Result res = slotOf(id, &slot);
    if (!ok(res)) return res;
    if (!out_palette) return fail(log_, Result::InvalidArgument, "crowd context: palette: output is null");
    *out_palette = &palettes_[static_cast<size_t>(slot) * joint_count_];
    return Result::Ok;
}

template <typename Index>
Result CrowdContext::writeIndicesOf(CharacterId id, Index* out, size_t capacity, size_t* out_written) const noexcept {
    uint32_t slot = 0;
    Result res = slotOf(id, &slot);
    if (!ok(res)) return res;
    if (!mesh_states_.empty()) {
        const MeshLodState& state = mesh_states_[slot];
        res = state.writeIndices(out, capacity, out_written);
        if (!ok(res))
            return fail(log_, res, "crowd indices: capacity %zu below %u, or 16-bit indices too small", capacity,
                        3 * state.triangleCount());
        return res;
    }
    const CharacterType& type = typeOf(slots_[slot]);
    const SharedMeshLevels& shared = type.sharedLevels();
    const uint32_t level = slots_[slot].posed_level[kMesh];
    return writeLevelIndices(shared.levelIndices(level), static_cast<size_t>(shared.levelTriangleCount(level)) * 3, out,
                             capacity, out_written, type.mesh().vertexCount(), log_);
}

Result CrowdContext::writeIndices(CharacterId id, uint32_t* out, size_t capacity, size_t* out_written) const noexcept {
    return writeIndicesOf(id, out, capacity, out_written);
}

Result CrowdContext::writeIndices(CharacterId id, uint16_t* out, size_t capacity, size_t* out_written) const noexcept {
    return writeIndicesOf(id, out, capacity, out_written);
}

Result CrowdContext::sharedLevelSlot(CharacterId id, const char* what, uint32_t* out_slot) const noexcept {
    const Result res = slotOf(id, out_slot);
    if (!ok(res)) return res;
    if (!mesh_states_.empty())
        return fail(log_, Result::Unsupported,
                    "crowd %s: incremental mesh mode has a mesh per character (write_indices, skin)", what);
    return Result::Ok;
}

Result CrowdContext::sharedIndices(CharacterId id, const uint32_t** out_indices, size_t* out_count) const noexcept {
    uint32_t slot = 0;
    const Result res = sharedLevelSlot(id, "shared indices", &slot);
    if (!ok(res)) return res;
    if (!out_indices || !out_count) return fail(log_, Result::InvalidArgument, "crowd shared indices: an output is null");
    const SharedMeshLevels& shared = typeOf(slots_[slot]).sharedLevels();
    const uint32_t level = slots_[slot].posed_level[kMesh];
    *out_indices = shared.levelIndices(level);
    *out_count = static_cast<size_t>(shared.levelTriangleCount(level)) * 3;
    return Result::Ok;
}

Result CrowdContext::compactIndices(CharacterId id, const uint32_t** out_indices, size_t* out_count) const noexcept {
    uint32_t slot = 0;
    const Result res = sharedLevelSlot(id, "compact indices", &slot);
    if (!ok(res)) return res;
    if (!out_indices || !out_count) return fail(log_, Result::InvalidArgument, "crowd compact indices: an output is null");
    const CharacterType& type = typeOf(slots_[slot]);
    const uint32_t level = slots_[slot].posed_level[kMesh];
    *out_indices = type.levelCompactIndices(level);
    *out_count = static_cast<size_t>(type.sharedLevels().levelTriangleCount(level)) * 3;
    return Result::Ok;
}

Result CrowdContext::skinLevelStream(uint32_t slot, void* scratch, size_t scratch_bytes,
                                     const SkinningOutput& output) const noexcept {
    if (!scratch || scratch_bytes < scratch_bytes_)
        return fail(log_, Result::InvalidArgument, "crowd skin: scratch of %zu bytes, %zu needed",
                    scratch ? scratch_bytes : size_t{0}, scratch_bytes_);
    const Slot& s = slots_[slot];
    const CharacterType& type = typeOf(s);
    SkinningJob job;
    job.stream = &type.levelStream(s.posed_clip, s.posed_level[static_cast<uint32_t>(LodLayer::Skeleton)],
                                   s.posed_level[kMesh]);
    job.palette = &palettes_[static_cast<size_t>(slot) * joint_count_];
    job.palette_size = type.jointCount();
    job.output = output;
    job.output.unit_normals = options_.unit_normals;
    s.skinned.set(true);  // the host keeps this output while the pose is held: the hold stays frozen
    return skinWith(kernels_, job, log_);
}

Result CrowdContext::skinCompact(CharacterId id, void* scratch, size_t scratch_bytes, const SkinningOutput& output,
                                 uint32_t vertex_capacity, uint32_t* out_vertex_count) const noexcept {
    uint32_t slot = 0;
    const Result res = sharedLevelSlot(id, "compact skin", &slot);
    if (!ok(res)) return res;
    const uint32_t n = typeOf(slots_[slot]).levelVertexCount(slots_[slot].posed_level[kMesh]);
    if (vertex_capacity < n)
        return fail(log_, Result::InvalidArgument, "crowd compact skin: output holds %u vertices, the level has %u",
                    vertex_capacity, n);
    if (output.order != SkinOutputOrder::Original)
        return fail(log_, Result::InvalidArgument, "crowd compact skin: the output order is the level's own");
    SkinningOutput grouped = output;
    grouped.order = SkinOutputOrder::Grouped;  // stream order: the level's vertices, ascending ids, densely
    const Result skinned = skinLevelStream(slot, scratch, scratch_bytes, grouped);
    if (ok(skinned) && out_vertex_count) *out_vertex_count = n;
    return skinned;
}

Result CrowdContext::skin(CharacterId id, void* scratch, size_t scratch_bytes, const SkinningOutput& output,
                          uint32_t vertex_capacity) const noexcept {
    uint32_t slot = 0;
    Result res = slotOf(id, &slot);
    if (!ok(res)) return res;
    const Slot& s = slots_[slot];
    const CharacterType& type = typeOf(s);
    if (vertex_capacity < type.mesh().vertexCount())
        return fail(log_, Result::InvalidArgument, "crowd skin: output holds %u vertices, the vertex buffer has %u",
                    vertex_capacity, type.mesh().vertexCount());
    if (output.order != SkinOutputOrder::Original)
        return fail(log_, Result::InvalidArgument, "crowd skin: only vertex-id output order is supported");
    const Mat4* pal = &palettes_[static_cast<size_t>(slot) * joint_count_];
    const uint32_t skeleton_level = s.posed_level[static_cast<uint32_t>(LodLayer::Skeleton)];
    if (!mesh_states_.empty()) {
        // Incremental: the active vertices of the state, through the same kernels, from the
        // type's stream of every vertex (no scratch needed).
        SkinningJob job;
        job.stream = &type.vertexStream(s.posed_clip, skeleton_level);
        job.palette = pal;
        job.palette_size = type.jointCount();
        job.output = output;
        job.output.unit_normals = options_.unit_normals;
        s.skinned.set(true);
        return skinSelectedWith(kernels_, job, mesh_states_[slot].activeVertexBits(), log_);
    }
    return skinLevelStream(slot, scratch, scratch_bytes, output);
}

CrowdStats CrowdContext::stats() const noexcept {
    CrowdStats st;
    if (!created_) return st;
    for (const Slot& s : slots_) {
        if (!s.alive) continue;
        const CharacterType& type = typeOf(s);
        ++st.characters;
        st.full_joints += type.jointCount();
        st.triangles += s.triangles;
        st.full_triangles += type.mesh().source_triangle_count;
        st.full_vertices += type.mesh().source_vertex_count;
        const float px = projectedErrorPx(s);
        st.max_error_px = std::max(st.max_error_px, px);
        st.mean_error_px += px;  // a sum until the end
        if (!s.updated) continue;  // kept last frame's pose: no joint evaluated, nothing to skin
        ++st.updated;
        st.joints +=
            type.reducedSkeleton(s.posed_clip, s.posed_level[static_cast<uint32_t>(LodLayer::Skeleton)]).kept_count;
        st.vertices += s.vertices;
    }
    if (st.characters) st.mean_error_px /= static_cast<float>(st.characters);
    st.budget_feasible = budget_feasible_;
    st.budget_demoted = budget_demoted_;
    return st;
}

void CrowdContext::levelHistogram(LodLayer layer, uint32_t* out_counts) const noexcept {
    const uint32_t l = static_cast<uint32_t>(layer);
    for (uint32_t i = 0; i < settings_.level_count[l]; ++i) out_counts[i] = 0;
    for (const Slot& s : slots_)
        if (s.alive) ++out_counts[s.posed_level[l]];
}

}  // namespace mlod
