#include "mlod/core/euler.hpp"

#include <cmath>

#include "mlod/core/model.hpp"

namespace mlod {
namespace {

float nearestTurn(float angle, float target) noexcept {
    const float two_pi = 2.0f * kPi;
    return angle + two_pi * std::round((target - angle) / two_pi);
}

Vec3 shiftNear(Vec3 a, const Vec3& target) noexcept {
    return Vec3(nearestTurn(a.x, target.x), nearestTurn(a.y, target.y), nearestTurn(a.z, target.z));
}

float distance1(const Vec3& a, const Vec3& b) noexcept {
    return std::fabs(a.x - b.x) + std::fabs(a.y - b.y) + std::fabs(a.z - b.z);
}

}  // namespace

Vec3 eulerXYZ(const Quat& q_in) noexcept {
    const glm::mat3 m = glm::mat3_cast(glm::normalize(q_in));
    // R = Rx * Ry * Rz: m[2][0] (column 2, row 0) = sin(y).
    const float sy = glm::clamp(m[2][0], -1.0f, 1.0f);
    const float y = std::asin(sy);
    float x, z;
    if (std::fabs(sy) < 0.9999995f) {
        x = std::atan2(-m[2][1], m[2][2]);
        z = std::atan2(-m[1][0], m[0][0]);
    } else {  // gimbal lock: put the whole twist on x
        x = std::atan2(m[1][2], m[1][1]);
        z = 0.0f;
    }
    return Vec3(x, y, z);
}

Vec3 eulerXYZNear(const Quat& q, const Vec3& previous) noexcept {
    const Vec3 a = eulerXYZ(q);
    // The other branch describes the same rotation: (x + pi, pi - y, z + pi).
    const Vec3 b(a.x + kPi, kPi - a.y, a.z + kPi);
    const Vec3 na = shiftNear(a, previous), nb = shiftNear(b, previous);
    return distance1(na, previous) <= distance1(nb, previous) ? na : nb;
}

Quat quatFromEulerXYZ(const Vec3& e) noexcept {
    const Quat qx = glm::angleAxis(e.x, Vec3(1, 0, 0));
    const Quat qy = glm::angleAxis(e.y, Vec3(0, 1, 0));
    const Quat qz = glm::angleAxis(e.z, Vec3(0, 0, 1));
    return qx * qy * qz;
}

}  // namespace mlod
