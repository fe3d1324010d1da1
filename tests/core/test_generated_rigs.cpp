// The generated characters every layer's tests rely on: valid, the advertised structure,
// exact inverse binds and a clip that moves the joints it says it moves.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "mlod/core/pose.hpp"
#include "support/generated_rigs.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

int32_t findJoint(const Skeleton& s, const std::string& name) {
    for (uint32_t j = 0; j < s.jointCount(); ++j)
        if (name == s.names[j].c_str()) return static_cast<int32_t>(j);
    return -1;
}

uint32_t neighbourCount(const Skeleton& s, int32_t joint) {
    uint32_t n = s.parents[joint] == kNoParent ? 0 : 1;
    for (uint32_t j = 0; j < s.jointCount(); ++j) n += s.parents[j] == joint;
    return n;
}

uint32_t childCount(const Skeleton& s, int32_t joint) {
    uint32_t n = 0;
    for (uint32_t j = 0; j < s.jointCount(); ++j) n += s.parents[j] == joint;
    return n;
}

float maxBindSkinningError(const Asset& a) {
    const uint32_t n = a.skeleton.jointCount();
    std::vector<Mat4> model(n), palette(n);
    localToModel(a.skeleton, a.skeleton.bind_local.data(), model.data());
    skinningPalette(a.skeleton, model.data(), palette.data());
    std::vector<Vec3> positions(a.mesh.vertexCount()), normals(a.mesh.vertexCount());
    skinMesh(a.mesh, palette.data(), positions.data(), normals.data());
    float worst = 0.0f;
    for (uint32_t v = 0; v < a.mesh.vertexCount(); ++v) {
        worst = std::max(worst, glm::length(positions[v] - a.mesh.positions[v]));
        worst = std::max(worst, glm::length(normals[v] - a.mesh.normals[v]));
    }
    return worst;
}

void checkWeights(const SkinnedMesh& m, uint32_t joint_count) {
    uint32_t bad = 0;
    for (uint32_t v = 0; v < m.vertexCount(); ++v) {
        float sum = 0.0f;
        uint32_t used = 0;
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            const float w = m.weights[static_cast<size_t>(v) * kMaxInfluences + s];
            sum += w;
            used += w > 0.0f;
            if (s > 0 && w > m.weights[static_cast<size_t>(v) * kMaxInfluences + s - 1]) ++bad;  // sorted
            if (m.joints[static_cast<size_t>(v) * kMaxInfluences + s] >= joint_count) ++bad;
        }
        if (std::fabs(sum - 1.0f) > 1e-6f || used == 0 || used > 4) ++bad;
    }
    CHECK(bad == 0);
    CHECK(m.max_influences >= 1);
    CHECK(m.max_influences <= 4);
}

bool sameTransform(const Transform& a, const Transform& b) {
    return a.translation == b.translation && a.rotation == b.rotation && a.scale == b.scale;
}

// Largest angle (radians) between a joint's keys and its bind rotation over the clip, plus translation change.
float largestChange(const Asset& a, uint32_t joint) {
    const Clip& c = a.clips[0];
    const uint32_t n = a.skeleton.jointCount();
    float worst = 0.0f;
    for (uint32_t k = 0; k < c.key_count; ++k) {
        const Transform& key = c.key(k, joint, n);
        const Transform& bind = a.skeleton.bind_local[joint];
        const float d = std::min(1.0f, std::fabs(glm::dot(key.rotation, bind.rotation)));
        worst = std::max(worst, 2.0f * std::acos(d) + glm::length(key.translation - bind.translation));
    }
    return worst;
}

}  // namespace

