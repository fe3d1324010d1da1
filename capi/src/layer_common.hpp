// Shared by the layer handles (skeleton LoD, motion LoD): allocating a handle object
// from the host's allocator, the "zero logger -> the asset's" default, sample flags.
#pragma once
#include <cstdint>
#include <new>
#include <utility>

#include <cstddef>

#include "asset_handle.hpp"
#include "boundary.hpp"
#include "host_hooks.hpp"
#include "mlod/core/log.hpp"
#include "mlod/mlod.h"

namespace mlod::capi {

// Allocates and constructs a T from `allocator` (resolved); null on OOM. The constructor
// must not throw (handles build their contents after construction).
template <class T, class... Args>
T* newHandle(const mlod_allocator& allocator, Args&&... args) noexcept {
    void* memory = allocateBytes(allocator, sizeof(T), alignof(T));
    return memory ? new (memory) T(std::forward<Args>(args)...) : nullptr;
}

// Clears the tag, destroys and frees a handle made by newHandle (its allocator is
// copied first: the object holds it). Null does nothing.
template <class T>
void deleteHandle(T* h) noexcept {
    if (!h) return;
    const mlod_allocator allocator = h->resource.allocator();
    h->magic = 0;
    h->~T();
    freeBytes(allocator, h, sizeof(T));
}

// Every *_destroy of a layer handle: NULL is fine, a handle that fails `isLive` (foreign,
// already destroyed) is refused, a live one is deleted.
template <class T, class IsLive>
mlod_result destroyHandle(T* h, IsLive&& isLive) noexcept {
    if (!h) return MLOD_OK;
    if (!isLive(h)) return MLOD_ERROR_INVALID_HANDLE;
    deleteHandle(h);
    return MLOD_OK;
}

// Owns a handle under construction; deletes it unless released.
template <class T>
class HandleGuard {
public:
    explicit HandleGuard(T* h) noexcept : h_(h) {}
    ~HandleGuard() { deleteHandle(h_); }
    HandleGuard(const HandleGuard&) = delete;
    HandleGuard& operator=(const HandleGuard&) = delete;
    T* get() const noexcept { return h_; }
    T* release() noexcept {
        T* h = h_;
        h_ = nullptr;
        return h;
    }

private:
    T* h_;
};

// A desc's logger, or `fallback` (the asset's) when the desc's is all zero.
inline mlod_logger loggerOrFallback(const mlod_logger& desc_logger, const mlod_logger& fallback) noexcept {
    return desc_logger.log ? desc_logger : fallback;
}

// MLOD_SAMPLE_* flags -> loop / nlerp. False (logged, naming `function`) for unknown bits,
// LOOP with CLAMP, or NLERP where `allow_nlerp` is false.
inline bool parseSampleFlags(uint32_t flags, bool allow_nlerp, const Logger& log, const char* function, bool& loop,
                             bool& nlerp) noexcept {
    const uint32_t known = MLOD_SAMPLE_LOOP | MLOD_SAMPLE_CLAMP | (allow_nlerp ? MLOD_SAMPLE_NLERP : 0u);
    if ((flags & ~known) != 0u || (flags & MLOD_SAMPLE_LOOP && flags & MLOD_SAMPLE_CLAMP)) {
        logf(log, LogLevel::Error, "%s: flags 0x%x are unknown or conflicting (LOOP or CLAMP%s)", function, flags,
             allow_nlerp ? ", optionally | NLERP" : "");
        return false;
    }
    loop = (flags & MLOD_SAMPLE_CLAMP) == 0u;
    nlerp = (flags & MLOD_SAMPLE_NLERP) != 0u;
    return true;
}


// Resolves a layer desc's allocator and allocates the layer handle over `asset` from it.
// Null when that fails (logged, naming `what`); `result` then says why.
template <class H>
H* newLayerHandle(const mlod_asset& asset, const mlod_allocator& desc_allocator, const mlod_logger& desc_logger,
                  const Logger& log, const char* function, const char* what, Result& result) noexcept {
    mlod_allocator allocator{};
    if (!resolveAllocator(desc_allocator, log, function, allocator)) {
        result = Result::InvalidArgument;
        return nullptr;
    }
    H* h = newHandle<H>(allocator, &asset, allocator, loggerOrFallback(desc_logger, asset.host_logger));
    if (!h) result = fail(log, Result::OutOfMemory, "%s: %s: out of memory for the %s", function, asset.context(), what);
    return h;
}

// The front every layer's *_create(asset, desc, header_version, out) shares: handle and NULL
// checks, the major version, the desc's logger (else the asset's), a struct_size of at least
// `min_struct_size`, the full version check; then `build(asset, log)` inside the boundary guard.
template <class Desc, class Out, class Build>
mlod_result createFromAsset(const mlod_asset* asset, const Desc* desc, uint32_t header_version, Out** out,
                            const char* function, size_t min_struct_size, Build&& build) noexcept {
    const mlod_asset* a = liveAsset(asset);
    if (!a) return MLOD_ERROR_INVALID_HANDLE;
    if (!desc || !out) {
        logf(a->log, LogLevel::Error, "%s: %s is NULL", function, desc ? "the output pointer" : "desc");
        return MLOD_ERROR_INVALID_ARGUMENT;
    }
    if (!sameMajorVersion(header_version)) return MLOD_ERROR_VERSION_MISMATCH;
    mlod_logger host_logger{};
    readPrefixField(desc, desc->struct_size, offsetof(Desc, logger), host_logger);
    const Logger log = coreLogger(host_logger.log ? &host_logger : &a->host_logger);
    return guarded(log, function, [&]() -> Result {
        if (desc->struct_size < min_struct_size)
            return fail(log, Result::InvalidArgument, "%s: desc->struct_size is %u (at least %zu; use MLOD_INIT)",
                        function, desc->struct_size, min_struct_size);
        const Result v = checkHeaderVersion(header_version, log, function);
        if (!ok(v)) return v;
        return build(*a, log);
    });
}

}  // namespace mlod::capi
