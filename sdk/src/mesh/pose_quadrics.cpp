#include "mesh/pose_quadrics.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mesh/pose_quadric_lanes.hpp"
#include "mlod/core/pose.hpp"

namespace mlod {

void samplePosePalettes(const Asset& asset, uint32_t pose_samples, Array<Mat4>& out_palettes) {
    const uint32_t joint_count = asset.skeleton.jointCount();
    const uint32_t clip_count = static_cast<uint32_t>(asset.clips.size());
    const uint32_t pose_count = 1 + (clip_count ? pose_samples : 0);  // pose_samples 0: the bind pose only
    out_palettes.assign(static_cast<size_t>(pose_count) * joint_count, Mat4(1.0f));
    std::vector<Transform> locals(joint_count);
    std::vector<Mat4> model(joint_count);
    // Pose 0: the skeleton's bind pose skinned, which is the stored bind shape only when the
    // inverse binds invert the bind pose; a file may store its bind shape scaled (inverse binds
    // that carry a scale, RobotExpressive's 1/100), and the errors must be in what is shown.
    if (joint_count) {
        localToModel(asset.skeleton, asset.skeleton.bind_local.data(), model.data());
        skinningPalette(asset.skeleton, model.data(), out_palettes.data());
    }
    // Poses: sample s goes to clip s % clip_count, spread evenly over that clip's duration.
    for (uint32_t s = 0; s + 1 < pose_count; ++s) {
        const Clip& clip = asset.clips[s % clip_count];
        const uint32_t per_clip = (pose_samples + clip_count - 1 - s % clip_count) / clip_count;
        const float time = clip.duration * (static_cast<float>(s / clip_count) + 0.5f) / static_cast<float>(per_clip);
        sampleClip(clip, joint_count, time, false, locals.data());
        localToModel(asset.skeleton, locals.data(), model.data());
        skinningPalette(asset.skeleton, model.data(), &out_palettes[static_cast<size_t>(s + 1) * joint_count]);
    }
}

namespace {

// One pose's summed quadric at normalized position (x, y, z), in double with one fixed
// operation order (the bind pose and every lane alike).
inline double evaluate(const double* q, double x, double y, double z) noexcept {
    return q[0] * x * x + 2.0 * q[1] * x * y + 2.0 * q[2] * x * z + q[3] * y * y + 2.0 * q[4] * y * z + q[5] * z * z +
           2.0 * (q[6] * x + q[7] * y + q[8] * z) + q[9];
}

// The uniform scale from the skinned bind pose back to the stored bind shape: the median over the
// joints of det(bind palette)^(-1/3) (1 for a bind shape stored as shown; a palette that only
// rotates and moves has det 1). Within 0.1% of 1 it is 1, so such files build as before.
float storedShapeScale(const Array<Mat4>& palettes, uint32_t joints) {
    if (joints == 0 || palettes.size() < joints) return 1.0f;
    std::vector<float> scales;
    for (uint32_t j = 0; j < joints; ++j) {
        const double det = std::fabs(static_cast<double>(glm::determinant(glm::mat3(palettes[j]))));
        if (det > 0.0 && std::isfinite(det)) scales.push_back(static_cast<float>(std::cbrt(1.0 / det)));
    }
    if (scales.empty()) return 1.0f;
    std::nth_element(scales.begin(), scales.begin() + static_cast<std::ptrdiff_t>(scales.size() / 2), scales.end());
    const float s = scales[scales.size() / 2];
    return std::fabs(s - 1.0f) <= 1e-3f ? 1.0f : s;
}

}  // namespace

void PoseQuadrics::init(const Asset& asset, const BindGraphMesh& bgm, const Array<Mat4>& palettes,
                        uint32_t node_capacity, size_t vertex_capacity) {
    const SkinnedMesh& mesh = asset.mesh;
    joint_count_ = asset.skeleton.jointCount();
    pose_count_ = joint_count_ ? static_cast<uint32_t>(palettes.size() / joint_count_) : 1;
    blocks_ = (pose_count_ - 1 + kLanes - 1) / kLanes;
    kernels_ = &poseLaneKernels();
    node_stride_ = kBindStride + blocks_ * kBlockFloats;

    // Normalized coordinates keep float quadrics well conditioned.
    Vec3 lo(INFINITY), hi(-INFINITY);
    for (const Vec3& p : bgm.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    center_ = (lo + hi) * 0.5f;
    const float diag = glm::length(hi - lo);
    inv_scale_ = diag > 0.0f ? 1.0f / diag : 1.0f;

    // The bind pose's quadric reads the shape as stored, the sampled poses as skinned. A file may
    // store its bind shape scaled (inverse binds carrying the scale back: RobotExpressive's class),
    // and then one side would outweigh the other by the scale squared (a x100 file built from its
    // bind pose alone): the sampled poses are scaled back into the stored units.
    const float stored_scale = storedShapeScale(palettes, joint_count_);
    const Mat4 to_stored = glm::scale(Mat4(1.0f), Vec3(stored_scale));

    // Sampled poses' matrices side by side; padded lanes take the identity (finite positions
    // that zero quadrics turn into zero cost).
    lane_palettes_.assign(static_cast<size_t>(joint_count_) * blocks_ * 12 * kLanes, 0.0f);
    for (uint32_t j = 0; j < joint_count_; ++j)
        for (uint32_t b = 0; b < blocks_; ++b) {
            float* dst = &lane_palettes_[(static_cast<size_t>(j) * blocks_ + b) * 12 * kLanes];
            for (uint32_t l = 0; l < kLanes; ++l) {
                const uint32_t pose = 1 + b * kLanes + l;
                Mat4 m = pose < pose_count_ ? palettes[static_cast<size_t>(pose) * joint_count_ + j] : Mat4(1.0f);
                if (stored_scale != 1.0f && pose < pose_count_) m = to_stored * m;
                for (uint32_t r = 0; r < 3; ++r)
                    for (uint32_t c = 0; c < 4; ++c) dst[(r * 4 + c) * kLanes + l] = m[c][r];
            }
        }

    // Room for every node, zeroed for the source ones only (addMergedNode writes the rest).
    quadrics_.reserve(static_cast<size_t>(node_capacity) * node_stride_);
    quadrics_.assign(static_cast<size_t>(bgm.weldedCount()) * node_stride_, 0.0f);
    // The bind pose as stored; the sampled poses a block at a time, lane by lane in the
    // same operations as one pose at a time (the reference skinning, then each plane).
    std::vector<Vec3> bind_positions(mesh.vertexCount());
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v) bind_positions[v] = (mesh.positions[v] - center_) * inv_scale_;
    for (uint32_t t = 0; t < bgm.triangleCount(); ++t) {
        const uint32_t* w = &bgm.welded_indices[static_cast<size_t>(t) * 3];
        if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;
        const Vec3& q0 = bind_positions[mesh.indices[t * 3]];
        const Vec3& q1 = bind_positions[mesh.indices[t * 3 + 1]];
        const Vec3& q2 = bind_positions[mesh.indices[t * 3 + 2]];
        const Vec3 cr = glm::cross(q1 - q0, q2 - q0);
        const float len = glm::length(cr);
        if (!(len > 0.0f)) continue;
        const Vec3 n = cr / len;
        const float d = -glm::dot(n, q0);
        const float area = 0.5f * len;
        const float terms[kTerms] = {n.x * n.x, n.x * n.y, n.x * n.z, n.y * n.y, n.y * n.z,
                                     n.z * n.z, n.x * d,   n.y * d,   n.z * d,   d * d};
        for (uint32_t i = 0; i < 3; ++i) {
            float* dst = bind(w[i]);
            for (uint32_t k = 0; k < kTerms; ++k) dst[k] += area * terms[k];
        }
    }
    std::vector<float> skinned(static_cast<size_t>(mesh.vertexCount()) * 3 * kLanes);
    for (uint32_t b = 0; b < blocks_; ++b) {
        for (uint32_t v = 0; v < mesh.vertexCount(); ++v)
            kernels_->skinReference(lane_palettes_.data(), blocks_, b, mesh.positions[v],
                                    &mesh.joints[static_cast<size_t>(v) * kMaxInfluences],
                                    &mesh.weights[static_cast<size_t>(v) * kMaxInfluences], center_, inv_scale_,
                                    &skinned[static_cast<size_t>(v) * 3 * kLanes]);
        const uint32_t valid = std::min(kLanes, pose_count_ - 1 - b * kLanes);
        for (uint32_t t = 0; t < bgm.triangleCount(); ++t) {
            const uint32_t* w = &bgm.welded_indices[static_cast<size_t>(t) * 3];
            if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;
            const uint32_t* k = &mesh.indices[static_cast<size_t>(t) * 3];
            kernels_->addPlanes(&skinned[static_cast<size_t>(k[0]) * 3 * kLanes],
                                &skinned[static_cast<size_t>(k[1]) * 3 * kLanes],
                                &skinned[static_cast<size_t>(k[2]) * 3 * kLanes], valid, block(w[0], b), block(w[1], b),
                                block(w[2], b));
        }
    }

    // Every source vertex skinned once in every sampled pose (half-edge costs read these).
    vertex_lanes_.clear();
    vertex_lanes_.reserve(vertex_capacity * blocks_ * 3 * kLanes);
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v)
        addVertex(mesh.positions[v], &mesh.joints[static_cast<size_t>(v) * kMaxInfluences],
                  &mesh.weights[static_cast<size_t>(v) * kMaxInfluences]);
}

