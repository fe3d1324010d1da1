// Screen-space error controller (LodMetric::ScreenError; docs/lod_control.md): per character,
// per layer, the coarsest level whose measured error (LevelError::max_m, built once per
// level) projected at the character's distance stays within a pixel tolerance, with the
// three layers and update-rate staleness sharing one tolerance so that their sum stays
// within it. Pure functions on caller-owned memory: no allocation, no state.
#pragma once
#include <cstdint>

#include "mlod/runtime/lod_control.hpp"

namespace mlod {

constexpr float kDefaultPixelTolerance = 1.0f;
constexpr float kMaxPixelTolerance = 1.0e4f;
// Consumers of one tolerance, in the order they take their share.
constexpr uint32_t kErrorConsumerCount = 4;  // skeleton, mesh, motion (LodLayer order), then staleness
constexpr uint32_t kStaleness = 3;

struct ScreenErrorSettings {
    float pixel_tolerance = kDefaultPixelTolerance;  // > 0: the sum's bound, in pixels
    // Relative weights of the split (skeleton, mesh, motion, staleness), each >= 0, not all 0:
    // each consumer in turn gets weight / (sum of its and the later weights) of what the
    // earlier ones left unused. Equal by default: no layer is known to matter more.
    float share[kErrorConsumerCount] = {1.0f, 1.0f, 1.0f, 1.0f};
    // Hysteresis: a layer only turns coarser when the new level uses at most (1 - margin) of
    // its allowance; it turns finer as soon as its level exceeds the allowance. In [0, 1).
    float margin = 0.1f;
};

// Model-space error (scene units) that projects to `pixels` at `distance` from the eye:
// pixels * 2 tan(fov / 2) * distance / viewport_height (the pinhole camera's pixel footprint).
float unitsForPixels(float pixels, float distance, const LodCamera& camera) noexcept;
// The inverse: pixels covered by `units` at `distance` (0 when units is 0; distance > 0).
float pixelsForUnits(float units, float distance, const LodCamera& camera) noexcept;
// The distance the controller projects a character's error at: the nearest point of its
// bounding sphere, max(0, d * 2^bias - radius) (a vertex there shows the error largest).
float errorDistance(float distance, float radius, float bias) noexcept;

// The distance a character's error is projected at, for one frame's camera: a pixel covers at
// least unitsForPixels(1, distance(...)) scene units everywhere on the character's bounding
// sphere (pinhole camera). Without camera.forward: errorDistance at the Euclidean distance (the
// on-axis scale). With it: at a visible point p of the sphere (eye-space depth z, angle theta to
// the view axis) one unit shows f / (z cos theta) pixels (f = H / (2 tan(fov / 2))), so the
// distance is the larger of z_near * cos(theta_max) (z_near the sphere's nearest depth,
// theta_max the sphere's largest angle to the axis, at most the corner's: tan^2 = tan^2(fov / 2)
// (1 + (W / H)^2)) and (l - r) cos^2(corner) (l the centre's distance), both lower bounds of
// z cos theta over the visible points; a sphere reaching the eye's plane gets the second, one
// around the eye 0 (full detail). One wholly behind the eye or outside the corner's cone shows
// nothing and keeps the on-axis distance. Bias scales
// the eye-space position by 2^bias first. O(1): two square roots, no trigonometry per character.
struct ErrorProjection {
    explicit ErrorProjection(const LodCamera& camera) noexcept;  // once a frame (camera validated)
    float distance(const Vec3& position, float radius, float bias) const noexcept;

