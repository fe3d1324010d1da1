// BVH import of valid files: the bundled CMU captures and the tiny generated file.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "mlod/core/pose.hpp"
#include "mlod/io/import.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

using Mat4d = std::array<std::array<double, 4>, 4>;  // row-major, column vectors

Mat4d identity4() {
    Mat4d m{};
    for (int i = 0; i < 4; ++i) m[i][i] = 1.0;
    return m;
}

Mat4d multiply(const Mat4d& a, const Mat4d& b) {
    Mat4d c{};
    for (int r = 0; r < 4; ++r)
        for (int k = 0; k < 4; ++k)
            for (int col = 0; col < 4; ++col) c[r][col] += a[r][k] * b[k][col];
    return c;
}

// The textbook rotation matrices, in double, written out by hand.
Mat4d axisMatrix(char axis, double degrees) {
    const double a = degrees * 3.14159265358979323846 / 180.0, c = std::cos(a), s = std::sin(a);
    Mat4d m = identity4();
    if (axis == 'X') { m[1][1] = c; m[1][2] = -s; m[2][1] = s; m[2][2] = c; }
    if (axis == 'Y') { m[0][0] = c; m[0][2] = s; m[2][0] = -s; m[2][2] = c; }
    if (axis == 'Z') { m[0][0] = c; m[0][1] = -s; m[1][0] = s; m[1][1] = c; }
    return m;
}

// An independent, deliberately simple reading of a BVH file: iostream tokens, double math,
// frame 0 only. World position of every joint at frame 0, by joint name.
std::map<std::string, std::array<double, 3>> referenceFrame0Positions(const std::string& path) {
    std::ifstream file(path);
    std::stringstream in;
    in << file.rdbuf();
    struct RefJoint { std::string name; int parent; double offset[3]; std::vector<std::string> channels; };
    std::vector<RefJoint> joints;
    std::vector<int> stack;  // open joints; -1 for an End Site
    std::string tok;
    int last = -1;
    while (in >> tok && tok != "MOTION") {
        if (tok == "ROOT" || tok == "JOINT") {
            RefJoint j;
            in >> j.name;
            j.parent = stack.empty() ? -1 : stack.back();
            joints.push_back(j);
            last = static_cast<int>(joints.size()) - 1;
        } else if (tok == "End") {
            in >> tok;
            last = -1;
        } else if (tok == "{") {
            stack.push_back(last);
        } else if (tok == "}") {
            stack.pop_back();
        } else if (tok == "OFFSET") {
            double o[3];
            in >> o[0] >> o[1] >> o[2];
            if (!stack.empty() && stack.back() >= 0) std::copy(o, o + 3, joints[stack.back()].offset);
        } else if (tok == "CHANNELS") {
            int n;
            in >> n;
            for (int i = 0; i < n; ++i) {
                in >> tok;
                joints[stack.back()].channels.push_back(tok);
            }
        }
    }
    in >> tok >> tok >> tok >> tok >> tok;  // Frames: N Frame Time: dt
    std::vector<Mat4d> world(joints.size());
    std::map<std::string, std::array<double, 3>> out;
    for (size_t j = 0; j < joints.size(); ++j) {
        Mat4d local = identity4();
        double t[3] = {joints[j].offset[0], joints[j].offset[1], joints[j].offset[2]};
        Mat4d rotation = identity4();
        for (const std::string& c : joints[j].channels) {
            double v;
            in >> v;
            if (c[1] == 'p') t[c[0] - 'X'] = v;  // position channels replace the offset
            else rotation = multiply(rotation, axisMatrix(c[0], v));
        }
        local = rotation;
        for (int r = 0; r < 3; ++r) local[r][3] = t[r];
        world[j] = joints[j].parent < 0 ? local : multiply(world[joints[j].parent], local);
        out[joints[j].name] = {world[j][0][3], world[j][1][3], world[j][2][3]};
    }
    return out;
}

int32_t findJoint(const Skeleton& s, const char* name) {
    for (uint32_t j = 0; j < s.jointCount(); ++j)
        if (s.names[j] == name) return static_cast<int32_t>(j);
    return -1;
}

