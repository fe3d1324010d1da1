// Choosing a motion level: by a detail fraction t in [0, 1] (the LoD controller's alpha),
// by key count, or by an error bound; and the per-clip bundle the run-time uses (the tree
// plus a few levels materialized as compact key arrays).
#pragma once
#include <cstdint>

#include "mlod/motion/motion_error.hpp"
#include "mlod/motion/motion_keys.hpp"
#include "mlod/motion/motion_tree.hpp"

namespace mlod {

// Key count for t: keys(t) = K^(1 - t) * m^t rounded (K source keys, m = 2, or 1 for a
// one-key clip): continuous and monotone, t = 0 keeps every key, t = 1 the two ends.
// Geometric, so equal steps of t cut the key count by equal ratios (interpolation error
// grows about as the square of the key spacing; a linear map spends most of [0, 1] on
// levels that look the same). t outside [0, 1] clamps; NaN is InvalidArgument.
Result levelForFraction(const MotionTree& tree, float t, const Logger& log, uint32_t& out_level);

// The level with `keys` keys; above the source count means level 0, below the minimum
// the coarsest level. 0 keys is InvalidArgument.
Result levelForKeyCount(const MotionTree& tree, uint32_t keys, const Logger& log, uint32_t& out_level);

// World-space error measured at a few levels (increasing level numbers).
struct MotionErrorProfile {
    explicit MotionErrorProfile(MemoryResource* r = std::pmr::get_default_resource()) : levels(r), errors(r) {}
    Array<uint32_t> levels;
    Array<MotionError> errors;
};

// The levels with 100%, 75%, 50%, 25% and 10% of the keys and the coarsest (two-key)
// level, without repeats: what `mlod motion` reports. Writes up to 6 levels, returns the count.
uint32_t standardLevels(const MotionTree& tree, uint32_t out_levels[6]) noexcept;

// Measures every level of `levels` (increasing) against level 0.
Result measureErrorProfile(const Skeleton& skeleton, const Clip& clip, const MotionTree& tree, const uint32_t* levels,
                           uint32_t level_count, const MotionErrorOptions& options, const Logger& log,
                           MotionErrorProfile& out);

// The coarsest profiled level whose max error, and that of every finer profiled level,
// is at most `max_error` (level 0 when none is). Negative or NaN bound: InvalidArgument.
Result levelForErrorBound(const MotionErrorProfile& profile, float max_error, const Logger& log, uint32_t& out_level);

// What the run-time keeps per clip.
struct MotionLodOptions {
    MotionTreeOptions tree;
    // Levels materialized as compact key arrays, at t = i / (count - 1) of levelForFraction
    // (count 1: only the full clip). 0 is taken as 1.
    uint32_t materialized_levels = 6;
};

struct ClipMotionLod {
    explicit ClipMotionLod(MemoryResource* r = std::pmr::get_default_resource()) : tree(r), levels(r) {}
    MotionTree tree;
    Array<MotionKeys> levels;  // finest first; levels[0] is the full clip
};

Result buildClipMotionLod(const Skeleton& skeleton, const Clip& clip, const MotionLodOptions& options,
                          const Logger& log, ClipMotionLod& out);

// The materialized level for detail alpha in [0, 1] (clamped; NaN reads as 0): the one
// with the fewest keys that still has at least keys(alpha) keys, so a character never
// gets coarser motion than alpha asks for. Monotone in alpha. Allocation: none.
uint32_t materializedLevelForAlpha(const ClipMotionLod& lod, float alpha) noexcept;

}  // namespace mlod
