// A hand-built glTF exercising what the bundled assets do not: folded non-joint
// ancestors, strips and fans, normalized integers, JOINTS_1/WEIGHTS_1, two skins with
// different inverse binds, rigid attachments, STEP and CUBICSPLINE sampling and resampling;
// and a KHR_mesh_quantization document.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <catch2/catch.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "mlod/core/pose.hpp"
#include "mlod/io/import.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

std::string base64(const std::string& in) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        const uint32_t v = uint32_t(uint8_t(in[i])) << 16 | uint32_t(uint8_t(in[i + 1])) << 8 | uint8_t(in[i + 2]);
        out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
    }
    if (i + 1 == in.size()) {
        const uint32_t v = uint32_t(uint8_t(in[i])) << 16;
        out += {k[v >> 18], k[(v >> 12) & 63], '=', '='};
    } else if (i + 2 == in.size()) {
        const uint32_t v = uint32_t(uint8_t(in[i])) << 16 | uint32_t(uint8_t(in[i + 1])) << 8;
        out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
    }
    return out;
}

// One buffer; each accessor gets its own 4-byte aligned buffer view.
struct Builder {
    std::string bin, views, accessors;
    int count = 0;

    template <class T>
    int add(const std::vector<T>& data, int component_type, const char* type, size_t elements, bool normalized = false) {
        while (bin.size() % 4) bin.push_back('\0');
        const size_t offset = bin.size();
        bin.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(T));
        char v[128], a[256];
        std::snprintf(v, sizeof v, "%s{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu}", count ? "," : "", offset,
                      data.size() * sizeof(T));
        std::snprintf(a, sizeof a, "%s{\"bufferView\":%d,\"componentType\":%d,\"type\":\"%s\",\"count\":%zu%s}",
                      count ? "," : "", count, component_type, type, elements, normalized ? ",\"normalized\":true" : "");
        views += v;
        accessors += a;
        return count++;
    }
    int floats(const std::vector<float>& d, const char* type, size_t n) { return add(d, 5126, type, n); }
    int mat4s(const std::vector<Mat4>& m) {
        std::vector<float> f;
        for (const Mat4& x : m)
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) f.push_back(x[c][r]);
        return floats(f, "MAT4", m.size());
    }
    std::string json(const std::string& body) const {
        return "{\"asset\":{\"version\":\"2.0\"}," + body + ",\"bufferViews\":[" + views + "],\"accessors\":[" +
               accessors + "],\"buffers\":[{\"byteLength\":" + std::to_string(bin.size()) +
               ",\"uri\":\"data:application/octet-stream;base64," + base64(bin) + "\"}]}";
    }
};

const Mat4 kArmature = glm::scale(glm::translate(Mat4(1.0f), Vec3(1, 0, 0)), Vec3(2.0f));
const Mat4 kHipWorld = kArmature * glm::translate(Mat4(1.0f), Vec3(0, 1, 0));
const Mat4 kSpineWorld = kHipWorld * glm::translate(Mat4(1.0f), Vec3(0, 1, 0));
const Mat4 kHatWorld = kSpineWorld * glm::translate(Mat4(1.0f), Vec3(0, 0.5f, 0)) *
                       glm::mat4_cast(glm::angleAxis(kPi / 2, Vec3(1, 0, 0)));
const Vec3 kSkin1Offset(0, 0, -3);  // skin 1 binds 3 units behind skin 0
const std::vector<Vec3> kHatPositions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
const std::vector<Vec3> kSkinBPositions = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}};

