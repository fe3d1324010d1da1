// Transform <-> matrix round trips, and the continuous XYZ Euler angles.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "mlod/core/euler.hpp"
#include "mlod/core/model.hpp"

using namespace mlod;

namespace {

float matrixDifference(const Mat4& a, const Mat4& b) {
    float worst = 0.0f;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) worst = std::max(worst, std::fabs(a[c][r] - b[c][r]));
    return worst;
}

// Same rotation (q and -q are one rotation).
float rotationDifference(const Quat& a, const Quat& b) { return 1.0f - std::fabs(glm::dot(glm::normalize(a), glm::normalize(b))); }

// A deterministic spread of rotations, including the axes and half turns.
std::vector<Quat> sampleRotations() {
    std::vector<Quat> out = {Quat(1, 0, 0, 0), glm::angleAxis(kPi, Vec3(1, 0, 0)), glm::angleAxis(kPi, Vec3(0, 1, 0)),
                             glm::angleAxis(kPi, Vec3(0, 0, 1)), glm::angleAxis(-kPi / 2, Vec3(0, 0, 1))};
    uint32_t state = 12345;
    const auto next = [&state] {
        state = state * 1664525u + 1013904223u;
        return static_cast<float>(state >> 8) / static_cast<float>(1u << 24) * 2.0f - 1.0f;
    };
    for (int i = 0; i < 200; ++i) out.push_back(glm::normalize(Quat(next(), next(), next(), next())));
    return out;
}

}  // namespace

TEST_CASE("toMatrix and fromMatrix round trip", "[core][math]") {
    for (const Quat& q : sampleRotations()) {
        for (const Vec3& scale : {Vec3(1.0f), Vec3(2.0f, 0.5f, 3.0f), Vec3(0.01f)}) {
            Transform t;
            t.translation = Vec3(1.5f, -2.0f, 0.25f);
            t.rotation = q;
            t.scale = scale;
            const Transform back = fromMatrix(toMatrix(t));
            CHECK(glm::length(back.translation - t.translation) < 1e-6f);
            CHECK(glm::length(back.scale - t.scale) < 1e-5f * glm::length(scale) + 1e-6f);
            CHECK(rotationDifference(back.rotation, t.rotation) < 1e-6f);
            CHECK(std::fabs(glm::length(back.rotation) - 1.0f) < 1e-6f);
        }
    }
    // toMatrix applies scale, then rotation, then translation.
    Transform t;
    t.translation = Vec3(10, 0, 0);
    t.rotation = glm::angleAxis(kPi / 2, Vec3(0, 0, 1));
    t.scale = Vec3(2, 1, 1);
    const Vec3 p = Vec3(toMatrix(t) * Vec4(1, 0, 0, 1));
    CHECK(glm::length(p - Vec3(10, 2, 0)) < 1e-6f);
}

TEST_CASE("fromMatrix keeps mirrored bases and zero scales reproducible", "[core][math]") {
    for (const Quat& q : sampleRotations()) {
        for (const Vec3& scale : {Vec3(-1.0f, 1.0f, 1.0f), Vec3(1.0f, -2.0f, 1.0f), Vec3(-1.0f), Vec3(0.0f, 1.0f, 2.0f),
                                  Vec3(1.0f, 0.0f, 1.0f), Vec3(3.0f, 1.0f, 0.0f)}) {
            Transform t;
            t.translation = Vec3(0.0f, 1.0f, -4.0f);
            t.rotation = q;
            t.scale = scale;
            const Mat4 m = toMatrix(t);
            const Transform back = fromMatrix(m);
            INFO("scale " << scale.x << " " << scale.y << " " << scale.z);
            CHECK(matrixDifference(toMatrix(back), m) < 1e-5f);
            CHECK(std::fabs(glm::length(back.rotation) - 1.0f) < 1e-5f);
            if (scale.x == 0.0f || scale.y == 0.0f || scale.z == 0.0f)  // one axis flattened: the rotation survives
                CHECK(rotationDifference(back.rotation, t.rotation) < 1e-5f);
        }
    }
}

