#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "skeleton/skeleton_test_helpers.hpp"
#include "mlod/core/euler.hpp"
#include "mlod/skeleton/joint_energy.hpp"
#include "support/generated_rigs.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

// root - a - b - c chain along +Y; a clip whose keys set a's rotation about X from `angles`.
void makeSwingAsset(Asset& asset, const std::vector<float>& angles, int axis = 0) {
    int32_t p = kNoParent;
    for (const char* name : {"root", "a", "b", "c"})
        p = static_cast<int32_t>(test::addBoneJoint(asset.skeleton, name, p, Vec3(0, 1, 0)));
    Clip clip;
    clip.name = "swing";
    clip.key_count = static_cast<uint32_t>(angles.size());
    clip.duration = static_cast<float>(angles.size() - 1) / clip.sample_rate;
    for (float angle : angles)
        for (uint32_t j = 0; j < 4; ++j) {
            Transform t = asset.skeleton.bind_local[j];
            if (j == 1) {
                Vec3 e(0.0f);
                e[axis] = angle;
                t.rotation = quatFromEulerXYZ(e);
            }
            clip.keys.push_back(t);
        }
    asset.clips.push_back(std::move(clip));
}

}  // namespace

TEST_CASE("joint energy is the total variation: a swing that comes back counts", "[skeleton]") {
    Asset asset;
    makeSwingAsset(asset, {0.0f, 0.25f, 0.5f, 0.25f, 0.0f});
    JointEnergies e;
    REQUIRE(computeJointEnergies(asset, Logger{}, e) == Result::Ok);
    REQUIRE(e.clip_count == 1);
    // depth(a) = 1, h = 3: weight 2/3; variation 1 rad over range pi.
    CHECK(e.clip(0)[1] == Approx(2.0 / 3.0 * 1.0 / kPi).epsilon(1e-5));
    CHECK(e.clip(0)[0] == 0.0f);  // still
    CHECK(e.clip(0)[2] == 0.0f);  // still relative to its parent
    CHECK(e.max_over_clips[1] == e.clip(0)[1]);

    SECTION("a smaller rotation range makes the same motion cost more") {
        asset.skeleton.rotation_range[1] = Vec3(kPi / 2, kPi, kPi);
        JointEnergies f;
        REQUIRE(computeJointEnergies(asset, Logger{}, f) == Result::Ok);
        CHECK(f.clip(0)[1] == Approx(2.0 * e.clip(0)[1]).epsilon(1e-5));
    }
}

TEST_CASE("euler angles unwrap across +-pi, so a small step stays small", "[skeleton]") {
    Asset asset;
    // About Z through pi: 0.8 pi, 0.95 pi, 1.05 pi (= -0.95 pi wrapped), 1.2 pi.
    makeSwingAsset(asset, {0.8f * kPi, 0.95f * kPi, 1.05f * kPi, 1.2f * kPi}, 2);
    JointEnergies e;
    REQUIRE(computeJointEnergies(asset, Logger{}, e) == Result::Ok);
    CHECK(e.clip(0)[1] == Approx(2.0 / 3.0 * (0.4 * kPi) / kPi).epsilon(1e-4));
}

TEST_CASE("key step energy is the per-key sum the clip energy adds up", "[skeleton]") {
    Asset asset;
    test::makeBiped(asset);
    ClipEulerTable table;
    REQUIRE(buildClipEulerTable(asset.skeleton, asset.clips[0], Logger{}, table) == Result::Ok);
    REQUIRE(table.key_count == asset.clips[0].key_count);
    std::vector<float> energies(table.joint_count);
    clipJointEnergies(table, energies.data());
    double from_steps = 0.0, from_energies = 0.0;
    for (uint32_t k = 1; k < table.key_count; ++k) {
        const float step = keyStepEnergy(table, k - 1, k);
        float by_joint = 0.0f;
        for (uint32_t j = 0; j < table.joint_count; ++j) by_joint += jointStepEnergy(table, j, k - 1, k);
        CHECK(step == Approx(by_joint).epsilon(1e-5));
        CHECK(keyStepEnergy(table, k, k - 1) == step);  // symmetric
        from_steps += step;
    }
    for (float v : energies) from_energies += v;
    CHECK(from_steps == Approx(from_energies).epsilon(1e-4));
    CHECK(keyStepEnergy(table, 3, 3) == 0.0f);
}

TEST_CASE("biped energies: still joints are zero, swinging ones positive", "[skeleton]") {
    Asset asset;
    test::makeBiped(asset);
    JointEnergies e;
    REQUIRE(computeJointEnergies(asset, Logger{}, e) == Result::Ok);
    for (uint32_t j = 0; j < asset.skeleton.jointCount(); ++j) {
        const std::string& name = asset.skeleton.names[j].c_str();
        const bool still = name == "chest" || name == "neck" || name == "head" || name.rfind("shoulder_", 0) == 0 ||
                           name.rfind("hand_", 0) == 0 || name.rfind("foot_", 0) == 0 || name.rfind("toe_", 0) == 0;
        INFO(name);
        if (still) CHECK(e.max_over_clips[j] == 0.0f);
        if (name.rfind("upper_arm_", 0) == 0 || name.rfind("index_01_", 0) == 0 || name.rfind("thigh_", 0) == 0)
            CHECK(e.max_over_clips[j] > 0.0f);
    }
}

TEST_CASE("depth weight with h == 0 is 1", "[skeleton]") {
    Asset asset;
    test::addBoneJoint(asset.skeleton, "only", kNoParent, Vec3(0));
    Clip clip;
    clip.name = "spin";
    clip.key_count = 3;
    for (float angle : {0.0f, 0.5f, 0.0f}) {
        Transform t;
        t.rotation = quatFromEulerXYZ(Vec3(angle, 0, 0));
        clip.keys.push_back(t);
    }
    asset.clips.push_back(std::move(clip));
    JointEnergies e;
    REQUIRE(computeJointEnergies(asset, Logger{}, e) == Result::Ok);
    CHECK(e.clip(0)[0] == Approx(1.0 / kPi).epsilon(1e-5));
}

TEST_CASE("energies of an asset without clips are zero, with a warning", "[skeleton]") {
    Asset asset;
    test::makeBiped(asset);
    asset.clips.clear();
    asset.source_path = "generated-biped";
    test::CapturedLog log;
    JointEnergies e;
    REQUIRE(computeJointEnergies(asset, log.logger(), e) == Result::Ok);
    CHECK(log.count(LogLevel::Warning) == 1);
    CHECK(log.contains("generated-biped"));
    CHECK(log.contains("no clips"));
    CHECK(e.clip_count == 0);
    REQUIRE(e.max_over_clips.size() == asset.skeleton.jointCount());
    for (float v : e.max_over_clips) CHECK(v == 0.0f);
}

TEST_CASE("a malformed clip is rejected by name, leaving no half-made energies", "[skeleton]") {
    Asset asset;
    makeSwingAsset(asset, {0.0f, 0.5f, 0.0f});
    asset.clips[0].keys.pop_back();
    test::CapturedLog log;
    JointEnergies e;
    CHECK(computeJointEnergies(asset, log.logger(), e) == Result::InvalidArgument);
    CHECK(log.contains("swing"));
    CHECK(e.per_clip.empty());
    CHECK(e.max_over_clips.empty());
}
