// Clip time to key position, and the segment search with a cursor hint: shared by every
// motion sampler so that equal inputs find equal segments (bitwise-equal poses).
#pragma once
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>

namespace mlod::motion_detail {

// Time in seconds to a position in source key units, as core/pose.hpp sampleClip reads
// time: wrap into [0, duration) when looping (and the duration is positive), else as is.
// A position within 4 float epsilons (relative) of a whole key snaps to it, so that
// clip.keyTime(k) lands exactly on key k despite the rounding of k / rate.
inline float keyPosition(float time, float first_key_time, float sample_rate, float duration, bool loop) noexcept {
    if (loop && duration > 0.0f && !(time >= 0.0f && time < duration)) {  // fmod is exact on the clip: skip it
        time = std::fmod(time, duration);
        if (time < 0.0f) time += duration;
    }
    const float u = (time - first_key_time) * sample_rate;
    const float whole = std::nearbyint(u);
    return std::fabs(u - whole) <= 4.0f * FLT_EPSILON * std::max(1.0f, std::fabs(whole)) ? whole : u;
}

enum class SegmentKind { First, Last, Between };

// Finds s with positions[s] <= u < positions[s + 1]; First / Last when u is at or outside
// the ends. `hint` (the cursor) is tried first and moved a few keys forward; any value is
// safe, a stale one only costs a binary search. Updates hint.
inline SegmentKind findSegment(const float* positions, uint32_t count, float u, uint32_t& hint) noexcept {
    if (count < 2 || !(u > positions[0])) {
        hint = 0;
        return SegmentKind::First;
    }
    if (u >= positions[count - 1]) {
        hint = count - 2;
        return SegmentKind::Last;
    }
    constexpr uint32_t kForwardScan = 4;
    uint32_t s = hint;
    if (s < count - 1 && positions[s] <= u) {
        for (uint32_t step = 0; step < kForwardScan; ++step) {
            if (u < positions[s + 1]) {
                hint = s;
                return SegmentKind::Between;
            }
            ++s;  // u < positions[count - 1], so s + 1 stays in range
        }
    }
    s = static_cast<uint32_t>(std::upper_bound(positions, positions + count, u) - positions) - 1u;
    hint = s;
    return SegmentKind::Between;
}

}  // namespace mlod::motion_detail
