// The default level sets of a character type (default_levels.hpp).
#include "mlod/offline/default_levels.hpp"

#include <algorithm>
#include <cmath>

#include "mlod/runtime/lod_control.hpp"

namespace mlod {

uint32_t geometricLevelCount(float floor_ratio, uint32_t cap) noexcept {
    if (!(floor_ratio > 0.0f) || floor_ratio >= 1.0f) return 1;
    const double steps = std::ceil(std::log(1.0 / floor_ratio) / std::log(1.0 / kLevelStep) - 1e-9);
    return static_cast<uint32_t>(std::min<double>(1.0 + steps, std::max(cap, 1u)));
}

float geometricLevelRatio(float floor_ratio, uint32_t l, uint32_t count) noexcept {
    if (count < 2 || l == 0) return 1.0f;
    if (l + 1 >= count) return floor_ratio;
    return static_cast<float>(std::pow(static_cast<double>(floor_ratio), static_cast<double>(l) / (count - 1)));
}

uint32_t skeletonLevelCap(uint32_t joints) noexcept {
    const uint32_t by_budget = joints ? kSkeletonLevelJointBudget / joints : kMaxAutoLevels;
    return std::min(kMaxAutoLevels, std::max(4u, by_budget));
}

uint32_t skeletonTypeLevels(const SkeletonLod& skeleton, int32_t clip, uint32_t requested, uint32_t joints,
                            uint32_t* out) noexcept {
    const DropOrder& order = skeleton.dropOrder(clip);
    if (requested != kAutoLevels) {
        for (uint32_t l = 0; l < requested; ++l)
            out[l] = order.levelFor(requested > 1 ? static_cast<float>(l) / static_cast<float>(requested - 1) : 0.0f);
        return requested;
    }
    // Level 0, then the last level of each run of equal max error (same error, fewer joints).
    // Equal within kLevelErrorNoise of the coarsest level's error: steps below that are float
    // noise of the measurement (and the fitted holds), not a visible difference, and they move
    // with the order of the file's vertices.
    const uint32_t n = order.levelCount();
    const float noise = kLevelErrorNoise * skeleton.levelError(clip, n - 1).max_m;
    const auto runs = [&](auto&& keep) {  // calls keep(l) for the last level of each run after level 0
        float start = n > 1 ? skeleton.levelError(clip, 1).max_m : 0.0f;  // the current run's first error
        for (uint32_t l = 1; l < n; ++l) {
            if (l + 1 < n && !(skeleton.levelError(clip, l + 1).max_m > start + noise)) continue;
            keep(l);
            if (l + 1 < n) start = skeleton.levelError(clip, l + 1).max_m;
        }
    };
    const uint32_t cap = skeletonLevelCap(joints);
    uint32_t steps = 0;  // distinct steps after level 0, counted first so the thinning is even
    runs([&](uint32_t) { ++steps; });
    out[0] = 0;
    uint32_t count = 1, step = 0;
    const uint32_t room = cap - 1;
    runs([&](uint32_t l) {
        ++step;  // step-th distinct step of `steps`; keep it when it reaches the next even slot
        if (steps <= room || static_cast<uint64_t>(step) * room >= static_cast<uint64_t>(count) * steps)
            out[count++] = l;
    });
    return count;
}

Result buildTypeMeshLevels(const MeshLod& lod, uint32_t requested, const Logger& log, SharedMeshLevels& out) {
    if (requested != kAutoLevels) return buildSharedMeshLevels(lod, requested, log, out);
    const float floor_ratio = lod.reachableRatio();
    const uint32_t n = geometricLevelCount(floor_ratio, kMaxAutoLevels);
    float ratios[kMaxAutoLevels];
    for (uint32_t l = 0; l < n; ++l) ratios[l] = geometricLevelRatio(floor_ratio, l, n);
    return buildSharedMeshLevelsAtRatios(lod, ratios, n, log, out);
}

uint32_t motionTypeLevels(uint32_t keys, uint32_t requested) noexcept {
    if (requested != kAutoLevels) return requested;
    if (keys <= 2) return 1;
    return geometricLevelCount(2.0f / static_cast<float>(keys), kMaxAutoLevels);
}

}  // namespace mlod
