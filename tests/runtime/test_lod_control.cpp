// LoD controller: alpha per layer from distance or screen size, bias, hysteresis, budget.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

#include "mlod/runtime/lod_control.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

LodControlSettings distanceSettings() {
    LodControlSettings s;
    s.metric = LodMetric::Distance;
    s.range[0] = {5.0f, 40.0f};   // skeleton
    s.range[1] = {10.0f, 80.0f};  // mesh
    s.range[2] = {2.0f, 20.0f};   // motion
    s.level_count[0] = 4;
    s.level_count[1] = 8;
    s.level_count[2] = 3;
    s.hysteresis = 0.05f;
    return s;
}

LodControlSettings screenSettings() {
    LodControlSettings s = distanceSettings();
    s.metric = LodMetric::ScreenSize;
    s.range[0] = {400.0f, 40.0f};
    s.range[1] = {600.0f, 20.0f};
    s.range[2] = {300.0f, 60.0f};
    return s;
}

LodCamera camera() {
    LodCamera c;
    c.eye = Vec3(1.0f, 2.0f, 3.0f);
    c.vertical_fov = 1.0f;
    c.viewport_height = 1080.0f;
    return c;
}

// A character at `d` from the camera's eye along +X.
LodCharacter characterAt(float d, float bias = 0.0f) {
    LodCharacter c;
    c.position = camera().eye + Vec3(d, 0.0f, 0.0f);
    c.radius = 0.9f;
    c.bias = bias;
    return c;
}

// Deterministic pseudo-random numbers (no global state).
struct Lcg {
    uint32_t state;
    uint32_t next() {
        state = state * 1664525u + 1013904223u;
        return state >> 8;
    }
    float unit() { return static_cast<float>(next()) / static_cast<float>(1u << 24); }
};

}  // namespace

TEST_CASE("distance alpha is 0 near, 1 far, monotone and continuous per layer", "[control]") {
    const LodControlSettings s = distanceSettings();
    const LodCamera cam = camera();
    REQUIRE(validateLodSettings(s, {}) == Result::Ok);
    for (uint32_t l = 0; l < kLodLayerCount; ++l) {
        const LodRange r = s.range[l];
        CHECK(computeLodAlphas(s, cam, characterAt(0.0f)).alpha[l] == 0.0f);
        CHECK(computeLodAlphas(s, cam, characterAt(r.near_value)).alpha[l] == 0.0f);
        CHECK(computeLodAlphas(s, cam, characterAt(r.far_value)).alpha[l] == Approx(1.0f));
        CHECK(computeLodAlphas(s, cam, characterAt(r.far_value * 3.0f)).alpha[l] == 1.0f);
        CHECK(computeLodAlphas(s, cam, characterAt(0.5f * (r.near_value + r.far_value))).alpha[l] ==
              Approx(0.5f).margin(1e-4));
        const float step = 0.01f;
        const float slope = 1.0f / (r.far_value - r.near_value);
        float previous = computeLodAlphas(s, cam, characterAt(0.0f)).alpha[l];
        for (float d = step; d < 2.0f * r.far_value; d += step) {
            const float a = computeLodAlphas(s, cam, characterAt(d)).alpha[l];
            REQUIRE(a >= previous);                                // monotone
            REQUIRE(a - previous <= 2.0f * step * slope + 1e-4f);  // Lipschitz: continuous
            REQUIRE((a >= 0.0f && a <= 1.0f));
            previous = a;
        }
    }
}

