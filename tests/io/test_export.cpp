// The glTF LoD writer: round trips through mlod's importer, the structure glTF and MSFT_lod
// require, determinism, and every kind of bad input. (tests/export runs Khronos's validator.)
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "export/lod_test_data.hpp"
#include "mlod/io/export.hpp"
#include "mlod/io/import.hpp"
#include "support/generated_rigs.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

std::string tempPath(const std::string& name) {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir && *dir ? dir : "/tmp") + "/mlod_export_" + std::to_string(getpid()) + "_" + name;
}

std::string readBytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// Removes the files a test wrote even when a REQUIRE ends it early.
struct RemoveOnExit {
    std::vector<std::string> paths;
    ~RemoveOnExit() {
        for (const std::string& p : paths) std::remove(p.c_str());
    }
};

bool near(const Vec3& a, const Vec3& b, float eps) { return glm::all(glm::lessThanEqual(glm::abs(a - b), Vec3(eps))); }
bool sameRotation(const Quat& a, const Quat& b, float eps) { return std::fabs(std::fabs(glm::dot(a, b)) - 1.0f) <= eps; }

// The importer lists joints in hierarchy preorder, which need not be the source's order:
// joint j of `a` is the joint of `b` with the same name (names are unique in these assets).
std::vector<uint32_t> jointMap(const Asset& a, const Asset& b) {
    std::vector<uint32_t> map;
    for (uint32_t j = 0; j < a.skeleton.jointCount(); ++j) {
        uint32_t found = b.skeleton.jointCount();
        for (uint32_t k = 0; k < b.skeleton.jointCount() && found == b.skeleton.jointCount(); ++k)
            if (b.skeleton.names[k] == a.skeleton.names[j]) found = k;
        map.push_back(found);
    }
    return map;
}

void requireSameSkeletonAndClips(const Asset& a, const Asset& b) {
    REQUIRE(b.skeleton.jointCount() == a.skeleton.jointCount());
    const uint32_t n = a.skeleton.jointCount();
    const std::vector<uint32_t> to_b = jointMap(a, b);
    for (uint32_t j = 0; j < n; ++j) {
        INFO("joint " << j << " " << a.skeleton.names[j]);
        REQUIRE(to_b[j] < n);
        const uint32_t k = to_b[j];
        const int32_t pa = a.skeleton.parents[j];
        CHECK(b.skeleton.parents[k] == (pa == kNoParent ? kNoParent : static_cast<int32_t>(to_b[pa])));
        CHECK(near(b.skeleton.bind_local[k].translation, a.skeleton.bind_local[j].translation, 1e-5f));
        CHECK(sameRotation(b.skeleton.bind_local[k].rotation, a.skeleton.bind_local[j].rotation, 1e-5f));
        CHECK(near(b.skeleton.bind_local[k].scale, a.skeleton.bind_local[j].scale, 1e-5f));
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 3; ++r)
                CHECK(std::fabs(b.skeleton.inverse_bind[k][c][r] - a.skeleton.inverse_bind[j][c][r]) < 1e-5f);
    }
    REQUIRE(b.clips.size() == a.clips.size());
    for (size_t c = 0; c < a.clips.size(); ++c) {
        const Clip& ca = a.clips[c];
        const Clip& cb = b.clips[c];
        INFO("clip " << c << " '" << ca.name << "'");
        CHECK(cb.name == ca.name);
        REQUIRE(cb.key_count == ca.key_count);
        CHECK(cb.sample_rate == Approx(ca.sample_rate).epsilon(1e-4));
        CHECK(cb.first_key_time == Approx(ca.first_key_time).margin(1e-5));
        // glTF stores no duration: a reader sees the last key's time.
        CHECK(cb.duration == Approx(ca.keyTime(ca.key_count - 1)).margin(1e-4));
        for (uint32_t k = 0; k < ca.key_count; ++k)
            for (uint32_t j = 0; j < n; ++j) {
                const Transform& ta = ca.key(k, j, n);
                const Transform& tb = cb.key(k, to_b[j], n);
                INFO("key " << k << " joint " << j);
                REQUIRE(near(tb.translation, ta.translation, 1e-5f));
                REQUIRE(sameRotation(tb.rotation, ta.rotation, 1e-5f));
                REQUIRE(near(tb.scale, ta.scale, 1e-5f));
            }
    }
}

