#include "mlod/core/pose.hpp"

#include <cmath>

namespace mlod {

void sampleClip(const Clip& clip, uint32_t joint_count, float time, bool loop, Transform* out) noexcept {
    const uint32_t n = clip.key_count;
    if (n == 0) return;
    if (loop && clip.duration > 0.0f) {
        time = std::fmod(time, clip.duration);
        if (time < 0.0f) time += clip.duration;
    }
    const float u = (time - clip.first_key_time) * clip.sample_rate;
    if (!(u > 0.0f) || n == 1) {  // also catches NaN
        for (uint32_t j = 0; j < joint_count; ++j) out[j] = clip.key(0, j, joint_count);
        return;
    }
    const uint32_t k0 = u >= static_cast<float>(n - 1) ? n - 1 : static_cast<uint32_t>(u);
    if (k0 == n - 1) {
        for (uint32_t j = 0; j < joint_count; ++j) out[j] = clip.key(n - 1, j, joint_count);
        return;
    }
    const float f = u - static_cast<float>(k0);
    for (uint32_t j = 0; j < joint_count; ++j) {
        const Transform& a = clip.key(k0, j, joint_count);
        const Transform& b = clip.key(k0 + 1, j, joint_count);
        Transform& o = out[j];
        o.translation = glm::mix(a.translation, b.translation, f);
        o.scale = glm::mix(a.scale, b.scale, f);
        Quat qb = b.rotation;
        if (glm::dot(a.rotation, qb) < 0.0f) qb = -qb;
        o.rotation = glm::normalize(glm::slerp(a.rotation, qb, f));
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
