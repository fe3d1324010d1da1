#include "motion/frame_distance.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mlod/core/pose.hpp"

namespace mlod::motion_detail {
namespace {

// a + (b - a) f: exactly a when the two ends are equal, so a still joint deviates by 0.
template <class V>
V along(const V& a, const V& b, float f) noexcept { return a + (b - a) * f; }

float l1(const Vec3& d) noexcept { return std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z); }

}  // namespace

float FrameDistance::jointDeviation(uint32_t joint, uint32_t p, uint32_t k, uint32_t n) const noexcept {
    const float f = static_cast<float>(k - p) / static_cast<float>(n - p);
    const Vec3 line = along(table_.key(p)[joint], table_.key(n)[joint], f);
    return table_.depth_weight[joint] * l1(table_.key(k)[joint] - line);
}

float FrameDistance::frameDeviation(uint32_t p, uint32_t k, uint32_t n) const noexcept {
    const float f = static_cast<float>(k - p) / static_cast<float>(n - p);
    const Vec3 *a = table_.key(p), *b = table_.key(n), *x = table_.key(k);
    float sum = 0.0f;
    for (uint32_t j = 0; j < table_.joint_count; ++j) sum += table_.depth_weight[j] * l1(x[j] - along(a[j], b[j], f));
    return sum;
}

void FrameDistance::buildModelPoints(const Skeleton& skeleton, const Clip& clip, float distance) {
    const uint32_t joints = skeleton.jointCount();
    points_.resize(static_cast<size_t>(clip.key_count) * joints * 3);
    std::vector<Mat4> model(joints);
    const Vec4 probes[3] = {Vec4(distance, 0, 0, 1), Vec4(0, distance, 0, 1), Vec4(0, 0, distance, 1)};
    for (uint32_t k = 0; k < clip.key_count; ++k) {
        localToModel(skeleton, clip.keys.data() + static_cast<size_t>(k) * joints, model.data());
        for (uint32_t j = 0; j < joints; ++j)
            for (uint32_t a = 0; a < 3; ++a)
                points_[(static_cast<size_t>(k) * joints + j) * 3 + a] = Vec3(model[j] * probes[a]);
    }
}

void FrameDistance::buildLocalPoints(const Skeleton& skeleton, const Clip& clip, float distance) {
    const uint32_t joints = skeleton.jointCount();
    std::vector<Mat4> bind(joints);
    bindModelMatrices(skeleton, bind.data());
    std::vector<float> reach(joints, distance);
    for (uint32_t j = 0; j < joints; ++j)  // every ancestor of j reaches at least to j
        for (int32_t a = skeleton.parents[j]; a != kNoParent; a = skeleton.parents[static_cast<uint32_t>(a)])
            reach[static_cast<uint32_t>(a)] =
                std::max(reach[static_cast<uint32_t>(a)], glm::length(Vec3(bind[j][3]) - Vec3(bind[static_cast<uint32_t>(a)][3])));
    points_.resize(static_cast<size_t>(clip.key_count) * joints * 3);
    for (uint32_t k = 0; k < clip.key_count; ++k)
        for (uint32_t j = 0; j < joints; ++j) {
            const Mat4 local = toMatrix(clip.key(k, j, joints));
            const float r = reach[j];
            const Vec4 probes[3] = {Vec4(r, 0, 0, 1), Vec4(0, r, 0, 1), Vec4(0, 0, r, 1)};
            for (uint32_t a = 0; a < 3; ++a) points_[(static_cast<size_t>(k) * joints + j) * 3 + a] = Vec3(local * probes[a]);
        }
}

float FrameDistance::jointPointDeviation(uint32_t joint, uint32_t p, uint32_t k, uint32_t n) const noexcept {
    const float f = static_cast<float>(k - p) / static_cast<float>(n - p);
    const Vec3 *a = points(p, joint), *b = points(n, joint), *x = points(k, joint);
    float worst = 0.0f;
    for (uint32_t i = 0; i < 3; ++i) worst = std::max(worst, glm::length(x[i] - along(a[i], b[i], f)));
    return worst;
}

float FrameDistance::framePointDeviation(uint32_t p, uint32_t k, uint32_t n) const noexcept {
    float worst = 0.0f;
    for (uint32_t j = 0; j < table_.joint_count; ++j) worst = std::max(worst, jointPointDeviation(j, p, k, n));
    return worst;
}

}  // namespace mlod::motion_detail
