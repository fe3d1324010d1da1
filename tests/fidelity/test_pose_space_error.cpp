#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <string>

#include "mlod/fidelity/joint_name_map.hpp"
#include "mlod/fidelity/pose_space_error.hpp"
#include "mlod/io/import.hpp"
#include "support/generated_rigs.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

PoseSpaceOptions fastOptions() {
    PoseSpaceOptions o;
    o.max_frames = 8;
    o.sampling.samples = 1024;
    return o;
}

PoseSpaceError measure(const Character& original, const Character& candidate, const Clip* clip,
                       const PoseSpaceOptions& o = fastOptions()) {
    test::CapturedLog log;
    PoseSpaceError e;
    const Result r = poseSpaceError(original, candidate, clip, o, log.logger(), e);
    INFO(log.joined());
    REQUIRE(r == Result::Ok);
    return e;
}

// The mesh pushed `distance` along each vertex normal (in the bind shape).
SkinnedMesh inflated(const SkinnedMesh& mesh, float distance) {
    SkinnedMesh m = mesh;
    for (uint32_t v = 0; v < m.vertexCount(); ++v) m.positions[v] += m.normals[v] * distance;
    return m;
}

Character characterOf(const Asset& a) {
    Character c;
    c.skeleton = &a.skeleton;
    c.mesh = &a.mesh;
    return c;
}

bool sameBits(double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; }

}  // namespace

TEST_CASE("sampled frames are evenly spaced keys that keep both ends", "[fidelity]") {
    CHECK(sampledFrameCount(0, 24) == 1);
    CHECK(sampledFrameCount(10, 24) == 10);
    CHECK(sampledFrameCount(48, 24) == 24);
    CHECK(sampledFrameCount(48, 0) == 48);
    CHECK(sampledKey(0, 24, 48) == 0);
    CHECK(sampledKey(23, 24, 48) == 47);
    for (uint32_t i = 1; i < 24; ++i) CHECK(sampledKey(i, 24, 48) > sampledKey(i - 1, 24, 48));
    for (uint32_t i = 0; i < 10; ++i) CHECK(sampledKey(i, 10, 10) == i);
}

TEST_CASE("a character against itself over its clip has zero pose-space error", "[fidelity]") {
    Asset tube;
    test::makeTube(tube, 4, 2000, 30);
    const PoseSpaceError e = measure(characterOf(tube), characterOf(tube), &tube.clips[0]);
    CHECK(e.frames == 8);
    CHECK(e.original_triangles == tube.mesh.triangleCount());
    CHECK(e.candidate_triangles == tube.mesh.triangleCount());
    CHECK(e.diag > 4.0);  // the tube is 4 units long
    CHECK(e.rest_diag == Approx(e.diag));  // identity inverse binds: rest shape = bind shape
    CHECK(e.rms_rel < 1e-6);
    CHECK(e.max_rel < 1e-6);
}

TEST_CASE("a perturbed candidate's error is positive and grows with the perturbation", "[fidelity]") {
    Asset tube;
    test::makeTube(tube, 3, 1500, 20);
    double previous_rms = 0.0, previous_max = 0.0;
    for (float delta : {0.001f, 0.004f, 0.016f}) {
        const SkinnedMesh moved = inflated(tube.mesh, delta);
        Character candidate = characterOf(tube);
        candidate.mesh = &moved;
        const PoseSpaceError e = measure(characterOf(tube), candidate, &tube.clips[0]);
        CHECK(e.rms > previous_rms);
        CHECK(e.max > previous_max);
        // A uniform push along the normals is about delta away almost everywhere (skinning bends it a little).
        CHECK(e.rms == Approx(delta).epsilon(0.25));
        CHECK(e.max <= 2.0 * delta);
        CHECK(e.rms_rel == Approx(e.rms / e.diag));
        previous_rms = e.rms;
        previous_max = e.max;
    }
}

TEST_CASE("the pose-space error is deterministic and symmetric in its two characters", "[fidelity]") {
    Asset tube;
    test::makeTube(tube, 3, 1000, 20);
    const SkinnedMesh moved = inflated(tube.mesh, 0.01f);
    Character candidate = characterOf(tube);
    candidate.mesh = &moved;
    const PoseSpaceError ab = measure(characterOf(tube), candidate, &tube.clips[0]);
    const PoseSpaceError ab2 = measure(characterOf(tube), candidate, &tube.clips[0]);
    const PoseSpaceError ba = measure(candidate, characterOf(tube), &tube.clips[0]);
    CHECK(sameBits(ab.rms, ab2.rms));
    CHECK(sameBits(ab.max, ab2.max));
    CHECK(sameBits(ab.rms, ba.rms));
    CHECK(sameBits(ab.max, ba.max));
}