void PoseQuadrics::addMergedNode(uint32_t node, const uint32_t* merged, uint32_t n) {
    const size_t need = (static_cast<size_t>(node) + 1) * node_stride_;
    if (quadrics_.size() < need) quadrics_.resize(need);
    float* dst = bind(node);
    const float* q0 = bind(merged[0]);
    for (uint32_t k = 0; k < node_stride_; ++k) dst[k] = q0[k];
    for (uint32_t m = 1; m < n; ++m) {
        const float* q = bind(merged[m]);
        for (uint32_t k = 0; k < node_stride_; ++k) dst[k] += q[k];
    }
}

void PoseQuadrics::absorb(uint32_t into, uint32_t from) {
    float* dst = bind(into);
    const float* q = bind(from);
    for (uint32_t k = 0; k < node_stride_; ++k) dst[k] += q[k];
}

void PoseQuadrics::skinBlock(const Vec3& x, const uint16_t* joints, const float* weights, uint32_t b,
                             float* out) const noexcept {
    kernels_->skin(lane_palettes_.data(), blocks_, b, x, joints, weights, center_, inv_scale_, out);
}

void PoseQuadrics::addVertex(const Vec3& bind_position, const uint16_t* joints, const float* weights) {
    const size_t at = vertex_lanes_.size();
    vertex_lanes_.resize(at + static_cast<size_t>(blocks_) * 3 * kLanes);
    for (uint32_t b = 0; b < blocks_; ++b)
        skinBlock(bind_position, joints, weights, b, &vertex_lanes_[at + static_cast<size_t>(b) * 3 * kLanes]);
}

