// Run-time sampling: exact keys, cursor = random access, loop and clamp, bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "motion/motion_fixtures.hpp"
#include "mlod/core/pose.hpp"
#include "mlod/motion/motion_sampler.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

struct Fixture {
    Asset asset;
    MotionTree tree;
    Fixture(uint32_t joints, uint32_t keys) {
        test::makeChain(asset, joints);
        test::addSwingClip(asset, keys);
        REQUIRE(buildMotionTree(asset.skeleton, asset.clips[0], {}, Logger{}, tree) == Result::Ok);
    }
    MotionKeys level(uint32_t l) const {
        MotionKeys k;
        REQUIRE(buildLevelKeys(tree, asset.clips[0], l, Logger{}, k) == Result::Ok);
        return k;
    }
};

}  // namespace

TEST_CASE("level 0 reproduces every source key bit for bit at its time", "[motion]") {
    Fixture fx(8, 75);
    const Clip& clip = fx.asset.clips[0];
    const MotionKeys keys = fx.level(0);
    std::vector<Transform> out(8);
    for (bool loop : {false, true}) {
        MotionCursor cursor;
        for (uint32_t k = 0; k < clip.key_count; ++k) {
            MotionSampleOptions opt;
            opt.loop = loop;
            REQUIRE(sampleMotion(keys, clip.keyTime(k), opt, &cursor, out.data(), 8, Logger{}) == Result::Ok);
            if (loop && k == clip.key_count - 1) continue;  // wraps to key 0, checked below
            CHECK(test::sameBits(out.data(), &clip.key(k, 0, 8), 8));
        }
    }
}

TEST_CASE("a kept key of any level is reproduced bit for bit", "[motion]") {
    Fixture fx(5, 60);
    const Clip& clip = fx.asset.clips[0];
    const uint32_t level = 40;
    const MotionKeys keys = fx.level(level);
    std::vector<Transform> out(5);
    for (uint32_t k = 0; k < clip.key_count; ++k) {
        if (!fx.tree.keptAt(k, level)) continue;
        REQUIRE(sampleMotion(keys, clip.keyTime(k), MotionSampleOptions{false}, nullptr, out.data(), 5, Logger{}) ==
                Result::Ok);
        CHECK(test::sameBits(out.data(), &clip.key(k, 0, 5), 5));
    }
}

TEST_CASE("level 0 matches the reference sampler between keys", "[motion]") {
    Fixture fx(6, 50);
    const Clip& clip = fx.asset.clips[0];
    const MotionKeys keys = fx.level(0);
    std::vector<Transform> got(6), want(6);
    for (float t = 0.0f; t < clip.duration; t += 0.0137f) {
        REQUIRE(sampleMotion(keys, t, MotionSampleOptions{false}, nullptr, got.data(), 6, Logger{}) == Result::Ok);
        sampleClip(clip, 6, t, false, want.data());
        for (uint32_t j = 0; j < 6; ++j) {
            CHECK(glm::length(got[j].translation - want[j].translation) < 1e-5f);
            CHECK(std::fabs(std::fabs(glm::dot(got[j].rotation, want[j].rotation)) - 1.0f) < 1e-6f);
        }
    }
}

TEST_CASE("slerp kernel stays within float rounding of exact slerp", "[motion]") {
    // Two keys 0..170 degrees apart; exact slerp in double precision as the reference.
    Asset a;
    test::makeChain(a, 1);
    for (float degrees : {1.0f, 30.0f, 90.0f, 170.0f}) {
        MotionKeys keys;
        keys.joint_count = 1;
        keys.sample_rate = 1.0f;
        keys.duration = 1.0f;
        keys.positions = {0.0f, 1.0f};
        Transform t0, t1;
        t0.rotation = glm::angleAxis(0.3f, glm::normalize(Vec3(1, 2, 3)));
        t1.rotation = glm::angleAxis(glm::radians(degrees), glm::normalize(Vec3(-1, 0.5f, 2))) * t0.rotation;
        keys.keys = {t0, t1};
        const glm::dquat q0(t0.rotation), q1(t1.rotation);
        for (int i = 1; i < 20; ++i) {
            Transform slerp, nlerp;
            const float f = static_cast<float>(i) / 20.0f;
            REQUIRE(sampleMotion(keys, f, MotionSampleOptions{false, RotationBlend::Slerp}, nullptr, &slerp, 1, Logger{}) ==
                    Result::Ok);
            REQUIRE(sampleMotion(keys, f, MotionSampleOptions{false, RotationBlend::Nlerp}, nullptr, &nlerp, 1, Logger{}) ==
                    Result::Ok);
            const glm::dquat exact = glm::slerp(q0, glm::dot(q0, q1) < 0 ? -q1 : q1, static_cast<double>(f));
            const double err = glm::length(glm::dquat(slerp.rotation) - exact);
            CHECK(err < (degrees <= 90.0f ? 1e-6 : 2e-5));
            CHECK(std::fabs(glm::length(glm::dvec4(nlerp.rotation.x, nlerp.rotation.y, nlerp.rotation.z, nlerp.rotation.w)) -
                            1.0) < 1e-6);
        }
    }
}

