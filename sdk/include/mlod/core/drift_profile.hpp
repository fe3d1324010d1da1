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

// How far a held pose EXTRAPOLATED at its velocity can drift (docs/lod_control.md, "Held poses"):
// a per-clip profile of how much the skinned vertices' velocity changes over clip time, as a
// prefix sum Q over the same kDriftBins bins. From the sampled poses (keys and midpoints) a
// vertex's velocity over each sampled step is its chord velocity, and it changes across a sample
// by the jump between the two steps' chords (the first and last samples count their step's
// chord: the pose holds before the first key and after the last). Each sample's largest jump
// (over the vertices) is added at the sample's time (addJump(t, t, ...)); bin k holds the sum of
// what falls in it.
//
// A sampled bound, not a proof for the real path: the argument below is exact for the
// piecewise-linear path through the samples, whose velocity jumps only there. The skinned path
// curves between samples (a slerp turns all along), and chord jumps under-count that turning; the
// callers sample sub-steps at most half a bin apart to keep the gap small, and the tests measure
// it (test_drift_profile.cpp, test_held_pose_fidelity.cpp). The `P += V dt` rounding of the shown
// palette is outside it too (about 1e-5 of the palette over 255 frames).
//
// The bound. Let a vertex be x(t), posed at t0 and t1 (t0 != t1) and shown at t as the linear
// extrapolation L(t) = x(t1) + (t - t1) (x(t1) - x(t0)) / (t1 - t0). With the mean velocity
// m[a, b] = (x(b) - x(a)) / (b - a):
//     x(t) - L(t) = (t - t1) (m[t1, t] - m[t0, t1]).
// Write the velocity as v(t1) minus the jumps between (each jump J_i at s_i). When t1 lies
// between t0 and t (say t0 < t1 < t; the reverse is the mirror image), the mean over [t0, t1]
// misses a jump at s_i by the share (s_i - t0) / (t1 - t0) of it, and the mean over [t1, t] takes
// the share (t - s_i) / (t - t1); so
//     |m[t1, t] - m[t0, t1]| <= sum_i |J_i| w(s_i),  w rising from 0 at t0 to 1 at t1, falling to 0 at t.
// Summed over the bins the hull touches, each bin's largest jump (covering every vertex) times
// the largest w over the bin, for every vertex:
//     |x(t) - L(t)| <= |t - t1| * sum_bins change[k] * max w over bin k   (extrapolationBound).
// When t1 is not between the two (t went back past t1), w <= 1 over the hull (the total
// variation). It is second order: about |t - t1| (|t - t1| + |t1 - t0|) / 2 times the velocity
// change per second.
struct VelocityChangeProfileBuilder {
    VelocityChangeProfileBuilder(float start, float end) noexcept;
    // The velocity of every vertex changes by at most `jump` (units per second) over clip times
    // [lo, hi], evenly (lo == hi: at that time).
    void addJump(float lo, float hi, double jump) noexcept;
    // Writes kDriftProfileSize non-decreasing prefix values, the first 0.
    void finish(float* out_prefix) const noexcept;

    double start, end;
    double change[kDriftBins] = {};
};
// The total velocity change over the bins [a, b] touches (a, b in any order, clamped to [start, end]).
float velocityChangeBetween(const float* prefix, float start, float end, float a, float b) noexcept;
// The bound above on |x(t) - L(t)| (t0 != t1). O(bins the hull touches), at most kDriftBins.
float extrapolationBound(const float* prefix, float start, float end, float t0, float t1, float t) noexcept;

// P(t) of a profile over [start, end]; t clamped to that range.
float driftPrefixAt(const float* prefix, float start, float end, float t) noexcept;
// The bound on any vertex's displacement between clip times a and b.
float driftBetween(const float* prefix, float start, float end, float a, float b) noexcept;

}  // namespace mlod
