// Invariants of imported glTF assets: influences, topology, and rest-pose placement
// (rigid attachments checked against tinygltf's raw node data as an independent reference).
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <tiny_gltf.h>

#include "mlod/core/pose.hpp"
#include "mlod/io/import.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

const char* const kAllAssets[] = {
    "cesium-man/CesiumMan.glb",          "fox/Fox.glb",
    "male-base-mesh/male_base_mesh.glb", "quaternius-wizard/Wizard.glb",
    "rigged-figure/RiggedFigure.glb",    "rigged-simple/RiggedSimple.glb",
    "robot-expressive/RobotExpressive.glb", "simple-skin/SimpleSkin.gltf",
};

std::vector<Vec3> restSkinned(const Asset& a) {
    const uint32_t n = a.skeleton.jointCount();
    std::vector<Mat4> model(n), palette(n);
    localToModel(a.skeleton, a.skeleton.bind_local.data(), model.data());
    skinningPalette(a.skeleton, model.data(), palette.data());
    std::vector<Vec3> out(a.mesh.vertexCount());
    skinMesh(a.mesh, palette.data(), out.data(), nullptr);
    return out;
}

std::vector<Mat4> restPalette(const Asset& a) {
    const uint32_t n = a.skeleton.jointCount();
    std::vector<Mat4> model(n), palette(n);
    localToModel(a.skeleton, a.skeleton.bind_local.data(), model.data());
    skinningPalette(a.skeleton, model.data(), palette.data());
    return palette;
}

float diagonal(const std::vector<Vec3>& points) {
    Vec3 lo(INFINITY), hi(-INFINITY);
    for (const Vec3& p : points) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return glm::length(hi - lo);
}

void importOk(const char* relative, Asset& asset) {
    test::CapturedLog log;
    const Result r = importGltf(test::assetPath(relative).c_str(), {}, log.logger(), asset);
    INFO(log.joined());
    REQUIRE(r == Result::Ok);
}

// Reference world matrices straight from the node hierarchy (independent of the importer).
Mat4 nodeLocal(const tinygltf::Node& n) {
    Mat4 m(1.0f);
    if (n.matrix.size() == 16) {
        for (int k = 0; k < 16; ++k) m[k / 4][k % 4] = static_cast<float>(n.matrix[k]);
        return m;
    }
    Mat4 t(1.0f), r(1.0f), s(1.0f);
    if (n.translation.size() == 3) t[3] = Vec4(n.translation[0], n.translation[1], n.translation[2], 1.0f);
    if (n.rotation.size() == 4)
        r = glm::mat4_cast(Quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2])));
    if (n.scale.size() == 3) s = glm::scale(Mat4(1.0f), Vec3(n.scale[0], n.scale[1], n.scale[2]));
    return t * r * s;
}

std::vector<Mat4> worldMatrices(const tinygltf::Model& m) {
    std::vector<int> parent(m.nodes.size(), -1);
    for (size_t i = 0; i < m.nodes.size(); ++i)
        for (int c : m.nodes[i].children) parent[static_cast<size_t>(c)] = static_cast<int>(i);
    std::vector<Mat4> world(m.nodes.size());
    for (size_t i = 0; i < m.nodes.size(); ++i) {
        Mat4 w(1.0f);
        for (int n = static_cast<int>(i); n >= 0; n = parent[static_cast<size_t>(n)])
            w = nodeLocal(m.nodes[static_cast<size_t>(n)]) * w;
        world[i] = w;
    }
    return world;
}

std::vector<Vec3> rawPositions(const tinygltf::Model& m, const tinygltf::Primitive& p) {
    const tinygltf::Accessor& a = m.accessors[static_cast<size_t>(p.attributes.at("POSITION"))];
    const tinygltf::BufferView& bv = m.bufferViews[static_cast<size_t>(a.bufferView)];
    const size_t stride = bv.byteStride ? bv.byteStride : 12;
    const unsigned char* base = m.buffers[static_cast<size_t>(bv.buffer)].data.data() + bv.byteOffset + a.byteOffset;
    std::vector<Vec3> out(a.count);
    for (size_t i = 0; i < a.count; ++i) std::memcpy(&out[i], base + i * stride, 12);
    return out;
}