// Largest difference between the rotation of `q` and the matrix `m` (upper 3x3).
double rotationError(const Quat& q, const Mat4d& m) {
    const glm::mat3 r = glm::mat3_cast(q);
    double worst = 0.0;
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) worst = std::max(worst, std::fabs(r[col][row] - m[row][col]));
    return worst;
}

struct BundledCase {
    const char* file;
    const char* stem;
    uint32_t frames;
};

}  // namespace

TEST_CASE("BVH: the bundled CMU captures import with their counts", "[io][bvh]") {
    for (const BundledCase& c : {BundledCase{"131_01.bvh", "131_01", 994}, BundledCase{"131_02.bvh", "131_02", 1247},
                                 BundledCase{"01_03.bvh", "01_03", 4511}}) {
        INFO(c.file);
        const std::string path = test::assetPath(std::string("mocap-cmu-bvh/") + c.file);
        Asset a;
        test::CapturedLog log;
        REQUIRE(importBvh(path.c_str(), ImportOptions{}, log.logger(), a) == Result::Ok);
        CHECK(log.count(LogLevel::Error) == 0);
        CHECK(log.count(LogLevel::Warning) == 0);
        CHECK(log.contains("31 joints, 7 end sites"));
        CHECK(validateAsset(a, path.c_str(), log.logger()) == Result::Ok);

        const Skeleton& s = a.skeleton;
        CHECK(s.jointCount() == 31);
        CHECK(s.names[0] == "Hips");
        CHECK(s.parents[0] == kNoParent);
        for (uint32_t j = 1; j < s.jointCount(); ++j) CHECK(s.parents[j] >= 0);
        CHECK_FALSE(a.hasMesh());
        CHECK(a.source_path == path.c_str());

        REQUIRE(a.clips.size() == 1);
        const Clip& clip = a.clips[0];
        CHECK(clip.name == c.stem);
        CHECK(clip.key_count == c.frames);
        CHECK(clip.sample_rate == Approx(120.0f).epsilon(1e-4));
        CHECK(clip.first_key_time == 0.0f);
        CHECK(clip.duration == Approx((c.frames - 1) * 0.0083333).epsilon(1e-5));
        CHECK(clip.keys.size() == static_cast<size_t>(c.frames) * 31);
        size_t non_finite = 0;
        for (const Transform& t : clip.keys) non_finite += !isFinite(t);
        CHECK(non_finite == 0);

        // Bind pose: OFFSET translations, identity rotations, inverse binds that undo the model matrices.
        std::vector<Mat4> model(31);
        bindModelMatrices(s, model.data());
        for (uint32_t j = 0; j < 31; ++j) {
            CHECK(s.bind_local[j].rotation == Quat(1, 0, 0, 0));
            CHECK(s.bind_local[j].scale == Vec3(1.0f));
            const Mat4 product = s.inverse_bind[j] * model[j];
            for (int col = 0; col < 4; ++col)
                for (int row = 0; row < 4; ++row) CHECK(product[col][row] == Approx(col == row ? 1.0f : 0.0f).margin(1e-5));
        }
    }
}

