// The reference pose path: sampleClip (keys, interpolation, loop, clamp) and linear blend skinning.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "mlod/core/pose.hpp"
#include "support/generated_rigs.hpp"
#include "support/signed_zero_values.hpp"

using namespace mlod;

namespace {

bool same(const Transform& a, const Transform& b) {
    return a.translation == b.translation && a.rotation == b.rotation && a.scale == b.scale;
}

// A 2-joint clip with 4 keys at 10 Hz starting at t = 0.
Clip twoJointClip() {
    Clip c;
    c.sample_rate = 10.0f;
    c.key_count = 4;
    c.duration = 0.3f;
    for (uint32_t k = 0; k < 4; ++k) {
        for (uint32_t j = 0; j < 2; ++j) {
            Transform t;
            t.translation = Vec3(static_cast<float>(k), static_cast<float>(j), 0.0f);
            t.rotation = glm::angleAxis(0.4f * static_cast<float>(k) + static_cast<float>(j), Vec3(0, 0, 1));
            t.scale = Vec3(1.0f + static_cast<float>(k));
            c.keys.push_back(t);
        }
    }
    return c;
}

}  // namespace

TEST_CASE("sampleClip returns the keys exactly at key times", "[core][pose]") {
    Asset biped;
    test::makeBiped(biped);
    const Clip& clip = biped.clips[0];
    const uint32_t n = biped.skeleton.jointCount();
    std::vector<Transform> out(n);
    for (uint32_t k = 0; k < clip.key_count; ++k) {
        for (bool loop : {false, true}) {
            sampleClip(clip, n, clip.keyTime(k), loop, out.data());
            if (loop && k == clip.key_count - 1) continue;  // the end of a loop is its start (below)
            uint32_t mismatches = 0;
            for (uint32_t j = 0; j < n; ++j) mismatches += !same(out[j], clip.key(k, j, n));
            INFO("key " << k << " loop " << loop);
            CHECK(mismatches == 0);
        }
    }
    // A clip whose keys start later (glTF allows it): the key times are still exact.
    Clip late = twoJointClip();
    late.first_key_time = 0.7f;
    late.duration = 1.0f;
    std::vector<Transform> two(2);
    for (uint32_t k = 0; k < late.key_count; ++k) {
        sampleClip(late, 2, late.keyTime(k), false, two.data());
        CHECK(same(two[1], late.key(k, 1, 2)));
    }
    sampleClip(late, 2, 0.2f, false, two.data());  // before the first key: hold it
    CHECK(same(two[0], late.key(0, 0, 2)));
}

TEST_CASE("sampleClip interpolates between keys", "[core][pose]") {
    const Clip c = twoJointClip();
    std::vector<Transform> out(2);
    sampleClip(c, 2, 0.125f, false, out.data());  // a quarter of the way from key 1 to key 2
    CHECK(out[0].translation.x == Approx(1.25f));
    CHECK(out[1].translation.y == Approx(1.0f));
    CHECK(out[0].scale.x == Approx(2.25f));
    const Quat expected = glm::angleAxis(0.4f + 0.25f * 0.4f, Vec3(0, 0, 1));
    CHECK(std::fabs(glm::dot(out[0].rotation, expected)) == Approx(1.0f).margin(1e-6));
    CHECK(glm::length(out[0].rotation) == Approx(1.0f).margin(1e-6));

    // Slerp takes the short way even when the stored quaternions have opposite signs.
    Clip flip = twoJointClip();
    flip.keys[2].rotation = -flip.keys[2].rotation;  // key 1, joint 0: the same rotation
    sampleClip(flip, 2, 0.125f, false, out.data());
    CHECK(std::fabs(glm::dot(out[0].rotation, expected)) == Approx(1.0f).margin(1e-6));
}

