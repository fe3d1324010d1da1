#include "mlod/runtime/screen_error.hpp"

#include <cmath>

namespace mlod {

float unitsForPixels(float pixels, float distance, const LodCamera& camera) noexcept {
    return pixels * 2.0f * std::tan(0.5f * camera.vertical_fov) * distance / camera.viewport_height;
}

float pixelsForUnits(float units, float distance, const LodCamera& camera) noexcept {
    if (!(units > 0.0f)) return 0.0f;
    return units * camera.viewport_height / (2.0f * std::tan(0.5f * camera.vertical_fov) * distance);
}

float errorDistance(float distance, float radius, float bias) noexcept {
    const float d = biasedDistance(distance, bias) - radius;
    return d > 0.0f ? d : 0.0f;
}

uint32_t coarsestLevelWithin(const float* errors, uint32_t count, float allowed) noexcept {
    // Invariant: errors[lo] <= allowed (level 0 always qualifies), errors[hi] > allowed or hi == count.
    uint32_t lo = 0, hi = count;
    while (hi - lo > 1) {
        const uint32_t mid = lo + (hi - lo) / 2;
        if (errors[mid] <= allowed) lo = mid;
        else hi = mid;
    }
    return lo;
}

uint32_t screenErrorLevel(const float* errors, uint32_t count, float allowed, float margin, uint8_t previous) noexcept {
    if (previous == kLodLevelUnset || previous >= count) return coarsestLevelWithin(errors, count, allowed);
    if (errors[previous] > allowed) return coarsestLevelWithin(errors, count, allowed);  // finer now
    const uint32_t coarser = coarsestLevelWithin(errors, count, allowed * (1.0f - margin));
    return coarser > previous ? coarser : previous;
}

ScreenErrorChoice chooseScreenErrorLevels(const ScreenErrorSettings& settings, const ScreenErrorLayers& layers,
                                          float allowed, uint32_t layer_mask, const LodState& previous) noexcept {
    ScreenErrorChoice out;
    float remaining = allowed > 0.0f ? allowed : 0.0f;
    float weights_left = 0.0f;
    for (uint32_t c = 0; c < kErrorConsumerCount; ++c) {
        // Staleness is update-rate LoD, part of the motion layer: off with it.
        const bool active = ((layer_mask >> (c == kStaleness ? static_cast<uint32_t>(LodLayer::Motion) : c)) & 1u) != 0;
        weights_left += active ? settings.share[c] : 0.0f;
    }
    for (uint32_t l = 0; l < kLodLayerCount; ++l) {
        if (!((layer_mask >> l) & 1u)) continue;
        const float part = weights_left > 0.0f ? remaining * (settings.share[l] / weights_left) : 0.0f;
        weights_left -= settings.share[l];
        const uint32_t level =
            screenErrorLevel(layers.errors[l], layers.count[l], part, settings.margin, previous.level[l]);
        out.level[l] = static_cast<uint8_t>(level);
        const float e = layers.errors[l][level];
        out.error += e;
        remaining = remaining > e ? remaining - e : 0.0f;
    }
    // Whatever the layers left, the staleness may use (none when the motion layer is held).
    out.staleness = ((layer_mask >> static_cast<uint32_t>(LodLayer::Motion)) & 1u) ? remaining : 0.0f;
    return out;
}

Result validateScreenErrorSettings(const ScreenErrorSettings& s, const Logger& log) noexcept {
    if (!(s.pixel_tolerance > 0.0f) || !(s.pixel_tolerance <= kMaxPixelTolerance))
        return fail(log, Result::InvalidArgument,
                    "screen error: pixel_tolerance %g is outside (0, %g] (0 in the C desc: 1 pixel)",
                    static_cast<double>(s.pixel_tolerance), static_cast<double>(kMaxPixelTolerance));
    float sum = 0.0f;
    for (uint32_t c = 0; c < kErrorConsumerCount; ++c) {
        if (!(s.share[c] >= 0.0f) || !std::isfinite(s.share[c]))
            return fail(log, Result::InvalidArgument, "screen error: share[%u] = %g is not a finite value >= 0", c,
                        static_cast<double>(s.share[c]));
        sum += s.share[c];
    }
    if (!(sum > 0.0f) || !std::isfinite(sum))
        return fail(log, Result::InvalidArgument, "screen error: the shares sum to %g (need a finite value > 0)",
                    static_cast<double>(sum));
    if (!(s.margin >= 0.0f && s.margin < 1.0f))
        return fail(log, Result::InvalidArgument, "screen error: hysteresis margin %g is outside [0, 1)",
                    static_cast<double>(s.margin));
    return Result::Ok;
}

}  // namespace mlod
