// The edge step's near-tie rule (sdk/src/mesh/near_tie_rule.hpp): where the quadric keys of
// the best collapses tie, the one with the lowest pose-space surface error goes first.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <set>
#include <vector>

#include "mesh/mesh_test_util.hpp"
#include "mesh/patch_surface_error.hpp"
#include "mlod/fidelity/pose_space_error.hpp"
#include "mlod/mesh/mesh_lod.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

// A flat strip in the XY plane, `rows` + 1 rows of two vertices from y = -1 to 1, bent in its
// own plane (the two-joint rig's clip turns about Z): no pose lifts it off the plane, so every
// vertex's plane quadric is 0 and only the boundary planes cost (every vertex is on the
// boundary). The keys of the boundary collapses tie to rounding, their errors do not.
void makeFlatStrip(Asset& a, uint32_t rows, float width, float blend) {
    test::setupTwoJointRig(a);
    SkinnedMesh& m = a.mesh;
    m.resizeVertices((rows + 1) * 2, false, false);
    for (uint32_t j = 0; j <= rows; ++j)
        for (uint32_t i = 0; i < 2; ++i) {
            const uint32_t v = j * 2 + i;
            const float y = 2.0f * j / rows - 1.0f;
            m.positions[v] = Vec3(width * static_cast<float>(i), y, 0.0f);
            test::setBlendWeights(m, v, y, blend);
        }
    for (uint32_t j = 0; j < rows; ++j) {
        const uint32_t v = j * 2;
        m.indices.insert(m.indices.end(), {v, v + 1, v + 3, v, v + 3, v + 2});
    }
    normalizeInfluences(m, 2, "strip", Logger{}, nullptr);
}

// RMS pose-space error (as `mlod eval` measures it) of `indices` over the source's vertices.
double rmsError(const Asset& a, const std::vector<uint32_t>& indices) {
    SkinnedMesh candidate = a.mesh;
    candidate.indices.assign(indices.begin(), indices.end());
    candidate.materials.clear();
    const Character original{&a.skeleton, &a.mesh, {}}, reduced{&a.skeleton, &candidate, {}};
    PoseSpaceOptions o;
    o.max_frames = 0;
    o.sampling.samples = 4096;
    PoseSpaceError e;
    test::CapturedLog log;
    REQUIRE(ok(poseSpaceError(original, reduced, &a.clips[0], o, log.logger(), e)));
    return e.rms;
}

// Every single boundary half-edge collapse of the strip (an inner vertex, not one of the
// four corners, moves onto a boundary neighbour, one triangle dies, no triangle turns over):
// their index buffers. A corner's move costs 20x the others and is never among the tied.
std::vector<std::vector<uint32_t>> boundaryCollapses(const SkinnedMesh& m) {
    std::vector<std::vector<uint32_t>> out;
    const uint32_t nt = m.triangleCount();
    for (uint32_t t = 0; t < nt; ++t)
        for (uint32_t c = 0; c < 3; ++c) {
            const uint32_t a = m.indices[t * 3 + c], b = m.indices[t * 3 + (c + 1) % 3];
            uint32_t on_edge = 0;
            for (uint32_t u = 0; u < nt; ++u) {
                const uint32_t* k = &m.indices[u * 3];
                on_edge += (k[0] == a || k[1] == a || k[2] == a) && (k[0] == b || k[1] == b || k[2] == b);
            }
            if (on_edge != 1) continue;
            for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
                if (std::abs(m.positions[from].y) == 1.0f) continue;  // a corner
                std::vector<uint32_t> idx;
                bool flipped = false;
                for (uint32_t u = 0; u < nt; ++u) {
                    uint32_t k[3];
                    for (uint32_t j = 0; j < 3; ++j) k[j] = m.indices[u * 3 + j] == from ? to : m.indices[u * 3 + j];
                    if (k[0] == k[1] || k[1] == k[2] || k[2] == k[0]) continue;
                    const Vec3 n = glm::cross(m.positions[k[1]] - m.positions[k[0]], m.positions[k[2]] - m.positions[k[0]]);
                    flipped |= !(n.z > 1e-6f);
                    idx.insert(idx.end(), k, k + 3);
                }
                if (!flipped && idx.size() == (nt - 1) * 3) out.push_back(idx);
            }
        }
    return out;
}

}  // namespace

