// Characters of a crowd context behind the C ABI: the pool (create, destroy, set) and the
// per-character outputs (LoD, palette, index buffer, CPU skinning).
#include <cmath>
#include <cstring>

#include "context_handle.hpp"

namespace mlod::capi {
namespace {

constexpr uint32_t kKnownCharacterFlags = MLOD_CHARACTER_CLAMP | MLOD_CHARACTER_PAUSED | MLOD_CHARACTER_VIEW_DEPENDENT;

// C desc -> CharacterDesc (zero -> default for speed and radius); field ranges are checked
// by the context, which logs.
Result readCharacterDesc(const mlod_context& c, const mlod_character_desc* in, const char* function,
                         CharacterDesc& out) {
    mlod_character_desc d;
    const Result read = readDesc(c.log, function, "desc", in, sizeof(uint32_t), d);
    if (!ok(read)) return read;
    if ((d.flags & ~kKnownCharacterFlags) != 0u)
        return fail(c.log, Result::InvalidArgument, "%s: flags 0x%x has unknown bits (MLOD_CHARACTER_* only)",
                    function, d.flags);
    out.type = d.type;
    out.clip = d.clip;
    out.time = d.time;
    out.speed = (d.flags & MLOD_CHARACTER_PAUSED) ? 0.0f : (d.speed == 0.0f ? 1.0f : d.speed);
    out.loop = (d.flags & MLOD_CHARACTER_CLAMP) == 0u;
    out.position = Vec3(d.position[0], d.position[1], d.position[2]);
    out.yaw = d.yaw;
    out.radius = d.radius;  // 0: the type's bounding radius (CrowdContext), not 1 unit: a centimetre rig's is ~100
    out.bias = d.lod_bias;
    out.view_dependent = (d.flags & MLOD_CHARACTER_VIEW_DEPENDENT) != 0u;
    return Result::Ok;
}

// The C skinning outputs -> SkinningOutput, checked (positions required; strides at least
// 12 bytes, multiples of 4): one reading for mlod_character_skin and _skin_compact.
Result readSkinOutput(const Logger& log, const char* fn, float* out_positions, uint32_t position_stride,
                      float* out_normals, uint32_t normal_stride, SkinningOutput& out) {
    out.positions = out_positions;
    out.position_stride = position_stride;
    out.normals = out_normals;
    out.normal_stride = out_normals ? normal_stride : 3 * sizeof(float);
    if (!out_positions) return fail(log, Result::InvalidArgument, "%s: out_positions is NULL", fn);
    if (position_stride < 12 || position_stride % 4 != 0 || (out_normals && (normal_stride < 12 || normal_stride % 4)))
        return fail(log, Result::InvalidArgument, "%s: strides %u/%u (at least 12, multiples of 4)", fn,
                    position_stride, normal_stride);
    return Result::Ok;
}

// A character's index buffer by pointer (its shared level's or its compact one, `get`):
// the outputs checked, the count narrowed (a level's indices fit 32 bits: mesh limits). One
// body for mlod_character_get_shared_indices and _get_compact_indices.
template <typename Get>
mlod_result indicesByPointer(const mlod_context* context, mlod_character_id id, const uint32_t** out_indices,
                             uint32_t* out_index_count, const char* fn, Get get) {
    return contextCall(context, fn, [&](const mlod_context& c) -> Result {
        if (!out_indices || !out_index_count)
            return fail(c.log, Result::InvalidArgument, "%s: out_indices or out_index_count is NULL", fn);
        size_t count = 0;
        const Result r = get(c.context, id, out_indices, &count);
        if (ok(r)) *out_index_count = static_cast<uint32_t>(count);
        return r;
    });
}

}  // namespace
}  // namespace mlod::capi

using namespace mlod;
using namespace mlod::capi;

