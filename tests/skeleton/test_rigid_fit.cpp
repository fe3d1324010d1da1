// The weighted rigid fit behind the fitted hold (skeleton/rigid_fit.hpp).
#include <catch2/catch.hpp>

#include "mlod/skeleton/rigid_fit.hpp"

using namespace mlod;

TEST_CASE("rigid fit recovers a rotation and translation, weighted", "[skeleton][rigid_fit]") {
    const glm::dquat r = glm::normalize(glm::dquat(0.7, -0.2, 0.5, 0.4));
    const glm::dvec3 t(3.0, -1.5, 0.25);
    RigidFitSums sums;
    const glm::dvec3 pts[] = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}, {-1, 1, 1}};
    for (int i = 0; i < 5; ++i) sums.add(0.5 + i, pts[i], r * pts[i] + t);
    glm::dquat fr;
    glm::dvec3 ft;
    REQUIRE(fitRigid(sums, fr, ft));
    CHECK(std::abs(std::abs(glm::dot(fr, r)) - 1.0) < 1e-9);
    CHECK(glm::length(ft - t) < 1e-9);

    // A heavy outlier pulls the fit towards it: the weights count.
    RigidFitSums noisy = sums, heavy = sums;
    noisy.add(0.01, {2, 2, 2}, glm::dvec3(9, 9, 9));
    heavy.add(100.0, {2, 2, 2}, glm::dvec3(9, 9, 9));
    glm::dquat nr, hr;
    glm::dvec3 nt, ht;
    REQUIRE(fitRigid(noisy, nr, nt));
    REQUIRE(fitRigid(heavy, hr, ht));
    const glm::dvec3 target(9, 9, 9);
    CHECK(glm::length(hr * glm::dvec3(2, 2, 2) + ht - target) < glm::length(nr * glm::dvec3(2, 2, 2) + nt - target));

    // Collinear points: one of the rotations carrying the line onto its image.
    RigidFitSums line;
    for (int i = 0; i < 4; ++i) line.add(1.0, glm::dvec3(i, 0, 0), r * glm::dvec3(i, 0, 0) + t);
    REQUIRE(fitRigid(line, fr, ft));
    for (int i = 0; i < 4; ++i) CHECK(glm::length(fr * glm::dvec3(i, 0, 0) + ft - (r * glm::dvec3(i, 0, 0) + t)) < 1e-9);

    // No weight: nothing to fit.
    CHECK_FALSE(fitRigid(RigidFitSums{}, fr, ft));
}
