// Euler angles for joint energy and motion distances: local rotations as X-Y-Z angles
// (q = Rx(x) * Ry(y) * Rz(z)), chosen frame to frame to stay continuous.
#pragma once
#include "mlod/core/math.hpp"

namespace mlod {

// One decomposition of q, angles in (-pi, pi] (y in [-pi/2, pi/2]).
Vec3 eulerXYZ(const Quat& q) noexcept;

// The decomposition of q nearest to `previous`: both Euler branches, each angle
// shifted by whole turns, so a sequence of rotations gives an unwrapped, continuous
// sequence of angles (a step through +-pi is not counted as 2 pi).
Vec3 eulerXYZNear(const Quat& q, const Vec3& previous) noexcept;

// Inverse of eulerXYZ.
Quat quatFromEulerXYZ(const Vec3& angles) noexcept;

}  // namespace mlod
