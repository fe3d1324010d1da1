// Issue 14's import items: files are recognised by content whatever their name (a .vrm is a
// GLB); the BVH unit is an option that Asset::unit_metres reports; absurd key times are
// refused; every InputLimits cap refuses a file past it with LimitExceeded and a message
// naming the file, the value and the field, and leaves the asset empty.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <unistd.h>

#include "core/file_bytes.hpp"
#include "mlod/io/import.hpp"
#include "support/test_support.hpp"

using namespace mlod;
namespace fs = std::filesystem;

namespace {

const std::string kFox = test::assetPath("fox/Fox.glb");
const std::string kBvh = test::assetPath("mocap-cmu-bvh/131_01.bvh");

// A fresh directory under the system temporary one, removed at the end.
struct TempDir {
    TempDir() : path(fs::temp_directory_path() / ("mlod_content_" + std::to_string(getpid()))) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() { fs::remove_all(path); }
    std::string copy(const std::string& from, const std::string& name) const {
        const fs::path to = path / name;
        fs::copy_file(from, to, fs::copy_options::overwrite_existing);
        return to.string();
    }
    std::string write(const std::string& name, const std::string& bytes) const {
        const fs::path to = path / name;
        std::ofstream(to, std::ios::binary) << bytes;
        return to.string();
    }
    fs::path path;
};

bool isEmpty(const Asset& a) { return a.skeleton.jointCount() == 0 && a.clips.empty() && !a.hasMesh(); }

// Loads with `options`; expects LimitExceeded naming the file and `field`.
void expectLimit(const std::string& path, const ImportOptions& options, const char* field) {
    Asset a;
    test::CapturedLog log;
    const Result r = loadAsset(path.c_str(), options, log.logger(), a);
    INFO(log.joined());
    CHECK(r == Result::LimitExceeded);
    CHECK(log.contains(path));
    CHECK(log.contains(std::string("limits.") + field));
    CHECK(isEmpty(a));
}

}  // namespace

TEST_CASE("content: a GLB named .vrm, a BVH named .txt and glTF JSON named .json load", "[io]") {
    TempDir dir;
    Asset by_name, vrm, bvh, json;
    test::CapturedLog log;
    REQUIRE(loadAsset(kFox.c_str(), ImportOptions{}, log.logger(), by_name) == Result::Ok);
    const std::string vrm_path = dir.copy(kFox, "Fox.vrm");
    REQUIRE(loadAsset(vrm_path.c_str(), ImportOptions{}, log.logger(), vrm) == Result::Ok);
    CHECK(vrm.skeleton.jointCount() == by_name.skeleton.jointCount());
    CHECK(vrm.mesh.vertexCount() == by_name.mesh.vertexCount());
    CHECK(vrm.clips.size() == by_name.clips.size());
    REQUIRE(loadAsset(dir.copy(kBvh, "take.txt").c_str(), ImportOptions{}, log.logger(), bvh) == Result::Ok);
    CHECK(bvh.skeleton.jointCount() == 31);
    // glTF JSON with an external buffer: copy both, the JSON under another name.
    dir.copy(test::assetPath("cesium-man/glTF/CesiumMan_data.bin"), "CesiumMan_data.bin");
    const std::string json_path = dir.copy(test::assetPath("cesium-man/glTF/CesiumMan.gltf"), "cesium.json");
    REQUIRE(loadAsset(json_path.c_str(), ImportOptions{}, log.logger(), json) == Result::Ok);
    CHECK(json.skeleton.jointCount() == 19);
    // A GLB under a .gltf name and JSON under .glb: the content decides.
    Asset swapped;
    CHECK(loadAsset(dir.copy(kFox, "fox.gltf").c_str(), ImportOptions{}, log.logger(), swapped) == Result::Ok);
    CHECK(loadAsset(dir.copy(json_path, "cesium.glb").c_str(), ImportOptions{}, log.logger(), swapped) == Result::Ok);
}

TEST_CASE("content: bytes of no known kind are refused by what they are not", "[io]") {
    TempDir dir;
    Asset a;
    test::CapturedLog log;
    const std::string path = dir.write("notes.vrm", "just some text\n");
    CHECK(loadAsset(path.c_str(), ImportOptions{}, log.logger(), a) == Result::Unsupported);
    CHECK(log.contains(path));
    CHECK(log.contains("HIERARCHY"));
    const unsigned char bom_json[] = {0xEF, 0xBB, 0xBF, ' ', '\n', '{', '}'};
    CHECK(sniffFileKind(bom_json, sizeof bom_json) == FileKind::GltfJson);
    const unsigned char bvh[] = "\r\n  HIERARCHY\nROOT";
    CHECK(sniffFileKind(bvh, sizeof bvh - 1) == FileKind::Bvh);
    const unsigned char short_magic[] = {'g', 'l', 'T'};
    CHECK(sniffFileKind(short_magic, sizeof short_magic) == FileKind::Unknown);
}

