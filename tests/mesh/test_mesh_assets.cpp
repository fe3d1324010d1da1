// The bundled characters: every one builds, and the reachable ratio is known.
#include <catch2/catch.hpp>

#include <cstdlib>

#include <cstdio>
#include <string>

#include "mesh/mesh_test_util.hpp"
#include "mlod/fidelity/pose_space_error.hpp"
#include "mlod/io/import.hpp"
#include "mlod/mesh/mesh_lod.hpp"
#include "mlod/mesh/mesh_lod_state.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

struct BundledAsset {
    const char* path;
    float reachable;  // smallest ratio the default build reaches (measured; eligibility and borders stop it)
};

// SimpleSkin is 8 triangles, all on the boundary: nothing can collapse. RiggedSimple's
// cylinder keeps its caps' rings (valence limit and normal checks stop it at 70%).
const BundledAsset kAssets[] = {
    {"cesium-man/CesiumMan.glb", 0.5f},         {"rigged-figure/RiggedFigure.glb", 0.5f},
    {"rigged-simple/RiggedSimple.glb", 0.72f},  {"fox/Fox.glb", 0.5f},
    {"simple-skin/SimpleSkin.gltf", 1.0f},      {"robot-expressive/RobotExpressive.glb", 0.5f},
    {"quaternius-wizard/Wizard.glb", 0.5f},     {"male-base-mesh/male_base_mesh.glb", 0.5f},
};

bool loadBundled(const char* relative, Asset& a) {
    test::CapturedLog log;
    const std::string path = test::assetPath(relative);
    const Result r = loadAsset(path.c_str(), ImportOptions{}, log.logger(), a);
    INFO(log.joined());
    CHECK(ok(r));
    return ok(r);
}

}  // namespace

TEST_CASE("Mesh LoD builds on every bundled asset and reaches 50% where the mesh allows", "[mesh]") {
    for (const BundledAsset& b : kAssets) {
        INFO(b.path);
        Asset a;
        if (!loadBundled(b.path, a)) continue;
        for (const test::StepMode& mode : test::kStepModes) {
            INFO(mode.name);
            MeshLodOptions o;
            o.step = mode.step;
            o.cost = mode.cost;
            MeshLod lod;
            test::CapturedLog log;
            REQUIRE(ok(buildMeshLod(a, o, b.path, log.logger(), lod)));
            CHECK(lod.reachableRatio() <= b.reachable);
            MeshLodState s;
            s.init(lod);
            for (float ratio : {0.5f, 0.25f}) {
                REQUIRE(ok(s.setTriangleRatio(ratio)));
                REQUIRE(test::checkMeshInvariants(lod, s, lod.stats.boundary_edges, lod.stats.non_manifold_edges) == "");
            }
            REQUIRE(ok(s.setLevel(0)));
            std::vector<uint32_t> idx(a.mesh.indices.size());
            REQUIRE(ok(s.writeIndices(idx.data(), idx.size(), nullptr)));
            CHECK(idx == std::vector<uint32_t>(a.mesh.indices.begin(), a.mesh.indices.end()));
            const MeshLodMemory m = meshLodMemory(lod);
            CHECK(m.record_bytes + m.new_vertex_bytes <= 3 * m.source_bytes);
        }
    }
}