std::string buildDocument() {
    Builder b;
    // Mesh 0, primitive 0: a 4-vertex strip, ubyte joints, normalized ubyte weights, uv.
    const int strip_pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, "VEC3", 4);
    const int strip_uv = b.floats({0, 0, 1, 0, 0, 1, 1, 1}, "VEC2", 4);
    const int strip_joints = b.add(std::vector<uint8_t>{0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, 5121, "VEC4", 4);
    const int strip_weights = b.add(std::vector<uint8_t>{128, 127, 0, 0, 128, 127, 0, 0, 255, 0, 0, 0, 255, 0, 0, 0},
                                    5121, "VEC4", 4, true);
    // Primitive 1: an indexed 5-vertex fan, no uv, 8 influences through JOINTS_1/WEIGHTS_1.
    const int fan_pos = b.floats({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -1, 1, 0}, "VEC3", 5);
    const int fan_idx = b.add(std::vector<uint16_t>{0, 1, 2, 3, 4, 0}, 5123, "SCALAR", 5);
    std::vector<uint16_t> j0, j1;
    std::vector<float> w0, w1;
    for (int v = 0; v < 5; ++v) {
        j0.insert(j0.end(), {0, 0, 0, 0});
        j1.insert(j1.end(), {1, 0, 0, 0});
        w0.insert(w0.end(), {0.75f, 0, 0, 0});
        w1.insert(w1.end(), {0.25f, 0, 0, 0});
    }
    const int fan_j0 = b.add(j0, 5123, "VEC4", 5), fan_j1 = b.add(j1, 5123, "VEC4", 5);
    const int fan_w0 = b.floats(w0, "VEC4", 5), fan_w1 = b.floats(w1, "VEC4", 5);
    // Primitive 2: a point, skipped.
    const int point_pos = b.floats({0, 0, 0}, "VEC3", 1);
    // Mesh 1 (rigid hat): a triangle with normals.
    std::vector<float> hat;
    for (const Vec3& p : kHatPositions) hat.insert(hat.end(), {p.x, p.y, p.z});
    const int hat_pos = b.floats(hat, "VEC3", 3);
    const int hat_nrm = b.floats({0, 1, 0, 0, 1, 0, 0, 1, 0}, "VEC3", 3);
    // Mesh 2 (skin 1): one triangle bound to skin slot 0 (the spine).
    std::vector<float> skin_b;
    for (const Vec3& p : kSkinBPositions) skin_b.insert(skin_b.end(), {p.x, p.y, p.z});
    const int b_pos = b.floats(skin_b, "VEC3", 3);
    const int b_joints = b.add(std::vector<uint16_t>(12, 0), 5123, "VEC4", 3);
    const int b_weights = b.floats({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, "VEC4", 3);
    // Skins: 0 binds at rest; 1 lists the joints in the other order, bound kSkin1Offset away.
    const Mat4 shift = glm::translate(Mat4(1.0f), kSkin1Offset);
    const int ibm0 = b.mat4s({glm::inverse(kHipWorld), glm::inverse(kSpineWorld)});
    const int ibm1 = b.mat4s({glm::inverse(kSpineWorld) * shift, glm::inverse(kHipWorld) * shift});
    // Animation 0: uniform STEP translation of the spine.
    const int step_t = b.floats({0, 0.5f, 1.0f}, "SCALAR", 3);
    const int step_v = b.floats({0, 1, 0, 0, 2, 0, 0, 3, 0}, "VEC3", 3);
    // Animation 1: CUBICSPLINE hip translation over [0, 1] and a non-uniform LINEAR spine
    // rotation from normalized shorts (identity, 90 and 180 degrees about Z).
    const int cubic_t = b.floats({0, 1}, "SCALAR", 2);
    const int cubic_v = b.floats({0, 0, 0, 0, 1, 0, 1, 0, 0, /**/ 1, 0, 0, 1, 1, 0, 0, 0, 0}, "VEC3", 6);
    const int rot_t = b.floats({0, 0.25f, 1.0f}, "SCALAR", 3);
    const int rot_v = b.add(std::vector<int16_t>{0, 0, 0, 32767, 0, 0, 23170, 23170, 0, 0, 32767, 0}, 5122, "VEC4", 3, true);

    char body[4096];
    std::snprintf(body, sizeof body,
                  "\"scene\":0,\"scenes\":[{\"nodes\":[0,1,5,7]}],"
                  "\"nodes\":["
                  "{\"name\":\"bodyA\",\"mesh\":0,\"skin\":0},"
                  "{\"name\":\"armature\",\"translation\":[1,0,0],\"scale\":[2,2,2],\"children\":[2]},"
                  "{\"name\":\"hip\",\"translation\":[0,1,0],\"children\":[3]},"
                  "{\"name\":\"spine\",\"translation\":[0,1,0],\"children\":[4]},"
                  "{\"name\":\"hat\",\"mesh\":1,\"translation\":[0,0.5,0],\"rotation\":[0.70710678,0,0,0.70710678]},"
                  "{\"name\":\"bodyB\",\"mesh\":2,\"skin\":1},"
                  "{\"name\":\"unused\"},"
                  "{\"name\":\"prop\",\"mesh\":1}],"
                  "\"meshes\":["
                  "{\"primitives\":["
                  "{\"mode\":5,\"attributes\":{\"POSITION\":%d,\"TEXCOORD_0\":%d,\"JOINTS_0\":%d,\"WEIGHTS_0\":%d}},"
                  "{\"mode\":6,\"indices\":%d,\"attributes\":{\"POSITION\":%d,\"JOINTS_0\":%d,\"JOINTS_1\":%d,"
                  "\"WEIGHTS_0\":%d,\"WEIGHTS_1\":%d}},"
                  "{\"mode\":0,\"attributes\":{\"POSITION\":%d}}]},"
                  "{\"primitives\":[{\"attributes\":{\"POSITION\":%d,\"NORMAL\":%d}}]},"
                  "{\"primitives\":[{\"attributes\":{\"POSITION\":%d,\"JOINTS_0\":%d,\"WEIGHTS_0\":%d}}]}],"
                  "\"skins\":[{\"joints\":[2,3],\"inverseBindMatrices\":%d},{\"joints\":[3,2],\"inverseBindMatrices\":%d}],"
                  "\"animations\":["
                  "{\"name\":\"step\",\"samplers\":[{\"input\":%d,\"output\":%d,\"interpolation\":\"STEP\"}],"
                  "\"channels\":[{\"sampler\":0,\"target\":{\"node\":3,\"path\":\"translation\"}}]},"
                  "{\"name\":\"mixed\",\"samplers\":[{\"input\":%d,\"output\":%d,\"interpolation\":\"CUBICSPLINE\"},"
                  "{\"input\":%d,\"output\":%d}],"
                  "\"channels\":[{\"sampler\":0,\"target\":{\"node\":2,\"path\":\"translation\"}},"
                  "{\"sampler\":1,\"target\":{\"node\":3,\"path\":\"rotation\"}}]},"
                  "{\"name\":\"not_a_joint\",\"samplers\":[{\"input\":%d,\"output\":%d}],"
                  "\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}}]}]",
                  strip_pos, strip_uv, strip_joints, strip_weights, fan_idx, fan_pos, fan_j0, fan_j1, fan_w0, fan_w1,
                  point_pos, hat_pos, hat_nrm, b_pos, b_joints, b_weights, ibm0, ibm1, step_t, step_v, cubic_t,
                  cubic_v, rot_t, rot_v, step_t, step_v);
    return b.json(body);
}

struct TempGltf {
    std::string path;
    TempGltf() {
        const char* dir = std::getenv("TMPDIR");
        path = std::string(dir && *dir ? dir : "/tmp") + "/mlod_gltf_synthetic_" + std::to_string(getpid()) + ".gltf";
        std::ofstream(path, std::ios::binary) << buildDocument();
    }
    ~TempGltf() { std::remove(path.c_str()); }
};

bool near(const Vec3& a, const Vec3& b, float eps = 1e-5f) { return glm::length(a - b) <= eps; }

}  // namespace

