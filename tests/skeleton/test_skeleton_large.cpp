// Issue 14 item 3: every skeleton stage is O(joints) in memory and bounded in time. A
// 20,001-joint chain (the depth that took more than 60 s with a stored transitive closure)
// and a 20,001-joint comb (a MINOR spine with a leaf on every joint: sub-chains sharing
// joints) build, extract and evaluate in seconds. Under AddressSanitizer, which checks memory
// and not growth, the rigs have 4,001 joints (the release build runs the full size).
#include <catch2/catch.hpp>

#include <vector>

#include "support/address_sanitizer.hpp"

#include "skeleton/skeleton_test_helpers.hpp"
#include "mlod/skeleton/skeleton_lod.hpp"
#include "mlod/skeleton/skeleton_pose.hpp"

using namespace mlod;

namespace {

// A chain (comb = false) or a spine with one leaf per spine joint, a small bend animated on
// every joint over 8 keys. No mesh: errors are measured on the joint positions.
void makeDeep(Asset& a, uint32_t joints, bool comb) {
    int32_t spine = kNoParent;
    while (a.skeleton.jointCount() < joints) {
        const uint32_t j = test::addBoneJoint(a.skeleton, "s", spine, Vec3(0, spine == kNoParent ? 0.0f : 0.01f, 0));
        spine = static_cast<int32_t>(j);
        if (comb && a.skeleton.jointCount() < joints) test::addBoneJoint(a.skeleton, "t", spine, Vec3(0.01f, 0, 0));
    }
    const uint32_t n = a.skeleton.jointCount();
    a.skeleton.rotation_range.assign(n, Vec3(kPi));
    Clip clip;
    clip.name = "bend";
    clip.key_count = 8;
    clip.duration = 7.0f / clip.sample_rate;
    for (uint32_t k = 0; k < clip.key_count; ++k)
        for (uint32_t j = 0; j < n; ++j) {
            Transform t = a.skeleton.bind_local[j];
            t.rotation = glm::angleAxis(0.001f * static_cast<float>((k + j) % 5), Vec3(0, 0, 1));
            clip.keys.push_back(t);
        }
    a.clips.push_back(std::move(clip));
}

constexpr uint32_t kDeepJoints = MLOD_TEST_UNDER_ASAN ? 4001 : 20001;

void checkDeep(bool comb) {
    Asset a;
    makeDeep(a, kDeepJoints, comb);
    const uint32_t n = a.skeleton.jointCount();
    REQUIRE(validateAsset(a, "deep", Logger{}) == Result::Ok);
    for (const SkeletonLodOptions& options : {SkeletonLodOptions{}, test::paperMode()}) {
        SkeletonLod lod;
        REQUIRE(lod.build(a, options, Logger{}) == Result::Ok);
        for (int32_t clip : {kAllClips, 0}) {
            const uint32_t levels = lod.levelCount(clip);
            CHECK(levels >= 2);
            CHECK(levels <= kMaxSkeletonLevels);
            for (uint32_t l = 1; l < levels; ++l) {
                CHECK(lod.levelError(clip, l).rms_m >= lod.levelError(clip, l - 1).rms_m);
                CHECK(lod.levelError(clip, l).max_m >= lod.levelError(clip, l - 1).max_m);
            }
            CHECK(lod.levelError(clip, levels - 1).max_m > 0.0f);  // removing bent joints moves the tip
        }
        // Extraction and a palette at the coarsest level: one pass each.
        ReducedSkeleton r;
        r.resize(n);
        REQUIRE(lod.extract(0, 1.0f, r, Logger{}) == Result::Ok);
        CHECK(r.kept_count <= n / 2 + 2);  // chain: root and tip; comb: the leaves and the spine ends
        std::vector<Transform> locals(a.skeleton.bind_local.begin(), a.skeleton.bind_local.end());
        std::vector<Mat4> model(n), palette(n);
        sampleKeptJoints(a.clips[0], r, 0.1f, true, locals.data());
        reducedLocalToModel(lod.graph(), r, locals.data(), model.data());
        reducedSkinningPalette(a.skeleton, r, model.data(), palette.data());
        CHECK(isFinite(palette[n - 1]));
    }
    // Sub-chains are stored by their ends: O(joints) whatever the sharing.
    SkeletalGraph g;
    REQUIRE(g.build(a.skeleton, Logger{}) == Result::Ok);
    CHECK(g.subChains().size() <= n);
}

}  // namespace

TEST_CASE("a 20,001-joint chain builds, reduces and poses in O(joints)", "[skeleton][large]") { checkDeep(false); }

TEST_CASE("a 20,001-joint comb builds, reduces and poses in O(joints)", "[skeleton][large]") { checkDeep(true); }
