// The screen-error controller's pieces (screen_error.hpp, lod_error_budget.cpp) and its use
// in the crowd context: level selection, hysteresis, the split's bound, the error budget,
// the stats' projected error, and the level errors every character type measures.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "crowd_test_util.hpp"
#include "mlod/runtime/screen_error.hpp"

using namespace mlod;
using test::cesiumCrowd;

namespace {

LodCamera camera1080() {
    LodCamera c;
    c.vertical_fov = 1.0471976f;  // 60 degrees
    c.viewport_height = 1080.0f;
    return c;
}

}  // namespace

TEST_CASE("pixels and scene units convert both ways with the pinhole footprint", "[screen_error]") {
    const LodCamera c = camera1080();
    // One pixel at 20 m, 60 degrees, 1080 px: 2 tan(30 deg) * 20 / 1080 = 2.138 cm (issue 10).
    CHECK(unitsForPixels(1.0f, 20.0f, c) == Approx(0.021383f).epsilon(1e-3));
    CHECK(pixelsForUnits(unitsForPixels(3.0f, 57.0f, c), 57.0f, c) == Approx(3.0f).epsilon(1e-5));
    CHECK(pixelsForUnits(0.0f, 0.0f, c) == 0.0f);
    CHECK(errorDistance(10.0f, 1.0f, 0.0f) == 9.0f);
    CHECK(errorDistance(10.0f, 1.0f, 1.0f) == 19.0f);  // bias doubles the distance first
    CHECK(errorDistance(0.5f, 1.0f, 0.0f) == 0.0f);    // inside its sphere: no error allowed
}

TEST_CASE("the coarsest level within an allowance, with hysteresis that never exceeds it", "[screen_error]") {
    const float errors[] = {0.0f, 0.01f, 0.02f, 0.02f, 0.05f, 0.2f};
    const uint32_t n = 6;
    CHECK(coarsestLevelWithin(errors, n, 0.0f) == 0);
    CHECK(coarsestLevelWithin(errors, n, 0.015f) == 1);
    CHECK(coarsestLevelWithin(errors, n, 0.02f) == 3);  // equal errors: the coarser level
    CHECK(coarsestLevelWithin(errors, n, 1.0f) == 5);
    CHECK(coarsestLevelWithin(errors, 1, 1.0f) == 0);
    for (float allowed = 0.0f; allowed < 0.3f; allowed += 0.001f)
        for (uint8_t previous = 0; previous < n; ++previous) {
            const uint32_t level = screenErrorLevel(errors, n, allowed, 0.1f, previous);
            CHECK(errors[level] <= allowed);  // the bound holds whatever the history
            CHECK(level <= coarsestLevelWithin(errors, n, allowed));
        }
    // Coarser only with the margin to spare: at 0.0205 level 3 (0.02) is within but not by 10%.
    CHECK(screenErrorLevel(errors, n, 0.0205f, 0.1f, 1) == 1);
    CHECK(screenErrorLevel(errors, n, 0.0205f, 0.1f, 3) == 3);  // kept while within
    CHECK(screenErrorLevel(errors, n, 0.0205f, 0.1f, kLodLevelUnset) == 3);
    CHECK(screenErrorLevel(errors, n, 0.03f, 0.1f, 4) == 3);  // over the allowance: finer at once
}

TEST_CASE("the split keeps the sum of the layers' errors and the staleness within the allowance", "[screen_error]") {
    const float skeleton[] = {0.0f, 0.004f, 0.03f, 0.1f};
    const float mesh[] = {0.0f, 0.002f, 0.006f, 0.02f, 0.09f};
    const float motion[] = {0.0f, 0.001f, 0.008f, 0.5f};
    ScreenErrorLayers layers;
    layers.errors[0] = skeleton;
    layers.count[0] = 4;
    layers.errors[1] = mesh;
    layers.count[1] = 5;
    layers.errors[2] = motion;
    layers.count[2] = 4;
    ScreenErrorSettings settings;
    uint8_t last_total = 0;
    for (float allowed = 0.0f; allowed < 2.5f; allowed += 0.0013f) {
        for (uint32_t mask = 0; mask <= kLodLayerMaskAll; ++mask) {
            const ScreenErrorChoice c = chooseScreenErrorLevels(settings, layers, allowed, mask, LodState{});
            CHECK(c.error + c.staleness <= allowed * (1.0f + 1e-6f));
            CHECK(c.staleness >= 0.0f);
            float sum = 0.0f;
            for (uint32_t l = 0; l < kLodLayerCount; ++l) {
                if (!((mask >> l) & 1u)) CHECK(c.level[l] == 0);
                sum += layers.errors[l][c.level[l]];
            }
            CHECK(c.error == Approx(sum));
            if (!(mask & 4u)) CHECK(c.staleness == 0.0f);  // update-rate LoD belongs to the motion layer
        }
        const ScreenErrorChoice all = chooseScreenErrorLevels(settings, layers, allowed, kLodLayerMaskAll, LodState{});
        last_total = static_cast<uint8_t>(all.level[0] + all.level[1] + all.level[2]);
    }
    CHECK(last_total == 3 + 4 + 3);  // a large allowance reaches every coarsest level
    // A zero share leaves that layer at full detail.
    settings.share[1] = 0.0f;
    CHECK(chooseScreenErrorLevels(settings, layers, 0.5f, kLodLayerMaskAll, LodState{}).level[1] == 0);
}

