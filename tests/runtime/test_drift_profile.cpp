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
    const uint32_t nj = a.skeleton.jointCount(), nv = a.mesh.vertexCount();
    std::vector<Transform> locals(nj);
    std::vector<Mat4> model(nj), palette(nj);
    auto skin = [&](const Clip& clip, float t, std::vector<Vec3>& out) {
        out.resize(nv);
        sampleClip(clip, nj, t, false, locals.data());
        localToModel(a.skeleton, locals.data(), model.data());
        skinningPalette(a.skeleton, model.data(), palette.data());
        skinMesh(a.mesh, palette.data(), out.data(), nullptr);
    };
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
