// The mesh LoD layer behind the C ABI: creation, the vertex buffer and the progressive
// state calls. mlod_mesh_lod (one per asset, immutable) wraps MeshLod, its one vertex buffer
// and the optional shared levels; mlod_mesh_state (one per character) wraps a MeshLodState,
// sized at creation so level changes and index writes never allocate (mesh_lod_handle.hpp).
// Selective / view-dependent calls: mesh_selective_api.cpp; shared levels: mesh_shared_levels_api.cpp.
#include <cstddef>

#include "influence_copy.hpp"
#include "asset_handle.hpp"
#include "boundary.hpp"
#include "layer_common.hpp"
#include "mesh_lod_handle.hpp"
#include "mesh_options.hpp"

namespace mlod::capi {
namespace {

constexpr const char* kCreate = "mlod_mesh_lod_create";
constexpr uint32_t kMaxSharedLevels = 256;  // each level is an index buffer of up to the source's size

// A non-null output with room for every vertex of the build's buffer.
Result checkVertexOutput(const mlod_mesh_lod& l, const char* function, const void* out, uint32_t capacity) {
    if (!out) return fail(l.log, Result::InvalidArgument, "%s: %s: the output pointer is NULL", function, context(l));
    if (capacity < l.lod.vertexCount())
        return fail(l.log, Result::InvalidArgument, "%s: %s: vertex_capacity is %u but the mesh LoD has %u vertices",
                    function, context(l), capacity, l.lod.vertexCount());
    return Result::Ok;
}

Result checkInfluences(const mlod_mesh_lod& l, const char* function, uint32_t influences) {
    if (validInfluenceWidth(influences)) return Result::Ok;
    return fail(l.log, Result::InvalidArgument, "%s: %s: influences is %u (4 or 8)", function, context(l), influences);
}

template <int N, class V>
void copyVectors(const Array<V>& in, float* out) noexcept {
    for (size_t v = 0; v < in.size(); ++v)
        for (int c = 0; c < N; ++c) out[v * N + c] = in[v][c];
}

Result createLod(const mlod_asset& asset, const mlod_mesh_lod_desc* in, mlod_mesh_lod** out_lod, const Logger& log) {
    mlod_mesh_lod_desc desc;  // this file reads the hooks and shared levels; the build options: readMeshLodOptions
    Result read = readDesc(log, kCreate, "desc", in, sizeof(uint32_t), desc);
    if (!ok(read)) return read;
    if (!asset.asset.hasMesh())
        return fail(log, Result::NotFound, "%s: %s: the asset has no mesh", kCreate, asset.context());
    MeshLodOptions options;
    Result r = readMeshLodOptions(in, kCreate, asset.context(), log, options);
    if (!ok(r)) return r;
    if (desc.shared_level_count > kMaxSharedLevels)
        return fail(log, Result::InvalidArgument, "%s: %s: shared_level_count is %u (at most %u)", kCreate,
                    asset.context(), desc.shared_level_count, kMaxSharedLevels);
    Result failure = Result::Ok;
    HandleGuard<mlod_mesh_lod> handle(
        newLayerHandle<mlod_mesh_lod>(asset, desc.allocator, desc.logger, log, kCreate, "mesh LoD", failure));
    if (!handle.get()) return failure;
    r = buildMeshLod(asset.asset, options, asset.context(), handle.get()->log, handle.get()->lod);
    if (!ok(r)) return r;
    if (desc.shared_level_count > 0) {
        r = buildSharedMeshLevels(handle.get()->lod, desc.shared_level_count, handle.get()->log, handle.get()->shared);
        if (!ok(r)) return r;
    }
    *out_lod = handle.release();
    return Result::Ok;
}

}  // namespace
}  // namespace mlod::capi

using namespace mlod;
using namespace mlod::capi;

