#include "mlod/runtime/screen_error.hpp"

#include <algorithm>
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

ErrorProjection::ErrorProjection(const LodCamera& camera) noexcept : eye(camera.eye), forward(camera.forward) {
    off_axis = hasViewDirection(camera);
    if (!off_axis) return;
    const double t = std::tan(0.5 * static_cast<double>(camera.vertical_fov));
    const double aspect = static_cast<double>(camera.viewport_width) / static_cast<double>(camera.viewport_height);
    cos_corner = static_cast<float>(1.0 / std::sqrt(1.0 + t * t * (1.0 + aspect * aspect)));
}

float ErrorProjection::distance(const Vec3& position, float radius, float bias) const noexcept {
    const Vec3 c = position - eye;
    const float length = glm::length(c);
    if (!off_axis) return errorDistance(length, radius, bias);
    const float scale = std::exp2(bias);
    const float l = length * scale, z = glm::dot(c, forward) * scale;
    if (!(l > radius)) return 0.0f;                                      // the eye inside the sphere
    if (z + radius <= 0.0f) return errorDistance(length, radius, bias);  // wholly behind the eye
    // theta_c: the centre's angle to the axis; theta_s: the sphere's angular radius.
    const float cos_c = std::max(-1.0f, std::min(1.0f, z / l)), sin_c = std::sqrt(std::max(0.0f, 1.0f - cos_c * cos_c));
    const float sin_s = radius / l, cos_s = std::sqrt(std::max(0.0f, 1.0f - sin_s * sin_s));
    // Outside the corner's cone (theta_c - theta_s > theta_corner): nothing of it is on screen.
    if (cos_c < cos_s && cos_c * cos_s + sin_c * sin_s < cos_corner) return errorDistance(length, radius, bias);
    // A visible point q is at least l - r from the eye and within the corner's angle, so
    // z_q cos(theta_q) = |q| cos^2(theta_q) >= (l - r) cos^2(corner): a bound that also holds
    // where the sphere reaches the eye's plane, and tighter than the depth bound close up.
    const float near_bound = (l - radius) * cos_corner * cos_corner;
    if (z - radius <= 0.0f) return near_bound;
    const float cos_max = std::max(cos_c * cos_s - sin_c * sin_s, cos_corner);  // cos(min(theta_c + theta_s, corner))
    return std::max((z - radius) * cos_max, near_bound);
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

namespace {

bool consumerActive(uint32_t c, uint32_t layer_mask) noexcept {
    // Staleness is update-rate LoD, part of the motion layer: off with it.
    return ((layer_mask >> (c == kStaleness ? static_cast<uint32_t>(LodLayer::Motion) : c)) & 1u) != 0;
}

// The layers' levels within `budget`, handed out in order by their shares (`weights_left`:
// the active consumers' weights still to come, the staleness' included when it follows).
// baked: the skeleton stays at level 0 (leaving its part to the later layers) and the motion
// layer takes layers.baked_error if it fits its part; *fits is false when it does not.
ScreenErrorChoice splitLayers(const ScreenErrorSettings& settings, const ScreenErrorLayers& layers, float budget,
                              float weights_left, uint32_t layer_mask, const LodState& previous, bool baked = false,
                              bool* fits = nullptr) noexcept {
    ScreenErrorChoice out;
    out.baked = baked;
    float remaining = budget > 0.0f ? budget : 0.0f;
    constexpr uint32_t kSkeleton = static_cast<uint32_t>(LodLayer::Skeleton);
    constexpr uint32_t kMotion = static_cast<uint32_t>(LodLayer::Motion);
    for (uint32_t l = 0; l < kLodLayerCount; ++l) {
        if (!((layer_mask >> l) & 1u)) continue;
        const float part = weights_left > 0.0f ? remaining * (settings.share[l] / weights_left) : 0.0f;
        weights_left -= settings.share[l];
        if (baked && l == kSkeleton) continue;  // full skeleton: no error
        if (baked && l == kMotion) {
            const float need = layers.previous_baked ? part : part * (1.0f - settings.margin);
            if (fits) *fits = layers.baked_error <= need;
            out.error += layers.baked_error;
            remaining = remaining > layers.baked_error ? remaining - layers.baked_error : 0.0f;
            continue;
        }
        const uint32_t level =
            screenErrorLevel(layers.errors[l], layers.count[l], part, settings.margin, previous.level[l]);
        out.level[l] = static_cast<uint8_t>(level);
        const float e = layers.errors[l][level];
        out.error += e;
        remaining = remaining > e ? remaining - e : 0.0f;
    }
    return out;
}

float choiceCost(const ScreenErrorLayers& layers, const ScreenErrorChoice& c) noexcept {
    float cost = 0.0f;
    for (uint32_t l = 0; l < kLodLayerCount; ++l) {
        if (c.baked && l == static_cast<uint32_t>(LodLayer::Skeleton)) cost += layers.baked_cost;  // the pose work
        else if (layers.cost[l]) cost += layers.cost[l][c.level[l]];
    }
    return cost / static_cast<float>(c.interval);
}

// The baked variant of a choice within `budget` (the interval as `regular`'s; the caller sets
// the staleness), when the type offers it, the motion layer is driven, it fits and it costs no
// more; else `regular`.
ScreenErrorChoice withBaked(const ScreenErrorSettings& settings, const ScreenErrorLayers& layers, float budget,
                            float weights_left, uint32_t layer_mask, const LodState& previous,
                            const ScreenErrorChoice& regular) noexcept {
    if (!(layers.baked_error >= 0.0f) || !((layer_mask >> static_cast<uint32_t>(LodLayer::Motion)) & 1u)) return regular;
    bool fits = false;
    ScreenErrorChoice b = splitLayers(settings, layers, budget, weights_left, layer_mask, previous, true, &fits);
    if (!fits) return regular;
    b.interval = regular.interval;
    return choiceCost(layers, b) <= choiceCost(layers, regular) ? b : regular;
}

}  // namespace

ScreenErrorChoice chooseScreenErrorLevels(const ScreenErrorSettings& settings, const ScreenErrorLayers& layers,
                                          float allowed, uint32_t layer_mask, const LodState& previous) noexcept {
    if (!(allowed > 0.0f)) allowed = 0.0f;
    float weights = 0.0f;
    for (uint32_t c = 0; c < kErrorConsumerCount; ++c) weights += consumerActive(c, layer_mask) ? settings.share[c] : 0.0f;
    const bool stale = consumerActive(kStaleness, layer_mask);
    const bool costed = layers.cost[0] || layers.cost[1] || layers.cost[2];
    const uint32_t max_interval = layers.max_interval < 1 ? 1u : (layers.max_interval > 255 ? 255u : layers.max_interval);
    if (!stale || !costed || max_interval == 1 || !(layers.drift_per_frame > 0.0f) || !(settings.share[kStaleness] > 0.0f)) {
        // The plain split: the staleness takes whatever the layers leave.
        ScreenErrorChoice out = splitLayers(settings, layers, allowed, weights, layer_mask, previous);
        out.staleness = stale && allowed > out.error ? allowed - out.error : 0.0f;
        if (!costed) return out;  // nothing to compare a baked pose with
        ScreenErrorChoice b = withBaked(settings, layers, allowed, weights, layer_mask, previous, out);
        b.staleness = stale && allowed > b.error ? allowed - b.error : 0.0f;
        return b;
    }
    // Cost-aware: holding a pose n frames divides every cost of the character by n, so the
    // drift of the interval is reserved first ((n - 1) frames of drift) and the layers share
    // the rest; among n = the longest that fits, its halvings, 1 and the previous interval,
    // the cheapest (sum of the layers' level costs / n) wins, the longer on ties. The previous
    // interval is kept while it costs at most 1 / (1 - margin) of the best (no flicker).
    const float layer_weights = weights - settings.share[kStaleness];
    const double fit = 1.0 + std::floor(static_cast<double>(allowed) / static_cast<double>(layers.drift_per_frame));
    const uint32_t longest = static_cast<uint32_t>(std::min<double>(fit, max_interval));
    ScreenErrorChoice best;
    float best_cost = 0.0f;
    bool have = false;
    const auto consider = [&](uint32_t n) {
        const float reserved = static_cast<float>(n - 1) * layers.drift_per_frame;
        ScreenErrorChoice c = splitLayers(settings, layers, allowed - reserved, layer_weights, layer_mask, previous);
        c.interval = n;
        c.staleness = allowed > c.error ? allowed - c.error : 0.0f;
        c = withBaked(settings, layers, allowed - reserved, layer_weights, layer_mask, previous, c);
        c.staleness = allowed > c.error ? allowed - c.error : 0.0f;
        const float cost = choiceCost(layers, c);
        if (!have || cost < best_cost || (cost == best_cost && n > best.interval)) {
            best = c;
            best_cost = cost;
            have = true;
        }
        return cost;
    };
    for (uint32_t n = longest;; n = (n + 1) / 2) {
        consider(n);
        if (n == 1) break;
    }
    const uint32_t prev = layers.previous_interval;
    if (prev >= 1 && prev <= longest && prev != best.interval) {
        const ScreenErrorChoice chosen = best;
        const float chosen_cost = best_cost;
        have = false;
        const float prev_cost = consider(prev);
        if (prev_cost * (1.0f - settings.margin) > chosen_cost) {
            best = chosen;
            best_cost = chosen_cost;
        }
    }
    return best;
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
