// How many levels a character type builds per layer when the caller leaves the count to
// it (kAutoLevels, the default), and where they sit. With every level's error measured the
// screen-error controller can use many fine steps, so the defaults are:
//   skeleton  every drop-order level where the measured max error rises (the coarsest of each
//             run of equal error), at most skeletonLevelCap(joints);
//   mesh      triangle ratios 1, s, s^2, ... (s = kLevelStep) down to the mesh layer's floor
//             (MeshLod::reachableRatio), the floor itself last;
//   motion    key counts K, K s, K s^2, ... down to 2 keys (levelForFraction's geometric map).
// Bounds: a geometric series of ratio s sums to at most 1 / (1 - s) = 3.42 times its first
// term, so the mesh index buffers, the CPU skinning streams of one joint merge and the
// materialized keys of one clip cost at most 3.42 times their full-detail size; the
// reduced skeletons of one clip at most kSkeletonLevelJointBudget joint entries (or 4 levels).
#pragma once
#include <cstdint>

#include "mlod/mesh/shared_mesh_levels.hpp"
#include "mlod/skeleton/skeleton_lod.hpp"

namespace mlod {

constexpr uint32_t kAutoLevels = 0;             // CharacterTypeOptions: let the type choose
constexpr float kLevelStep = 0.70710678f;       // each geometric level keeps 1/sqrt(2) of the previous
constexpr uint32_t kSkeletonLevelJointBudget = 1u << 16;  // per clip: levels * joints
// At most this many default levels per layer: 24 geometric steps span 4096x, and the crowd
// context's default alpha hysteresis (0.02, distance and screen-size metrics) needs
// hysteresis * levels < 0.5.
constexpr uint32_t kMaxAutoLevels = 24;
// Skeleton levels whose max errors differ by at most this fraction of the clip's coarsest
// level's error count as one run (default levels keep its coarsest): float noise of the
// measurement and of the fitted holds (about 1e-6 m on 1-2 m characters), far below a pixel
// (1e-5 of a 2 m error is 0.02 mm: a hundredth of a pixel at 1 m, 1080p, 60 degrees).
constexpr float kLevelErrorNoise = 1e-5f;

// Levels of a geometric series from 1 down to `floor_ratio` (in (0, 1]) with step at most
// kLevelStep: 1 + ceil(log(1 / floor) / log(1 / kLevelStep)), at most `cap`.
uint32_t geometricLevelCount(float floor_ratio, uint32_t cap) noexcept;
// Ratio of level `l` of `count` geometric levels down to `floor_ratio`: floor^(l / (count - 1)).
float geometricLevelRatio(float floor_ratio, uint32_t l, uint32_t count) noexcept;

// Reduced skeletons a type keeps per clip at most: max(4, budget / joints), at most kMaxAutoLevels.
uint32_t skeletonLevelCap(uint32_t joints) noexcept;

// The drop-order levels of `clip` a type uses: `requested` levels at thresholds i / (n - 1)
// (the explicit count), or for kAutoLevels level 0 and then the coarsest level of every run
// of equal measured max error (within kLevelErrorNoise), thinned evenly (the coarsest kept) to skeletonLevelCap.
// Writes at most max(requested, cap) levels (ascending) to `out`, returns how many.
uint32_t skeletonTypeLevels(const SkeletonLod& skeleton, int32_t clip, uint32_t requested, uint32_t joints,
                            uint32_t* out) noexcept;

// The shared mesh levels of a type: `requested` levels spaced evenly (buildSharedMeshLevels),
// or for kAutoLevels geometric ratios down to lod.reachableRatio() (repeats skipped), at
// most kMaxAutoLevels.
Result buildTypeMeshLevels(const MeshLod& lod, uint32_t requested, const Logger& log, SharedMeshLevels& out);

// Materialized motion levels for a clip of `keys` keys: `requested`, or for kAutoLevels
// geometric key counts down to 2 keys (1 for a one-key clip), at most kMaxAutoLevels.
uint32_t motionTypeLevels(uint32_t keys, uint32_t requested) noexcept;

}  // namespace mlod
