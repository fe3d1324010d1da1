#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mlod/core/model.hpp"

namespace mlod {

uint32_t Skeleton::addJoint(const char* name, int32_t parent, const Transform& local, const Mat4& inverse_bind_matrix) {
    names.emplace_back(name ? name : "");
    parents.push_back(parent);
    bind_local.push_back(local);
    inverse_bind.push_back(inverse_bind_matrix);
    rotation_range.push_back(Vec3(kPi));
    return jointCount() - 1;
}

void SkinnedMesh::resizeVertices(uint32_t count, bool with_normals, bool with_uv0) {
    positions.resize(count);
    normals.resize(with_normals ? count : 0);
    uv0.resize(with_uv0 ? count : 0);
    joints.assign(static_cast<size_t>(count) * kMaxInfluences, 0);
    weights.assign(static_cast<size_t>(count) * kMaxInfluences, 0.0f);
}

int32_t Asset::findClip(const char* name) const noexcept {
    if (!name) return -1;
    for (size_t i = 0; i < clips.size(); ++i)
        if (clips[i].name == name) return static_cast<int32_t>(i);
    return -1;
}

void clearAsset(Asset& a) {
    a.source_path.clear();
    a.skeleton.names.clear();
    a.skeleton.parents.clear();
    a.skeleton.bind_local.clear();
    a.skeleton.inverse_bind.clear();
    a.skeleton.rotation_range.clear();
    a.mesh.resizeVertices(0, false, false);
    a.mesh.indices.clear();
    a.mesh.materials.clear();
    a.mesh.max_influences = 0;
    a.clips.clear();
    a.source = SourceStats{};
    a.material_names.clear();
    a.source_joint_nodes.clear();
    a.source_joint_named.clear();
    a.source_mesh_nodes.clear();
    a.unit_metres = 1.0f;
}


void bindModelMatrices(const Skeleton& skeleton, Mat4* out) {
    for (uint32_t j = 0; j < skeleton.jointCount(); ++j) {
        const Mat4 local = toMatrix(skeleton.bind_local[j]);
        const int32_t p = skeleton.parents[j];
        out[j] = p == kNoParent ? local : out[p] * local;
    }
}

Result normalizeInfluences(SkinnedMesh& mesh, uint32_t joint_count, const char* context,
                           const Logger& log, uint32_t* renormalized) {
    uint32_t off_count = 0;
    uint32_t widest = 0;
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        uint16_t* joints = &mesh.joints[static_cast<size_t>(v) * kMaxInfluences];
        float* weights = &mesh.weights[static_cast<size_t>(v) * kMaxInfluences];
        // Merge duplicates and drop zero slots.
        uint16_t merged_joints[kMaxInfluences];
        float merged_weights[kMaxInfluences];
        uint32_t n = 0;
        float sum = 0.0f;
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            const float w = weights[s];
            if (!isFinite(w))
                return fail(log, Result::InvalidData, "%s: vertex %u has a non-finite weight", context, v);
            if (w < 0.0f)
                return fail(log, Result::InvalidData, "%s: vertex %u has a negative weight (%g)", context, v, w);
            if (w == 0.0f) continue;
            if (joints[s] >= joint_count)
                return fail(log, Result::InvalidData, "%s: vertex %u uses joint %u but the skin has %u joints",
                            context, v, joints[s], joint_count);
            uint32_t k = 0;
            while (k < n && merged_joints[k] != joints[s]) ++k;
            if (k == n) {
                merged_joints[n] = joints[s];
                merged_weights[n++] = w;
            } else {
                merged_weights[k] += w;
            }
            sum += w;
        }
        if (n == 0 || !(sum > 0.0f))
            return fail(log, Result::InvalidData, "%s: vertex %u has all-zero weights", context, v);
        if (!isFinite(sum))  // each weight finite, their sum not: 1 / sum would zero them all
            return fail(log, Result::InvalidData, "%s: vertex %u has weights too large to sum", context, v);
        if (std::fabs(sum - 1.0f) > 1e-3f) ++off_count;
        // Insertion sort: largest weight first, ties by joint index (deterministic).
        for (uint32_t i = 1; i < n; ++i) {
            for (uint32_t k = i; k > 0; --k) {
                const bool before = merged_weights[k] > merged_weights[k - 1] ||
                                    (merged_weights[k] == merged_weights[k - 1] && merged_joints[k] < merged_joints[k - 1]);
                if (!before) break;
                std::swap(merged_weights[k], merged_weights[k - 1]);
                std::swap(merged_joints[k], merged_joints[k - 1]);
            }
        }
        const float inv = 1.0f / sum;
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            joints[s] = s < n ? merged_joints[s] : 0;
            weights[s] = s < n ? merged_weights[s] * inv : 0.0f;
        }
        widest = std::max(widest, n);
    }
    mesh.max_influences = widest;
    if (renormalized) *renormalized = off_count;
    return Result::Ok;
}