    Vec3 eye{0.0f}, forward{0.0f};
    bool off_axis = false;     // forward given
    float cos_corner = 1.0f;   // cos of the frustum corner's angle to the axis
};

// A baked re-pose's cost relative to a full-detail pose (the controller's cost-aware choice):
// bench_runtime BM_PosePath/baked against BM_PosePath/exact on CesiumMan measured 0.175 (CPU
// medians of 5, docs/benchmarks.md "Baked palettes").
constexpr float kBakedPoseCost = 0.18f;

// Coarsest level in [0, count) with errors[level] <= allowed, errors non-decreasing (0 when
// none is; errors[0] is 0). Binary search: at most 8 steps for 255 levels.
uint32_t coarsestLevelWithin(const float* errors, uint32_t count, float allowed) noexcept;
// With hysteresis around `previous` (kLodLevelUnset or out of range: none), see margin above.
uint32_t screenErrorLevel(const float* errors, uint32_t count, float allowed, float margin, uint8_t previous) noexcept;

// One character's choice across the layers.
struct ScreenErrorLayers {
    const float* errors[kLodLayerCount] = {};  // per layer: non-decreasing max errors per level
    uint32_t count[kLodLayerCount] = {1, 1, 1};
    // Optional, for the cost-aware choice of the update interval: per layer, the cost of each
    // level relative to full detail (null: the layer's levels cost nothing a held pose saves),
    // the drift one more held frame may add (vertex speed * clip time per frame) and the
    // longest interval allowed. Without costs the staleness takes what the layers leave.
    const float* cost[kLodLayerCount] = {};
    float drift_per_frame = 0.0f;
    uint32_t max_interval = 1;
    uint32_t previous_interval = 0;  // the interval chosen last frame (hysteresis), 0: none
    // Baked palettes (docs/lod_control.md "Baked palettes"): with baked_error >= 0 the motion
    // layer may pose from the type's baked palettes instead: the full skeleton (skeleton level 0,
    // error 0) at the clip's full keys, with baked_error (scene units) in place of the motion
    // level's, used only where it fits the motion layer's part (hysteresis as a level: entered
    // within 1 - margin of it). baked_cost is its pose cost relative to full detail, in place of
    // the skeleton level's cost; the cheaper of the two choices wins (with level costs only).
    float baked_error = -1.0f;
    float baked_cost = 0.0f;
    bool previous_baked = false;
};
struct ScreenErrorChoice {
    bool baked = false;      // pose from the baked palettes (level[] then 0 on skeleton and motion)
    uint8_t level[kLodLayerCount] = {};
    float error = 0.0f;      // sum of the chosen levels' errors, scene units
    float staleness = 0.0f;  // what update-rate LoD may still add, scene units (>= 0)
    uint32_t interval = 1;   // cost-aware choice: the frames the staleness was sized for
};
// `allowed` = unitsForPixels(tolerance, errorDistance(...)). Layers outside `layer_mask`
// stay at level 0 and leave their share to the later consumers; staleness (update-rate LoD)
// belongs to the motion layer and is 0 without it. error + staleness <= allowed. With level
// costs the interval n is chosen first (the cheapest of a few candidates, cost / n, with
// (n - 1) * drift_per_frame reserved for the drift; previous_interval gives hysteresis).
ScreenErrorChoice chooseScreenErrorLevels(const ScreenErrorSettings& settings, const ScreenErrorLayers& layers,
                                          float allowed, uint32_t layer_mask, const LodState& previous) noexcept;

Result validateScreenErrorSettings(const ScreenErrorSettings& settings, const Logger& log) noexcept;

// ---- Budget in screen-error mode (lod_error_budget.cpp) ----
// Demotes characters from their requested levels until the total cost fits `budget`, always
// taking the demotion step that adds the least projected error per unit of cost saved
// (ties: the larger saving first, then the lower index). Costs non-increasing and errors
// non-decreasing along each row. O((n + steps) log n), deterministic, no allocation.
struct ErrorBudgetJob {
    const float* pixels_per_unit = nullptr;     // n values >= 0: how much a unit of error shows
    const float* level_errors = nullptr;        // n * level_count, row i = character i
    const uint32_t* level_costs = nullptr;      // n * level_count
    const uint8_t* requested_levels = nullptr;  // n levels
    uint32_t character_count = 0;
    uint32_t level_count = 0;  // 1..255
    uint64_t budget = 0;
    uint32_t* scratch = nullptr;  // n entries (the heap)
    uint8_t* out_levels = nullptr;
};
// Same report and failure rules as allocateLodBudget (infeasible: all coarsest, InvalidArgument).
Result allocateErrorBudget(const ErrorBudgetJob& job, const Logger& log, LodBudgetReport* out_report) noexcept;

}  // namespace mlod
