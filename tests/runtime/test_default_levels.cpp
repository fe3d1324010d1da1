// A character type's default levels (default_levels.hpp): every skeleton error step (past the
// noise floor), mesh and motion levels geometric down to the floor and to 2 keys, bounded counts;
// and the screen-error controller's cost-aware choice of the update interval.
#include <catch2/catch.hpp>

#include "crowd_test_util.hpp"
#include "mlod/offline/default_levels.hpp"
#include "mlod/runtime/screen_error.hpp"

namespace mlod {
namespace {

constexpr uint32_t kS = static_cast<uint32_t>(LodLayer::Skeleton);
constexpr uint32_t kM = static_cast<uint32_t>(LodLayer::Mesh);
constexpr uint32_t kK = static_cast<uint32_t>(LodLayer::Motion);

void checkDefaultLevels(const test::CrowdFixture& fx) {
    const CharacterType& type = fx.crowd;
    for (uint32_t layer = 0; layer < kLodLayerCount; ++layer) {
        CHECK(type.levelCount(layer) >= 1);
        CHECK(type.levelCount(layer) <= kMaxAutoLevels);
    }
    const SharedMeshLevels& shared = type.sharedLevels();
    for (uint32_t l = 1; l < type.levelCount(kM); ++l) {
        CHECK(shared.levelTriangleCount(l) < shared.levelTriangleCount(l - 1));
        CHECK(type.levelMaxErrors(kM, 0)[l] >= type.levelMaxErrors(kM, 0)[l - 1]);
        CHECK(type.levelCosts(kM, 0)[l] <= type.levelCosts(kM, 0)[l - 1]);
    }
    // Down to the mesh layer's floor.
    const uint32_t floor_tris = type.mesh().triangleCountAtLevel(type.mesh().recordCount());
    CHECK(shared.levelTriangleCount(type.levelCount(kM) - 1) == floor_tris);
    for (uint32_t c = 0; c < type.clipCount(); ++c) {
        const int32_t clip = fx.asset.clips.empty() ? kAllClips : static_cast<int32_t>(c);
        for (uint32_t l = 1; l < type.levelCount(kS); ++l) {
            const ReducedSkeleton& fine = type.reducedSkeleton(c, l - 1);
            const ReducedSkeleton& coarse = type.reducedSkeleton(c, l);
            CHECK(coarse.kept_count <= fine.kept_count);
            CHECK(type.levelError(kS, c, l).max_m >= type.levelError(kS, c, l - 1).max_m);
            // A new level is a new error step (a clip with fewer steps repeats its coarsest), but
            // for the free one after level 0: joints that move nothing go at zero error.
            if (coarse.level != fine.level && type.levelError(kS, c, l - 1).max_m > 0.0f)
                CHECK(type.levelError(kS, c, l).max_m > type.levelError(kS, c, l - 1).max_m);
        }
        // Each kept level ends a run of errors within kLevelErrorNoise of the coarsest error: the
        // run's levels stay within the noise of its first, the next level is past it (when the
        // cap did not thin the steps).
        const SkeletonLod& lod = type.skeletonLod();
        const uint32_t n = lod.levelCount(clip);
        const float noise = kLevelErrorNoise * lod.levelError(clip, n - 1).max_m;
        if (type.levelCount(kS) < skeletonLevelCap(fx.asset.skeleton.jointCount()))
            for (uint32_t l = 1; l < type.levelCount(kS); ++l) {
                const uint32_t a = type.reducedSkeleton(c, l - 1).level, b = type.reducedSkeleton(c, l).level;
                if (a == b) continue;  // the repeated coarsest
                INFO("clip " << c << " drop levels " << a << ".." << b);
                CHECK(lod.levelError(clip, b).max_m <= lod.levelError(clip, a + 1).max_m + noise);
                if (b + 1 < n) CHECK(lod.levelError(clip, b + 1).max_m > lod.levelError(clip, a + 1).max_m + noise);
            }
        // Down to the skeleton layer's coarsest level (a clip-less asset stands in its bind pose).
        if (!fx.asset.clips.empty())
            CHECK(type.reducedSkeleton(c, type.levelCount(kS) - 1).level ==
              type.skeletonLod().levelCount(clip) - 1);
        for (uint32_t l = 1; l < type.levelCount(kK); ++l)
            CHECK(type.motionKeys(c, l).keyCount() <= type.motionKeys(c, l - 1).keyCount());
        if (type.clip(c).key_count >= 2) CHECK(type.motionKeys(c, type.levelCount(kK) - 1).keyCount() == 2);
    }
}

}  // namespace

TEST_CASE("default type levels: every skeleton step, mesh to its floor, motion to 2 keys, bounded", "[types]") {
    const CharacterType& cesium = test::cesiumCrowd().crowd;
    checkDefaultLevels(test::cesiumCrowd());
    // More and coarser than the four evenly spaced levels of explicit counts.
    for (uint32_t layer = 0; layer < kLodLayerCount; ++layer) CHECK(cesium.levelCount(layer) > 4);
    for (const char* path : {"fox/Fox.glb", "rigged-figure/RiggedFigure.glb", "simple-skin/SimpleSkin.gltf",
                             "male-base-mesh/male_base_mesh.glb"}) {
        INFO(path);
        checkDefaultLevels(test::bundledType(path));
    }
}

TEST_CASE("geometric level counts: steps of at most 1/sqrt(2), capped", "[types]") {
    CHECK(geometricLevelCount(1.0f, kMaxAutoLevels) == 1);
    CHECK(geometricLevelCount(0.5f, kMaxAutoLevels) == 3);      // 1, 0.71, 0.5
    CHECK(geometricLevelCount(1.0f / 64, kMaxAutoLevels) == 13);
    CHECK(geometricLevelCount(1e-9f, kMaxAutoLevels) == kMaxAutoLevels);
    for (const float floor_ratio : {0.5f, 0.1f, 1.0f / 64}) {
        const uint32_t n = geometricLevelCount(floor_ratio, kMaxAutoLevels);
        CHECK(geometricLevelRatio(floor_ratio, 0, n) == 1.0f);
        CHECK(geometricLevelRatio(floor_ratio, n - 1, n) == floor_ratio);
        for (uint32_t l = 1; l < n; ++l)
            CHECK(geometricLevelRatio(floor_ratio, l, n) >= geometricLevelRatio(floor_ratio, l - 1, n) * kLevelStep * 0.999f);
    }
    CHECK(motionTypeLevels(48, kAutoLevels) == geometricLevelCount(2.0f / 48, kMaxAutoLevels));
    CHECK(motionTypeLevels(2, kAutoLevels) == 1);
    CHECK(motionTypeLevels(48, 4) == 4);
    CHECK(skeletonLevelCap(19) == kMaxAutoLevels);
    CHECK(skeletonLevelCap(20001) == 4);
}

TEST_CASE("explicit level counts keep the even spacing", "[types]") {
    const test::CrowdFixture& fx = test::cesiumCrowd();
    CharacterTypeOptions o;
    o.skeleton_levels = o.mesh_levels = o.motion_levels = 4;
    CharacterType type;
    REQUIRE(type.build(fx.asset, o, "CesiumMan", Logger{}) == Result::Ok);
    for (uint32_t layer = 0; layer < kLodLayerCount; ++layer) CHECK(type.levelCount(layer) == 4);
    o.mesh_levels = 256;
    CHECK(type.build(fx.asset, o, "CesiumMan", Logger{}) == Result::InvalidArgument);
}

TEST_CASE("cost-aware screen error: the interval is sized first, the bound holds", "[screen_error]") {
    const float errors[4] = {0.0f, 0.01f, 0.02f, 0.04f};
    const float costs[4] = {1.0f, 0.5f, 0.25f, 0.125f};
    ScreenErrorSettings settings;
    ScreenErrorLayers layers;
    for (uint32_t l = 0; l < kLodLayerCount; ++l) {
        layers.errors[l] = errors;
        layers.count[l] = 4;
    }
    const LodState none;
    // Without costs: the plain split, staleness the rest.
    const ScreenErrorChoice plain = chooseScreenErrorLevels(settings, layers, 0.1f, kLodLayerMaskAll, none);
    CHECK(plain.interval == 1);
    CHECK(plain.error + plain.staleness <= 0.1f * 1.0001f);
    layers.cost[kS] = costs;
    layers.cost[kM] = costs;
    layers.max_interval = 4;
    for (const float drift : {0.001f, 0.02f, 0.2f}) {
        layers.drift_per_frame = drift;
        for (const float allowed : {0.0f, 0.005f, 0.05f, 0.1f, 1.0f}) {
            const ScreenErrorChoice c = chooseScreenErrorLevels(settings, layers, allowed, kLodLayerMaskAll, none);
            CHECK(c.interval >= 1);
            CHECK(c.interval <= 4);
            CHECK(c.error + c.staleness <= allowed * 1.0001f + 1e-7f);
            CHECK(c.staleness >= static_cast<float>(c.interval - 1) * drift * 0.9999f);
        }
    }
    // A tiny drift: the longest interval is free; a huge one: every frame.
    layers.drift_per_frame = 1e-4f;
    CHECK(chooseScreenErrorLevels(settings, layers, 0.1f, kLodLayerMaskAll, none).interval == 4);
    layers.drift_per_frame = 1.0f;
    CHECK(chooseScreenErrorLevels(settings, layers, 0.1f, kLodLayerMaskAll, none).interval == 1);
    // Without the motion layer nothing is held.
    layers.drift_per_frame = 1e-4f;
    const ScreenErrorChoice still = chooseScreenErrorLevels(settings, layers, 0.1f, 0x3u, none);
    CHECK(still.staleness == 0.0f);
    CHECK(still.interval == 1);
}

}  // namespace mlod
