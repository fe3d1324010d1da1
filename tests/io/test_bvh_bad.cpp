// BVH import of bad input: each kind gets its exact Result code, a message naming the file
// and the problem, and an empty asset. Files come from tests/data/bad/make_bad_bvh.py; the
// big ones (deep and wide hierarchies) are written to a temporary directory here.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <unistd.h>

#include "mlod/io/import.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

bool isEmpty(const Asset& a) {
    return a.skeleton.jointCount() == 0 && a.skeleton.names.empty() && a.skeleton.inverse_bind.empty() &&
           a.clips.empty() && !a.hasMesh() && a.source_path.empty();
}

// Imports `path` into an asset that already holds a character, so "left empty" is really checked.
void expectFailure(const std::string& path, Result code, std::initializer_list<const char*> needles) {
    Asset a;
    test::CapturedLog ignored;
    REQUIRE(importBvh(test::dataPath("bvh/tiny.bvh").c_str(), ImportOptions{}, ignored.logger(), a) == Result::Ok);
    test::CapturedLog log;
    const Result r = importBvh(path.c_str(), ImportOptions{}, log.logger(), a);
    INFO(log.joined());
    CHECK(r == code);
    CHECK(isEmpty(a));
    CHECK(log.count(LogLevel::Error) >= 1);
    CHECK(log.contains(path));
    for (const char* needle : needles) {
        INFO("expected in the log: " << needle);
        CHECK(log.contains(needle));
    }
}

std::string bad(const char* name) { return test::dataPath(std::string("bad/") + name); }

// A file in the system temporary directory, removed when the test ends.
struct TempFile {
    explicit TempFile(const std::string& name)
        : path((std::filesystem::temp_directory_path() / ("mlod_test_" + std::to_string(getpid()) + "_" + name)).string()) {}
    ~TempFile() { std::remove(path.c_str()); }
    void write(const std::string& text) const { std::ofstream(path, std::ios::binary) << text; }
    std::string path;
};

// A chain of `depth` nested joints (each 3 rotation channels) and one frame of zeros.
std::string deepHierarchy(uint32_t depth, bool with_motion) {
    std::string s = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n";
    for (uint32_t i = 1; i < depth; ++i)
        s += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 0.01 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n";
    s += "End Site\n{\nOFFSET 0 0.01 0\n}\n";
    for (uint32_t i = 0; i < depth; ++i) s += "}\n";
    if (!with_motion) return s;
    s += "MOTION\nFrames: 1\nFrame Time: 0.01\n";
    for (uint32_t i = 0; i < depth; ++i) s += "0 0 0 ";
    return s + "\n";
}

// A root with `children` leaf joints under it (so joints = children + 1) and one frame.
std::string wideHierarchy(uint32_t children) {
    std::string s = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n";
    for (uint32_t i = 0; i < children; ++i)
        s += "JOINT c" + std::to_string(i) + "{OFFSET 1 0 0 CHANNELS 3 Zrotation Xrotation Yrotation}\n";
    s += "}\nMOTION\nFrames: 1\nFrame Time: 0.01\n";
    for (uint32_t i = 0; i <= children; ++i) s += "1 2 3 ";
    return s + "\n";
}

}  // namespace

TEST_CASE("BVH bad: CHANNELS 4 is unsupported", "[io][bvh]") {
    expectFailure(bad("channels_4.bvh"), Result::Unsupported, {"line 9", "4 channels", "Spine"});
}

TEST_CASE("BVH bad: CHANNELS 7 is not BVH", "[io][bvh]") {
    expectFailure(bad("channels_7.bvh"), Result::InvalidFormat, {"line 9", "7 channels"});
}

TEST_CASE("BVH bad: an unknown channel name", "[io][bvh]") {
    expectFailure(bad("unknown_channel.bvh"), Result::InvalidFormat, {"line 9", "unknown channel 'Wrotation'"});
}

TEST_CASE("BVH bad: a channel listed twice", "[io][bvh]") {
    expectFailure(bad("duplicate_channel.bvh"), Result::InvalidFormat, {"line 9", "'Zrotation' listed twice"});
}

