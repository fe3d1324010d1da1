// Read-only queries of an mlod_asset: counts, joints, mesh arrays, clips. Each copies into
// caller memory after checking the handle, the output pointer and the capacity.
#include <cstring>

#include "influence_copy.hpp"
#include "asset_handle.hpp"
#include "boundary.hpp"

namespace mlod::capi {
namespace {

// Checks the handle, then runs `body(handle)` behind the C boundary.
template <class Body>
mlod_result query(const mlod_asset* asset, const char* function, Body&& body) noexcept {
    const mlod_asset* h = liveAsset(asset);
    if (!h) return MLOD_ERROR_INVALID_HANDLE;
    return guarded(h->log, function, [&]() -> Result { return body(*h); });
}

// A non-null output with room for `count` elements (null is fine when there is nothing to write).
Result checkOutput(const mlod_asset& h, const char* function, const void* out, const char* capacity_name,
                   uint32_t capacity, size_t count, const char* what) {
    if (count == 0) return Result::Ok;
    if (!out) return fail(h.log, Result::InvalidArgument, "%s: %s: the output pointer is NULL", function, h.context());
    if (capacity < count)
        return fail(h.log, Result::InvalidArgument, "%s: %s: %s is %u but the asset has %zu %s", function, h.context(),
                    capacity_name, capacity, count, what);
    return Result::Ok;
}

Result checkIndex(const mlod_asset& h, const char* function, uint32_t index, size_t count, const char* what) {
    if (index < count) return Result::Ok;
    return fail(h.log, Result::InvalidArgument, "%s: %s: %s index %u is out of range (the asset has %zu)", function,
                h.context(), what, index, count);
}

Result checkInfluences(const mlod_asset& h, const char* function, uint32_t influences) {
    if (validInfluenceWidth(influences)) return Result::Ok;
    return fail(h.log, Result::InvalidArgument, "%s: %s: influences is %u (4 or 8)", function, h.context(), influences);
}

void writeTransform(const Transform& t, float* out) {
    const float v[10] = {t.translation.x, t.translation.y, t.translation.z, t.rotation.x, t.rotation.y,
                         t.rotation.z,    t.rotation.w,    t.scale.x,       t.scale.y,    t.scale.z};
    std::memcpy(out, v, sizeof(v));
}

}  // namespace
}  // namespace mlod::capi

using namespace mlod;
using namespace mlod::capi;

