// The compression-style error: zero where nothing was removed, growing as keys drop.
#include <catch2/catch.hpp>

#include "motion/motion_fixtures.hpp"
#include "mlod/motion/motion_level.hpp"
#include "support/test_support.hpp"

using namespace mlod;

TEST_CASE("motion error is zero at level 0 and for a still clip", "[motion]") {
    Asset a;
    test::makeChain(a, 6);
    test::addSwingClip(a, 60);
    test::addSwingClip(a, 60, 30.0f, true, "still");
    for (const Clip& clip : a.clips) {
        MotionTree tree;
        REQUIRE(buildMotionTree(a.skeleton, clip, {}, Logger{}, tree) == Result::Ok);
        const uint32_t levels[2] = {0, tree.levelCount() - 1};
        MotionErrorProfile profile;
        REQUIRE(measureErrorProfile(a.skeleton, clip, tree, levels, 2, {}, Logger{}, profile) == Result::Ok);
        CHECK(profile.errors[0].max_error == 0.0f);
        CHECK(profile.errors[0].samples == 119);
        if (clip.name == "still") {
            CHECK(tree.keyCountAt(levels[1]) == 2);
            CHECK(profile.errors[1].max_error == 0.0f);
        } else {
            CHECK(profile.errors[1].max_error > 0.01f);
            CHECK(profile.errors[1].mean_error <= profile.errors[1].p99_error);
            CHECK(profile.errors[1].p99_error <= profile.errors[1].max_error);
        }
    }
}

TEST_CASE("motion error grows with the virtual vertex distance and as keys drop", "[motion]") {
    Asset a;
    test::makeChain(a, 6);
    const Clip& clip = test::addSwingClip(a, 150);
    for (MergeCost cost : {MergeCost::PairEnergy, MergeCost::Deviation, MergeCost::ModelSpace}) {
        MotionTree tree;
        MotionTreeOptions topt;
        topt.cost = cost;
        REQUIRE(buildMotionTree(a.skeleton, clip, topt, Logger{}, tree) == Result::Ok);
        uint32_t levels[6];
        const uint32_t count = standardLevels(tree, levels);
        MotionErrorProfile near_probe, far_probe;
        MotionErrorOptions far_opt;
        far_opt.virtual_vertex_distance = 1.0f;
        REQUIRE(measureErrorProfile(a.skeleton, clip, tree, levels, count, {}, Logger{}, near_probe) == Result::Ok);
        REQUIRE(measureErrorProfile(a.skeleton, clip, tree, levels, count, far_opt, Logger{}, far_probe) == Result::Ok);
        for (uint32_t i = 1; i < count; ++i) {
            CHECK(near_probe.errors[i].max_error >= near_probe.errors[i - 1].max_error);
            CHECK(near_probe.errors[i].mean_error >= near_probe.errors[i - 1].mean_error);
            CHECK(far_probe.errors[i].max_error >= near_probe.errors[i].max_error);
        }
    }
}

TEST_CASE("motion error rejects mismatched levels and a bad distance", "[motion]") {
    Asset a;
    test::makeChain(a, 3);
    const Clip& clip = test::addSwingClip(a, 20);
    MotionTree tree;
    REQUIRE(buildMotionTree(a.skeleton, clip, {}, Logger{}, tree) == Result::Ok);
    MotionKeys full, other;
    REQUIRE(buildLevelKeys(tree, clip, 0, Logger{}, full) == Result::Ok);
    REQUIRE(buildUniformKeys(clip, 3, 5, Logger{}, other) == Result::Ok);
    MotionError e;
    test::CapturedLog log;
    MotionErrorOptions bad;
    bad.virtual_vertex_distance = 0.0f;
    CHECK(measureMotionError(a.skeleton, full, other, bad, log.logger(), e) == Result::InvalidArgument);
    CHECK(log.contains("not positive"));
    other.sample_rate = 60.0f;
    CHECK(measureMotionError(a.skeleton, full, other, {}, log.logger(), e) == Result::InvalidArgument);
    Asset bigger;
    test::makeChain(bigger, 4);
    CHECK(measureMotionError(bigger.skeleton, full, full, {}, log.logger(), e) == Result::InvalidArgument);
}

TEST_CASE("uniform resampling keeps the ends and rejects bad key counts", "[motion]") {
    Asset a;
    test::makeChain(a, 3);
    const Clip& clip = test::addSwingClip(a, 31);
    MotionKeys u;
    REQUIRE(buildUniformKeys(clip, 3, 7, Logger{}, u) == Result::Ok);
    CHECK(u.keyCount() == 7);
    CHECK(u.positions.front() == 0.0f);
    CHECK(u.positions.back() == 30.0f);
    CHECK(u.positions[1] == 5.0f);  // every 5th key: exact copies
    CHECK(test::sameBits(u.row(1), &clip.key(5, 0, 3), 3));
    test::CapturedLog log;
    CHECK(buildUniformKeys(clip, 3, 1, log.logger(), u) == Result::InvalidArgument);
    CHECK(buildUniformKeys(clip, 3, 32, log.logger(), u) == Result::InvalidArgument);
    CHECK(log.contains("outside 2..31"));
}
