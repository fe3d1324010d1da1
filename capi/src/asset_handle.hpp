// The object behind mlod_asset*: the host hooks, the memory resource built on them and
// the core Asset whose containers draw from it. Allocated from the host's allocator.
#pragma once
#include <cstdint>

#include "host_hooks.hpp"
#include "mlod/core/model.hpp"

namespace mlod::capi {

constexpr uint32_t kAssetMagic = 0x4D4C4441u;  // "MLDA": cleared on destroy

}  // namespace mlod::capi

struct mlod_asset {
    mlod_asset(const mlod_allocator& allocator, const mlod_logger& logger) noexcept
        : host_logger(logger), log(mlod::capi::coreLogger(&host_logger)), resource(allocator), asset(&resource) {}
    mlod_asset(const mlod_asset&) = delete;
    mlod_asset& operator=(const mlod_asset&) = delete;

    // What messages about this asset name: its file, or "host data".
    const char* context() const noexcept { return asset.source_path.empty() ? "host data" : asset.source_path.c_str(); }

    uint32_t magic = mlod::capi::kAssetMagic;
    mlod_logger host_logger;  // the Logger below points here: the object never moves
    mlod::Logger log;
    mlod::capi::HostMemoryResource resource;
    mlod::Asset asset;
};

namespace mlod::capi {

// Null for a NULL or foreign pointer (best effort: the magic tag).
inline const mlod_asset* liveAsset(const mlod_asset* a) noexcept {
    return a && a->magic == kAssetMagic ? a : nullptr;
}

// Allocates and constructs a handle from `allocator` (already resolved); null on OOM.
mlod_asset* newAsset(const mlod_allocator& allocator, const mlod_logger& logger) noexcept;
// Clears the tag, destroys the asset and returns the handle's memory to its allocator.
void deleteAsset(mlod_asset* a) noexcept;

// mlod_limits over the InputLimits defaults (0 keeps a default); InvalidArgument (logged,
// naming `function` and `path`) for a bad struct or a negative time limit.
Result readLimits(const mlod_limits& in, const char* function, const char* path, const Logger& log, InputLimits& out);

// Owns a handle under construction; deletes it unless released (failure paths, exceptions).
class AssetGuard {
public:
    explicit AssetGuard(mlod_asset* a) noexcept : asset_(a) {}
    ~AssetGuard() { deleteAsset(asset_); }
    AssetGuard(const AssetGuard&) = delete;
    AssetGuard& operator=(const AssetGuard&) = delete;
    mlod_asset* get() const noexcept { return asset_; }
    mlod_asset* release() noexcept {
        mlod_asset* a = asset_;
        asset_ = nullptr;
        return a;
    }

private:
    mlod_asset* asset_;
};

}  // namespace mlod::capi
