#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "skeleton/skeleton_test_helpers.hpp"
#include "mlod/skeleton/joint_energy.hpp"
#include "mlod/skeleton/skeletal_graph.hpp"
#include "mlod/skeleton/skeleton_lod.hpp"
#include "support/generated_rigs.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

uint32_t jointNamed(const Skeleton& s, const char* name) {
    for (uint32_t j = 0; j < s.jointCount(); ++j)
        if (s.names[j] == name) return j;
    FAIL("no joint " << name);
    return 0;
}

}  // namespace

TEST_CASE("sub-chains and the transitive closure of the biped", "[skeleton]") {
    Asset a;
    test::makeBiped(a);
    SkeletalGraph g;
    REQUIRE(g.build(a.skeleton, Logger{}) == Result::Ok);
    // Per side: 5 fingers, 1 arm, 1 leg; plus the spine and the neck.
    CHECK(g.subChains().size() == 16);
    bool found_arm = false;
    for (const SubChain& c : g.subChains()) {
        CHECK(!g.removable(c.top));
        CHECK(!g.removable(c.bottom));
        CHECK(c.member_count >= 1);
        // Members are MINOR: the parents walked up from the bottom, then the top.
        int32_t below = c.bottom;
        for (uint32_t i = 0; i < c.member_count; ++i) {
            below = g.parents()[below];
            CHECK(g.removable(static_cast<uint32_t>(below)));
        }
        CHECK(g.parents()[below] == c.top);
        if (c.bottom == jointNamed(a.skeleton, "hand_l")) {
            found_arm = true;
            CHECK(c.top == jointNamed(a.skeleton, "chest"));
            CHECK(c.member_count == 3);  // shoulder, upper_arm, forearm
        }
    }
    CHECK(found_arm);
    // Closure: each joint links to every ancestor up to the first non-MINOR one; on a
    // chain of m members between two ends that is (m + 2)(m + 1) / 2 edges.
    const uint32_t hand = jointNamed(a.skeleton, "hand_l");
    CHECK(g.upEdgeCount(hand) == 4);
    CHECK(g.upEdgeCount(jointNamed(a.skeleton, "upper_arm_l")) == 2);
    std::vector<ClosureEdge> edges;
    closureEdges(g, edges);
    size_t expected = 0;
    for (uint32_t j = 0; j < a.skeleton.jointCount(); ++j) expected += g.upEdgeCount(j);
    CHECK(edges.size() == expected);
    for (size_t e = 0; e < edges.size(); ++e) {
        const ClosureEdge& edge = edges[e];
        CHECK(edge.hops <= g.upEdgeCount(edge.descendant));
        if (edge.hops > 1) CHECK((edges[e - 1].descendant == edge.descendant && edges[e - 1].hops == edge.hops - 1));
        CHECK(g.stats().depth[edge.descendant] - g.stats().depth[edge.ancestor] == edge.hops);
        const Vec3 pa(glm::inverse(a.skeleton.inverse_bind[edge.ancestor])[3]);
        const Vec3 pd(glm::inverse(a.skeleton.inverse_bind[edge.descendant])[3]);
        CHECK(edge.length == Approx(glm::length(pd - pa)).margin(1e-5));
    }
}