extern "C" {

MLOD_API mlod_result MLOD_CALL mlod_character_create(mlod_context* context, const mlod_character_desc* desc,
                                                     mlod_character_id* out_id) {
    constexpr const char* fn = "mlod_character_create";
    return contextCall(context, fn, [&](mlod_context& c) -> Result {
        if (!out_id) return fail(c.log, Result::InvalidArgument, "%s: out_id is NULL", fn);
        CharacterDesc d;
        const Result r = readCharacterDesc(c, desc, fn, d);
        if (!ok(r)) return r;
        return c.context.spawn(d, out_id);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_character_destroy(mlod_context* context, mlod_character_id id) {
    return contextCall(context, "mlod_character_destroy", [&](mlod_context& c) { return c.context.despawn(id); });
}

MLOD_API mlod_result MLOD_CALL mlod_character_get(const mlod_context* context, mlod_character_id id,
                                                  mlod_character_desc* out_desc) {
    constexpr const char* fn = "mlod_character_get";
    return contextCall(context, fn, [&](const mlod_context& c) -> Result {
        CharacterDesc d;
        const Result r = c.context.character(id, &d);
        if (!ok(r)) return r;
        mlod_character_desc out{};
        out.flags = (d.loop ? 0u : MLOD_CHARACTER_CLAMP) | (d.view_dependent ? MLOD_CHARACTER_VIEW_DEPENDENT : 0u);
        if (d.speed == 0.0f) out.flags |= MLOD_CHARACTER_PAUSED;
        out.clip = d.clip;
        out.time = d.time;
        out.speed = d.speed == 0.0f ? 1.0f : d.speed;
        out.position[0] = d.position.x;
        out.position[1] = d.position.y;
        out.position[2] = d.position.z;
        out.yaw = d.yaw;
        out.radius = d.radius;
        out.lod_bias = d.bias;
        out.type = d.type;
        return writeOutput(c.log, fn, "out_desc", out_desc, sizeof(uint32_t), out);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_character_set(mlod_context* context, mlod_character_id id,
                                                  const mlod_character_desc* desc) {
    constexpr const char* fn = "mlod_character_set";
    return contextCall(context, fn, [&](mlod_context& c) -> Result {
        CharacterDesc d;
        const Result r = readCharacterDesc(c, desc, fn, d);
        if (!ok(r)) return r;
        return c.context.setCharacter(id, d);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_character_get_lod(const mlod_context* context, mlod_character_id id,
                                                      mlod_character_lod* out_lod) {
    constexpr const char* fn = "mlod_character_get_lod";
    return contextCall(context, fn, [&](const mlod_context& c) -> Result {
        CharacterLod lod;
        Result r = c.context.characterLod(id, &lod);
        if (!ok(r)) return r;
        mlod_character_lod out{};
        for (uint32_t l = 0; l < kLodLayerCount; ++l) {
            out.level[l] = lod.level[l];
            out.alpha[l] = lod.alpha[l];
        }
        out.kept_joints = lod.kept_joints;
        out.triangles = lod.triangles;
        out.vertices = lod.vertices;
        out.motion_keys = lod.motion_keys;
        out.mesh_records = lod.mesh_records;
        out.update_interval = lod.update_interval;
        out.updated = lod.updated ? 1u : 0u;
        out.error_px = lod.error_px;
        out.baked = lod.baked ? 1u : 0u;
        return writeOutput(c.log, fn, "out_lod", out_lod, MLOD_PREFIX_END(mlod_character_lod, level), out);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_character_get_palette(const mlod_context* context, mlod_character_id id,
                                                          float* out_matrices, uint32_t joint_capacity) {
    constexpr const char* fn = "mlod_character_get_palette";
    return contextCall(context, fn, [&](const mlod_context& c) -> Result {
        const Mat4* palette = nullptr;
        Result r = c.context.palette(id, &palette);
        if (!ok(r)) return r;
        uint32_t type = 0;
        r = c.context.characterType(id, &type);
        if (!ok(r)) return r;
        const uint32_t joints = c.context.type(type).jointCount();
        if (!out_matrices || joint_capacity < joints)
            return fail(c.log, Result::InvalidArgument, "%s: %s: output is NULL or joint_capacity %u is below %u joints",
                        fn, c.name(), joint_capacity, joints);
        std::memcpy(out_matrices, palette, sizeof(Mat4) * joints);  // glm: column-major floats
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_character_write_indices(const mlod_context* context, mlod_character_id id,
                                                            uint32_t index_size, void* out_indices,
                                                            uint32_t index_capacity, uint32_t* out_index_count) {
    constexpr const char* fn = "mlod_character_write_indices";
    return contextCall(context, fn, [&](const mlod_context& c) -> Result {
        if (index_size != 2 && index_size != 4)
            return fail(c.log, Result::InvalidArgument, "%s: index_size is %u (2 or 4)", fn, index_size);
        if (!out_indices) return fail(c.log, Result::InvalidArgument, "%s: out_indices is NULL", fn);
        size_t written = 0;
        const Result r = index_size == 4
                             ? c.context.writeIndices(id, static_cast<uint32_t*>(out_indices), index_capacity, &written)
                             : c.context.writeIndices(id, static_cast<uint16_t*>(out_indices), index_capacity, &written);
        if (ok(r) && out_index_count) *out_index_count = static_cast<uint32_t>(written);
        return r;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_character_get_shared_indices(const mlod_context* context, mlod_character_id id,
                                                                 const uint32_t** out_indices,
                                                                 uint32_t* out_index_count) {
    return indicesByPointer(context, id, out_indices, out_index_count, "mlod_character_get_shared_indices",
                            [](const CrowdContext& ctx, CharacterId c, const uint32_t** out, size_t* n) {
                                return ctx.sharedIndices(c, out, n);
                            });
}

MLOD_API mlod_result MLOD_CALL mlod_character_skin(const mlod_context* context, mlod_character_id id,
                                                   void* scratch, uint32_t scratch_size, float* out_positions,
                                                   uint32_t position_stride, float* out_normals,
                                                   uint32_t normal_stride, uint32_t vertex_capacity) {
    constexpr const char* fn = "mlod_character_skin";
    return contextCall(context, fn, [&](const mlod_context& c) -> Result {
        SkinningOutput out;
        const Result r = readSkinOutput(c.log, fn, out_positions, position_stride, out_normals, normal_stride, out);
        if (!ok(r)) return r;
        return c.context.skin(id, scratch, scratch_size, out, vertex_capacity);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_character_skin_compact(const mlod_context* context, mlod_character_id id,
                                                           void* scratch, uint32_t scratch_size, float* out_positions,
                                                           uint32_t position_stride, float* out_normals,
                                                           uint32_t normal_stride, uint32_t vertex_capacity,
                                                           uint32_t* out_vertex_count) {
    constexpr const char* fn = "mlod_character_skin_compact";
    return contextCall(context, fn, [&](const mlod_context& c) -> Result {
        SkinningOutput out;
        const Result r = readSkinOutput(c.log, fn, out_positions, position_stride, out_normals, normal_stride, out);
        if (!ok(r)) return r;
        return c.context.skinCompact(id, scratch, scratch_size, out, vertex_capacity, out_vertex_count);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_character_get_compact_indices(const mlod_context* context, mlod_character_id id,
                                                                  const uint32_t** out_indices,
                                                                  uint32_t* out_index_count) {
    return indicesByPointer(context, id, out_indices, out_index_count, "mlod_character_get_compact_indices",
                            [](const CrowdContext& ctx, CharacterId c, const uint32_t** out, size_t* n) {
                                return ctx.compactIndices(c, out, n);
                            });
}

}  // extern "C"
