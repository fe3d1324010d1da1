#include "mlod/core/pose.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace mlod {

ClipSamplePoint clipSamplePoint(const Clip& clip, float time, bool loop) noexcept {
    ClipSamplePoint p;
    const uint32_t n = clip.key_count;
    if (n <= 1) return p;
    if (loop && clip.duration > 0.0f) {
        time = std::fmod(time, clip.duration);
        if (time < 0.0f) time += clip.duration;
    }
    float u = (time - clip.first_key_time) * clip.sample_rate;
    // keyTime(k) * rate comes back as k only up to rounding: snap it, so key times return keys exactly.
    const float whole = std::nearbyint(u);
    if (std::fabs(u - whole) <= 4.0f * FLT_EPSILON * std::max(1.0f, std::fabs(whole))) u = whole;
    if (!(u > 0.0f)) return p;  // also catches NaN
    if (u >= static_cast<float>(n - 1)) {
        p.k0 = n - 1;
        return p;
    }
    p.k0 = static_cast<uint32_t>(u);
    p.f = u - static_cast<float>(p.k0);
    return p;
}

void sampleClip(const Clip& clip, uint32_t joint_count, float time, bool loop, Transform* out) noexcept {
    if (clip.key_count == 0) return;
    const ClipSamplePoint p = clipSamplePoint(clip, time, loop);
    if (p.f == 0.0f) {  // on a key (or held at an end): the key itself, bit for bit
        for (uint32_t j = 0; j < joint_count; ++j) out[j] = clip.key(p.k0, j, joint_count);
        return;
    }
    for (uint32_t j = 0; j < joint_count; ++j) {
        const Transform& a = clip.key(p.k0, j, joint_count);
        const Transform& b = clip.key(p.k0 + 1, j, joint_count);
        Transform& o = out[j];
        o.translation = glm::mix(a.translation, b.translation, p.f);
        o.scale = glm::mix(a.scale, b.scale, p.f);
        Quat qb = b.rotation;
        if (glm::dot(a.rotation, qb) < 0.0f) qb = -qb;
        o.rotation = glm::normalize(glm::slerp(a.rotation, qb, p.f));
    }
}

void localToModel(const Skeleton& skeleton, const Transform* locals, Mat4* out_model) noexcept {
    for (uint32_t j = 0; j < skeleton.jointCount(); ++j) {
        const Mat4 local = toMatrix(locals[j]);
        const int32_t p = skeleton.parents[j];
        out_model[j] = p == kNoParent ? local : out_model[p] * local;
    }
}

void skinningPalette(const Skeleton& skeleton, const Mat4* model, Mat4* out_palette) noexcept {
    for (uint32_t j = 0; j < skeleton.jointCount(); ++j) out_palette[j] = model[j] * skeleton.inverse_bind[j];
}

void skinMesh(const SkinnedMesh& mesh, const Mat4* palette, Vec3* out_positions, Vec3* out_normals) noexcept {
    const bool normals = out_normals && mesh.hasNormals();
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        const size_t base = static_cast<size_t>(v) * kMaxInfluences;
        Mat4 m(0.0f);
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            const float w = mesh.weights[base + s];
            if (w == 0.0f) break;  // influences are sorted, largest first
            m += palette[mesh.joints[base + s]] * w;
        }
        out_positions[v] = Vec3(m * Vec4(mesh.positions[v], 1.0f));
        if (normals) {
            const Vec3 n = glm::mat3(m) * mesh.normals[v];
            const float len = glm::length(n);
            out_normals[v] = len > 0.0f ? n / len : mesh.normals[v];
        }
    }
}

}  // namespace mlod
