// LoD controller of the run-time (ALGORITHMS.md 4, paper 4.4): per character and per layer
// (skeleton, mesh, motion) a continuous alpha in [0, 1] from camera distance or projected
// screen size, discrete levels with hysteresis, and a per-frame cost budget handed out by
// significance. Pure functions on caller-owned memory: nothing here allocates or keeps state.
// See docs/lod_control.md for the formulas and the choices made where the spec is open.
#pragma once
#include <cstddef>
#include <cstdint>

#include "mlod/core/log.hpp"
#include "mlod/core/math.hpp"

namespace mlod {

enum class LodLayer : uint32_t { Skeleton = 0, Mesh = 1, Motion = 2 };
constexpr uint32_t kLodLayerCount = 3;

// Levels are stored in a byte; 0xFF means "no history yet" in LodState.
constexpr uint32_t kMaxLodLevels = 255;
constexpr uint8_t kLodLevelUnset = 0xFF;
// |bias| bound: 2^16 already sends any sane distance past every d_far.
constexpr float kMaxLodBias = 16.0f;

enum class LodMetric : uint32_t {
    Distance = 0,    // ranges in scene units: near < far, alpha grows with distance
    ScreenSize = 1,  // ranges in pixels of projected height: near > far (large = full detail)
    // Measured level errors projected at the character's distance within a pixel tolerance
    // (screen_error.hpp; needs the levels' errors, so the crowd context runs it, not
    // updateLodLevels). Ranges are read as Distance ranges, for the reported alphas only.
    ScreenError = 2,
};

// One layer's interpolation range: [d_near, d_far] (Distance) or [h_near, h_far] (ScreenSize).
struct LodRange {
    float near_value = 0.0f;
    float far_value = 1.0f;
};

struct LodControlSettings {
    LodMetric metric = LodMetric::Distance;
    LodRange range[kLodLayerCount] = {};
    uint32_t level_count[kLodLayerCount] = {1, 1, 1};  // N discrete levels per layer, 1..255
    // Hysteresis margin in alpha units; must be below half a level (margin * N < 0.5).
    float hysteresis = 0.0f;
};

constexpr float kUnitForwardTolerance = 1e-3f;  // |length(LodCamera::forward) - 1| allowed

struct LodCamera {
    Vec3 eye{0.0f};
    float vertical_fov = 1.0f;        // radians, in (0, pi); read in ScreenSize and ScreenError modes
    float viewport_height = 1080.0f;  // pixels, > 0; read in ScreenSize and ScreenError modes
    // Optional, for the projected error (screen_error.hpp, ErrorProjection): the view direction
    // (unit length) and the viewport's width in pixels, given together. With them the pixel
    // scale is bounded over the character's bounding sphere off the view axis too (up to
    // 1 / cos^2 of the angle to the axis larger than on it, as toward the screen's corners);
    // zero forward and width: the on-axis scale at the Euclidean distance (no direction known).
    Vec3 forward{0.0f};
    float viewport_width = 0.0f;
};

// Whether the camera gives a view direction (the off-axis projection applies): the one rule
// validateLodCamera and ErrorProjection share.
inline bool hasViewDirection(const LodCamera& c) noexcept {
    return c.forward.x != 0.0f || c.forward.y != 0.0f || c.forward.z != 0.0f;
}

struct LodCharacter {
    Vec3 position{0.0f};
    float radius = 1.0f;  // bounding sphere; > 0 in ScreenSize mode
    float bias = 0.0f;    // effective distance d * 2^bias (positive = coarser sooner), |bias| <= 16
};

// A character's controller state between frames: the previous level per layer (3 bytes).
struct LodState {
    uint8_t level[kLodLayerCount] = {kLodLevelUnset, kLodLevelUnset, kLodLevelUnset};
};

struct LodAlphas {
    float alpha[kLodLayerCount] = {0.0f, 0.0f, 0.0f};
};

// The ranges a context uses for a layer it is given none for (near == far == 0), per metric:
// 5-60, 5-80, 10-100 scene units (Distance: metres for glTF) and 400-50, 400-40, 300-30 px
// (ScreenSize). ScreenError uses no range; the distance ones are returned for it.
LodRange defaultLodRange(LodMetric metric, uint32_t layer) noexcept;
inline bool isUnsetLodRange(const LodRange& r) noexcept { return r.near_value == 0.0f && r.far_value == 0.0f; }

// ---- Continuous control (no validation: call the validate functions once per frame) ----

// clamp((d - near) / (far - near), 0, 1).
float distanceAlpha(float distance, const LodRange& range) noexcept;
// clamp((near - h) / (near - far), 0, 1) with near > far: shrinking on screen -> coarser.
float screenAlpha(float projected_height, const LodRange& range) noexcept;
// Pixel height of a sphere of `radius` at `distance`: H * r / (tan(fov / 2) * max(d, r)).
// Continuous and non-increasing in distance; a camera inside the sphere sees the full size.
float projectedHeight(float distance, float radius, const LodCamera& camera) noexcept;
// d * 2^bias, the distance every layer's alpha is computed from.
float biasedDistance(float distance, float bias) noexcept;
// The three layers' alphas of one character.
LodAlphas computeLodAlphas(const LodControlSettings& settings, const LodCamera& camera,
                           const LodCharacter& character) noexcept;

// ---- Discrete levels with hysteresis ----

// Level without history: min(floor(alpha * N), N - 1).
uint32_t rawLodLevel(float alpha, uint32_t level_count) noexcept;
// Keeps `previous` while alpha stays within its band [p/N - margin, (p+1)/N + margin];
// otherwise (or when previous is kLodLevelUnset or out of range) the raw level.
uint32_t lodLevelWithHysteresis(float alpha, uint32_t level_count, float margin, uint8_t previous) noexcept;

// ---- Validation (Result::InvalidArgument with a logger message naming the argument) ----

Result validateLodSettings(const LodControlSettings& settings, const Logger& log) noexcept;
// The eye and the optional view (forward + width) always; fov and viewport height unless
// `metric` is Distance.
Result validateLodCamera(const LodCamera& camera, LodMetric metric, const Logger& log) noexcept;
Result validateLodCharacters(const LodCharacter* characters, size_t count, LodMetric metric,
                             const Logger& log) noexcept;

// One frame for a crowd: validates everything, then writes states[i] (the new levels) and,
// if out_alphas is not null, out_alphas[i]. On failure nothing is written. ScreenError is
// refused (InvalidArgument): it needs level errors, see chooseScreenErrorLevels.
Result updateLodLevels(const LodControlSettings& settings, const LodCamera& camera,
                       const LodCharacter* characters, size_t count, LodState* states,
                       LodAlphas* out_alphas, const Logger& log) noexcept;

// ---- Per-frame budget (lod_budget.cpp) ----
// Total cost (joints, triangles, skinned vertices...) across the crowd kept within `budget`:
// characters are demoted to coarser levels from the least significant up (ties: the higher
// index is demoted first), each only as far as needed. O(n log n), deterministic.
struct LodBudgetJob {
    const float* significance = nullptr;       // n finite values, larger keeps detail longer
    const uint32_t* level_costs = nullptr;     // n * level_count, row i = character i, non-increasing
    const uint8_t* requested_levels = nullptr; // optional n levels (e.g. from updateLodLevels); null = 0
    uint32_t character_count = 0;
    uint32_t level_count = 0;                  // 1..255
    uint64_t budget = 0;
    uint32_t* scratch = nullptr;               // n entries, caller-owned (the sort order)
    uint8_t* out_levels = nullptr;             // n levels, never finer than requested
};

struct LodBudgetReport {
    uint64_t total_cost = 0;       // of out_levels
    uint32_t demoted_count = 0;    // characters coarser than requested
    bool feasible = true;          // false: even all-coarsest exceeds the budget
};

Result validateLodBudgetJob(const LodBudgetJob& job, const Logger& log) noexcept;
// Validates, then writes out_levels and *out_report. If the budget cannot be met even with
// every character at the coarsest level, every character is set to the coarsest level, the
// report says so (feasible = false) and InvalidArgument is returned with a message.
// On any other failure nothing is written.
Result allocateLodBudget(const LodBudgetJob& job, const Logger& log, LodBudgetReport* out_report) noexcept;

}  // namespace mlod
