// The crowd context behind the C ABI: creation (desc -> CharacterTypeOptions and
// CrowdContextOptions), destruction and info. Frames: frame_api.cpp; characters: character_api.cpp.
#include <cmath>

#include "context_handle.hpp"
#include "layer_common.hpp"
#include "mesh_options.hpp"

namespace mlod::capi {
namespace {

constexpr const char* kCreate = "mlod_context_create";

// Sizes reported in 32-bit fields: never wrapped (a size that does not fit reads as UINT32_MAX).
uint32_t saturate32(size_t n) noexcept { return n > UINT32_MAX ? UINT32_MAX : static_cast<uint32_t>(n); }
constexpr uint32_t kDefaultMaxCharacters = 1024;
constexpr uint32_t kDefaultLevels = 4;
constexpr float kDefaultHysteresis = 0.02f;
// Per layer (skeleton, mesh, motion) when the desc leaves near == far == 0.
constexpr LodRange kDistanceDefaults[kLodLayerCount] = {{5.0f, 60.0f}, {5.0f, 80.0f}, {10.0f, 100.0f}};
constexpr LodRange kScreenDefaults[kLodLayerCount] = {{400.0f, 50.0f}, {400.0f, 40.0f}, {300.0f, 30.0f}};

Result readDesc(const mlod_asset& asset, const mlod_context_desc& d, const Logger& log, CharacterTypeOptions& build,
                CrowdContextOptions& options) {
    if (d.mesh_mode > MLOD_CROWD_MESH_INCREMENTAL)
        return fail(log, Result::InvalidArgument, "%s: %s: mesh_mode %u is not an MLOD_CROWD_MESH_* value", kCreate,
                    asset.context(), d.mesh_mode);
    if (d.metric > MLOD_LOD_SCREEN_SIZE)
        return fail(log, Result::InvalidArgument, "%s: %s: metric %u is not an MLOD_LOD_* value", kCreate,
                    asset.context(), d.metric);
    if ((d.flags & ~MLOD_SAMPLE_NLERP) != 0u)
        return fail(log, Result::InvalidArgument, "%s: %s: flags 0x%x has unknown bits (MLOD_SAMPLE_NLERP only)",
                    kCreate, asset.context(), d.flags);
    if (d.isa > MLOD_ISA_AVX512)
        return fail(log, Result::InvalidArgument, "%s: %s: isa %u is not an MLOD_ISA_* value", kCreate,
                    asset.context(), d.isa);
    if ((d.full_detail_layers & ~kLodLayerMaskAll) != 0u)
        return fail(log, Result::InvalidArgument, "%s: %s: full_detail_layers 0x%x has unknown bits", kCreate,
                    asset.context(), d.full_detail_layers);
    if (asset.asset.clips.empty())
        return fail(log, Result::NotFound, "%s: %s: the asset has no clip to play", kCreate, asset.context());
    if (!asset.asset.hasMesh())
        return fail(log, Result::NotFound, "%s: %s: the asset has no mesh", kCreate, asset.context());
    options.max_characters = d.max_characters ? d.max_characters : kDefaultMaxCharacters;
    options.mesh_mode = static_cast<CrowdMeshMode>(d.mesh_mode);
    options.metric = static_cast<LodMetric>(d.metric);
    const LodRange* defaults = d.metric == MLOD_LOD_SCREEN_SIZE ? kScreenDefaults : kDistanceDefaults;
    for (uint32_t l = 0; l < kLodLayerCount; ++l) {
        const bool unset = d.range_near[l] == 0.0f && d.range_far[l] == 0.0f;
        options.range[l] = unset ? defaults[l] : LodRange{d.range_near[l], d.range_far[l]};
    }
    options.hysteresis = d.hysteresis == 0.0f ? kDefaultHysteresis : (d.hysteresis < 0.0f ? 0.0f : d.hysteresis);
    options.lod_layers = kLodLayerMaskAll & ~d.full_detail_layers;
    options.rotation = (d.flags & MLOD_SAMPLE_NLERP) ? RotationBlend::Nlerp : RotationBlend::Slerp;
    options.isa = static_cast<IsaPreference>(d.isa);
    if (d.max_update_interval != 0u) options.max_update_interval = d.max_update_interval;
    build.skeleton_levels = d.level_count[MLOD_LAYER_SKELETON] ? d.level_count[MLOD_LAYER_SKELETON] : kDefaultLevels;
    build.mesh_levels = d.level_count[MLOD_LAYER_MESH] ? d.level_count[MLOD_LAYER_MESH] : kDefaultLevels;
    build.motion_levels = d.level_count[MLOD_LAYER_MOTION] ? d.level_count[MLOD_LAYER_MOTION] : kDefaultLevels;
    return readMeshLodOptions(d.mesh, kCreate, asset.context(), log, build.mesh);
}

Result createContext(const mlod_asset& asset, const mlod_context_desc* in, mlod_context** out, const Logger& log) {
    mlod_context_desc desc{};
    MLOD_READ_FIELD(in, in->struct_size, desc, max_characters);
    MLOD_READ_FIELD(in, in->struct_size, desc, mesh_mode);
    MLOD_READ_FIELD(in, in->struct_size, desc, metric);
    MLOD_READ_FIELD(in, in->struct_size, desc, range_near);
    MLOD_READ_FIELD(in, in->struct_size, desc, range_far);
    MLOD_READ_FIELD(in, in->struct_size, desc, level_count);
    MLOD_READ_FIELD(in, in->struct_size, desc, hysteresis);
    MLOD_READ_FIELD(in, in->struct_size, desc, full_detail_layers);
    MLOD_READ_FIELD(in, in->struct_size, desc, flags);
    MLOD_READ_FIELD(in, in->struct_size, desc, isa);
    MLOD_READ_FIELD(in, in->struct_size, desc, max_update_interval);
    MLOD_READ_FIELD(in, in->struct_size, desc, mesh);
    MLOD_READ_FIELD(in, in->struct_size, desc, allocator);
    MLOD_READ_FIELD(in, in->struct_size, desc, logger);
    CharacterTypeOptions build;
    CrowdContextOptions options;
    Result r = readDesc(asset, desc, log, build, options);
    if (!ok(r)) return r;
    Result failure = Result::Ok;
    HandleGuard<mlod_context> handle(
        newLayerHandle<mlod_context>(asset, desc.allocator, desc.logger, log, kCreate, "crowd context", failure));
    if (!handle.get()) return failure;
    mlod_context& c = *handle.get();
    r = c.crowd.build(asset.asset, build, asset.context(), c.log);
    if (!ok(r)) return r;
    r = c.context.create(c.crowd, options, c.log);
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

MLOD_API mlod_result MLOD_CALL mlod_context_destroy(mlod_context* context) {
    return destroyHandle(context, [](const mlod_context* h) { return liveContext(h) != nullptr; });
}

MLOD_API mlod_result MLOD_CALL mlod_context_get_info(const mlod_context* context, mlod_context_info* out_info) {
    constexpr const char* fn = "mlod_context_get_info";
    return contextCall(context, fn, [&](const mlod_context& c) -> Result {
        const Result checked = checkOutputStruct(c.log, fn, "out_info", out_info,
                                                  MLOD_PREFIX_END(mlod_context_info, scratch_size));
        if (!ok(checked)) return checked;
        const CrowdContext& ctx = c.context;
        MLOD_WRITE_FIELD(out_info, max_characters, ctx.slotCount());
        MLOD_WRITE_FIELD(out_info, live_characters, ctx.liveCount());
        MLOD_WRITE_FIELD(out_info, joint_count, ctx.jointCount());
        MLOD_WRITE_FIELD(out_info, vertex_buffer_size, ctx.vertexBufferSize());
        MLOD_WRITE_FIELD(out_info, max_index_count, 3 * c.crowd.mesh().source_triangle_count);  // no level has more
        MLOD_WRITE_FIELD(out_info, scratch_size, saturate32(ctx.scratchBytes()));
        if (out_info->struct_size >= MLOD_PREFIX_END(mlod_context_info, level_count))
            for (uint32_t l = 0; l < kLodLayerCount; ++l)
                out_info->level_count[l] = ctx.levelCount(static_cast<LodLayer>(l));
        MLOD_WRITE_FIELD(out_info, state_bytes_per_character, saturate32(ctx.stateBytesPerCharacter()));
        MLOD_WRITE_FIELD(out_info, palette_bytes_per_character, saturate32(ctx.paletteBytesPerCharacter()));
        MLOD_WRITE_FIELD(out_info, isa, static_cast<uint32_t>(ctx.isa()) + 1u);  // MLOD_ISA_SCALAR = Isa::Scalar + 1
        return Result::Ok;
    });
}

}  // extern "C"