TEST_CASE("screen-size alpha is monotone in distance and in projected size, continuous", "[control]") {
    const LodControlSettings s = screenSettings();
    const LodCamera cam = camera();
    REQUIRE(validateLodSettings(s, {}) == Result::Ok);
    const float r = characterAt(0.0f).radius;

    // The projected height: exact where it is linear in 1/d, full screen size inside the sphere.
    CHECK(projectedHeight(10.0f, r, cam) == Approx(1080.0f * r / (std::tan(0.5f) * 10.0f)));
    CHECK(projectedHeight(0.0f, r, cam) == Approx(projectedHeight(r, r, cam)));

    for (uint32_t l = 0; l < kLodLayerCount; ++l) {
        CHECK(computeLodAlphas(s, cam, characterAt(0.0f)).alpha[l] == 0.0f);  // huge on screen
        CHECK(computeLodAlphas(s, cam, characterAt(1e4f)).alpha[l] == 1.0f);  // a few pixels

        float previous_alpha = 0.0f;
        float previous_height = projectedHeight(0.0f, r, cam);
        for (float d = 0.005f; d < 200.0f; d += 0.005f) {
            const float h = projectedHeight(d, r, cam);
            const float a = computeLodAlphas(s, cam, characterAt(d)).alpha[l];
            REQUIRE(h <= previous_height);
            REQUIRE(a >= previous_alpha);
            // dh/dd is bounded by H r / (tan(fov/2) r^2) once clamped at d >= r.
            const float max_dh = 1080.0f / (std::tan(0.5f) * r) * 0.005f * 1.01f;
            REQUIRE(a - previous_alpha <= max_dh / (s.range[l].near_value - s.range[l].far_value) + 1e-5f);
            previous_alpha = a;
            previous_height = h;
        }
        // Directly in pixels: larger on screen never means coarser.
        float previous = 1.0f;
        for (float h = 0.0f; h < 1000.0f; h += 0.5f) {
            const float a = screenAlpha(h, s.range[l]);
            REQUIRE(a <= previous);
            previous = a;
        }
        CHECK(screenAlpha(s.range[l].near_value, s.range[l]) == 0.0f);
        CHECK(screenAlpha(s.range[l].far_value, s.range[l]) == 1.0f);
    }
}

TEST_CASE("bias shifts alpha monotonically in both metrics", "[control]") {
    const LodCamera cam = camera();
    for (const LodControlSettings& s : {distanceSettings(), screenSettings()}) {
        // A distance inside every layer's ramp in both metrics.
        const float d = s.metric == LodMetric::Distance ? 12.0f : 8.0f;
        const LodAlphas unbiased = computeLodAlphas(s, cam, characterAt(d));
        const LodAlphas zero = computeLodAlphas(s, cam, characterAt(d, 0.0f));
        for (uint32_t l = 0; l < kLodLayerCount; ++l) {
            REQUIRE(unbiased.alpha[l] > 0.0f);
            REQUIRE(unbiased.alpha[l] < 1.0f);
            CHECK(zero.alpha[l] == unbiased.alpha[l]);
            float previous = computeLodAlphas(s, cam, characterAt(d, -kMaxLodBias)).alpha[l];
            CHECK(previous == 0.0f);
            for (float bias = -kMaxLodBias + 0.05f; bias <= kMaxLodBias; bias += 0.05f) {
                const float a = computeLodAlphas(s, cam, characterAt(d, bias)).alpha[l];
                REQUIRE(a >= previous);
                previous = a;
            }
            CHECK(previous == 1.0f);
            CHECK(computeLodAlphas(s, cam, characterAt(d, 0.25f)).alpha[l] > unbiased.alpha[l]);
            CHECK(computeLodAlphas(s, cam, characterAt(d, -0.25f)).alpha[l] < unbiased.alpha[l]);
        }
    }
    CHECK(biasedDistance(10.0f, 1.0f) == 20.0f);
    CHECK(biasedDistance(10.0f, -1.0f) == 5.0f);
}

TEST_CASE("hysteresis holds the level while alpha oscillates within the margin", "[control]") {
    LodControlSettings s;
    s.range[0] = s.range[1] = s.range[2] = {0.0f, 1.0f};  // alpha = distance
    s.level_count[0] = s.level_count[1] = s.level_count[2] = 4;
    s.hysteresis = 0.05f;
    const LodCamera cam = camera();
    const float boundary = 0.5f;  // between levels 1 and 2

    for (uint32_t start_level : {1u, 2u}) {
        LodState state;
        const float start = start_level == 1 ? 0.4f : 0.6f;
        LodCharacter c = characterAt(start);
        REQUIRE(updateLodLevels(s, cam, &c, 1, &state, nullptr, {}) == Result::Ok);
        for (uint32_t l = 0; l < kLodLayerCount; ++l) REQUIRE(state.level[l] == start_level);
        for (int frame = 0; frame < 50; ++frame) {
            c = characterAt(boundary + (frame % 2 ? 0.045f : -0.045f));
            REQUIRE(updateLodLevels(s, cam, &c, 1, &state, nullptr, {}) == Result::Ok);
            for (uint32_t l = 0; l < kLodLayerCount; ++l) REQUIRE(state.level[l] == start_level);
        }
        // Past the margin on the other side: the level changes.
        c = characterAt(start_level == 1 ? boundary + 0.06f : boundary - 0.06f);
        REQUIRE(updateLodLevels(s, cam, &c, 1, &state, nullptr, {}) == Result::Ok);
        for (uint32_t l = 0; l < kLodLayerCount; ++l) CHECK(state.level[l] == (start_level == 1 ? 2u : 1u));
    }

    SECTION("without a margin the same oscillation flickers") {
        s.hysteresis = 0.0f;
        LodState state;
        uint32_t changes = 0;
        uint8_t last = kLodLevelUnset;
        for (int frame = 0; frame < 10; ++frame) {
            LodCharacter c = characterAt(boundary + (frame % 2 ? 0.045f : -0.045f));
            REQUIRE(updateLodLevels(s, cam, &c, 1, &state, nullptr, {}) == Result::Ok);
            if (last != kLodLevelUnset && state.level[0] != last) ++changes;
            last = state.level[0];
        }
        CHECK(changes == 9);
    }
}