// The importer loads only MSFT_lod level 0 unless ImportOptions::only_mesh picks a level.
size_t levelZeroTriangles(const LodExportData& d) { return d.levels[0].indices.size() / 3; }

}  // namespace

TEST_CASE("export: a generated biped with 3 levels round trips through the importer", "[io]") {
    Asset biped;
    test::makeBiped(biped);
    LodExportData lods;
    test::makeDroppedTriangleLevels(biped, 3, lods);
    const std::string path = tempPath("biped.glb");
    RemoveOnExit cleanup{{path}};
    test::CapturedLog log;
    REQUIRE(exportLodGltf(path.c_str(), biped, lods, ExportOptions{}, log.logger()) == Result::Ok);
    Asset back;
    REQUIRE(loadAsset(path.c_str(), ImportOptions{}, log.logger(), back) == Result::Ok);
    requireSameSkeletonAndClips(biped, back);
    // By default the importer skips the coarser MSFT_lod levels: level 0's triangles.
    CHECK(back.mesh.triangleCount() == levelZeroTriangles(lods));
}

TEST_CASE("export: a single level over the tube keeps positions, normals, uvs and weights", "[io]") {
    Asset tube;
    test::makeTube(tube, 6, 800, 12);
    LodExportData lods;
    test::makeDroppedTriangleLevels(tube, 1, lods);
    const std::string path = tempPath("tube.gltf");
    const std::string bin = path.substr(0, path.size() - 5) + ".bin";
    RemoveOnExit cleanup{{path, bin}};
    test::CapturedLog log;
    REQUIRE(exportLodGltf(path.c_str(), tube, lods, ExportOptions{}, log.logger()) == Result::Ok);
    CHECK(!readBytes(bin).empty());
    Asset back;
    REQUIRE(loadAsset(path.c_str(), ImportOptions{}, log.logger(), back) == Result::Ok);
    requireSameSkeletonAndClips(tube, back);
    REQUIRE(back.mesh.triangleCount() == tube.mesh.triangleCount());
    REQUIRE(back.mesh.hasNormals());
    REQUIRE(back.mesh.hasUv0());
    // One level, one primitive: vertex order survives, so compare vertex by vertex.
    for (uint32_t t = 0; t < tube.mesh.triangleCount() * 3; ++t) {
        const uint32_t va = tube.mesh.indices[t], vb = back.mesh.indices[t];
        INFO("corner " << t);
        REQUIRE(near(back.mesh.positions[vb], tube.mesh.positions[va], 1e-6f));
        REQUIRE(near(back.mesh.normals[vb], glm::normalize(tube.mesh.normals[va]), 1e-5f));
        REQUIRE(back.mesh.uv0[vb] == tube.mesh.uv0[va]);
        float sum = 0.0f;
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            const float wa = tube.mesh.weights[va * kMaxInfluences + s], wb = back.mesh.weights[vb * kMaxInfluences + s];
            REQUIRE(wb == Approx(wa).margin(1e-6));
            if (wa > 0.0f) REQUIRE(back.mesh.joints[vb * kMaxInfluences + s] == tube.mesh.joints[va * kMaxInfluences + s]);
            sum += wb;
        }
        REQUIRE(sum == Approx(1.0f).margin(1e-6));
    }
}

TEST_CASE("export: every bundled glTF asset round trips with 2 levels", "[io]") {
    const char* assets[] = {"cesium-man/CesiumMan.glb", "fox/Fox.glb", "male-base-mesh/male_base_mesh.glb",
                            "quaternius-wizard/Wizard.glb", "rigged-figure/RiggedFigure.glb",
                            "rigged-simple/RiggedSimple.glb", "robot-expressive/RobotExpressive.glb",
                            "simple-skin/SimpleSkin.gltf", "cesium-man/glTF/CesiumMan.gltf"};
    for (const char* name : assets) {
        INFO(name);
        test::CapturedLog log;
        Asset src;
        REQUIRE(loadAsset(test::assetPath(name).c_str(), ImportOptions{}, log.logger(), src) == Result::Ok);
        LodExportData lods;
        test::makeDroppedTriangleLevels(src, 2, lods);
        const std::string path = tempPath("asset.glb");
        RemoveOnExit cleanup{{path}};
        REQUIRE(exportLodGltf(path.c_str(), src, lods, ExportOptions{}, log.logger()) == Result::Ok);
        Asset back;
        REQUIRE(loadAsset(path.c_str(), ImportOptions{}, log.logger(), back) == Result::Ok);
        requireSameSkeletonAndClips(src, back);
        CHECK(back.mesh.triangleCount() == levelZeroTriangles(lods));
    }
}

