// The skeleton layer on every bundled asset with clips, the BVH files and the clip-less
// male_base_mesh.glb. Set MLOD_SKELETON_REPORT=1 to print the per-threshold error tables.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "skeleton/skeleton_pose_error.hpp"
#include "skeleton/skeleton_test_helpers.hpp"
#include "mlod/fidelity/pose_space_error.hpp"
#include "mlod/io/import.hpp"
#include "mlod/skeleton/skeleton_lod.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

const char* const kAssetsWithClips[] = {
    "cesium-man/CesiumMan.glb",         "fox/Fox.glb",
    "quaternius-wizard/Wizard.glb",     "rigged-figure/RiggedFigure.glb",
    "rigged-simple/RiggedSimple.glb",   "robot-expressive/RobotExpressive.glb",
    "simple-skin/SimpleSkin.gltf",      "mocap-cmu-bvh/01_03.bvh",
    "mocap-cmu-bvh/131_01.bvh",         "mocap-cmu-bvh/131_02.bvh",
};

bool reporting() { return std::getenv("MLOD_SKELETON_REPORT") != nullptr; }

// Bind pose through the reduced palette, GPU path (weights unchanged) and CPU path (merged).
double bindError(const Asset& a, const ReducedSkeleton& r) {
    const uint32_t nj = a.skeleton.jointCount(), nv = a.mesh.vertexCount();
    std::vector<Mat4> model(nj), palette(nj);
    for (uint32_t k = 0; k < r.kept_count; ++k) model[k] = glm::inverse(a.skeleton.inverse_bind[r.kept[k]]);
    reducedSkinningPalette(a.skeleton, r, model.data(), palette.data());
    SkinnedMesh merged = a.mesh;
    remapMeshInfluences(a.mesh, r, merged.joints.data(), merged.weights.data());
    std::vector<Vec3> gpu(nv), cpu(nv);
    skinMesh(a.mesh, palette.data(), gpu.data(), nullptr);
    skinMesh(merged, palette.data(), cpu.data(), nullptr);
    double worst = 0.0;
    for (uint32_t v = 0; v < nv; ++v) {
        worst = std::max(worst, static_cast<double>(glm::length(gpu[v] - a.mesh.positions[v])));
        worst = std::max(worst, static_cast<double>(glm::length(cpu[v] - a.mesh.positions[v])));
    }
    return worst / test::bindDiagonal(a.mesh);
}

}  // namespace

TEST_CASE("skeleton layer on every bundled asset with clips", "[skeleton]") {
    for (const char* file : kAssetsWithClips) {
        if (!test::swept(file)) continue;
        const std::string path = test::assetPath(file);
        INFO(file);
        Asset a;
        test::CapturedLog log;
        REQUIRE(loadAsset(path.c_str(), ImportOptions{}, log.logger(), a) == Result::Ok);
        REQUIRE(!a.clips.empty());
        SkeletonLod lod, held;
        REQUIRE(lod.build(a, test::paperMode(), log.logger()) == Result::Ok);
        REQUIRE(held.build(a, log.logger()) == Result::Ok);
        CHECK(log.count(LogLevel::Error) == 0);
        const SkeletalGraph& g = lod.graph();

        // Every clip's energies are finite; a clip that moves something moves a joint.
        for (uint32_t c = 0; c < a.clips.size(); ++c)
            for (uint32_t j = 0; j < a.skeleton.jointCount(); ++j) CHECK(std::isfinite(lod.clipEnergies(c)[j]));

        uint32_t mst_differ = 0;
        for (int32_t clip = kAllClips; clip < static_cast<int32_t>(a.clips.size()); ++clip) {
            INFO("clip " << clip);
            CHECK(test::sweepProblems(lod, clip).empty());
            CHECK(test::sweepProblems(held, clip).empty());
            mst_differ += test::mstDisagreements(g, lod.dropOrder(clip));
        }
        if (reporting()) {
            uint32_t minor = 0;
            for (uint32_t j = 0; j < a.skeleton.jointCount(); ++j) minor += g.removable(j);
            // Whether the skin's bind pose (inverse binds) matches the node rest pose (bind_local)
            // up to one common transform: the spread of rest_model(j) * inverse_bind(j) over joints.
            std::vector<Mat4> rest(a.skeleton.jointCount());
            localToModel(a.skeleton, a.skeleton.bind_local.data(), rest.data());
            const Mat4 common = rest[0] * a.skeleton.inverse_bind[0];
            double mismatch = 0.0;
            for (uint32_t j = 0; j < a.skeleton.jointCount(); ++j) {
                const Mat4 m = rest[j] * a.skeleton.inverse_bind[j];
                for (int c = 0; c < 4; ++c)
                    for (int row = 0; row < 4; ++row)
                        mismatch = std::max(mismatch, std::fabs(static_cast<double>(m[c][row] - common[c][row])));
            }
            std::vector<ClosureEdge> closure;
            closureEdges(g, closure);
            std::printf("%-40s joints %3u minor %3u chains %3zu closure %4zu levels(all) %3u mst-differ %u rest-vs-bind %.2e\n", file,
                        a.skeleton.jointCount(), minor, g.subChains().size(), closure.size(),
                        lod.dropOrder(kAllClips).levelCount(), mst_differ, mismatch);
        }
        if (!a.hasMesh()) continue;  // BVH: skeleton and motion only

        ReducedSkeleton r;
        r.resize(a.skeleton.jointCount());
        for (float t : {0.0f, 0.1f, 0.25f, 0.5f, 0.75f, 1.0f}) {
            REQUIRE(lod.extract(0, t, r, log.logger()) == Result::Ok);
            INFO("t " << t << " kept " << r.kept_count);
            CHECK(bindError(a, r) < 1e-5);
            const test::PoseError e = test::skeletonPoseError(a, g, r, a.clips[0]);
            // Nothing removed: bit-identical to the reference. Removing more is NOT always worse on
            // real clips (counter-rotating joints, see "counter-rotation" below), so no monotony check here.
            if (t == 0.0f) CHECK(e.max == 0.0);
            if (reporting())
                std::printf("  %-30s t %.2f kept %3u/%3u  rms %.3e  max %.3e\n", a.clips[0].name.c_str(), t,
                            r.kept_count, a.skeleton.jointCount(), e.rms, e.max);
        }
    }
}