TEST_CASE("hysteresis levels: raw without history, extremes always reached", "[control]") {
    for (uint32_t n : {1u, 2u, 3u, 8u, 255u}) {
        const float margin = 0.49f / static_cast<float>(n);
        for (uint32_t p = 0; p < n; ++p) {
            CHECK(lodLevelWithHysteresis(0.0f, n, margin, static_cast<uint8_t>(p)) == 0u);
            CHECK(lodLevelWithHysteresis(1.0f, n, margin, static_cast<uint8_t>(p)) == n - 1);
        }
        CHECK(rawLodLevel(1.0f, n) == n - 1);
        CHECK(rawLodLevel(0.0f, n) == 0u);
        uint32_t previous = 0;
        for (float a = 0.0f; a <= 1.0f; a += 0.001f) {
            const uint32_t level = lodLevelWithHysteresis(a, n, margin, kLodLevelUnset);
            REQUIRE(level == rawLodLevel(a, n));
            REQUIRE(level >= previous);
            REQUIRE(level < n);
            previous = level;
        }
    }
}

TEST_CASE("controller rejects bad arguments with a message and writes nothing", "[control]") {
    test::CapturedLog log;
    LodControlSettings s = distanceSettings();
    LodCamera cam = camera();
    LodCharacter c = characterAt(10.0f);
    LodState state;
    state.level[0] = 3;
    LodAlphas alphas;
    alphas.alpha[0] = -7.0f;
    const float nan = std::nanf("");

    auto expectRejected = [&](const char* needle) {
        log.entries.clear();
        CHECK(updateLodLevels(s, cam, &c, 1, &state, &alphas, log.logger()) == Result::InvalidArgument);
        INFO(needle << " | " << log.joined());
        CHECK(log.contains(needle));
        CHECK(state.level[0] == 3);
        CHECK(alphas.alpha[0] == -7.0f);
        s = distanceSettings();
        cam = camera();
        c = characterAt(10.0f);
    };

    c.position.y = nan;
    expectRejected("characters[0]: position is not finite");
    cam.eye.z = nan;
    expectRejected("eye position is not finite");
    s.range[1] = {30.0f, 30.0f};
    expectRejected("range[mesh]: d_near (30) >= d_far (30)");
    s.range[0] = {50.0f, 10.0f};
    expectRejected("range[skeleton]: d_near");
    s.range[2].far_value = nan;
    expectRejected("range[motion] is not finite");
    s.level_count[2] = 0;
    expectRejected("level_count[motion]");
    s.level_count[0] = 256;
    expectRejected("level_count[skeleton]");
    s.hysteresis = 0.07f;  // 0.07 * 8 mesh levels >= 0.5
    expectRejected("half a level of layer mesh");
    s.hysteresis = -0.01f;
    expectRejected("hysteresis");
    c.bias = nan;
    expectRejected("bias");
    c.bias = 17.0f;
    expectRejected("bias");
    c.radius = -1.0f;
    expectRejected("radius");

    // Screen-size mode reads the camera's projection.
    for (float fov : {0.0f, -0.5f, 3.14159274f, 4.0f, nan}) {
        s = screenSettings();
        cam.vertical_fov = fov;
        log.entries.clear();
        CHECK(updateLodLevels(s, cam, &c, 1, &state, &alphas, log.logger()) == Result::InvalidArgument);
        CHECK(log.contains("vertical_fov"));
        cam = camera();
    }
    for (float height : {0.0f, -1.0f, nan, INFINITY}) {
        s = screenSettings();
        cam.viewport_height = height;
        log.entries.clear();
        CHECK(updateLodLevels(s, cam, &c, 1, &state, &alphas, log.logger()) == Result::InvalidArgument);
        CHECK(log.contains("viewport_height"));
        cam = camera();
    }
    s = screenSettings();
    s.range[1] = {20.0f, 600.0f};
    log.entries.clear();
    CHECK(validateLodSettings(s, log.logger()) == Result::InvalidArgument);
    CHECK(log.contains("h_near"));
    s = screenSettings();
    c.radius = 0.0f;
    log.entries.clear();
    CHECK(validateLodCharacters(&c, 1, LodMetric::ScreenSize, log.logger()) == Result::InvalidArgument);
    CHECK(log.contains("screen size needs > 0"));
    CHECK(validateLodCharacters(&c, 1, LodMetric::Distance, {}) == Result::Ok);
    CHECK(validateLodCharacters(nullptr, 2, LodMetric::Distance, {}) == Result::InvalidArgument);
    CHECK(state.level[0] == 3);

    // Distance mode ignores the projection, so an unset one is fine there.
    s = distanceSettings();
    c = characterAt(10.0f);
    cam.vertical_fov = 0.0f;
    CHECK(updateLodLevels(s, cam, &c, 1, &state, &alphas, {}) == Result::Ok);
}