TEST_CASE("BVH bad: a joint without CHANNELS", "[io][bvh]") {
    expectFailure(bad("no_channels.bvh"), Result::InvalidFormat, {"line 9", "End Site before the OFFSET and CHANNELS",
                                                                  "Spine"});
}

TEST_CASE("BVH bad: CHANNELS in an End Site", "[io][bvh]") {
    expectFailure(bad("end_site_channels.bvh"), Result::InvalidFormat, {"line 13", "CHANNELS in an End Site"});
}

TEST_CASE("BVH bad: a frame line with too few values", "[io][bvh]") {
    expectFailure(bad("short_frame_line.bvh"), Result::InvalidFormat, {"line 20", "frame 2 has 8 values, expected 9"});
}

TEST_CASE("BVH bad: a frame line with too many values", "[io][bvh]") {
    expectFailure(bad("long_frame_line.bvh"), Result::InvalidFormat, {"line 20", "frame 2 has more than 9 values"});
}

TEST_CASE("BVH bad: fewer frame lines than Frames", "[io][bvh]") {
    expectFailure(bad("too_few_frames.bvh"), Result::InvalidFormat, {"ends after 2 of 3 frames"});
}

TEST_CASE("BVH bad: no MOTION section", "[io][bvh]") {
    expectFailure(bad("missing_motion.bvh"), Result::InvalidFormat, {"without a MOTION section"});
}

TEST_CASE("BVH bad: a non-numeric motion value", "[io][bvh]") {
    expectFailure(bad("non_numeric_value.bvh"), Result::InvalidFormat, {"line 20", "frame 2 value 5 'abc' is not a number"});
}

TEST_CASE("BVH bad: a non-numeric frame count", "[io][bvh]") {
    expectFailure(bad("non_numeric_frames.bvh"), Result::InvalidFormat, {"line 17", "'Frames:' needs a whole number",
                                                                         "'two'"});
}

TEST_CASE("BVH bad: Frames 0", "[io][bvh]") {
    expectFailure(bad("frames_zero.bvh"), Result::InvalidData, {"line 17", "Frames is 0"});
}

TEST_CASE("BVH bad: Frames negative", "[io][bvh]") {
    expectFailure(bad("frames_negative.bvh"), Result::InvalidData, {"line 17", "Frames is -5"});
}

TEST_CASE("BVH bad: Frame Time 0", "[io][bvh]") {
    expectFailure(bad("frame_time_zero.bvh"), Result::InvalidData, {"line 18", "Frame Time 0 is not"});
}

TEST_CASE("BVH bad: Frame Time negative", "[io][bvh]") {
    expectFailure(bad("frame_time_negative.bvh"), Result::InvalidData, {"line 18", "Frame Time -0.0333333 is not"});
}

TEST_CASE("BVH bad: Frame Time NaN", "[io][bvh]") {
    expectFailure(bad("frame_time_nan.bvh"), Result::InvalidData, {"line 18", "Frame Time nan is not"});
}

TEST_CASE("BVH bad: a NaN motion value", "[io][bvh]") {
    expectFailure(bad("nan_value.bvh"), Result::InvalidData, {"line 20", "frame 2 value 5 (nan) is not finite"});
}

TEST_CASE("BVH bad: an infinite motion value", "[io][bvh]") {
    expectFailure(bad("inf_value.bvh"), Result::InvalidData, {"line 19", "frame 1 value 8 (inf) is not finite"});
}

TEST_CASE("BVH bad: a NaN OFFSET", "[io][bvh]") {
    expectFailure(bad("nan_offset.bvh"), Result::InvalidData, {"line 8", "OFFSET of joint 'Spine' is not finite"});
}

TEST_CASE("BVH bad: one '}' too many", "[io][bvh]") {
    expectFailure(bad("extra_close_brace.bvh"), Result::InvalidFormat, {"line 16", "unbalanced braces"});
}

TEST_CASE("BVH bad: a '}' missing before MOTION", "[io][bvh]") {
    expectFailure(bad("missing_close_brace.bvh"), Result::InvalidFormat, {"line 15", "MOTION inside joint 'Hips'",
                                                                          "unbalanced braces"});
}

