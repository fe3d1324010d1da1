// Baked palettes (offline/baked_palettes.hpp, docs/lod_control.md "Baked palettes"): the baked
// palette against the exact pose (at the samples: the same matrices; at the midpoints: within
// the stored error, which is what they reach), the byte limit, the controller's choice (only
// where the baked error fits the motion layer's part, cheaper, at skeleton level 0) and the
// crowd's use of it. One shared type (CesiumMan's default, built or loaded once).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "crowd_test_util.hpp"
#include "mlod/core/pose.hpp"
#include "mlod/offline/type_cache.hpp"
#include "mlod/runtime/screen_error.hpp"
#include "support/generated_rigs.hpp"

using namespace mlod;

namespace {

// Largest skinned displacement between two palettes over the type's mesh.
double skinnedDistance(const CharacterType& type, const Mat4* a, const Mat4* b) {
    const SkinnedMesh& mesh = type.mesh().vertices;
    std::vector<Vec3> pa(mesh.vertexCount()), pb(mesh.vertexCount());
    skinMesh(mesh, a, pa.data(), nullptr);
    skinMesh(mesh, b, pb.data(), nullptr);
    double worst = 0.0;
    for (size_t v = 0; v < pa.size(); ++v) worst = std::max(worst, static_cast<double>(glm::length(pa[v] - pb[v])));
    return worst;
}

}  // namespace

TEST_CASE("a baked palette is the exact pose at its samples and within its stored error between them", "[baked]") {
    const CharacterType& type = test::cesiumCrowd().crowd;
    const uint32_t joints = type.jointCount();
    REQUIRE(type.reducedSkeleton(0, 0).kept_count == joints);  // level 0: the full skeleton
    REQUIRE(type.baked(0));
    const BakedClip& b = type.bakedClip(0);
    const MotionKeys& keys = type.motionKeys(0, 0);
    CHECK(b.key_count == type.clip(0).key_count);
    CHECK(b.key_stride == (keys.sample_rate > kMaxBakeRate ? static_cast<uint32_t>(std::ceil(keys.sample_rate / kMaxBakeRate)) : 1u));
    CHECK(type.bakedBytes(0) == uint64_t{b.sample_count} * joints * 12 * sizeof(float));
    CHECK(type.bakedBytes() >= type.bakedBytes(0));
    std::vector<Transform> locals(joints);
    std::vector<Mat4> model(joints), exact(joints), baked(joints);
    for (uint32_t i = 0; i < b.sample_count; ++i) {  // at the samples: the same matrices
        const uint32_t key = std::min(i * b.key_stride, b.key_count - 1);
        const float t = keys.first_key_time + static_cast<float>(key) / keys.sample_rate;
        type.exactPalette(0, t, true, locals.data(), model.data(), exact.data());
        type.bakedPalette(0, t, true, baked.data());
        for (uint32_t j = 0; j < joints; ++j)
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) REQUIRE(baked[j][c][r] == Approx(exact[j][c][r]).margin(1e-6));
    }
    // At the midpoints: within the stored max, and the stored max is reached (it is measured
    // there, not a loose bound); the RMS is below the max and above 0 for a walk.
    double worst = 0.0;
    for (uint32_t i = 0; i + 1 < b.sample_count; ++i) {
        const float k0 = static_cast<float>(i * b.key_stride);
        const float k1 = static_cast<float>(std::min((i + 1) * b.key_stride, b.key_count - 1));
        const float t = keys.first_key_time + 0.5f * (k0 + k1) / keys.sample_rate;
        type.exactPalette(0, t, false, locals.data(), model.data(), exact.data());
        type.bakedPalette(0, t, false, baked.data());
        const double d = skinnedDistance(type, exact.data(), baked.data());
        CHECK(d <= static_cast<double>(b.error.max_m) * (1.0 + 1e-5));
        worst = std::max(worst, d);
    }
    CHECK(worst == Approx(b.error.max_m).epsilon(1e-4));
    CHECK(b.error.max_m > 0.0f);
    CHECK(b.error.rms_m > 0.0f);
    CHECK(b.error.rms_m <= b.error.max_m);
    // Between a sample and a midpoint the lerp is no worse than at the midpoint (a quarter step).
    type.exactPalette(0, keys.first_key_time + 0.25f / keys.sample_rate, false, locals.data(), model.data(), exact.data());
    type.bakedPalette(0, keys.first_key_time + 0.25f / keys.sample_rate, false, baked.data());
    CHECK(skinnedDistance(type, exact.data(), baked.data()) <= b.error.max_m);
    if (std::getenv("MLOD_TEST_VERBOSE"))
        std::printf("CesiumMan clip 0: %u samples (stride %u), %llu bytes, baked error max %.3f mm rms %.3f mm\n",
                    b.sample_count, b.key_stride, static_cast<unsigned long long>(type.bakedBytes(0)),
                    1e3 * b.error.max_m, 1e3 * b.error.rms_m);
}