TEST_CASE("folds of kept children compose the removed joints' held locals", "[skeleton]") {
    Asset a;
    test::makeBiped(a);
    for (const SkeletonLodOptions& options : {SkeletonLodOptions{}, test::paperMode()}) {
        SkeletonLod lod;
        REQUIRE(lod.build(a, options, Logger{}) == Result::Ok);
        ReducedSkeleton r;
        r.resize(a.skeleton.jointCount());
        REQUIRE(lod.extract(0, 1.0f, r, Logger{}) == Result::Ok);
        const HeldPose held = lod.heldPose(0);
        uint32_t folded = 0;
        for (uint32_t k = 0; k < r.kept_count; ++k) {
            const int32_t f = r.kept_fold[k];
            const uint32_t j = r.kept[k];
            if (f < 0) {
                CHECK((a.skeleton.parents[j] == kNoParent || r.isKept(static_cast<uint32_t>(a.skeleton.parents[j]))));
                continue;
            }
            ++folded;
            CHECK(f == a.skeleton.parents[j]);
            // The product of the held locals from the kept parent (exclusive) down to f.
            Mat4 product(1.0f);
            for (int32_t p = f; p != r.parentOriginal(k); p = a.skeleton.parents[p]) product = held.matrix[p] * product;
            for (int c = 0; c < 4; ++c)
                for (int row = 0; row < 4; ++row) CHECK(r.fold(static_cast<uint32_t>(f))[c][row] == Approx(product[c][row]).margin(1e-5));
            if (r.foldIsSimilarity(static_cast<uint32_t>(f))) {
                const Mat4 trs = toMatrix(r.foldTransform(static_cast<uint32_t>(f)));
                for (int c = 0; c < 4; ++c)
                    for (int row = 0; row < 4; ++row) CHECK(trs[c][row] == Approx(product[c][row]).margin(1e-5));
            }
        }
        CHECK(folded > 0);
    }
}

TEST_CASE("threshold sweep on the biped: homotopy, nesting, t=0 all, t=1 non-MINOR", "[skeleton]") {
    Asset a;
    test::makeBiped(a);
    SkeletonLod lod;
    REQUIRE(lod.build(a, test::paperMode(), Logger{}) == Result::Ok);
    for (int32_t clip : {kAllClips, 0}) {
        const DropOrder& order = lod.dropOrder(clip);
        CHECK(test::sweepProblems(lod, clip).empty());
        // The biped's chains are straight at bind: the MST is exactly the nearest-kept-ancestor tree.
        CHECK(test::mstDisagreements(lod.graph(), order) == 0);
        // Every hub keeps its children count (no MINOR joint of the biped branches).
        ReducedSkeleton r;
        r.resize(a.skeleton.jointCount());
        REQUIRE(lod.extract(clip, 1.0f, r, Logger{}) == Result::Ok);
        CHECK(r.kept_count == 17);  // 53 joints, 36 MINOR
        std::vector<uint32_t> children(a.skeleton.jointCount(), 0);
        for (uint32_t k = 0; k < r.kept_count; ++k)
            if (r.kept_parent[k] != kNoParent) ++children[r.kept[r.kept_parent[k]]];
        CHECK(children[jointNamed(a.skeleton, "chest")] == 3);
        CHECK(children[jointNamed(a.skeleton, "hand_l")] == 5);
        CHECK(children[jointNamed(a.skeleton, "hips")] == 3);
        CHECK(r.parentOriginal(r.compact[jointNamed(a.skeleton, "index_03_l")]) ==
              static_cast<int32_t>(jointNamed(a.skeleton, "hand_l")));
    }
}