namespace {

Result validateSkeleton(const Skeleton& s, const char* context, const Logger& log) {
    const uint32_t n = s.jointCount();
    if (n == 0) return fail(log, Result::InvalidData, "%s: the skeleton has no joints", context);
    if (n > 65535) return fail(log, Result::Unsupported, "%s: %u joints (at most 65535)", context, n);
    if (s.names.size() != n || s.bind_local.size() != n || s.inverse_bind.size() != n || s.rotation_range.size() != n)
        return fail(log, Result::InvalidData, "%s: skeleton arrays disagree on the joint count", context);
    for (uint32_t j = 0; j < n; ++j) {
        const int32_t p = s.parents[j];
        if (p != kNoParent && (p < 0 || static_cast<uint32_t>(p) >= j))
            return fail(log, Result::InvalidData,
                        "%s: joint %u ('%s') has parent %d: joints must form a tree listed parents first",
                        context, j, s.names[j].c_str(), p);
        if (!isFinite(s.bind_local[j]) || !isFinite(s.inverse_bind[j]))
            return fail(log, Result::InvalidData, "%s: joint %u ('%s') has a non-finite bind transform", context, j,
                        s.names[j].c_str());
        const Vec3 r = s.rotation_range[j];
        if (!isFinite(r) || r.x <= 0.0f || r.y <= 0.0f || r.z <= 0.0f)
            return fail(log, Result::InvalidData, "%s: joint %u has a rotation range that is not positive", context, j);
    }
    return Result::Ok;
}

Result validateMesh(const SkinnedMesh& m, uint32_t joint_count, const char* context, const Logger& log) {
    const uint32_t nv = m.vertexCount();
    const size_t slots = static_cast<size_t>(nv) * kMaxInfluences;
    if ((!m.normals.empty() && m.normals.size() != nv) || (!m.uv0.empty() && m.uv0.size() != nv) ||
        m.joints.size() != slots || m.weights.size() != slots)
        return fail(log, Result::InvalidData, "%s: mesh attribute arrays disagree on the vertex count", context);
    if (m.indices.size() % 3 != 0)
        return fail(log, Result::InvalidData, "%s: index count %zu is not a multiple of 3", context, m.indices.size());
    for (size_t i = 0; i < m.indices.size(); ++i)
        if (m.indices[i] >= nv)
            return fail(log, Result::InvalidData, "%s: index %zu is %u, at or past the vertex count %u", context, i,
                        m.indices[i], nv);
    for (uint32_t v = 0; v < nv; ++v) {
        if (!isFinite(m.positions[v]))
            return fail(log, Result::InvalidData, "%s: vertex %u has a non-finite position", context, v);
        if (!m.normals.empty() && !isFinite(m.normals[v]))
            return fail(log, Result::InvalidData, "%s: vertex %u has a non-finite normal", context, v);
        if (!m.uv0.empty() && !(isFinite(m.uv0[v].x) && isFinite(m.uv0[v].y)))
            return fail(log, Result::InvalidData, "%s: vertex %u has a non-finite texture coordinate", context, v);
        float sum = 0.0f;
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            const float w = m.weights[static_cast<size_t>(v) * kMaxInfluences + s];
            const uint16_t j = m.joints[static_cast<size_t>(v) * kMaxInfluences + s];
            if (!isFinite(w) || w < 0.0f)
                return fail(log, Result::InvalidData, "%s: vertex %u has a negative or non-finite weight", context, v);
            // skinMesh stops at the first zero slot: the order is an invariant, not a nicety.
            if (s > 0 && w > m.weights[static_cast<size_t>(v) * kMaxInfluences + s - 1])
                return fail(log, Result::InvalidData, "%s: vertex %u has influences that are not sorted (largest first)",
                            context, v);
            if (j >= joint_count)
                return fail(log, Result::InvalidData, "%s: vertex %u uses joint %u but there are %u joints", context, v,
                            j, joint_count);
            sum += w;
        }
        if (std::fabs(sum - 1.0f) > 1e-4f)
            return fail(log, Result::InvalidData, "%s: vertex %u weights sum to %g, not 1", context, v, sum);
    }
    uint32_t next = 0;
    for (const MaterialRange& r : m.materials) {
        if (r.first_triangle != next || r.triangle_count > m.triangleCount() - next)
            return fail(log, Result::InvalidData, "%s: material ranges do not tile the triangle list", context);
        next += r.triangle_count;
    }
    if (!m.materials.empty() && next != m.triangleCount())
        return fail(log, Result::InvalidData, "%s: material ranges do not cover every triangle", context);
    return Result::Ok;
}

