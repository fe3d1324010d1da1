#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

#include "skeleton/skeleton_pose_error.hpp"
#include "skeleton/skeleton_test_helpers.hpp"
#include "mlod/core/pose.hpp"
#include "mlod/skeleton/skeleton_lod.hpp"
#include "mlod/skeleton/skeleton_pose.hpp"
#include "mlod/simd/skinning_kernels.hpp"
#include "mlod/simd/skinning_stream.hpp"
#include "support/generated_rigs.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

// The generated biped reduced at t = 0.6 and posed at 0.4 s: the reduced model matrices.
struct PosedBiped {
    Asset a;
    SkeletonLod lod;
    ReducedSkeleton r;
    std::vector<Mat4> model;

    explicit PosedBiped(const SkeletonLodOptions& options) {
        test::makeBiped(a);
        REQUIRE(lod.build(a, options, Logger{}) == Result::Ok);
        const uint32_t nj = a.skeleton.jointCount();
        r.resize(nj);
        REQUIRE(lod.extract(kAllClips, 0.6f, r, Logger{}) == Result::Ok);
        std::vector<Transform> locals(nj);
        model.resize(nj);
        sampleClip(a.clips[0], nj, 0.4f, true, locals.data());
        reducedLocalToModel(lod.graph(), r, locals.data(), model.data());
    }
};

// The bind pose skinned through a reduced skeleton, both GPU style (full palette, weights
// unchanged) and CPU style (merged weights); returns the worst distance to the bind shape.
double bindPoseError(const Asset& a, const SkeletalGraph& g, const ReducedSkeleton& r) {
    const uint32_t nj = a.skeleton.jointCount(), nv = a.mesh.vertexCount();
    std::vector<Mat4> model(nj), palette(nj);
    for (uint32_t k = 0; k < r.kept_count; ++k) model[k] = glm::inverse(a.skeleton.inverse_bind[r.kept[k]]);
    reducedSkinningPalette(a.skeleton, r, model.data(), palette.data());
    std::vector<Vec3> gpu(nv), cpu(nv), from_locals(nv);
    skinMesh(a.mesh, palette.data(), gpu.data(), nullptr);

    SkinnedMesh merged = a.mesh.positions.empty() ? SkinnedMesh{} : a.mesh;
    const uint32_t most = remapMeshInfluences(a.mesh, r, merged.joints.data(), merged.weights.data());
    CHECK(most <= a.mesh.max_influences);
    skinMesh(merged, palette.data(), cpu.data(), nullptr);

    // The same through pose evaluation of the bind locals (folds included).
    reducedLocalToModel(g, r, a.skeleton.bind_local.data(), model.data());
    reducedSkinningPalette(a.skeleton, r, model.data(), palette.data());
    skinMesh(a.mesh, palette.data(), from_locals.data(), nullptr);

    double worst = 0.0;
    for (uint32_t v = 0; v < nv; ++v) {
        worst = std::max(worst, static_cast<double>(glm::length(gpu[v] - a.mesh.positions[v])));
        worst = std::max(worst, static_cast<double>(glm::length(cpu[v] - a.mesh.positions[v])));
        worst = std::max(worst, static_cast<double>(glm::length(from_locals[v] - a.mesh.positions[v])));
    }
    return worst / test::bindDiagonal(a.mesh);
}