TEST_CASE("the controller takes the baked level only where its error fits the motion part and it is cheaper", "[baked]") {
    const float skeleton[] = {0.0f, 0.05f};
    const float mesh[] = {0.0f, 0.001f, 0.01f};
    const float motion[] = {0.0f, 0.02f};
    const float skeleton_cost[] = {1.0f, 0.5f};
    const float mesh_cost[] = {1.0f, 0.5f, 0.2f};
    ScreenErrorLayers layers;
    layers.errors[0] = skeleton, layers.count[0] = 2, layers.cost[0] = skeleton_cost;
    layers.errors[1] = mesh, layers.count[1] = 3, layers.cost[1] = mesh_cost;
    layers.errors[2] = motion, layers.count[2] = 2;
    layers.drift_per_frame = 0.01f;
    layers.max_interval = 4;
    ScreenErrorSettings settings;
    const LodState none;
    // Allowed 0.03: n = 4 reserves 0.03 (nothing left), n = 2 leaves 0.02: skeleton part 0.0067,
    // mesh 0.0067 (level 1), motion part ~0.0093.
    layers.baked_error = 0.004f;
    layers.baked_cost = kBakedPoseCost;
    const ScreenErrorChoice with = chooseScreenErrorLevels(settings, layers, 0.03f, kLodLayerMaskAll, none);
    CHECK(with.baked);
    CHECK(with.level[0] == 0);  // the full skeleton
    CHECK(with.level[2] == 0);
    CHECK(with.error + with.staleness <= 0.03f + 1e-7f);
    CHECK(with.error >= layers.baked_error);  // its error is counted
    // A baked error larger than any motion part: never baked, the plain choice.
    layers.baked_error = 0.05f;
    const ScreenErrorChoice too_big = chooseScreenErrorLevels(settings, layers, 0.03f, kLodLayerMaskAll, none);
    CHECK_FALSE(too_big.baked);
    layers.baked_error = -1.0f;  // none offered: same choice
    const ScreenErrorChoice plain = chooseScreenErrorLevels(settings, layers, 0.03f, kLodLayerMaskAll, none);
    CHECK(plain.level[0] == too_big.level[0]);
    CHECK(plain.level[1] == too_big.level[1]);
    CHECK(plain.interval == too_big.interval);
    // A baked pose that costs more than the pose path is not taken.
    layers.baked_error = 0.004f;
    layers.baked_cost = 5.0f;
    CHECK_FALSE(chooseScreenErrorLevels(settings, layers, 0.03f, kLodLayerMaskAll, none).baked);
    // The motion layer held at full detail: never baked (it is a motion level).
    layers.baked_cost = kBakedPoseCost;
    CHECK_FALSE(chooseScreenErrorLevels(settings, layers, 0.03f, kLodLayerMaskAll & ~4u, none).baked);
    // Hysteresis: a baked error just under the motion part is kept once baked, not entered.
    const float part = [&] {
        for (float e = 0.02f; e > 0.0f; e -= 0.00005f) {
            layers.baked_error = e;
            layers.previous_baked = true;
            if (chooseScreenErrorLevels(settings, layers, 0.03f, kLodLayerMaskAll, none).baked) return e;
        }
        return 0.0f;
    }();
    REQUIRE(part > 0.0f);
    layers.baked_error = part;
    layers.previous_baked = false;
    CHECK_FALSE(chooseScreenErrorLevels(settings, layers, 0.03f, kLodLayerMaskAll, none).baked);
}