TEST_CASE("cursor sampling equals random access bit for bit", "[motion]") {
    Fixture fx(9, 121);
    const float duration = fx.asset.clips[0].duration;
    for (uint32_t level : {0u, 30u, 100u, fx.tree.levelCount() - 1}) {
        const MotionKeys keys = fx.level(level);
        for (RotationBlend blend : {RotationBlend::Slerp, RotationBlend::Nlerp}) {
            for (bool loop : {true, false}) {
                MotionSampleOptions opt{loop, blend};
                MotionCursor cursor;
                std::vector<Transform> a(9), b(9);
                // Forward at 60 Hz over two and a half loops, then a jump back and odd steps.
                std::vector<float> times;
                for (int f = 0; f < static_cast<int>(2.5f * duration * 60.0f); ++f) times.push_back(f / 60.0f);
                for (float t : {0.9f, 0.1f, -0.25f, duration, duration + 0.01f, 3.0f * duration, -duration}) times.push_back(t);
                for (float t : times) {
                    REQUIRE(sampleMotion(keys, t, opt, &cursor, a.data(), 9, Logger{}) == Result::Ok);
                    REQUIRE(sampleMotion(keys, t, opt, nullptr, b.data(), 9, Logger{}) == Result::Ok);
                    CHECK(test::sameBits(a.data(), b.data(), 9));
                }
                // A garbage cursor is safe and still gives the same pose.
                cursor.segment = 0xfffffff0u;
                REQUIRE(sampleMotion(keys, 0.77f, opt, &cursor, a.data(), 9, Logger{}) == Result::Ok);
                REQUIRE(sampleMotion(keys, 0.77f, opt, nullptr, b.data(), 9, Logger{}) == Result::Ok);
                CHECK(test::sameBits(a.data(), b.data(), 9));
            }
        }
    }
}

TEST_CASE("sampling a joint subset gives those joints of the full sample bit for bit", "[motion]") {
    Fixture fx(9, 121);
    const uint16_t subset[] = {0, 2, 3, 7};  // e.g. a reduced skeleton's kept joints
    for (uint32_t level : {0u, 50u, fx.tree.levelCount() - 1}) {
        const MotionKeys keys = fx.level(level);
        for (RotationBlend blend : {RotationBlend::Slerp, RotationBlend::Nlerp}) {
            MotionSampleOptions opt{true, blend};
            MotionCursor cursor;
            for (float t : {0.0f, 0.013f, 0.5f, 1.37f, 2.9f, -0.4f}) {
                std::vector<Transform> full(9), part(9);
                REQUIRE(sampleMotion(keys, t, opt, nullptr, full.data(), 9, Logger{}) == Result::Ok);
                sampleMotionJoints(keys, t, opt, &cursor, subset, 4, part.data());
                for (uint16_t j : subset) CHECK(test::sameBits(&full[j], &part[j], 1));
            }
        }
    }
}