// The CPU path (merged influences) against the GPU path (original weights), both through
// the reduced palette at the clip's keys: the largest vertex distance, relative to the diagonal.
double cpuVsGpu(const Asset& a, const SkeletonLod& lod, const ReducedSkeleton& r, const Clip& clip) {
    const uint32_t nj = a.skeleton.jointCount(), nv = a.mesh.vertexCount();
    std::vector<Transform> locals(a.skeleton.bind_local.begin(), a.skeleton.bind_local.end());
    std::vector<Mat4> model(nj), palette(nj);
    SkinnedMesh merged = a.mesh;
    remapMeshInfluences(a.mesh, r, merged.joints.data(), merged.weights.data());
    std::vector<Vec3> gpu(nv), cpu(nv);
    double worst = 0.0;
    for (uint32_t k = 0; k < clip.key_count; ++k) {
        sampleKeptJoints(clip, r, clip.keyTime(k), false, locals.data());
        reducedLocalToModel(lod.graph(), r, locals.data(), model.data());
        reducedSkinningPalette(a.skeleton, r, model.data(), palette.data());
        skinMesh(a.mesh, palette.data(), gpu.data(), nullptr);
        skinMesh(merged, palette.data(), cpu.data(), nullptr);
        for (uint32_t v = 0; v < nv; ++v) worst = std::max(worst, static_cast<double>(glm::length(gpu[v] - cpu[v])));
    }
    return worst / test::bindDiagonal(a.mesh);
}

void checkLayerOnRig(const Asset& a, const char* what, const SkeletonLodOptions& options) {
    SkeletonLod lod;
    REQUIRE(lod.build(a, options, Logger{}) == Result::Ok);
    const bool paper = options.hold == SkeletonHold::BindPose;
    const SkeletalGraph& g = lod.graph();
    const bool report = std::getenv("MLOD_SKELETON_REPORT") != nullptr;
    for (int32_t clip = kAllClips; clip < static_cast<int32_t>(a.clips.size()); ++clip) {
        const DropOrder& order = lod.dropOrder(clip);
        INFO(what << (paper ? " paper" : " held") << " clip " << clip);
        CHECK(test::sweepProblems(lod, clip).empty());
        ReducedSkeleton r;
        r.resize(a.skeleton.jointCount());
        test::PoseError previous;
        for (uint32_t level = 0; level < order.levelCount(); ++level) {
            lod.extractLevel(clip, level, r);
            INFO("level " << level << " kept " << r.kept_count);
            // Bind freeze: the bind pose is reproduced exactly, every removed joint merges.
            if (a.hasMesh() && paper) CHECK(bindPoseError(a, g, r) < 1e-5);
            if (a.hasMesh() && clip != kAllClips) CHECK(cpuVsGpu(a, lod, r, a.clips[clip]) < 1e-6);
            // Merged weights: only kept joints, sorted, still summing to 1.
            for (uint32_t v = 0; v < a.mesh.vertexCount(); ++v) {
                uint16_t joints[kMaxInfluences];
                float weights[kMaxInfluences];
                const size_t base = static_cast<size_t>(v) * kMaxInfluences;
                remapInfluences(r, &a.mesh.joints[base], &a.mesh.weights[base], joints, weights);
                float sum = 0.0f;
                for (uint32_t s = 0; s < kMaxInfluences; ++s) {
                    sum += weights[s];
                    if (weights[s] > 0.0f) CHECK((r.isKept(joints[s]) || (!paper && r.merge[joints[s]] == joints[s])));
                    if (s > 0) CHECK(weights[s] <= weights[s - 1]);
                }
                CHECK(sum == Approx(1.0f).margin(1e-6));
            }
            if (clip == kAllClips || !a.hasMesh()) continue;
            const test::PoseError e = test::skeletonPoseError(a, g, r, a.clips[clip]);
            if (level == 0) CHECK(e.max == 0.0);  // nothing removed: bit-identical to the reference
            // Removing more joints never brings the mesh closer (tolerance: float noise); the
            // build's measured errors agree (made non-decreasing, so at least this level's).
            CHECK(e.max >= previous.max - 1e-6);
            CHECK(e.rms >= previous.rms - 1e-6);
            const double diag = test::bindDiagonal(a.mesh);
            CHECK(lod.levelError(clip, level).max_m >= e.max * diag * (1.0 - 1e-4) - 1e-6);
            if (report)
                std::printf("%s clip %-12s level %2u t>=%.4f kept %3u/%3u  rms %.3e  max %.3e\n", what,
                            a.clips[clip].name.c_str(), level, order.levelThreshold(level), r.kept_count,
                            a.skeleton.jointCount(), e.rms, e.max);
            previous = e;
        }
    }
}

}  // namespace

