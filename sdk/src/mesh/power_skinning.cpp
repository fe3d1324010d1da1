#include "mlod/mesh/power_skinning.hpp"

#include <algorithm>
#include <cmath>

namespace mlod {

void powerWeights(const Vec3& merged, const Vec3* sources, uint32_t n, float* out_w) noexcept {
    if (n == 0) return;
    if (n == 1) {
        out_w[0] = 1.0f;
        return;
    }
    double d[kMaxInfluences * 4];
    double total = 0.0;
    const uint32_t m = std::min<uint32_t>(n, kMaxInfluences * 4);
    for (uint32_t a = 0; a < m; ++a) {
        const Vec3 e = merged - sources[a];
        d[a] = std::sqrt(static_cast<double>(e.x) * e.x + static_cast<double>(e.y) * e.y +
                         static_cast<double>(e.z) * e.z);
        total += d[a];
    }
    for (uint32_t a = 0; a < m; ++a)
        out_w[a] = total > 0.0 ? static_cast<float>((total - d[a]) / ((m - 1) * total)) : 1.0f / static_cast<float>(m);
}

uint32_t blendInfluences(const uint16_t* const* source_joints, const float* const* source_weights, const float* w,
                         uint32_t n, uint32_t max_influences, uint16_t* out_joints, float* out_weights) noexcept {
    // At most n * kMaxInfluences distinct joints; n is 3 for a triangle collapse.
    constexpr uint32_t kCapacity = kMaxInfluences * 4;
    uint16_t joints[kCapacity];
    double weights[kCapacity];
    uint32_t count = 0;
    for (uint32_t a = 0; a < n && a < 4; ++a)
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            const float sw = source_weights[a][s];
            if (!(sw > 0.0f)) continue;
            const uint16_t j = source_joints[a][s];
            uint32_t k = 0;
            while (k < count && joints[k] != j) ++k;
            if (k == count) {
                joints[count] = j;
                weights[count++] = 0.0;
            }
            weights[k] += static_cast<double>(w[a]) * sw;
        }
    // Largest first, ties by joint index (deterministic).
    for (uint32_t i = 1; i < count; ++i)
        for (uint32_t k = i; k > 0; --k) {
            const bool before = weights[k] > weights[k - 1] || (weights[k] == weights[k - 1] && joints[k] < joints[k - 1]);
            if (!before) break;
            std::swap(weights[k], weights[k - 1]);
            std::swap(joints[k], joints[k - 1]);
        }
    const uint32_t keep_limit = std::max<uint32_t>(1, std::min(max_influences, kMaxInfluences));
    uint32_t keep = std::min(count, keep_limit);
    while (keep > 1 && !(weights[keep - 1] > 0.0)) --keep;
    double sum = 0.0;
    for (uint32_t k = 0; k < keep; ++k) sum += weights[k];
    if (keep == 0 || !(sum > 0.0)) {  // no weight at all: bind to the first joint rather than to nothing
        keep = 1;
        joints[0] = count ? joints[0] : 0;
        weights[0] = sum = 1.0;
    }
    float total = 0.0f;
    for (uint32_t s = 0; s < kMaxInfluences; ++s) {
        out_joints[s] = s < keep ? joints[s] : 0;
        out_weights[s] = s < keep ? static_cast<float>(weights[s] / sum) : 0.0f;
        total += out_weights[s];
    }
    out_weights[0] += 1.0f - total;  // float rounding residue goes to the largest weight
    return keep;
}

}  // namespace mlod
