// Every bundled glTF asset imports with the counts MANIFEST.json records.
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "mlod/io/import.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

struct ExpectedClip {
    const char* name;
    uint32_t keys;
    float duration;
};

struct ExpectedAsset {
    const char* path;
    uint32_t joints, vertices, triangles;
    std::vector<ExpectedClip> clips;
};

// Copied from samples/assets/MANIFEST.json (durations rounded there to 1e-4).
const std::vector<ExpectedAsset>& manifest() {
    static const std::vector<ExpectedAsset> table = {
        {"cesium-man/CesiumMan.glb", 19, 3273, 4672, {{"", 48, 2.0f}}},
        {"cesium-man/glTF/CesiumMan.gltf", 19, 3273, 4672, {{"", 48, 2.0f}}},
        {"fox/Fox.glb", 24, 1728, 576, {{"Survey", 83, 3.4167f}, {"Walk", 18, 0.7083f}, {"Run", 25, 1.1583f}}},
        {"male-base-mesh/male_base_mesh.glb", 56, 1226, 1804, {}},
        {"quaternius-wizard/Wizard.glb", 32, 5413, 5376,
         {{"Death", 29, 1.1667f}, {"Idle", 76, 3.125f}, {"Idle_Weapon", 76, 3.125f}, {"PickUp", 31, 1.25f},
          {"Punch", 19, 0.75f}, {"RecieveHit", 16, 0.625f}, {"RecieveHit_Attacking", 16, 0.625f},
          {"Run", 22, 0.875f}, {"Spell1", 30, 1.2083f}, {"Staff_Attack", 19, 0.75f}, {"Walk", 31, 1.25f}}},
        {"rigged-figure/RiggedFigure.glb", 19, 370, 256, {{"", 2, 1.25f}}},
        {"rigged-simple/RiggedSimple.glb", 2, 160, 188, {{"", 50, 2.0833f}}},
        {"robot-expressive/RobotExpressive.glb", 43, 7214, 3237,
         {{"Dance", 81, 3.3333f}, {"Death", 24, 0.9583f}, {"Idle", 81, 3.3333f}, {"Jump", 18, 0.7083f},
          {"No", 41, 1.6667f}, {"Punch", 21, 0.8333f}, {"Running", 24, 0.9583f}, {"Sitting", 11, 0.4167f},
          {"Standing", 11, 0.4167f}, {"ThumbsUp", 39, 1.5833f}, {"Walking", 24, 0.9583f}, {"WalkJump", 21, 0.8333f},
          {"Wave", 45, 1.8333f}, {"Yes", 41, 1.6667f}}},
        {"simple-skin/SimpleSkin.gltf", 2, 10, 8, {{"", 12, 5.5f}}},
    };
    return table;
}

}  // namespace

TEST_CASE("every bundled glTF asset matches MANIFEST.json", "[io]") {
    for (const ExpectedAsset& e : manifest()) {
        DYNAMIC_SECTION(e.path) {
            test::CapturedLog log;
            Asset asset;
            const std::string path = test::assetPath(e.path);
            const Result r = importGltf(path.c_str(), ImportOptions{}, log.logger(), asset);
            INFO(log.joined());
            REQUIRE(r == Result::Ok);
            CHECK(log.count(LogLevel::Error) == 0);
            CHECK(asset.skeleton.jointCount() == e.joints);
            CHECK(asset.source.vertices == e.vertices);
            CHECK(asset.source.triangles == e.triangles);
            CHECK(asset.source_path == path.c_str());
            CHECK(asset.hasMesh());
            REQUIRE(asset.clips.size() == e.clips.size());
            for (size_t i = 0; i < e.clips.size(); ++i) {
                INFO("clip " << i << " '" << e.clips[i].name << "'");
                CHECK(asset.clips[i].name == e.clips[i].name);
                CHECK(asset.clips[i].key_count == e.clips[i].keys);
                CHECK(asset.clips[i].duration == Approx(e.clips[i].duration).margin(1e-3));
            }
            CHECK(validateAsset(asset, "test", log.logger()) == Result::Ok);
        }
    }
}

