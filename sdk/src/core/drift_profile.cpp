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

namespace {

// Rounded up to float: a bound never shrinks by rounding.
float roundedUp(double sum) noexcept {
    const float f = static_cast<float>(sum);
    return static_cast<double>(f) < sum ? std::nextafter(f, INFINITY) : f;
}

uint32_t binOf(double start, double end, double t) noexcept {
    const double x = std::floor((t - start) / (end - start) * kDriftBins);
    return static_cast<uint32_t>(std::clamp(x, 0.0, double{kDriftBins - 1}));
}

}  // namespace

VelocityChangeProfileBuilder::VelocityChangeProfileBuilder(float s, float e) noexcept : start(s), end(e > s ? e : s) {}

void VelocityChangeProfileBuilder::addJump(float lo, float hi, double jump) noexcept {
    if (!(end > start) || !(jump > 0.0)) return;
    const double w = (end - start) / kDriftBins, span = static_cast<double>(hi) - lo;
    const uint32_t first = binOf(start, end, lo), last = binOf(start, end, hi);
    for (uint32_t k = first; k <= last; ++k) {
        const double a = start + w * k, b = a + w;
        const double share = span > 0.0 ? (std::min<double>(b, hi) - std::max<double>(a, lo)) / span : 1.0;
        change[k] += jump * std::clamp(share, 0.0, 1.0);
    }
    // A point on a bin edge counts in the bin before it too (float times near an edge stay covered).
    const double edge = start + w * first;
    if (!(span > 0.0) && first > 0 && std::fabs(lo - edge) <= 1e-6 * (end - start)) change[first - 1] += jump;
}

void VelocityChangeProfileBuilder::finish(float* out_prefix) const noexcept {
    double sum = 0.0;
    out_prefix[0] = 0.0f;
    for (uint32_t k = 0; k < kDriftBins; ++k) {
        sum += change[k];
        out_prefix[k + 1] = roundedUp(sum);
    }
}

float velocityChangeBetween(const float* prefix, float start, float end, float a, float b) noexcept {
    if (!(end > start)) return 0.0f;
    const uint32_t first = binOf(start, end, std::min(a, b)), last = binOf(start, end, std::max(a, b));
    return prefix[last + 1] - prefix[first];
}

float extrapolationBound(const float* prefix, float start, float end, float t0, float t1, float t) noexcept {
    const float held = std::fabs(t - t1);
    if (!(end > start) || !(held > 0.0f)) return 0.0f;
    const bool between = (t0 < t1 && t1 < t) || (t < t1 && t1 < t0);
    const float lo = std::min(t0, std::min(t1, t)), hi = std::max(t0, std::max(t1, t));
    if (!between) return held * velocityChangeBetween(prefix, start, end, lo, hi);
    const double left = t1 - static_cast<double>(lo), right = static_cast<double>(hi) - t1;
    const double w = (static_cast<double>(end) - start) / kDriftBins;
    const uint32_t first = binOf(start, end, lo), last = binOf(start, end, hi);
    double sum = 0.0;
    for (uint32_t k = first; k <= last; ++k) {
        const double change = static_cast<double>(prefix[k + 1]) - prefix[k];
        if (!(change > 0.0)) continue;
        // The bin's span; the edge bins reach past the clip (the pose holds there: its jumps sit inside).
        const double a = k == 0 ? -INFINITY : start + w * k, b = k + 1 == kDriftBins ? INFINITY : start + w * (k + 1);
        double weight = 1.0;                                  // the bin holds t1
        if (b <= t1) weight = (std::min(b, static_cast<double>(t1)) - lo) / left;        // left of t1
        else if (a >= t1) weight = (hi - std::max(a, static_cast<double>(t1))) / right;  // right of t1
        sum += change * std::clamp(weight, 0.0, 1.0);
    }
    // Rounded up: the bound never shrinks by rounding.
    return static_cast<float>(held * sum * (1.0 + 1e-6));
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
