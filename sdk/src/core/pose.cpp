#include "mlod/core/pose.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstddef>

#include "core/pose_palette.hpp"
#include "simd/pose_lanes.hpp"

namespace mlod {

namespace {

namespace lanes = simd::pose_lanes;
static_assert(sizeof(Transform) == lanes::kTransformFloats * sizeof(float) &&
                  offsetof(Transform, translation) == lanes::kTranslation * sizeof(float) &&
                  offsetof(Transform, rotation) == lanes::kRotation * sizeof(float) &&
                  offsetof(Transform, scale) == lanes::kScale * sizeof(float) && sizeof(Mat4) == 16 * sizeof(float),
              "pose_lanes.hpp reads Transforms and Mat4s as plain floats");

const float* floats(const Transform& t) noexcept { return reinterpret_cast<const float*>(&t); }

}  // namespace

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

void toMatrices4(const Transform* const t[4], Mat4 out[4]) noexcept {
    // glm::mat4_cast, then each column times its scale (toMatrix), with the lanes as the
    // inner index so every statement is one 4-wide operation.
    float qx[4], qy[4], qz[4], qw[4], sx[4], sy[4], sz[4];
    for (int i = 0; i < 4; ++i) {
        qx[i] = t[i]->rotation.x, qy[i] = t[i]->rotation.y, qz[i] = t[i]->rotation.z, qw[i] = t[i]->rotation.w;
        sx[i] = t[i]->scale.x, sy[i] = t[i]->scale.y, sz[i] = t[i]->scale.z;
    }
    float m[12][4];  // columns 0..2, rows x y z w
    for (int i = 0; i < 4; ++i) {
        const float qxx = qx[i] * qx[i], qyy = qy[i] * qy[i], qzz = qz[i] * qz[i];
        const float qxz = qx[i] * qz[i], qxy = qx[i] * qy[i], qyz = qy[i] * qz[i];
        const float qwx = qw[i] * qx[i], qwy = qw[i] * qy[i], qwz = qw[i] * qz[i];
        m[0][i] = (1.0f - 2.0f * (qyy + qzz)) * sx[i];
        m[1][i] = (2.0f * (qxy + qwz)) * sx[i];
        m[2][i] = (2.0f * (qxz - qwy)) * sx[i];
        m[3][i] = 0.0f * sx[i];
        m[4][i] = (2.0f * (qxy - qwz)) * sy[i];
        m[5][i] = (1.0f - 2.0f * (qxx + qzz)) * sy[i];
        m[6][i] = (2.0f * (qyz + qwx)) * sy[i];
        m[7][i] = 0.0f * sy[i];
        m[8][i] = (2.0f * (qxz + qwy)) * sz[i];
        m[9][i] = (2.0f * (qyz - qwx)) * sz[i];
        m[10][i] = (1.0f - 2.0f * (qxx + qyy)) * sz[i];
        m[11][i] = 0.0f * sz[i];
    }
    for (int i = 0; i < 4; ++i) {
        float* o = &out[i][0][0];
        for (int e = 0; e < 12; ++e) o[e] = m[e][i];
        o[12] = t[i]->translation.x, o[13] = t[i]->translation.y, o[14] = t[i]->translation.z, o[15] = 1.0f;
    }
}

Mat4 mul4(const Mat4& a, const Mat4& b) noexcept {
    Mat4 r;
    lanes::mul4(&a[0][0], &b[0][0], &r[0][0]);
    return r;
}

void localToModel(const Skeleton& skeleton, const Transform* locals, Mat4* out_model) noexcept {
    const uint32_t n = skeleton.jointCount();
    for (uint32_t j0 = 0; j0 < n; j0 += 4) {
        const uint32_t count = n - j0 < 4 ? n - j0 : 4;
        const float* trs[4];
        const float* parent[4];
        float* out[4];
        for (uint32_t i = 0; i < 4; ++i) {
            const uint32_t j = j0 + (i < count ? i : 0);
            const int32_t p = skeleton.parents[j];
            trs[i] = floats(locals[j]);
            parent[i] = p == kNoParent ? nullptr : &out_model[p][0][0];
            out[i] = &out_model[j][0][0];
        }
        simd::pose_lanes::localToModel4(trs, parent, out, count);
    }
}

void skinningPaletteWith(const simd::PoseProducts& products, const Skeleton& skeleton, const Mat4* model,
                         Mat4* out_palette) noexcept {
    if (skeleton.jointCount() == 0) return;
    products.palette(&model[0][0][0], &skeleton.inverse_bind[0][0][0], nullptr, skeleton.jointCount(),
                     &out_palette[0][0][0]);
}

void skinningPalette(const Skeleton& skeleton, const Mat4* model, Mat4* out_palette) noexcept {
    // The best ISA's products (simd/pose/pose_products.hpp): mul4's bits on every ISA.
    skinningPaletteWith(simd::bestPoseProducts(), skeleton, model, out_palette);
}

void skinVertex(const SkinnedMesh& mesh, uint32_t v, const Mat4* palette, Vec3* out_position, Vec3* out_normal,
                bool unit_normal) noexcept {
    const size_t base = static_cast<size_t>(v) * kMaxInfluences;
    Mat4 m(0.0f);
    for (uint32_t s = 0; s < kMaxInfluences; ++s) {
        const float w = mesh.weights[base + s];
        if (w == 0.0f) break;  // influences are sorted, largest first
        m += palette[mesh.joints[base + s]] * w;
    }
    *out_position = Vec3(m * Vec4(mesh.positions[v], 1.0f));
    if (!out_normal) return;
    const Vec3 n = glm::mat3(m) * mesh.normals[v];
    if (!unit_normal) {
        *out_normal = n;
        return;
    }
    const float len = glm::length(n);
    *out_normal = len > 0.0f ? n / len : mesh.normals[v];
}

void skinMesh(const SkinnedMesh& mesh, const Mat4* palette, Vec3* out_positions, Vec3* out_normals) noexcept {
    const bool normals = out_normals && mesh.hasNormals();
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v)
        skinVertex(mesh, v, palette, &out_positions[v], normals ? &out_normals[v] : nullptr);
}

}  // namespace mlod
