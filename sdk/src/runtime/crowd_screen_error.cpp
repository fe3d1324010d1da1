// The crowd context's screen-error control (LodMetric::ScreenError, docs/lod_control.md):
// per character the levels that keep its projected error within the tolerance, the budget
// that trades error for cost, the projection every metric reports in its stats, and when a
// held pose (update-rate LoD) must be re-posed. Called from beginFrame / updateRange; no
// allocation.
#include <algorithm>
#include <cmath>

#include "mlod/runtime/crowd_context.hpp"

namespace mlod {

namespace {

// Projections are taken no nearer than this (scene units): a camera inside a character's
// bounding sphere still gets a finite pixel scale for its stats.
constexpr float kMinErrorDistance = 1e-3f;

bool cameraProjects(const LodCamera& c) noexcept {
    return c.vertical_fov > 0.0f && c.vertical_fov < 3.14159265f && c.viewport_height > 0.0f &&
           std::isfinite(c.viewport_height);
}

// The drift a held pose adds per frame over the next max_interval frames from the
// character's clip time (the clip's drift profile, averaged over the frames the window
// covers before the clip's end): what the cost-aware interval choice plans with. The
// re-posing rule (heldPoseExpired) checks the exact bound every frame, so a plan that is
// off only changes when a pose is re-made, never the error bound.
float driftPerFrame(const CharacterType& type, const CrowdContext::Slot& s, float clip_step, uint32_t max_interval) noexcept {
    const float step = std::fabs(clip_step);
    if (!(step > 0.0f)) return 0.0f;
    const float duration = type.clip(s.clip).duration;
    const float window = step * static_cast<float>(max_interval);
    const float end = clip_step > 0.0f ? std::min(s.time + window, duration) : std::max(s.time - window, 0.0f);
    const float covered = std::fabs(end - s.time) / step;
    if (!(covered >= 1.0f)) return type.vertexSpeed(s.clip) * step;  // at the clip's end: the plain bound
    return type.driftBetween(s.clip, s.time, end) / covered;
}

}  // namespace

void CrowdContext::chooseScreenErrorLevels(Slot& s, const CrowdFrame& frame, const ErrorProjection& projection,
                                           float units_per_pixel) noexcept {
    const float d = projection.distance(s.position, s.radius, s.bias);
    const float allowed = options_.screen_error.pixel_tolerance * units_per_pixel * d;
    const CharacterType& type = typeOf(s);
    const uint32_t max_interval = std::max(1u, std::min(options_.max_update_interval, 255u));
    s.pixels_per_unit = 1.0f / (units_per_pixel * std::max(d, kMinErrorDistance));
    const bool keep = s.choice_allowed >= 0.0f && allowed >= s.choice_allowed &&
                      allowed * (1.0f - options_.screen_error.margin) <= s.choice_allowed;
    if (!keep) {
        // The drift plan (a kept choice reuses it: only the reported interval reads it then). It is
        // the frozen hold's: planning with the extrapolated bound (screen-error 1 px, 1000
        // CesiumMan) chose longer intervals and coarser levels, then re-posed more (58% against
        // 34% a frame); an extrapolated hold only lengthens holds the frozen plan sized.
        const float step = driftPerFrame(type, s, frame.dt * s.speed, max_interval);
        s.choice_step = std::isfinite(step) ? step : 0.0f;
        ScreenErrorLayers layers;
        for (uint32_t l = 0; l < kLodLayerCount; ++l) {
            layers.errors[l] = type.levelMaxErrors(l, s.clip);
            layers.count[l] = type.levelCount(l);
            layers.cost[l] = type.levelCosts(l, s.clip);
        }
        layers.drift_per_frame = s.choice_step;
        layers.max_interval = max_interval;
        layers.previous_interval = s.interval;
        // Frozen holds only: the extrapolated hold's bound (velocity-change profiles) is the pose
        // path's; a baked pose holds as posed.
        if (options_.baked_palettes && options_.pose_hold == PoseHold::Frozen && type.baked(s.clip)) {
            layers.baked_error = type.bakedClip(s.clip).error.max_m;
            layers.baked_cost = kBakedPoseCost;
            layers.previous_baked = s.baked != 0;
        }
        const ScreenErrorChoice c =
            mlod::chooseScreenErrorLevels(options_.screen_error, layers, allowed, options_.lod_layers, s.hysteresis);
        for (uint32_t l = 0; l < kLodLayerCount; ++l) s.hysteresis.level[l] = c.level[l];
        s.choice_baked = c.baked ? 1 : 0;
        s.choice_allowed = allowed;
        s.choice_staleness = c.staleness;
        // The interval this drift allowance gives with the choice's plans (reported, and the next
        // choice's hysteresis; the re-posing rule itself is heldPoseExpired).
        const double frames = s.choice_step > 0.0f
                                  ? 1.0 + std::floor(static_cast<double>(s.choice_staleness) / s.choice_step)
                                  : max_interval;
        s.interval = static_cast<uint8_t>(std::min<double>(frames, max_interval));
    }
    for (uint32_t l = 0; l < kLodLayerCount; ++l) {
        const uint32_t n = type.levelCount(l);
        s.level[l] = s.hysteresis.level[l];
        s.alpha[l] = n > 1 ? static_cast<float>(s.level[l]) / static_cast<float>(n - 1) : 0.0f;
    }
    s.baked = s.choice_baked;
    s.stale_allowance = s.choice_staleness;
}

void CrowdContext::applyErrorBudget(const CrowdFrame& frame, uint32_t layer, uint32_t live) noexcept {
    const uint32_t levels = settings_.level_count[layer];
    for (uint32_t i = 0; i < live; ++i) {
        const Slot& s = slots_[budget_live_[i]];
        // The most levels of any type: a shorter row repeats its last error (as its costs repeat).
        const uint32_t own = typeOf(s).levelCount(layer);
        const float* errors = typeOf(s).levelMaxErrors(layer, s.clip);
        float* row = &budget_errors_[static_cast<size_t>(i) * levels];
        for (uint32_t l = 0; l < levels; ++l) row[l] = errors[l < own ? l : own - 1];
        budget_ppu_[i] = std::isfinite(s.pixels_per_unit) ? s.pixels_per_unit : 0.0f;
    }
    ErrorBudgetJob job;
    job.pixels_per_unit = budget_ppu_.data();
    job.level_errors = budget_errors_.data();
    job.level_costs = budget_costs_.data();
    job.requested_levels = budget_requested_.data();
    job.character_count = live;
    job.level_count = levels;
    job.budget = frame.budget_limit;
    job.scratch = budget_order_.data();
    job.out_levels = budget_levels_.data();
    LodBudgetReport report;
    const Result res = allocateErrorBudget(job, Logger{}, &report);
    if (!ok(res) && report.feasible) {
        logf(log_, LogLevel::Warning, "crowd frame: budget not applied (allocator refused the job)");
        return;
    }
    budget_feasible_ = report.feasible;
    budget_demoted_ = report.demoted_count;
    for (uint32_t i = 0; i < live; ++i) {
        Slot& s = slots_[budget_live_[i]];
        const float* errors = typeOf(s).levelMaxErrors(layer, s.clip);
        const uint32_t level = std::min<uint32_t>(budget_levels_[i], typeOf(s).levelCount(layer) - 1);
        const float added = errors[level] - errors[s.level[layer]];
        s.stale_allowance = std::max(0.0f, s.stale_allowance - added);  // the demotion eats the drift first
        s.level[layer] = static_cast<uint8_t>(level);
        // A baked pose is the full skeleton: a demoted skeleton poses through the pose path at
        // motion level 0 (exact, so the baked error it gives back only lowers the sum).
        if (layer == static_cast<uint32_t>(LodLayer::Skeleton) && level > 0) s.baked = 0;
    }
}

void CrowdContext::projectErrors(const CrowdFrame& frame) noexcept {
    const bool projects = cameraProjects(frame.camera);
    const ErrorProjection projection(frame.camera);
    for (Slot& s : slots_) {
        if (!s.alive) continue;
        const float d = projection.distance(s.position, s.radius, s.bias);
        s.pixels_per_unit = projects ? pixelsForUnits(1.0f, std::max(d, kMinErrorDistance), frame.camera) : 0.0f;
    }
}

float CrowdContext::projectedErrorPx(const Slot& s) const noexcept {
    float units = heldDrift(s);
    for (uint32_t l = 0; l < kLodLayerCount; ++l) units += typeOf(s).levelMaxErrors(l, s.posed_clip)[s.posed_level[l]];
    if (s.posed_baked) units += typeOf(s).bakedClip(s.posed_clip).error.max_m;
    return units > 0.0f ? units * s.pixels_per_unit : 0.0f;
}

}  // namespace mlod
