#include <catch2/catch.hpp>

#include <cmath>

#include "mlod/mesh/eligibility.hpp"
#include "mlod/mesh/power_skinning.hpp"

using namespace mlod;

TEST_CASE("Power weights match the hand-computed inverse-distance rule", "[mesh]") {
    // Right triangle (0,0,0), (3,0,0), (0,3,0): barycenter (1,1,0).
    const Vec3 src[3] = {{0, 0, 0}, {3, 0, 0}, {0, 3, 0}};
    float w[3];
    powerWeights(Vec3(1, 1, 0), src, 3, w);
    const double d0 = std::sqrt(2.0), d1 = std::sqrt(5.0), d2 = std::sqrt(5.0), D = d0 + d1 + d2;
    CHECK(w[0] == Approx((D - d0) / (2 * D)).epsilon(1e-6));
    CHECK(w[1] == Approx((D - d1) / (2 * D)).epsilon(1e-6));
    CHECK(w[2] == Approx((D - d2) / (2 * D)).epsilon(1e-6));
    CHECK(w[0] + w[1] + w[2] == Approx(1.0f).margin(1e-6));
    CHECK(w[0] > w[1]);  // the nearest vertex weighs most

    // D = 0: three coincident vertices share equally.
    const Vec3 same[3] = {{1, 2, 3}, {1, 2, 3}, {1, 2, 3}};
    powerWeights(Vec3(1, 2, 3), same, 3, w);
    CHECK(w[0] == 1.0f / 3.0f);
    CHECK(w[1] == 1.0f / 3.0f);
    CHECK(w[2] == 1.0f / 3.0f);

    // n = 2: W_a = (D - d_a) / D, i.e. the other vertex's share of the distance.
    const Vec3 two[2] = {{0, 0, 0}, {4, 0, 0}};
    powerWeights(Vec3(1, 0, 0), two, 2, w);
    CHECK(w[0] == Approx(0.75f));
    CHECK(w[1] == Approx(0.25f));
}

TEST_CASE("blendInfluences merges equal joints, keeps the K largest and renormalizes", "[mesh]") {
    uint16_t j[3][kMaxInfluences] = {{2, 5, 0}, {2, 7, 0}, {9, 5, 0}};
    float s[3][kMaxInfluences] = {{0.6f, 0.4f}, {0.5f, 0.5f}, {0.7f, 0.3f}};
    const uint16_t* jp[3] = {j[0], j[1], j[2]};
    const float* sp[3] = {s[0], s[1], s[2]};
    const float w[3] = {0.5f, 0.3f, 0.2f};
    // joint 2: 0.5*0.6 + 0.3*0.5 = 0.45; joint 5: 0.5*0.4 + 0.2*0.3 = 0.26; joint 7: 0.15; joint 9: 0.14
    uint16_t oj[kMaxInfluences];
    float ow[kMaxInfluences];
    CHECK(blendInfluences(jp, sp, w, 3, 8, oj, ow) == 4);
    CHECK(oj[0] == 2);
    CHECK(oj[1] == 5);
    CHECK(oj[2] == 7);
    CHECK(oj[3] == 9);
    CHECK(ow[0] == Approx(0.45f).margin(1e-6));
    CHECK(ow[1] == Approx(0.26f).margin(1e-6));
    CHECK(ow[2] == Approx(0.15f).margin(1e-6));
    CHECK(ow[3] == Approx(0.14f).margin(1e-6));
    CHECK(ow[4] == 0.0f);

    CHECK(blendInfluences(jp, sp, w, 3, 2, oj, ow) == 2);
    CHECK(oj[0] == 2);
    CHECK(oj[1] == 5);
    CHECK(ow[0] == Approx(0.45f / 0.71f).margin(1e-6));
    CHECK(ow[1] == Approx(0.26f / 0.71f).margin(1e-6));
    CHECK(ow[2] == 0.0f);
    double sum = 0.0;
    for (float x : ow) sum += x;
    CHECK(std::fabs(sum - 1.0) <= 1e-6);

    CHECK(blendInfluences(jp, sp, w, 3, 1, oj, ow) == 1);
    CHECK(oj[0] == 2);
    CHECK(ow[0] == 1.0f);
}

TEST_CASE("Eligibility rules: literal frees blend zones, blend-zone lock frees rigid parts", "[mesh]") {
    SkinnedMesh m;
    m.resizeVertices(4, false, false);
    // v0 rigid on joint 0; v1 0.5/0.5; v2 0.9 on joint 0 / 0.1 on 1; v3 rigid on joint 1.
    const float w[4][2] = {{1.0f, 0.0f}, {0.5f, 0.5f}, {0.9f, 0.1f}, {1.0f, 0.0f}};
    const uint16_t jt[4][2] = {{0, 0}, {0, 1}, {0, 1}, {1, 0}};
    for (uint32_t v = 0; v < 4; ++v)
        for (uint32_t s = 0; s < 2; ++s) {
            m.weights[v * kMaxInfluences + s] = w[v][s];
            m.joints[v * kMaxInfluences + s] = jt[v][s];
        }
    float eta[2];
    jointMeanWeights(m, 2, eta);
    CHECK(eta[0] == Approx((1.0f + 0.5f + 0.9f) / 3.0f));  // 0.8
    CHECK(eta[1] == Approx((0.5f + 0.1f + 1.0f) / 3.0f));  // 0.5333
    uint8_t e[4];
    sourceEligibility(m, 2, EligibilityRule::PaperLiteral, 1.0f, e);
    CHECK(e[0] == 0);  // 1 >= eta0
    CHECK(e[1] == 1);  // 0.5 < 0.8 and 0.5 < 0.533
    CHECK(e[2] == 0);  // 0.9 >= 0.8
    CHECK(e[3] == 0);
    sourceEligibility(m, 2, EligibilityRule::BlendZoneLock, 1.0f, e);
    CHECK(e[0] == 1);
    CHECK(e[1] == 0);  // 0.5 < eta0: in the blend zone
    CHECK(e[2] == 1);
    CHECK(e[3] == 1);
    sourceEligibility(m, 2, EligibilityRule::PaperLiteral, 2.0f, e);  // tau 2: everything below 2*eta passes
    CHECK(e[0] == 1);
    CHECK(e[2] == 1);
    sourceEligibility(m, 2, EligibilityRule::All, 1.0f, e);
    CHECK(e[0] + e[1] + e[2] + e[3] == 4);
}