TEST_CASE("reduced skeletons reproduce the bind mesh and degrade monotonically: biped", "[skeleton]") {
    Asset a;
    test::makeBiped(a);
    checkLayerOnRig(a, "biped", test::paperMode());
    checkLayerOnRig(a, "biped", SkeletonLodOptions{});
}

TEST_CASE("reduced skeletons reproduce the bind mesh and degrade monotonically: tube", "[skeleton]") {
    Asset a;
    test::makeTube(a, 12, 2000, 24);
    checkLayerOnRig(a, "tube", test::paperMode());
    checkLayerOnRig(a, "tube", SkeletonLodOptions{});
}

TEST_CASE("kept-joint sampling matches core sampleClip bit for bit", "[skeleton]") {
    Asset a;
    test::makeBiped(a);
    SkeletonLod lod;
    REQUIRE(lod.build(a, Logger{}) == Result::Ok);
    ReducedSkeleton r;
    r.resize(a.skeleton.jointCount());
    REQUIRE(lod.extract(0, 0.5f, r, Logger{}) == Result::Ok);
    REQUIRE(r.kept_count < a.skeleton.jointCount());
    const uint32_t nj = a.skeleton.jointCount();
    std::vector<Transform> full(nj), kept(nj);
    const Clip& clip = a.clips[0];
    for (float time : {-1.0f, 0.0f, 0.013f, 0.5f, clip.duration * 0.77f, clip.duration, clip.duration + 0.3f, 7.1f}) {
        for (bool loop : {false, true}) {
            sampleClip(clip, nj, time, loop, full.data());
            sampleKeptJoints(clip, r, time, loop, kept.data());
            for (uint32_t k = 0; k < r.kept_count; ++k)
                CHECK(std::memcmp(&full[r.kept[k]], &kept[r.kept[k]], sizeof(Transform)) == 0);
        }
    }
}

TEST_CASE("bind freeze: removed joints get their kept ancestor's palette matrix exactly", "[skeleton]") {
    PosedBiped b(test::paperMode());
    const Asset& a = b.a;
    const ReducedSkeleton& r = b.r;
    const std::vector<Mat4>& model = b.model;
    const uint32_t nj = a.skeleton.jointCount();
    std::vector<Mat4> palette(nj);
    reducedSkinningPalette(a.skeleton, r, model.data(), palette.data());
    for (uint32_t i = 0; i < nj - r.kept_count; ++i) {
        const uint32_t j = r.removed[i];
        CHECK(std::memcmp(&palette[j], &palette[r.remap[j]], sizeof(Mat4)) == 0);
    }
    // ... and that matrix is the one the removed joint would have at its frozen bind pose:
    // model(A) * rel_bind(A -> R) * invBind(R) == model(A) * invBind(A).
    for (uint32_t i = 0; i < nj - r.kept_count; ++i) {
        const uint32_t j = r.removed[i], anc = r.remap[j];
        const Mat4 rel = a.skeleton.inverse_bind[anc] * glm::inverse(a.skeleton.inverse_bind[j]);
        const Mat4 frozen = model[r.compact[anc]] * rel * a.skeleton.inverse_bind[j];
        for (int c = 0; c < 4; ++c)
            for (int row = 0; row < 4; ++row) CHECK(frozen[c][row] == Approx(palette[j][c][row]).margin(1e-5));
    }
}

TEST_CASE("held removed joints: palette entry is M_A * (F_R invBind(R)), affine or not", "[skeleton]") {
    PosedBiped b(SkeletonLodOptions{});  // default held pose: removed joints keep entries of their own
    const Asset& a = b.a;
    ReducedSkeleton& r = b.r;
    const std::vector<Mat4>& model = b.model;
    const uint32_t nj = a.skeleton.jointCount();
    std::vector<Mat4> palette(nj);
    uint32_t own = 0;
    for (uint32_t i = 0; i < nj - r.kept_count; ++i) {
        const uint32_t j = r.removed[i];
        if (r.merge[j] != j) continue;
        // A last row that is not exactly (0 0 0 1) every other joint: the general product.
        if (own++ % 2) r.removed_bind[j][2][3] = 0.25f;
    }
    REQUIRE(own >= 2);
    reducedSkinningPalette(a.skeleton, r, model.data(), palette.data());
    for (uint32_t i = 0; i < nj - r.kept_count; ++i) {
        const uint32_t j = r.removed[i];
        if (r.merge[j] != j) continue;
        const Mat4 expect = model[r.compact[j]] * r.removed_bind[j];  // glm's product, value for value
        for (int c = 0; c < 4; ++c)
            for (int row = 0; row < 4; ++row) CHECK(palette[j][c][row] == expect[c][row]);
    }
}