TEST_CASE("export: the JSON holds the skin, MSFT_lod chain and accessor details glTF requires", "[io]") {
    Asset biped;
    test::makeBiped(biped);
    LodExportData lods;
    test::makeDroppedTriangleLevels(biped, 3, lods);
    const std::string path = tempPath("structure.gltf");
    const std::string bin = path.substr(0, path.size() - 5) + ".bin";
    RemoveOnExit cleanup{{path, bin}};
    test::CapturedLog log;
    REQUIRE(exportLodGltf(path.c_str(), biped, lods, ExportOptions{}, log.logger()) == Result::Ok);
    const nlohmann::json j = nlohmann::json::parse(readBytes(path), nullptr, false);
    REQUIRE(!j.is_discarded());
    CHECK(j["asset"]["version"] == "2.0");
    CHECK(j["asset"]["generator"] == "mlod");
    CHECK(j["extensionsUsed"] == nlohmann::json::array({"MSFT_lod"}));
    CHECK(j["buffers"][0]["uri"] == path.substr(path.find_last_of('/') + 1, path.size() - path.find_last_of('/') - 6) + ".bin");
    CHECK(j["buffers"][0]["byteLength"] == readBytes(bin).size());

    const auto& nodes = j["nodes"];
    const auto& scene_nodes = j["scenes"][j["scene"].get<int>()]["nodes"];
    // The top LoD node: a scene root holding level 0, listing the coarser nodes and one hint per level.
    int top = -1;
    for (const auto& n : scene_nodes)
        if (nodes[n.get<int>()].contains("mesh")) top = n.get<int>();
    REQUIRE(top >= 0);
    const auto& ids = nodes[top]["extensions"]["MSFT_lod"]["ids"];
    REQUIRE(ids.size() == 2);
    const auto& coverage = nodes[top]["extras"]["MSFT_screencoverage"];
    REQUIRE(coverage.size() == 3);
    for (size_t l = 0; l < 3; ++l) CHECK(coverage[l].get<double>() == Approx(lods.levels[l].screen_coverage));
    const int skin = nodes[top]["skin"].get<int>();
    std::vector<int> lod_nodes{top, ids[0].get<int>(), ids[1].get<int>()};
    for (size_t l = 0; l < 3; ++l) {
        const auto& n = nodes[lod_nodes[l]];
        INFO("level " << l);
        REQUIRE(n.contains("mesh"));
        CHECK(n["skin"] == skin);
        CHECK(n["extras"]["mlod_ratio"].get<double>() == Approx(lods.levels[l].ratio));
        size_t triangles = 0;
        for (const auto& p : j["meshes"][n["mesh"].get<int>()]["primitives"]) {
            const auto& idx = j["accessors"][p["indices"].get<int>()];
            CHECK(idx["componentType"] == 5125);
            CHECK(j["bufferViews"][idx["bufferView"].get<int>()]["target"] == 34963);
            triangles += idx["count"].get<size_t>() / 3;
            const auto& pos = j["accessors"][p["attributes"]["POSITION"].get<int>()];
            CHECK(pos["min"].size() == 3);
            CHECK(pos["max"].size() == 3);
            CHECK(j["accessors"][p["attributes"]["JOINTS_0"].get<int>()]["componentType"] == 5121);  // < 256 joints
            CHECK(j["bufferViews"][pos["bufferView"].get<int>()]["target"] == 34962);
        }
        CHECK(triangles == lods.levels[l].indices.size() / 3);
    }
    // The coarser levels are not in the scene: a reader without MSFT_lod draws level 0 only.
    for (const auto& n : scene_nodes) CHECK((n != ids[0] && n != ids[1]));
    // Every view starts 4-byte aligned.
    for (const auto& v : j["bufferViews"]) CHECK(v.value("byteOffset", 0) % 4 == 0);
    const auto& s = j["skins"][skin];
    CHECK(s["joints"].size() == biped.skeleton.jointCount());
    CHECK(s["skeleton"] == 0);  // the biped's single root, "hips"
    CHECK(j["accessors"][s["inverseBindMatrices"].get<int>()]["count"] == biped.skeleton.jointCount());
    // One animation; still joints (the biped's chest, head, hands...) get no channel, animated ones do.
    REQUIRE(j["animations"].size() == 1);
    for (const auto& ch : j["animations"][0]["channels"])
        CHECK(biped.skeleton.names[ch["target"]["node"].get<int>()] != "chest");
    CHECK(j["animations"][0]["channels"].size() > 0);
}

