// Update-rate LoD: k(alpha) continuous and monotone, exact at alpha 0, close otherwise.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "motion/motion_fixtures.hpp"
#include "mlod/motion/motion_level.hpp"
#include "mlod/motion/update_rate.hpp"
#include "support/test_support.hpp"

using namespace mlod;

TEST_CASE("update interval is continuous and monotone in alpha", "[motion]") {
    UpdateRateOptions opt;
    opt.max_interval_frames = 6.0f;
    CHECK(updateIntervalFrames(0.0f, opt) == 1.0f);
    CHECK(updateIntervalFrames(1.0f, opt) == 6.0f);
    CHECK(updateIntervalFrames(-3.0f, opt) == 1.0f);
    CHECK(updateIntervalFrames(3.0f, opt) == 6.0f);
    CHECK(updateIntervalFrames(std::nanf(""), opt) == 1.0f);
    float previous = 1.0f;
    for (int i = 0; i <= 1000; ++i) {
        const float k = updateIntervalFrames(i / 1000.0f, opt);
        CHECK(k >= previous);
        CHECK(k - previous <= 0.0051f);  // continuous: slope 5 per unit alpha
        previous = k;
    }
    opt.max_interval_frames = 0.0f;
    CHECK(updateIntervalFrames(1.0f, opt) == 1.0f);
}

TEST_CASE("update-rate playback: exact at alpha 0, exact at its sample times, close between", "[motion]") {
    Asset a;
    test::makeChain(a, 5);
    const Clip& clip = test::addSwingClip(a, 90);
    MotionTree tree;
    REQUIRE(buildMotionTree(a.skeleton, clip, {}, Logger{}, tree) == Result::Ok);
    MotionKeys keys;
    REQUIRE(buildLevelKeys(tree, clip, 0, Logger{}, keys) == Result::Ok);
    const float dt = 1.0f / 60.0f;
    std::vector<Transform> cache(10), out(5), direct(5);
    for (float alpha : {0.0f, 0.5f, 1.0f}) {
        UpdateRateOptions opt;
        opt.max_interval_frames = 5.0f;
        UpdateRateState state;
        const float k = updateIntervalFrames(alpha, opt);
        // Clamped playback over the clip (a loop of this non-looping clip would blend across the seam).
        const float h = k * dt;
        for (int f = 0; f * dt < clip.duration; ++f) {
            const float t = f * dt;
            REQUIRE(sampleUpdateRate(keys, t, dt, alpha, opt, MotionSampleOptions{false}, state, cache.data(), 10,
                                     out.data(), 5, Logger{}) == Result::Ok);
            REQUIRE(sampleMotion(keys, t, MotionSampleOptions{false}, nullptr, direct.data(), 5, Logger{}) == Result::Ok);
            if (alpha == 0.0f || t == state.time_a) CHECK(test::sameBits(out.data(), direct.data(), 5));
            for (uint32_t j = 0; j < 5; ++j) {
                // A chord over h seconds misses a curve of angular acceleration A by at most A h^2 / 8;
                // this clip's A stays under 16 rad/s^2 (keys are 1/30 s apart: 2e-3 rad of key-level slack).
                const float dot = std::fabs(glm::dot(out[j].rotation, direct[j].rotation));
                CHECK(2.0f * std::acos(std::min(1.0f, dot)) <= 2e-3f + 2.0f * h * h);
            }
        }
    }
}

TEST_CASE("update-rate playback re-samples after a jump and rejects bad input", "[motion]") {
    Asset a;
    test::makeChain(a, 3);
    const Clip& clip = test::addSwingClip(a, 30);
    MotionTree tree;
    REQUIRE(buildMotionTree(a.skeleton, clip, {}, Logger{}, tree) == Result::Ok);
    MotionKeys keys;
    REQUIRE(buildLevelKeys(tree, clip, 0, Logger{}, keys) == Result::Ok);
    std::vector<Transform> cache(6), out(3), direct(3);
    UpdateRateState state;
    UpdateRateOptions opt;
    const float dt = 1.0f / 30.0f;
    REQUIRE(sampleUpdateRate(keys, 0.5f, dt, 1.0f, opt, {}, state, cache.data(), 6, out.data(), 3, Logger{}) == Result::Ok);
    REQUIRE(sampleUpdateRate(keys, 0.1f, dt, 1.0f, opt, {}, state, cache.data(), 6, out.data(), 3, Logger{}) == Result::Ok);
    CHECK(state.time_a == 0.1f);  // backwards: both poses re-sampled
    REQUIRE(sampleMotion(keys, 0.1f, {}, nullptr, direct.data(), 3, Logger{}) == Result::Ok);
    CHECK(test::sameBits(out.data(), direct.data(), 3));
    test::CapturedLog log;
    CHECK(sampleUpdateRate(keys, std::nanf(""), dt, 1.0f, opt, {}, state, cache.data(), 6, out.data(), 3, log.logger()) ==
          Result::InvalidArgument);
    CHECK(sampleUpdateRate(keys, 0.0f, 0.0f, 1.0f, opt, {}, state, cache.data(), 6, out.data(), 3, log.logger()) ==
          Result::InvalidArgument);
    CHECK(log.contains("frame step"));
    CHECK(sampleUpdateRate(keys, 0.0f, dt, 1.0f, opt, {}, state, cache.data(), 5, out.data(), 3, log.logger()) ==
          Result::InvalidArgument);
    CHECK(log.contains("pose cache"));
}