TEST_CASE("the error measures the pose, not just the bind shape", "[fidelity]") {
    // A candidate bound rigidly to the root matches at bind but not once the tube bends.
    Asset tube;
    test::makeTube(tube, 3, 1000, 20);
    SkinnedMesh rigid = tube.mesh;
    std::fill(rigid.joints.begin(), rigid.joints.end(), uint16_t(0));
    std::fill(rigid.weights.begin(), rigid.weights.end(), 0.0f);
    for (uint32_t v = 0; v < rigid.vertexCount(); ++v) rigid.weights[v * kMaxInfluences] = 1.0f;
    Character candidate = characterOf(tube);
    candidate.mesh = &rigid;
    const PoseSpaceError at_bind = measure(characterOf(tube), candidate, nullptr);
    CHECK(at_bind.frames == 1);
    CHECK(at_bind.max_rel < 1e-6);
    const PoseSpaceError posed = measure(characterOf(tube), candidate, &tube.clips[0]);
    CHECK(posed.max_rel > 0.05);
    CHECK(posed.worst_frame_time > 0.0f);
}

TEST_CASE("a candidate on a reordered, renamed skeleton is posed through the joint name map", "[fidelity]") {
    Asset biped;
    test::makeBiped(biped);
    const Skeleton& s = biped.skeleton;
    const uint32_t n = s.jointCount();
    // Breadth-first order: still parents first, but a different joint order.
    std::vector<uint32_t> depth(n, 0), order(n);
    for (uint32_t j = 0; j < n; ++j) depth[j] = s.parents[j] == kNoParent ? 0 : depth[s.parents[j]] + 1;
    for (uint32_t j = 0; j < n; ++j) order[j] = j;
    std::stable_sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) { return depth[x] < depth[y]; });
    std::vector<uint32_t> new_index(n);
    for (uint32_t i = 0; i < n; ++i) new_index[order[i]] = i;
    REQUIRE(order != [&] { std::vector<uint32_t> id(n); for (uint32_t j = 0; j < n; ++j) id[j] = j; return id; }());

    Skeleton reordered;
    for (uint32_t i = 0; i < n; ++i) {
        const uint32_t j = order[i];
        // "head" stays still relative to "neck" in the clip, so a missing head follows the neck exactly.
        const std::string name = s.names[j] == "head" ? "renamed_head" : std::string(s.names[j]);
        reordered.addJoint(name.c_str(), s.parents[j] == kNoParent ? kNoParent : int32_t(new_index[s.parents[j]]),
                           s.bind_local[j], s.inverse_bind[j]);
    }
    SkinnedMesh mesh = biped.mesh;
    for (size_t k = 0; k < mesh.joints.size(); ++k) mesh.joints[k] = uint16_t(new_index[mesh.joints[k]]);

    test::CapturedLog log;
    JointNameMap map;
    REQUIRE(mapJointsByName(s, reordered, log.logger(), map) == Result::Ok);
    CHECK(map.matched_by_name == n - 1);
    CHECK(map.matched_to_ancestor == 1);
    Character candidate;
    candidate.mesh = &mesh;
    candidate.palette = paletteFromJointNameMap(map);
    const PoseSpaceError e = measure(characterOf(biped), candidate, &biped.clips[0]);
    CHECK(e.frames == 8);
    CHECK(e.max_rel < 1e-5);

    // Without the map the candidate cannot be posed by the original's clip on its own terms.
    Character unmapped;
    unmapped.mesh = &mesh;
    Skeleton tiny;
    tiny.addJoint("root", kNoParent, Transform{}, Mat4(1.0f));
    unmapped.skeleton = &tiny;
    test::CapturedLog log2;
    PoseSpaceError ignored;
    CHECK(poseSpaceError(characterOf(biped), unmapped, &biped.clips[0], fastOptions(), log2.logger(), ignored) ==
          Result::InvalidArgument);
    CHECK(log2.contains("candidate"));
}

