// The drift profile (core/drift_profile.hpp): the held pose's drift bound the screen-error
// controller re-poses by, checked against skinned displacement measured independently.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "mlod/core/drift_profile.hpp"
#include "mlod/core/pose.hpp"
#include "runtime/crowd_test_util.hpp"

using namespace mlod;


namespace {

// The asset's mesh skinned at full detail at a clip time (the reference the profiles bound).
struct ClipSkinner {
    explicit ClipSkinner(const Asset& asset)
        : a(asset), locals(asset.skeleton.jointCount()), model(locals.size()), palette(locals.size()) {}
    void operator()(const Clip& clip, float t, std::vector<Vec3>& out) {
        out.resize(a.mesh.vertexCount());
        sampleClip(clip, a.skeleton.jointCount(), t, false, locals.data());
        localToModel(a.skeleton, locals.data(), model.data());
        skinningPalette(a.skeleton, model.data(), palette.data());
        skinMesh(a.mesh, palette.data(), out.data(), nullptr);
    }
    const Asset& a;
    std::vector<Transform> locals;
    std::vector<Mat4> model, palette;
};

}  // namespace

TEST_CASE("drift profile: prefix sums of the steps' speeds, flat outside the keys", "[screen_error][drift]") {
    DriftProfileBuilder b(1.0f, 3.0f);
    b.addStep(1.0f, 2.0f, 0.5);   // 0.5 units per second over the first half
    b.addStep(2.0f, 3.0f, 2.0);   // 2 over the second
    float p[kDriftProfileSize];
    b.finish(p);
    CHECK(p[0] == 0.0f);
    for (uint32_t k = 0; k < kDriftBins; ++k) CHECK(p[k + 1] >= p[k]);
    // A bin straddling the step edge takes the faster speed: the bound is a little above 2.5.
    const float whole = driftBetween(p, 1.0f, 3.0f, 1.0f, 3.0f);
    CHECK(whole >= 2.5f);
    CHECK(whole <= 2.5f + 2.0f * 2.0f / kDriftBins);
    CHECK(driftBetween(p, 1.0f, 3.0f, 1.2f, 1.7f) == Approx(0.25f).margin(1e-5));
    CHECK(driftBetween(p, 1.0f, 3.0f, 2.2f, 2.7f) == Approx(1.0f).margin(1e-5));
    CHECK(driftBetween(p, 1.0f, 3.0f, 2.7f, 2.2f) == driftBetween(p, 1.0f, 3.0f, 2.2f, 2.7f));  // either direction
    CHECK(driftBetween(p, 1.0f, 3.0f, 0.0f, 1.0f) == 0.0f);  // before the first key the pose holds
    CHECK(driftBetween(p, 1.0f, 3.0f, 3.0f, 9.0f) == 0.0f);  // after the last
    // A degenerate span (one key) holds still.
    DriftProfileBuilder still(2.0f, 2.0f);
    still.addStep(2.0f, 2.0f, 1.0);
    still.finish(p);
    CHECK(driftBetween(p, 2.0f, 2.0f, 0.0f, 5.0f) == 0.0f);
}

TEST_CASE("drift profile bounds CesiumMan's skinned displacement between clip times, below speed x time",
          "[screen_error][drift]") {
    const auto& fx = test::cesiumCrowd();
    const Asset& a = fx.asset;
    const CharacterType& type = fx.crowd;
    const uint32_t nv = a.mesh.vertexCount();
    ClipSkinner skin(a);
    std::vector<Vec3> pa, pb;
    for (uint32_t c = 0; c < type.clipCount(); ++c) {
        const Clip& clip = a.clips[c];
        const float duration = type.clip(c).duration, speed = type.vertexSpeed(c);
        double tighter = 0.0;
        for (uint32_t i = 0; i < 40; ++i) {
            // Pairs from one frame apart to half the clip apart, spread over the clip.
            const float t0 = duration * std::fmod(0.6180339f * static_cast<float>(i), 1.0f);
            const float span = duration * (i % 4 == 0 ? 1.0f / 60.0f : 0.5f * std::fmod(0.37f * i, 1.0f));
            const float t1 = std::min(duration, t0 + span);
            skin(clip, t0, pa);
            skin(clip, t1, pb);
            float moved = 0.0f;
            for (uint32_t v = 0; v < nv; ++v) moved = std::max(moved, glm::length(pb[v] - pa[v]));
            const float bound = type.driftBetween(c, t0, t1);
            INFO("clip " << c << " t " << t0 << " -> " << t1 << " moved " << moved << " bound " << bound);
            // The sampled chords stand for the path between samples (as the max speed does): 1e-3 slack.
            CHECK(moved <= bound * 1.001f + 1e-6f);
            CHECK(bound <= speed * (t1 - t0) * 1.0001f + 1e-6f);
            tighter += bound;
            tighter -= speed * (t1 - t0);
        }
        CHECK(tighter < 0.0);  // strictly tighter than speed x time over the pairs
        const float whole = type.driftBetween(c, 0.0f, duration);
        CHECK(whole < speed * duration);
    }
}