TEST_CASE("drop order: ascending energy, ties by index, one level per distinct energy", "[skeleton]") {
    // root - m1 - m2 - m3 - m4 - leaf, energies chosen with a tie and a zero.
    Skeleton s;
    int32_t p = kNoParent;
    for (int i = 0; i < 6; ++i) p = static_cast<int32_t>(test::addBoneJoint(s, "j", p, Vec3(0, 1, 0)));
    SkeletalGraph g;
    REQUIRE(g.build(s, Logger{}) == Result::Ok);
    const float energies[6] = {9.0f, 0.5f, 0.0f, 2.0f, 0.5f, 7.0f};
    DropOrder order;
    REQUIRE(order.build(g, energies, Logger{}) == Result::Ok);
    CHECK(order.maxMinorEnergy() == 2.0f);
    REQUIRE(order.order().size() == 4);
    CHECK(order.order()[0] == 2);
    CHECK(order.order()[1] == 1);
    CHECK(order.order()[2] == 4);
    CHECK(order.order()[3] == 3);
    CHECK(order.dropRank(0) == DropOrder::kNever);
    CHECK(order.dropRank(5) == DropOrder::kNever);
    REQUIRE(order.levelCount() == 4);  // nothing, {2}, {2,1,4}, all four
    CHECK(order.removedCount(1) == 1);
    CHECK(order.removedCount(2) == 3);
    CHECK(order.removedCount(3) == 4);
    CHECK(order.levelFor(0.0f) == 0);
    CHECK(order.levelFor(1e-9f) == 1);   // the zero-energy joint goes as soon as t > 0
    CHECK(order.levelFor(0.25f) == 2);   // 0.5 / 2 = 0.25 <= t
    CHECK(order.levelFor(0.2499f) == 1);
    CHECK(order.levelFor(1.0f) == 3);
    CHECK(test::sweepProblems(g, order).empty());

    ReducedSkeleton r;
    r.resize(6);
    const test::BindHeld held(g);
    REQUIRE(extractReducedSkeleton(g, order, held.pose(), 0.3f, r, Logger{}) == Result::Ok);
    REQUIRE(r.kept_count == 3);  // root, m3, leaf
    CHECK(r.kept[1] == 3);
    CHECK(r.parentOriginal(1) == 0);
    CHECK(r.kept_fold[1] == 2);  // the removed parent whose fold applies
    CHECK(r.remap[1] == 0);
    CHECK(r.remap[2] == 0);
    CHECK(r.remap[4] == 3);
    CHECK(r.parentOriginal(2) == 3);
    CHECK(r.kept_fold[2] == 4);
    CHECK(r.removed[0] == 1);
    CHECK(r.removed[2] == 4);
}

TEST_CASE("zero energies everywhere: any t > 0 removes every MINOR joint", "[skeleton]") {
    Asset a;
    test::makeBiped(a);
    a.clips.clear();
    test::CapturedLog log;
    SkeletonLod lod;
    REQUIRE(lod.build(a, test::paperMode(), log.logger()) == Result::Ok);
    CHECK(log.contains("no clips"));
    CHECK(lod.dropOrder(kAllClips).levelCount() == 2);
    ReducedSkeleton r;
    r.resize(a.skeleton.jointCount());
    REQUIRE(lod.extract(kAllClips, 0.5f, r, log.logger()) == Result::Ok);
    CHECK(r.kept_count == 17);
    REQUIRE(lod.extract(kAllClips, 0.0f, r, log.logger()) == Result::Ok);
    CHECK(r.kept_count == a.skeleton.jointCount());
    CHECK(test::sweepProblems(lod, kAllClips).empty());
}

TEST_CASE("a folded-back chain: where the MST and the nearest kept ancestor part", "[skeleton]") {
    // root -> a (1 up) -> b (1 up) -> c (back down next to root) -> leaf. With all kept, the
    // MST links c to root (0.1 away) instead of to b, and then b hangs under c or a: the paper's
    // MST inverts ancestry. The reduced skeleton keeps the kinematic order instead.
    Skeleton s;
    const int32_t root = static_cast<int32_t>(test::addBoneJoint(s, "root", kNoParent, Vec3(0)));
    const int32_t a = static_cast<int32_t>(test::addBoneJoint(s, "a", root, Vec3(0, 1, 0)));
    const int32_t b = static_cast<int32_t>(test::addBoneJoint(s, "b", a, Vec3(0, 1, 0)));
    const int32_t c = static_cast<int32_t>(test::addBoneJoint(s, "c", b, Vec3(0.1f, -2.0f, 0)));
    test::addBoneJoint(s, "leaf", c, Vec3(1, 0, 0));
    SkeletalGraph g;
    REQUIRE(g.build(s, Logger{}) == Result::Ok);
    const float energies[5] = {1, 1, 1, 1, 1};
    DropOrder order;
    REQUIRE(order.build(g, energies, Logger{}) == Result::Ok);
    CHECK(test::mstDisagreements(g, order) > 0);
    ReducedSkeleton r;
    r.resize(5);
    REQUIRE(extractReducedSkeleton(g, order, test::BindHeld(g).pose(), 0.0f, r, Logger{}) == Result::Ok);
    CHECK(r.parentOriginal(r.compact[c]) == b);
    CHECK(test::homotopyProblems(g, r).empty());
}