TEST_CASE("merged palette: its entries equal the full-size palette's bit for bit, and merged influences never read a skipped one",
          "[skeleton]") {
    for (const bool paper : {false, true}) {
        INFO((paper ? "paper (bind freeze)" : "default (held pose)"));
        PosedBiped b(paper ? test::paperMode() : SkeletonLodOptions{});
        const Asset& a = b.a;
        const ReducedSkeleton& r = b.r;
        const uint32_t nj = a.skeleton.jointCount(), nv = a.mesh.vertexCount();
        std::vector<Mat4> full(nj), merged(nj, Mat4(std::numeric_limits<float>::quiet_NaN()));
        const Mat4 untouched = merged[0];
        reducedSkinningPalette(a.skeleton, r, b.model.data(), full.data());
        reducedMergedPalette(a.skeleton, r, b.model.data(), merged.data());
        uint32_t skipped = 0, held = 0;
        for (uint32_t j = 0; j < nj; ++j) {
            INFO("joint " << j);
            if (r.merge[j] == j) {  // kept, or removed with its own held entry: written, the same bits
                CHECK(std::memcmp(&merged[j], &full[j], sizeof(Mat4)) == 0);
                held += !r.isKept(j);
            } else {  // merged: not written
                CHECK(std::memcmp(&merged[j], &untouched, sizeof(Mat4)) == 0);
                ++skipped;
            }
        }
        // Both kinds of removed joint occur where each mode has them.
        if (paper) CHECK(skipped == nj - r.kept_count);
        CHECK(skipped > 0);
        if (!paper) CHECK(held >= 2);

        // Skinning the merged influences with the merged palette (skipped entries NaN): every
        // vertex equals skinning them with the full-size palette, through core and through the
        // SIMD kernels over a stream merged the crowd's way. A vertex reading a skipped entry
        // would come out NaN.
        SkinnedMesh remapped = a.mesh;
        remapMeshInfluences(a.mesh, r, remapped.joints.data(), remapped.weights.data());
        std::vector<Vec3> want(nv), got(nv);
        skinMesh(remapped, full.data(), want.data(), nullptr);
        skinMesh(remapped, merged.data(), got.data(), nullptr);
        CHECK(std::memcmp(want.data(), got.data(), sizeof(Vec3) * nv) == 0);
        for (uint32_t v = 0; v < nv; ++v)
            for (uint32_t s = 0; s < kMaxInfluences; ++s)
                if (remapped.weights[static_cast<size_t>(v) * kMaxInfluences + s] != 0.0f)
                    CHECK(r.merge[remapped.joints[static_cast<size_t>(v) * kMaxInfluences + s]] ==
                          remapped.joints[static_cast<size_t>(v) * kMaxInfluences + s]);

        std::vector<uint32_t> remap(r.merge.begin(), r.merge.end());
        SkinningStreamOptions so;
        so.joint_remap = remap.data();
        so.joint_remap_size = nj;
        SkinningStream stream;
        REQUIRE(stream.build(a.mesh, nj, so, "biped", Logger{}) == Result::Ok);
        const SkinningKernels kernels = selectKernels();
        std::vector<float> want_simd(3 * nv), got_simd(3 * nv);
        for (auto [palette, out] : {std::pair{&full, &want_simd}, std::pair{&merged, &got_simd}}) {
            SkinningJob job;
            job.stream = &stream;
            job.palette = palette->data();
            job.palette_size = nj;
            job.output.positions = out->data();
            REQUIRE(skinWith(kernels, job, Logger{}) == Result::Ok);
        }
        CHECK(std::memcmp(want_simd.data(), got_simd.data(), sizeof(float) * 3 * nv) == 0);
        for (float x : got_simd) REQUIRE(std::isfinite(x));

        // The original weights (a GPU host) do read the skipped entries: the full-size palette
        // is theirs, and the check above is one that fails when a skipped entry is read.
        skinMesh(a.mesh, merged.data(), got.data(), nullptr);
        bool any_nan = false;
        for (const Vec3& p : got) any_nan = any_nan || std::isnan(p.x);
        CHECK(any_nan);
    }
}