namespace {

struct BudgetCrowd {
    uint32_t n;
    uint32_t levels;
    std::vector<float> significance;
    std::vector<uint32_t> costs;
    std::vector<uint8_t> requested;
    std::vector<uint32_t> scratch;
    std::vector<uint8_t> out;

    BudgetCrowd(uint32_t count, uint32_t level_count, uint32_t seed, bool equal_costs)
        : n(count), levels(level_count), significance(count), costs(count * level_count), requested(count, 0),
          scratch(count), out(count, 0xEE) {
        Lcg rng{seed};
        for (uint32_t i = 0; i < n; ++i) {
            // Coarse-grained values so ties happen and the index tie-break is exercised.
            significance[i] = static_cast<float>(rng.next() % 16);
            uint32_t cost = equal_costs ? 1000u : 200u + rng.next() % 2000u;
            for (uint32_t l = 0; l < levels; ++l) {
                costs[i * levels + l] = cost;
                cost = cost * 3 / 5;
            }
        }
    }
    LodBudgetJob job(uint64_t budget) {
        LodBudgetJob j;
        j.significance = significance.data();
        j.level_costs = costs.data();
        j.requested_levels = requested.data();
        j.character_count = n;
        j.level_count = levels;
        j.budget = budget;
        j.scratch = scratch.data();
        j.out_levels = out.data();
        return j;
    }
    uint64_t total(const std::vector<uint8_t>& lv) const {
        uint64_t t = 0;
        for (uint32_t i = 0; i < n; ++i) t += costs[i * levels + lv[i]];
        return t;
    }
    uint64_t totalAt(uint32_t level) const { return total(std::vector<uint8_t>(n, static_cast<uint8_t>(level))); }
};

}  // namespace

TEST_CASE("budget keeps the crowd's cost within budget, detail to the most significant", "[control]") {
    for (uint32_t seed : {1u, 7u, 42u}) {
        BudgetCrowd crowd(300, 5, seed, true);
        Lcg rng{seed * 31u};
        for (uint32_t i = 0; i < crowd.n; ++i) crowd.requested[i] = static_cast<uint8_t>(rng.next() % 2);
        const uint64_t full = crowd.total(crowd.requested);
        const uint64_t floor = crowd.totalAt(4);
        for (uint64_t budget : {full, (full + floor) / 2, floor + (full - floor) / 5, floor}) {
            LodBudgetReport report;
            REQUIRE(allocateLodBudget(crowd.job(budget), {}, &report) == Result::Ok);
            CHECK(report.feasible);
            CHECK(report.total_cost == crowd.total(crowd.out));
            CHECK(report.total_cost <= budget);
            uint32_t demoted = 0;
            for (uint32_t i = 0; i < crowd.n; ++i) {
                REQUIRE(crowd.out[i] >= crowd.requested[i]);  // the budget only coarsens
                REQUIRE(crowd.out[i] < crowd.levels);
                demoted += crowd.out[i] != crowd.requested[i] ? 1u : 0u;
            }
            CHECK(report.demoted_count == demoted);
            if (budget == full) CHECK(demoted == 0);
            // Equal costs and equal requests: more significant (or equal, lower index) is never coarser.
            uint32_t inversions = 0;
            for (uint32_t i = 0; i < crowd.n; ++i) {
                for (uint32_t j = 0; j < crowd.n; ++j) {
                    if (crowd.requested[i] != crowd.requested[j]) continue;
                    const bool i_first = crowd.significance[i] > crowd.significance[j] ||
                                         (crowd.significance[i] == crowd.significance[j] && i < j);
                    if (i_first && crowd.out[i] > crowd.out[j]) ++inversions;
                }
            }
            CHECK(inversions == 0);
        }
    }
}

