// mlod_asset_create: an asset from the host engine's own arrays. Only translation here;
// normalizeInfluences and validateAsset give host data the same checks as files.
#include <cmath>
#include <cstdio>
#include <new>

#include "asset_handle.hpp"
#include "boundary.hpp"

namespace mlod::capi {
namespace {

constexpr const char* kCreate = "mlod_asset_create";
constexpr const char* kHost = "host data";
constexpr uint32_t kMaxJoints = 65535;  // joint indices are uint16

// Rejects the arrays the rest cannot do without; the content is validateAsset's job.
Result checkRequiredArrays(const mlod_asset_create_desc& d, const Logger& log) {
    if (!d.joint_parents) return fail(log, Result::InvalidArgument, "%s: %s: joint_parents is NULL", kCreate, kHost);
    if (!d.bind_pose) return fail(log, Result::InvalidArgument, "%s: %s: bind_pose is NULL", kCreate, kHost);
    if (d.joint_count > kMaxJoints)
        return fail(log, Result::Unsupported, "%s: %u joints (at most %u)", kHost, d.joint_count, kMaxJoints);
    if (d.vertex_count > 0) {
        if (d.influences_per_vertex < 1 || d.influences_per_vertex > kMaxInfluences)
            return fail(log, Result::InvalidArgument, "%s: %s: influences_per_vertex is %u (1..%u with a mesh)",
                        kCreate, kHost, d.influences_per_vertex, kMaxInfluences);
        const char* missing = !d.positions ? "positions" : !d.joints ? "joints" : !d.weights ? "weights" : nullptr;
        if (missing)
            return fail(log, Result::InvalidArgument, "%s: %s: %s is NULL but vertex_count is %u", kCreate, kHost,
                        missing, d.vertex_count);
    }
    if (d.index_count > 0 && !d.indices)
        return fail(log, Result::InvalidArgument, "%s: %s: indices is NULL but index_count is %u", kCreate, kHost,
                    d.index_count);
    if (d.material_range_count > 0 && !d.material_ranges)
        return fail(log, Result::InvalidArgument, "%s: %s: material_ranges is NULL but material_range_count is %u",
                    kCreate, kHost, d.material_range_count);
    if (d.clip_count > 0 && !d.clips)
        return fail(log, Result::InvalidArgument, "%s: %s: clips is NULL but clip_count is %u", kCreate, kHost,
                    d.clip_count);
    for (uint32_t c = 0; c < d.clip_count; ++c)
        if (d.clips[c].key_count > 0 && !d.clips[c].keys)
            return fail(log, Result::InvalidArgument, "%s: %s: clip %u keys is NULL but key_count is %u", kCreate,
                        kHost, c, d.clips[c].key_count);
    return Result::Ok;
}

// 10 floats -> Transform. A finite quaternion is normalized; false for a zero one
// (non-finite values are left for validateAsset to report).
bool readTransform(const float* trs, Transform& out) {
    out.translation = Vec3(trs[0], trs[1], trs[2]);
    out.rotation = Quat(trs[6], trs[3], trs[4], trs[5]);
    out.scale = Vec3(trs[7], trs[8], trs[9]);
    if (!isFinite(out.rotation)) return true;
    const float len = glm::length(out.rotation);
    if (!(len > 0.0f)) return false;
    out.rotation = out.rotation / len;
    return true;
}

Result fillSkeleton(const mlod_asset_create_desc& d, const Logger& log, Asset& a) {
    Skeleton& s = a.skeleton;
    for (uint32_t j = 0; j < d.joint_count; ++j) {
        Transform local;
        if (!readTransform(d.bind_pose + static_cast<size_t>(j) * 10, local))
            return fail(log, Result::InvalidData, "%s: joint %u has a zero-length bind rotation quaternion", kHost, j);
        char fallback[32];
        const char* name = d.joint_names ? d.joint_names[j] : nullptr;
        if (!name) {
            std::snprintf(fallback, sizeof(fallback), "joint_%u", j);
            name = fallback;
        }
        Mat4 inverse_bind(1.0f);
        if (d.inverse_bind_matrices) {
            const float* m = d.inverse_bind_matrices + static_cast<size_t>(j) * 16;
            for (int c = 0; c < 4; ++c)
                for (int row = 0; row < 4; ++row) inverse_bind[c][row] = m[c * 4 + row];
        }
        s.addJoint(name, d.joint_parents[j], local, inverse_bind);
    }
    // The parents must be checked before they are followed to compute bind matrices.
    const Result r = validateAsset(a, kHost, log);
    if (!ok(r) || d.inverse_bind_matrices) return r;
    Array<Mat4> model(d.joint_count, Mat4(1.0f), a.resource);
    bindModelMatrices(s, model.data());
    for (uint32_t j = 0; j < d.joint_count; ++j) s.inverse_bind[j] = glm::inverse(model[j]);
    return Result::Ok;
}

void fillMesh(const mlod_asset_create_desc& d, Asset& a) {
    SkinnedMesh& m = a.mesh;
    m.resizeVertices(d.vertex_count, d.normals != nullptr, d.uv0 != nullptr);
    const uint32_t k = d.influences_per_vertex;
    for (uint32_t v = 0; v < d.vertex_count; ++v) {
        m.positions[v] = Vec3(d.positions[v * 3 + 0], d.positions[v * 3 + 1], d.positions[v * 3 + 2]);
        if (d.normals) m.normals[v] = Vec3(d.normals[v * 3 + 0], d.normals[v * 3 + 1], d.normals[v * 3 + 2]);
        if (d.uv0) m.uv0[v] = Vec2(d.uv0[v * 2 + 0], d.uv0[v * 2 + 1]);
        for (uint32_t s = 0; s < k; ++s) {
            m.joints[static_cast<size_t>(v) * kMaxInfluences + s] = d.joints[static_cast<size_t>(v) * k + s];
            m.weights[static_cast<size_t>(v) * kMaxInfluences + s] = d.weights[static_cast<size_t>(v) * k + s];
        }
    }
    if (d.index_count > 0) m.indices.assign(d.indices, d.indices + d.index_count);
    for (uint32_t i = 0; i < d.material_range_count; ++i) {
        const mlod_material_range& r = d.material_ranges[i];
        m.materials.push_back(MaterialRange{r.first_triangle, r.triangle_count, r.material});
    }
}

Result fillClips(const mlod_asset_create_desc& d, const Logger& log, Asset& a) {
    const size_t joints = d.joint_count;
    for (uint32_t c = 0; c < d.clip_count; ++c) {
        const mlod_clip_data& in = d.clips[c];
        Clip& clip = a.clips.emplace_back(a.resource);
        clip.name = in.name ? in.name : "";
        clip.key_count = in.key_count;
        clip.sample_rate = in.sample_rate;
        clip.first_key_time = in.first_key_time;
        clip.duration = in.duration;
        if (clip.duration == 0.0f && in.key_count > 0 && in.sample_rate > 0.0f) clip.duration = clip.keyTime(in.key_count - 1);
        clip.keys.resize(static_cast<size_t>(in.key_count) * joints);
        for (size_t i = 0; i < clip.keys.size(); ++i)
            if (!readTransform(in.keys + i * 10, clip.keys[i]))
                return fail(log, Result::InvalidData, "%s: clip %u ('%s') key %zu of joint %zu has a zero-length rotation",
                            kHost, c, clip.name.c_str(), i / joints, i % joints);
    }
    return Result::Ok;
}

Result createInto(const mlod_asset_create_desc& d, mlod_asset** out_asset, const Logger& caller_log) {
    Result r = checkRequiredArrays(d, caller_log);
    if (!ok(r)) return r;
    mlod_allocator allocator{};
    if (!resolveAllocator(d.allocator, caller_log, kCreate, allocator)) return Result::InvalidArgument;
    AssetGuard handle(newAsset(allocator, d.logger));
    if (!handle.get()) return fail(caller_log, Result::OutOfMemory, "%s: out of memory for the asset", kCreate);
    Asset& a = handle.get()->asset;
    const Logger& log = handle.get()->log;

    r = fillSkeleton(d, log, a);
    if (!ok(r)) return r;
    fillMesh(d, a);
    r = normalizeInfluences(a.mesh, d.joint_count, kHost, log, &a.source.renormalized_vertices);
    if (!ok(r)) return r;
    r = fillClips(d, log, a);
    if (!ok(r)) return r;
    a.source.vertices = d.vertex_count;
    a.source.triangles = d.index_count / 3;
    a.source.mesh_primitives = d.vertex_count > 0 ? 1 : 0;
    r = validateAsset(a, kHost, log);
    if (!ok(r)) return r;
    *out_asset = handle.release();
    return Result::Ok;
}

}  // namespace
}  // namespace mlod::capi

extern "C" {

MLOD_API mlod_result MLOD_CALL mlod_asset_create(const mlod_asset_create_desc* desc, uint32_t header_version,
                                                 mlod_asset** out_asset) {
    using namespace mlod;
    using namespace mlod::capi;
    if (!desc || !out_asset) return MLOD_ERROR_INVALID_ARGUMENT;  // no desc, so no logger to tell
    if (!sameMajorVersion(header_version)) return MLOD_ERROR_VERSION_MISMATCH;  // layout unknown
    mlod_logger host_logger{};
    readPrefixField(desc, desc->struct_size, offsetof(mlod_asset_create_desc, logger), host_logger);
    const Logger log = coreLogger(&host_logger);
    return guarded(log, kCreate, [&]() -> Result {
        mlod_asset_create_desc d;
        const Result read = readDesc(log, kCreate, "desc", desc, MLOD_PREFIX_END(mlod_asset_create_desc, bind_pose), d);
        if (!ok(read)) return read;
        const Result v = checkHeaderVersion(header_version, log, kCreate);
        if (!ok(v)) return v;
        return createInto(d, out_asset, log);
    });
}

}  // extern "C"