extern "C" {

MLOD_API mlod_result MLOD_CALL mlod_asset_get_info(const mlod_asset* asset, mlod_asset_info* out_info) {
    constexpr const char* fn = "mlod_asset_get_info";
    return query(asset, fn, [&](const mlod_asset& h) -> Result {
        const Asset& a = h.asset;
        uint32_t flags = 0;
        if (a.hasMesh()) flags |= MLOD_ASSET_HAS_MESH;
        if (a.mesh.hasNormals()) flags |= MLOD_ASSET_HAS_NORMALS;
        if (a.mesh.hasUv0()) flags |= MLOD_ASSET_HAS_UV0;
        mlod_asset_info info{};
        info.joint_count = a.skeleton.jointCount();
        info.vertex_count = a.mesh.vertexCount();
        info.triangle_count = a.mesh.triangleCount();
        info.clip_count = static_cast<uint32_t>(a.clips.size());
        info.max_influences = a.mesh.max_influences;
        info.material_range_count = static_cast<uint32_t>(a.mesh.materials.size());
        info.source_vertex_count = a.source.vertices;
        info.source_triangle_count = a.source.triangles;
        info.rigid_attachment_count = a.source.rigid_attachments;
        info.flags = flags;
        info.unit_metres = a.unit_metres;
        return writeOutput(h.log, fn, "out_info", out_info, MLOD_PREFIX_END(mlod_asset_info, joint_count), info);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_asset_get_joint_name(const mlod_asset* asset, uint32_t joint_index,
                                                         const char** out_name) {
    constexpr const char* fn = "mlod_asset_get_joint_name";
    return query(asset, fn, [&](const mlod_asset& h) -> Result {
        if (!out_name) return fail(h.log, Result::InvalidArgument, "%s: out_name is NULL", fn);
        const Result r = checkIndex(h, fn, joint_index, h.asset.skeleton.jointCount(), "joint");
        if (!ok(r)) return r;
        *out_name = h.asset.skeleton.names[joint_index].c_str();
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_asset_find_joint(const mlod_asset* asset, const char* name,
                                                     uint32_t* out_joint_index) {
    constexpr const char* fn = "mlod_asset_find_joint";
    return query(asset, fn, [&](const mlod_asset& h) -> Result {
        if (!name || !out_joint_index)
            return fail(h.log, Result::InvalidArgument, "%s: %s is NULL", fn, name ? "out_joint_index" : "name");
        const Skeleton& s = h.asset.skeleton;
        for (uint32_t j = 0; j < s.jointCount(); ++j) {
            if (s.names[j] != name) continue;
            *out_joint_index = j;
            return Result::Ok;
        }
        return fail(h.log, Result::NotFound, "%s: %s: no joint named '%s'", fn, h.context(), name);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_asset_get_joint_parents(const mlod_asset* asset, int32_t* out_parents,
                                                            uint32_t joint_capacity) {
    constexpr const char* fn = "mlod_asset_get_joint_parents";
    return query(asset, fn, [&](const mlod_asset& h) -> Result {
        const Array<int32_t>& parents = h.asset.skeleton.parents;
        const Result r = checkOutput(h, fn, out_parents, "joint_capacity", joint_capacity, parents.size(), "joints");
        if (!ok(r)) return r;
        if (!parents.empty()) std::memcpy(out_parents, parents.data(), parents.size() * sizeof(int32_t));
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_asset_get_bind_pose(const mlod_asset* asset, float* out_trs,
                                                        uint32_t joint_capacity) {
    constexpr const char* fn = "mlod_asset_get_bind_pose";
    return query(asset, fn, [&](const mlod_asset& h) -> Result {
        const Array<Transform>& bind = h.asset.skeleton.bind_local;
        const Result r = checkOutput(h, fn, out_trs, "joint_capacity", joint_capacity, bind.size(), "joints");
        if (!ok(r)) return r;
        for (size_t j = 0; j < bind.size(); ++j) writeTransform(bind[j], out_trs + j * 10);
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_asset_get_inverse_bind_matrices(const mlod_asset* asset, float* out_matrices,
                                                                    uint32_t joint_capacity) {
    constexpr const char* fn = "mlod_asset_get_inverse_bind_matrices";
    return query(asset, fn, [&](const mlod_asset& h) -> Result {
        const Array<Mat4>& inverse_bind = h.asset.skeleton.inverse_bind;
        const Result r =
            checkOutput(h, fn, out_matrices, "joint_capacity", joint_capacity, inverse_bind.size(), "joints");
        if (!ok(r)) return r;
        for (size_t j = 0; j < inverse_bind.size(); ++j)
            for (int c = 0; c < 4; ++c)
                for (int row = 0; row < 4; ++row) out_matrices[j * 16 + c * 4 + row] = inverse_bind[j][c][row];
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_asset_get_mesh_positions(const mlod_asset* asset, float* out_positions,
                                                             uint32_t vertex_capacity) {
    constexpr const char* fn = "mlod_asset_get_mesh_positions";
    return query(asset, fn, [&](const mlod_asset& h) -> Result {
        const Array<Vec3>& p = h.asset.mesh.positions;
        const Result r = checkOutput(h, fn, out_positions, "vertex_capacity", vertex_capacity, p.size(), "vertices");
        if (!ok(r)) return r;
        for (size_t v = 0; v < p.size(); ++v) {
            out_positions[v * 3 + 0] = p[v].x;
            out_positions[v * 3 + 1] = p[v].y;
            out_positions[v * 3 + 2] = p[v].z;
        }
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_asset_get_mesh_normals(const mlod_asset* asset, float* out_normals,
                                                           uint32_t vertex_capacity) {
    constexpr const char* fn = "mlod_asset_get_mesh_normals";
    return query(asset, fn, [&](const mlod_asset& h) -> Result {
        const Array<Vec3>& n = h.asset.mesh.normals;
        if (!h.asset.mesh.hasNormals())
            return fail(h.log, Result::NotFound, "%s: %s: the mesh has no normals", fn, h.context());
        const Result r = checkOutput(h, fn, out_normals, "vertex_capacity", vertex_capacity, n.size(), "vertices");
        if (!ok(r)) return r;
        for (size_t v = 0; v < n.size(); ++v) {
            out_normals[v * 3 + 0] = n[v].x;
            out_normals[v * 3 + 1] = n[v].y;
            out_normals[v * 3 + 2] = n[v].z;
        }
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_asset_get_mesh_uv0(const mlod_asset* asset, float* out_uv0,
                                                       uint32_t vertex_capacity) {
    constexpr const char* fn = "mlod_asset_get_mesh_uv0";
    return query(asset, fn, [&](const mlod_asset& h) -> Result {
        const Array<Vec2>& uv = h.asset.mesh.uv0;
        if (!h.asset.mesh.hasUv0())
            return fail(h.log, Result::NotFound, "%s: %s: the mesh has no texture coordinates", fn, h.context());
        const Result r = checkOutput(h, fn, out_uv0, "vertex_capacity", vertex_capacity, uv.size(), "vertices");
        if (!ok(r)) return r;
        for (size_t v = 0; v < uv.size(); ++v) {
            out_uv0[v * 2 + 0] = uv[v].x;
            out_uv0[v * 2 + 1] = uv[v].y;
        }
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_asset_get_mesh_joints(const mlod_asset* asset, uint32_t influences,
                                                          uint16_t* out_joints, uint32_t vertex_capacity) {
    constexpr const char* fn = "mlod_asset_get_mesh_joints";
    return query(asset, fn, [&](const mlod_asset& h) -> Result {
        const SkinnedMesh& m = h.asset.mesh;
        Result r = checkInfluences(h, fn, influences);
        if (!ok(r)) return r;
        r = checkOutput(h, fn, out_joints, "vertex_capacity", vertex_capacity, m.vertexCount(), "vertices");
        if (!ok(r)) return r;
        copyInfluenceJoints(m, influences, out_joints);
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_asset_get_mesh_weights(const mlod_asset* asset, uint32_t influences,
                                                           float* out_weights, uint32_t vertex_capacity) {
    constexpr const char* fn = "mlod_asset_get_mesh_weights";
    return query(asset, fn, [&](const mlod_asset& h) -> Result {
        const SkinnedMesh& m = h.asset.mesh;
        Result r = checkInfluences(h, fn, influences);
        if (!ok(r)) return r;
        r = checkOutput(h, fn, out_weights, "vertex_capacity", vertex_capacity, m.vertexCount(), "vertices");
        if (!ok(r)) return r;
        copyInfluenceWeights(m, influences, out_weights);
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_asset_get_mesh_indices(const mlod_asset* asset, uint32_t* out_indices,
                                                           uint32_t index_capacity) {
    constexpr const char* fn = "mlod_asset_get_mesh_indices";
    return query(asset, fn, [&](const mlod_asset& h) -> Result {
        const Array<uint32_t>& idx = h.asset.mesh.indices;
        const Result r = checkOutput(h, fn, out_indices, "index_capacity", index_capacity, idx.size(), "indices");
        if (!ok(r)) return r;
        if (!idx.empty()) std::memcpy(out_indices, idx.data(), idx.size() * sizeof(uint32_t));
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_asset_get_mesh_material_ranges(const mlod_asset* asset,
                                                                   mlod_material_range* out_ranges,
                                                                   uint32_t range_capacity) {
    constexpr const char* fn = "mlod_asset_get_mesh_material_ranges";
    return query(asset, fn, [&](const mlod_asset& h) -> Result {
        const Array<MaterialRange>& ranges = h.asset.mesh.materials;
        const Result r =
            checkOutput(h, fn, out_ranges, "range_capacity", range_capacity, ranges.size(), "material ranges");
        if (!ok(r)) return r;
        for (size_t i = 0; i < ranges.size(); ++i)
            out_ranges[i] = mlod_material_range{ranges[i].first_triangle, ranges[i].triangle_count, ranges[i].material};
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_asset_get_clip_info(const mlod_asset* asset, uint32_t clip_index,
                                                        mlod_clip_info* out_info) {
    constexpr const char* fn = "mlod_asset_get_clip_info";
    return query(asset, fn, [&](const mlod_asset& h) -> Result {
        const Result r = checkIndex(h, fn, clip_index, h.asset.clips.size(), "clip");
        if (!ok(r)) return r;
        const Clip& c = h.asset.clips[clip_index];
        mlod_clip_info info{};
        info.key_count = c.key_count;
        info.name = c.name.c_str();
        info.duration = c.duration;
        info.sample_rate = c.sample_rate;
        info.first_key_time = c.first_key_time;
        return writeOutput(h.log, fn, "out_info", out_info, MLOD_PREFIX_END(mlod_clip_info, key_count), info);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_asset_find_clip(const mlod_asset* asset, const char* name,
                                                    uint32_t* out_clip_index) {
    constexpr const char* fn = "mlod_asset_find_clip";
    return query(asset, fn, [&](const mlod_asset& h) -> Result {
        if (!name || !out_clip_index)
            return fail(h.log, Result::InvalidArgument, "%s: %s is NULL", fn, name ? "out_clip_index" : "name");
        const int32_t found = h.asset.findClip(name);
        if (found < 0)
            return fail(h.log, Result::NotFound, "%s: %s: no clip named '%s' (the asset has %zu clips)", fn,
                        h.context(), name, h.asset.clips.size());
        *out_clip_index = static_cast<uint32_t>(found);
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_asset_get_clip_keys(const mlod_asset* asset, uint32_t clip_index,
                                                        float* out_keys, uint32_t key_capacity) {
    constexpr const char* fn = "mlod_asset_get_clip_keys";
    return query(asset, fn, [&](const mlod_asset& h) -> Result {
        Result r = checkIndex(h, fn, clip_index, h.asset.clips.size(), "clip");
        if (!ok(r)) return r;
        const Clip& c = h.asset.clips[clip_index];
        r = checkOutput(h, fn, out_keys, "key_capacity", key_capacity, c.key_count, "keys in this clip");
        if (!ok(r)) return r;
        for (size_t i = 0; i < c.keys.size(); ++i) writeTransform(c.keys[i], out_keys + i * 10);
        return Result::Ok;
    });
}

}  // extern "C"
