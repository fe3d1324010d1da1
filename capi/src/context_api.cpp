// The crowd context behind the C ABI: creation over shared character types (the desc's
// run-time fields -> CrowdContextOptions; only the pool is allocated), the deprecated
// one-asset creation (builds its own type first), destruction and info. Frames:
// frame_api.cpp; characters: character_api.cpp.
#include <algorithm>
#include <cmath>

#include "character_type_handle.hpp"
#include "context_handle.hpp"
#include "layer_common.hpp"

namespace mlod::capi {
namespace {

constexpr const char* kCreate = "mlod_context_create";
constexpr const char* kCreateForTypes = "mlod_context_create_for_types";

// Sizes reported in 32-bit fields: never wrapped (a size that does not fit reads as UINT32_MAX).
uint32_t saturate32(size_t n) noexcept { return n > UINT32_MAX ? UINT32_MAX : static_cast<uint32_t>(n); }
// The run-time fields of a context desc; zero keeps CrowdContextOptions' default.
Result readContextOptions(const mlod_context_desc& d, const char* function, const char* context, const Logger& log,
                          CrowdContextOptions& options) {
    if (d.mesh_mode > MLOD_CROWD_MESH_INCREMENTAL)
        return fail(log, Result::InvalidArgument, "%s: %s: mesh_mode %u is not an MLOD_CROWD_MESH_* value", function,
                    context, d.mesh_mode);
    if (d.metric > MLOD_LOD_DISTANCE)
        return fail(log, Result::InvalidArgument, "%s: %s: metric %u is not an MLOD_LOD_* value", function, context,
                    d.metric);
    if ((d.flags & ~(MLOD_SAMPLE_NLERP | MLOD_SKIN_UNIT_NORMALS | MLOD_HOLD_EXTRAPOLATED | MLOD_UNBAKED_POSES)) != 0u)
        return fail(log, Result::InvalidArgument,
                    "%s: %s: flags 0x%x has unknown bits (MLOD_SAMPLE_NLERP, MLOD_SKIN_UNIT_NORMALS, MLOD_HOLD_EXTRAPOLATED, "
                    "MLOD_UNBAKED_POSES only)",
                    function, context, d.flags);
    if (d.isa > MLOD_ISA_AVX512)
        return fail(log, Result::InvalidArgument, "%s: %s: isa %u is not an MLOD_ISA_* value", function, context,
                    d.isa);
    if ((d.full_detail_layers & ~kLodLayerMaskAll) != 0u)
        return fail(log, Result::InvalidArgument, "%s: %s: full_detail_layers 0x%x has unknown bits", function,
                    context, d.full_detail_layers);
    if (d.max_characters != 0u) options.max_characters = d.max_characters;
    options.mesh_mode = static_cast<CrowdMeshMode>(d.mesh_mode);
    // 0 is the default, screen error, for a desc that reaches pixel_tolerance; a shorter desc comes
    // from a 0.1.0 header, where 0 meant distance, and keeps meaning it.
    const bool current = d.struct_size >= MLOD_PREFIX_END(mlod_context_desc, pixel_tolerance);
    switch (d.metric) {
        case MLOD_LOD_SCREEN_SIZE: options.metric = LodMetric::ScreenSize; break;
        case MLOD_LOD_SCREEN_ERROR: options.metric = LodMetric::ScreenError; break;
        case MLOD_LOD_DISTANCE: options.metric = LodMetric::Distance; break;
        default: options.metric = current ? LodMetric::ScreenError : LodMetric::Distance; break;
    }
    if (d.pixel_tolerance != 0.0f) options.screen_error.pixel_tolerance = d.pixel_tolerance;
    // near == far == 0 stays so: the C++ options take the metric's default (defaultLodRange).
    for (uint32_t l = 0; l < kLodLayerCount; ++l) options.range[l] = LodRange{d.range_near[l], d.range_far[l]};
    if (d.hysteresis != 0.0f) options.hysteresis = d.hysteresis < 0.0f ? 0.0f : d.hysteresis;
    options.lod_layers = kLodLayerMaskAll & ~d.full_detail_layers;
    options.rotation = (d.flags & MLOD_SAMPLE_NLERP) ? RotationBlend::Nlerp : RotationBlend::Slerp;
    options.isa = static_cast<IsaPreference>(d.isa);
    options.unit_normals = (d.flags & MLOD_SKIN_UNIT_NORMALS) != 0u;
    options.pose_hold = (d.flags & MLOD_HOLD_EXTRAPOLATED) != 0u ? PoseHold::Extrapolated : PoseHold::Frozen;
    options.baked_palettes = (d.flags & MLOD_UNBAKED_POSES) == 0u;
    if (d.max_update_interval != 0u) options.max_update_interval = d.max_update_interval;
    return Result::Ok;
}

Result createContext(const mlod_asset& asset, const mlod_context_desc* in, mlod_context** out, const Logger& log) {
    mlod_context_desc desc;
    Result r = readDesc(log, kCreate, "desc", in, sizeof(uint32_t), desc);
    if (!ok(r)) return r;
    CharacterTypeOptions build;
    CrowdContextOptions options;
    r = readContextOptions(desc, kCreate, asset.context(), log, options);
    if (!ok(r)) return r;
    r = readCharacterTypeOptions(desc.level_count, desc.mesh, false, kCreate, asset.context(), log, build);
    if (!ok(r)) return r;
    r = CrowdContext::checkOptions(options, log);  // a bad desc is refused before the build
    if (!ok(r)) return r;
    Result failure = Result::Ok;
    HandleGuard<mlod_context> handle(
        newLayerHandle<mlod_context>(asset, desc.allocator, desc.logger, log, kCreate, "crowd context", failure));
    if (!handle.get()) return failure;
    mlod_context& c = *handle.get();
    r = c.own_type.build(asset.asset, build, asset.context(), c.log);
    if (!ok(r)) return r;
    r = c.context.create(c.own_type, options, c.log);
    if (!ok(r)) return r;
    *out = handle.release();
    return Result::Ok;
}

Result createForTypes(const mlod_character_type* const* types, uint32_t type_count, const mlod_context_desc* in,
                      mlod_context** out, const Logger& log) {
    mlod_context_desc desc;
    Result r = readDesc(log, kCreateForTypes, "desc", in, sizeof(uint32_t), desc);
    if (!ok(r)) return r;
    if (desc.mesh || desc.level_count[0] || desc.level_count[1] || desc.level_count[2])
        return fail(log, Result::InvalidArgument,
                    "%s: desc->level_count and desc->mesh must be 0 (the character types hold their build options)",
                    kCreateForTypes);
    if (!types || type_count == 0u || type_count > kMaxCrowdTypes)
        return fail(log, Result::InvalidArgument, "%s: %u character types%s (1..%u)", kCreateForTypes, type_count,
                    types ? "" : " at NULL", kMaxCrowdTypes);
    CrowdContextOptions options;
    r = readContextOptions(desc, kCreateForTypes, "crowd context", log, options);
    if (!ok(r)) return r;
    mlod_allocator allocator{};
    if (!resolveAllocator(desc.allocator, log, kCreateForTypes, allocator)) return Result::InvalidArgument;
    HandleGuard<mlod_context> handle(newHandle<mlod_context>(allocator, nullptr, allocator, desc.logger));
    if (!handle.get()) return fail(log, Result::OutOfMemory, "%s: out of memory for the crowd context", kCreateForTypes);
    mlod_context& c = *handle.get();
    if (!desc.logger.log) c.log = log;  // no logger of its own: the caller's (the first type's)
    Array<const CharacterType*> built(&c.resource);
    built.reserve(type_count);
    for (uint32_t t = 0; t < type_count; ++t) {
        const mlod_character_type* live = liveType(types[t]);
        if (!live) return fail(log, Result::InvalidHandle, "%s: types[%u] is NULL or not a character type",
                               kCreateForTypes, t);
        built.push_back(&live->type);
    }
    r = c.context.create(built.data(), type_count, options, c.log);
    if (!ok(r)) return r;
    *out = handle.release();
    return Result::Ok;
}

}  // namespace
}  // namespace mlod::capi