TEST_CASE("a candidate joint with no namesake and no matched ancestor is refused", "[fidelity]") {
    Asset tube;
    test::makeTube(tube, 2, 200, 4);
    Skeleton other;
    other.addJoint("stranger", kNoParent, Transform{}, Mat4(1.0f));
    test::CapturedLog log;
    JointNameMap map;
    CHECK(mapJointsByName(tube.skeleton, other, log.logger(), map) == Result::NotFound);
    CHECK(log.contains("'stranger'"));
}

TEST_CASE("joints whose names do not identify them are matched by skin joint order over the same hierarchy",
          "[fidelity]") {
    // A glTF file with unnamed joints: the importer labels them by node index ("node1",
    // "node2"); another tool's copy renumbers the nodes, so its labels name other joints
    // ("node2" is its first joint, the original's second). By label, both of the copy's joints
    // would follow the original's second joint (SimpleSkin against gltfpack's output).
    const Transform up{Vec3(0, 1, 0), Quat(1, 0, 0, 0), Vec3(1)};
    Skeleton original, copy;
    original.addJoint("node1", kNoParent, up, Mat4(1.0f));
    original.addJoint("node2", 0, up, Mat4(1.0f));
    copy.addJoint("node2", kNoParent, up, Mat4(1.0f));
    copy.addJoint("node3", 0, up, Mat4(1.0f));
    const uint8_t unnamed[2] = {0, 0}, named[2] = {1, 1};
    test::CapturedLog log;
    JointNameMap map;
    REQUIRE(mapJoints(original, unnamed, copy, unnamed, log.logger(), map) == Result::Ok);
    CHECK(map.matched_by_order == 2);
    CHECK(map.matched_by_name == 0);
    CHECK(map.original_joint[0] == 0);
    CHECK(map.original_joint[1] == 1);
    // One side unnamed is enough; taken as the file's names, the labels mismatch the joints.
    REQUIRE(mapJoints(original, named, copy, unnamed, log.logger(), map) == Result::Ok);
    CHECK(map.original_joint[0] == 0);
    REQUIRE(mapJointsByName(original, copy, log.logger(), map) == Result::Ok);
    CHECK(map.matched_by_order == 0);
    CHECK(map.original_joint[0] == 1);  // what the labels alone give: the wrong joint
    CHECK(map.original_joint[1] == 1);

    // Duplicated names identify nothing either.
    Skeleton twins, twins_copy;
    twins.addJoint("bone", kNoParent, up, Mat4(1.0f));
    twins.addJoint("bone", 0, up, Mat4(1.0f));
    twins_copy.addJoint("bone", kNoParent, up, Mat4(1.0f));
    twins_copy.addJoint("bone", 0, up, Mat4(1.0f));
    REQUIRE(mapJointsByName(twins, twins_copy, log.logger(), map) == Result::Ok);
    CHECK(map.matched_by_order == 2);
    CHECK(map.original_joint[1] == 1);

    // A different hierarchy cannot be matched by order: unidentified joints follow a matched
    // ancestor, and a root with none is refused with the reason.
    Skeleton flat;
    flat.addJoint("node2", kNoParent, up, Mat4(1.0f));
    flat.addJoint("node3", kNoParent, up, Mat4(1.0f));
    test::CapturedLog refused;
    CHECK(mapJoints(original, unnamed, flat, unnamed, refused.logger(), map) == Result::NotFound);
    CHECK(refused.contains("its name is not its own"));
}

TEST_CASE("the glTF importer records which joints the file names", "[fidelity]") {
    test::CapturedLog log;
    Asset simple, cesium;
    REQUIRE(loadAsset(test::assetPath("simple-skin/SimpleSkin.gltf").c_str(), ImportOptions{}, log.logger(), simple) ==
            Result::Ok);
    REQUIRE(simple.source_joint_named.size() == 2);
    CHECK(simple.source_joint_named[0] == 0);  // SimpleSkin's joints are unnamed nodes
    CHECK(simple.source_joint_named[1] == 0);
    REQUIRE(loadAsset(test::assetPath("cesium-man/CesiumMan.glb").c_str(), ImportOptions{}, log.logger(), cesium) ==
            Result::Ok);
    REQUIRE(cesium.source_joint_named.size() == cesium.skeleton.jointCount());
    CHECK(std::all_of(cesium.source_joint_named.begin(), cesium.source_joint_named.end(), [](uint8_t f) { return f == 1; }));
}

