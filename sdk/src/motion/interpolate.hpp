// The interpolation kernel shared by every motion sampler, so that all of them (tree
// levels, uniform resampling, per-track keys) give bit-identical results on equal input.
#pragma once
#include <cmath>

#include "mlod/core/math.hpp"

namespace mlod::motion_detail {

// sin(f theta) / sin(theta) as a degree-N series in x - 1 (x = cos theta), the last term
// scaled by mu (D. Eberly, "A Fast and Accurate Algorithm for Computing SLERP", 2011).
template <int N>
inline void slerpWeights(float xm1, float f, float mu, float& wa, float& wb) noexcept {
    const float d = 1.0f - f;
    const float f2 = f * f, d2 = d * d;
    float cf = 1.0f, cd = 1.0f;
    for (int i = N; i >= 1; --i) {
        const float m = i == N ? mu : 1.0f;
        const float u = m / static_cast<float>(i * (2 * i + 1)), v = m * static_cast<float>(i) / static_cast<float>(2 * i + 1);
        cf = 1.0f + (u * f2 - v) * xm1 * cf;
        cd = 1.0f + (u * d2 - v) * xm1 * cd;
    }
    wa = cd * d;
    wb = cf * f;
}

// Slerp on the shortest arc without trigonometry: degree 4 (mu 1.06) while the two keys are
// at most 60 degrees of rotation apart, degree 8 (mu 1.85298109) beyond. Largest weight error
// against double-precision slerp: 1.2e-8 up to 60 degrees, 1.5e-8 up to 90, 2e-5 at 180
// (measured; docs/motion_lod.md). Result normalized.
inline Quat slerpShortest(const Quat& a, Quat b, float f) noexcept {
    float x = glm::dot(a, b);
    if (x < 0.0f) {
        b = -b;
        x = -x;
    }
    constexpr float kCos30 = 0.866025403784f;  // half of 60 degrees: quaternions hold half angles
    float wa, wb;
    if (x >= kCos30) slerpWeights<4>(x - 1.0f, f, 1.06f, wa, wb);
    else slerpWeights<8>(x - 1.0f, f, 1.85298109240830f, wa, wb);
    const Quat q = a * wa + b * wb;
    return q * (1.0f / std::sqrt(glm::dot(q, q)));
}

inline Quat nlerpShortest(const Quat& a, Quat b, float f) noexcept {
    if (glm::dot(a, b) < 0.0f) b = -b;
    const Quat q = a * (1.0f - f) + b * f;
    return q * (1.0f / std::sqrt(glm::dot(q, q)));
}

template <bool kNlerp>
inline void blendRows(const Transform* a, const Transform* b, float f, uint32_t joint_count, Transform* out) noexcept {
    for (uint32_t j = 0; j < joint_count; ++j) {
        out[j].translation = glm::mix(a[j].translation, b[j].translation, f);
        out[j].scale = glm::mix(a[j].scale, b[j].scale, f);
        out[j].rotation = kNlerp ? nlerpShortest(a[j].rotation, b[j].rotation, f)
                                 : slerpShortest(a[j].rotation, b[j].rotation, f);
    }
}

inline void blendRows(const Transform* a, const Transform* b, float f, uint32_t joint_count, bool nlerp,
                      Transform* out) noexcept {
    if (nlerp) blendRows<true>(a, b, f, joint_count, out);
    else blendRows<false>(a, b, f, joint_count, out);
}

inline void blendOne(const Transform& a, const Transform& b, float f, bool nlerp, Transform& out) noexcept {
    out.translation = glm::mix(a.translation, b.translation, f);
    out.scale = glm::mix(a.scale, b.scale, f);
    out.rotation = nlerp ? nlerpShortest(a.rotation, b.rotation, f) : slerpShortest(a.rotation, b.rotation, f);
}

}  // namespace mlod::motion_detail