TEST_CASE("screen-error settings are validated", "[screen_error]") {
    test::CapturedLog log;
    ScreenErrorSettings s;
    CHECK(validateScreenErrorSettings(s, log.logger()) == Result::Ok);
    s.pixel_tolerance = 0.0f;
    CHECK(validateScreenErrorSettings(s, log.logger()) == Result::InvalidArgument);
    s.pixel_tolerance = NAN;
    CHECK(validateScreenErrorSettings(s, log.logger()) == Result::InvalidArgument);
    s = ScreenErrorSettings{};
    s.share[2] = -1.0f;
    CHECK(validateScreenErrorSettings(s, log.logger()) == Result::InvalidArgument);
    s = ScreenErrorSettings{};
    for (float& w : s.share) w = 0.0f;
    CHECK(validateScreenErrorSettings(s, log.logger()) == Result::InvalidArgument);
    s = ScreenErrorSettings{};
    s.margin = 1.0f;
    CHECK(validateScreenErrorSettings(s, log.logger()) == Result::InvalidArgument);
    CHECK(log.contains("pixel_tolerance"));
    CHECK(log.contains("margin"));
}

TEST_CASE("the error budget gives up the least projected error per unit saved", "[screen_error]") {
    // Two characters, three levels: A is near (a unit of error shows as 100 px), B far (1 px).
    const float ppu[] = {100.0f, 1.0f};
    const float errors[] = {0.0f, 0.01f, 0.05f,  // A
                            0.0f, 0.01f, 0.05f}; // B
    const uint32_t costs[] = {1000, 600, 200, 1000, 600, 200};
    const uint8_t requested[] = {0, 0};
    uint32_t scratch[2];
    uint8_t out[2];
    ErrorBudgetJob job;
    job.pixels_per_unit = ppu;
    job.level_errors = errors;
    job.level_costs = costs;
    job.requested_levels = requested;
    job.character_count = 2;
    job.level_count = 3;
    job.scratch = scratch;
    job.out_levels = out;
    LodBudgetReport report;
    job.budget = 2000;  // fits: nothing moves
    REQUIRE(allocateErrorBudget(job, Logger{}, &report) == Result::Ok);
    CHECK((out[0] == 0 && out[1] == 0 && report.total_cost == 2000 && report.demoted_count == 0));
    job.budget = 1200;  // the far one gives up everything before the near one gives up anything
    REQUIRE(allocateErrorBudget(job, Logger{}, &report) == Result::Ok);
    CHECK((out[0] == 0 && out[1] == 2 && report.total_cost == 1200 && report.demoted_count == 1));
    job.budget = 1000;
    REQUIRE(allocateErrorBudget(job, Logger{}, &report) == Result::Ok);
    CHECK((out[0] == 1 && out[1] == 2 && report.total_cost == 800));
    job.budget = 100;  // infeasible: everyone coarsest, said so
    CHECK(allocateErrorBudget(job, Logger{}, &report) == Result::InvalidArgument);
    CHECK((out[0] == 2 && out[1] == 2 && !report.feasible));
    // Bad rows are refused and nothing is written.
    const float shrinking[] = {0.0f, 0.02f, 0.01f, 0.0f, 0.01f, 0.05f};
    job.level_errors = shrinking;
    job.budget = 1000;
    out[0] = out[1] = 7;
    CHECK(allocateErrorBudget(job, Logger{}, &report) == Result::InvalidArgument);
    CHECK((out[0] == 7 && out[1] == 7));
}