// Tikhonov weight of the pull towards `around`, relative to the quadric's trace: negligible
// where the planes pin the point down, it decides along the directions they leave free (a
// straight crease, a flat patch) instead of refusing the optimum there.
constexpr double kOptimumPull = 1e-3;

bool PoseQuadrics::pairOptimum(const Vec3& around, Vec3* out) const noexcept {
    const double* q = pair_bind_;
    // (A + lambda I) x = -b + lambda c with A symmetric (a11 a12 a13 a22 a23 a33), c = around
    // in normalized coordinates, by Cramer's rule.
    const double lambda = kOptimumPull * (q[0] + q[3] + q[5]);
    const Vec3 c = (around - center_) * inv_scale_;
    const double a11 = q[0] + lambda, a12 = q[1], a13 = q[2], a22 = q[3] + lambda, a23 = q[4], a33 = q[5] + lambda;
    const double c11 = a22 * a33 - a23 * a23, c12 = a13 * a23 - a12 * a33, c13 = a12 * a23 - a13 * a22;
    const double det = a11 * c11 + a12 * c12 + a13 * c13;
    if (!(std::fabs(det) > 0.0)) return false;  // no plane at all
    const double c22 = a11 * a33 - a13 * a13, c23 = a12 * a13 - a11 * a23, c33 = a11 * a22 - a12 * a12;
    const double bx = -q[6] + lambda * c.x, by = -q[7] + lambda * c.y, bz = -q[8] + lambda * c.z;
    const Vec3 x(static_cast<float>((c11 * bx + c12 * by + c13 * bz) / det),
                 static_cast<float>((c12 * bx + c22 * by + c23 * bz) / det),
                 static_cast<float>((c13 * bx + c23 * by + c33 * bz) / det));
    *out = x / inv_scale_ + center_;
    return isFinite(out->x) && isFinite(out->y) && isFinite(out->z);
}