TEST_CASE("sampleClip clamps without loop and wraps with loop", "[core][pose]") {
    const Clip c = twoJointClip();
    std::vector<Transform> out(2), reference(2);
    sampleClip(c, 2, -1.0f, false, out.data());
    CHECK(same(out[0], c.key(0, 0, 2)));
    sampleClip(c, 2, 5.0f, false, out.data());
    CHECK(same(out[1], c.key(3, 1, 2)));
    sampleClip(c, 2, 0.3f, false, out.data());
    CHECK(same(out[1], c.key(3, 1, 2)));

    // Looping wraps into [0, duration): t = duration plays the first key, t + duration plays t.
    sampleClip(c, 2, 0.3f, true, out.data());
    CHECK(same(out[0], c.key(0, 0, 2)));
    sampleClip(c, 2, 0.2999f, true, out.data());
    CHECK(out[0].translation.x == Approx(2.999f).margin(1e-3));
    sampleClip(c, 2, 0.05f, false, reference.data());
    for (float t : {0.35f, 0.65f, -0.25f, -0.55f}) {
        INFO("t " << t);
        sampleClip(c, 2, t, true, out.data());
        CHECK(out[0].translation.x == Approx(reference[0].translation.x).margin(1e-4));
        CHECK(std::fabs(glm::dot(out[1].rotation, reference[1].rotation)) == Approx(1.0f).margin(1e-6));
    }
    // A NaN time holds the first key instead of producing NaN.
    sampleClip(c, 2, std::nanf(""), true, out.data());
    CHECK(same(out[0], c.key(0, 0, 2)));
}

TEST_CASE("skinMesh of a two-joint case matches a hand computation", "[core][pose]") {
    // Joint 0 at the origin, joint 1 at (1, 0, 0) under it. One vertex at (1.5, 0, 0) weighted
    // 0.75 to joint 1 and 0.25 to joint 0, with normal +Y.
    Asset a;
    Transform root, child;
    child.translation = Vec3(1, 0, 0);
    a.skeleton.addJoint("root", kNoParent, root, Mat4(1.0f));
    a.skeleton.addJoint("child", 0, child, glm::inverse(toMatrix(child)));
    a.mesh.resizeVertices(1, true, false);
    a.mesh.positions[0] = Vec3(1.5f, 0.0f, 0.0f);
    a.mesh.normals[0] = Vec3(0, 1, 0);
    a.mesh.joints[0] = 1;
    a.mesh.weights[0] = 0.75f;
    a.mesh.joints[1] = 0;
    a.mesh.weights[1] = 0.25f;

    // Pose: the root moves up by 2, the child turns 90 degrees about Z.
    Transform locals[2] = {root, child};
    locals[0].translation = Vec3(0, 2, 0);
    locals[1].rotation = glm::angleAxis(kPi / 2, Vec3(0, 0, 1));
    Mat4 model[2], palette[2];
    localToModel(a.skeleton, locals, model);
    skinningPalette(a.skeleton, model, palette);
    Vec3 position, normal;
    skinMesh(a.mesh, palette, &position, &normal);

    // By hand: joint 1 moves the vertex to (1, 2, 0) + Rz90 (0.5, 0, 0) = (1, 2.5, 0);
    // joint 0 only translates it to (1.5, 2, 0). Blend: 0.75 (1, 2.5) + 0.25 (1.5, 2) = (1.125, 2.375).
    CHECK(position.x == Approx(1.125f));
    CHECK(position.y == Approx(2.375f));
    CHECK(position.z == Approx(0.0f).margin(1e-6));
    // Normals: 0.75 Rz90 (0,1,0) + 0.25 (0,1,0) = (-0.75, 0.25, 0), renormalized.
    const Vec3 n = glm::normalize(Vec3(-0.75f, 0.25f, 0.0f));
    CHECK(glm::length(normal - n) < 1e-5f);

    // At the bind pose the palette is the identity and nothing moves.
    const Transform bind[2] = {root, child};
    localToModel(a.skeleton, bind, model);
    skinningPalette(a.skeleton, model, palette);
    skinMesh(a.mesh, palette, &position, nullptr);
    CHECK(glm::length(position - Vec3(1.5f, 0.0f, 0.0f)) < 1e-6f);
}