TEST_CASE("a crowd poses far characters from the baked palettes, near ones exactly, within the tolerance", "[baked]") {
    const CharacterType& type = test::cesiumCrowd().crowd;
    for (const bool on : {true, false}) {
        CrowdContextOptions options;
        options.baked_palettes = on;
        test::PairedCrowd c;
        test::makePairedCrowd(type, options, 12, c);
        uint32_t baked = 0, exact = 0;
        std::vector<Transform> locals(type.jointCount());
        std::vector<Mat4> model(type.jointCount()), reference(type.jointCount());
        for (int f = 0; f < 6; ++f) {
            test::stepPaired(c);
            for (size_t i = 0; i < c.lod_ids.size(); ++i) {
                CharacterLod lod;
                REQUIRE(c.lod.characterLod(c.lod_ids[i], &lod) == Result::Ok);
                CHECK(lod.error_px <= options.screen_error.pixel_tolerance * 1.0001f);
                if (!lod.baked) {
                    exact += lod.updated;
                    continue;
                }
                CHECK(on);
                CHECK(lod.level[0] == 0);
                CHECK(lod.kept_joints == type.jointCount());
                if (!lod.updated) continue;
                ++baked;
                // The palette is the baked one at the character's time, and within the baked error
                // of the full-detail crowd's exact palette.
                CharacterDesc d;
                REQUIRE(c.lod.character(c.lod_ids[i], &d) == Result::Ok);
                const Mat4* shown = nullptr;
                const Mat4* full = nullptr;
                REQUIRE(c.lod.palette(c.lod_ids[i], &shown) == Result::Ok);
                REQUIRE(c.full.palette(c.full_ids[i], &full) == Result::Ok);
                type.bakedPalette(d.clip, d.time, d.loop, reference.data());
                for (uint32_t j = 0; j < type.jointCount(); ++j) REQUIRE(shown[j] == reference[j]);
                CHECK(skinnedDistance(type, shown, full) <= type.bakedClip(d.clip).error.max_m * (1.0 + 1e-5) + 1e-6);
            }
        }
        if (on) {
            CHECK(baked > 0);   // the far ones
            CHECK(exact > 0);   // the 1 m one cannot afford the baked error
        } else {
            CHECK(baked == 0);
        }
    }
}

TEST_CASE("the baked byte limit leaves clips past it unbaked, and the type still works", "[baked]") {
    const test::CrowdFixture& f = test::bundledType("rigged-simple/RiggedSimple.glb");
    CharacterTypeOptions options;
    options.baked_bytes_limit = f.crowd.bakedBytes(0) - 1;  // the first clip no longer fits
    REQUIRE(f.crowd.baked(0));
    CharacterType small;
    REQUIRE(small.build(f.asset, options, "RiggedSimple", Logger{}) == Result::Ok);
    CHECK_FALSE(small.baked(0));
    CHECK(small.bakedBytes() <= options.baked_bytes_limit);
    CHECK(small.bakedClip(0).sample_count == 0);
    options.baked_bytes_limit = 0;
    CharacterType none;
    REQUIRE(none.build(f.asset, options, "RiggedSimple", Logger{}) == Result::Ok);
    CHECK(none.bakedBytes() == 0);
    CrowdContext ctx;
    REQUIRE(ctx.create(none, CrowdContextOptions{}, Logger{}) == Result::Ok);
    std::vector<CharacterId> ids = test::spawnRow(ctx, 4, 40.0f, 10.0f);
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    CrowdFrame frame;
    frame.dt = 1.0f / 60.0f;
    for (int i = 0; i < 3; ++i) test::runFrame(ctx, frame, scratch);
    for (CharacterId id : ids) {
        CharacterLod lod;
        REQUIRE(ctx.characterLod(id, &lod) == Result::Ok);
        CHECK_FALSE(lod.baked);
    }
}

TEST_CASE("a short clip keyed above the bake rate keeps its ends as samples and its type's cache loads", "[baked]") {
    // A 3-key clip at 200 Hz asked for a stride of 4 keys (past its last key), and a one-key
    // pose above 60 Hz for 2: the bake wrote them, the cache refused them on load.
    for (const float rate : {30.0f, 100.0f, 200.0f, 1000.0f}) {
        for (const uint32_t keys : {1u, 2u, 3u}) {
            Asset a;
            test::makeTube(a, 4, 200, keys);
            for (Clip& c : a.clips) {
                c.sample_rate = rate;
                c.duration = static_cast<float>(c.key_count - 1) / rate;
            }
            CharacterType t;
            REQUIRE(t.build(a, CharacterTypeOptions{}, "tube", Logger{}) == Result::Ok);
            REQUIRE(t.baked(0));
            const BakedClip& b = t.bakedClip(0);
            CHECK(b.key_stride >= 1);
            CHECK(b.key_stride <= std::max(1u, b.key_count - 1));
            CHECK(b.sample_count >= (b.key_count <= 1 ? 1u : 2u));  // first and last key
            std::vector<unsigned char> bytes(typeCacheSize(t));
            REQUIRE(writeTypeCache(t, bytes.data(), bytes.size(), Logger{}) == Result::Ok);
            CharacterType back;
            test::CapturedLog log;
            INFO("rate " << rate << " keys " << keys << ": " << log.joined());
            CHECK(loadTypeCache(bytes.data(), bytes.size(), InputLimits{}, "tube", log.logger(), back) == Result::Ok);
        }
    }
}

