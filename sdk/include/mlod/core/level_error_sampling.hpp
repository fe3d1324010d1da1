// How every layer measures its LevelError at build time (one rule, three layers): the
// clip is sampled at each key and each midpoint between two keys (thinned evenly to at
// most kMaxLevelErrorSamples, both ends kept, so the cost has a bound), both the full
// character and the level are skinned with the reference skinning (core/pose.hpp), and
// the displacement of every vertex is accumulated here.
#pragma once
#include <cstdint>

#include "mlod/core/level_error.hpp"
#include "mlod/core/math.hpp"
#include "mlod/core/model.hpp"

namespace mlod {

// 2 * keys - 1 samples for a clip up to 128 keys; longer clips are thinned to this many.
constexpr uint32_t kMaxLevelErrorSamples = 255;

// Number of sample times of `clip` (1 for a clip with at most one key).
uint32_t levelErrorSampleCount(const Clip& clip) noexcept;
// Sample i of levelErrorSampleCount(clip): seconds, increasing, the first and last keys included.
float levelErrorSampleTime(const Clip& clip, uint32_t i) noexcept;

// Max and RMS of |candidate - reference| over every vertex added.
struct LevelErrorSum {
    double sum_squared = 0.0;
    double max = 0.0;
    uint64_t count = 0;
    void add(const Vec3* reference, const Vec3* candidate, uint32_t vertex_count) noexcept;
    LevelError result() const noexcept;
};

// Largest vertex speed (units per second of clip time) of consecutive skinned samples:
// what update-rate LoD's staleness costs per second a pose is held.
struct VertexSpeed {
    double max_per_second = 0.0;
    // Adds the step from `previous` (skinned at previous_time) to `current` (at time) and
    // returns its largest vertex displacement (0 when time does not advance).
    double add(const Vec3* previous, float previous_time, const Vec3* current, float time,
             uint32_t vertex_count) noexcept;
};

}  // namespace mlod
