// normalizeInfluences: merge duplicate joints, sort, renormalize, reject bad weights with a message.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "mlod/core/model.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

// One vertex per row of (joint, weight) pairs; unused slots zero.
SkinnedMesh meshWith(const std::vector<std::vector<std::pair<uint16_t, float>>>& rows) {
    SkinnedMesh m;
    m.resizeVertices(static_cast<uint32_t>(rows.size()), false, false);
    for (size_t v = 0; v < rows.size(); ++v)
        for (size_t s = 0; s < rows[v].size(); ++s) {
            m.joints[v * kMaxInfluences + s] = rows[v][s].first;
            m.weights[v * kMaxInfluences + s] = rows[v][s].second;
        }
    return m;
}

uint16_t joint(const SkinnedMesh& m, uint32_t v, uint32_t s) { return m.joints[v * kMaxInfluences + s]; }
float weight(const SkinnedMesh& m, uint32_t v, uint32_t s) { return m.weights[v * kMaxInfluences + s]; }

}  // namespace

TEST_CASE("normalizeInfluences merges duplicates, sorts and renormalizes", "[core][influences]") {
    SkinnedMesh m = meshWith({
        {{3, 0.2f}, {1, 0.5f}, {3, 0.3f}},           // joint 3 twice: 0.5, tie with joint 1
        {{2, 0.1f}, {0, 0.0f}, {5, 0.6f}, {4, 0.3f}}, // zero slot dropped, sorted 5, 4, 2
        {{7, 2.0f}, {6, 2.0f}},                       // sum 4: renormalized, ties by joint index
        {{1, 1.0f}},
    });
    m.joints[3 * kMaxInfluences + 5] = 9;  // garbage joint in a zero slot is cleared
    uint32_t renormalized = 99;
    test::CapturedLog log;
    REQUIRE(normalizeInfluences(m, 8, "mesh.glb", log.logger(), &renormalized) == Result::Ok);
    CHECK(log.entries.empty());

    CHECK(joint(m, 0, 0) == 1);
    CHECK(weight(m, 0, 0) == Approx(0.5f));
    CHECK(joint(m, 0, 1) == 3);
    CHECK(weight(m, 0, 1) == Approx(0.5f));
    CHECK(weight(m, 0, 2) == 0.0f);

    CHECK(joint(m, 1, 0) == 5);
    CHECK(joint(m, 1, 1) == 4);
    CHECK(joint(m, 1, 2) == 2);
    CHECK(weight(m, 1, 0) == Approx(0.6f));
    CHECK(weight(m, 1, 2) == Approx(0.1f));

    CHECK(joint(m, 2, 0) == 6);
    CHECK(joint(m, 2, 1) == 7);
    CHECK(weight(m, 2, 0) == 0.5f);
    CHECK(weight(m, 2, 1) == 0.5f);

    CHECK(joint(m, 3, 5) == 0);
    CHECK(renormalized == 1);  // only vertex 2 was off by more than 1e-3
    CHECK(m.max_influences == 3);
    for (uint32_t v = 0; v < m.vertexCount(); ++v) {
        float sum = 0.0f;
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            sum += weight(m, v, s);
            if (weight(m, v, s) == 0.0f) CHECK(joint(m, v, s) == 0);
            if (s > 0) CHECK(weight(m, v, s) <= weight(m, v, s - 1));
        }
        CHECK(sum == Approx(1.0f).margin(1e-6));
    }
    // A second pass changes nothing and reports nothing renormalized.
    const auto weights = m.weights;
    REQUIRE(normalizeInfluences(m, 8, "mesh.glb", log.logger(), nullptr) == Result::Ok);
    CHECK(m.weights == weights);
}

TEST_CASE("normalizeInfluences counts slightly-off sums only past 1e-3", "[core][influences]") {
    SkinnedMesh m = meshWith({{{0, 0.6f}, {1, 0.3995f}}, {{0, 0.6f}, {1, 0.398f}}, {{0, 0.5f}, {1, 0.5f}}});
    uint32_t renormalized = 0;
    test::CapturedLog log;
    REQUIRE(normalizeInfluences(m, 2, "m", log.logger(), &renormalized) == Result::Ok);
    CHECK(renormalized == 1);
    CHECK(weight(m, 0, 0) + weight(m, 0, 1) == Approx(1.0f).margin(1e-6));
}

TEST_CASE("normalizeInfluences rejects a negative weight", "[core][influences]") {
    SkinnedMesh m = meshWith({{{0, 1.0f}}, {{0, 1.2f}, {1, -0.2f}}});
    test::CapturedLog log;
    CHECK(normalizeInfluences(m, 2, "hero.glb", log.logger(), nullptr) == Result::InvalidData);
    CHECK(log.contains("hero.glb: vertex 1 has a negative weight"));
}

TEST_CASE("normalizeInfluences rejects NaN and infinite weights", "[core][influences]") {
    for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
        SkinnedMesh m = meshWith({{{0, 0.5f}, {1, bad}}});
        test::CapturedLog log;
        CHECK(normalizeInfluences(m, 2, "hero.glb", log.logger(), nullptr) == Result::InvalidData);
        CHECK(log.contains("hero.glb: vertex 0 has a non-finite weight"));
    }
}

TEST_CASE("normalizeInfluences rejects all-zero weights", "[core][influences]") {
    SkinnedMesh m = meshWith({{{0, 1.0f}}, {{0, 1.0f}}, {{3, 0.0f}, {1, 0.0f}}});
    test::CapturedLog log;
    CHECK(normalizeInfluences(m, 4, "hero.glb", log.logger(), nullptr) == Result::InvalidData);
    CHECK(log.contains("hero.glb: vertex 2 has all-zero weights"));
}

TEST_CASE("normalizeInfluences rejects a joint past the skin", "[core][influences]") {
    SkinnedMesh m = meshWith({{{4, 1.0f}}});
    test::CapturedLog log;
    CHECK(normalizeInfluences(m, 4, "hero.glb", log.logger(), nullptr) == Result::InvalidData);
    CHECK(log.contains("hero.glb: vertex 0 uses joint 4 but the skin has 4 joints"));
}

TEST_CASE("normalizeInfluences rejects weights whose sum overflows", "[core][influences]") {
    // Each weight is finite but the sum is not: dividing by it would zero every weight.
    SkinnedMesh m = meshWith({{{0, 3e38f}, {1, 3e38f}}});
    test::CapturedLog log;
    CHECK(normalizeInfluences(m, 2, "hero.glb", log.logger(), nullptr) == Result::InvalidData);
    CHECK(log.contains("hero.glb: vertex 0"));
}
