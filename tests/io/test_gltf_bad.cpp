// The glTF bad-input corpus (tests/data/bad, made by make_bad_gltf.py): each file gets
// its exact Result code, an error naming the file and the problem, and an empty asset.
#include <string>

#include <catch2/catch.hpp>

#include "mlod/io/import.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

bool isEmpty(const Asset& a) {
    return a.skeleton.jointCount() == 0 && a.skeleton.names.empty() && a.skeleton.bind_local.empty() &&
           a.skeleton.inverse_bind.empty() && a.mesh.vertexCount() == 0 && a.mesh.joints.empty() &&
           a.mesh.weights.empty() && a.mesh.indices.empty() && a.mesh.materials.empty() && a.clips.empty() &&
           a.source_path.empty() && a.source.vertices == 0 && a.source.rigid_attachments == 0;
}

// Imports `path` into an asset that already holds a good character, so a failure must
// also clear what was there.
void expectFailure(const std::string& path, Result expected, const std::string& problem, bool through_load = false) {
    Asset asset;
    test::CapturedLog log;
    REQUIRE(importGltf(test::assetPath("simple-skin/SimpleSkin.gltf").c_str(), {}, log.logger(), asset) == Result::Ok);
    log.entries.clear();
    const Result r = through_load ? loadAsset(path.c_str(), {}, log.logger(), asset)
                                  : importGltf(path.c_str(), {}, log.logger(), asset);
    INFO(path << "\n" << log.joined());
    CHECK(r == expected);
    CHECK(log.count(LogLevel::Error) >= 1);
    bool named = false;
    for (const test::CapturedLog::Entry& e : log.entries)
        named = named || (e.level == LogLevel::Error && e.text.find(path) != std::string::npos &&
                          e.text.find(problem) != std::string::npos);
    CHECK(named);
    CHECK(isEmpty(asset));
}

void expectBad(const char* file, Result expected, const char* problem) {
    expectFailure(test::dataPath(std::string("bad/") + file), expected, problem);
}

}  // namespace

TEST_CASE("bad glTF: truncated .glb", "[io]") { expectBad("truncated.glb", Result::InvalidFormat, "truncated GLB"); }
TEST_CASE("bad glTF: corrupt .glb chunk length", "[io]") {
    expectBad("corrupt_chunk.glb", Result::InvalidFormat, "chunk 1 length");
}
TEST_CASE("bad glTF: wrong GLB magic", "[io]") { expectBad("wrong_magic.glb", Result::InvalidFormat, "magic"); }
TEST_CASE("bad glTF: GLB version 1", "[io]") { expectBad("wrong_version.glb", Result::Unsupported, "version 1"); }
TEST_CASE("bad glTF: broken JSON", "[io]") { expectBad("broken_json.gltf", Result::InvalidFormat, "parse error"); }
TEST_CASE("bad glTF: accessor outside its buffer view", "[io]") {
    expectBad("accessor_outside_view.gltf", Result::InvalidData, "outside buffer view");
}
TEST_CASE("bad glTF: sparse accessor", "[io]") {
    expectBad("sparse_accessor.gltf", Result::Unsupported, "sparse accessors are not supported");
}
TEST_CASE("bad glTF: index at the vertex count", "[io]") {
    expectBad("index_past_vertex_count.gltf", Result::InvalidData, "at or past the vertex count");
}
TEST_CASE("bad glTF: joint index at the skin's joint count", "[io]") {
    expectBad("joint_index_past_count.gltf", Result::InvalidData, "at or past skin 0's joint count");
}
TEST_CASE("bad glTF: NaN position", "[io]") {
    expectBad("nan_position.gltf", Result::InvalidData, "non-finite position");
}
TEST_CASE("bad glTF: infinite position", "[io]") {
    expectBad("inf_position.gltf", Result::InvalidData, "non-finite position");
}
TEST_CASE("bad glTF: NaN weight", "[io]") { expectBad("nan_weight.gltf", Result::InvalidData, "non-finite weight"); }
TEST_CASE("bad glTF: negative weight", "[io]") {
    expectBad("negative_weight.gltf", Result::InvalidData, "negative weight");
}
TEST_CASE("bad glTF: all-zero weights", "[io]") {
    expectBad("zero_weights.gltf", Result::InvalidData, "all-zero weights");
}
TEST_CASE("bad glTF: NaN animation value", "[io]") {
    expectBad("nan_animation_key.gltf", Result::InvalidData, "animation 0 ('') channel 0 (rotation) output value 3");
}
TEST_CASE("bad glTF: NaN animation time", "[io]") {
    expectBad("nan_animation_time.gltf", Result::InvalidData, "animation 0 ('') channel 0 key time 4");
}
TEST_CASE("bad glTF: skin joints in a node cycle", "[io]") {
    expectBad("joint_cycle.gltf", Result::InvalidData, "do not form a tree");
}
TEST_CASE("bad glTF: a joint with two parents", "[io]") {
    expectBad("joint_two_parents.gltf", Result::InvalidData, "has two parents");
}
TEST_CASE("bad glTF: external buffer file missing", "[io]") {
    expectBad("missing_buffer.gltf", Result::FileNotFound, "'missing_buffer.bin' is missing");
}
TEST_CASE("bad glTF: a required extension mlod does not know", "[io]") {
    expectBad("required_unknown_extension.gltf", Result::Unsupported, "requires glTF extension EXT_made_up_geometry");
}
TEST_CASE("bad glTF: EXT_meshopt_compression required (gltfpack -c)", "[io]") {
    expectBad("required_meshopt.gltf", Result::Unsupported, "requires glTF extension EXT_meshopt_compression");
    // Its empty fallback buffer makes tinygltf refuse the file first: still named as the extension.
    expectBad("required_meshopt.glb", Result::Unsupported, "requires glTF extension EXT_meshopt_compression");
}
TEST_CASE("bad glTF: integer weights that are not normalized", "[io]") {
    expectBad("weights_not_normalized.gltf", Result::InvalidData, "stores non-normalized UNSIGNED_BYTE, not allowed here");
}
TEST_CASE("bad glTF: MSFT_lod ids naming no node", "[io]") {
    expectBad("msft_lod_bad_ids.gltf", Result::InvalidData, "MSFT_lod ids entry 0 is not another node");
}
TEST_CASE("bad glTF: malformed KHR_texture_transform on the base color texture", "[io]") {
    expectBad("texture_transform_bad_scale.gltf", Result::InvalidData, "KHR_texture_transform has a malformed");
}

TEST_CASE("bad glTF: empty .glb, missing path and directory", "[io]") {
    const std::string empty = test::dataPath("bad/empty.glb");
    const std::string missing = test::dataPath("bad/no_such_file.glb");
    const std::string directory = test::dataPath("bad");
    SECTION("through loadAsset") {
        expectFailure(empty, Result::InvalidFormat, "empty", true);
        expectFailure(missing, Result::FileNotFound, "no such file", true);
        expectFailure(directory + "/", Result::FileNotFound, "directory", true);
    }
    SECTION("through importGltf directly") {
        expectFailure(empty, Result::InvalidFormat, "empty");
        expectFailure(missing, Result::FileNotFound, "no such file");
        expectFailure(directory, Result::FileNotFound, "directory");
    }
    SECTION("a null or empty path") {
        Asset asset;
        test::CapturedLog log;
        CHECK(importGltf(nullptr, {}, log.logger(), asset) == Result::InvalidArgument);
        CHECK(importGltf("", {}, log.logger(), asset) == Result::InvalidArgument);
        CHECK(log.count(LogLevel::Error) == 2);
        CHECK(isEmpty(asset));
    }
}
