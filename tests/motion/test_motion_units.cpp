// The motion tree's default virtual-point distance follows the skeleton's size, so the units a
// rig is stored in (metres, centimetres, a BVH's own) do not change which keys it keeps.
#include <catch2/catch.hpp>

#include <algorithm>

#include "motion/motion_fixtures.hpp"
#include "mlod/io/import.hpp"
#include "mlod/motion/motion_tree.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

std::vector<uint32_t> removalOrder(const Asset& a, uint32_t clip) {
    MotionTree tree;
    REQUIRE(buildMotionTree(a.skeleton, a.clips[clip], MotionTreeOptions{}, Logger{}, tree) == Result::Ok);
    return std::vector<uint32_t>(tree.removal_order.begin(), tree.removal_order.end());
}

}  // namespace

TEST_CASE("motion tree: a rig x100 or x0.01 drops its keys in the same order (default point distance)", "[motion]") {
    Asset a;
    test::makeChain(a, 6);
    test::addSwingClip(a, 90);
    const std::vector<uint32_t> metres = removalOrder(a, 0);
    for (float s : {100.0f, 0.01f}) {
        Asset b;
        test::makeChain(b, 6);
        test::addSwingClip(b, 90);
        test::scaleLengths(b, s);
        CHECK(removalOrder(b, 0) == metres);
    }
}

TEST_CASE("motion tree: CesiumMan in centimetres keeps the keys it keeps in metres", "[motion]") {
    Asset a, b;
    REQUIRE(ok(loadAsset(test::assetPath("cesium-man/CesiumMan.glb").c_str(), ImportOptions{}, Logger{}, a)));
    REQUIRE(ok(loadAsset(test::assetPath("cesium-man/CesiumMan.glb").c_str(), ImportOptions{}, Logger{}, b)));
    test::scaleLengths(b, 100.0f);
    // Before the default followed the size, the centimetre rig's order differed (its 3 cm points
    // sat a fraction of a millimetre from the joints: the root's translation decided alone).
    CHECK(removalOrder(b, 0) == removalOrder(a, 0));
}

TEST_CASE("motion tree: an explicit point distance is used as given", "[motion]") {
    Asset a;
    test::makeChain(a, 6);
    test::addSwingClip(a, 90);
    MotionTreeOptions near_options, far_options;
    near_options.point_distance = 1e-4f;
    far_options.point_distance = 100.0f;
    MotionTree near_tree, far_tree;
    REQUIRE(buildMotionTree(a.skeleton, a.clips[0], near_options, Logger{}, near_tree) == Result::Ok);
    REQUIRE(buildMotionTree(a.skeleton, a.clips[0], far_options, Logger{}, far_tree) == Result::Ok);
    CHECK(!std::equal(near_tree.removal_order.begin(), near_tree.removal_order.end(), far_tree.removal_order.begin()));
}
