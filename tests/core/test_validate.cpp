// validateAsset: a valid asset passes, and every invariant it checks has a case that breaks it.
#include <catch2/catch.hpp>

#include <functional>
#include <limits>
#include <string>

#include "mlod/core/model.hpp"
#include "support/generated_rigs.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Breaks a fresh tube asset with `mutate` and expects `code` and a message naming the context.
void expectInvalid(const std::function<void(Asset&)>& mutate, Result code, const std::string& needle) {
    Asset a;
    test::makeTube(a, 3, 300, 4);
    mutate(a);
    test::CapturedLog log;
    const Result r = validateAsset(a, "ctx.glb", log.logger());
    INFO(log.joined());
    CHECK(r == code);
    CHECK(log.contains("ctx.glb: "));
    CHECK(log.contains(needle));
}

}  // namespace

TEST_CASE("validateAsset accepts the generated assets", "[core][validate]") {
    Asset a;
    test::makeTube(a, 3, 300, 4);
    test::CapturedLog log;
    CHECK(validateAsset(a, "ctx", log.logger()) == Result::Ok);
    CHECK(log.entries.empty());
    a.mesh.materials.clear();  // no material ranges is fine
    CHECK(validateAsset(a, "ctx", log.logger()) == Result::Ok);
    a.mesh.normals.clear();    // normals and uv0 are optional
    a.mesh.uv0.clear();
    CHECK(validateAsset(a, "ctx", log.logger()) == Result::Ok);
    a.clips.clear();           // so are clips
    CHECK(validateAsset(a, "ctx", log.logger()) == Result::Ok);
}

TEST_CASE("validateAsset: skeleton invariants", "[core][validate]") {
    expectInvalid([](Asset& a) { a.skeleton = Skeleton(a.resource); }, Result::InvalidData, "no joints");
    expectInvalid([](Asset& a) { a.skeleton.names.pop_back(); }, Result::InvalidData, "disagree on the joint count");
    expectInvalid([](Asset& a) { a.skeleton.inverse_bind.pop_back(); }, Result::InvalidData, "disagree on the joint count");
    expectInvalid([](Asset& a) { a.skeleton.bind_local.pop_back(); }, Result::InvalidData, "disagree on the joint count");
    expectInvalid([](Asset& a) { a.skeleton.rotation_range.pop_back(); }, Result::InvalidData, "disagree on the joint count");
    expectInvalid([](Asset& a) { a.skeleton.parents[1] = 2; }, Result::InvalidData, "joint 1 ('bone_1') has parent 2");
    expectInvalid([](Asset& a) { a.skeleton.parents[2] = 2; }, Result::InvalidData, "has parent 2");
    expectInvalid([](Asset& a) { a.skeleton.parents[1] = -7; }, Result::InvalidData, "has parent -7");
    expectInvalid([](Asset& a) { a.skeleton.bind_local[1].rotation.x = kNaN; }, Result::InvalidData,
                  "joint 1 ('bone_1') has a non-finite bind transform");
    expectInvalid([](Asset& a) { a.skeleton.inverse_bind[2][3][1] = kNaN; }, Result::InvalidData,
                  "non-finite bind transform");
    expectInvalid([](Asset& a) { a.skeleton.rotation_range[0].y = 0.0f; }, Result::InvalidData,
                  "rotation range that is not positive");
    expectInvalid([](Asset& a) { a.skeleton.rotation_range[0].z = kNaN; }, Result::InvalidData,
                  "rotation range that is not positive");
}

TEST_CASE("validateAsset: more than 65535 joints is unsupported", "[core][validate]") {
    Asset a;
    for (uint32_t j = 0; j < 65536; ++j) a.skeleton.addJoint("j", kNoParent, Transform{}, Mat4(1.0f));
    test::CapturedLog log;
    CHECK(validateAsset(a, "ctx", log.logger()) == Result::Unsupported);
    CHECK(log.contains("65536 joints (at most 65535)"));
    a.skeleton.parents.pop_back();
    a.skeleton.names.pop_back();
    a.skeleton.bind_local.pop_back();
    a.skeleton.inverse_bind.pop_back();
    a.skeleton.rotation_range.pop_back();
    CHECK(validateAsset(a, "ctx", log.logger()) == Result::Ok);
}