TEST_CASE("influence remap merges joints that now share a matrix", "[skeleton]") {
    // root - m1 - m2 - leaf; m1 and m2 removed at t = 1.
    Skeleton s;
    int32_t p = kNoParent;
    for (int i = 0; i < 4; ++i) p = static_cast<int32_t>(test::addBoneJoint(s, "j", p, Vec3(0, 1, 0)));
    SkeletalGraph g;
    REQUIRE(g.build(s, Logger{}) == Result::Ok);
    const float energies[4] = {1, 1, 2, 1};
    DropOrder order;
    REQUIRE(order.build(g, energies, Logger{}) == Result::Ok);
    ReducedSkeleton r;
    r.resize(4);
    REQUIRE(extractReducedSkeleton(g, order, test::BindHeld(g).pose(), 1.0f, r, Logger{}) == Result::Ok);
    const uint16_t joints[kMaxInfluences] = {1, 3, 2, 0, 0, 0, 0, 0};
    const float weights[kMaxInfluences] = {0.4f, 0.35f, 0.25f, 0, 0, 0, 0, 0};
    uint16_t oj[kMaxInfluences];
    float ow[kMaxInfluences];
    CHECK(remapInfluences(r, joints, weights, oj, ow) == 2);
    CHECK(oj[0] == 0);
    CHECK(ow[0] == Approx(0.65f));
    CHECK(oj[1] == 3);
    CHECK(ow[1] == 0.35f);
    for (uint32_t i = 2; i < kMaxInfluences; ++i) CHECK((oj[i] == 0 && ow[i] == 0.0f));
    // Aliasing in and out is allowed.
    uint16_t j2[kMaxInfluences];
    float w2[kMaxInfluences];
    std::memcpy(j2, joints, sizeof j2);
    std::memcpy(w2, weights, sizeof w2);
    remapInfluences(r, j2, w2, j2, w2);
    CHECK(std::memcmp(j2, oj, sizeof j2) == 0);
    CHECK(std::memcmp(w2, ow, sizeof w2) == 0);
}