TEST_CASE("BVH bad: a file cut inside the hierarchy", "[io][bvh]") {
    expectFailure(bad("truncated.bvh"), Result::InvalidFormat, {"OFFSET of an End Site of joint 'Spine' needs 3 numbers",
                                                                "the end of the file"});
}

TEST_CASE("BVH bad: not a BVH file at all", "[io][bvh]") {
    expectFailure(bad("not_bvh.bvh"), Result::InvalidFormat, {"line 1", "expected 'HIERARCHY'"});
}

TEST_CASE("BVH bad: missing file, directory, empty file, null path", "[io][bvh]") {
    expectFailure(bad("no_such_file.bvh"), Result::FileNotFound, {"no such file"});
    expectFailure(test::dataPath("bad"), Result::FileNotFound, {"is a directory"});
    TempFile empty("empty.bvh");
    empty.write("");
    expectFailure(empty.path, Result::InvalidFormat, {"the file is empty"});
    Asset a;
    test::CapturedLog log;
    CHECK(importBvh(nullptr, ImportOptions{}, log.logger(), a) == Result::InvalidArgument);
    CHECK(log.contains("a file path is required"));
}

TEST_CASE("BVH bad: a huge frame count with little data fails without allocating for it", "[io][bvh]") {
    TempFile f("huge_frames.bvh");
    std::ifstream in(test::dataPath("bvh/tiny.bvh"), std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t at = text.find("Frames: 2");
    REQUIRE(at != std::string::npos);
    // Within limits.max_clip_keys: the values grow with the lines actually present.
    f.write(std::string(text).replace(at, 9, "Frames: 100000"));
    expectFailure(f.path, Result::InvalidFormat, {"ends after 2 of 100000 frames"});
    // Past it: refused before any frame is read.
    f.write(std::string(text).replace(at, 9, "Frames: 2000000000"));
    expectFailure(f.path, Result::LimitExceeded, {"2000000000 frames", "limits.max_clip_keys"});
    f.write(std::string(text).replace(at, 9, "Frames: 99999999999"));
    expectFailure(f.path, Result::Unsupported, {"line 17", "99999999999 frames"});
}

TEST_CASE("BVH: a very deep hierarchy imports without recursion", "[io][bvh]") {
    TempFile f("deep.bvh");
    f.write(deepHierarchy(20000, true));
    Asset a;
    test::CapturedLog log;
    REQUIRE(importBvh(f.path.c_str(), ImportOptions{}, log.logger(), a) == Result::Ok);
    CHECK(a.skeleton.jointCount() == 20000);
    CHECK(a.skeleton.parents[19999] == 19998);
}

TEST_CASE("BVH bad: an absurdly deep hierarchy is refused at the joint limit", "[io][bvh]") {
    TempFile f("deeper.bvh");
    f.write(deepHierarchy(100000, false));
    expectFailure(f.path, Result::Unsupported, {"more than 65535 joints", "line 262142"});
}

TEST_CASE("BVH bad: more than 65535 joints is unsupported; 65535 is fine", "[io][bvh]") {
    TempFile f("wide.bvh");
    f.write(wideHierarchy(65535));  // 65536 joints
    expectFailure(f.path, Result::Unsupported, {"more than 65535 joints"});
    f.write(wideHierarchy(65534));  // exactly 65535
    Asset a;
    test::CapturedLog log;
    REQUIRE(importBvh(f.path.c_str(), ImportOptions{}, log.logger(), a) == Result::Ok);
    CHECK(a.skeleton.jointCount() == 65535);
    CHECK(a.clips[0].key(0, 65534, 65535).translation == Vec3(1, 0, 0));
}

TEST_CASE("BVH: text after the last frame is ignored with a warning", "[io][bvh]") {
    TempFile f("extra_lines.bvh");
    std::ifstream in(test::dataPath("bvh/tiny.bvh"), std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    f.write(text + "1 2 3 4 5 6 7 8 9\n");
    Asset a;
    test::CapturedLog log;
    REQUIRE(importBvh(f.path.c_str(), ImportOptions{}, log.logger(), a) == Result::Ok);
    CHECK(log.count(LogLevel::Warning) == 1);
    CHECK(log.contains("line 21: ignoring text after the last of 2 frames"));
    CHECK(a.clips[0].key_count == 2);
}
