#include "mlod/skeleton/held_pose.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_inverse.hpp>

#include "motion/timeline.hpp"

namespace mlod {
namespace {

bool uniformScale(const Vec3& s) noexcept {
    return s.x > 0.0f && std::fabs(s.x - s.y) <= 1e-5f * s.x && std::fabs(s.x - s.z) <= 1e-5f * s.x;
}

void bindLocal(const Skeleton& skeleton, uint32_t j, Transform& trs, Mat4& matrix, uint8_t& similar) noexcept {
    const int32_t p = skeleton.parents[j];
    const glm::dmat4 model = glm::affineInverse(glm::dmat4(skeleton.inverse_bind[j]));
    matrix = p == kNoParent ? Mat4(model) : Mat4(glm::dmat4(skeleton.inverse_bind[p]) * model);
    similar = asSimilarity(matrix, trs) ? 1 : 0;
}

}  // namespace

uint32_t holdWindow(float first_key_time, float sample_rate, uint32_t key_count, float duration, float time, bool loop,
                    uint32_t windows) noexcept {
    if (windows <= 1 || key_count == 0) return 0;
    // The samplers' key position (the same wrap and key snap), so a pose and its window agree.
    const float u = motion_detail::keyPosition(time, first_key_time, sample_rate, duration, loop);
    if (!(u > 0.0f)) return 0;  // before the first key, or NaN (an infinite looping time)
    const double x = std::min(static_cast<double>(u), static_cast<double>(key_count - 1));
    const uint64_t w = static_cast<uint64_t>(std::floor(x * windows / key_count));
    return static_cast<uint32_t>(std::min<uint64_t>(w, windows - 1));
}

uint32_t holdWindow(const Clip& clip, float time, bool loop, uint32_t windows) noexcept {
    return holdWindow(clip.first_key_time, clip.sample_rate, clip.key_count, clip.duration, time, loop, windows);
}

bool asSimilarity(const Mat4& m, Transform& out) noexcept {
    out = fromMatrix(m);
    const Vec3 s = out.scale;
    if (!uniformScale(s)) return false;
    out.scale = Vec3(s.x);
    const Mat4 back = toMatrix(out);
    float largest = 1.0f, diff = 0.0f;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) {
            largest = std::max(largest, std::fabs(m[c][r]));
            diff = std::max(diff, std::fabs(m[c][r] - back[c][r]));
        }
    return diff <= 1e-5f * largest;
}

void computeHeldPose(const Skeleton& skeleton, const Clip* clips, uint32_t clip_count, SkeletonHold hold,
                     Transform* out_trs, Mat4* out_matrix, uint8_t* out_similar) noexcept {
    const uint32_t nj = skeleton.jointCount();
    uint64_t keys = 0;
    for (uint32_t c = 0; c < clip_count; ++c) keys += clips[c].key_count;
    for (uint32_t j = 0; j < nj; ++j) {
        if (hold == SkeletonHold::BindPose || keys == 0) {
            bindLocal(skeleton, j, out_trs[j], out_matrix[j], out_similar[j]);
            continue;
        }
        glm::dvec3 t(0.0), s(0.0);
        glm::dvec4 q(0.0);
        bool have_reference = false;
        glm::dvec4 reference(0.0);
        for (uint32_t c = 0; c < clip_count; ++c)
            for (uint32_t k = 0; k < clips[c].key_count; ++k) {
                const Transform& key = clips[c].key(k, j, nj);
                const glm::dvec4 qk(key.rotation.x, key.rotation.y, key.rotation.z, key.rotation.w);
                if (!have_reference) {
                    reference = qk;
                    have_reference = true;
                }
                q += glm::dot(qk, reference) < 0.0 ? -qk : qk;  // q and -q are one rotation
                t += glm::dvec3(key.translation);
                s += glm::dvec3(key.scale);
            }
        const double n = static_cast<double>(keys);
        Transform h;
        h.translation = Vec3(t / n);
        h.scale = Vec3(s / n);
        const double len = glm::length(q);
        // Keys spread over opposite rotations can cancel: then the first key stands for them.
        const glm::dvec4 unit = len > 1e-9 * n ? q / len : reference;
        h.rotation = glm::normalize(Quat(static_cast<float>(unit.w), static_cast<float>(unit.x),
                                         static_cast<float>(unit.y), static_cast<float>(unit.z)));
        out_similar[j] = uniformScale(h.scale) ? 1 : 0;
        if (out_similar[j]) h.scale = Vec3(h.scale.x);
        out_trs[j] = h;
        out_matrix[j] = toMatrix(h);
    }
}

}  // namespace mlod
