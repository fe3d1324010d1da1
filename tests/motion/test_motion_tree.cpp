// The motion tree's structure: removal order, kept ends, still clips, bad input.
#include <catch2/catch.hpp>

#include "motion/motion_fixtures.hpp"
#include "mlod/motion/motion_keys.hpp"
#include "mlod/motion/motion_tree.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

void checkTreeShape(const MotionTree& tree) {
    const uint32_t n = tree.key_count;
    REQUIRE(tree.removed_at.size() == n);
    REQUIRE(tree.levelCount() == (n >= 2 ? n - 1 : 1u));
    CHECK(tree.removed_at[0] == kKeyNeverRemoved);
    CHECK(tree.removed_at[n - 1] == kKeyNeverRemoved);
    std::vector<int> seen(n, 0);
    for (size_t s = 0; s < tree.removal_order.size(); ++s) {
        const uint32_t k = tree.removal_order[s];
        REQUIRE(k > 0);
        REQUIRE(k < n - 1);
        CHECK(++seen[k] == 1);  // each interior key is removed exactly once
        CHECK(tree.removed_at[k] == s + 1);
    }
}

}  // namespace

TEST_CASE("motion tree removes every interior key once and keeps the ends", "[motion]") {
    Asset a;
    test::makeChain(a, 6);
    const Clip& clip = test::addSwingClip(a, 90);
    for (MergeCost cost : {MergeCost::PairEnergy, MergeCost::Deviation, MergeCost::ModelSpace}) {
        MotionTree tree;
        MotionTreeOptions opt;
        opt.cost = cost;
        REQUIRE(buildMotionTree(a.skeleton, clip, opt, Logger{}, tree) == Result::Ok);
        CHECK(tree.key_count == 90);
        CHECK(tree.joint_count == 6);
        checkTreeShape(tree);
        // Every level keeps the duration: its first and last key are the clip's.
        for (uint32_t level : {0u, 1u, 44u, tree.levelCount() - 1}) {
            MotionKeys keys;
            REQUIRE(buildLevelKeys(tree, clip, level, Logger{}, keys) == Result::Ok);
            CHECK(keys.keyCount() == tree.keyCountAt(level));
            CHECK(keys.positions.front() == 0.0f);
            CHECK(keys.positions.back() == 89.0f);
            CHECK(keys.duration == clip.duration);
            for (uint32_t i = 1; i < keys.keyCount(); ++i) CHECK(keys.positions[i] > keys.positions[i - 1]);
        }
    }
}

TEST_CASE("motion tree is deterministic", "[motion]") {
    Asset a;
    test::makeChain(a, 5);
    const Clip& clip = test::addSwingClip(a, 120);
    MotionTree t1, t2;
    REQUIRE(buildMotionTree(a.skeleton, clip, {}, Logger{}, t1) == Result::Ok);
    REQUIRE(buildMotionTree(a.skeleton, clip, {}, Logger{}, t2) == Result::Ok);
    CHECK(t1.removal_order == t2.removal_order);
    CHECK(std::memcmp(t1.removal_cost.data(), t2.removal_cost.data(), t1.removal_cost.size() * sizeof(float)) == 0);
}

TEST_CASE("motion tree merges a still stretch before a moving one", "[motion]") {
    // Keys 0..29 move, 30..59 hold the pose of key 30: the held keys go first.
    Asset a;
    test::makeChain(a, 4);
    Clip& clip = test::addSwingClip(a, 60);
    for (uint32_t k = 31; k < 60; ++k)
        for (uint32_t j = 0; j < 4; ++j) clip.keys[k * 4 + j] = clip.keys[30 * 4 + j];
    MotionTree tree;
    REQUIRE(buildMotionTree(a.skeleton, clip, {}, Logger{}, tree) == Result::Ok);
    for (uint32_t s = 0; s < 28; ++s) {
        CHECK(tree.removal_order[s] > 30);
        CHECK(tree.removal_cost[s] == 0.0f);
    }
}

TEST_CASE("a still clip collapses to its two end keys at zero cost", "[motion]") {
    Asset a;
    test::makeChain(a, 7);
    const Clip& clip = test::addSwingClip(a, 40, 30.0f, true);
    MotionTree tree;
    REQUIRE(buildMotionTree(a.skeleton, clip, {}, Logger{}, tree) == Result::Ok);
    checkTreeShape(tree);
    for (float c : tree.removal_cost) CHECK(c == 0.0f);
    CHECK(tree.keyCountAt(tree.levelCount() - 1) == 2);
}

TEST_CASE("motion tree of a one-key and a two-key clip", "[motion]") {
    Asset a;
    test::makeChain(a, 3);
    const Clip& one = test::addSwingClip(a, 1, 30.0f, false, "one");
    MotionTree tree;
    REQUIRE(buildMotionTree(a.skeleton, one, {}, Logger{}, tree) == Result::Ok);
    CHECK(tree.levelCount() == 1);
    CHECK(tree.keyCountAt(0) == 1);
    CHECK(tree.removed_at[0] == kKeyNeverRemoved);

    const Clip& two = test::addSwingClip(a, 2, 30.0f, false, "two");
    REQUIRE(buildMotionTree(a.skeleton, two, {}, Logger{}, tree) == Result::Ok);
    CHECK(tree.levelCount() == 1);
    CHECK(tree.keyCountAt(0) == 2);
}

TEST_CASE("motion tree rejects a clip without keys or of another skeleton", "[motion]") {
    Asset a;
    test::makeChain(a, 3);
    Clip& clip = test::addSwingClip(a, 10);
    MotionTree tree;
    test::CapturedLog log;

    Asset other;
    test::makeChain(other, 4);
    CHECK(buildMotionTree(other.skeleton, clip, {}, log.logger(), tree) == Result::InvalidArgument);
    CHECK(log.contains("swing"));

    clip.key_count = 0;
    clip.keys.clear();
    log.entries.clear();
    CHECK(buildMotionTree(a.skeleton, clip, {}, log.logger(), tree) == Result::InvalidArgument);
    CHECK(log.contains("no keys"));

    test::addSwingClip(a, 10, 30.0f, false, "ok");
    MotionTreeOptions bad;
    bad.cost = static_cast<MergeCost>(7);
    log.entries.clear();
    CHECK(buildMotionTree(a.skeleton, a.clips.back(), bad, log.logger(), tree) == Result::InvalidArgument);
    CHECK(log.contains("merge cost"));

    MotionTreeOptions far;
    far.point_distance = -1.0f;
    log.entries.clear();
    CHECK(buildMotionTree(a.skeleton, a.clips.back(), far, log.logger(), tree) == Result::InvalidArgument);
    CHECK(log.contains("point distance"));
    far.point_distance = 0.0f;  // zero reads as the 3 cm default
    CHECK(buildMotionTree(a.skeleton, a.clips.back(), far, log.logger(), tree) == Result::Ok);
}

TEST_CASE("a level out of range is InvalidArgument with a message", "[motion]") {
    Asset a;
    test::makeChain(a, 3);
    const Clip& clip = test::addSwingClip(a, 10);
    MotionTree tree;
    REQUIRE(buildMotionTree(a.skeleton, clip, {}, Logger{}, tree) == Result::Ok);
    MotionKeys keys;
    test::CapturedLog log;
    CHECK(buildLevelKeys(tree, clip, tree.levelCount(), log.logger(), keys) == Result::InvalidArgument);
    CHECK(log.contains("out of range"));
    CHECK(buildLevelKeys(tree, clip, tree.levelCount() - 1, log.logger(), keys) == Result::Ok);
}
