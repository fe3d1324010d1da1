// Weighted least-squares rigid fit (Horn 1987, closed form by unit quaternions): the rotation
// R and translation t minimising sum_i w_i |R a_i + t - b_i|^2. The fitted hold of a removed
// joint (held_pose.hpp, SkeletonHold::Fitted) solves this against the vertices it moves.
#pragma once
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace mlod {

// Running sums of the weighted pairs (a_i -> b_i). O(1) memory.
struct RigidFitSums {
    double weight = 0.0;
    glm::dvec3 a{0.0}, b{0.0};  // sum w a, sum w b
    double ab[3][3] = {};       // sum w a_r b_c, [r][c]

    void add(double w, const glm::dvec3& pa, const glm::dvec3& pb) noexcept;
};

// False when the sums hold no weight (out untouched). Otherwise the best rotation (unit
// quaternion; for degenerate point sets, e.g. collinear, one of the equally good ones) and
// translation. No allocation.
bool fitRigid(const RigidFitSums& sums, glm::dquat& out_rotation, glm::dvec3& out_translation) noexcept;

}  // namespace mlod