TEST_CASE("budget with varied costs: within budget, deterministic, minimal demotion", "[control]") {
    BudgetCrowd crowd(500, 4, 99u, false);
    const uint64_t full = crowd.totalAt(0);
    const uint64_t budget = full / 2;
    LodBudgetReport first;
    REQUIRE(allocateLodBudget(crowd.job(budget), {}, &first) == Result::Ok);
    const std::vector<uint8_t> first_levels = crowd.out;
    CHECK(first.total_cost <= budget);
    CHECK(first.total_cost == crowd.total(crowd.out));
    // The most significant character (first in the sort order) keeps full detail.
    uint32_t best = 0;
    for (uint32_t i = 1; i < crowd.n; ++i)
        if (crowd.significance[i] > crowd.significance[best]) best = i;
    CHECK(crowd.out[best] == 0);
    // Undoing any single demotion by one level would break the budget for the last one touched:
    // at least one demoted character cannot be made finer.
    bool tight = false;
    for (uint32_t i = 0; i < crowd.n; ++i) {
        if (crowd.out[i] == 0) continue;
        std::vector<uint8_t> finer = crowd.out;
        --finer[i];
        if (crowd.total(finer) > budget) tight = true;
    }
    CHECK(tight);

    std::fill(crowd.out.begin(), crowd.out.end(), 0xEE);
    LodBudgetReport second;
    REQUIRE(allocateLodBudget(crowd.job(budget), {}, &second) == Result::Ok);
    CHECK(crowd.out == first_levels);
    CHECK(second.total_cost == first.total_cost);
    CHECK(second.demoted_count == first.demoted_count);

    // No requested levels: everyone starts at full detail.
    LodBudgetJob j = crowd.job(full);
    j.requested_levels = nullptr;
    REQUIRE(allocateLodBudget(j, {}, nullptr) == Result::Ok);
    for (uint8_t level : crowd.out) CHECK(level == 0);
}

TEST_CASE("budget: infeasible sets the coarsest level and reports; bad jobs are rejected", "[control]") {
    test::CapturedLog log;
    BudgetCrowd crowd(50, 3, 5u, false);
    const uint64_t floor = crowd.totalAt(2);
    LodBudgetReport report;
    CHECK(allocateLodBudget(crowd.job(floor - 1), log.logger(), &report) == Result::InvalidArgument);
    CHECK(log.contains("cannot be met"));
    CHECK_FALSE(report.feasible);
    CHECK(report.total_cost == floor);
    CHECK(report.demoted_count == crowd.n);
    for (uint8_t level : crowd.out) CHECK(level == 2);
    // Exactly the floor is feasible.
    REQUIRE(allocateLodBudget(crowd.job(floor), {}, &report) == Result::Ok);
    CHECK(report.total_cost == floor);

    CHECK(validateLodBudgetJob(LodBudgetJob{}, {}) == Result::InvalidArgument);  // default job: no levels

    auto expectRejected = [&](LodBudgetJob j, const char* needle) {
        log.entries.clear();
        std::fill(crowd.out.begin(), crowd.out.end(), 0xEE);
        CHECK(allocateLodBudget(j, log.logger(), nullptr) == Result::InvalidArgument);
        INFO(needle << " | " << log.joined());
        CHECK(log.contains(needle));
        for (uint8_t level : crowd.out) REQUIRE(level == 0xEE);  // untouched
    };
    LodBudgetJob j = crowd.job(floor * 2);
    j.scratch = nullptr;
    expectRejected(j, "must be non-null");
    crowd.significance[3] = std::nanf("");
    expectRejected(crowd.job(floor * 2), "significance[3] is not finite");
    crowd.significance[3] = 1.0f;
    crowd.requested[4] = 3;
    expectRejected(crowd.job(floor * 2), "requested_levels[4]");
    crowd.requested[4] = 0;
    crowd.costs[6 * 3 + 2] = crowd.costs[6 * 3 + 1] + 1;
    expectRejected(crowd.job(floor * 2), "level_costs of character 6 grow");
}
