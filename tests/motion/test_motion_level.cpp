// Level choice by fraction, key count and error bound; the per-clip bundle.
#include <catch2/catch.hpp>

#include <cmath>

#include "motion/motion_fixtures.hpp"
#include "mlod/motion/motion_level.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

struct Fixture {
    Asset asset;
    MotionTree tree;
    explicit Fixture(uint32_t keys) {
        test::makeChain(asset, 5);
        test::addSwingClip(asset, keys);
        REQUIRE(buildMotionTree(asset.skeleton, asset.clips[0], {}, Logger{}, tree) == Result::Ok);
    }
};

}  // namespace

TEST_CASE("level for a fraction is monotone, 0 is every key, 1 the two ends", "[motion]") {
    Fixture fx(200);
    uint32_t level = 99;
    REQUIRE(levelForFraction(fx.tree, 0.0f, Logger{}, level) == Result::Ok);
    CHECK(level == 0);
    REQUIRE(levelForFraction(fx.tree, 1.0f, Logger{}, level) == Result::Ok);
    CHECK(fx.tree.keyCountAt(level) == 2);
    REQUIRE(levelForFraction(fx.tree, 7.0f, Logger{}, level) == Result::Ok);  // clamps
    CHECK(fx.tree.keyCountAt(level) == 2);
    REQUIRE(levelForFraction(fx.tree, 0.5f, Logger{}, level) == Result::Ok);
    CHECK(fx.tree.keyCountAt(level) == 20);  // sqrt(200 * 2)
    uint32_t previous = 0;
    for (int i = 0; i <= 1000; ++i) {
        REQUIRE(levelForFraction(fx.tree, i / 1000.0f, Logger{}, level) == Result::Ok);
        CHECK(level >= previous);
        // Continuous: a step of 0.001 in t moves the key count by under 1%.
        CHECK(fx.tree.keyCountAt(previous) - fx.tree.keyCountAt(level) <= 1 + fx.tree.keyCountAt(previous) / 100);
        previous = level;
    }
    test::CapturedLog log;
    CHECK(levelForFraction(fx.tree, std::nanf(""), log.logger(), level) == Result::InvalidArgument);
    CHECK(log.contains("NaN"));
}

TEST_CASE("level for a key count", "[motion]") {
    Fixture fx(50);
    uint32_t level = 0;
    REQUIRE(levelForKeyCount(fx.tree, 17, Logger{}, level) == Result::Ok);
    CHECK(fx.tree.keyCountAt(level) == 17);
    REQUIRE(levelForKeyCount(fx.tree, 1000, Logger{}, level) == Result::Ok);
    CHECK(level == 0);
    REQUIRE(levelForKeyCount(fx.tree, 1, Logger{}, level) == Result::Ok);
    CHECK(fx.tree.keyCountAt(level) == 2);
    test::CapturedLog log;
    CHECK(levelForKeyCount(fx.tree, 0, log.logger(), level) == Result::InvalidArgument);
    CHECK(log.contains("at least one key"));
}

TEST_CASE("level for an error bound takes the coarsest level within it", "[motion]") {
    Fixture fx(120);
    uint32_t levels[6];
    const uint32_t count = standardLevels(fx.tree, levels);
    REQUIRE(count == 6);
    CHECK(levels[0] == 0);
    CHECK(fx.tree.keyCountAt(levels[5]) == 2);
    MotionErrorProfile profile;
    REQUIRE(measureErrorProfile(fx.asset.skeleton, fx.asset.clips[0], fx.tree, levels, count, {}, Logger{}, profile) ==
            Result::Ok);
    REQUIRE(profile.levels.size() == count);
    CHECK(profile.errors[0].max_error == 0.0f);
    uint32_t level = 99;
    REQUIRE(levelForErrorBound(profile, 0.0f, Logger{}, level) == Result::Ok);
    CHECK(level == 0);
    REQUIRE(levelForErrorBound(profile, 1e9f, Logger{}, level) == Result::Ok);
    CHECK(level == levels[5]);
    const float mid = profile.errors[2].max_error;
    REQUIRE(levelForErrorBound(profile, mid, Logger{}, level) == Result::Ok);
    CHECK(level >= levels[2]);
    for (size_t i = 0; i < profile.levels.size(); ++i)
        if (profile.levels[i] <= level) CHECK(profile.errors[i].max_error <= mid);
    test::CapturedLog log;
    CHECK(levelForErrorBound(profile, -1.0f, log.logger(), level) == Result::InvalidArgument);
    CHECK(levelForErrorBound(profile, std::nanf(""), log.logger(), level) == Result::InvalidArgument);
    CHECK(log.contains("negative or NaN"));
    const uint32_t unordered[2] = {5, 3};
    CHECK(measureErrorProfile(fx.asset.skeleton, fx.asset.clips[0], fx.tree, unordered, 2, {}, log.logger(), profile) ==
          Result::InvalidArgument);
}

TEST_CASE("clip motion LoD materializes finest-first levels; alpha picks monotonically", "[motion]") {
    Fixture fx(300);
    ClipMotionLod lod;
    MotionLodOptions opt;
    opt.materialized_levels = 5;
    REQUIRE(buildClipMotionLod(fx.asset.skeleton, fx.asset.clips[0], opt, Logger{}, lod) == Result::Ok);
    REQUIRE(lod.levels.size() == 5);
    CHECK(lod.levels[0].level == 0);
    CHECK(lod.levels[4].keyCount() == 2);
    for (size_t i = 1; i < lod.levels.size(); ++i) CHECK(lod.levels[i].keyCount() < lod.levels[i - 1].keyCount());
    CHECK(materializedLevelForAlpha(lod, 0.0f) == 0);
    CHECK(materializedLevelForAlpha(lod, 1.0f) == 4);
    CHECK(materializedLevelForAlpha(lod, std::nanf("")) == 0);
    uint32_t previous = 0;
    for (int i = 0; i <= 100; ++i) {
        const uint32_t m = materializedLevelForAlpha(lod, i / 100.0f);
        CHECK(m >= previous);
        uint32_t wanted = 0;
        REQUIRE(levelForFraction(lod.tree, i / 100.0f, Logger{}, wanted) == Result::Ok);
        CHECK(lod.levels[m].keyCount() >= lod.tree.keyCountAt(wanted));  // never coarser than asked
        previous = m;
    }
    // A short clip repeats levels: they are not materialized twice.
    Fixture small(3);
    REQUIRE(buildClipMotionLod(small.asset.skeleton, small.asset.clips[0], opt, Logger{}, lod) == Result::Ok);
    CHECK(lod.levels.size() == 2);
}