TEST_CASE("export: a skeleton with two roots gets a grouping node as the skin's skeleton", "[io]") {
    Asset tube;
    test::makeTube(tube, 4, 300, 6);
    test::addSecondRoot(tube);
    LodExportData lods;
    test::makeDroppedTriangleLevels(tube, 2, lods);
    const std::string path = tempPath("forest.gltf");
    const std::string bin = path.substr(0, path.size() - 5) + ".bin";
    RemoveOnExit cleanup{{path, bin}};
    test::CapturedLog log;
    REQUIRE(exportLodGltf(path.c_str(), tube, lods, ExportOptions{}, log.logger()) == Result::Ok);
    const nlohmann::json j = nlohmann::json::parse(readBytes(path), nullptr, false);
    REQUIRE(!j.is_discarded());
    const int group = j["skins"][0]["skeleton"].get<int>();
    CHECK(group == static_cast<int>(tube.skeleton.jointCount()));  // right after the joints
    CHECK(j["nodes"][group]["name"] == "skeleton");
    CHECK(j["nodes"][group]["children"] == nlohmann::json::array({0, 4}));
    CHECK(!j["nodes"][group].contains("translation"));
    Asset back;
    REQUIRE(loadAsset(path.c_str(), ImportOptions{}, log.logger(), back) == Result::Ok);
    requireSameSkeletonAndClips(tube, back);
}

TEST_CASE("export: a .gltf whose name needs URI escaping gets a plain .bin name", "[io]") {
    Asset tube;
    test::makeTube(tube, 2, 100, 3);
    LodExportData lods;
    test::makeDroppedTriangleLevels(tube, 2, lods);
    const std::string path = tempPath("my lod #1.gltf");
    // tempPath's prefix has only [A-Za-z0-9._-] in its file name, so only the suffix changes.
    const std::string bin = tempPath("my_lod__1.bin");
    RemoveOnExit cleanup{{path, bin}};
    test::CapturedLog log;
    REQUIRE(exportLodGltf(path.c_str(), tube, lods, ExportOptions{}, log.logger()) == Result::Ok);
    CHECK(!readBytes(bin).empty());
    Asset back;
    REQUIRE(loadAsset(path.c_str(), ImportOptions{}, log.logger(), back) == Result::Ok);
    CHECK(back.mesh.triangleCount() == levelZeroTriangles(lods));
}

TEST_CASE("export: the same input writes bit-identical files", "[io]") {
    Asset tube;
    test::makeTube(tube, 4, 400, 10);
    LodExportData lods;
    test::makeDroppedTriangleLevels(tube, 3, lods);
    const std::string a = tempPath("det_a.glb"), b = tempPath("det_b.glb");
    RemoveOnExit cleanup{{a, b}};
    test::CapturedLog log;
    REQUIRE(exportLodGltf(a.c_str(), tube, lods, ExportOptions{}, log.logger()) == Result::Ok);
    REQUIRE(exportLodGltf(b.c_str(), tube, lods, ExportOptions{}, log.logger()) == Result::Ok);
    const std::string bytes = readBytes(a);
    CHECK(bytes.size() > 1000);
    CHECK(bytes.substr(0, 4) == "glTF");
    CHECK(bytes == readBytes(b));
}

