#include "mesh/pose_quadrics.hpp"

#include <algorithm>
#include <cmath>

#include "mlod/core/pose.hpp"

namespace mlod {

void samplePosePalettes(const Asset& asset, uint32_t pose_samples, Array<Mat4>& out_palettes) {
    const uint32_t joint_count = asset.skeleton.jointCount();
    const uint32_t clip_count = static_cast<uint32_t>(asset.clips.size());
    const uint32_t pose_count = 1 + (clip_count ? pose_samples : 0);  // pose_samples 0: the bind pose only
    out_palettes.assign(static_cast<size_t>(pose_count) * joint_count, Mat4(1.0f));
    // Poses: sample s goes to clip s % clip_count, spread evenly over that clip's duration.
    std::vector<Transform> locals(joint_count);
    std::vector<Mat4> model(joint_count);
    for (uint32_t s = 0; s + 1 < pose_count; ++s) {
        const Clip& clip = asset.clips[s % clip_count];
        const uint32_t per_clip = (pose_samples + clip_count - 1 - s % clip_count) / clip_count;
        const float time = clip.duration * (static_cast<float>(s / clip_count) + 0.5f) / static_cast<float>(per_clip);
        sampleClip(clip, joint_count, time, false, locals.data());
        localToModel(asset.skeleton, locals.data(), model.data());
        skinningPalette(asset.skeleton, model.data(), &out_palettes[static_cast<size_t>(s + 1) * joint_count]);
    }
}

void PoseQuadrics::init(const Asset& asset, const BindGraphMesh& bgm, const Array<Mat4>& palettes,
                        uint32_t node_capacity) {
    const SkinnedMesh& mesh = asset.mesh;
    joint_count_ = asset.skeleton.jointCount();
    pose_count_ = joint_count_ ? static_cast<uint32_t>(palettes.size() / joint_count_) : 1;
    palettes_ = palettes.data();

    // Normalized coordinates keep float quadrics well conditioned.
    Vec3 lo(INFINITY), hi(-INFINITY);
    for (const Vec3& p : bgm.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    center_ = (lo + hi) * 0.5f;
    const float diag = glm::length(hi - lo);
    inv_scale_ = diag > 0.0f ? 1.0f / diag : 1.0f;

    // Room for every node, zeroed for the source ones only (addMergedNode writes the rest).
    quadrics_.reserve(static_cast<size_t>(node_capacity) * pose_count_ * kTerms);
    quadrics_.assign(static_cast<size_t>(bgm.weldedCount()) * pose_count_ * kTerms, 0.0f);
    std::vector<Vec3> skinned(mesh.vertexCount());
    for (uint32_t p = 0; p < pose_count_; ++p) {
        if (p == 0) {
            skinned.assign(mesh.positions.begin(), mesh.positions.end());
        } else {
            skinMesh(mesh, &palettes_[static_cast<size_t>(p) * joint_count_], skinned.data(), nullptr);
        }
        for (Vec3& v : skinned) v = (v - center_) * inv_scale_;  // once per vertex, not per corner
        for (uint32_t t = 0; t < bgm.triangleCount(); ++t) {
            const uint32_t* w = &bgm.welded_indices[static_cast<size_t>(t) * 3];
            if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;
            const Vec3& q0 = skinned[mesh.indices[t * 3]];
            const Vec3& q1 = skinned[mesh.indices[t * 3 + 1]];
            const Vec3& q2 = skinned[mesh.indices[t * 3 + 2]];
            const Vec3 cr = glm::cross(q1 - q0, q2 - q0);
            const float len = glm::length(cr);
            if (!(len > 0.0f)) continue;
            const Vec3 n = cr / len;
            const float d = -glm::dot(n, q0);
            const float area = 0.5f * len;
            const float terms[kTerms] = {n.x * n.x, n.x * n.y, n.x * n.z, n.y * n.y, n.y * n.z,
                                         n.z * n.z, n.x * d,   n.y * d,   n.z * d,   d * d};
            for (uint32_t i = 0; i < 3; ++i) {
                float* dst = quadric(w[i], p);
                for (uint32_t k = 0; k < kTerms; ++k) dst[k] += area * terms[k];
            }
        }
    }
}

void PoseQuadrics::addMergedNode(uint32_t node, const uint32_t* merged, uint32_t n) {
    const size_t need = (static_cast<size_t>(node) + 1) * pose_count_ * kTerms;
    if (quadrics_.size() < need) quadrics_.resize(need);
    for (uint32_t p = 0; p < pose_count_; ++p) {
        float* dst = quadric(node, p);
        const float* q0 = quadric(merged[0], p);
        for (uint32_t k = 0; k < kTerms; ++k) dst[k] = q0[k];
        for (uint32_t m = 1; m < n; ++m) {
            const float* q = quadric(merged[m], p);
            for (uint32_t k = 0; k < kTerms; ++k) dst[k] += q[k];
        }
    }
}

void PoseQuadrics::absorb(uint32_t into, uint32_t from) {
    for (uint32_t p = 0; p < pose_count_; ++p) {
        float* dst = quadric(into, p);
        const float* q = quadric(from, p);
        for (uint32_t k = 0; k < kTerms; ++k) dst[k] += q[k];
    }
}

bool PoseQuadrics::bindOptimum(const uint32_t* nodes, uint32_t n, Vec3* out) const noexcept {
    double q[kTerms] = {};
    for (uint32_t m = 0; m < n; ++m) {
        const float* qm = quadric(nodes[m], 0);
        for (uint32_t k = 0; k < kTerms; ++k) q[k] += qm[k];
    }
    // A x = -b with A symmetric (a11 a12 a13 a22 a23 a33), by Cramer's rule.
    const double a11 = q[0], a12 = q[1], a13 = q[2], a22 = q[3], a23 = q[4], a33 = q[5];
    const double c11 = a22 * a33 - a23 * a23, c12 = a13 * a23 - a12 * a33, c13 = a12 * a23 - a13 * a22;
    const double det = a11 * c11 + a12 * c12 + a13 * c13;
    const double trace = a11 + a22 + a33;
    if (!(std::fabs(det) > 1e-3 * trace * trace * trace)) return false;  // flat or creased: no unique point
    const double c22 = a11 * a33 - a13 * a13, c23 = a12 * a13 - a11 * a23, c33 = a11 * a22 - a12 * a12;
    const double bx = -q[6], by = -q[7], bz = -q[8];
    const Vec3 x(static_cast<float>((c11 * bx + c12 * by + c13 * bz) / det),
                 static_cast<float>((c12 * bx + c22 * by + c23 * bz) / det),
                 static_cast<float>((c13 * bx + c23 * by + c33 * bz) / det));
    *out = x / inv_scale_ + center_;
    return isFinite(out->x) && isFinite(out->y) && isFinite(out->z);
}

double PoseQuadrics::mergeCost(const uint32_t* nodes, uint32_t n, const Vec3& bind_position, const uint16_t* joints,
                               const float* weights) const noexcept {
    double total = 0.0;
    const Vec4 x(bind_position, 1.0f);
    for (uint32_t p = 0; p < pose_count_; ++p) {
        Vec3 y;
        if (p == 0) {
            y = bind_position;
        } else {
            const Mat4* palette = &palettes_[static_cast<size_t>(p) * joint_count_];
            Vec4 acc(0.0f);
            for (uint32_t s = 0; s < kMaxInfluences && weights[s] > 0.0f; ++s) acc += (palette[joints[s]] * x) * weights[s];
            y = Vec3(acc);
        }
        const Vec3 v = (y - center_) * inv_scale_;
        double q[kTerms];
        const float* q0 = quadric(nodes[0], p);
        for (uint32_t k = 0; k < kTerms; ++k) q[k] = q0[k];
        for (uint32_t m = 1; m < n; ++m) {
            const float* qm = quadric(nodes[m], p);
            for (uint32_t k = 0; k < kTerms; ++k) q[k] += qm[k];
        }
        const double vx = v.x, vy = v.y, vz = v.z;
        total += q[0] * vx * vx + 2.0 * q[1] * vx * vy + 2.0 * q[2] * vx * vz + q[3] * vy * vy + 2.0 * q[4] * vy * vz +
                 q[5] * vz * vz + 2.0 * (q[6] * vx + q[7] * vy + q[8] * vz) + q[9];
    }
    return total > 0.0 ? total : 0.0;
}

}  // namespace mlod
