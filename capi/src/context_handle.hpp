// The object behind mlod_context*: the context (pool, palettes, mesh states) over shared
// character types, drawing from the host's allocator. A context made by the deprecated
// mlod_context_create(asset) also owns its one type (`own_type`); otherwise that stays unbuilt.
#pragma once
#include "asset_handle.hpp"
#include "boundary.hpp"
#include "mlod/runtime/crowd_context.hpp"

namespace mlod::capi {
constexpr uint32_t kContextMagic = 0x4D4C4358u;  // "MLCX"
}  // namespace mlod::capi

struct mlod_context {
    mlod_context(const mlod_asset* a, const mlod_allocator& allocator, const mlod_logger& logger) noexcept
        : asset(a), host_logger(logger), log(mlod::capi::coreLogger(&host_logger)), resource(allocator),
          own_type(&resource), context(&resource) {}
    mlod_context(const mlod_context&) = delete;
    mlod_context& operator=(const mlod_context&) = delete;

    // What messages about the context name.
    const char* name() const noexcept { return asset ? asset->context() : "crowd context"; }

    uint32_t magic = mlod::capi::kContextMagic;
    const mlod_asset* asset;  // mlod_context_create's asset (must outlive the context); NULL otherwise
    mlod_logger host_logger;
    mlod::Logger log;
    mlod::capi::HostMemoryResource resource;
    mlod::CharacterType own_type;
    mlod::CrowdContext context;
};

namespace mlod::capi {

inline const mlod_context* liveContext(const mlod_context* c) noexcept {
    return c && c->magic == kContextMagic ? c : nullptr;
}
inline mlod_context* liveContext(mlod_context* c) noexcept { return c && c->magic == kContextMagic ? c : nullptr; }

// Runs `body(context)` inside the boundary guard for a live context; InvalidHandle otherwise.
template <class Context, class Body>
mlod_result contextCall(Context* context, const char* function, Body&& body) noexcept {
    Context* c = liveContext(context);
    if (!c) return MLOD_ERROR_INVALID_HANDLE;
    return guarded(c->log, function, [&]() -> Result { return body(*c); });
}

}  // namespace mlod::capi