TEST_CASE("export: keeping constant channels writes one sampler per joint and path", "[io]") {
    Asset biped;
    test::makeBiped(biped);
    LodExportData lods;
    test::makeDroppedTriangleLevels(biped, 1, lods);
    ExportOptions options;
    options.omit_constant_channels = false;
    const std::string path = tempPath("all_channels.gltf");
    const std::string bin = path.substr(0, path.size() - 5) + ".bin";
    RemoveOnExit cleanup{{path, bin}};
    test::CapturedLog log;
    REQUIRE(exportLodGltf(path.c_str(), biped, lods, options, log.logger()) == Result::Ok);
    const nlohmann::json j = nlohmann::json::parse(readBytes(path), nullptr, false);
    REQUIRE(!j.is_discarded());
    CHECK(!j.contains("extensionsUsed"));  // one level: no MSFT_lod
    const auto& anim = j["animations"][0];
    CHECK(anim["samplers"].size() == biped.skeleton.jointCount() * 3);
    for (const auto& smp : anim["samplers"]) CHECK(smp["interpolation"] == "LINEAR");
    const auto& input = j["accessors"][anim["samplers"][0]["input"].get<int>()];
    CHECK(input["count"] == biped.clips[0].key_count);
    CHECK(input["min"][0].get<double>() == Approx(biped.clips[0].keyTime(0)));
    CHECK(input["max"][0].get<double>() == Approx(biped.clips[0].keyTime(biped.clips[0].key_count - 1)));
    Asset back;
    REQUIRE(loadAsset(path.c_str(), ImportOptions{}, log.logger(), back) == Result::Ok);
    requireSameSkeletonAndClips(biped, back);
}

TEST_CASE("export: fillExportVertices keeps the 4 largest influences, renormalized", "[io]") {
    Asset tube;
    test::makeTube(tube, 8, 200, 2);
    // Give vertex 0 six influences: 0.3, 0.2, 0.15, 0.15, 0.1, 0.1 on joints 0..5.
    const float w[6] = {0.3f, 0.2f, 0.15f, 0.15f, 0.1f, 0.1f};
    for (uint32_t s = 0; s < kMaxInfluences; ++s) {
        tube.mesh.joints[s] = static_cast<uint16_t>(s < 6 ? s : 0);
        tube.mesh.weights[s] = s < 6 ? w[s] : 0.0f;
    }
    LodExportData d;
    CHECK(fillExportVertices(tube.mesh, d) == 1);
    REQUIRE(d.joints.size() == tube.mesh.vertexCount() * 4);
    float sum = 0.0f;
    for (uint32_t s = 0; s < 4; ++s) {
        CHECK(d.joints[s] == s);
        CHECK(d.weights[s] == Approx(w[s] / 0.8f).margin(1e-6));
        sum += d.weights[s];
    }
    CHECK(sum == 1.0f);
    for (uint32_t v = 0; v < tube.mesh.vertexCount(); ++v) {
        float vs = 0.0f;
        for (uint32_t s = 0; s < 4; ++s) vs += d.weights[v * 4 + s];
        REQUIRE(vs == Approx(1.0f).margin(1e-6));
    }
}