TEST_CASE("Mesh LoD near-tie rule: the patch error is the sampled distance both ways", "[mesh]") {
    // One pose: a unit right triangle against itself is 0; lifted by h it is 2 x area x h^2.
    const Vec3 tri[3] = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
    const Vec3 lifted[3] = {tri[0] + Vec3(0, 0, 0.1f), tri[1] + Vec3(0, 0, 0.1f), tri[2] + Vec3(0, 0, 0.1f)};
    CHECK(patchReplacementError(tri, 1, tri, 1, 1) == 0.0);
    CHECK(patchReplacementError(tri, 1, lifted, 1, 1) == Approx(2 * 0.5 * 0.01).epsilon(1e-5));
    // Poses add; a removed triangle the added patch does not cover counts by its distance.
    const Vec3 two[6] = {tri[0], tri[1], tri[2], lifted[0], lifted[1], lifted[2]};
    CHECK(patchReplacementError(two, 1, two, 1, 2) == Approx(0.0));
    CHECK(patchReplacementError(two, 1, tri, 1, 1) == 0.0);
    const Vec3 far[3] = {tri[0] + Vec3(5, 0, 0), tri[1] + Vec3(5, 0, 0), tri[2] + Vec3(5, 0, 0)};
    CHECK(patchReplacementError(tri, 1, far, 1, 1) > patchReplacementError(tri, 1, lifted, 1, 1));
}

TEST_CASE("Mesh LoD near-tie rule: tied boundary collapses go by their pose-space error", "[mesh]") {
    Asset a;
    makeFlatStrip(a, 4, 1.5f, 1.0f);  // 8 triangles, 10 vertices, all on the boundary
    MeshLodOptions o;
    o.eligibility = EligibilityRule::All;
    o.min_triangles = 1;
    MeshLod lod;
    test::CapturedLog log;
    REQUIRE(ok(buildMeshLod(a, o, "strip", log.logger(), lod)));
    REQUIRE(lod.recordCount() >= 2);
    REQUIRE(lod.triangleCountAtLevel(2) == 6);
    Array<uint32_t> level;
    Array<MaterialRange> ranges;
    extractLevelIndices(lod, 2, level, ranges);
    const double ours = rmsError(a, std::vector<uint32_t>(level.begin(), level.end()));
    // Every two boundary collapses in a row (the inner boundary vertices' keys tie to rounding);
    // their errors spread over 7x. Without the rule the build's two collapses measure 4.3x the best
    // pair's error here (1.23e-2 against 2.8e-3); with it 1.35x (3.8e-3: a greedy pair).
    double best = INFINITY, worst = 0.0;
    size_t pairs = 0;
    std::set<std::vector<std::array<uint32_t, 3>>> seen;
    SkinnedMesh once = a.mesh;
    for (const auto& first : boundaryCollapses(a.mesh)) {
        once.indices.assign(first.begin(), first.end());
        for (const auto& second : boundaryCollapses(once)) {
            // The same triangles reached in the other order are measured once.
            std::vector<std::array<uint32_t, 3>> key;
            for (size_t t = 0; t < second.size(); t += 3) {
                std::array<uint32_t, 3> k = {second[t], second[t + 1], second[t + 2]};
                std::rotate(k.begin(), std::min_element(k.begin(), k.end()), k.end());
                key.push_back(k);
            }
            std::sort(key.begin(), key.end());
            if (!seen.insert(key).second) continue;
            const double e = rmsError(a, second);
            best = std::min(best, e);
            worst = std::max(worst, e);
            ++pairs;
        }
    }
    INFO("ours " << ours << ", best " << best << ", worst " << worst << " over " << pairs << " pairs");
    REQUIRE(pairs >= 20);
    CHECK(worst > 3.0 * best);  // the choice matters
    CHECK(ours <= 1.5 * best);
}