double PoseQuadrics::bindCost(const uint32_t* nodes, uint32_t n, const Vec3& bind_position) const noexcept {
    double q[kTerms];
    const float* q0 = bind(nodes[0]);
    for (uint32_t k = 0; k < kTerms; ++k) q[k] = q0[k];
    for (uint32_t m = 1; m < n; ++m) {
        const float* qm = bind(nodes[m]);
        for (uint32_t k = 0; k < kTerms; ++k) q[k] += qm[k];
    }
    const Vec3 v = (bind_position - center_) * inv_scale_;
    return evaluate(q, v.x, v.y, v.z);
}

// The poses' costs added in pose order (bind pose first): the same sum on every run.
double PoseQuadrics::addLanes(double total, uint32_t b, const double* cost) const noexcept {
    const uint32_t valid = std::min(kLanes, pose_count_ - 1 - b * kLanes);
    for (uint32_t l = 0; l < valid; ++l) total += cost[l];
    return total;
}

float PoseQuadrics::mergeCost(const uint32_t* nodes, uint32_t n, const Vec3& bind_position, const uint16_t* joints,
                              const float* weights) const noexcept {
    double total = bindCost(nodes, n, bind_position);
    for (uint32_t b = 0; b < blocks_; ++b) {
        float v[3 * kLanes];
        skinBlock(bind_position, joints, weights, b, v);
        const float* q[3] = {block(nodes[0], b), n > 1 ? block(nodes[1], b) : nullptr, n > 2 ? block(nodes[2], b) : nullptr};
        double t[kTerms * kLanes], cost[kLanes];
        kernels_->sum(q, n, t);
        kernels_->cost(t, v, cost);
        total = addLanes(total, b, cost);
    }
    return static_cast<float>(total > 0.0 ? total : 0.0);
}

void PoseQuadrics::sumPair(uint32_t a, uint32_t b) noexcept {
    const float* qa = bind(a);
    const float* qb = bind(b);
    for (uint32_t k = 0; k < kTerms; ++k) pair_bind_[k] = static_cast<double>(qa[k]) + static_cast<double>(qb[k]);
    pair_lanes_.resize(static_cast<size_t>(blocks_) * kTerms * kLanes);
    for (uint32_t k = 0; k < blocks_; ++k) {
        const float* q[2] = {block(a, k), block(b, k)};
        kernels_->sum(q, 2, &pair_lanes_[static_cast<size_t>(k) * kTerms * kLanes]);
    }
}

double PoseQuadrics::pairBindCost(const Vec3& bind_position) const noexcept {
    const Vec3 v = (bind_position - center_) * inv_scale_;
    return evaluate(pair_bind_, v.x, v.y, v.z);
}

