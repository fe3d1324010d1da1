// Extraction and pose evaluation are per-frame code: they must not allocate. This binary
// replaces the global operator new with a counting one (test-only global state). Under
// AddressSanitizer the sanitizer owns operator new, so this file compiles to nothing there.
#include <catch2/catch.hpp>

#include "support/address_sanitizer.hpp"
#if !MLOD_TEST_UNDER_ASAN

#include "support/counting_operator_new.hpp"
#include <vector>

#include "mlod/skeleton/skeleton_lod.hpp"
#include "mlod/skeleton/skeleton_pose.hpp"
#include "support/generated_rigs.hpp"

using namespace mlod;

TEST_CASE("extraction, pose evaluation and influence remap allocate nothing", "[skeleton]") {
    Asset a;
    test::makeBiped(a);
    SkeletonLod lod;
    REQUIRE(lod.build(a, Logger{}) == Result::Ok);
    const uint32_t nj = a.skeleton.jointCount();
    ReducedSkeleton r;
    r.resize(nj);
    std::vector<Transform> locals(a.skeleton.bind_local.begin(), a.skeleton.bind_local.end());
    std::vector<Mat4> model(nj), palette(nj);
    std::vector<uint16_t> joints(a.mesh.joints.size());
    std::vector<float> weights(a.mesh.weights.size());

    {  // the counter is live: a resize does count
        const long probe = g_allocations.load();
        ReducedSkeleton sized;
        sized.resize(nj);
        REQUIRE(g_allocations.load() > probe);
    }
    const long before = g_allocations.load();
    uint32_t kept_sum = 0;
    for (float t : {0.0f, 0.2f, 0.5f, 0.8f, 1.0f, 2.0f}) {  // 2.0: the error path logs, still no allocation
        if (!ok(lod.extract(kAllClips, t, r, Logger{}))) continue;
        kept_sum += r.kept_count;
        sampleKeptJoints(a.clips[0], r, 0.3f + t, true, locals.data());
        reducedLocalToModel(lod.graph(), r, locals.data(), model.data());
        reducedSkinningPalette(a.skeleton, r, model.data(), palette.data());
        remapMeshInfluences(a.mesh, r, joints.data(), weights.data());
    }
    const long during = g_allocations.load() - before;
    CHECK(during == 0);
    CHECK(kept_sum > 0);
}

#endif  // !MLOD_TEST_UNDER_ASAN