extern "C" {

MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_create(const mlod_asset* asset, const mlod_mesh_lod_desc* desc,
                                                    uint32_t header_version, mlod_mesh_lod** out_lod) {
    return createFromAsset(asset, desc, header_version, out_lod, kCreate, sizeof(uint32_t),
                           [&](const mlod_asset& a, const Logger& log) { return createLod(a, desc, out_lod, log); });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_destroy(mlod_mesh_lod* lod) {
    return destroyHandle(lod, [](const mlod_mesh_lod* h) { return liveLod(h) != nullptr; });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_info(const mlod_mesh_lod* lod, mlod_mesh_lod_info* out_info) {
    constexpr const char* fn = "mlod_mesh_lod_get_info";
    return lodQuery(lod, fn, [&](const mlod_mesh_lod& l) -> Result {
        const MeshLod& m = l.lod;
        mlod_mesh_lod_info info{};
        info.vertex_count = m.vertexCount();
        info.source_vertex_count = m.source_vertex_count;
        info.source_triangle_count = m.source_triangle_count;
        info.record_count = m.recordCount();
        info.min_triangle_count = m.triangleCountAtLevel(m.recordCount());
        return writeOutput(l.log, fn, "out_info", out_info, MLOD_PREFIX_END(mlod_mesh_lod_info, vertex_count), info);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_positions(const mlod_mesh_lod* lod, float* out_positions,
                                                           uint32_t vertex_capacity) {
    constexpr const char* fn = "mlod_mesh_lod_get_positions";
    return lodQuery(lod, fn, [&](const mlod_mesh_lod& l) -> Result {
        const Result r = checkVertexOutput(l, fn, out_positions, vertex_capacity);
        if (!ok(r)) return r;
        copyVectors<3>(l.lod.vertices.positions, out_positions);
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_normals(const mlod_mesh_lod* lod, float* out_normals,
                                                         uint32_t vertex_capacity) {
    constexpr const char* fn = "mlod_mesh_lod_get_normals";
    return lodQuery(lod, fn, [&](const mlod_mesh_lod& l) -> Result {
        if (!l.lod.vertices.hasNormals())
            return fail(l.log, Result::NotFound, "%s: %s: the mesh has no normals", fn, context(l));
        const Result r = checkVertexOutput(l, fn, out_normals, vertex_capacity);
        if (!ok(r)) return r;
        copyVectors<3>(l.lod.vertices.normals, out_normals);
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_uv0(const mlod_mesh_lod* lod, float* out_uv0,
                                                     uint32_t vertex_capacity) {
    constexpr const char* fn = "mlod_mesh_lod_get_uv0";
    return lodQuery(lod, fn, [&](const mlod_mesh_lod& l) -> Result {
        if (!l.lod.vertices.hasUv0())
            return fail(l.log, Result::NotFound, "%s: %s: the mesh has no texture coordinates", fn, context(l));
        const Result r = checkVertexOutput(l, fn, out_uv0, vertex_capacity);
        if (!ok(r)) return r;
        copyVectors<2>(l.lod.vertices.uv0, out_uv0);
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_joints(const mlod_mesh_lod* lod, uint32_t influences,
                                                        uint16_t* out_joints, uint32_t vertex_capacity) {
    constexpr const char* fn = "mlod_mesh_lod_get_joints";
    return lodQuery(lod, fn, [&](const mlod_mesh_lod& l) -> Result {
        Result r = checkInfluences(l, fn, influences);
        if (ok(r)) r = checkVertexOutput(l, fn, out_joints, vertex_capacity);
        if (!ok(r)) return r;
        const SkinnedMesh& m = l.lod.vertices;
        copyInfluenceJoints(m, influences, out_joints);
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_weights(const mlod_mesh_lod* lod, uint32_t influences,
                                                         float* out_weights, uint32_t vertex_capacity) {
    constexpr const char* fn = "mlod_mesh_lod_get_weights";
    return lodQuery(lod, fn, [&](const mlod_mesh_lod& l) -> Result {
        Result r = checkInfluences(l, fn, influences);
        if (ok(r)) r = checkVertexOutput(l, fn, out_weights, vertex_capacity);
        if (!ok(r)) return r;
        const SkinnedMesh& m = l.lod.vertices;
        copyInfluenceWeights(m, influences, out_weights);
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_state_create(const mlod_mesh_lod* lod, uint32_t header_version,
                                                      mlod_mesh_state** out_state) {
    constexpr const char* fn = "mlod_mesh_state_create";
    return lodQuery(lod, fn, [&](const mlod_mesh_lod& l) -> Result {
        if (!out_state) return fail(l.log, Result::InvalidArgument, "%s: out_state is NULL", fn);
        if (!sameMajorVersion(header_version)) return Result::VersionMismatch;
        const Result v = checkHeaderVersion(header_version, l.log, fn);
        if (!ok(v)) return v;
        HandleGuard<mlod_mesh_state> handle(newHandle<mlod_mesh_state>(l.resource.allocator(), &l,
                                                                       l.resource.allocator()));
        if (!handle.get()) return fail(l.log, Result::OutOfMemory, "%s: %s: out of memory", fn, context(l));
        handle.get()->state.init(l.lod);  // level 0: the source mesh
        *out_state = handle.release();
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_state_destroy(mlod_mesh_state* state) {
    return destroyHandle(state, [](const mlod_mesh_state* h) { return h->magic == kMeshStateMagic; });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_state_set_triangle_ratio(mlod_mesh_state* state, float ratio) {
    constexpr const char* fn = "mlod_mesh_state_set_triangle_ratio";
    return stateCall(state, fn, [&](mlod_mesh_state& s, const mlod_mesh_lod& l) -> Result {
        if (!(ratio > 0.0f && ratio <= 1.0f))
            return fail(l.log, Result::InvalidArgument, "%s: %s: ratio %g is outside (0, 1]", fn, context(l),
                        static_cast<double>(ratio));
        return s.state.setTriangleRatio(ratio);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_state_set_triangle_count(mlod_mesh_state* state, uint32_t triangle_count) {
    constexpr const char* fn = "mlod_mesh_state_set_triangle_count";
    return stateCall(state, fn, [&](mlod_mesh_state& s, const mlod_mesh_lod&) -> Result {
        return s.state.setTriangleCount(triangle_count);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_state_get_triangle_count(const mlod_mesh_state* state,
                                                                  uint32_t* out_triangle_count) {
    constexpr const char* fn = "mlod_mesh_state_get_triangle_count";
    return stateCall(state, fn, [&](const mlod_mesh_state& s, const mlod_mesh_lod& l) -> Result {
        if (!out_triangle_count) return fail(l.log, Result::InvalidArgument, "%s: out_triangle_count is NULL", fn);
        *out_triangle_count = s.state.triangleCount();
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_state_write_indices(const mlod_mesh_state* state, void* out_indices,
                                                             uint32_t index_size, uint32_t index_capacity,
                                                             uint32_t* out_index_count) {
    constexpr const char* fn = "mlod_mesh_state_write_indices";
    return stateCall(state, fn, [&](const mlod_mesh_state& s, const mlod_mesh_lod& l) -> Result {
        const Result check =
            checkIndexOutput(l, fn, out_indices, index_size, index_capacity, s.state.triangleCount() * 3u);
        if (!ok(check)) return check;
        size_t written = 0;
        const Result r = index_size == 4
                             ? s.state.writeIndices(static_cast<uint32_t*>(out_indices), index_capacity, &written)
                             : s.state.writeIndices(static_cast<uint16_t*>(out_indices), index_capacity, &written);
        if (!ok(r)) return fail(l.log, Result::Internal, "%s: %s: writing the index buffer failed", fn, context(l));
        if (out_index_count) *out_index_count = static_cast<uint32_t>(written);
        return Result::Ok;
    });
}

// mlod_material_range and MaterialRange are the same three 32-bit fields, so the state
// writes the caller's ranges in place (no copy, no allocation).
static_assert(sizeof(mlod_material_range) == sizeof(MaterialRange) &&
                  offsetof(mlod_material_range, first_triangle) == offsetof(MaterialRange, first_triangle) &&
                  offsetof(mlod_material_range, triangle_count) == offsetof(MaterialRange, triangle_count) &&
                  offsetof(mlod_material_range, material) == offsetof(MaterialRange, material),
              "mlod_material_range must match mlod::MaterialRange");

MLOD_API mlod_result MLOD_CALL mlod_mesh_state_write_indices_by_material(const mlod_mesh_state* state,
                                                                         void* out_indices, uint32_t index_size,
                                                                         uint32_t index_capacity,
                                                                         mlod_material_range* out_ranges,
                                                                         uint32_t range_capacity,
                                                                         uint32_t* out_index_count) {
    constexpr const char* fn = "mlod_mesh_state_write_indices_by_material";
    return stateCall(state, fn, [&](const mlod_mesh_state& s, const mlod_mesh_lod& l) -> Result {
        const Result check =
            checkIndexOutput(l, fn, out_indices, index_size, index_capacity, s.state.triangleCount() * 3u);
        if (!ok(check)) return check;
        const uint32_t range_count = static_cast<uint32_t>(l.lod.materials.size());
        if (range_count > 0 && (!out_ranges || range_capacity < range_count))
            return fail(l.log, Result::InvalidArgument, "%s: %s: %s (the mesh has %u material ranges)", fn, context(l),
                        out_ranges ? "range_capacity is too small" : "out_ranges is NULL", range_count);
        MaterialRange* ranges = reinterpret_cast<MaterialRange*>(out_ranges);
        size_t written = 0;
        const Result r = index_size == 4
                             ? s.state.writeIndicesByMaterial(static_cast<uint32_t*>(out_indices), index_capacity, ranges,
                                                              range_capacity, &written)
                             : s.state.writeIndicesByMaterial(static_cast<uint16_t*>(out_indices), index_capacity,
                                                              ranges, range_capacity, &written);
        if (!ok(r)) return fail(l.log, Result::Internal, "%s: %s: writing the index buffer failed", fn, context(l));
        if (out_index_count) *out_index_count = static_cast<uint32_t>(written);
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_state_get_active_vertices(const mlod_mesh_state* state,
                                                                   uint32_t* out_vertices, uint32_t vertex_capacity,
                                                                   uint32_t* out_vertex_count) {
    constexpr const char* fn = "mlod_mesh_state_get_active_vertices";
    return stateCall(state, fn, [&](const mlod_mesh_state& s, const mlod_mesh_lod& l) -> Result {
        const uint32_t count = s.state.vertexCount();
        if (out_vertices && vertex_capacity < count)
            return fail(l.log, Result::InvalidArgument,
                        "%s: %s: vertex_capacity is %u but the level uses %u vertices", fn, context(l),
                        vertex_capacity, count);
        if (out_vertices && count > 0) s.state.writeActiveVertices(out_vertices);  // ascending ids
        if (out_vertex_count) *out_vertex_count = count;
        return Result::Ok;
    });
}

}  // extern "C"
