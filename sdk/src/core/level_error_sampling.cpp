#include "mlod/core/level_error_sampling.hpp"

#include <cmath>

namespace mlod {

uint32_t levelErrorSampleCount(const Clip& clip) noexcept {
    if (clip.key_count <= 1) return 1;
    const uint64_t all = 2ull * clip.key_count - 1;  // keys and midpoints
    return all < kMaxLevelErrorSamples ? static_cast<uint32_t>(all) : kMaxLevelErrorSamples;
}

float levelErrorSampleTime(const Clip& clip, uint32_t i) noexcept {
    const uint32_t n = levelErrorSampleCount(clip);
    if (n <= 1) return clip.key_count ? clip.keyTime(0) : 0.0f;
    // Position in key units: sample i of n evenly spread over [0, keys - 1] (half-key steps
    // when nothing is thinned, so keys and midpoints exactly).
    const double last = static_cast<double>(clip.key_count - 1);
    const double position = last * static_cast<double>(i) / static_cast<double>(n - 1);
    return static_cast<float>(static_cast<double>(clip.first_key_time) + position / clip.sample_rate);
}

void LevelErrorSum::add(const Vec3* reference, const Vec3* candidate, uint32_t vertex_count) noexcept {
    for (uint32_t v = 0; v < vertex_count; ++v) {
        const Vec3 d = candidate[v] - reference[v];
        const double sq = static_cast<double>(d.x) * d.x + static_cast<double>(d.y) * d.y +
                          static_cast<double>(d.z) * d.z;
        sum_squared += sq;
        if (sq > max * max) max = std::sqrt(sq);
    }
    count += vertex_count;
}

LevelError LevelErrorSum::result() const noexcept {
    LevelError e;
    e.max_m = static_cast<float>(max);
    e.rms_m = count ? static_cast<float>(std::sqrt(sum_squared / static_cast<double>(count))) : 0.0f;
    return e;
}

double VertexSpeed::add(const Vec3* previous, float previous_time, const Vec3* current, float time,
                      uint32_t vertex_count) noexcept {
    const double dt = static_cast<double>(time) - previous_time;
    if (!(dt > 0.0)) return 0.0;
    double step = 0.0;
    for (uint32_t v = 0; v < vertex_count; ++v) {
        const Vec3 d = current[v] - previous[v];
        const double sq = static_cast<double>(d.x) * d.x + static_cast<double>(d.y) * d.y +
                          static_cast<double>(d.z) * d.z;
        if (sq > step * step) step = std::sqrt(sq);
    }
    if (step / dt > max_per_second) max_per_second = step / dt;
    return step;
}

}  // namespace mlod