TEST_CASE("export: bad LoD data is refused with InvalidArgument and a message", "[io]") {
    Asset tube;
    test::makeTube(tube, 3, 200, 4);
    const std::string path = tempPath("bad.glb");
    RemoveOnExit cleanup{{path}};
    auto expectRefused = [&](LodExportData& d, const char* needle) {
        test::CapturedLog log;
        INFO(needle);
        CHECK(exportLodGltf(path.c_str(), tube, d, ExportOptions{}, log.logger()) == Result::InvalidArgument);
        INFO(log.joined());
        CHECK(log.contains(needle));
        CHECK(log.contains(path));
        CHECK(readBytes(path).empty());  // nothing written
    };
    {
        LodExportData d;
        test::makeDroppedTriangleLevels(tube, 2, d);
        d.levels[1].indices[4] = d.vertexCount();
        expectRefused(d, "past the");
    }
    {
        LodExportData d;
        test::makeDroppedTriangleLevels(tube, 2, d);
        d.weights[4 * 7] += 0.25f;
        expectRefused(d, "not 1");
    }
    {
        LodExportData d;
        test::makeDroppedTriangleLevels(tube, 2, d);
        d.levels.clear();
        expectRefused(d, "no LoD level");
    }
    {
        LodExportData d;
        test::makeDroppedTriangleLevels(tube, 2, d);
        d.joints[4 * 3] = static_cast<uint16_t>(tube.skeleton.jointCount());
        expectRefused(d, "uses joint");
    }
    {
        LodExportData d;
        test::makeDroppedTriangleLevels(tube, 2, d);
        d.levels[1].ratio = std::nanf("");
        expectRefused(d, "ratio");
    }
    {
        LodExportData d;
        test::makeDroppedTriangleLevels(tube, 3, d);
        d.levels[2].screen_coverage = d.levels[1].screen_coverage;
        expectRefused(d, "screen coverage");
    }
    {
        LodExportData d;
        test::makeDroppedTriangleLevels(tube, 2, d);
        d.normals[5] *= 2.0f;
        expectRefused(d, "unit length");
    }
    {
        LodExportData d;
        test::makeDroppedTriangleLevels(tube, 2, d);
        d.levels[0].indices.pop_back();
        expectRefused(d, "multiple of 3");
    }
    {
        LodExportData d;
        test::makeDroppedTriangleLevels(tube, 2, d);
        d.levels[0].materials[0].triangle_count -= 1;
        expectRefused(d, "material ranges");
    }
    {
        LodExportData d;
        test::makeDroppedTriangleLevels(tube, 1, d);
        d.positions[2].x = INFINITY;
        expectRefused(d, "non-finite position");
    }
    {
        LodExportData d;
        test::makeDroppedTriangleLevels(tube, 1, d);
        d.weights.pop_back();
        expectRefused(d, "disagree");
    }
}

TEST_CASE("export: unwritable or unknown output paths fail with the path in the message", "[io]") {
    Asset tube;
    test::makeTube(tube, 2, 100, 2);
    LodExportData d;
    test::makeDroppedTriangleLevels(tube, 2, d);
    SECTION("missing directory") {
        const std::string path = "/nonexistent-mlod-dir/out.glb";
        test::CapturedLog log;
        CHECK(exportLodGltf(path.c_str(), tube, d, ExportOptions{}, log.logger()) == Result::IoError);
        CHECK(log.contains(path));
    }
    SECTION("a directory where the .gltf should go") {
        const std::string dir = tempPath("dir.gltf");
        ::rmdir(dir.c_str());  // left by an earlier run that stopped early
        REQUIRE(::mkdir(dir.c_str(), 0755) == 0);
        test::CapturedLog log;
        CHECK(exportLodGltf(dir.c_str(), tube, d, ExportOptions{}, log.logger()) == Result::IoError);
        CHECK(log.contains(dir));
        // The .bin written first is removed again: no half-made result.
        CHECK(readBytes(dir.substr(0, dir.size() - 5) + ".bin").empty());
        ::rmdir(dir.c_str());
    }
    SECTION("unknown extension or no path") {
        test::CapturedLog log;
        CHECK(exportLodGltf("out.obj", tube, d, ExportOptions{}, log.logger()) == Result::InvalidArgument);
        CHECK(log.contains("out.obj"));
        CHECK(exportLodGltf("", tube, d, ExportOptions{}, log.logger()) == Result::InvalidArgument);
        CHECK(exportLodGltf(nullptr, tube, d, ExportOptions{}, log.logger()) == Result::InvalidArgument);
    }
    SECTION("an asset that breaks an invariant") {
        tube.skeleton.parents[1] = 5;
        test::CapturedLog log;
        CHECK(exportLodGltf(tempPath("x.glb").c_str(), tube, d, ExportOptions{}, log.logger()) == Result::InvalidArgument);
        CHECK(log.contains("not valid"));
    }
}

TEST_CASE("export: screen coverage from a measured error is pi (r T / e)^2 / (W H), in [0, 1]", "[io]") {
    const CoverageCamera camera;  // 1920 x 1080, 1 px
    const float c = screenCoverageForError(0.1f, 1.0f, camera);
    CHECK(c == Approx(3.14159265 * 100.0 / (1920.0 * 1080.0)).epsilon(1e-5));
    // Twice the error: a quarter of the coverage; twice the tolerance: four times.
    CHECK(screenCoverageForError(0.2f, 1.0f, camera) == Approx(c / 4).epsilon(1e-5));
    CoverageCamera loose = camera;
    loose.pixel_tolerance = 2.0f;
    CHECK(screenCoverageForError(0.1f, 1.0f, loose) == Approx(c * 4).epsilon(1e-5));
    CHECK(screenCoverageForError(0.0f, 1.0f, camera) == 1.0f);   // an exact level: any size
    CHECK(screenCoverageForError(1e-6f, 1.0f, camera) == 1.0f);  // clamped
    CHECK(screenCoverageForError(std::nanf(""), 1.0f, camera) == 1.0f);
}

