// The motion layer on the bundled clips: BVH motion capture and glTF.
#include <catch2/catch.hpp>

#include <vector>

#include "motion/motion_fixtures.hpp"
#include "mlod/io/import.hpp"
#include "mlod/motion/motion_level.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

void checkClip(const Asset& asset, const Clip& clip, bool measure) {
    INFO(asset.source_path << " clip '" << clip.name << "'");
    const uint32_t joints = asset.skeleton.jointCount();
    MotionTree tree;
    REQUIRE(buildMotionTree(asset.skeleton, clip, {}, Logger{}, tree) == Result::Ok);
    REQUIRE(tree.key_count == clip.key_count);

    // Level 0 reproduces every source key bit for bit at its time.
    MotionKeys full;
    REQUIRE(buildLevelKeys(tree, clip, 0, Logger{}, full) == Result::Ok);
    std::vector<Transform> out(joints), ref(joints);
    MotionCursor cursor;
    uint32_t exact = 0;
    for (uint32_t k = 0; k < clip.key_count; ++k) {
        REQUIRE(sampleMotion(full, clip.keyTime(k), MotionSampleOptions{false}, &cursor, out.data(), joints, Logger{}) ==
                Result::Ok);
        exact += test::sameBits(out.data(), &clip.key(k, 0, joints), joints);
    }
    CHECK(exact == clip.key_count);

    uint32_t levels[6];
    const uint32_t count = standardLevels(tree, levels);
    for (uint32_t i = 0; i < count; ++i) {
        MotionKeys keys;
        REQUIRE(buildLevelKeys(tree, clip, levels[i], Logger{}, keys) == Result::Ok);
        CHECK(keys.positions.front() == 0.0f);
        CHECK(keys.positions.back() == static_cast<float>(clip.key_count - 1));
        CHECK(keys.duration == clip.duration);
        // Cursor playback at 60 Hz over a loop and a half equals random access.
        MotionCursor c;
        uint32_t same = 0, frames = 0;
        for (float t = 0.0f; t < 1.5f * clip.duration; t += 1.0f / 60.0f, ++frames) {
            REQUIRE(sampleMotion(keys, t, MotionSampleOptions{true}, &c, out.data(), joints, Logger{}) == Result::Ok);
            REQUIRE(sampleMotion(keys, t, MotionSampleOptions{true}, nullptr, ref.data(), joints, Logger{}) == Result::Ok);
            same += test::sameBits(out.data(), ref.data(), joints);
        }
        CHECK(same == frames);
    }
    if (!measure) return;
    MotionErrorOptions opt;
    opt.virtual_vertex_distance = kVirtualVertexMetres / assetUnitMetres(asset);
    MotionErrorProfile profile;
    REQUIRE(measureErrorProfile(asset.skeleton, clip, tree, levels, count, opt, Logger{}, profile) == Result::Ok);
    CHECK(profile.errors[0].max_error == 0.0f);
    // Down to 10% of the keys the error never falls. The two-key level is left out: on clips
    // that end where they start (RobotExpressive "Yes"/"No", SimpleSkin) holding the end pose
    // beats the 4-key level the greedy order leaves (docs/motion_lod.md).
    for (uint32_t i = 1; i < count; ++i) {
        if (tree.keyCountAt(levels[i]) == 2 && clip.key_count > 2) continue;
        INFO("level " << levels[i] << " keys " << tree.keyCountAt(levels[i]));
        CHECK(profile.errors[i].max_error >= profile.errors[i - 1].max_error);
    }
}

void loadOrSkip(const char* relative, Asset& asset) {
    test::CapturedLog log;
    const Result r = loadAsset(test::assetPath(relative).c_str(), ImportOptions{}, log.logger(), asset);
    INFO(log.joined());
    REQUIRE(r == Result::Ok);
    REQUIRE(!asset.clips.empty());
}

}  // namespace

TEST_CASE("motion layer on BVH motion capture", "[motion]") {
    Asset asset;
    loadOrSkip("mocap-cmu-bvh/131_01.bvh", asset);
    CHECK(assetUnitMetres(asset) == kCmuBvhUnitMetres);
    checkClip(asset, asset.clips[0], true);
}

TEST_CASE("motion layer on the long BVH take", "[motion]") {
    Asset asset;
    loadOrSkip("mocap-cmu-bvh/01_03.bvh", asset);
    REQUIRE(asset.clips[0].key_count == 4511);
    checkClip(asset, asset.clips[0], false);
}

TEST_CASE("motion layer on glTF clips", "[motion]") {
    for (const char* file : {"cesium-man/CesiumMan.glb", "fox/Fox.glb", "robot-expressive/RobotExpressive.glb",
                             "simple-skin/SimpleSkin.gltf", "rigged-figure/RiggedFigure.glb"}) {
        Asset asset;
        loadOrSkip(file, asset);
        CHECK(assetUnitMetres(asset) == 1.0f);
        for (const Clip& clip : asset.clips) checkClip(asset, clip, true);
    }
}