TEST_CASE("looping wraps and clamping holds the ends, at and past them", "[motion]") {
    Fixture fx(4, 31);  // one second at 30 Hz
    const Clip& clip = fx.asset.clips[0];
    const MotionKeys keys = fx.level(10);
    const Transform* first = &clip.key(0, 0, 4);
    const Transform* last = &clip.key(30, 0, 4);
    std::vector<Transform> out(4), ref(4);
    const MotionSampleOptions loop{true}, clamp{false};

    for (float t : {-5.0f, -0.001f, 0.0f}) {
        REQUIRE(sampleMotion(keys, t, clamp, nullptr, out.data(), 4, Logger{}) == Result::Ok);
        CHECK(test::sameBits(out.data(), first, 4));
    }
    for (float t : {clip.duration, clip.duration + 0.001f, 100.0f}) {
        REQUIRE(sampleMotion(keys, t, clamp, nullptr, out.data(), 4, Logger{}) == Result::Ok);
        CHECK(test::sameBits(out.data(), last, 4));
    }
    // Looping: the clip's end is its start; whole loops later or earlier give the same pose.
    REQUIRE(sampleMotion(keys, clip.duration, loop, nullptr, out.data(), 4, Logger{}) == Result::Ok);
    CHECK(test::sameBits(out.data(), first, 4));
    REQUIRE(sampleMotion(keys, 3.0f * clip.duration, loop, nullptr, out.data(), 4, Logger{}) == Result::Ok);
    CHECK(test::sameBits(out.data(), first, 4));
    for (float t : {0.25f, 0.6f}) {
        REQUIRE(sampleMotion(keys, t, loop, nullptr, ref.data(), 4, Logger{}) == Result::Ok);
        for (float shift : {1.0f, 2.0f, -1.0f}) {
            REQUIRE(sampleMotion(keys, t + shift * clip.duration, loop, nullptr, out.data(), 4, Logger{}) == Result::Ok);
            for (uint32_t j = 0; j < 4; ++j) {
                CHECK(glm::length(out[j].translation - ref[j].translation) < 1e-5f);
                CHECK(std::fabs(glm::dot(out[j].rotation, ref[j].rotation)) > 1.0f - 1e-6f);
            }
        }
    }
}

TEST_CASE("one key and zero duration: every time gives the key", "[motion]") {
    Asset a;
    test::makeChain(a, 3);
    const Clip& clip = test::addSwingClip(a, 1);
    REQUIRE(clip.duration == 0.0f);
    MotionTree tree;
    REQUIRE(buildMotionTree(a.skeleton, clip, {}, Logger{}, tree) == Result::Ok);
    MotionKeys keys;
    REQUIRE(buildLevelKeys(tree, clip, 0, Logger{}, keys) == Result::Ok);
    std::vector<Transform> out(3);
    for (bool loop : {true, false})
        for (float t : {-1.0f, 0.0f, 0.5f, 1e6f}) {
            MotionCursor cursor;
            REQUIRE(sampleMotion(keys, t, MotionSampleOptions{loop}, &cursor, out.data(), 3, Logger{}) == Result::Ok);
            CHECK(test::sameBits(out.data(), clip.keys.data(), 3));
        }
}

TEST_CASE("sampling rejects NaN or infinite time, short output and empty keys", "[motion]") {
    Fixture fx(4, 20);
    const MotionKeys keys = fx.level(3);
    std::vector<Transform> out(4, Transform{}), before = out;
    test::CapturedLog log;
    MotionCursor cursor;
    CHECK(sampleMotion(keys, std::nanf(""), {}, &cursor, out.data(), 4, log.logger()) == Result::InvalidArgument);
    CHECK(log.contains("not a finite number"));
    CHECK(sampleMotion(keys, INFINITY, {}, &cursor, out.data(), 4, log.logger()) == Result::InvalidArgument);
    CHECK(test::sameBits(out.data(), before.data(), 4));  // untouched on failure
    log.entries.clear();
    CHECK(sampleMotion(keys, 0.1f, {}, &cursor, out.data(), 3, log.logger()) == Result::InvalidArgument);
    CHECK(log.contains("4 joints"));
    CHECK(sampleMotion(keys, 0.1f, {}, &cursor, nullptr, 4, log.logger()) == Result::InvalidArgument);
    MotionKeys empty;
    log.entries.clear();
    CHECK(sampleMotion(empty, 0.1f, {}, &cursor, out.data(), 4, log.logger()) == Result::InvalidArgument);
    CHECK(log.contains("no keys"));
}
