// Local-to-model's slot schedule (ReducedSkeleton::planGroups): every kept joint in one slot,
// parents in earlier slots, the group kinds right, and the model matrices bit for bit what
// one joint at a time in compact order gives, over every level of both modes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "mlod/core/pose.hpp"
#include "mlod/skeleton/skeleton_lod.hpp"
#include "mlod/skeleton/skeleton_pose.hpp"
#include "skeleton/skeleton_test_helpers.hpp"
#include "support/generated_rigs.hpp"

using namespace mlod;

namespace {

// The same level evaluated in compact order through the tested path (every group marked
// kGroupRoot: per-lane root and fold tests), as local-to-model ran before the schedule.
void compactOrderModel(const SkeletalGraph& g, const ReducedSkeleton& r, const Transform* locals, Mat4* model) {
    ReducedSkeleton c = r;
    for (uint32_t s = 0; s < r.kept_count; ++s) {
        c.slot_compact[s] = static_cast<uint16_t>(s);
        c.slot_joint[s] = r.kept[s];
        c.slot_parent[s] = r.kept_parent[s];
    }
    std::fill(c.kept_group.begin(), c.kept_group.end(), ReducedSkeleton::kGroupRoot);
    reducedLocalToModel(g, c, locals, model);
}

std::string scheduleProblems(const ReducedSkeleton& r) {
    std::string problems;
    std::vector<int> slot_of(r.kept_count, -1);
    for (uint32_t s = 0; s < r.kept_count; ++s) {
        const uint32_t k = r.slot_compact[s];
        if (k >= r.kept_count || slot_of[k] != -1) return "slot " + std::to_string(s) + " repeats or leaves the kept joints\n";
        slot_of[k] = static_cast<int>(s);
        if (r.slot_joint[s] != r.kept[k] || r.slot_parent[s] != r.kept_parent[k])
            problems += "slot " + std::to_string(s) + " copies the wrong joint\n";
    }
    for (uint32_t k = 0; k < r.kept_count; ++k)
        if (r.kept_parent[k] != kNoParent && slot_of[r.kept_parent[k]] >= slot_of[k])
            problems += "the parent of compact " + std::to_string(k) + " comes in a later slot\n";
    for (uint32_t s0 = 0; s0 < r.kept_count; s0 += 4) {
        bool plain = r.kept_count - s0 >= 4, fold = false;
        for (uint32_t s = s0; s < s0 + 4 && s < r.kept_count; ++s) {
            fold = fold || r.kept_fold[r.slot_compact[s]] >= 0;
            plain = plain && r.slot_parent[s] != kNoParent && r.kept_fold[r.slot_compact[s]] < 0;
        }
        const uint8_t want = fold ? ReducedSkeleton::kGroupFold : plain ? ReducedSkeleton::kGroupPlain : ReducedSkeleton::kGroupRoot;
        if (r.kept_group[s0 / 4] != want) problems += "group " + std::to_string(s0 / 4) + " has the wrong kind\n";
    }
    return problems;
}

}  // namespace

TEST_CASE("local-to-model schedule: parents first, right group kinds, compact order's bits on every level",
          "[skeleton][pose]") {
    Asset a;
    test::makeBiped(a);
    const uint32_t nj = a.skeleton.jointCount();
    std::vector<Transform> locals(nj);
    sampleClip(a.clips[0], nj, 0.4f, true, locals.data());
    uint32_t reordered = 0, plain = 0, folded = 0, levels = 0;
    for (const bool paper : {false, true}) {
        INFO((paper ? "paper mode" : "default"));
        SkeletonLod lod;
        REQUIRE(lod.build(a, paper ? test::paperMode() : SkeletonLodOptions{}, Logger{}) == Result::Ok);
        ReducedSkeleton r;
        r.resize(nj);
        for (uint32_t l = 0; l < lod.dropOrder(kAllClips).levelCount(); ++l) {
            INFO("level " << l);
            lod.extractLevel(kAllClips, l, r);
            CHECK(scheduleProblems(r).empty());
            std::vector<Mat4> want(nj, Mat4(5.5f)), got(nj, Mat4(5.5f));
            compactOrderModel(lod.graph(), r, locals.data(), want.data());
            reducedLocalToModel(lod.graph(), r, locals.data(), got.data());
            CHECK(std::memcmp(want.data(), got.data(), sizeof(Mat4) * nj) == 0);
            for (uint32_t s = 0; s < r.kept_count; ++s) reordered += r.slot_compact[s] != s;
            for (uint32_t g = 0; 4 * g < r.kept_count; ++g) {
                plain += r.kept_group[g] == ReducedSkeleton::kGroupPlain;
                folded += r.kept_group[g] == ReducedSkeleton::kGroupFold;
            }
            ++levels;
        }
    }
    CHECK(levels >= 4);
    CHECK(reordered > 0);  // the schedule differs from compact order somewhere, so the bits test means something
    CHECK(plain > 0);
    CHECK(folded > 0);
}