TEST_CASE("BVH unit: CMU by default, the caller's when given, reported as unit_metres", "[io][bvh]") {
    Asset cmu, cm, gltf;
    test::CapturedLog log;
    REQUIRE(loadAsset(kBvh.c_str(), ImportOptions{}, log.logger(), cmu) == Result::Ok);
    CHECK(cmu.unit_metres == kCmuBvhUnitMetres);
    ImportOptions o;
    o.bvh_unit_metres = 0.01f;
    REQUIRE(loadAsset(kBvh.c_str(), o, log.logger(), cm) == Result::Ok);
    CHECK(cm.unit_metres == 0.01f);
    // Lengths stay as the file has them: only the unit differs.
    CHECK(cm.skeleton.bind_local[1].translation == cmu.skeleton.bind_local[1].translation);
    REQUIRE(loadAsset(kFox.c_str(), o, log.logger(), gltf) == Result::Ok);
    CHECK(gltf.unit_metres == 1.0f);  // glTF is metres whatever the BVH option says
    for (float bad : {0.0f, -1.0f, std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()}) {
        o.bvh_unit_metres = bad;
        test::CapturedLog bad_log;
        CHECK(loadAsset(kBvh.c_str(), o, bad_log.logger(), cm) == Result::InvalidArgument);
        CHECK(bad_log.contains("BVH unit"));
    }
}

TEST_CASE("absurd key times: a 1e30 s glTF clip and a 1e25 s BVH frame time are refused", "[io]") {
    expectLimit(test::dataPath("bad/absurd_key_times.gltf"), ImportOptions{}, "max_clip_seconds");
    expectLimit(test::dataPath("bad/frame_time_absurd.bvh"), ImportOptions{}, "max_clip_seconds");
    // Raised far enough, the same files load: the limit is what refused them.
    ImportOptions o;
    o.limits.max_clip_seconds = 1e38f;
    Asset a;
    test::CapturedLog log;
    CHECK(loadAsset(test::dataPath("bad/frame_time_absurd.bvh").c_str(), o, log.logger(), a) == Result::Ok);
}

TEST_CASE("limits: every cap refuses a bundled file set just below it", "[io]") {
    const auto with = [](auto set) {
        ImportOptions o;
        set(o.limits);
        return o;
    };
    expectLimit(kFox, with([](InputLimits& l) { l.max_file_bytes = 1000; }), "max_file_bytes");
    expectLimit(kBvh, with([](InputLimits& l) { l.max_file_bytes = 1000; }), "max_file_bytes");
    expectLimit(kFox, with([](InputLimits& l) { l.max_joints = 23; }), "max_joints");  // Fox: 24 joints
    expectLimit(kBvh, with([](InputLimits& l) { l.max_joints = 30; }), "max_joints");  // 31
    expectLimit(kFox, with([](InputLimits& l) { l.max_chain_depth = 4; }), "max_chain_depth");
    expectLimit(kBvh, with([](InputLimits& l) { l.max_chain_depth = 4; }), "max_chain_depth");
    expectLimit(kFox, with([](InputLimits& l) { l.max_vertices = 1727; }), "max_vertices");  // 1728
    expectLimit(kFox, with([](InputLimits& l) { l.max_triangles = 575; }), "max_triangles");  // 576
    expectLimit(kFox, with([](InputLimits& l) { l.max_clip_keys = 10; }), "max_clip_keys");
    expectLimit(kBvh, with([](InputLimits& l) { l.max_clip_keys = 993; }), "max_clip_keys");  // 994 frames
    expectLimit(kFox, with([](InputLimits& l) { l.max_clip_seconds = 0.5f; }), "max_clip_seconds");
    expectLimit(kBvh, with([](InputLimits& l) { l.max_clip_seconds = 8.0f; }), "max_clip_seconds");  // 8.27 s
    expectLimit(kBvh, with([](InputLimits& l) { l.max_sample_rate = 100.0f; }), "max_sample_rate");  // 120 Hz
    // At the file's own sizes nothing is refused (the caps are inclusive).
    Asset a;
    test::CapturedLog log;
    CHECK(loadAsset(kFox.c_str(), with([](InputLimits& l) {
                        l.max_joints = 24;
                        l.max_vertices = 1728;
                        l.max_triangles = 576;
                    }),
                    log.logger(), a) == Result::Ok);
}

TEST_CASE("limits: host data is checked against them too", "[io]") {
    Asset a;
    test::CapturedLog log;
    REQUIRE(loadAsset(kFox.c_str(), ImportOptions{}, log.logger(), a) == Result::Ok);
    InputLimits tight;
    tight.max_joints = 8;
    CHECK(validateAsset(a, "host data", log.logger(), tight) == Result::LimitExceeded);
    CHECK(log.contains("limits.max_joints"));
    CHECK(validateAsset(a, "host data", log.logger()) == Result::Ok);
    CHECK(chainDepth(a.skeleton.parents.data(), a.skeleton.jointCount()) > 4);
    const int32_t chain[] = {-1, 0, 1, 2, -1, 4};
    CHECK(chainDepth(chain, 6) == 4);
    CHECK(chainDepth(chain, 0) == 0);
}
