// Per-track key selection: exact at zero removals, still tracks go first, cursors exact.
#include <catch2/catch.hpp>

#include <vector>

#include "motion/motion_fixtures.hpp"
#include "mlod/motion/motion_error.hpp"
#include "mlod/motion/track_keys.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

struct TrackSource {
    const TrackKeys* keys;
    std::vector<uint32_t> cursors;
};

Result sampleTracks(void* user, float time, Transform* out, uint32_t count) {
    auto* s = static_cast<TrackSource*>(user);
    return sampleTrackKeys(*s->keys, time, MotionSampleOptions{false}, s->cursors.data(), out, count, Logger{});
}

}  // namespace

TEST_CASE("per-track keys: all kept reproduces the clip, cursors equal random access", "[motion]") {
    Asset a;
    test::makeChain(a, 5);
    Clip& clip = test::addSwingClip(a, 80);
    // Joint 3 holds still: its track must lose every interior key first, at zero cost.
    for (uint32_t k = 0; k < 80; ++k) clip.keys[k * 5 + 3] = a.skeleton.bind_local[3];
    TrackKeyTree tree;
    REQUIRE(buildTrackKeyTree(a.skeleton, clip, {}, Logger{}, tree) == Result::Ok);
    REQUIRE(tree.removalCount() == 5u * 78u);
    for (uint32_t s = 0; s < 78; ++s) {
        CHECK(tree.removal_joint[s] == 3);
        CHECK(tree.removal_cost[s] == 0.0f);
    }
    TrackKeys keys;
    REQUIRE(buildTrackKeys(tree, clip, 0, Logger{}, keys) == Result::Ok);
    CHECK(keys.storedKeys() == 400);
    std::vector<Transform> out(5), ref(5);
    for (uint32_t k = 0; k < 80; ++k) {
        REQUIRE(sampleTrackKeys(keys, clip.keyTime(k), MotionSampleOptions{false}, nullptr, out.data(), 5, Logger{}) ==
                Result::Ok);
        CHECK(test::sameBits(out.data(), &clip.key(k, 0, 5), 5));
    }
    REQUIRE(buildTrackKeys(tree, clip, 200, Logger{}, keys) == Result::Ok);
    CHECK(keys.storedKeys() == 200);
    std::vector<uint32_t> cursors(5, 0);
    for (int f = 0; f < 400; ++f) {
        const float t = f / 60.0f;
        REQUIRE(sampleTrackKeys(keys, t, MotionSampleOptions{true}, cursors.data(), out.data(), 5, Logger{}) == Result::Ok);
        REQUIRE(sampleTrackKeys(keys, t, MotionSampleOptions{true}, nullptr, ref.data(), 5, Logger{}) == Result::Ok);
        CHECK(test::sameBits(out.data(), ref.data(), 5));
    }
    // Error grows as track keys drop.
    MotionTree whole;
    REQUIRE(buildMotionTree(a.skeleton, clip, {}, Logger{}, whole) == Result::Ok);
    MotionKeys full;
    REQUIRE(buildLevelKeys(whole, clip, 0, Logger{}, full) == Result::Ok);
    float previous = -1.0f;
    for (uint32_t removals : {0u, 100u, 250u, tree.removalCount()}) {
        REQUIRE(buildTrackKeys(tree, clip, removals, Logger{}, keys) == Result::Ok);
        TrackSource src{&keys, std::vector<uint32_t>(5, 0)};
        MotionError e;
        REQUIRE(measurePoseError(a.skeleton, full, PoseSource{sampleTracks, &src}, {}, Logger{}, e) == Result::Ok);
        if (removals == 0) CHECK(e.max_error == 0.0f);
        CHECK(e.max_error >= previous);
        previous = e.max_error;
    }
}

TEST_CASE("per-track keys reject bad input", "[motion]") {
    Asset a;
    test::makeChain(a, 3);
    const Clip& clip = test::addSwingClip(a, 10);
    TrackKeyTree tree;
    REQUIRE(buildTrackKeyTree(a.skeleton, clip, {}, Logger{}, tree) == Result::Ok);
    TrackKeys keys;
    test::CapturedLog log;
    CHECK(buildTrackKeys(tree, clip, tree.removalCount() + 1, log.logger(), keys) == Result::InvalidArgument);
    CHECK(log.contains("out of range"));
    REQUIRE(buildTrackKeys(tree, clip, 3, Logger{}, keys) == Result::Ok);
    std::vector<Transform> out(3);
    CHECK(sampleTrackKeys(keys, std::nanf(""), {}, nullptr, out.data(), 3, log.logger()) == Result::InvalidArgument);
    CHECK(sampleTrackKeys(keys, 0.0f, {}, nullptr, out.data(), 2, log.logger()) == Result::InvalidArgument);
    Asset other;
    test::makeChain(other, 4);
    CHECK(buildTrackKeyTree(other.skeleton, clip, {}, log.logger(), tree) == Result::InvalidArgument);
}