TEST_CASE("validateAsset: mesh invariants", "[core][validate]") {
    expectInvalid([](Asset& a) { a.mesh.normals.pop_back(); }, Result::InvalidData, "disagree on the vertex count");
    expectInvalid([](Asset& a) { a.mesh.uv0.push_back(Vec2(0)); }, Result::InvalidData, "disagree on the vertex count");
    expectInvalid([](Asset& a) { a.mesh.weights.pop_back(); }, Result::InvalidData, "disagree on the vertex count");
    expectInvalid([](Asset& a) { a.mesh.joints.resize(a.mesh.joints.size() + 1); }, Result::InvalidData,
                  "disagree on the vertex count");
    expectInvalid([](Asset& a) { a.mesh.indices.pop_back(); }, Result::InvalidData, "is not a multiple of 3");
    expectInvalid([](Asset& a) { a.mesh.indices[4] = a.mesh.vertexCount(); }, Result::InvalidData,
                  "index 4 is");
    expectInvalid([](Asset& a) { a.mesh.indices[4] = a.mesh.vertexCount(); }, Result::InvalidData,
                  "at or past the vertex count");
    expectInvalid([](Asset& a) { a.mesh.positions[7].y = kNaN; }, Result::InvalidData,
                  "vertex 7 has a non-finite position");
    expectInvalid([](Asset& a) { a.mesh.normals[7].z = std::numeric_limits<float>::infinity(); }, Result::InvalidData,
                  "vertex 7 has a non-finite normal");
    expectInvalid([](Asset& a) { a.mesh.uv0[7].x = kNaN; }, Result::InvalidData,
                  "vertex 7 has a non-finite texture coordinate");
    expectInvalid([](Asset& a) { a.mesh.weights[7 * kMaxInfluences] = -1.0f; }, Result::InvalidData,
                  "vertex 7 has a negative or non-finite weight");
    expectInvalid([](Asset& a) { a.mesh.weights[7 * kMaxInfluences + 1] = kNaN; }, Result::InvalidData,
                  "vertex 7 has a negative or non-finite weight");
    expectInvalid([](Asset& a) { a.mesh.joints[7 * kMaxInfluences + 6] = 3; }, Result::InvalidData,
                  "vertex 7 uses joint 3 but there are 3 joints");
    expectInvalid([](Asset& a) { a.mesh.weights[7 * kMaxInfluences] *= 0.5f; }, Result::InvalidData,
                  "vertex 7 weights sum to");
    // Skinning stops at the first zero slot, so influences must be sorted, largest first.
    expectInvalid(
        [](Asset& a) {
            std::swap(a.mesh.weights[0], a.mesh.weights[2]);
            std::swap(a.mesh.joints[0], a.mesh.joints[2]);
        },
        Result::InvalidData, "vertex 0 has influences that are not sorted");
    expectInvalid([](Asset& a) { a.mesh.materials[0].triangle_count -= 1; }, Result::InvalidData,
                  "material ranges do not cover every triangle");
    expectInvalid(
        [](Asset& a) {
            MaterialRange second = a.mesh.materials[0];
            a.mesh.materials.push_back(second);
        },
        Result::InvalidData, "material ranges do not tile the triangle list");
    expectInvalid([](Asset& a) { a.mesh.materials[0].first_triangle = 1; }, Result::InvalidData,
                  "material ranges do not tile the triangle list");
}

TEST_CASE("validateAsset: clip invariants", "[core][validate]") {
    expectInvalid(
        [](Asset& a) {
            a.clips[0].key_count = 0;
            a.clips[0].keys.clear();
        },
        Result::InvalidData, "clip 'bend' has no keys");
    expectInvalid([](Asset& a) { a.clips[0].sample_rate = 0.0f; }, Result::InvalidData,
                  "clip 'bend' has an invalid rate, duration or start");
    expectInvalid([](Asset& a) { a.clips[0].sample_rate = kNaN; }, Result::InvalidData, "invalid rate");
    expectInvalid([](Asset& a) { a.clips[0].duration = -1.0f; }, Result::InvalidData, "invalid rate");
    expectInvalid([](Asset& a) { a.clips[0].first_key_time = -0.5f; }, Result::InvalidData, "invalid rate");
    expectInvalid([](Asset& a) { a.clips[0].keys.pop_back(); }, Result::InvalidData, "holds 11 keys, expected 4 x 3");
    expectInvalid([](Asset& a) { a.clips[0].duration *= 0.5f; }, Result::InvalidData, "has keys past its duration");
    expectInvalid([](Asset& a) { a.clips[0].keys[7].translation.x = kNaN; }, Result::InvalidData,
                  "clip 'bend' key 2 of joint 1 is not finite");
    expectInvalid([](Asset& a) { a.clips[0].keys[5].scale.y = std::numeric_limits<float>::infinity(); },
                  Result::InvalidData, "key 1 of joint 2 is not finite");
}