bool isJointNode(const tinygltf::Model& m, int node) {
    for (const tinygltf::Skin& s : m.skins)
        for (int j : s.joints)
            if (j == node) return true;
    return false;
}

bool underJoint(const tinygltf::Model& m, int node) {
    std::vector<int> parent(m.nodes.size(), -1);
    for (size_t i = 0; i < m.nodes.size(); ++i)
        for (int c : m.nodes[i].children) parent[static_cast<size_t>(c)] = static_cast<int>(i);
    for (int n = node; n >= 0; n = parent[static_cast<size_t>(n)])
        if (isJointNode(m, n)) return true;
    return false;
}

}  // namespace

TEST_CASE("imported influences are sorted, sum to 1 and name real joints", "[io]") {
    for (const char* path : kAllAssets) {
        DYNAMIC_SECTION(path) {
            Asset a;
            importOk(path, a);
            const SkinnedMesh& m = a.mesh;
            REQUIRE(m.weights.size() == size_t(m.vertexCount()) * kMaxInfluences);
            REQUIRE(m.max_influences >= 1);
            for (uint32_t v = 0; v < m.vertexCount(); ++v) {
                double sum = 0.0;
                for (uint32_t s = 0; s < kMaxInfluences; ++s) {
                    const float w = m.weights[v * kMaxInfluences + s];
                    sum += w;
                    REQUIRE(w >= 0.0f);
                    REQUIRE(m.joints[v * kMaxInfluences + s] < a.skeleton.jointCount());
                    if (s > 0) REQUIRE(w <= m.weights[v * kMaxInfluences + s - 1]);
                    if (s >= m.max_influences) REQUIRE(w == 0.0f);
                }
                REQUIRE(std::fabs(sum - 1.0) < 1e-6);
            }
        }
    }
}

TEST_CASE("imported skeletons list parents before children", "[io]") {
    for (const char* path : kAllAssets) {
        DYNAMIC_SECTION(path) {
            Asset a;
            importOk(path, a);
            uint32_t roots = 0;
            for (uint32_t j = 0; j < a.skeleton.jointCount(); ++j) {
                const int32_t p = a.skeleton.parents[j];
                if (p == kNoParent) ++roots;
                else REQUIRE((p >= 0 && static_cast<uint32_t>(p) < j));
                REQUIRE(std::fabs(glm::length(a.skeleton.bind_local[j].rotation) - 1.0f) < 1e-5f);
            }
            CHECK(roots >= 1);
            // Every triangle indexes a real vertex and material ranges tile the triangles.
            for (uint32_t i : a.mesh.indices) REQUIRE(i < a.mesh.vertexCount());
            uint32_t next = 0;
            for (const MaterialRange& r : a.mesh.materials) {
                REQUIRE(r.first_triangle == next);
                next += r.triangle_count;
            }
            CHECK(next == a.mesh.triangleCount());
        }
    }
}

TEST_CASE("skinning at the rest pose puts rigid attachments where their nodes place them", "[io]") {
    for (const char* path : {"robot-expressive/RobotExpressive.glb", "quaternius-wizard/Wizard.glb"}) {
        DYNAMIC_SECTION(path) {
            Asset a;
            importOk(path, a);
            const std::vector<Vec3> skinned = restSkinned(a);
            const float tolerance = 1e-4f * diagonal(skinned);

            tinygltf::TinyGLTF loader;
            loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int,
                                     const unsigned char*, int, void*) { return true; },
                                  nullptr);
            tinygltf::Model m;
            std::string err, warn;
            REQUIRE(loader.LoadBinaryFromFile(&m, &err, &warn, test::assetPath(path)));
            const std::vector<Mat4> world = worldMatrices(m);

            // The importer appends mesh nodes in node order, primitives in order.
            size_t base = 0, rigid_nodes = 0, rigid_vertices = 0;
            for (size_t n = 0; n < m.nodes.size(); ++n) {
                const tinygltf::Node& node = m.nodes[n];
                if (node.mesh < 0) continue;
                const bool rigid = node.skin < 0 && underJoint(m, static_cast<int>(n));
                if (node.skin < 0 && !rigid) continue;
                rigid_nodes += rigid;
                for (const tinygltf::Primitive& p : m.meshes[static_cast<size_t>(node.mesh)].primitives) {
                    const std::vector<Vec3> raw = rawPositions(m, p);
                    REQUIRE(base + raw.size() <= skinned.size());
                    if (rigid)
                        for (size_t v = 0; v < raw.size(); ++v) {
                            const Vec3 expected = Vec3(world[n] * Vec4(raw[v], 1.0f));
                            INFO("node " << n << " vertex " << v);
                            REQUIRE(glm::length(skinned[base + v] - expected) <= tolerance);
                            ++rigid_vertices;
                        }
                    base += raw.size();
                }
            }
            CHECK(base == a.mesh.vertexCount());
            CHECK(rigid_nodes == a.source.rigid_attachments);
            CHECK(rigid_vertices > 0);
        }
    }
}