TEST_CASE("BVH: 131_01 mixes rotation orders per joint (ZYX legs, ZXY arms)", "[io][bvh]") {
    const std::string path = test::assetPath("mocap-cmu-bvh/131_01.bvh");
    Asset a;
    test::CapturedLog log;
    REQUIRE(importBvh(path.c_str(), ImportOptions{}, log.logger(), a) == Result::Ok);
    const Skeleton& s = a.skeleton;
    const Clip& clip = a.clips[0];
    const uint32_t n = s.jointCount();

    // Frame 0 values copied from the file; the expected rotations multiply the textbook matrices by hand.
    const int32_t shoulder = findJoint(s, "LeftShoulder");  // CHANNELS 3 Zrotation Xrotation Yrotation
    REQUIRE(shoulder >= 0);
    const Mat4d zxy = multiply(multiply(axisMatrix('Z', 12.313), axisMatrix('X', 8.9283)), axisMatrix('Y', -72.4255));
    CHECK(rotationError(clip.key(0, shoulder, n).rotation, zxy) < 1e-5);
    // The same angles in the other order give a clearly different rotation, so the order is really read.
    const Mat4d zyx_wrong = multiply(multiply(axisMatrix('Z', 12.313), axisMatrix('Y', 8.9283)), axisMatrix('X', -72.4255));
    CHECK(rotationError(clip.key(0, shoulder, n).rotation, zyx_wrong) > 0.1);

    const int32_t hip = findJoint(s, "LeftHip");  // CHANNELS 3 Zrotation Yrotation Xrotation
    REQUIRE(hip >= 0);
    const Mat4d zyx = multiply(multiply(axisMatrix('Z', -5.9433), axisMatrix('Y', -1.1854)), axisMatrix('X', -30.3108));
    CHECK(rotationError(clip.key(0, hip, n).rotation, zyx) < 1e-5);
    CHECK(clip.key(0, hip, n).translation == s.bind_local[hip].translation);  // no position channels: OFFSET

    // The root: 6 channels, positions first, then Z Y X.
    const Transform& root = clip.key(0, 0, n);
    CHECK(root.translation.x == Approx(5.2300f));
    CHECK(root.translation.y == Approx(16.9002f));
    CHECK(root.translation.z == Approx(-33.8986f));
    const Mat4d root_rotation =
        multiply(multiply(axisMatrix('Z', -5.4029), axisMatrix('Y', 9.8098)), axisMatrix('X', 10.4956));
    CHECK(rotationError(root.rotation, root_rotation) < 1e-5);
}

TEST_CASE("BVH: model-space positions at frame 0 match an independent reading", "[io][bvh]") {
    for (const char* file : {"131_01.bvh", "131_02.bvh", "01_03.bvh"}) {
        INFO(file);
        const std::string path = test::assetPath(std::string("mocap-cmu-bvh/") + file);
        Asset a;
        test::CapturedLog log;
        REQUIRE(importBvh(path.c_str(), ImportOptions{}, log.logger(), a) == Result::Ok);
        const uint32_t n = a.skeleton.jointCount();
        std::vector<Mat4> model(n);
        localToModel(a.skeleton, &a.clips[0].keys[0], model.data());
        const auto reference = referenceFrame0Positions(path);
        REQUIRE(reference.size() == n);
        int checked = 0;
        for (const char* name : {"Hips", "LeftToe", "LeftToeBase", "Head", "LeftWrist", "LeftHand", "RightWrist",
                                 "RightHand", "LThumb", "RFingers", "RightToe", "RightToeBase"}) {
            const int32_t j = findJoint(a.skeleton, name);
            if (j < 0) continue;  // the two CMU skeletons name the toes and wrists differently
            ++checked;
            INFO(name);
            const auto& r = reference.at(name);
            const Vec3 p(model[j][3]);
            CHECK(p.x == Approx(r[0]).margin(1e-3));
            CHECK(p.y == Approx(r[1]).margin(1e-3));
            CHECK(p.z == Approx(r[2]).margin(1e-3));
        }
        CHECK(checked >= 8);
        // And all of them, so no joint is skipped silently.
        double worst = 0.0;
        for (uint32_t j = 0; j < n; ++j) {
            const auto& r = reference.at(a.skeleton.names[j].c_str());
            const Vec3 p(model[j][3]);
            worst = std::max({worst, std::fabs(p.x - r[0]), std::fabs(p.y - r[1]), std::fabs(p.z - r[2])});
        }
        CHECK(worst < 1e-3);
    }
}