Result validateClip(const Clip& c, uint32_t joint_count, const char* context, const Logger& log) {
    if (c.key_count == 0) return fail(log, Result::InvalidData, "%s: clip '%s' has no keys", context, c.name.c_str());
    if (!isFinite(c.sample_rate) || c.sample_rate <= 0.0f || !isFinite(c.duration) || c.duration < 0.0f ||
        !isFinite(c.first_key_time) || c.first_key_time < 0.0f)
        return fail(log, Result::InvalidData, "%s: clip '%s' has an invalid rate, duration or start", context,
                    c.name.c_str());
    if (c.keys.size() != static_cast<size_t>(c.key_count) * joint_count)
        return fail(log, Result::InvalidData, "%s: clip '%s' holds %zu keys, expected %u x %u", context,
                    c.name.c_str(), c.keys.size(), c.key_count, joint_count);
    const float last = c.keyTime(c.key_count - 1);
    if (last > c.duration * 1.0001f + 1e-4f)
        return fail(log, Result::InvalidData, "%s: clip '%s' has keys past its duration", context, c.name.c_str());
    for (size_t i = 0; i < c.keys.size(); ++i)
        if (!isFinite(c.keys[i]))
            return fail(log, Result::InvalidData, "%s: clip '%s' key %zu of joint %zu is not finite", context,
                        c.name.c_str(), i / joint_count, i % joint_count);
    return Result::Ok;
}

// The caps of `limits` (the importers check them earlier, before allocating; this covers
// host data and whatever an importer could not know in advance).
Result validateLimits(const Asset& a, const char* context, const Logger& log, const InputLimits& limits) {
    const uint32_t joints = a.skeleton.jointCount();
    Result r = checkLimit(log, context, "joints", joints, limits.max_joints, "max_joints");
    if (ok(r))
        r = checkLimit(log, context, "joints in one chain", chainDepth(a.skeleton.parents.data(), joints),
                       limits.max_chain_depth, "max_chain_depth");
    if (ok(r)) r = checkLimit(log, context, "vertices", a.mesh.vertexCount(), limits.max_vertices, "max_vertices");
    if (ok(r))
        r = checkLimit(log, context, "triangles", a.mesh.triangleCount(), limits.max_triangles, "max_triangles");
    for (const Clip& c : a.clips) {
        if (!ok(r)) break;
        char what[160];
        std::snprintf(what, sizeof what, "keys in clip '%s'", c.name.c_str());
        r = checkLimit(log, context, what, c.key_count, limits.max_clip_keys, "max_clip_keys");
        std::snprintf(what, sizeof what, "seconds of clip '%s'", c.name.c_str());
        if (ok(r)) r = checkLimit(log, context, what, c.duration, limits.max_clip_seconds, "max_clip_seconds");
        std::snprintf(what, sizeof what, "keys per second in clip '%s'", c.name.c_str());
        if (ok(r)) r = checkLimit(log, context, what, c.sample_rate, limits.max_sample_rate, "max_sample_rate");
    }
    return r;
}

}  // namespace

Result validateAsset(const Asset& asset, const char* context, const Logger& log, const InputLimits& limits) {
    Result r = validateSkeleton(asset.skeleton, context, log);
    if (!ok(r)) return r;
    r = validateMesh(asset.mesh, asset.skeleton.jointCount(), context, log);
    if (!ok(r)) return r;
    for (const Clip& c : asset.clips) {
        r = validateClip(c, asset.skeleton.jointCount(), context, log);
        if (!ok(r)) return r;
    }
    return validateLimits(asset, context, log, limits);
}

}  // namespace mlod