// Issue bound: the default build at 50% of the triangles (or the coarsest it reaches, when
// that is above 50%) stays within a stated pose-space error on every clip of every bundled
// asset. Errors are viewer-relative (rms / rest_diag: RobotExpressive stores its bind shape
// at 1/72 of its skinned size). Bound: rms_rel <= 1% and max_rel <= 7% of the size. Worst
// measured (docs/mesh_lod.md): RiggedFigure (256 triangles) 0.81% / 5.5%, Fox 0.53% / 4.6%;
// the others within 0.3% / 2.8%.
TEST_CASE("Default mesh LoD at 50% stays within the stated pose-space error on every bundled clip", "[mesh]") {
    constexpr double kRmsBound = 0.01, kMaxBound = 0.07;
    PoseSpaceOptions o;
    o.max_frames = 6;
    o.sampling.samples = 2048;
    for (const BundledAsset& b : kAssets) {
        INFO(b.path);
        Asset a;
        if (!loadBundled(b.path, a)) continue;
        MeshLod lod;
        REQUIRE(ok(buildMeshLod(a, MeshLodOptions{}, b.path, Logger{}, lod)));
        uint32_t level = 0;
        REQUIRE(ok(lod.levelForTriangleRatio(0.5f, &level)));
        SkinnedMesh reduced;
        extractLevelMesh(lod, level, reduced);
        const Character original{&a.skeleton, &a.mesh, {}};
        const Character candidate{&a.skeleton, &reduced, {}};
        const uint32_t clip_count = a.clips.empty() ? 1 : static_cast<uint32_t>(a.clips.size());
        for (uint32_t c = 0; c < clip_count; ++c) {
            PoseSpaceError e;
            REQUIRE(ok(poseSpaceError(original, candidate, a.clips.empty() ? nullptr : &a.clips[c], o, Logger{}, e)));
            const double scale = e.rest_diag > 0.0 ? e.diag / e.rest_diag : 1.0;
            INFO("clip " << c << " triangles " << reduced.triangleCount() << " rms_rel " << e.rms_rel * scale
                         << " max_rel " << e.max_rel * scale);
            CHECK(e.rms_rel * scale <= kRmsBound);
            CHECK(e.max_rel * scale <= kMaxBound);
            if (std::getenv("MLOD_PRINT_BOUNDS"))
                std::printf("%-40s clip %2u tris %6u rms_rel %.5f max_rel %.5f\n", b.path, c, reduced.triangleCount(),
                            e.rms_rel * scale, e.max_rel * scale);
        }
    }
}

// Measurement behind the default eligibility rule (docs/mesh_lod.md): pose-space error
// (ALGORITHMS.md 6) on every clip of every bundled asset at 50% and 25% of the triangles.
// Hidden (run with: mlod_tests_mesh "[mesh-measure]"); prints a table.
TEST_CASE("Measure eligibility rules and cost modes by pose-space error", "[.][mesh-measure]") {
    struct Mode {
        const char* name;
        EligibilityRule rule;
        CollapseCost cost;
    };
    const Mode modes[] = {{"blendzone/compact", EligibilityRule::BlendZoneLock, CollapseCost::Compactness},
                          {"literal/compact", EligibilityRule::PaperLiteral, CollapseCost::Compactness},
                          {"all/compact", EligibilityRule::All, CollapseCost::Compactness},
                          {"blendzone/quadric", EligibilityRule::BlendZoneLock, CollapseCost::PoseQuadric},
                          {"literal/quadric", EligibilityRule::PaperLiteral, CollapseCost::PoseQuadric},
                          {"all/quadric", EligibilityRule::All, CollapseCost::PoseQuadric}};
    std::printf("%-34s %-18s %6s %8s %8s %10s %10s\n", "asset", "mode", "ratio", "tris", "clips", "rms_rel", "max_rel");
    for (const BundledAsset& b : kAssets) {
        Asset a;
        if (!loadBundled(b.path, a)) continue;
        for (const Mode& mode : modes) {
            MeshLodOptions o;
            o.eligibility = mode.rule;
            o.cost = mode.cost;
            MeshLod lod;
            REQUIRE(ok(buildMeshLod(a, o, b.path, Logger{}, lod)));
            for (float ratio : {0.5f, 0.25f}) {
                uint32_t level = 0;
                REQUIRE(ok(lod.levelForTriangleRatio(ratio, &level)));
                SkinnedMesh reduced;
                extractLevelMesh(lod, level, reduced);
                const Character original{&a.skeleton, &a.mesh, {}};
                const Character candidate{&a.skeleton, &reduced, {}};
                double rms_sum = 0.0, max_rel = 0.0;
                const uint32_t clip_count = a.clips.empty() ? 1 : static_cast<uint32_t>(a.clips.size());
                for (uint32_t c = 0; c < clip_count; ++c) {
                    PoseSpaceError e;
                    const Clip* clip = a.clips.empty() ? nullptr : &a.clips[c];
                    REQUIRE(ok(poseSpaceError(original, candidate, clip, PoseSpaceOptions{}, Logger{}, e)));
                    const double scale = e.rest_diag > 0.0 ? e.diag / e.rest_diag : 1.0;  // viewer-relative
                    rms_sum += e.rms_rel * scale;
                    max_rel = std::max(max_rel, e.max_rel * scale);
                }
                std::printf("%-34s %-18s %6.2f %8u %8u %10.5f %10.5f\n", b.path, mode.name, ratio,
                            reduced.triangleCount(), clip_count, rms_sum / clip_count, max_rel);
            }
        }
    }
}