TEST_CASE("export: keep_source needs an asset imported from that file", "[io]") {
    const std::string out = tempPath("keep.glb");
    RemoveOnExit cleanup{{out}};
    LodExportData d;
    ExportOptions options;
    options.keep_source = nullptr;
    SECTION("a generated asset has no node map of the file") {
        Asset biped;
        test::makeBiped(biped);
        test::makeDroppedTriangleLevels(biped, 2, d);
        const std::string source = test::assetPath("cesium-man/CesiumMan.glb");
        options.keep_source = source.c_str();
        test::CapturedLog log;
        CHECK(exportLodGltf(out.c_str(), biped, d, options, log.logger()) == Result::InvalidArgument);
        CHECK(log.contains("node map"));
    }
    SECTION("another file than the asset's") {
        Asset fox;
        REQUIRE(ok(loadAsset(test::assetPath("fox/Fox.glb").c_str(), ImportOptions{}, Logger{}, fox)));
        test::makeDroppedTriangleLevels(fox, 2, d);
        const std::string source = test::assetPath("rigged-simple/RiggedSimple.glb");
        options.keep_source = source.c_str();
        test::CapturedLog log;
        CHECK(exportLodGltf(out.c_str(), fox, d, options, log.logger()) == Result::InvalidArgument);
        CHECK(log.contains("RiggedSimple.glb"));
    }
    SECTION("a source that is not there") {
        Asset fox;
        REQUIRE(ok(loadAsset(test::assetPath("fox/Fox.glb").c_str(), ImportOptions{}, Logger{}, fox)));
        test::makeDroppedTriangleLevels(fox, 2, d);
        options.keep_source = "/nonexistent-mlod-dir/Fox.glb";
        test::CapturedLog log;
        CHECK(exportLodGltf(out.c_str(), fox, d, options, log.logger()) == Result::FileNotFound);
        CHECK(log.contains("/nonexistent-mlod-dir/Fox.glb"));
    }
    CHECK(readBytes(out).empty());
    CHECK(readBytes(out + ".partial").empty());
}

TEST_CASE("export: keep_source keeps the file's materials and nodes and is deterministic", "[io]") {
    const std::string source = test::assetPath("quaternius-wizard/Wizard.glb");
    Asset wizard;
    REQUIRE(ok(loadAsset(source.c_str(), ImportOptions{}, Logger{}, wizard)));
    CHECK(wizard.material_names.size() == 2);
    CHECK(wizard.source.textures == 2);
    CHECK(wizard.source.images == 2);
    CHECK(wizard.source_joint_nodes.size() == wizard.skeleton.jointCount());
    CHECK(wizard.source_mesh_nodes.size() == 6);  // the body and five rigid attachments
    LodExportData d;
    test::makeDroppedTriangleLevels(wizard, 3, d);
    ExportOptions options;
    options.keep_source = source.c_str();
    const std::string a = tempPath("keep_a.glb"), b = tempPath("keep_b.glb");
    RemoveOnExit cleanup{{a, b}};
    REQUIRE(ok(exportLodGltf(a.c_str(), wizard, d, options, Logger{})));
    REQUIRE(ok(exportLodGltf(b.c_str(), wizard, d, options, Logger{})));
    CHECK(readBytes(a) == readBytes(b));
    Asset back;
    REQUIRE(ok(loadAsset(a.c_str(), ImportOptions{}, Logger{}, back)));
    REQUIRE(back.material_names.size() == wizard.material_names.size());
    for (size_t i = 0; i < back.material_names.size(); ++i) CHECK(back.material_names[i] == wizard.material_names[i]);
    CHECK(back.source.images == 2);
    CHECK(back.clips.size() == wizard.clips.size());
    CHECK(back.mesh.triangleCount() == wizard.mesh.triangleCount());  // level 0 only (MSFT_lod)
}