TEST_CASE("bad characters are refused with a message naming them", "[fidelity]") {
    Asset tube;
    test::makeTube(tube, 2, 200, 4);
    const Clip* clip = &tube.clips[0];
    PoseSpaceError e;
    {
        test::CapturedLog log;
        CHECK(poseSpaceError(Character{}, characterOf(tube), clip, fastOptions(), log.logger(), e) ==
              Result::InvalidArgument);
        CHECK(log.contains("original"));
    }
    {
        SkinnedMesh bad = tube.mesh;
        bad.indices.push_back(0);  // not a triangle list any more
        Character c = characterOf(tube);
        c.mesh = &bad;
        test::CapturedLog log;
        CHECK(poseSpaceError(characterOf(tube), c, clip, fastOptions(), log.logger(), e) == Result::InvalidArgument);
        CHECK(log.contains("candidate"));
    }
    {
        SkinnedMesh bad = tube.mesh;
        bad.joints[0] = 7;  // the tube has 2 joints
        Character c = characterOf(tube);
        c.mesh = &bad;
        test::CapturedLog log;
        CHECK(poseSpaceError(characterOf(tube), c, clip, fastOptions(), log.logger(), e) == Result::InvalidArgument);
        CHECK(log.contains("uses joint 7"));
    }
    {
        Clip short_clip = *clip;
        short_clip.keys.pop_back();
        test::CapturedLog log;
        CHECK(poseSpaceError(characterOf(tube), characterOf(tube), &short_clip, fastOptions(), log.logger(), e) ==
              Result::InvalidArgument);
        CHECK(log.contains("keys"));
    }
    {
        Clip nan_clip = *clip;
        nan_clip.keys[1].translation.x = NAN;
        test::CapturedLog log;
        CHECK(poseSpaceError(characterOf(tube), characterOf(tube), &nan_clip, fastOptions(), log.logger(), e) ==
              Result::InvalidArgument);
        CHECK(log.contains("non-finite"));
    }
}

TEST_CASE("CesiumMan against itself over its walk is zero, and a pushed copy is not", "[fidelity]") {
    Asset asset;
    test::CapturedLog log;
    const Result r = loadAsset(test::assetPath("cesium-man/CesiumMan.glb").c_str(), ImportOptions{}, log.logger(), asset);
    INFO(log.joined());
    REQUIRE(r == Result::Ok);
    REQUIRE(!asset.clips.empty());
    PoseSpaceOptions o = fastOptions();
    o.max_frames = 24;
    const PoseSpaceError self = measure(characterOf(asset), characterOf(asset), &asset.clips[0], o);
    CHECK(self.frames == std::min<uint32_t>(24, asset.clips[0].key_count));
    CHECK(self.original_triangles == 4672);
    CHECK(self.rms_rel < 1e-6);
    CHECK(self.max_rel < 1e-6);
    if (!asset.mesh.hasNormals()) return;
    double previous = 0.0;
    for (float fraction : {0.0005f, 0.002f}) {
        const SkinnedMesh moved = inflated(asset.mesh, fraction * static_cast<float>(self.diag));
        Character candidate = characterOf(asset);
        candidate.mesh = &moved;
        const PoseSpaceError e = measure(characterOf(asset), candidate, &asset.clips[0], o);
        CHECK(e.rms_rel > previous);
        CHECK(e.rms_rel < 4 * fraction);
        previous = e.rms_rel;
    }
}

TEST_CASE("inverse binds that scale the bind shape show in rest_diag, not in diag", "[fidelity]") {
    Asset tube;
    test::makeTube(tube, 2, 400, 4);
    const PoseSpaceError plain = measure(characterOf(tube), characterOf(tube), &tube.clips[0]);
    // Store the bind shape at half size and let the inverse binds scale it back: the skinned result is unchanged.
    for (Vec3& p : tube.mesh.positions) p *= 0.5f;
    for (Mat4& m : tube.skeleton.inverse_bind) m = m * glm::mat4(glm::mat3(2.0f));
    const PoseSpaceError scaled = measure(characterOf(tube), characterOf(tube), &tube.clips[0]);
    CHECK(scaled.diag == Approx(plain.diag * 0.5));
    CHECK(scaled.rest_diag == Approx(plain.rest_diag));
}