TEST_CASE("skinned meshes bound at their rest pose skin back onto their stored positions", "[io]") {
    // Fox and male_base_mesh: inverse binds are the inverse of the rest pose in scene space.
    for (const char* path : {"fox/Fox.glb", "male-base-mesh/male_base_mesh.glb"}) {
        DYNAMIC_SECTION(path) {
            Asset a;
            importOk(path, a);
            const std::vector<Vec3> skinned = restSkinned(a);
            const float tolerance = 1e-5f * diagonal(a.mesh.positions.empty() ? skinned : std::vector<Vec3>(a.mesh.positions.begin(), a.mesh.positions.end()));
            for (uint32_t v = 0; v < a.mesh.vertexCount(); ++v)
                REQUIRE(glm::length(skinned[v] - a.mesh.positions[v]) <= tolerance);
        }
    }
    // CesiumMan, RiggedSimple, RiggedFigure bind relative to a non-joint armature node: at
    // rest every joint's palette is that one node transform, so the mesh moves rigidly.
    for (const char* path : {"cesium-man/CesiumMan.glb", "rigged-simple/RiggedSimple.glb",
                             "rigged-figure/RiggedFigure.glb"}) {
        DYNAMIC_SECTION(path) {
            Asset a;
            importOk(path, a);
            const std::vector<Mat4> palette = restPalette(a);
            for (const Mat4& p : palette)
                for (int c = 0; c < 4; ++c) REQUIRE(glm::length(p[c] - palette[0][c]) < 1e-5f);
            const std::vector<Vec3> skinned = restSkinned(a);
            const float tolerance = 1e-5f * diagonal(skinned);
            for (uint32_t v = 0; v < a.mesh.vertexCount(); ++v)
                REQUIRE(glm::length(skinned[v] - Vec3(palette[0] * Vec4(a.mesh.positions[v], 1.0f))) <= tolerance);
        }
    }
}

TEST_CASE("joints without a channel hold their bind pose in every key", "[io]") {
    // RobotExpressive's Idle animates 7 channels (some of them morph weights) over 43 joints.
    Asset a;
            importOk("robot-expressive/RobotExpressive.glb", a);
    const int32_t idle = a.findClip("Idle");
    REQUIRE(idle >= 0);
    const Clip& clip = a.clips[static_cast<size_t>(idle)];
    const uint32_t n = a.skeleton.jointCount();
    uint32_t held = 0;
    for (uint32_t j = 0; j < n; ++j) {
        bool same = true;
        for (uint32_t k = 0; k < clip.key_count; ++k) {
            const Transform& t = clip.key(k, j, n);
            same = same && t.translation == a.skeleton.bind_local[j].translation &&
                   t.rotation == a.skeleton.bind_local[j].rotation && t.scale == a.skeleton.bind_local[j].scale;
        }
        held += same;
    }
    CHECK(held >= n - 7);
    CHECK(held < n);
}

TEST_CASE("importing the same file twice is bit-identical", "[io]") {
    Asset a;
            importOk("quaternius-wizard/Wizard.glb", a);
    Asset b;
            importOk("quaternius-wizard/Wizard.glb", b);
    CHECK(a.mesh.positions == b.mesh.positions);
    CHECK(a.mesh.weights == b.mesh.weights);
    REQUIRE(a.clips.size() == b.clips.size());
    for (size_t c = 0; c < a.clips.size(); ++c)
        CHECK(std::memcmp(a.clips[c].keys.data(), b.clips[c].keys.data(), a.clips[c].keys.size() * sizeof(Transform)) == 0);
}
