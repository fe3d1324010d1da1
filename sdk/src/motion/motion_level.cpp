#include "mlod/motion/motion_level.hpp"

#include <algorithm>
#include <cmath>

namespace mlod {
namespace {

uint32_t minKeys(const MotionTree& tree) noexcept { return tree.key_count < 2 ? tree.key_count : 2u; }

uint32_t keysForFraction(const MotionTree& tree, float t) noexcept {
    t = std::clamp(t, 0.0f, 1.0f);
    const double k = static_cast<double>(tree.key_count), m = static_cast<double>(minKeys(tree));
    const double keys = std::pow(k, 1.0 - t) * std::pow(m, static_cast<double>(t));
    return std::clamp(static_cast<uint32_t>(std::lround(keys)), minKeys(tree), tree.key_count);
}

uint32_t levelWithKeys(const MotionTree& tree, uint32_t keys) noexcept {
    keys = std::clamp(keys, minKeys(tree), tree.key_count);
    return tree.key_count - keys;
}

}  // namespace

Result levelForFraction(const MotionTree& tree, float t, const Logger& log, uint32_t& out_level) {
    if (std::isnan(t)) return fail(log, Result::InvalidArgument, "motion level: the fraction is NaN");
    if (tree.key_count == 0) return fail(log, Result::InvalidArgument, "motion level: the tree is empty");
    out_level = levelWithKeys(tree, keysForFraction(tree, t));
    return Result::Ok;
}

Result levelForKeyCount(const MotionTree& tree, uint32_t keys, const Logger& log, uint32_t& out_level) {
    if (keys == 0) return fail(log, Result::InvalidArgument, "motion level: a level needs at least one key");
    if (tree.key_count == 0) return fail(log, Result::InvalidArgument, "motion level: the tree is empty");
    out_level = levelWithKeys(tree, keys);
    return Result::Ok;
}

uint32_t standardLevels(const MotionTree& tree, uint32_t out_levels[6]) noexcept {
    const double percents[5] = {100, 75, 50, 25, 10};
    uint32_t count = 0;
    auto add = [&](uint32_t level) {
        if (count == 0 || out_levels[count - 1] < level) out_levels[count++] = level;
    };
    for (double p : percents)
        add(levelWithKeys(tree, static_cast<uint32_t>(std::lround(tree.key_count * p / 100.0))));
    add(tree.levelCount() - 1);
    return count;
}

Result measureErrorProfile(const Skeleton& skeleton, const Clip& clip, const MotionTree& tree, const uint32_t* levels,
                           uint32_t level_count, const MotionErrorOptions& options, const Logger& log,
                           MotionErrorProfile& out) {
    MemoryResource* r = out.levels.get_allocator().resource();
    MotionKeys full(r), reduced(r);
    Result res = buildLevelKeys(tree, clip, 0, log, full);
    out.levels.clear();
    out.errors.clear();
    for (uint32_t i = 0; ok(res) && i < level_count; ++i) {
        if (i > 0 && levels[i] <= levels[i - 1])
            return fail(log, Result::InvalidArgument, "motion error profile: levels must increase (%u after %u)",
                        levels[i], levels[i - 1]);
        res = buildLevelKeys(tree, clip, levels[i], log, reduced);
        MotionError e;
        if (ok(res)) res = measureMotionError(skeleton, full, reduced, options, log, e);
        if (ok(res)) {
            out.levels.push_back(levels[i]);
            out.errors.push_back(e);
        }
    }
    if (!ok(res)) {
        out.levels.clear();
        out.errors.clear();
    }
    return res;
}

Result levelForErrorBound(const MotionErrorProfile& profile, float max_error, const Logger& log, uint32_t& out_level) {
    if (!(max_error >= 0.0f)) return fail(log, Result::InvalidArgument, "motion level: error bound %g is negative or NaN",
                                          static_cast<double>(max_error));
    uint32_t level = 0;
    for (size_t i = 0; i < profile.levels.size(); ++i) {
        if (profile.errors[i].max_error > max_error) break;
        level = profile.levels[i];
    }
    out_level = level;
    return Result::Ok;
}

Result buildClipMotionLod(const Skeleton& skeleton, const Clip& clip, const MotionLodOptions& options,
                          const Logger& log, ClipMotionLod& out) {
    MemoryResource* r = out.levels.get_allocator().resource();
    out.levels.clear();
    Result res = buildMotionTree(skeleton, clip, options.tree, log, out.tree);
    if (!ok(res)) return res;
    const uint32_t count = std::max(1u, options.materialized_levels);
    for (uint32_t i = 0; i < count; ++i) {
        uint32_t level = 0;
        if (count > 1) levelForFraction(out.tree, static_cast<float>(i) / static_cast<float>(count - 1), log, level);
        if (!out.levels.empty() && out.levels.back().level >= level) continue;  // short clips repeat levels
        out.levels.emplace_back(r);
        res = buildLevelKeys(out.tree, clip, level, log, out.levels.back());
        if (!ok(res)) {
            out.levels.clear();
            return res;
        }
    }
    return Result::Ok;
}

uint32_t materializedLevelForAlpha(const ClipMotionLod& lod, float alpha) noexcept {
    if (lod.levels.empty() || lod.tree.key_count == 0) return 0;
    if (std::isnan(alpha)) alpha = 0.0f;
    const uint32_t wanted = keysForFraction(lod.tree, alpha);
    uint32_t chosen = 0;
    for (uint32_t i = 0; i < lod.levels.size(); ++i)
        if (lod.levels[i].keyCount() >= wanted) chosen = i;
    return chosen;
}

}  // namespace mlod