TEST_CASE("BVH: the tiny file gives exactly its channel values", "[io][bvh]") {
    const std::string path = test::dataPath("bvh/tiny.bvh");
    Asset a;
    test::CapturedLog log;
    REQUIRE(importBvh(path.c_str(), ImportOptions{}, log.logger(), a) == Result::Ok);
    CHECK(log.contains("2 joints, 1 end sites, 2 frames"));
    const Skeleton& s = a.skeleton;
    REQUIRE(s.jointCount() == 2);
    CHECK(s.names[1] == "Spine");
    CHECK(s.parents[1] == 0);
    CHECK(s.bind_local[1].translation == Vec3(0, 1, 0));
    CHECK(s.inverse_bind[1][3] == Vec4(0, -1, 0, 1));
    const Clip& c = a.clips[0];
    CHECK(c.name == "tiny");
    CHECK(c.key_count == 2);
    CHECK(c.sample_rate == Approx(30.0f).epsilon(1e-5));
    CHECK(c.duration == Approx(0.0333333f));
    // Frame 1: "0.5 1 0 11 21 31 6 7 8": root translation, root Z Y X, spine Z X Y.
    CHECK(c.key(1, 0, 2).translation == Vec3(0.5f, 1.0f, 0.0f));
    const Quat root = glm::angleAxis(glm::radians(11.0f), Vec3(0, 0, 1)) * glm::angleAxis(glm::radians(21.0f), Vec3(0, 1, 0)) *
                      glm::angleAxis(glm::radians(31.0f), Vec3(1, 0, 0));
    CHECK(std::fabs(glm::dot(c.key(1, 0, 2).rotation, root)) == Approx(1.0f).margin(1e-6));
    const Quat spine = glm::angleAxis(glm::radians(6.0f), Vec3(0, 0, 1)) * glm::angleAxis(glm::radians(7.0f), Vec3(1, 0, 0)) *
                       glm::angleAxis(glm::radians(8.0f), Vec3(0, 1, 0));
    CHECK(std::fabs(glm::dot(c.key(1, 1, 2).rotation, spine)) == Approx(1.0f).margin(1e-6));
    CHECK(c.key(1, 1, 2).translation == Vec3(0, 1, 0));
}

TEST_CASE("BVH: CRLF, trailing spaces and blank lines read the same as the plain file", "[io][bvh]") {
    Asset plain, crlf;
    test::CapturedLog log;
    REQUIRE(importBvh(test::dataPath("bvh/tiny.bvh").c_str(), ImportOptions{}, log.logger(), plain) == Result::Ok);
    REQUIRE(importBvh(test::dataPath("bvh/tiny_crlf_trailing_spaces.bvh").c_str(), ImportOptions{}, log.logger(), crlf) ==
            Result::Ok);
    REQUIRE(plain.clips[0].keys.size() == crlf.clips[0].keys.size());
    for (size_t i = 0; i < plain.clips[0].keys.size(); ++i) {
        CHECK(plain.clips[0].keys[i].translation == crlf.clips[0].keys[i].translation);
        CHECK(plain.clips[0].keys[i].rotation == crlf.clips[0].keys[i].rotation);
    }
    CHECK(crlf.skeleton.names[1] == "Spine");  // no '\r' left in names
    CHECK(crlf.clips[0].name == "tiny_crlf_trailing_spaces");
}

TEST_CASE("BVH: importing is deterministic and replaces the previous content", "[io][bvh]") {
    const std::string path = test::assetPath("mocap-cmu-bvh/131_02.bvh");
    Asset a, b;
    test::CapturedLog log;
    REQUIRE(importBvh(test::dataPath("bvh/tiny.bvh").c_str(), ImportOptions{}, log.logger(), b) == Result::Ok);
    REQUIRE(importBvh(path.c_str(), ImportOptions{}, log.logger(), a) == Result::Ok);
    REQUIRE(importBvh(path.c_str(), ImportOptions{}, log.logger(), b) == Result::Ok);
    CHECK(b.skeleton.jointCount() == 31);
    CHECK(b.clips.size() == 1);
    REQUIRE(a.clips[0].keys.size() == b.clips[0].keys.size());
    bool same = true;
    for (size_t i = 0; i < a.clips[0].keys.size(); ++i)
        same = same && a.clips[0].keys[i].rotation == b.clips[0].keys[i].rotation &&
               a.clips[0].keys[i].translation == b.clips[0].keys[i].translation;
    CHECK(same);
}
