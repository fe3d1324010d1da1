// How far a held pose can drift from the clip (update-rate LoD, docs/lod_control.md): a
// per-clip profile of the largest skinned vertex speed over clip time, stored as its prefix
// integral at kDriftBins + 1 evenly spaced bin edges over [first key, last key], so the bound
// between any two clip times is one difference, O(1), no allocation:
//     |x(b) - x(a)| <= |P(b) - P(a)|  for every vertex x.
// A bin's speed is the largest chord speed (max vertex displacement / time) of every sampled
// step it overlaps (the same samples as the level errors, core/level_error_sampling.hpp), so
// P(b) - P(a) never exceeds (max speed) * (b - a), the bound it tightens. Before the first key
// and after the last the pose holds: P is flat there.
#pragma once
#include <cstdint>

namespace mlod {

constexpr uint32_t kDriftBins = 128;
constexpr uint32_t kDriftProfileSize = kDriftBins + 1;  // floats per clip

// Built from the sampled steps of one clip spanning [start, end] (seconds). No allocation.
struct DriftProfileBuilder {
    DriftProfileBuilder(float start, float end) noexcept;
    // One sampled step: from t0 to t1 (t0 < t1) no vertex moved more than max_displacement.
    void addStep(float t0, float t1, double max_displacement) noexcept;
    // Writes kDriftProfileSize non-decreasing prefix values, the first 0.
    void finish(float* out_prefix) const noexcept;

    double start, end;
    double speed[kDriftBins] = {};
};

// P(t) of a profile over [start, end]; t clamped to that range.
float driftPrefixAt(const float* prefix, float start, float end, float t) noexcept;
// The bound on any vertex's displacement between clip times a and b.
float driftBetween(const float* prefix, float start, float end, float a, float b) noexcept;

}  // namespace mlod