TEST_CASE("velocity-change profile: jumps per bin, the extrapolation bound weighted toward the last posing",
          "[screen_error][drift]") {
    // A 1-D path over [0, 2]: velocity 1 until t = 1, then 3 (one jump of 2 at t = 1).
    VelocityChangeProfileBuilder b(0.0f, 2.0f);
    b.addJump(0.0f, 0.0f, 1.0);  // starts moving at the first key
    b.addJump(1.0f, 1.0f, 2.0);
    b.addJump(2.0f, 2.0f, 3.0);  // stops at the last
    float q[kDriftProfileSize];
    b.finish(q);
    CHECK(q[0] == 0.0f);
    for (uint32_t k = 0; k < kDriftBins; ++k) CHECK(q[k + 1] >= q[k]);
    // 1 + 2 + 3, the jump at t = 1 on a bin edge counted in both bins (float times near an edge).
    CHECK(velocityChangeBetween(q, 0.0f, 2.0f, 0.0f, 2.0f) == Approx(8.0f));
    CHECK(velocityChangeBetween(q, 0.0f, 2.0f, 0.3f, 0.9f) == 0.0f);  // no jump there: straight extrapolation is exact
    CHECK(extrapolationBound(q, 0.0f, 2.0f, 0.3f, 0.6f, 0.9f) == 0.0f);
    auto x = [](double t) { return t <= 1.0 ? t : 1.0 + 3.0 * (t - 1.0); };
    // Posed at t0, t1, shown at t across the jump: the true error is within the bound, which is
    // at most the unweighted total variation over the bins (|t - t1| * velocityChangeBetween).
    const float cases[][3] = {{0.90f, 0.95f, 1.05f}, {0.80f, 0.98f, 1.10f}, {0.95f, 1.02f, 1.06f}, {0.7f, 0.9f, 1.3f}};
    for (const auto& c : cases) {
        const double t0 = c[0], t1 = c[1], t = c[2];
        const double shown = x(t1) + (t - t1) * (x(t1) - x(t0)) / (t1 - t0);
        const double error = std::fabs(x(t) - shown);
        const float bound = extrapolationBound(q, 0.0f, 2.0f, c[0], c[1], c[2]);
        INFO(t0 << " " << t1 << " " << t << ": error " << error << " bound " << bound);
        CHECK(error <= bound * 1.0001 + 1e-6);
        CHECK(bound <= std::fabs(t - t1) * velocityChangeBetween(q, 0.0f, 2.0f, c[0], c[2]) * 1.0001 + 1e-6);
    }
    // Time went back past t1 (a reversed speed): the unweighted bound over the hull.
    CHECK(extrapolationBound(q, 0.0f, 2.0f, 0.9f, 1.1f, 0.95f) ==
          Approx(0.15f * velocityChangeBetween(q, 0.0f, 2.0f, 0.9f, 1.1f)));
    // A jump spread over [0.5, 1.5] puts a quarter of it in [0.5, 0.75].
    VelocityChangeProfileBuilder spread(0.0f, 2.0f);
    spread.addJump(0.5f, 1.5f, 4.0);
    spread.finish(q);
    CHECK(velocityChangeBetween(q, 0.0f, 2.0f, 0.5f, 0.7499f) == Approx(1.0f).epsilon(1e-4));
    CHECK(velocityChangeBetween(q, 0.0f, 2.0f, 0.0f, 2.0f) == Approx(4.0f).epsilon(1e-4));
}

TEST_CASE("velocity-change profile bounds CesiumMan's linearly extrapolated skinned vertices, second order",
          "[screen_error][drift]") {
    const auto& fx = test::cesiumCrowd();
    const Asset& a = fx.asset;
    const CharacterType& type = fx.crowd;
    const uint32_t nv = a.mesh.vertexCount();
    ClipSkinner skin(a);
    std::vector<Vec3> p0, p1, pt;
    const float frame = 1.0f / 60.0f;
    for (uint32_t c = 0; c < type.clipCount(); ++c) {
        const Clip& clip = a.clips[c];
        const float duration = type.clip(c).duration;
        uint32_t tighter = 0, checked = 0;
        for (uint32_t i = 0; i < 48; ++i) {
            // Posings 1-4 frames apart, shown 1-4 frames later, spread over the clip.
            const float h = frame * static_cast<float>(1 + i % 4), held = frame * static_cast<float>(1 + (i / 4) % 4);
            const float t0 = (duration - h - held) * std::fmod(0.6180339f * static_cast<float>(i), 1.0f);
            const float t1 = t0 + h, t = t1 + held;
            skin(clip, t0, p0);
            skin(clip, t1, p1);
            skin(clip, t, pt);
            float error = 0.0f;
            for (uint32_t v = 0; v < nv; ++v)
                error = std::max(error, glm::length(pt[v] - (p1[v] + (p1[v] - p0[v]) * ((t - t1) / (t1 - t0)))));
            const float bound = type.extrapolationDrift(c, 0, t0, t1, t);
            INFO("clip " << c << " posed " << t0 << ", " << t1 << " shown " << t << ": error " << error << " bound "
                         << bound);
            // The sampled chords stand for the path between samples (as for the drift profile).
            CHECK(error <= bound * 1.001f + 1e-5f);
            ++checked;
            if (bound < type.driftBetween(c, t1, t)) ++tighter;
        }
        // Second order: tighter than the frozen hold's bound on most of these short holds.
        CHECK(tighter * 2 > checked);
    }
}