using namespace mlod;
using namespace mlod::capi;

extern "C" {

MLOD_API mlod_result MLOD_CALL mlod_context_create(const mlod_asset* asset, const mlod_context_desc* desc,
                                                   uint32_t header_version, mlod_context** out_context) {
    return createFromAsset(asset, desc, header_version, out_context, kCreate, sizeof(uint32_t),
                           [&](const mlod_asset& a, const Logger& log) { return createContext(a, desc, out_context, log); });
}

MLOD_API mlod_result MLOD_CALL mlod_context_create_for_types(const mlod_character_type* const* types,
                                                             uint32_t type_count, const mlod_context_desc* desc,
                                                             uint32_t header_version, mlod_context** out_context) {
    if (!desc || !out_context) return MLOD_ERROR_INVALID_ARGUMENT;  // no desc, so no logger to tell
    if (!sameMajorVersion(header_version)) return MLOD_ERROR_VERSION_MISMATCH;
    mlod_logger host_logger{};
    readPrefixField(desc, desc->struct_size, offsetof(mlod_context_desc, logger), host_logger);
    // No logger in the desc: the first type's, as a context made from an asset uses the asset's.
    const mlod_character_type* first = types && type_count > 0 ? liveType(types[0]) : nullptr;
    const Logger log = coreLogger(host_logger.log ? &host_logger : (first ? &first->host_logger : &host_logger));
    return guarded(log, kCreateForTypes, [&]() -> Result {
        if (desc->struct_size < sizeof(uint32_t))
            return fail(log, Result::InvalidArgument, "%s: desc->struct_size is %u (use MLOD_INIT)", kCreateForTypes,
                        desc->struct_size);
        const Result v = checkHeaderVersion(header_version, log, kCreateForTypes);
        if (!ok(v)) return v;
        return createForTypes(types, type_count, desc, out_context, log);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_context_destroy(mlod_context* context) {
    return destroyHandle(context, [](const mlod_context* h) { return liveContext(h) != nullptr; });
}

MLOD_API mlod_result MLOD_CALL mlod_context_get_info(const mlod_context* context, mlod_context_info* out_info) {
    constexpr const char* fn = "mlod_context_get_info";
    return contextCall(context, fn, [&](const mlod_context& c) -> Result {
        const CrowdContext& ctx = c.context;
        uint32_t max_indices = 0;  // no level of any type has more than its source triangles
        for (uint32_t t = 0; t < ctx.typeCount(); ++t)
            max_indices = std::max(max_indices, 3 * ctx.type(t).mesh().source_triangle_count);
        mlod_context_info info{};
        info.max_characters = ctx.slotCount();
        info.live_characters = ctx.liveCount();
        info.joint_count = ctx.jointCount();
        info.vertex_buffer_size = ctx.vertexBufferSize();
        info.max_index_count = max_indices;
        info.scratch_size = saturate32(ctx.scratchBytes());
        for (uint32_t l = 0; l < kLodLayerCount; ++l) info.level_count[l] = ctx.levelCount(static_cast<LodLayer>(l));
        info.state_bytes_per_character = saturate32(ctx.stateBytesPerCharacter());
        info.palette_bytes_per_character = saturate32(ctx.paletteBytesPerCharacter());
        info.isa = static_cast<uint32_t>(ctx.isa()) + 1u;  // MLOD_ISA_SCALAR = Isa::Scalar + 1
        info.type_count = ctx.typeCount();
        return writeOutput(c.log, fn, "out_info", out_info, MLOD_PREFIX_END(mlod_context_info, scratch_size), info);
    });
}

}  // extern "C"