TEST_CASE("a budget frame that un-bakes characters does not keep them unbaked once it ends", "[baked]") {
    const CharacterType& type = test::cesiumCrowd().crowd;
    test::PairedCrowd c;
    test::makePairedCrowd(type, CrowdContextOptions{}, 12, c);
    const auto bakedCount = [&] {
        int n = 0;
        for (CharacterId id : c.lod_ids) {
            CharacterLod l;
            REQUIRE(c.lod.characterLod(id, &l) == Result::Ok);
            n += l.baked ? 1 : 0;
        }
        return n;
    };
    for (int f = 0; f < 5; ++f) test::stepPaired(c);
    const int before = bakedCount();
    REQUIRE(before > 0);
    c.frame.budget = CrowdBudget::Joints;  // half the crowd's joints: skeletons are demoted
    c.frame.budget_limit = 12 * type.jointCount() / 2;
    test::stepPaired(c);
    CHECK(bakedCount() < before);
    c.frame.budget = CrowdBudget::None;
    c.frame.budget_limit = 0;
    for (int f = 0; f < 5; ++f) test::stepPaired(c);  // the camera did not move: the kept choices
    CHECK(bakedCount() == before);
}

TEST_CASE("a clip change between begin and update poses a baked character from its new clip", "[baked]") {
    const test::CrowdFixture& fx = test::bundledType("fox/Fox.glb");
    REQUIRE(fx.crowd.clipCount() >= 2);
    CharacterTypeOptions o;
    o.baked_bytes_limit = fx.crowd.bakedBytes(0);  // clip 0 baked, clip 1 not
    CharacterType t;
    REQUIRE(t.build(fx.asset, o, "Fox", Logger{}) == Result::Ok);
    REQUIRE(t.baked(0));
    REQUIRE_FALSE(t.baked(1));
    CrowdContextOptions co;
    co.max_characters = 1;
    CrowdContext ctx;
    REQUIRE(ctx.create(t, co, Logger{}) == Result::Ok);
    CharacterDesc d;
    d.position = Vec3(300.0f, 0.0f, 0.0f);
    CharacterId id = kNoCharacter;
    REQUIRE(ctx.spawn(d, &id) == Result::Ok);
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    CrowdFrame frame;
    frame.camera.vertical_fov = test::kTestFov;
    frame.camera.viewport_height = test::kTestViewportHeight;
    frame.dt = 1.0f / 60.0f;
    for (int f = 0; f < 4; ++f) test::runFrame(ctx, frame, scratch);
    CharacterLod lod;
    REQUIRE(ctx.characterLod(id, &lod) == Result::Ok);
    REQUIRE(lod.baked);
    REQUIRE(ctx.beginFrame(frame) == Result::Ok);
    REQUIRE(ctx.character(id, &d) == Result::Ok);
    d.clip = 1;
    d.time = 0.3f;
    REQUIRE(ctx.setCharacter(id, d) == Result::Ok);
    REQUIRE(ctx.updateRange(0, ctx.slotCount(), scratch.data(), scratch.size()) == Result::Ok);
    REQUIRE(ctx.characterLod(id, &lod) == Result::Ok);
    CHECK_FALSE(lod.baked);
    const Mat4* shown = nullptr;
    REQUIRE(ctx.palette(id, &shown) == Result::Ok);
    const uint32_t joints = t.jointCount();
    std::vector<Transform> locals(joints);
    std::vector<Mat4> model(joints), exact(joints);
    t.exactPalette(1, 0.3f, true, locals.data(), model.data(), exact.data());
    CHECK(skinnedDistance(t, shown, exact.data()) == 0.0);  // skeleton and motion level 0: exact
}
