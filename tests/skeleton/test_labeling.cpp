#include <catch2/catch.hpp>

#include <string>

#include "skeleton/skeleton_test_helpers.hpp"
#include "mlod/skeleton/labeling.hpp"
#include "support/generated_rigs.hpp"

using namespace mlod;

namespace {

JointLabel labelOf(const Skeleton& s, const Array<JointLabel>& labels, const char* name) {
    for (uint32_t j = 0; j < s.jointCount(); ++j)
        if (s.names[j] == name) return labels[j];
    FAIL("no joint named " << name);
    return JointLabel::Minor;
}

}  // namespace

TEST_CASE("labels of the generated biped follow the Mixamo pattern", "[skeleton]") {
    Asset a;
    test::makeBiped(a);
    SkeletonStats stats;
    computeSkeletonStats(a.skeleton, stats);
    Array<JointLabel> labels(a.skeleton.jointCount());
    labelJoints(stats, labels.data());

    CHECK(labelOf(a.skeleton, labels, "hips") == JointLabel::Root);
    CHECK(labelOf(a.skeleton, labels, "chest") == JointLabel::Major);
    CHECK(labelOf(a.skeleton, labels, "head") == JointLabel::EndEffector);
    for (const char* side : {"l", "r"}) {
        const std::string s = side;
        CHECK(labelOf(a.skeleton, labels, ("hand_" + s).c_str()) == JointLabel::Extreme);
        CHECK(labelOf(a.skeleton, labels, ("toe_" + s).c_str()) == JointLabel::EndEffector);
        for (const char* finger : {"thumb", "index", "middle", "ring", "pinky"}) {
            const std::string f = finger;
            CHECK(labelOf(a.skeleton, labels, (f + "_01_" + s).c_str()) == JointLabel::Minor);
            CHECK(labelOf(a.skeleton, labels, (f + "_02_" + s).c_str()) == JointLabel::Minor);
            CHECK(labelOf(a.skeleton, labels, (f + "_03_" + s).c_str()) == JointLabel::EndEffector);
        }
        for (const char* limb : {"shoulder_", "upper_arm_", "forearm_", "thigh_", "shin_", "foot_"})
            CHECK(labelOf(a.skeleton, labels, (std::string(limb) + s).c_str()) == JointLabel::Minor);
    }
    // The statistics behind them.
    const uint32_t n = a.skeleton.jointCount();
    CHECK(stats.avg_neighbors == Approx(2.0 * (n - 1) / n));
    CHECK(stats.max_depth == 11);  // hips .. chest (4), shoulder, upper_arm, forearm, hand, 3 finger joints
    CHECK(stats.avg_depth > 4.0f);
    CHECK(stats.avg_depth < 8.0f);
}

