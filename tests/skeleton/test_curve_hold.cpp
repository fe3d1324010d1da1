// The Curve hold (issue 10, docs/skeleton_lod.md "A hold that varies over the clip"): a removed
// joint's fitted hold per window of the clip, a reduced skeleton per (level, window).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "skeleton/skeleton_pose_error.hpp"
#include "mlod/skeleton/skeleton_lod.hpp"
#include "support/generated_rigs.hpp"
#include "support/stepped_tube.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

SkeletonLodOptions curveOptions() {
    SkeletonLodOptions o;
    o.hold = SkeletonHold::Curve;
    return o;
}

}  // namespace

TEST_CASE("hold window: key k is in window floor(k K / keys), clamped, wrapped, NaN to 0", "[skeleton][curve_hold]") {
    Clip c;
    c.key_count = 10;
    c.sample_rate = 30.0f;
    c.duration = 9.0f / 30.0f;
    const uint32_t expected[10] = {0, 0, 0, 1, 1, 2, 2, 2, 3, 3};
    for (uint32_t k = 0; k < 10; ++k) CHECK(holdWindow(c, c.keyTime(k), false, 4) == expected[k]);
    CHECK(holdWindow(c, 2.5f / 30.0f, false, 4) == 1);  // between keys: the key position's window
    CHECK(holdWindow(c, -1.0f, false, 4) == 0);
    CHECK(holdWindow(c, 5.0f, false, 4) == 3);
    CHECK(holdWindow(c, c.duration + c.keyTime(3), true, 4) == 1);  // wrapped onto key 3
    CHECK(holdWindow(c, std::numeric_limits<float>::quiet_NaN(), false, 4) == 0);
    CHECK(holdWindow(c, c.keyTime(9), false, 1) == 0);
    c.key_count = 0;
    CHECK(holdWindow(c, 0.1f, false, 4) == 0);
}

TEST_CASE("curve hold: each window holds the clip's value there and beats the constant on a stepped joint",
          "[skeleton][curve_hold]") {
    Asset a;
    test::makeSteppedTube(a, 48);
    SkeletonLod fitted, curve;
    REQUIRE(fitted.build(a, Logger{}) == Result::Ok);
    REQUIRE(curve.build(a, curveOptions(), Logger{}) == Result::Ok);
    REQUIRE(curve.holdWindows() == kHoldCurveKeys);
    REQUIRE(fitted.holdWindows() == 1);
    const uint32_t last = curve.levelCount(0) - 1;
    REQUIRE(curve.dropOrder(0).removedCount(last) == 2);  // both non-root joints go at the coarsest level
    REQUIRE(fitted.dropOrder(0).removedCount(fitted.levelCount(0) - 1) == 2);
    // The curve's value at its keys: window w holds the tip's rotation of the keys in w.
    for (uint32_t w = 0; w < kHoldCurveKeys; ++w) {
        INFO("window " << w);
        const Quat want = glm::angleAxis(test::kSteppedTubeAngle[w], Vec3(0.0f, 0.0f, 1.0f));
        CHECK(std::fabs(glm::dot(curve.heldPose(0, w).trs[2].rotation, want)) > 1.0f - 1e-5f);
        CHECK(curve.heldPose(0, w).varies[2] == 1);
        ReducedSkeleton r;
        r.resize(a.skeleton.jointCount());
        curve.extractLevel(0, last, r, w);
        CHECK(r.merge[2] == 2);  // a varying hold keeps its own palette entry in every window
    }
    CHECK(curve.heldPose(0, 0).varies[1] == 0);  // the still middle joint holds one constant
    // Measured on every key: the curve follows the steps, the constant cannot.
    const test::PoseError ec = test::skeletonLevelPoseError(a, curve, 0, last);
    const test::PoseError ef = test::skeletonLevelPoseError(a, fitted, 0, fitted.levelCount(0) - 1);
    CHECK(ec.rms < 1e-5);
    CHECK(ef.rms > 1e-3);
    // The build-time level error is measured in each key's window too.
    CHECK(curve.levelError(0, last).rms_m < 1e-5f * test::bindDiagonal(a.mesh));
    CHECK(fitted.levelError(0, fitted.levelCount(0) - 1).rms_m > 100.0f * curve.levelError(0, last).rms_m);
}

TEST_CASE("curve hold: bad input refused", "[skeleton][curve_hold]") {
    Asset a;
    test::makeSteppedTube(a, 16);
    test::CapturedLog log;
    SkeletonLodOptions bad;
    bad.hold = static_cast<SkeletonHold>(kSkeletonHoldCount);
    SkeletonLod lod;
    CHECK(lod.build(a, bad, log.logger()) == Result::InvalidArgument);
    CHECK(log.contains("unknown hold"));
    REQUIRE(lod.build(a, curveOptions(), log.logger()) == Result::Ok);
    ReducedSkeleton r;
    r.resize(a.skeleton.jointCount());
    CHECK(lod.extract(0, 1.0f, r, log.logger(), kHoldCurveKeys) == Result::InvalidArgument);
    CHECK(log.contains("hold window 4 is out of range"));
    CHECK(lod.extract(0, 1.0f, r, log.logger(), kHoldCurveKeys - 1) == Result::Ok);
    SkeletonLod fitted;
    REQUIRE(fitted.build(a, log.logger()) == Result::Ok);
    CHECK(fitted.extract(0, 1.0f, r, log.logger(), 1) == Result::InvalidArgument);  // one window only
}
