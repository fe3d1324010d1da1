// A character type's skeleton hold (CharacterTypeOptions::skeleton_hold): by default the Curve
// hold, a reduced skeleton per (clip, level, hold window); the crowd poses the window of its
// time (docs/skeleton_lod.md "A hold that varies over the clip").
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "mlod/core/pose.hpp"
#include "mlod/offline/character_type.hpp"
#include "mlod/offline/type_cache.hpp"
#include "mlod/skeleton/skeleton_pose.hpp"
#include "support/generated_rigs.hpp"
#include "support/stepped_tube.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

// Largest skinned displacement, over every key, of the type's coarsest skeleton level posed as
// the crowd poses it (the reduced skeleton of each key's hold window) against full detail.
double coarsestError(const Asset& a, const CharacterType& type) {
    const uint32_t nj = a.skeleton.jointCount(), nv = a.mesh.vertexCount();
    const Clip& clip = a.clips[0];
    const uint32_t level = type.levelCount(0u) - 1;
    std::vector<Transform> locals(nj), reduced_locals(a.skeleton.bind_local.begin(), a.skeleton.bind_local.end());
    std::vector<Mat4> model(nj), palette(nj), reduced_model(nj), reduced_palette(nj);
    std::vector<Vec3> full(nv), lod(nv);
    double worst = 0.0;
    for (uint32_t k = 0; k < clip.key_count; ++k) {
        const float time = clip.keyTime(k);
        const ReducedSkeleton& r = type.reducedSkeleton(0, level, type.holdWindowAt(0, time, false));
        sampleClip(clip, nj, time, false, locals.data());
        localToModel(a.skeleton, locals.data(), model.data());
        skinningPalette(a.skeleton, model.data(), palette.data());
        skinMesh(a.mesh, palette.data(), full.data(), nullptr);
        sampleKeptJoints(clip, r, time, false, reduced_locals.data());
        reducedLocalToModel(type.skeletonLod().graph(), r, reduced_locals.data(), reduced_model.data());
        reducedSkinningPalette(a.skeleton, r, reduced_model.data(), reduced_palette.data());
        skinMesh(a.mesh, reduced_palette.data(), lod.data(), nullptr);
        for (uint32_t v = 0; v < nv; ++v) worst = std::max(worst, static_cast<double>(glm::length(full[v] - lod[v])));
    }
    return worst;
}

}  // namespace

TEST_CASE("character type: the curve hold by default, a reduced skeleton per hold window", "[offline][curve_hold]") {
    Asset a;
    test::makeSteppedTube(a, 48);
    CharacterType curve, fitted;
    REQUIRE(curve.build(a, CharacterTypeOptions{}, "stepped tube", Logger{}) == Result::Ok);
    CharacterTypeOptions fit_options;
    fit_options.skeleton_hold = SkeletonHold::Fitted;
    REQUIRE(fitted.build(a, fit_options, "stepped tube", Logger{}) == Result::Ok);
    REQUIRE(curve.holdWindows() == kHoldCurveKeys);
    REQUIRE(fitted.holdWindows() == 1);
    for (uint32_t k = 0; k < a.clips[0].key_count; ++k)
        CHECK(curve.holdWindowAt(0, a.clips[0].keyTime(k), false) == k * kHoldCurveKeys / a.clips[0].key_count);
    // The windows share joints and merge; the tip's held entry differs between them.
    const uint32_t last = curve.levelCount(0u) - 1;
    const ReducedSkeleton& w0 = curve.reducedSkeleton(0, last, 0);
    REQUIRE(w0.kept_count == 1);
    for (uint32_t w = 1; w < kHoldCurveKeys; ++w) {
        const ReducedSkeleton& rw = curve.reducedSkeleton(0, last, w);
        CHECK(rw.kept_count == w0.kept_count);
        CHECK(std::equal(rw.merge.begin(), rw.merge.end(), w0.merge.begin()));
        CHECK(std::memcmp(&rw.removed_bind[2], &w0.removed_bind[2], sizeof(Mat4)) != 0);
    }
    // Posed as the crowd poses it, the curve follows the steps; the fitted constant cannot.
    const double diag = 3.0;  // the tube: 3 joints of length 1
    CHECK(coarsestError(a, curve) < 1e-5 * diag);
    CHECK(coarsestError(a, fitted) > 1e-2 * diag);
    CHECK(curve.levelError(0u, 0, last).max_m < fitted.levelError(0u, 0, last).max_m);
    // Through the type cache: the loaded type poses every window as the built one (bit for bit).
    std::vector<unsigned char> bytes(typeCacheSize(curve));
    REQUIRE(writeTypeCache(curve, bytes.data(), bytes.size(), Logger{}) == Result::Ok);
    CharacterType loaded;
    REQUIRE(loadTypeCache(bytes.data(), bytes.size(), InputLimits{}, "stepped.mlod", Logger{}, loaded) == Result::Ok);
    REQUIRE(loaded.holdWindows() == kHoldCurveKeys);
    CHECK(coarsestError(a, loaded) == coarsestError(a, curve));
    {
        const uint32_t nj = a.skeleton.jointCount();
        std::vector<Transform> la(a.skeleton.bind_local.begin(), a.skeleton.bind_local.end()), lb = la;
        std::vector<Mat4> ma(nj), mb(nj), pa(nj), pb(nj);
        for (uint32_t w = 0; w < kHoldCurveKeys; ++w) {
            const float time = a.clips[0].keyTime(w * a.clips[0].key_count / kHoldCurveKeys);
            const ReducedSkeleton& ra = curve.reducedSkeleton(0, last, w);
            const ReducedSkeleton& rb = loaded.reducedSkeleton(0, last, w);
            sampleKeptJoints(a.clips[0], ra, time, false, la.data());
            sampleKeptJoints(a.clips[0], rb, time, false, lb.data());
            reducedLocalToModel(curve.skeletonLod().graph(), ra, la.data(), ma.data());
            reducedLocalToModel(loaded.skeletonLod().graph(), rb, lb.data(), mb.data());
            reducedSkinningPalette(a.skeleton, ra, ma.data(), pa.data());
            reducedSkinningPalette(a.skeleton, rb, mb.data(), pb.data());
            CHECK(std::memcmp(pa.data(), pb.data(), sizeof(Mat4) * nj) == 0);
        }
    }
    // An unknown hold is refused, named.
    test::CapturedLog log;
    CharacterTypeOptions bad;
    bad.skeleton_hold = static_cast<SkeletonHold>(kSkeletonHoldCount);
    CharacterType none;
    CHECK(none.build(a, bad, "stepped tube", log.logger()) == Result::InvalidArgument);
    CHECK(log.contains("unknown skeleton hold"));
}

