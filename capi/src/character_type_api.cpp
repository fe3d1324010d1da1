// Character types behind the C ABI: built once from an asset (every layer), immutable and
// shared by any number of contexts; destruction, info and the type's vertex buffer.
#include <algorithm>

#include "character_type_handle.hpp"
#include "influence_copy.hpp"
#include "layer_common.hpp"
#include "mesh_options.hpp"

namespace mlod::capi {

Result readCharacterTypeOptions(const uint32_t level_count[MLOD_LAYER_COUNT], const mlod_mesh_lod_desc* mesh,
                                bool compact_streams, const char* function, const char* context, const Logger& log,
                                CharacterTypeOptions& out) {
    out.compact_streams = compact_streams;
    if (level_count[MLOD_LAYER_SKELETON] != 0u) out.skeleton_levels = level_count[MLOD_LAYER_SKELETON];
    if (level_count[MLOD_LAYER_MESH] != 0u) out.mesh_levels = level_count[MLOD_LAYER_MESH];
    if (level_count[MLOD_LAYER_MOTION] != 0u) out.motion_levels = level_count[MLOD_LAYER_MOTION];
    return readMeshLodOptions(mesh, function, context, log, out.mesh);
}

Result copyVertexBuffer(const CharacterType& type, const char* function, const char* context, const Logger& log,
                        float* out_positions, float* out_normals, float* out_uv0, uint16_t* out_joints,
                        float* out_weights, uint32_t vertex_capacity) {
    const SkinnedMesh& m = type.mesh().vertices;
    const uint32_t n = m.vertexCount();
    if (vertex_capacity < n)
        return fail(log, Result::InvalidArgument, "%s: %s: vertex_capacity is %u but the vertex buffer has %u",
                    function, context, vertex_capacity, n);
    for (uint32_t v = 0; v < n; ++v) {
        if (out_positions)
            for (int k = 0; k < 3; ++k) out_positions[3 * v + k] = m.positions[v][k];
        if (out_normals)
            for (int k = 0; k < 3; ++k) out_normals[3 * v + k] = m.hasNormals() ? m.normals[v][k] : 0.0f;
        if (out_uv0)
            for (int k = 0; k < 2; ++k) out_uv0[2 * v + k] = m.hasUv0() ? m.uv0[v][k] : 0.0f;
    }
    if (out_joints) copyInfluenceJoints(m, 4, out_joints);
    if (out_weights) copyInfluenceWeights(m, 4, out_weights);
    return Result::Ok;
}

namespace {

constexpr const char* kCreate = "mlod_character_type_create";

Result createType(const mlod_asset& asset, const mlod_character_type_desc* in, mlod_character_type** out,
                  const Logger& log) {
    mlod_character_type_desc desc;
    Result r = readDesc(log, kCreate, "desc", in, sizeof(uint32_t), desc);
    if (!ok(r)) return r;
    if ((desc.flags & ~(MLOD_TYPE_COMPACT_SKINNING | MLOD_TYPE_NO_BAKED_PALETTES)) != 0u)
        return fail(log, Result::InvalidArgument,
                    "%s: %s: flags 0x%x has unknown bits (MLOD_TYPE_COMPACT_SKINNING, MLOD_TYPE_NO_BAKED_PALETTES only)",
                    kCreate, asset.context(), desc.flags);
    CharacterTypeOptions options;
    r = readCharacterTypeOptions(desc.level_count, desc.mesh, (desc.flags & MLOD_TYPE_COMPACT_SKINNING) != 0u, kCreate,
                                 asset.context(), log, options);
    if (!ok(r)) return r;
    if ((desc.flags & MLOD_TYPE_NO_BAKED_PALETTES) != 0u) options.baked_bytes_limit = 0;
    Result failure = Result::Ok;
    HandleGuard<mlod_character_type> handle(newLayerHandle<mlod_character_type>(
        asset, desc.allocator, desc.logger, log, kCreate, "character type", failure));
    if (!handle.get()) return failure;
    mlod_character_type& t = *handle.get();
    r = t.type.build(asset.asset, options, asset.context(), t.log);
    if (!ok(r)) return r;
    *out = handle.release();
    return Result::Ok;
}

}  // namespace
}  // namespace mlod::capi

using namespace mlod;
using namespace mlod::capi;

