// mlod_asset_load / mlod_asset_destroy, and the handle's own allocation.
#include <new>

#include "asset_handle.hpp"
#include "boundary.hpp"
#include "mlod/io/import.hpp"

namespace mlod::capi {

mlod_asset* newAsset(const mlod_allocator& allocator, const mlod_logger& logger) noexcept {
    void* memory = allocateBytes(allocator, sizeof(mlod_asset), alignof(mlod_asset));
    return memory ? new (memory) mlod_asset(allocator, logger) : nullptr;
}

// The host's limits over the defaults (0 keeps a default); InvalidArgument for a bad struct.
Result readLimits(const mlod_limits& in, const char* function, const char* path, const Logger& log, InputLimits& out) {
    mlod_limits l;
    const Result read = readDesc(log, function, "desc->limits", &in, sizeof(uint32_t), l);
    if (!ok(read)) return read;
    if (!(l.max_clip_seconds >= 0.0f) || !(l.max_sample_rate >= 0.0f))
        return fail(log, Result::InvalidArgument, "%s: %s: desc->limits: a negative or NaN time limit", function, path);
    if (l.max_joints) out.max_joints = l.max_joints;
    if (l.max_chain_depth) out.max_chain_depth = l.max_chain_depth;
    if (l.max_vertices) out.max_vertices = l.max_vertices;
    if (l.max_triangles) out.max_triangles = l.max_triangles;
    if (l.max_clip_keys) out.max_clip_keys = l.max_clip_keys;
    if (l.max_clip_seconds > 0.0f) out.max_clip_seconds = l.max_clip_seconds;
    if (l.max_sample_rate > 0.0f) out.max_sample_rate = l.max_sample_rate;
    if (l.max_file_bytes) out.max_file_bytes = l.max_file_bytes;
    return Result::Ok;
}

void deleteAsset(mlod_asset* a) noexcept {
    if (!a) return;
    const mlod_allocator allocator = a->resource.allocator();
    a->magic = 0;
    a->~mlod_asset();
    freeBytes(allocator, a, sizeof(mlod_asset));
}

namespace {

constexpr const char* kLoad = "mlod_asset_load";

Result loadInto(const mlod_asset_load_desc* in, mlod_asset** out_asset, const Logger& caller_log) {
    mlod_asset_load_desc desc;
    const Result read = readDesc(caller_log, kLoad, "desc", in, MLOD_PREFIX_END(mlod_asset_load_desc, path), desc);
    if (!ok(read)) return read;
    if (!desc.path) return fail(caller_log, Result::InvalidArgument, "%s: desc->path is NULL", kLoad);
    if (!isFinite(desc.resample_rate) || desc.resample_rate < 0.0f)
        return fail(caller_log, Result::InvalidArgument, "%s: %s: resample_rate %g is not a rate (>= 0; 0 -> automatic)",
                    kLoad, desc.path, desc.resample_rate);
    mlod_allocator allocator{};
    if (!resolveAllocator(desc.allocator, caller_log, kLoad, allocator)) return Result::InvalidArgument;

    AssetGuard handle(newAsset(allocator, desc.logger));
    if (!handle.get()) return fail(caller_log, Result::OutOfMemory, "%s: %s: out of memory for the asset", kLoad, desc.path);
    ImportOptions options;
    options.resample_rate = desc.resample_rate;
    if (desc.bvh_unit_metres != 0.0f) options.bvh_unit_metres = desc.bvh_unit_metres;
    Result r = checkImportOptions(options, desc.path, caller_log);
    if (ok(r) && desc.limits) r = readLimits(*desc.limits, kLoad, desc.path, caller_log, options.limits);
    if (!ok(r)) return r;
    r = loadAsset(desc.path, options, handle.get()->log, handle.get()->asset);
    if (!ok(r)) return r;
    *out_asset = handle.release();
    return Result::Ok;
}

}  // namespace
}  // namespace mlod::capi

extern "C" {

MLOD_API mlod_result MLOD_CALL mlod_asset_load(const mlod_asset_load_desc* desc, uint32_t header_version,
                                               mlod_asset** out_asset) {
    using namespace mlod;
    using namespace mlod::capi;
    if (!desc || !out_asset) return MLOD_ERROR_INVALID_ARGUMENT;  // no desc, so no logger to tell
    // Another major may lay the desc out differently: not even its logger can be trusted.
    if (!sameMajorVersion(header_version)) return MLOD_ERROR_VERSION_MISMATCH;
    mlod_logger host_logger{};
    readPrefixField(desc, desc->struct_size, offsetof(mlod_asset_load_desc, logger), host_logger);
    const Logger log = coreLogger(&host_logger);
    const char* path = nullptr;  // for the out-of-memory message; NULL if the desc is short
    readPrefixField(desc, desc->struct_size, offsetof(mlod_asset_load_desc, path), path);
    return guarded(log, kLoad, path, [&]() -> Result {
        const Result size = checkStructSize<mlod_asset_load_desc>(log, kLoad, "desc", desc->struct_size,
                                                                  MLOD_PREFIX_END(mlod_asset_load_desc, path));
        if (!ok(size)) return size;  // before the version: a short desc is the first thing to say
        const Result v = checkHeaderVersion(header_version, log, kLoad);
        if (!ok(v)) return v;
        return loadInto(desc, out_asset, log);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_asset_destroy(mlod_asset* asset) {
    if (!asset) return MLOD_OK;
    if (!mlod::capi::liveAsset(asset)) return MLOD_ERROR_INVALID_HANDLE;
    mlod::capi::deleteAsset(asset);
    return MLOD_OK;
}

}  // extern "C"
