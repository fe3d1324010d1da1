// The LoD cache file behind the C ABI: a character type loaded from a file or memory (no
// asset behind it), and a type written to a file or memory (sdk/src/offline/type_cache.cpp).
#include "character_type_handle.hpp"
#include "layer_common.hpp"
#include "mlod/offline/type_cache.hpp"

namespace mlod::capi {
namespace {

constexpr const char* kLoad = "mlod_character_type_load";

Result loadInto(const mlod_character_type_load_desc& desc, mlod_character_type** out, const Logger& log) {
    if ((desc.path == nullptr) == (desc.data == nullptr))
        return fail(log, Result::InvalidArgument, "%s: set exactly one of desc->path and desc->data", kLoad);
    const char* name = desc.path ? desc.path : "memory";
    InputLimits limits;
    if (desc.limits) {
        const Result r = readLimits(*desc.limits, kLoad, name, log, limits);
        if (!ok(r)) return r;
    }
    if (!desc.path && desc.size > limits.max_file_bytes)
        return checkLimit(log, name, "bytes", static_cast<double>(desc.size), static_cast<double>(limits.max_file_bytes),
                          "max_file_bytes");
    mlod_allocator allocator{};
    if (!resolveAllocator(desc.allocator, log, kLoad, allocator)) return Result::InvalidArgument;
    HandleGuard<mlod_character_type> handle(newHandle<mlod_character_type>(allocator, nullptr, allocator, desc.logger));
    if (!handle.get()) return fail(log, Result::OutOfMemory, "%s: %s: out of memory for the character type", kLoad, name);
    mlod_character_type& t = *handle.get();
    const Result r = desc.path ? loadTypeCacheFile(desc.path, limits, t.log, t.type)
                               : loadTypeCache(static_cast<const unsigned char*>(desc.data), desc.size, limits, name,
                                               t.log, t.type);
    if (!ok(r)) return r;
    *out = handle.release();
    return Result::Ok;
}

}  // namespace
}  // namespace mlod::capi

using namespace mlod;
using namespace mlod::capi;

extern "C" {

MLOD_API mlod_result MLOD_CALL mlod_character_type_load(const mlod_character_type_load_desc* desc,
                                                        uint32_t header_version, mlod_character_type** out_type) {
    if (!desc || !out_type) return MLOD_ERROR_INVALID_ARGUMENT;  // no desc, so no logger to tell
    if (!sameMajorVersion(header_version)) return MLOD_ERROR_VERSION_MISMATCH;
    mlod_logger host_logger{};
    readPrefixField(desc, desc->struct_size, offsetof(mlod_character_type_load_desc, logger), host_logger);
    const Logger log = coreLogger(&host_logger);
    return guarded(log, kLoad, [&]() -> Result {
        mlod_character_type_load_desc d;
        const Result read = readDesc(log, kLoad, "desc", desc, MLOD_PREFIX_END(mlod_character_type_load_desc, size), d);
        if (!ok(read)) return read;
        const Result v = checkHeaderVersion(header_version, log, kLoad);
        if (!ok(v)) return v;
        return loadInto(d, out_type, log);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_character_type_save(const mlod_character_type* type, const char* path) {
    constexpr const char* fn = "mlod_character_type_save";
    return typeCall(type, fn, [&](const mlod_character_type& t) -> Result {
        if (!path) return fail(t.log, Result::InvalidArgument, "%s: %s: path is NULL", fn, t.context());
        return saveTypeCache(t.type, path, t.log);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_character_type_save_to_memory(const mlod_character_type* type, void* out_data,
                                                                  size_t capacity, size_t* out_size) {
    constexpr const char* fn = "mlod_character_type_save_to_memory";
    return typeCall(type, fn, [&](const mlod_character_type& t) -> Result {
        if (!out_size) return fail(t.log, Result::InvalidArgument, "%s: %s: out_size is NULL", fn, t.context());
        const size_t size = typeCacheSize(t.type);
        if (out_data) {
            if (capacity < size)
                return fail(t.log, Result::InvalidArgument, "%s: %s: capacity %zu below the %zu bytes of the file", fn,
                            t.context(), capacity, size);
            const Result r = writeTypeCache(t.type, static_cast<unsigned char*>(out_data), capacity, t.log);
            if (!ok(r)) return r;
        }
        *out_size = size;
        return Result::Ok;
    });
}

}  // extern "C"