TEST_CASE("labeling rules apply in order on hand-made skeletons", "[skeleton]") {
    SECTION("a single chain: root, minors, one end effector") {
        Skeleton s;
        int32_t p = kNoParent;
        for (int i = 0; i < 5; ++i) p = static_cast<int32_t>(test::addBoneJoint(s, "j", p, Vec3(0, 1, 0)));
        SkeletonStats stats;
        computeSkeletonStats(s, stats);
        JointLabel labels[5];
        labelJoints(stats, labels);
        CHECK(labels[0] == JointLabel::Root);
        for (int i = 1; i < 4; ++i) CHECK(labels[i] == JointLabel::Minor);
        CHECK(labels[4] == JointLabel::EndEffector);
        CHECK(stats.max_depth == 4);
        CHECK(stats.avg_depth == Approx(2.0));
        CHECK(stats.neighbors[0] == 1);
        CHECK(stats.neighbors[2] == 2);
    }
    SECTION("a forest: every root is ROOT, a lone joint is ROOT, not END_EFFECTOR") {
        Skeleton s;
        const int32_t r0 = static_cast<int32_t>(test::addBoneJoint(s, "r0", kNoParent, Vec3(0)));
        test::addBoneJoint(s, "c0", r0, Vec3(1, 0, 0));
        test::addBoneJoint(s, "r1", kNoParent, Vec3(5, 0, 0));
        SkeletonStats stats;
        computeSkeletonStats(s, stats);
        JointLabel labels[3];
        labelJoints(stats, labels);
        CHECK(labels[0] == JointLabel::Root);
        CHECK(labels[1] == JointLabel::EndEffector);
        CHECK(labels[2] == JointLabel::Root);
        CHECK(stats.depth[2] == 0);
    }
    SECTION("a hub at exactly the average depth falls to MINOR; above/below it is MAJOR/EXTREME") {
        // root - a - hub(4 leaves) and root - b - c - d - e - f - hub2(4 leaves)
        Skeleton s;
        const int32_t root = static_cast<int32_t>(test::addBoneJoint(s, "root", kNoParent, Vec3(0)));
        const int32_t a = static_cast<int32_t>(test::addBoneJoint(s, "a", root, Vec3(1, 0, 0)));
        const int32_t hub = static_cast<int32_t>(test::addBoneJoint(s, "hub", a, Vec3(1, 0, 0)));
        for (int i = 0; i < 4; ++i) test::addBoneJoint(s, "leaf", hub, Vec3(1, float(i), 0));
        int32_t p = root;
        for (int i = 0; i < 5; ++i) p = static_cast<int32_t>(test::addBoneJoint(s, "chain", p, Vec3(0, 1, 0)));
        const int32_t hub2 = static_cast<int32_t>(test::addBoneJoint(s, "hub2", p, Vec3(0, 1, 0)));
        for (int i = 0; i < 4; ++i) test::addBoneJoint(s, "leaf2", hub2, Vec3(float(i), 1, 0));
        SkeletonStats stats;
        computeSkeletonStats(s, stats);
        Array<JointLabel> labels(s.jointCount());
        labelJoints(stats, labels.data());
        REQUIRE(stats.neighbors[hub] == 5);
        REQUIRE(static_cast<float>(stats.depth[hub]) < stats.avg_depth);
        REQUIRE(static_cast<float>(stats.depth[hub2]) > stats.avg_depth);
        CHECK(labels[hub] == JointLabel::Major);
        CHECK(labels[hub2] == JointLabel::Extreme);
        CHECK(labels[a] == JointLabel::Minor);

        // Average depth exactly on the hub's depth: root - hub - 4 leaves plus 3 lone roots:
        // depths 0,1,2,2,2,2,0,0,0 -> 9 / 9 = 1 = depth(hub).
        Skeleton t;
        const int32_t r = static_cast<int32_t>(test::addBoneJoint(t, "root", kNoParent, Vec3(0)));
        const int32_t h = static_cast<int32_t>(test::addBoneJoint(t, "hub", r, Vec3(1, 0, 0)));
        for (int i = 0; i < 4; ++i) test::addBoneJoint(t, "leaf", h, Vec3(1, float(i), 0));
        for (int i = 0; i < 3; ++i) test::addBoneJoint(t, "lone", kNoParent, Vec3(float(i), 5, 0));
        SkeletonStats ts;
        computeSkeletonStats(t, ts);
        Array<JointLabel> tl(t.jointCount());
        labelJoints(ts, tl.data());
        REQUIRE(ts.avg_depth == 1.0f);
        REQUIRE(static_cast<float>(ts.neighbors[h]) > 1.9f * ts.avg_neighbors);
        CHECK(tl[h] == JointLabel::Minor);
    }
    CHECK(std::string(jointLabelName(JointLabel::EndEffector)) == "end_effector");
    CHECK(std::string(jointLabelName(JointLabel::Root)) == "root");
    CHECK(std::string(jointLabelName(JointLabel::Major)) == "major");
    CHECK(std::string(jointLabelName(JointLabel::Extreme)) == "extreme");
    CHECK(std::string(jointLabelName(JointLabel::Minor)) == "minor");
}