TEST_CASE("counter-rotation: removing more joints can bring the mesh closer", "[skeleton]") {
    // root - A - B - C - leaf along +Y; A turns +theta about Z and B turns -theta (an
    // animator keeping C level). B has less energy (deeper), so it drops first: C inherits A's
    // turn and its long bone swings. When A drops too, the two cancel and only B's short
    // offset is wrong. This is why real clips (CesiumMan, Fox, RobotExpressive) do not
    // degrade monotonically, and why monotony is asserted only on the generated rigs.
    Asset a;
    const float bone[4] = {0.0f, 0.2f, 0.2f, 2.0f};
    int32_t p = kNoParent;
    for (uint32_t i = 0; i < 5; ++i)
        p = static_cast<int32_t>(test::addBoneJoint(a.skeleton, "j", p, Vec3(0, i < 4 ? bone[i] : 2.0f, 0)));
    // One vertex rigidly on each joint's bone end (weight 1), enough to measure.
    a.mesh.resizeVertices(5, false, false);
    for (uint32_t j = 0; j < 5; ++j) {
        a.mesh.positions[j] = Vec3(glm::inverse(a.skeleton.inverse_bind[j])[3]) + Vec3(0.1f, 0, 0);
        a.mesh.joints[j * kMaxInfluences] = static_cast<uint16_t>(j);
        a.mesh.weights[j * kMaxInfluences] = 1.0f;
    }
    a.mesh.max_influences = 1;
    Clip clip;
    clip.name = "counter";
    clip.key_count = 3;
    clip.duration = 2.0f / clip.sample_rate;
    for (float theta : {0.0f, 0.6f, 0.0f})
        for (uint32_t j = 0; j < 5; ++j) {
            Transform t = a.skeleton.bind_local[j];
            if (j == 1) t.rotation = glm::angleAxis(theta, Vec3(0, 0, 1));
            if (j == 2) t.rotation = glm::angleAxis(-theta, Vec3(0, 0, 1));
            clip.keys.push_back(t);
        }
    a.clips.push_back(std::move(clip));
    {
        test::CapturedLog log;
        INFO(log.joined());
        const Result valid = validateAsset(a, "counter-rotation", log.logger());
        INFO(log.joined());
        REQUIRE(valid == Result::Ok);
    }
    SkeletonLod lod;
    REQUIRE(lod.build(a, test::paperMode(), Logger{}) == Result::Ok);
    const DropOrder& order = lod.dropOrder(0);
    REQUIRE(order.levelCount() == 4);
    REQUIRE(order.order()[0] == 3);  // C (still) first, exactly
    REQUIRE(order.order()[1] == 2);  // then B
    ReducedSkeleton r;
    r.resize(5);
    lod.extractLevel(0, 2, r);
    const test::PoseError only_b = test::skeletonPoseError(a, lod.graph(), r, a.clips[0]);
    lod.extractLevel(0, 3, r);
    const test::PoseError a_and_b = test::skeletonPoseError(a, lod.graph(), r, a.clips[0]);
    CHECK(only_b.max > 0.0);
    CHECK(a_and_b.max < only_b.max);
    CHECK(a_and_b.rms < only_b.rms);
}

TEST_CASE("reduced local-to-model equals parent * fold * local one joint at a time (folds, parents in the same lane group)",
          "[skeleton]") {
    // Written independently of the four-lane code: glm products one kept joint at a time.
    Asset a;
    test::makeBiped(a);
    SkeletonLod lod;
    REQUIRE(lod.build(a, Logger{}) == Result::Ok);
    const uint32_t n = a.skeleton.jointCount();
    std::vector<Transform> locals(a.skeleton.bind_local.begin(), a.skeleton.bind_local.end());
    for (uint32_t j = 0; j < n; ++j)  // a non-trivial pose: every joint turned and scaled a little
        locals[j].rotation = glm::normalize(locals[j].rotation * glm::angleAxis(0.1f + 0.03f * j, Vec3(0.3f, 1.0f, -0.2f)));
    uint32_t folded_total = 0, same_group = 0;
    for (float threshold : {0.0f, 0.3f, 0.6f, 1.0f}) {
        ReducedSkeleton r;
        r.resize(n);
        REQUIRE(lod.extract(0, threshold, r, Logger{}) == Result::Ok);
        std::vector<Mat4> model(n), expected(n);
        reducedLocalToModel(lod.graph(), r, locals.data(), model.data());
        for (uint32_t k = 0; k < r.kept_count; ++k) {
            Mat4 local = toMatrix(locals[r.kept[k]]);
            if (r.kept_fold[k] >= 0) {
                local = r.fold(static_cast<uint32_t>(r.kept_fold[k])) * local;
                ++folded_total;
                same_group += r.kept_parent[k] != kNoParent && static_cast<uint32_t>(r.kept_parent[k]) / 4 == k / 4;
            }
            const int32_t p = r.kept_parent[k];
            expected[k] = p == kNoParent ? local : expected[p] * local;
            for (int c = 0; c < 4; ++c)
                for (int row = 0; row < 4; ++row)
                    CHECK(model[k][c][row] == Approx(expected[k][c][row]).margin(1e-5));
        }
    }
    CHECK(folded_total > 0);
    CHECK(same_group > 0);
}