TEST_CASE("an asset without clips: zero energies, a warning, extraction still works", "[skeleton]") {
    const std::string path = test::assetPath("male-base-mesh/male_base_mesh.glb");
    Asset a;
    test::CapturedLog log;
    REQUIRE(loadAsset(path.c_str(), ImportOptions{}, log.logger(), a) == Result::Ok);
    REQUIRE(a.clips.empty());
    SkeletonLod lod;
    REQUIRE(lod.build(a, log.logger()) == Result::Ok);
    CHECK(log.count(LogLevel::Warning) >= 1);
    CHECK(log.contains("no clips"));
    CHECK(log.contains("male_base_mesh.glb"));
    for (uint32_t j = 0; j < a.skeleton.jointCount(); ++j) CHECK(lod.clipEnergies(kAllClips)[j] == 0.0f);
    CHECK(test::sweepProblems(lod, kAllClips).empty());  // no clip: both modes hold the bind pose
    ReducedSkeleton r;
    r.resize(a.skeleton.jointCount());
    for (float t : {0.0f, 0.5f, 1.0f}) {
        REQUIRE(lod.extract(kAllClips, t, r, log.logger()) == Result::Ok);
        CHECK(bindError(a, r) < 1e-5);
    }
    CHECK(r.kept_count < a.skeleton.jointCount());
    // foot.L has two children (toe, heel): a branching MINOR joint; removing it hangs both on its ancestor.
    test::CapturedLog missing;
    int32_t clip = 0;
    CHECK(SkeletonLod::findClip(a, "Walk", missing.logger(), clip) == Result::NotFound);
    CHECK(missing.contains("'Walk'"));
}

namespace {

// A PaletteSource that poses the reduced skeleton by the clip (the fidelity metric's hook).
struct ReducedPalette {
    const Asset* asset;
    const SkeletalGraph* graph;
    const ReducedSkeleton* reduced;
    const Clip* clip;
    mutable std::vector<Transform> locals;
    mutable std::vector<Mat4> model;
    static void fill(const void* user, float time, const Mat4*, Mat4* out) {
        const ReducedPalette& p = *static_cast<const ReducedPalette*>(user);
        sampleKeptJoints(*p.clip, *p.reduced, time, false, p.locals.data());
        reducedLocalToModel(*p.graph, *p.reduced, p.locals.data(), p.model.data());
        reducedSkinningPalette(p.asset->skeleton, *p.reduced, p.model.data(), out);
    }
};

}  // namespace

TEST_CASE("surface pose-space error of the skeleton layer (fidelity metric)", "[skeleton]") {
    const bool full_report = reporting();
    std::vector<const char*> files{"cesium-man/CesiumMan.glb"};
    if (full_report) files = {"cesium-man/CesiumMan.glb", "fox/Fox.glb", "quaternius-wizard/Wizard.glb",
                              "robot-expressive/RobotExpressive.glb"};
    for (const char* file : files) {
        INFO(file);
        Asset a;
        const std::string path = test::assetPath(file);
        REQUIRE(loadAsset(path.c_str(), ImportOptions{}, Logger{}, a) == Result::Ok);
        SkeletonLod lod;
        REQUIRE(lod.build(a, Logger{}) == Result::Ok);
        ReducedSkeleton r;
        r.resize(a.skeleton.jointCount());
        ReducedPalette source{&a, &lod.graph(), &r, &a.clips[0],
                              std::vector<Transform>(a.skeleton.bind_local.begin(), a.skeleton.bind_local.end()),
                              std::vector<Mat4>(a.skeleton.jointCount())};
        Character original{&a.skeleton, &a.mesh, {}};
        Character candidate{&a.skeleton, &a.mesh, {}};
        candidate.palette.fn = ReducedPalette::fill;
        candidate.palette.user = &source;
        candidate.palette.palette_size = a.skeleton.jointCount();
        PoseSpaceOptions options;
        options.max_frames = full_report ? 24 : 4;
        for (float t : {0.0f, 0.5f, 1.0f}) {
            REQUIRE(lod.extract(0, t, r, Logger{}) == Result::Ok);
            PoseSpaceError e;
            test::CapturedLog log;
            REQUIRE(poseSpaceError(original, candidate, &a.clips[0], options, log.logger(), e) == Result::Ok);
            if (t == 0.0f) CHECK(e.max_rel < 1e-5);  // the metric's own float noise
            if (t > 0.0f) CHECK(e.max_rel > 1e-4);    // CesiumMan's clip moves its MINOR joints
            if (full_report)
                std::printf("%-40s surface  t %.2f kept %3u/%3u  rms %.3e  max %.3e (of bind diag)\n", file, t,
                            r.kept_count, a.skeleton.jointCount(), e.rms_rel, e.max_rel);
        }
    }
}