TEST_CASE("synthetic glTF: hierarchy, geometry and bind spaces", "[io]") {
    TempGltf file;
    test::CapturedLog log;
    Asset a;
    const Result r = importGltf(file.path.c_str(), {}, log.logger(), a);
    INFO(log.joined());
    REQUIRE(r == Result::Ok);
    const Skeleton& s = a.skeleton;

    SECTION("joints merge across skins; the armature folds into the root") {
        REQUIRE(s.jointCount() == 2);
        CHECK(s.names[0] == "hip");
        CHECK(s.names[1] == "spine");
        CHECK(s.parents[0] == kNoParent);
        CHECK(s.parents[1] == 0);
        CHECK(near(s.bind_local[0].translation, Vec3(1, 2, 0)));
        CHECK(near(s.bind_local[0].scale, Vec3(2)));
        CHECK(near(s.bind_local[1].translation, Vec3(0, 1, 0)));
        std::vector<Mat4> model(2);
        bindModelMatrices(s, model.data());
        CHECK(near(Vec3(model[1][3]), Vec3(kSpineWorld[3])));
    }
    SECTION("source statistics count what the file stores") {
        CHECK(a.source.vertices == 4 + 5 + 1 + 3 + 3);
        CHECK(a.source.triangles == 2 + 3 + 0 + 1 + 1);
        CHECK(a.source.mesh_primitives == 5);
        CHECK(a.source.rigid_attachments == 1);
        CHECK(log.contains("neither skinned nor under a joint"));
        CHECK(log.contains("point or line primitives were skipped"));
        CHECK(log.contains("disagrees with an earlier skin"));
    }
    SECTION("strips and fans become triangle lists; missing uv reads as zero") {
        REQUIRE(a.mesh.vertexCount() == 4 + 5 + 3 + 3);
        REQUIRE(a.mesh.triangleCount() == 2 + 3 + 1 + 1);
        const std::vector<uint32_t> expected = {0, 1, 2, 1, 3, 2, 5, 6, 4, 6, 7, 4, 7, 8, 4};
        for (size_t i = 0; i < expected.size(); ++i) CHECK(a.mesh.indices[i] == expected[i]);
        REQUIRE(a.mesh.hasUv0());
        CHECK(a.mesh.uv0[3] == Vec2(1, 1));
        CHECK(a.mesh.uv0[6] == Vec2(0, 0));
        REQUIRE(a.mesh.materials.size() == 4);
        CHECK(a.mesh.materials[1].first_triangle == 2);
        CHECK(a.mesh.materials[1].triangle_count == 3);
        // Normals exist (the hat has them): primitives without get unit normals of their faces.
        REQUIRE(a.mesh.hasNormals());
        CHECK(near(a.mesh.normals[0], Vec3(0, 0, 1)));
    }
    SECTION("normalized integer weights and eight-slot influences decode") {
        CHECK(a.mesh.weights[0] == Approx(128.0 / 255.0).epsilon(1e-6));
        CHECK(a.mesh.weights[1] == Approx(127.0 / 255.0).epsilon(1e-6));
        CHECK(a.mesh.joints[0] == 0);
        CHECK(a.mesh.joints[1] == 1);
        const size_t fan0 = 4 * kMaxInfluences;
        CHECK(a.mesh.weights[fan0] == Approx(0.75f));
        CHECK(a.mesh.weights[fan0 + 1] == Approx(0.25f));
        CHECK(a.mesh.joints[fan0 + 1] == 1);
    }
    SECTION("rest-pose skinning reproduces every node's placement") {
        std::vector<Mat4> model(2), palette(2);
        localToModel(s, s.bind_local.data(), model.data());
        skinningPalette(s, model.data(), palette.data());
        std::vector<Vec3> positions(a.mesh.vertexCount()), normals(a.mesh.vertexCount());
        skinMesh(a.mesh, palette.data(), positions.data(), normals.data());
        // Skin 0 binds at rest: skinned = stored.
        for (uint32_t v = 0; v < 9; ++v) CHECK(near(positions[v], a.mesh.positions[v]));
        // The rigid hat lands where its node puts it, its normal turned by the node.
        for (uint32_t v = 0; v < 3; ++v) {
            CHECK(near(positions[9 + v], Vec3(kHatWorld * Vec4(kHatPositions[v], 1.0f)), 1e-4f));
            CHECK(near(normals[9 + v], Vec3(0, 0, 1), 1e-4f));
            CHECK(a.mesh.joints[(9 + v) * kMaxInfluences] == 1);
            CHECK(a.mesh.weights[(9 + v) * kMaxInfluences] == 1.0f);
        }
        // Skin 1's vertices moved into skin 0's bind space: they skin to World * IBM1 * v.
        for (uint32_t v = 0; v < 3; ++v) {
            CHECK(a.mesh.joints[(12 + v) * kMaxInfluences] == 1);  // skin 1 slot 0 is the spine
            CHECK(near(a.mesh.positions[12 + v], kSkinBPositions[v] + kSkin1Offset, 1e-4f));
            CHECK(near(positions[12 + v], kSkinBPositions[v] + kSkin1Offset, 1e-4f));
        }
    }
}