TEST_CASE("loadAsset dispatches .gltf and .glb to the glTF importer", "[io]") {
    test::CapturedLog log;
    Asset asset;
    REQUIRE(loadAsset(test::assetPath("rigged-simple/RiggedSimple.glb").c_str(), ImportOptions{}, log.logger(), asset) ==
            Result::Ok);
    CHECK(asset.skeleton.jointCount() == 2);
    REQUIRE(loadAsset(test::assetPath("simple-skin/SimpleSkin.gltf").c_str(), ImportOptions{}, log.logger(), asset) ==
            Result::Ok);
    CHECK(asset.skeleton.jointCount() == 2);
}

TEST_CASE("CesiumMan.gltf with an external buffer gives exactly the asset of CesiumMan.glb", "[io]") {
    test::CapturedLog log;
    Asset a, b;
    REQUIRE(importGltf(test::assetPath("cesium-man/glTF/CesiumMan.gltf").c_str(), {}, log.logger(), a) == Result::Ok);
    REQUIRE(importGltf(test::assetPath("cesium-man/CesiumMan.glb").c_str(), {}, log.logger(), b) == Result::Ok);
    const Skeleton &sa = a.skeleton, &sb = b.skeleton;
    REQUIRE(sa.jointCount() == sb.jointCount());
    CHECK(sa.names == sb.names);
    CHECK(sa.parents == sb.parents);
    for (uint32_t j = 0; j < sa.jointCount(); ++j) {
        CHECK(sa.bind_local[j].translation == sb.bind_local[j].translation);
        CHECK(sa.bind_local[j].rotation == sb.bind_local[j].rotation);
        CHECK(sa.bind_local[j].scale == sb.bind_local[j].scale);
        CHECK(sa.inverse_bind[j] == sb.inverse_bind[j]);
    }
    CHECK(a.mesh.positions == b.mesh.positions);
    CHECK(a.mesh.normals == b.mesh.normals);
    CHECK(a.mesh.uv0 == b.mesh.uv0);
    CHECK(a.mesh.joints == b.mesh.joints);
    CHECK(a.mesh.weights == b.mesh.weights);
    CHECK(a.mesh.indices == b.mesh.indices);
    CHECK(a.mesh.max_influences == b.mesh.max_influences);
    REQUIRE(a.mesh.materials.size() == b.mesh.materials.size());
    for (size_t i = 0; i < a.mesh.materials.size(); ++i) {
        CHECK(a.mesh.materials[i].first_triangle == b.mesh.materials[i].first_triangle);
        CHECK(a.mesh.materials[i].triangle_count == b.mesh.materials[i].triangle_count);
        CHECK(a.mesh.materials[i].material == b.mesh.materials[i].material);
    }
    REQUIRE(a.clips.size() == b.clips.size());
    for (size_t c = 0; c < a.clips.size(); ++c) {
        CHECK(a.clips[c].key_count == b.clips[c].key_count);
        CHECK(a.clips[c].sample_rate == b.clips[c].sample_rate);
        CHECK(a.clips[c].first_key_time == b.clips[c].first_key_time);
        CHECK(a.clips[c].duration == b.clips[c].duration);
        REQUIRE(a.clips[c].keys.size() == b.clips[c].keys.size());
        for (size_t k = 0; k < a.clips[c].keys.size(); ++k) {
            CHECK(a.clips[c].keys[k].translation == b.clips[c].keys[k].translation);
            CHECK(a.clips[c].keys[k].rotation == b.clips[c].keys[k].rotation);
            CHECK(a.clips[c].keys[k].scale == b.clips[c].keys[k].scale);
        }
    }
}

