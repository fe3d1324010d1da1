#include "mlod/runtime/lod_control.hpp"

#include <cmath>

namespace mlod {
namespace {

constexpr float kPi = 3.14159265358979323846f;

const char* layerName(uint32_t layer) noexcept {
    switch (layer) {
        case 0: return "skeleton";
        case 1: return "mesh";
        case 2: return "motion";
        default: return "?";
    }
}

float clamp01(float v) noexcept { return v < 0.0f ? 0.0f : (v > 1.0f ? 1.0f : v); }

}  // namespace

LodRange defaultLodRange(LodMetric metric, uint32_t layer) noexcept {
    // Skeleton, mesh, motion: each the one place these numbers live (mlod.h quotes them).
    constexpr LodRange kDistance[kLodLayerCount] = {{5.0f, 60.0f}, {5.0f, 80.0f}, {10.0f, 100.0f}};
    constexpr LodRange kScreenSize[kLodLayerCount] = {{400.0f, 50.0f}, {400.0f, 40.0f}, {300.0f, 30.0f}};
    if (layer >= kLodLayerCount) return LodRange{};
    return metric == LodMetric::ScreenSize ? kScreenSize[layer] : kDistance[layer];
}

float distanceAlpha(float distance, const LodRange& range) noexcept {
    return clamp01((distance - range.near_value) / (range.far_value - range.near_value));
}

float screenAlpha(float projected_height, const LodRange& range) noexcept {
    return clamp01((range.near_value - projected_height) / (range.near_value - range.far_value));
}

float projectedHeight(float distance, float radius, const LodCamera& camera) noexcept {
    // Clamping at the radius keeps the function finite and continuous when the eye is inside.
    const float d = distance > radius ? distance : radius;
    return camera.viewport_height * radius / (std::tan(0.5f * camera.vertical_fov) * d);
}

float biasedDistance(float distance, float bias) noexcept { return distance * std::exp2(bias); }

LodAlphas computeLodAlphas(const LodControlSettings& settings, const LodCamera& camera,
                           const LodCharacter& character) noexcept {
    const float d = biasedDistance(glm::length(character.position - camera.eye), character.bias);
    LodAlphas out;
    if (settings.metric == LodMetric::ScreenSize) {
        const float h = projectedHeight(d, character.radius, camera);
        for (uint32_t l = 0; l < kLodLayerCount; ++l) out.alpha[l] = screenAlpha(h, settings.range[l]);
    } else {
        for (uint32_t l = 0; l < kLodLayerCount; ++l) out.alpha[l] = distanceAlpha(d, settings.range[l]);
    }
    return out;
}

uint32_t rawLodLevel(float alpha, uint32_t level_count) noexcept {
    if (level_count <= 1 || !(alpha > 0.0f)) return 0;
    // alpha = 1 would give N: the last level is closed at the top.
    const float scaled = alpha * static_cast<float>(level_count);
    return scaled >= static_cast<float>(level_count - 1) ? level_count - 1 : static_cast<uint32_t>(scaled);
}

uint32_t lodLevelWithHysteresis(float alpha, uint32_t level_count, float margin, uint8_t previous) noexcept {
    if (previous == kLodLevelUnset || previous >= level_count) return rawLodLevel(alpha, level_count);
    const float n = static_cast<float>(level_count);
    const float low = static_cast<float>(previous) / n - margin;
    const float high = static_cast<float>(previous + 1u) / n + margin;
    if (alpha >= low && alpha <= high) return previous;
    return rawLodLevel(alpha, level_count);
}

Result validateLodSettings(const LodControlSettings& settings, const Logger& log) noexcept {
    const bool screen = settings.metric == LodMetric::ScreenSize;
    if (!screen && settings.metric != LodMetric::Distance && settings.metric != LodMetric::ScreenError) {
        return fail(log, Result::InvalidArgument, "lod settings: unknown metric %u",
                    static_cast<unsigned>(settings.metric));
    }
    if (!isFinite(settings.hysteresis) || settings.hysteresis < 0.0f) {
        return fail(log, Result::InvalidArgument, "lod settings: hysteresis %g is not a finite value >= 0",
                    static_cast<double>(settings.hysteresis));
    }
    for (uint32_t l = 0; l < kLodLayerCount; ++l) {
        const LodRange& r = settings.range[l];
        const uint32_t n = settings.level_count[l];
        if (n < 1 || n > kMaxLodLevels) {
            return fail(log, Result::InvalidArgument, "lod settings: level_count[%s] = %u is outside 1..%u",
                        layerName(l), n, kMaxLodLevels);
        }
        if (!isFinite(r.near_value) || !isFinite(r.far_value)) {
            return fail(log, Result::InvalidArgument, "lod settings: range[%s] is not finite", layerName(l));
        }
        if (!screen && !(r.near_value < r.far_value)) {
            return fail(log, Result::InvalidArgument, "lod settings: range[%s]: d_near (%g) >= d_far (%g)",
                        layerName(l), static_cast<double>(r.near_value), static_cast<double>(r.far_value));
        }
        if (screen && (!(r.near_value > r.far_value) || r.far_value < 0.0f)) {
            return fail(log, Result::InvalidArgument,
                        "lod settings: range[%s]: need h_near (%g) > h_far (%g) >= 0 pixels", layerName(l),
                        static_cast<double>(r.near_value), static_cast<double>(r.far_value));
        }
        if (settings.hysteresis * static_cast<float>(n) >= 0.5f) {
            return fail(log, Result::InvalidArgument,
                        "lod settings: hysteresis %g is not below half a level of layer %s (%u levels)",
                        static_cast<double>(settings.hysteresis), layerName(l), n);
        }
    }
    return Result::Ok;
}

namespace {

// The optional view (forward + width): checked for every metric, since every metric's
// projected error (error_px) goes through ErrorProjection.
Result validateLodView(const LodCamera& camera, const Logger& log) noexcept {
    // The view direction and width (off-axis error projection) come together; zero both: on-axis.
    const bool forward = hasViewDirection(camera);
    if (!forward && camera.viewport_width == 0.0f) return Result::Ok;
    if (!forward) {
        return fail(log, Result::InvalidArgument,
                    "lod camera: viewport_width %g given without a forward direction (give both, or neither)",
                    static_cast<double>(camera.viewport_width));
    }
    const float length = isFinite(camera.forward) ? glm::length(camera.forward) : 0.0f;
    if (!(std::fabs(length - 1.0f) <= kUnitForwardTolerance)) {
        return fail(log, Result::InvalidArgument,
                    "lod camera: forward (%g, %g, %g) is not a finite unit vector (length %g; all 0 for none)",
                    static_cast<double>(camera.forward.x), static_cast<double>(camera.forward.y),
                    static_cast<double>(camera.forward.z), static_cast<double>(length));
    }
    if (!(camera.viewport_width > 0.0f) || !isFinite(camera.viewport_width)) {
        return fail(log, Result::InvalidArgument,
                    "lod camera: viewport_width %g is not a finite value > 0 (needed with forward)",
                    static_cast<double>(camera.viewport_width));
    }
    return Result::Ok;
}

}  // namespace

Result validateLodCamera(const LodCamera& camera, LodMetric metric, const Logger& log) noexcept {
    if (!isFinite(camera.eye)) return fail(log, Result::InvalidArgument, "lod camera: eye position is not finite");
    const Result view = validateLodView(camera, log);
    if (!ok(view)) return view;
    if (metric == LodMetric::Distance) return Result::Ok;
    if (!(camera.vertical_fov > 0.0f && camera.vertical_fov < kPi)) {
        return fail(log, Result::InvalidArgument, "lod camera: vertical_fov %g is outside (0, pi) radians",
                    static_cast<double>(camera.vertical_fov));
    }
    if (!(camera.viewport_height > 0.0f) || !isFinite(camera.viewport_height)) {
        return fail(log, Result::InvalidArgument, "lod camera: viewport_height %g is not a finite value > 0",
                    static_cast<double>(camera.viewport_height));
    }
    return Result::Ok;
}

Result validateLodCharacters(const LodCharacter* characters, size_t count, LodMetric metric,
                             const Logger& log) noexcept {
    if (count > 0 && !characters) return fail(log, Result::InvalidArgument, "lod characters: null with count %zu", count);
    for (size_t i = 0; i < count; ++i) {
        const LodCharacter& c = characters[i];
        if (!isFinite(c.position)) {
            return fail(log, Result::InvalidArgument, "lod characters[%zu]: position is not finite", i);
        }
        const bool radius_ok = isFinite(c.radius) && (metric == LodMetric::ScreenSize ? c.radius > 0.0f : c.radius >= 0.0f);
        if (!radius_ok) {
            return fail(log, Result::InvalidArgument, "lod characters[%zu]: radius %g is invalid%s", i,
                        static_cast<double>(c.radius), metric == LodMetric::ScreenSize ? " (screen size needs > 0)" : "");
        }
        if (!isFinite(c.bias) || std::fabs(c.bias) > kMaxLodBias) {
            return fail(log, Result::InvalidArgument, "lod characters[%zu]: bias %g is outside [-%g, %g]", i,
                        static_cast<double>(c.bias), static_cast<double>(kMaxLodBias),
                        static_cast<double>(kMaxLodBias));
        }
    }
    return Result::Ok;
}

Result updateLodLevels(const LodControlSettings& settings, const LodCamera& camera,
                       const LodCharacter* characters, size_t count, LodState* states,
                       LodAlphas* out_alphas, const Logger& log) noexcept {
    Result r = validateLodSettings(settings, log);
    if (r == Result::Ok) r = validateLodCamera(camera, settings.metric, log);
    if (r == Result::Ok) r = validateLodCharacters(characters, count, settings.metric, log);
    if (r != Result::Ok) return r;
    if (settings.metric == LodMetric::ScreenError)
        return fail(log, Result::InvalidArgument, "lod update: the screen-error metric needs level errors (chooseScreenErrorLevels)");
    if (count > 0 && !states) return fail(log, Result::InvalidArgument, "lod update: states is null with count %zu", count);
    for (size_t i = 0; i < count; ++i) {
        const LodAlphas a = computeLodAlphas(settings, camera, characters[i]);
        for (uint32_t l = 0; l < kLodLayerCount; ++l) {
            states[i].level[l] = static_cast<uint8_t>(
                lodLevelWithHysteresis(a.alpha[l], settings.level_count[l], settings.hysteresis, states[i].level[l]));
        }
        if (out_alphas) out_alphas[i] = a;
    }
    return Result::Ok;
}

}  // namespace mlod