TEST_CASE("synthetic glTF: STEP, CUBICSPLINE and non-uniform LINEAR sampling", "[io]") {
    TempGltf file;
    test::CapturedLog log;
    Asset a;
    REQUIRE(importGltf(file.path.c_str(), {}, log.logger(), a) == Result::Ok);
    REQUIRE(a.clips.size() == 3);
    const uint32_t n = a.skeleton.jointCount();

    const Clip& step = a.clips[0];
    CHECK(step.name == "step");
    REQUIRE(step.key_count == 3);
    CHECK(step.sample_rate == Approx(2.0f));
    CHECK(step.first_key_time == 0.0f);
    CHECK(step.duration == Approx(1.0f));
    CHECK(near(step.key(1, 1, n).translation, Vec3(0, 2, 0)));
    CHECK(near(step.key(1, 0, n).translation, a.skeleton.bind_local[0].translation));

    // Densest sampler: the rotation's 2 intervals over 1 s -> keys at 0, 0.5, 1.
    const Clip& mixed = a.clips[1];
    REQUIRE(mixed.key_count == 3);
    CHECK(mixed.sample_rate == Approx(2.0f));
    CHECK(mixed.duration == Approx(1.0f));
    // Hermite at u = 0.5: 0.5 v0 + 0.125 b0 + 0.5 v1 - 0.125 a1 = (0.5, 1, 0), then the
    // folded armature: (1, 0, 0) + 2 * p.
    CHECK(near(mixed.key(1, 0, n).translation, Vec3(2, 2, 0)));
    CHECK(near(mixed.key(1, 0, n).scale, Vec3(2)));
    CHECK(near(mixed.key(2, 0, n).translation, Vec3(3, 2, 0)));
    // Spine rotation at 0.5 s: a third of the way from 90 to 180 degrees about Z.
    const Quat q = mixed.key(1, 1, n).rotation;
    CHECK(std::fabs(glm::dot(q, glm::angleAxis(kPi * 2 / 3, Vec3(0, 0, 1)))) == Approx(1.0f).margin(1e-4));

    const Clip& idle = a.clips[2];
    CHECK(idle.key_count == 1);
    CHECK(log.contains("not a joint transform"));

    SECTION("an explicit rate resamples only the non-uniform clip") {
        ImportOptions options;
        options.resample_rate = 4.0f;
        Asset b;
        REQUIRE(importGltf(file.path.c_str(), options, log.logger(), b) == Result::Ok);
        CHECK(b.clips[0].key_count == 3);
        REQUIRE(b.clips[1].key_count == 5);
        CHECK(b.clips[1].sample_rate == Approx(4.0f));
        CHECK(near(b.clips[1].key(2, 0, n).translation, Vec3(2, 2, 0)));
        // At 0.25 s the rotation sits exactly on its 90-degree key.
        const Quat q90 = b.clips[1].key(1, 1, n).rotation;
        CHECK(std::fabs(glm::dot(q90, glm::angleAxis(kPi / 2, Vec3(0, 0, 1)))) == Approx(1.0f).margin(1e-4));
    }
}