TEST_CASE("bad input to the skeleton graph and extraction", "[skeleton]") {
    Asset a;
    test::makeBiped(a);
    SkeletonLod lod;
    REQUIRE(lod.build(a, Logger{}) == Result::Ok);
    ReducedSkeleton r;
    r.resize(a.skeleton.jointCount());
    REQUIRE(lod.extract(kAllClips, 0.25f, r, Logger{}) == Result::Ok);
    const uint32_t kept_before = r.kept_count;
    for (float t : {-0.01f, 1.01f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
        test::CapturedLog log;
        CHECK(lod.extract(kAllClips, t, r, log.logger()) == Result::InvalidArgument);
        CHECK(log.contains("threshold"));
        CHECK(r.kept_count == kept_before);  // untouched
    }
    {
        test::CapturedLog log;
        CHECK(lod.extract(5, 0.5f, r, log.logger()) == Result::InvalidArgument);
        CHECK(log.contains("clip index 5"));
    }
    {
        test::CapturedLog log;
        ReducedSkeleton unsized;
        CHECK(lod.extract(kAllClips, 0.5f, unsized, log.logger()) == Result::InvalidArgument);
        CHECK(log.contains("resize"));
    }
    {
        test::CapturedLog log;
        a.source_path = "biped.glb";
        int32_t clip = 7;
        CHECK(SkeletonLod::findClip(a, "dance", log.logger(), clip) == Result::NotFound);
        CHECK(log.contains("dance"));
        CHECK(log.contains("biped.glb"));
        CHECK(clip == 7);
        CHECK(SkeletonLod::findClip(a, "wave", log.logger(), clip) == Result::Ok);
        CHECK(clip == 0);
    }
    {
        test::CapturedLog log;
        SkeletalGraph g;
        CHECK(g.build(Skeleton{}, log.logger()) == Result::InvalidArgument);
        CHECK(log.contains("no joints"));
    }
    {
        test::CapturedLog log;
        SkeletalGraph g;
        REQUIRE(g.build(a.skeleton, Logger{}) == Result::Ok);
        std::vector<float> energies(a.skeleton.jointCount(), 1.0f);
        energies[4] = std::numeric_limits<float>::quiet_NaN();
        DropOrder order;
        CHECK(order.build(g, energies.data(), log.logger()) == Result::InvalidArgument);
        CHECK(log.contains("joint 4"));
        energies[4] = -1.0f;
        CHECK(order.build(g, energies.data(), log.logger()) == Result::InvalidArgument);
    }
    {
        SkeletonLod empty;
        test::CapturedLog log;
        CHECK(empty.extract(kAllClips, 0.5f, r, log.logger()) == Result::InvalidArgument);
    }
}

TEST_CASE("building twice gives bit-identical graphs and orders", "[skeleton]") {
    Asset a;
    test::makeBiped(a);
    SkeletonLod x, y;
    REQUIRE(x.build(a, Logger{}) == Result::Ok);
    REQUIRE(y.build(a, Logger{}) == Result::Ok);
    const size_t n = a.skeleton.jointCount();
    for (int32_t clip : {kAllClips, 0}) {
        CHECK(std::memcmp(x.heldPose(clip).matrix, y.heldPose(clip).matrix, n * sizeof(Mat4)) == 0);
        CHECK(std::memcmp(x.removalCosts(clip), y.removalCosts(clip), n * sizeof(float)) == 0);
        CHECK(x.dropOrder(clip).order() == y.dropOrder(clip).order());
        for (uint32_t level = 0; level < x.levelCount(clip); ++level) {
            const LevelError ex = x.levelError(clip, level), ey = y.levelError(clip, level);
            CHECK(std::memcmp(&ex, &ey, sizeof(LevelError)) == 0);
        }
    }
    for (uint32_t j = 0; j < a.skeleton.jointCount(); ++j)
        CHECK(x.energies().max_over_clips[j] == y.energies().max_over_clips[j]);
}