TEST_CASE("makeBiped builds a valid humanoid with the documented joints", "[core][generated]") {
    Asset a;
    test::makeBiped(a);
    test::CapturedLog log;
    REQUIRE(validateAsset(a, "biped", log.logger()) == Result::Ok);

    const Skeleton& s = a.skeleton;
    CHECK(s.jointCount() == 7 + 2 * (4 + 15 + 4));
    CHECK(s.names[0] == "hips");
    CHECK(s.parents[0] == kNoParent);
    for (uint32_t j = 1; j < s.jointCount(); ++j) CHECK(s.parents[j] != kNoParent);  // one root

    std::vector<std::string> expected = {"hips", "spine_01", "spine_02", "spine_03", "chest", "neck", "head"};
    for (const char* side : {"_l", "_r"}) {
        for (const char* n : {"shoulder", "upper_arm", "forearm", "hand", "thigh", "shin", "foot", "toe"})
            expected.push_back(std::string(n) + side);
        for (const char* f : {"thumb", "index", "middle", "ring", "pinky"})
            for (const char* k : {"_01", "_02", "_03"}) expected.push_back(std::string(f) + k + side);
    }
    for (const std::string& name : expected) {
        INFO(name);
        CHECK(findJoint(s, name) >= 0);
    }
    CHECK(expected.size() == s.jointCount());

    CHECK(neighbourCount(s, findJoint(s, "chest")) == 4);
    CHECK(neighbourCount(s, findJoint(s, "hand_l")) == 6);
    CHECK(neighbourCount(s, findJoint(s, "hand_r")) == 6);
    for (const char* leaf : {"head", "toe_l", "toe_r", "thumb_03_l", "pinky_03_r", "index_03_l"}) {
        INFO(leaf);
        CHECK(childCount(s, findJoint(s, leaf)) == 0);
    }
    CHECK(s.parents[findJoint(s, "index_03_l")] == findJoint(s, "index_02_l"));
    CHECK(s.parents[findJoint(s, "index_01_l")] == findJoint(s, "hand_l"));

    // About 1.8 m tall, feet near the ground, arms out sideways (T-pose).
    std::vector<Mat4> model(s.jointCount());
    bindModelMatrices(s, model.data());
    float top = -1e9f, bottom = 1e9f;
    for (const Vec3& p : a.mesh.positions) {
        top = std::max(top, p.y);
        bottom = std::min(bottom, p.y);
    }
    CHECK(top - bottom == Approx(1.8f).margin(0.1f));
    const Vec3 hand_l(model[findJoint(s, "hand_l")][3]), hand_r(model[findJoint(s, "hand_r")][3]);
    CHECK(hand_l.x > 0.6f);
    CHECK(hand_r.x < -0.6f);
    CHECK(hand_l.y == Approx(Vec3(model[findJoint(s, "chest")][3]).y).margin(0.1f));
}

TEST_CASE("makeBiped mesh: bind-pose skinning reproduces it, weights sum to 1", "[core][generated]") {
    for (uint32_t segments : {3u, 8u, 12u}) {
        Asset a;
        test::BipedOptions options;
        options.segments_per_bone = segments;
        options.rings_per_bone = 5;
        test::makeBiped(a, options);
        INFO("segments " << segments);
        test::CapturedLog log;
        REQUIRE(validateAsset(a, "biped", log.logger()) == Result::Ok);
        REQUIRE(a.hasMesh());
        CHECK(a.mesh.hasNormals());
        CHECK(a.mesh.hasUv0());
        // Each tube: 2 * segments * rings triangles; one per joint-to-child plus one past each leaf.
        const uint32_t tubes = (a.skeleton.jointCount() - 1) + 2 * (5 + 1) + 1;
        CHECK(a.mesh.triangleCount() == tubes * 2 * segments * 5);
        checkWeights(a.mesh, a.skeleton.jointCount());
        CHECK(maxBindSkinningError(a) < 1e-5f);
        // Every joint drives some vertex.
        std::vector<int> used(a.skeleton.jointCount(), 0);
        for (size_t i = 0; i < a.mesh.weights.size(); ++i)
            if (a.mesh.weights[i] > 0.0f) used[a.mesh.joints[i]] = 1;
        for (uint32_t j = 0; j < a.skeleton.jointCount(); ++j) {
            INFO(a.skeleton.names[j]);
            CHECK(used[j] == 1);
        }
    }
}

TEST_CASE("makeBiped clip 'wave': still joints are still, waving ones move", "[core][generated]") {
    Asset a;
    test::BipedOptions options;
    options.clip_keys = 45;
    options.clip_rate = 24.0f;
    test::makeBiped(a, options);
    REQUIRE(a.clips.size() == 1);
    const Clip& c = a.clips[0];
    CHECK(c.name == "wave");
    CHECK(c.key_count == 45);
    CHECK(c.sample_rate == 24.0f);
    CHECK(c.duration == Approx(44.0f / 24.0f));
    CHECK(c.keys.size() == 45u * a.skeleton.jointCount());
    const Skeleton& s = a.skeleton;
    for (const char* still : {"head", "neck", "chest", "shoulder_l", "hand_r", "foot_l", "toe_r"}) {
        INFO(still);
        const int32_t j = findJoint(s, still);
        for (uint32_t k = 0; k < c.key_count; ++k) CHECK(sameTransform(c.key(k, j, s.jointCount()), s.bind_local[j]));
    }
    for (const char* moving : {"hips", "spine_01", "spine_03", "upper_arm_l", "upper_arm_r", "forearm_l", "index_02_l",
                               "thumb_01_r", "thigh_l", "shin_r"}) {
        INFO(moving);
        CHECK(largestChange(a, findJoint(s, moving)) > 0.02f);  // the hips bob 3 cm, the rest turn more
    }
    // Swings come back: the last key matches the first.
    for (uint32_t j = 0; j < s.jointCount(); ++j) {
        const Transform& first = c.key(0, j, s.jointCount());
        const Transform& last = c.key(c.key_count - 1, j, s.jointCount());
        CHECK(std::fabs(glm::dot(first.rotation, last.rotation)) == Approx(1.0f).margin(1e-5));
        CHECK(glm::length(first.translation - last.translation) < 1e-5f);
    }
}