TEST_CASE("eulerXYZ round trips through quatFromEulerXYZ", "[core][euler]") {
    for (const Quat& q : sampleRotations()) {
        const Vec3 e = eulerXYZ(q);
        CHECK(e.x > -kPi - 1e-6f);
        CHECK(e.x <= kPi + 1e-6f);
        CHECK(std::fabs(e.y) <= kPi / 2 + 1e-6f);
        CHECK(rotationDifference(quatFromEulerXYZ(e), q) < 1e-6f);
    }
    // Known angles come back as themselves (q = Rx * Ry * Rz).
    const Vec3 angles(0.3f, -0.7f, 1.2f);
    const Vec3 back = eulerXYZ(quatFromEulerXYZ(angles));
    CHECK(glm::length(back - angles) < 1e-5f);
    const Quat by_hand = glm::angleAxis(0.3f, Vec3(1, 0, 0)) * glm::angleAxis(-0.7f, Vec3(0, 1, 0)) *
                         glm::angleAxis(1.2f, Vec3(0, 0, 1));
    CHECK(rotationDifference(quatFromEulerXYZ(angles), by_hand) < 1e-7f);
}

TEST_CASE("eulerXYZ at gimbal lock still reproduces the rotation", "[core][euler]") {
    for (float y : {kPi / 2, -kPi / 2}) {
        for (float x : {0.0f, 0.4f, -2.0f, 3.0f}) {
            for (float z : {0.0f, 0.9f, -1.3f}) {
                const Quat q = quatFromEulerXYZ(Vec3(x, y, z));
                const Vec3 e = eulerXYZ(q);
                INFO(x << " " << y << " " << z << " -> " << e.x << " " << e.y << " " << e.z);
                CHECK(std::fabs(std::fabs(e.y) - kPi / 2) < 2e-3f);
                CHECK(rotationDifference(quatFromEulerXYZ(e), q) < 1e-5f);
                CHECK(e.z == 0.0f);  // the whole twist goes on x
            }
        }
    }
}

TEST_CASE("eulerXYZNear unwraps a spin through +-pi", "[core][euler]") {
    // A steady spin about each axis, 2.5 turns: the angle grows smoothly past pi and 2 pi.
    for (int axis = 0; axis < 3; ++axis) {
        if (axis == 1) continue;  // y is handled by the branch test below
        Vec3 previous(0.0f);
        const int steps = 500;
        for (int i = 1; i <= steps; ++i) {
            const float angle = 5.0f * kPi * static_cast<float>(i) / steps;
            Vec3 a(0.0f);
            a[axis] = angle;
            const Vec3 e = eulerXYZNear(quatFromEulerXYZ(a), previous);
            CHECK(std::fabs(e[axis] - angle) < 1e-3f);
            CHECK(glm::length(e - previous) < 0.05f);  // no jump between neighbouring frames
            previous = e;
        }
    }
}

TEST_CASE("eulerXYZNear follows a swing through y = pi/2 onto the other branch", "[core][euler]") {
    // Ry(t) past pi/2 decomposes as (pi, pi - t, pi) in the principal branch; near the previous
    // frame it must stay (0, t, 0) so the swing reads as continuous.
    Vec3 previous(0.0f, 0.0f, 0.0f);
    float total = 0.0f;
    for (int i = 1; i <= 300; ++i) {
        const float t = 1.5f * kPi * static_cast<float>(i) / 300.0f;
        const Quat q = glm::angleAxis(t, Vec3(0, 1, 0));
        const Vec3 e = eulerXYZNear(q, previous);
        CHECK(rotationDifference(quatFromEulerXYZ(e), q) < 1e-5f);
        const float step = std::fabs(e.x - previous.x) + std::fabs(e.y - previous.y) + std::fabs(e.z - previous.z);
        CHECK(step < 0.1f);
        total += step;
        previous = e;
    }
    CHECK(previous.y == Approx(1.5f * kPi).margin(2e-3));
    CHECK(total == Approx(1.5f * kPi).margin(0.01));  // total variation is the real swing, no 2 pi jumps

    // A rotation and its negated quaternion give the same angles.
    const Quat q = quatFromEulerXYZ(Vec3(0.2f, 0.3f, -0.4f));
    CHECK(glm::length(eulerXYZNear(q, Vec3(0)) - eulerXYZNear(-q, Vec3(0))) < 1e-5f);
    // Near a previous value a whole turn away, the same rotation is reported shifted by 2 pi.
    const Vec3 far = eulerXYZNear(q, Vec3(0.2f + 2 * kPi, 0.3f, -0.4f - 2 * kPi));
    CHECK(glm::length(far - Vec3(0.2f + 2 * kPi, 0.3f, -0.4f - 2 * kPi)) < 1e-4f);
}
