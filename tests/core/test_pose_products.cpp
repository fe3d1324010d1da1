// The pose path's palette products on every ISA this CPU runs (sdk/src/simd/pose): each
// gives the baseline's bits, the baseline gives glm's product (mul4) and the affine one.
#include <catch2/catch.hpp>

#include <cstring>
#include <vector>

#include "mlod/core/math.hpp"
#include "simd/pose/pose_products.hpp"
#include "support/signed_zero_values.hpp"

using namespace mlod;
using simd::PoseIsa;

namespace {

using Values = test::SignedZeroValues;

bool sameBits(const Mat4& a, const Mat4& b) { return std::memcmp(&a, &b, sizeof(Mat4)) == 0; }

constexpr uint32_t kJoints = 41, kKept = 17;

// A reduced palette's inputs: joints 0..kKept-1 kept (compact = index), the rest removed,
// runs of them under one ancestor (batched) and some ancestors revisited later, some merged,
// some right factors not affine.
struct Case {
    std::vector<Mat4> model, inv_bind, removed_bind;
    std::vector<uint16_t> kept, removed, compact, merge;
    Case() {
        Values v;
        for (uint32_t k = 0; k < kKept; ++k) model.push_back(v.matrix(true));
        for (uint32_t j = 0; j < kJoints; ++j) {
            inv_bind.push_back(v.matrix(j % 5 != 0));
            removed_bind.push_back(v.matrix(j % 7 != 3));
            compact.push_back(static_cast<uint16_t>(j < kKept ? j : (j / 3) % 4 + (j > 30 ? 1 : 0)));
            merge.push_back(static_cast<uint16_t>(j < kKept || j % 6 != 1 ? j : compact.back()));
            if (j < kKept) kept.push_back(static_cast<uint16_t>((j * 5) % kKept));  // a permutation
            else removed.push_back(static_cast<uint16_t>(j));
        }
    }
    simd::HeldEntries held(std::vector<Mat4>& palette, bool copy_merged) const {
        simd::HeldEntries h;
        h.model = &model[0][0][0];
        h.removed_bind = &removed_bind[0][0][0];
        h.removed = removed.data();
        h.compact = compact.data();
        h.merge = merge.data();
        h.count = static_cast<uint32_t>(removed.size());
        h.copy_merged = copy_merged;
        h.palette = &palette[0][0][0];
        return h;
    }
};

Mat4 sentinel() { return Mat4(7.25f); }

// Every output of one ISA: the full palette (no index), the kept entries (indexed) then the
// held entries with and without merged copies.
std::vector<Mat4> run(PoseIsa isa, const Case& c) {
    const simd::PoseProducts& p = simd::poseProducts(isa);
    std::vector<Mat4> full(kKept, sentinel()), reduced(kJoints, sentinel()), merged(kJoints, sentinel());
    p.palette(&c.model[0][0][0], &c.inv_bind[0][0][0], nullptr, kKept, &full[0][0][0]);
    for (std::vector<Mat4>* out : {&reduced, &merged}) {
        p.palette(&c.model[0][0][0], &c.inv_bind[0][0][0], c.kept.data(), kKept, &(*out)[0][0][0]);
        p.held(c.held(*out, out == &reduced));
    }
    full.insert(full.end(), reduced.begin(), reduced.end());
    full.insert(full.end(), merged.begin(), merged.end());
    return full;
}

}  // namespace

TEST_CASE("pose products: the baseline is glm's product (kept), the affine one (held) and copies (merged)",
          "[core][pose]") {
    const Case c;
    const std::vector<Mat4> got = run(PoseIsa::Baseline, c);
    for (uint32_t i = 0; i < kKept; ++i) CHECK(sameBits(got[i], c.model[i] * c.inv_bind[i]));
    const Mat4* reduced = got.data() + kKept;
    const Mat4* merged = reduced + kJoints;
    for (uint32_t k = 0; k < kKept; ++k) {
        const Mat4 want = c.model[k] * c.inv_bind[c.kept[k]];
        CHECK(sameBits(reduced[c.kept[k]], want));
        CHECK(sameBits(merged[c.kept[k]], want));
    }
    uint32_t held = 0, copies = 0, general = 0;
    for (uint16_t r : c.removed) {
        if (c.merge[r] != r) {
            CHECK(sameBits(reduced[r], reduced[c.merge[r]]));
            CHECK(sameBits(merged[r], sentinel()));  // the merged palette leaves them alone
            ++copies;
            continue;
        }
        const Mat4 want = c.model[c.compact[r]] * c.removed_bind[r];
        const Mat4& b = c.removed_bind[r];
        const bool affine = b[0][3] == 0.0f && b[1][3] == 0.0f && b[2][3] == 0.0f && b[3][3] == 1.0f;
        if (affine) CHECK(reduced[r] == want);  // equal but for the sign of zeros
        else CHECK(sameBits(reduced[r], want));
        CHECK(sameBits(merged[r], reduced[r]));
        ++held;
        general += !affine;
    }
    CHECK(held >= 15);
    CHECK(copies >= 3);
    CHECK(general >= 2);
}

TEST_CASE("pose products: every ISA this CPU runs gives the baseline's bits", "[core][pose]") {
    const Case c;
    const std::vector<Mat4> want = run(PoseIsa::Baseline, c);
    CHECK(simd::poseIsaAvailable(PoseIsa::Baseline));
    CHECK(simd::poseIsaAvailable(simd::bestPoseIsa()));
    uint32_t ran = 0;
    for (uint32_t i = 1; i < simd::kPoseIsaCount; ++i) {
        const PoseIsa isa = static_cast<PoseIsa>(i);
        if (!simd::poseIsaAvailable(isa)) continue;
        INFO(simd::poseIsaName(isa));
        const std::vector<Mat4> got = run(isa, c);
        REQUIRE(got.size() == want.size());
        uint32_t differ = 0;
        for (size_t e = 0; e < got.size(); ++e) differ += !sameBits(got[e], want[e]);
        CHECK(differ == 0);
        ++ran;
    }
    if (ran == 0) WARN("no ISA past the baseline on this CPU: only the baseline was checked");
}
