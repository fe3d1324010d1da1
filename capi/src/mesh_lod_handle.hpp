// The objects behind mlod_mesh_lod* (one per asset, immutable: the MeshLod, its one vertex
// buffer and the optional shared levels) and mlod_mesh_state* (one per character: a
// MeshLodState sized at creation), and the checks every mesh call shares.
#pragma once
#include <cstdint>

#include "asset_handle.hpp"
#include "boundary.hpp"
#include "host_hooks.hpp"
#include "mlod/mesh/mesh_lod.hpp"
#include "mlod/mesh/mesh_lod_state.hpp"
#include "mlod/mesh/shared_mesh_levels.hpp"
#include "mlod/mlod.h"

namespace mlod::capi {

constexpr uint32_t kMeshLodMagic = 0x4D4C4D45u;    // "MLME"
constexpr uint32_t kMeshStateMagic = 0x4D4C4D53u;  // "MLMS"

}  // namespace mlod::capi

struct mlod_mesh_lod {
    mlod_mesh_lod(const mlod_asset* a, const mlod_allocator& allocator, const mlod_logger& logger) noexcept
        : asset(a), host_logger(logger), log(mlod::capi::coreLogger(&host_logger)), resource(allocator), lod(&resource),
          shared(&resource) {}
    mlod_mesh_lod(const mlod_mesh_lod&) = delete;
    mlod_mesh_lod& operator=(const mlod_mesh_lod&) = delete;

    uint32_t magic = mlod::capi::kMeshLodMagic;
    const mlod_asset* asset;  // names the file in messages; must outlive this object
    mlod_logger host_logger;
    mlod::Logger log;
    mlod::capi::HostMemoryResource resource;
    mlod::MeshLod lod;
    mlod::SharedMeshLevels shared;  // empty unless desc.shared_level_count > 0
};

struct mlod_mesh_state {
    mlod_mesh_state(const mlod_mesh_lod* l, const mlod_allocator& allocator) noexcept
        : lod(l), resource(allocator), state(&resource) {}
    mlod_mesh_state(const mlod_mesh_state&) = delete;
    mlod_mesh_state& operator=(const mlod_mesh_state&) = delete;

    uint32_t magic = mlod::capi::kMeshStateMagic;
    const mlod_mesh_lod* lod;
    mlod::capi::HostMemoryResource resource;
    mlod::MeshLodState state;
};

namespace mlod::capi {

inline const mlod_mesh_lod* liveLod(const mlod_mesh_lod* l) noexcept {
    return l && l->magic == kMeshLodMagic ? l : nullptr;
}
inline mlod_mesh_state* liveState(mlod_mesh_state* s) noexcept {
    return s && s->magic == kMeshStateMagic && liveLod(s->lod) ? s : nullptr;
}
inline const mlod_mesh_state* liveState(const mlod_mesh_state* s) noexcept {
    return liveState(const_cast<mlod_mesh_state*>(s));
}

inline const char* context(const mlod_mesh_lod& l) noexcept { return l.asset->context(); }

// Checks the handle, then runs body(lod) inside the boundary guard with the lod's logger.
template <class Body>
mlod_result lodQuery(const mlod_mesh_lod* lod, const char* function, Body&& body) noexcept {
    const mlod_mesh_lod* l = liveLod(lod);
    if (!l) return MLOD_ERROR_INVALID_HANDLE;
    return guarded(l->log, function, [&]() -> Result { return body(*l); });
}

// Same for a state: body(state, its lod).
template <class State, class Body>
mlod_result stateCall(State* state, const char* function, Body&& body) noexcept {
    State* s = liveState(state);
    if (!s) return MLOD_ERROR_INVALID_HANDLE;
    return guarded(s->lod->log, function, [&]() -> Result { return body(*s, *s->lod); });
}

// InvalidArgument (logged) unless `record` names one of the lod's records.
inline Result checkRecord(const mlod_mesh_lod& l, const char* function, uint32_t record) noexcept {
    if (record < l.lod.recordCount()) return Result::Ok;
    return fail(l.log, Result::InvalidArgument, "%s: %s: record %u is out of range (the mesh LoD has %u records)",
                function, context(l), record, l.lod.recordCount());
}

// The checks of an index-buffer output of `need` entries: index_size 2 or 4 (2 only when the
// whole vertex buffer fits 16 bits, so a size that works works at every level), a non-null
// output, enough capacity. InvalidArgument, logged.
inline Result checkIndexOutput(const mlod_mesh_lod& l, const char* function, const void* out, uint32_t index_size,
                               uint32_t index_capacity, uint32_t need) noexcept {
    if (index_size != 2 && index_size != 4)
        return fail(l.log, Result::InvalidArgument, "%s: %s: index_size is %u (2 or 4 bytes)", function, context(l),
                    index_size);
    if (index_size == 2 && l.lod.vertexCount() > 0x10000u)
        return fail(l.log, Result::InvalidArgument,
                    "%s: %s: 16-bit indices cannot address the %u vertices of the mesh LoD (use 4)", function,
                    context(l), l.lod.vertexCount());
    if (!out) return fail(l.log, Result::InvalidArgument, "%s: out_indices is NULL", function);
    if (index_capacity < need)
        return fail(l.log, Result::InvalidArgument, "%s: %s: index_capacity is %u but the level has %u indices",
                    function, context(l), index_capacity, need);
    return Result::Ok;
}

}  // namespace mlod::capi
