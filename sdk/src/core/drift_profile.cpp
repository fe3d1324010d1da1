#include "mlod/core/drift_profile.hpp"

#include <algorithm>
#include <cmath>

namespace mlod {

DriftProfileBuilder::DriftProfileBuilder(float s, float e) noexcept : start(s), end(e > s ? e : s) {}

void DriftProfileBuilder::addStep(float t0, float t1, double max_displacement) noexcept {
    const double dt = static_cast<double>(t1) - t0;
    if (!(dt > 0.0) || !(end > start) || !(max_displacement > 0.0)) return;
    const double v = max_displacement / dt, w = (end - start) / kDriftBins;
    // Every bin the step overlaps (a bin edge on the step's end counts the bin after it too:
    // float times near an edge stay covered).
    const double a = std::floor((t0 - start) / w), b = std::floor((t1 - start) / w);
    const uint32_t first = static_cast<uint32_t>(std::clamp(a, 0.0, double{kDriftBins - 1}));
    const uint32_t last = static_cast<uint32_t>(std::clamp(b, 0.0, double{kDriftBins - 1}));
    for (uint32_t k = first; k <= last; ++k) speed[k] = std::max(speed[k], v);
}

void DriftProfileBuilder::finish(float* out_prefix) const noexcept {
    const double w = (end - start) / kDriftBins;
    double sum = 0.0;
    out_prefix[0] = 0.0f;
    for (uint32_t k = 0; k < kDriftBins; ++k) {
        sum += speed[k] * w;
        // Rounded up to float: a bound never shrinks by rounding.
        const float f = static_cast<float>(sum);
        out_prefix[k + 1] = static_cast<double>(f) < sum ? std::nextafter(f, INFINITY) : f;
    }
}

float driftPrefixAt(const float* prefix, float start, float end, float t) noexcept {
    if (!(end > start)) return 0.0f;
    const float x = std::clamp((t - start) / (end - start), 0.0f, 1.0f) * static_cast<float>(kDriftBins);
    const uint32_t k = std::min(static_cast<uint32_t>(x), kDriftBins - 1);
    return prefix[k] + (x - static_cast<float>(k)) * (prefix[k + 1] - prefix[k]);
}

float driftBetween(const float* prefix, float start, float end, float a, float b) noexcept {
    return std::fabs(driftPrefixAt(prefix, start, end, b) - driftPrefixAt(prefix, start, end, a));
}

}  // namespace mlod