TEST_CASE("CesiumMan keeps its uniform source keys: 48 keys from 1/24 s at 24 Hz", "[io]") {
    test::CapturedLog log;
    Asset asset;
    REQUIRE(importGltf(test::assetPath("cesium-man/CesiumMan.glb").c_str(), {}, log.logger(), asset) == Result::Ok);
    REQUIRE(asset.clips.size() == 1);
    const Clip& clip = asset.clips[0];
    CHECK(clip.first_key_time == Approx(1.0f / 24.0f).margin(1e-5));
    CHECK(clip.sample_rate == Approx(24.0f).epsilon(1e-3));
    CHECK(clip.keyTime(clip.key_count - 1) == Approx(2.0f).margin(1e-4));
}

TEST_CASE("SimpleSkin loads from data URIs with a 2-joint chain", "[io]") {
    test::CapturedLog log;
    Asset asset;
    REQUIRE(importGltf(test::assetPath("simple-skin/SimpleSkin.gltf").c_str(), {}, log.logger(), asset) == Result::Ok);
    REQUIRE(asset.skeleton.jointCount() == 2);
    CHECK(asset.skeleton.parents[0] == kNoParent);
    CHECK(asset.skeleton.parents[1] == 0);
    CHECK(asset.mesh.vertexCount() == 10);
    CHECK(asset.mesh.triangleCount() == 8);
    CHECK(asset.source.rigid_attachments == 0);
}

TEST_CASE("RobotExpressive: two skins merge into one 43-joint skeleton with 12 rigid attachments", "[io]") {
    test::CapturedLog log;
    Asset asset;
    REQUIRE(importGltf(test::assetPath("robot-expressive/RobotExpressive.glb").c_str(), {}, log.logger(), asset) ==
            Result::Ok);
    INFO(log.joined());
    CHECK(asset.skeleton.jointCount() == 43);
    CHECK(asset.source.rigid_attachments == 12);
    CHECK(asset.source.dropped_morph_targets > 0);
    CHECK(asset.source.renormalized_vertices > 0);
    CHECK(log.contains("morph targets dropped"));
    CHECK(log.contains("renormalized"));
    CHECK(log.contains("RobotExpressive.glb"));
    // Names are unique: the two skins' identical joint lists were merged by node.
    for (uint32_t i = 0; i < asset.skeleton.jointCount(); ++i)
        for (uint32_t j = i + 1; j < asset.skeleton.jointCount(); ++j)
            CHECK(asset.skeleton.names[i] != asset.skeleton.names[j]);
}

TEST_CASE("Wizard: 5 rigid attachments (face, shoulder pads, staff, pouch)", "[io]") {
    test::CapturedLog log;
    Asset asset;
    REQUIRE(importGltf(test::assetPath("quaternius-wizard/Wizard.glb").c_str(), {}, log.logger(), asset) == Result::Ok);
    CHECK(asset.source.rigid_attachments == 5);
    CHECK(asset.skeleton.jointCount() == 32);
    CHECK(asset.mesh.hasUv0());
    CHECK(asset.mesh.hasNormals());
}

TEST_CASE("an explicit resample rate applies only to clips with non-uniform keys", "[io]") {
    test::CapturedLog log;
    Asset asset;
    ImportOptions options;
    options.resample_rate = 60.0f;
    REQUIRE(importGltf(test::assetPath("fox/Fox.glb").c_str(), options, log.logger(), asset) == Result::Ok);
    REQUIRE(asset.clips.size() == 3);
    // Survey and Walk are uniform at 24 Hz; Run has a gap in its key times.
    CHECK(asset.clips[0].key_count == 83);
    CHECK(asset.clips[0].sample_rate == Approx(24.0f).epsilon(1e-3));
    const Clip& run = asset.clips[2];
    CHECK(run.sample_rate == Approx(60.0f).epsilon(0.02));
    CHECK(run.key_count == static_cast<uint32_t>(std::ceil(1.1583f * 60.0f - 1e-3f)) + 1);
    CHECK(run.keyTime(run.key_count - 1) == Approx(run.duration).margin(1e-4));
}