TEST_CASE("skinVertex: a normal the blend collapses to zero length keeps its bind direction", "[core][pose]") {
    // Two joints whose palettes cancel on the normal: half the identity, half a mirror.
    SkinnedMesh mesh;
    mesh.resizeVertices(1, true, false);
    mesh.positions[0] = Vec3(1.0f, 2.0f, 3.0f);
    mesh.normals[0] = Vec3(0.0f, 0.0f, 1.0f);
    mesh.joints[0] = 0;
    mesh.weights[0] = 0.5f;
    mesh.joints[1] = 1;
    mesh.weights[1] = 0.5f;
    Mat4 mirror(-1.0f);
    mirror[3][3] = 1.0f;
    const Mat4 palette[2] = {Mat4(1.0f), mirror};
    Vec3 position, normal;
    skinVertex(mesh, 0, palette, &position, &normal);
    CHECK(position == Vec3(0.0f));
    CHECK(normal == mesh.normals[0]);
    // skinMesh is skinVertex (unit normals) over every vertex.
    Vec3 p2, n2;
    skinMesh(mesh, palette, &p2, &n2);
    CHECK(p2 == position);
    CHECK(n2 == normal);
    // Blended (not unit) normals are the blend itself: here zero.
    skinVertex(mesh, 0, palette, &position, &normal, false);
    CHECK(normal == Vec3(0.0f));
}

TEST_CASE("clipSamplePoint snaps key times and splits the rest", "[core][pose]") {
    Clip c = twoJointClip();
    c.sample_rate = 30.0f;  // k / 30 * 30 is not k in float for every k
    c.key_count = 400;
    c.duration = 399.0f / 30.0f;
    for (uint32_t k = 0; k < c.key_count; ++k) {
        const ClipSamplePoint p = clipSamplePoint(c, c.keyTime(k), false);
        CHECK(p.k0 == k);
        CHECK(p.f == 0.0f);
    }
    const ClipSamplePoint mid = clipSamplePoint(c, 10.5f / 30.0f, false);
    CHECK(mid.k0 == 10);
    CHECK(mid.f == Approx(0.5f).margin(1e-4));
    CHECK(clipSamplePoint(c, 1e9f, false).k0 == 399);
    CHECK(clipSamplePoint(c, -3.0f, false).k0 == 0);
    CHECK(clipSamplePoint(c, c.duration, true).k0 == 0);
}

TEST_CASE("mul4 and skinningPalette are glm's product bit for bit, signed zeros included", "[core][pose]") {
    test::SignedZeroValues values;  // signed zeros: a reordered or fused sum changes some bits
    values.state = 12345u;
    auto next = [&values]() { return values.next(); };
    Skeleton s;
    std::vector<Mat4> model;
    for (uint32_t j = 0; j < 64; ++j) {
        Mat4 a, b;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) a[c][r] = next(), b[c][r] = next();
        if (j % 2) a[0][3] = -0.0f, a[1][3] = 0.0f, a[2][3] = -0.0f, a[3][3] = 1.0f;  // affine, as model matrices are
        s.addJoint("j", j == 0 ? -1 : 0, Transform{}, b);
        model.push_back(a);
        const Mat4 want = a * b;
        const Mat4 got = mul4(a, b);
        CHECK(std::memcmp(&want, &got, sizeof(Mat4)) == 0);
    }
    std::vector<Mat4> palette(64);
    skinningPalette(s, model.data(), palette.data());
    for (uint32_t j = 0; j < 64; ++j) {
        const Mat4 want = model[j] * s.inverse_bind[j];
        CHECK(std::memcmp(&want, &palette[j], sizeof(Mat4)) == 0);
    }
}