float PoseQuadrics::pairCostAt(uint32_t vertex, const Vec3& bind_position) const noexcept {
    double total = pairBindCost(bind_position);
    // No sampled pose (a clip-less asset) leaves the lanes empty: the bind pose alone.
    const float* vl = blocks_ == 0 ? nullptr : vertex_lanes_.data() + static_cast<size_t>(vertex) * blocks_ * 3 * kLanes;
    for (uint32_t b = 0; b < blocks_; ++b) {
        double cost[kLanes];
        kernels_->cost(&pair_lanes_[static_cast<size_t>(b) * kTerms * kLanes], vl + static_cast<size_t>(b) * 3 * kLanes,
                       cost);
        total = addLanes(total, b, cost);
    }
    return static_cast<float>(total > 0.0 ? total : 0.0);
}

float PoseQuadrics::pairCostBetween(uint32_t va, uint32_t vb, const Vec3& bind_position,
                                    float* bind_cost) const noexcept {
    double total = pairBindCost(bind_position);
    if (bind_cost) *bind_cost = static_cast<float>(total);
    const float* la = blocks_ == 0 ? nullptr : vertex_lanes_.data() + static_cast<size_t>(va) * blocks_ * 3 * kLanes;
    const float* lb = blocks_ == 0 ? nullptr : vertex_lanes_.data() + static_cast<size_t>(vb) * blocks_ * 3 * kLanes;
    for (uint32_t b = 0; b < blocks_; ++b) {
        double cost[kLanes];
        kernels_->costMidpoint(&pair_lanes_[static_cast<size_t>(b) * kTerms * kLanes], la + static_cast<size_t>(b) * 3 * kLanes,
                               lb + static_cast<size_t>(b) * 3 * kLanes, cost);
        total = addLanes(total, b, cost);
    }
    return static_cast<float>(total > 0.0 ? total : 0.0);
}

float PoseQuadrics::pairCost(const Vec3& bind_position, const uint16_t* joints, const float* weights) const noexcept {
    double total = pairBindCost(bind_position);
    for (uint32_t b = 0; b < blocks_; ++b) {
        float v[3 * kLanes];
        skinBlock(bind_position, joints, weights, b, v);
        double cost[kLanes];
        kernels_->cost(&pair_lanes_[static_cast<size_t>(b) * kTerms * kLanes], v, cost);
        total = addLanes(total, b, cost);
    }
    return static_cast<float>(total > 0.0 ? total : 0.0);
}

Vec3 PoseQuadrics::sourcePosition(uint32_t vertex, const Vec3& bind_position, uint32_t pose) const noexcept {
    if (pose == 0) return normalized(bind_position);
    const uint32_t b = (pose - 1) / kLanes, l = (pose - 1) % kLanes;
    const float* v = &vertex_lanes_[(static_cast<size_t>(vertex) * blocks_ + b) * 3 * kLanes];
    return Vec3(v[l], v[kLanes + l], v[2 * kLanes + l]);
}

void PoseQuadrics::skinPoses(const Vec3& bind_position, const uint16_t* joints, const float* weights,
                             Vec3* out) const noexcept {
    out[0] = normalized(bind_position);
    for (uint32_t b = 0; b < blocks_; ++b) {
        float v[3 * kLanes];
        skinBlock(bind_position, joints, weights, b, v);
        for (uint32_t l = 0; l < kLanes && 1 + b * kLanes + l < pose_count_; ++l)
            out[1 + b * kLanes + l] = Vec3(v[l], v[kLanes + l], v[2 * kLanes + l]);
    }
}

void PoseQuadrics::addPlane(uint32_t node, uint32_t pose, const Vec3& n, float d, float weight) noexcept {
    const float terms[kTerms] = {n.x * n.x, n.x * n.y, n.x * n.z, n.y * n.y, n.y * n.z,
                                 n.z * n.z, n.x * d,   n.y * d,   n.z * d,   d * d};
    if (pose == 0) {
        float* dst = bind(node);
        for (uint32_t k = 0; k < kTerms; ++k) dst[k] += weight * terms[k];
        return;
    }
    const uint32_t l = (pose - 1) % kLanes;  // the lane init's accumulation gave this pose
    float* dst = block(node, (pose - 1) / kLanes);
    for (uint32_t k = 0; k < kTerms; ++k) dst[k * kLanes + l] += weight * terms[k];
}

}  // namespace mlod