namespace {

// KHR_mesh_quantization, the forms gltfpack's files do not show: SHORT positions with a
// non-uniform dequantization in the node and the inverse bind, signed normalized normals,
// signed integer uvs with a rotated KHR_texture_transform.
const Mat4 kDequantize = glm::scale(glm::translate(Mat4(1.0f), Vec3(1, 2, 3)), Vec3(0.5f, 0.25f, 0.5f));
const Mat4 kRootWorld = glm::translate(Mat4(1.0f), Vec3(0, 1, 0));
const std::vector<int16_t> kQuantizedPositions = {-2, 0, 4, 6, 0, 0, 0, 8, -300};
const std::vector<int8_t> kQuantizedUv = {-4, 2, 8, 0, 0, 6};

std::string buildQuantizedDocument() {
    Builder b;
    const int pos = b.add(kQuantizedPositions, 5122, "VEC3", 3);
    const int nrm = b.add(std::vector<int8_t>{0, 127, 0, 0, -128, 0, 127, 127, 0}, 5120, "VEC3", 3, true);
    const int uv = b.add(kQuantizedUv, 5120, "VEC2", 3);
    const int joints = b.add(std::vector<uint8_t>(12, 0), 5121, "VEC4", 3);
    const int weights = b.floats({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, "VEC4", 3);
    const int ibm = b.mat4s({glm::inverse(kRootWorld) * kDequantize});
    char body[2048];
    std::snprintf(body, sizeof body,
                  "\"extensionsUsed\":[\"KHR_mesh_quantization\",\"KHR_texture_transform\"],"
                  "\"extensionsRequired\":[\"KHR_mesh_quantization\",\"KHR_texture_transform\"],"
                  "\"scene\":0,\"scenes\":[{\"nodes\":[0,1]}],"
                  "\"nodes\":[{\"name\":\"root\",\"translation\":[0,1,0]},"
                  "{\"name\":\"body\",\"mesh\":0,\"skin\":0,\"translation\":[1,2,3],\"scale\":[0.5,0.25,0.5]}],"
                  "\"textures\":[{}],"
                  "\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0,\"extensions\":"
                  "{\"KHR_texture_transform\":{\"offset\":[0.25,0.5],\"rotation\":1.5707963267948966,"
                  "\"scale\":[0.1,0.2]}}}}}],"
                  "\"meshes\":[{\"primitives\":[{\"material\":0,\"attributes\":{\"POSITION\":%d,\"NORMAL\":%d,"
                  "\"TEXCOORD_0\":%d,\"JOINTS_0\":%d,\"WEIGHTS_0\":%d}}]}],"
                  "\"skins\":[{\"joints\":[0],\"inverseBindMatrices\":%d}]",
                  pos, nrm, uv, joints, weights, ibm);
    return b.json(body);
}

}  // namespace

TEST_CASE("synthetic glTF: KHR_mesh_quantization positions, normals and transformed uvs", "[io]") {
    const char* dir = std::getenv("TMPDIR");
    const std::string path =
        std::string(dir && *dir ? dir : "/tmp") + "/mlod_gltf_quantized_" + std::to_string(getpid()) + ".gltf";
    std::ofstream(path, std::ios::binary) << buildQuantizedDocument();
    test::CapturedLog log;
    Asset a;
    const Result r = importGltf(path.c_str(), {}, log.logger(), a);
    std::remove(path.c_str());
    INFO(log.joined());
    REQUIRE(r == Result::Ok);
    REQUIRE(a.mesh.vertexCount() == 3);
    // Bind space is metric: D applied to the grid values, D gone from the inverse bind.
    for (uint32_t v = 0; v < 3; ++v) {
        const Vec3 q(kQuantizedPositions[3 * v], kQuantizedPositions[3 * v + 1], kQuantizedPositions[3 * v + 2]);
        CHECK(near(a.mesh.positions[v], Vec3(kDequantize * Vec4(q, 1.0f)), 1e-4f));
    }
    const Mat4 expected_ibm = glm::inverse(kRootWorld);
    for (int c = 0; c < 4; ++c)
        for (int k = 0; k < 4; ++k) CHECK(a.skeleton.inverse_bind[0][c][k] == Approx(expected_ibm[c][k]).margin(1e-6));
    // Normals: max(c / 127, -1), then through D's inverse-transpose (scale y by 2, renormalize).
    CHECK(near(a.mesh.normals[0], Vec3(0, 1, 0)));
    CHECK(near(a.mesh.normals[1], Vec3(0, -1, 0)));
    CHECK(near(a.mesh.normals[2], glm::normalize(Vec3(1, 2, 0))));
    // Bound at rest: skinning the rest pose leaves the bind shape in place.
    std::vector<Mat4> model(1), palette(1);
    localToModel(a.skeleton, a.skeleton.bind_local.data(), model.data());
    skinningPalette(a.skeleton, model.data(), palette.data());
    std::vector<Vec3> skinned(3);
    skinMesh(a.mesh, palette.data(), skinned.data(), nullptr);
    for (uint32_t v = 0; v < 3; ++v) CHECK(near(skinned[v], a.mesh.positions[v], 1e-4f));
    // uv' = T(offset) R(90 deg) S(scale) uv = (0.2 v + 0.25, -0.1 u + 0.5).
    for (uint32_t v = 0; v < 3; ++v) {
        const float u0 = kQuantizedUv[2 * v], v0 = kQuantizedUv[2 * v + 1];
        CHECK(a.mesh.uv0[v].x == Approx(0.2f * v0 + 0.25f).margin(1e-6));
        CHECK(a.mesh.uv0[v].y == Approx(-0.1f * u0 + 0.5f).margin(1e-6));
    }
}