extern "C" {

MLOD_API mlod_result MLOD_CALL mlod_character_type_create(const mlod_asset* asset,
                                                          const mlod_character_type_desc* desc,
                                                          uint32_t header_version, mlod_character_type** out_type) {
    return createFromAsset(asset, desc, header_version, out_type, kCreate, sizeof(uint32_t),
                           [&](const mlod_asset& a, const Logger& log) { return createType(a, desc, out_type, log); });
}

MLOD_API mlod_result MLOD_CALL mlod_character_type_destroy(mlod_character_type* type) {
    return destroyHandle(type, [](const mlod_character_type* t) { return liveType(t) != nullptr; });
}

MLOD_API mlod_result MLOD_CALL mlod_character_type_get_info(const mlod_character_type* type,
                                                            mlod_character_type_info* out_info) {
    constexpr const char* fn = "mlod_character_type_get_info";
    return typeCall(type, fn, [&](const mlod_character_type& t) -> Result {
        const CharacterType& ct = t.type;
        mlod_character_type_info info{};
        info.joint_count = ct.jointCount();
        info.clip_count = ct.clipCount();
        info.vertex_buffer_size = ct.mesh().vertexCount();
        info.max_index_count = 3 * ct.mesh().source_triangle_count;  // no level has more
        for (uint32_t l = 0; l < MLOD_LAYER_COUNT; ++l) info.level_count[l] = ct.levelCount(l);
        info.flags = MLOD_ASSET_HAS_MESH | (ct.mesh().vertices.hasNormals() ? MLOD_ASSET_HAS_NORMALS : 0u) |
                     (ct.mesh().vertices.hasUv0() ? MLOD_ASSET_HAS_UV0 : 0u);
        info.baked_palette_bytes = static_cast<uint32_t>(std::min<uint64_t>(ct.bakedBytes(), UINT32_MAX));
        return writeOutput(t.log, fn, "out_info", out_info, MLOD_PREFIX_END(mlod_character_type_info, level_count), info);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_character_type_get_vertex_buffer(const mlod_character_type* type,
                                                                     float* out_positions, float* out_normals,
                                                                     float* out_uv0, uint16_t* out_joints,
                                                                     float* out_weights, uint32_t vertex_capacity) {
    constexpr const char* fn = "mlod_character_type_get_vertex_buffer";
    return typeCall(type, fn, [&](const mlod_character_type& t) -> Result {
        return copyVertexBuffer(t.type, fn, t.context(), t.log, out_positions, out_normals, out_uv0, out_joints,
                                out_weights, vertex_capacity);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_character_type_get_level_error(const mlod_character_type* type, uint32_t layer,
                                                                   uint32_t clip, uint32_t level,
                                                                   mlod_level_error* out_error) {
    constexpr const char* fn = "mlod_character_type_get_level_error";
    return typeCall(type, fn, [&](const mlod_character_type& t) -> Result {
        constexpr size_t kMinimal = MLOD_PREFIX_END(mlod_level_error, rms_error_m);
        if (!out_error) return fail(t.log, Result::InvalidArgument, "%s: out_error is NULL", fn);
        const Result size = checkStructSize<mlod_level_error>(t.log, fn, "out_error", out_error->struct_size, kMinimal);
        if (!ok(size)) return size;
        const CharacterType& ct = t.type;
        if (layer >= MLOD_LAYER_COUNT)
            return fail(t.log, Result::InvalidArgument, "%s: layer %u is not an MLOD_LAYER_* value", fn, layer);
        if (clip >= ct.clipCount() || level >= ct.levelCount(layer))
            return fail(t.log, Result::InvalidArgument, "%s: %s: clip %u / level %u out of range (%u clips, %u levels)",
                        fn, t.context(), clip, level, ct.clipCount(), ct.levelCount(layer));
        mlod_level_error error{};
        error.max_error_m = ct.levelMaxErrors(layer, clip)[level];
        error.rms_error_m = ct.levelError(layer, clip, level).rms_m;
        if (layer == MLOD_LAYER_MOTION && ct.baked(clip)) {
            error.baked_max_error_m = ct.bakedClip(clip).error.max_m;
            error.baked_rms_error_m = ct.bakedClip(clip).error.rms_m;
            error.baked_bytes = static_cast<uint32_t>(std::min<uint64_t>(ct.bakedBytes(clip), UINT32_MAX));
        }
        return writeOutput(t.log, fn, "out_error", out_error, kMinimal, error);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_character_type_get_level_vertices(const mlod_character_type* type,
                                                                     uint32_t mesh_level, uint32_t* out_vertex_ids,
                                                                     uint32_t capacity, uint32_t* out_count) {
    constexpr const char* fn = "mlod_character_type_get_level_vertices";
    return typeCall(type, fn, [&](const mlod_character_type& t) -> Result {
        const CharacterType& ct = t.type;
        const uint32_t levels = ct.levelCount(MLOD_LAYER_MESH);
        if (mesh_level >= levels)
            return fail(t.log, Result::InvalidArgument, "%s: %s: mesh level %u out of range (%u levels)", fn, t.context(),
                        mesh_level, levels);
        const uint32_t n = ct.levelVertexCount(mesh_level);
        if (!out_vertex_ids || capacity < n)
            return fail(t.log, Result::InvalidArgument, "%s: %s: output is NULL or capacity %u is below %u vertices", fn,
                        t.context(), out_vertex_ids ? capacity : 0u, n);
        const uint32_t* ids = ct.levelVertexIds(mesh_level);
        for (uint32_t i = 0; i < n; ++i) out_vertex_ids[i] = ids[i];
        if (out_count) *out_count = n;
        return Result::Ok;
    });
}

}  // extern "C"