TEST_CASE("every character type measures non-decreasing level errors, zero at full detail", "[screen_error]") {
    const CharacterType& type = cesiumCrowd().crowd;
    for (uint32_t layer = 0; layer < kLodLayerCount; ++layer)
        for (uint32_t clip = 0; clip < type.clipCount(); ++clip) {
            const float* e = type.levelMaxErrors(layer, clip);
            CHECK(e[0] == 0.0f);
            CHECK(type.levelError(layer, clip, 0).rms_m == 0.0f);
            for (uint32_t l = 1; l < type.levelCount(layer); ++l) {
                CHECK(e[l] >= e[l - 1]);
                CHECK(e[l] >= type.levelError(layer, clip, l).max_m);
                CHECK(type.levelError(layer, clip, l).rms_m <= type.levelError(layer, clip, l).max_m);
            }
            // The coarsest level of each layer moves the mesh (real reductions, measured).
            CHECK(e[type.levelCount(layer) - 1] > 0.0f);
        }
    CHECK(type.vertexSpeed(0) > 0.1f);  // CesiumMan walks: metres per second, not zero
    CHECK(type.vertexSpeed(0) < 20.0f);
}

TEST_CASE("a screen-error crowd reports its projected error within the tolerance and coarsens with distance",
          "[screen_error]") {
    const auto& fx = cesiumCrowd();
    for (const float tolerance : {0.5f, 1.0f, 4.0f}) {
        CrowdContextOptions o;
        o.max_characters = 40;
        o.screen_error.pixel_tolerance = tolerance;
        CrowdContext ctx;
        REQUIRE(ctx.create(fx.crowd, o, Logger{}) == Result::Ok);
        const std::vector<CharacterId> ids = test::spawnRow(ctx, 40, 25.0f);  // 1 to 976 m
        std::vector<unsigned char> scratch(ctx.scratchBytes());
        CrowdFrame frame;
        frame.camera.vertical_fov = 1.0471976f;
        frame.dt = 1.0f / 60.0f;
        for (int f = 0; f < 20; ++f) {
            test::runFrame(ctx, frame, scratch);
            const CrowdStats st = ctx.stats();
            CHECK(st.max_error_px <= tolerance * 1.0001f);
            CHECK(st.mean_error_px <= st.max_error_px);
        }
        uint32_t previous_sum = 0;
        for (const CharacterId id : ids) {
            CharacterLod lod;
            REQUIRE(ctx.characterLod(id, &lod) == Result::Ok);
            CHECK(lod.error_px <= tolerance * 1.0001f);
            const uint32_t sum = lod.level[0] + lod.level[1] + lod.level[2];
            previous_sum = std::max(previous_sum, sum);
        }
        CHECK(previous_sum > 0);  // far characters are reduced
        CharacterLod nearest;
        REQUIRE(ctx.characterLod(ids[0], &nearest) == Result::Ok);
        CHECK((nearest.level[0] == 0 && nearest.level[1] == 0 && nearest.level[2] == 0));  // 1 m: inside its sphere
        // The histogram still counts every character per layer.
        for (uint32_t l = 0; l < kLodLayerCount; ++l) {
            std::vector<uint32_t> h(ctx.levelCount(static_cast<LodLayer>(l)));
            ctx.levelHistogram(static_cast<LodLayer>(l), h.data());
            uint32_t total = 0;
            for (uint32_t c : h) total += c;
            CHECK(total == 40);
        }
    }
}

TEST_CASE("a screen-error crowd under a triangle budget stays within it, trading error for cost", "[screen_error]") {
    const auto& fx = cesiumCrowd();
    CrowdContextOptions o;
    o.max_characters = 30;
    CrowdContext ctx;
    REQUIRE(ctx.create(fx.crowd, o, Logger{}) == Result::Ok);
    test::spawnRow(ctx, 30, 3.0f);
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    CrowdFrame frame;
    frame.dt = 1.0f / 60.0f;
    test::runFrame(ctx, frame, scratch);
    const CrowdStats free_run = ctx.stats();
    frame.budget = CrowdBudget::Triangles;
    frame.budget_limit = free_run.triangles / 2;
    test::runFrame(ctx, frame, scratch);
    const CrowdStats budgeted = ctx.stats();
    REQUIRE(budgeted.budget_feasible);
    CHECK(budgeted.triangles <= frame.budget_limit);
    CHECK(budgeted.budget_demoted > 0);
    CHECK(budgeted.max_error_px >= free_run.max_error_px);  // the budget costs error, and the stats say so
}

TEST_CASE("the pure level updater refuses the screen-error metric (it has no level errors)", "[screen_error]") {
    LodControlSettings s;
    s.metric = LodMetric::ScreenError;
    LodState state;
    LodCharacter c;
    test::CapturedLog log;
    CHECK(updateLodLevels(s, LodCamera{}, &c, 1, &state, nullptr, log.logger()) == Result::InvalidArgument);
    CHECK(log.contains("level errors"));
}
