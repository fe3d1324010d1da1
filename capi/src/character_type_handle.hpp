// The object behind mlod_character_type*: one built (or loaded) CharacterType (every layer's
// run-time data) drawing from the host's allocator. Immutable once created: any number of contexts on
// any threads read it at once.
#pragma once
#include "asset_handle.hpp"
#include "boundary.hpp"
#include "mlod/offline/character_type.hpp"

namespace mlod::capi {
constexpr uint32_t kTypeMagic = 0x4D4C5459u;  // "MLTY"
}  // namespace mlod::capi

struct mlod_character_type {
    mlod_character_type(const mlod_asset* a, const mlod_allocator& allocator, const mlod_logger& logger) noexcept
        : asset(a), host_logger(logger), log(mlod::capi::coreLogger(&host_logger)), resource(allocator),
          type(&resource) {}
    mlod_character_type(const mlod_character_type&) = delete;
    mlod_character_type& operator=(const mlod_character_type&) = delete;

    // The type's name once built or loaded (the asset's path, or the cache file's).
    const char* context() const noexcept { return type.built() ? type.name() : asset ? asset->context() : "character type"; }

    uint32_t magic = mlod::capi::kTypeMagic;
    const mlod_asset* asset;  // built from it (NULL when loaded); only read during the build
    mlod_logger host_logger;
    mlod::Logger log;
    mlod::capi::HostMemoryResource resource;
    mlod::CharacterType type;
};

namespace mlod::capi {

inline const mlod_character_type* liveType(const mlod_character_type* t) noexcept {
    return t && t->magic == kTypeMagic ? t : nullptr;
}

// A call on a type handle: INVALID_HANDLE for a dead one, else `body(type)` behind the boundary.
template <class Body>
mlod_result typeCall(const mlod_character_type* type, const char* function, Body&& body) noexcept {
    const mlod_character_type* t = liveType(type);
    if (!t) return MLOD_ERROR_INVALID_HANDLE;
    return guarded(t->log, function, [&]() -> Result { return body(*t); });
}

// mlod_character_type_desc / mlod_context_desc build fields -> CharacterTypeOptions: zero
// keeps the option's own default; ranges are checked by the build. compact_streams:
// MLOD_TYPE_COMPACT_SKINNING (mlod_context_create's own type: float streams).
Result readCharacterTypeOptions(const uint32_t level_count[MLOD_LAYER_COUNT], const mlod_mesh_lod_desc* mesh,
                                bool compact_streams, const char* function, const char* context, const Logger& log,
                                CharacterTypeOptions& out);

// The type's vertex buffer (positions, normals, uv0, 4 joints, 4 weights per vertex; any
// output may be NULL), as mlod_character_type_get_vertex_buffer documents.
Result copyVertexBuffer(const CharacterType& type, const char* function, const char* context, const Logger& log,
                        float* out_positions, float* out_normals, float* out_uv0, uint16_t* out_joints,
                        float* out_weights, uint32_t vertex_capacity);

}  // namespace mlod::capi