TEST_CASE("makeBiped is deterministic", "[core][generated]") {
    Asset a, b;
    test::makeBiped(a);
    test::makeBiped(b);
    REQUIRE(a.mesh.vertexCount() == b.mesh.vertexCount());
    CHECK(a.mesh.positions == b.mesh.positions);
    CHECK(a.mesh.weights == b.mesh.weights);
    CHECK(a.mesh.indices == b.mesh.indices);
    // Rebuilding into a used asset replaces it.
    test::makeTube(b, 3, 500);
    test::makeBiped(b);
    CHECK(a.mesh.positions == b.mesh.positions);
    CHECK(a.skeleton.jointCount() == b.skeleton.jointCount());
    CHECK(b.clips.size() == 1);
}

TEST_CASE("makeTube hits the triangle target and bends about Z", "[core][generated]") {
    struct Case { uint32_t joints, triangles; };
    for (const Case& tc : {Case{2, 500}, Case{4, 5000}, Case{16, 100000}, Case{1, 300}, Case{9, 777}}) {
        INFO("joints " << tc.joints << " triangles " << tc.triangles);
        Asset a;
        test::makeTube(a, tc.joints, tc.triangles, 20);
        test::CapturedLog log;
        REQUIRE(validateAsset(a, "tube", log.logger()) == Result::Ok);
        CHECK(a.skeleton.jointCount() == tc.joints);
        CHECK(a.skeleton.names[0] == "bone_0");
        CHECK(std::string(a.skeleton.names[tc.joints - 1].c_str()) == "bone_" + std::to_string(tc.joints - 1));
        for (uint32_t j = 0; j < tc.joints; ++j) CHECK(a.skeleton.parents[j] == static_cast<int32_t>(j) - 1);
        const double error = std::fabs(static_cast<double>(a.mesh.triangleCount()) - tc.triangles) / tc.triangles;
        CHECK(error <= 0.02);
        checkWeights(a.mesh, tc.joints);
        CHECK(maxBindSkinningError(a) < 1e-4f);
        CHECK(a.mesh.max_influences == (tc.joints > 1 ? 2u : 1u));
        float top = 0.0f, radius = 0.0f;
        for (const Vec3& p : a.mesh.positions) {
            top = std::max(top, p.y);
            radius = std::max(radius, std::sqrt(p.x * p.x + p.z * p.z));
        }
        CHECK(top >= static_cast<float>(tc.joints));
        CHECK(radius == Approx(0.1f).margin(1e-5));

        const Clip& c = a.clips[0];
        CHECK(c.name == "bend");
        CHECK(c.key_count == 20);
        for (uint32_t j = 0; j < tc.joints; ++j) {
            const Transform& mid = c.key(10, j, tc.joints);
            const Vec3 axis = glm::axis(mid.rotation);
            CHECK(glm::angle(mid.rotation) > 0.01f);
            CHECK(std::fabs(axis.z) == Approx(1.0f).margin(1e-4));
            CHECK(glm::angle(c.key(0, j, tc.joints).rotation) < 1e-5f);
            CHECK(std::fabs(glm::dot(c.key(19, j, tc.joints).rotation, Quat(1, 0, 0, 0))) == Approx(1.0f).margin(1e-6));
        }
    }
}

TEST_CASE("makeTube at a bent pose moves the tip sideways", "[core][generated]") {
    Asset a;
    test::makeTube(a, 4, 2000, 21);
    const uint32_t n = a.skeleton.jointCount();
    std::vector<Transform> locals(n);
    sampleClip(a.clips[0], n, a.clips[0].keyTime(10), false, locals.data());
    std::vector<Mat4> model(n), palette(n);
    localToModel(a.skeleton, locals.data(), model.data());
    skinningPalette(a.skeleton, model.data(), palette.data());
    std::vector<Vec3> out(a.mesh.vertexCount());
    skinMesh(a.mesh, palette.data(), out.data(), nullptr);
    float max_offset = 0.0f;
    for (const Vec3& p : out) max_offset = std::max(max_offset, std::fabs(p.x));
    CHECK(max_offset > 0.5f);  // a bend about Z pushes the tube off the Y axis
    for (const Vec3& p : out) CHECK(std::fabs(p.z) <= 0.1f + 1e-4f);  // and never out of its plane
}
