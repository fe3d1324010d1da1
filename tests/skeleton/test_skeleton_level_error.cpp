// Measured error per skeleton level (issue 10): SkeletonLod::levelError against an
// independent reference (core sampleClip / skinMesh, full vs reduced palette), on every
// bundled asset with clips.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "skeleton/skeleton_pose_error.hpp"
#include "skeleton/skeleton_test_helpers.hpp"
#include "mlod/core/pose.hpp"
#include "mlod/io/import.hpp"
#include "mlod/skeleton/skeleton_error.hpp"
#include "mlod/skeleton/skeleton_lod.hpp"
#include "mlod/skeleton/skeleton_pose.hpp"
#include "support/generated_rigs.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

const char* const kAssets[] = {
    "cesium-man/CesiumMan.glb",       "fox/Fox.glb",
    "quaternius-wizard/Wizard.glb",   "rigged-figure/RiggedFigure.glb",
    "rigged-simple/RiggedSimple.glb", "robot-expressive/RobotExpressive.glb",
    "simple-skin/SimpleSkin.gltf",    "mocap-cmu-bvh/01_03.bvh",
};

// Whether each vertex is the first with its position, joints and weights (bit for bit): the
// build measures such copies (a seam's, an unwelded file's) once. A std::set, not the build's sort.
std::vector<bool> firstOfItsKind(const SkinnedMesh& m) {
    std::set<std::vector<uint32_t>> seen;
    std::vector<bool> first(m.vertexCount());
    for (uint32_t v = 0; v < m.vertexCount(); ++v) {
        std::vector<uint32_t> key(3 + 2 * kMaxInfluences);
        std::memcpy(key.data(), &m.positions[v], 12);
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            key[3 + s] = m.joints[v * kMaxInfluences + s];
            std::memcpy(&key[3 + kMaxInfluences + s], &m.weights[v * kMaxInfluences + s], 4);
        }
        first[v] = seen.insert(key).second;
    }
    return first;
}

// Reference error of one level on one clip at the keys the build samples: skinMesh (or the
// joints' model positions without a mesh), full against reduced, each distinct vertex once.
// Metres.
LevelError referenceError(const Asset& a, const SkeletonLod& lod, uint32_t clip, uint32_t level) {
    const uint32_t nj = a.skeleton.jointCount();
    const uint32_t np = a.hasMesh() ? a.mesh.vertexCount() : nj;
    const std::vector<bool> counted = a.hasMesh() ? firstOfItsKind(a.mesh) : std::vector<bool>(np, true);
    const auto distinct = static_cast<uint32_t>(std::count(counted.begin(), counted.end(), true));
    ReducedSkeleton r;
    r.resize(nj);
    lod.extractLevel(static_cast<int32_t>(clip), level, r);
    std::vector<Transform> locals(nj), reduced_locals(a.skeleton.bind_local.begin(), a.skeleton.bind_local.end());
    std::vector<Mat4> model(nj), palette(nj), reduced_model(nj), reduced_palette(nj);
    std::vector<Vec3> full(np), lodded(np);
    uint32_t keys[kMaxErrorKeysPerClip];
    const Clip& c = a.clips[clip];
    // The key budget counts the points measured: the distinct ones.
    const uint64_t influences = static_cast<uint64_t>(distinct) * (a.hasMesh() ? std::max(1u, a.mesh.max_influences) : 1u);
    const uint32_t m = errorSampleKeys(c, lod.levelCount(static_cast<int32_t>(clip)), nj, influences, 1, keys);
    double sum = 0.0, worst = 0.0;
    for (uint32_t i = 0; i < m; ++i) {
        const float time = c.keyTime(keys[i]);
        sampleClip(c, nj, time, false, locals.data());
        localToModel(a.skeleton, locals.data(), model.data());
        skinningPalette(a.skeleton, model.data(), palette.data());
        sampleKeptJoints(c, r, time, false, reduced_locals.data());
        reducedLocalToModel(lod.graph(), r, reduced_locals.data(), reduced_model.data());
        reducedSkinningPalette(a.skeleton, r, reduced_model.data(), reduced_palette.data());
        if (a.hasMesh()) {
            skinMesh(a.mesh, palette.data(), full.data(), nullptr);
            skinMesh(a.mesh, reduced_palette.data(), lodded.data(), nullptr);
        } else {
            for (uint32_t j = 0; j < nj; ++j) {
                full[j] = Vec3(model[j][3]);
                lodded[j] = Vec3(reduced_palette[j] * glm::inverse(a.skeleton.inverse_bind[j])[3]);
            }
        }
        for (uint32_t v = 0; v < np; ++v) {
            if (!counted[v]) continue;
            const double d = glm::length(glm::dvec3(full[v]) - glm::dvec3(lodded[v]));
            sum += d * d;
            worst = std::max(worst, d);
        }
    }
    LevelError e;
    e.max_m = static_cast<float>(worst);
    e.rms_m = m ? static_cast<float>(std::sqrt(sum / (static_cast<double>(m) * distinct))) : 0.0f;
    return e;
}

}  // namespace

TEST_CASE("skeleton level errors: measured at build, non-decreasing, equal to an independent reference",
          "[skeleton][level_error]") {
    for (const char* file : kAssets) {
        if (!test::swept(file)) continue;
        INFO(file);
        Asset a;
        test::CapturedLog log;
        REQUIRE(loadAsset(test::assetPath(file).c_str(), ImportOptions{}, log.logger(), a) == Result::Ok);
        SkeletonLod lod;
        REQUIRE(lod.build(a, log.logger()) == Result::Ok);
        for (int32_t clip = kAllClips; clip < static_cast<int32_t>(a.clips.size()); ++clip) {
            INFO("clip " << clip);
            const uint32_t levels = lod.levelCount(clip);
            REQUIRE(levels == lod.dropOrder(clip).levelCount());
            CHECK(lod.levelError(clip, 0).max_m == 0.0f);
            CHECK(lod.levelError(clip, 0).rms_m == 0.0f);
            LevelError running;  // the reference made monotone the same way
            for (uint32_t level = 1; level < levels; ++level) {
                const LevelError e = lod.levelError(clip, level);
                const LevelError previous = lod.levelError(clip, level - 1);
                CHECK(e.max_m >= previous.max_m);
                CHECK(e.rms_m >= previous.rms_m);
                CHECK(e.rms_m <= e.max_m);
                // The reference (every level re-skinned) on the first and last clip: the others share the code.
                if (clip == kAllClips || (clip != 0 && clip + 1 != static_cast<int32_t>(a.clips.size()))) continue;
                const LevelError ref = referenceError(a, lod, static_cast<uint32_t>(clip), level);
                running.max_m = std::max(running.max_m, ref.max_m);
                running.rms_m = std::max(running.rms_m, ref.rms_m);
                INFO("level " << level << " max " << e.max_m << " ref " << running.max_m);
                CHECK(e.max_m == Approx(running.max_m).epsilon(1e-4).margin(2e-5));
                CHECK(e.rms_m == Approx(running.rms_m).epsilon(1e-4).margin(2e-5));
            }
            // Past the last level reads the last one.
            CHECK(lod.levelError(clip, levels + 3).rms_m == lod.levelError(clip, levels - 1).rms_m);
        }
    }
}

TEST_CASE("skeleton level errors: a clip-less asset has zero errors at every level", "[skeleton][level_error]") {
    Asset a;
    test::CapturedLog log;
    REQUIRE(loadAsset(test::assetPath("male-base-mesh/male_base_mesh.glb").c_str(), ImportOptions{}, log.logger(), a) ==
            Result::Ok);
    SkeletonLod lod;
    REQUIRE(lod.build(a, log.logger()) == Result::Ok);
    for (uint32_t level = 0; level < lod.levelCount(kAllClips); ++level) CHECK(lod.levelError(kAllClips, level).max_m == 0.0f);
}

TEST_CASE("skeleton level errors: key sampling is bounded and keeps the first and last key", "[skeleton][level_error]") {
    Clip c;
    c.key_count = 1000;
    uint32_t keys[kMaxErrorKeysPerClip];
    uint32_t m = errorSampleKeys(c, 10, 20, 100, 1, keys);
    REQUIRE(m == kMaxErrorKeysPerClip);
    CHECK(keys[0] == 0);
    CHECK(keys[m - 1] == 999);
    for (uint32_t i = 1; i < m; ++i) CHECK(keys[i] > keys[i - 1]);
    m = errorSampleKeys(c, 64, 20000, 20000, 1, keys);  // a huge skeleton: the work budget cuts keys, never below 2
    CHECK(m >= 2);
    CHECK(static_cast<uint64_t>(m) * 64 * 40000 <= std::max<uint64_t>(kErrorWorkBudget, 2ull * 64 * 40000));
    c.key_count = 5;
    CHECK(errorSampleKeys(c, 3, 3, 3, 1, keys) == 5);
    c.key_count = 0;
    CHECK(errorSampleKeys(c, 3, 3, 3, 1, keys) == 0);
}

namespace {

// Independent error of one level (core reference skinning over every key of the clip), metres.
test::PoseError independentError(const Asset& a, const SkeletonLod& lod, uint32_t clip, uint32_t level) {
    ReducedSkeleton r;
    r.resize(a.skeleton.jointCount());
    lod.extractLevel(static_cast<int32_t>(clip), level, r);
    test::PoseError e = test::skeletonPoseError(a, lod.graph(), r, a.clips[clip]);
    const double diag = test::bindDiagonal(a.mesh);
    e.rms *= diag;
    e.max *= diag;
    return e;
}

// The same for the order for every clip (kAllClips): RMS over every key of every clip pooled.
test::PoseError allClipsError(const Asset& a, const SkeletonLod& lod, uint32_t level) {
    ReducedSkeleton r;
    r.resize(a.skeleton.jointCount());
    lod.extractLevel(kAllClips, level, r);
    test::PoseError e;
    double sum = 0.0, keys = 0.0;
    for (const Clip& clip : a.clips) {
        const test::PoseError c = test::skeletonPoseError(a, lod.graph(), r, clip);
        sum += c.rms * c.rms * clip.key_count;
        keys += clip.key_count;
        e.max = std::max(e.max, c.max);
    }
    const double diag = test::bindDiagonal(a.mesh);
    e.rms = keys > 0.0 ? std::sqrt(sum / keys) * diag : 0.0;
    e.max *= diag;
    return e;
}

uint32_t keptAt(const SkeletonLod& lod, int32_t clip, uint32_t level, uint32_t joints);

// The first level of `clip` keeping at most `kept` joints, or its coarsest.
uint32_t levelKeeping(const SkeletonLod& lod, int32_t clip, uint32_t kept, uint32_t joints) {
    for (uint32_t l = 0; l < lod.levelCount(clip); ++l)
        if (keptAt(lod, clip, l, joints) <= kept) return l;
    return lod.levelCount(clip) - 1;
}

uint32_t keptAt(const SkeletonLod& lod, int32_t clip, uint32_t level, uint32_t joints) {
    return joints - lod.dropOrder(clip).removedCount(level);
}

}  // namespace

TEST_CASE("held pose and measured order against the paper at half the joints, every skinned clip",
          "[skeleton][level_error]") {
    const char* const skinned[] = {"cesium-man/CesiumMan.glb",         "fox/Fox.glb",
                                   "quaternius-wizard/Wizard.glb",     "rigged-figure/RiggedFigure.glb",
                                   "rigged-simple/RiggedSimple.glb",   "robot-expressive/RobotExpressive.glb",
                                   "simple-skin/SimpleSkin.gltf"};
    const bool report = std::getenv("MLOD_SKELETON_REPORT") != nullptr;
    for (const char* file : skinned) {
        if (!test::swept(file)) continue;
        INFO(file);
        Asset a;
        REQUIRE(loadAsset(test::assetPath(file).c_str(), ImportOptions{}, Logger{}, a) == Result::Ok);
        SkeletonLod held, paper, curve;
        REQUIRE(held.build(a, Logger{}) == Result::Ok);
        REQUIRE(paper.build(a, test::paperMode(), Logger{}) == Result::Ok);
        // The Curve hold: on Fox and CesiumMan (the clips it changes; the others are at float noise
        // either way), on every asset in the report (test time: each build costs seconds).
        const bool with_curve = report || std::strstr(file, "Fox") || std::strstr(file, "CesiumMan");
        SkeletonLodOptions curve_options;
        curve_options.hold = SkeletonHold::Curve;
        if (with_curve) REQUIRE(curve.build(a, curve_options, Logger{}) == Result::Ok);
        const uint32_t n = a.skeleton.jointCount();
        for (uint32_t c = 0; c < a.clips.size(); ++c) {
            const int32_t clip = static_cast<int32_t>(c);
            if (report && c == 0 && a.clips.size() > 1) {  // the order for every clip (report only: it skins every clip again)
                uint32_t h = held.levelCount(kAllClips) - 1, p = paper.levelCount(kAllClips) - 1;
                for (uint32_t l = held.levelCount(kAllClips); l-- > 0;)
                    if (2 * keptAt(held, kAllClips, l, n) <= n) h = l;
                for (uint32_t l = paper.levelCount(kAllClips); l-- > 0;)
                    if (keptAt(paper, kAllClips, l, n) <= keptAt(held, kAllClips, h, n)) p = l;
                const test::PoseError eh = allClipsError(a, held, h), ep = allClipsError(a, paper, p);
                std::printf("| %s | (every clip, one order) | %u | %u | %.4g | %.4g | %u | %.4g | %.4g | %.3f |\n", file, n,
                            keptAt(held, kAllClips, h, n), eh.rms, eh.max, keptAt(paper, kAllClips, p, n), ep.rms, ep.max,
                            ep.rms > 0 ? eh.rms / ep.rms : 0.0);
            }
            INFO("clip " << a.clips[c].name);
            // The held level keeping half the joints, and the paper's at the same joint count.
            const uint32_t h = levelKeeping(held, clip, n / 2, n);
            const uint32_t kept = keptAt(held, clip, h, n);
            const uint32_t p = levelKeeping(paper, clip, kept, n);
            const test::PoseError eh = independentError(a, held, c, h);
            const test::PoseError ep = independentError(a, paper, c, p);
            const bool same_count = keptAt(paper, clip, p, n) == kept;  // the paper reaches it (not on 2-joint rigs)
            const double diag = test::bindDiagonal(a.mesh);
            // The Curve hold (a step curve per removed joint and clip) at its own half level.
            const uint32_t hc = with_curve ? levelKeeping(curve, clip, n / 2, n) : 0;
            const uint32_t kept_c = with_curve ? keptAt(curve, clip, hc, n) : 0;
            const uint32_t pc = with_curve ? levelKeeping(paper, clip, kept_c, n) : p;
            test::PoseError ec;
            if (with_curve) ec = test::skeletonLevelPoseError(a, curve, c, hc);
            ec.rms *= diag;
            ec.max *= diag;
            const test::PoseError epc = pc == p ? ep : independentError(a, paper, c, pc);
            const bool same_count_c = with_curve && keptAt(paper, clip, pc, n) == kept_c;
            if (report)
                std::printf("| %s | %s | %u | %u | %.4g (%.2f%%) | %.4g | %s%u | %.4g (%.2f%%) | %.4g | %s | %u | %.4g | %.4g | %s |\n",
                            file, a.clips[c].name.c_str(), n, kept, eh.rms, 100.0 * eh.rms / diag, eh.max,
                            same_count ? "" : "n/a: ", keptAt(paper, clip, p, n), ep.rms, 100.0 * ep.rms / diag, ep.max,
                            same_count && ep.rms > 0 ? std::to_string(eh.rms / ep.rms).substr(0, 5).c_str() : "-", kept_c,
                            ec.rms, ec.max,
                            same_count_c && epc.rms > 0 ? std::to_string(ec.rms / epc.rms).substr(0, 5).c_str() : "-");
            // Issue 10 asks for at most 1/4 of the paper's RMS: with the fitted (constant) hold met on every
            // clip but Fox Walk (0.277), with the Curve hold on every clip (docs/skeleton_lod.md).
            if (same_count) CHECK(eh.rms <= 0.3 * ep.rms + 1e-9);
            if (!same_count) CHECK(keptAt(paper, clip, p, n) > kept);  // the paper cannot go as far
            if (same_count_c) CHECK(ec.rms <= 0.25 * epc.rms + 1e-9);
            // No level of the Curve hold measures worse than the fitted hold's level with as many joints
            // (build-time errors; a float-noise margin).
            for (uint32_t l = 1; with_curve && l < curve.levelCount(clip); ++l)
                for (uint32_t f = 1; f < held.levelCount(clip); ++f)
                    if (keptAt(held, clip, f, n) == keptAt(curve, clip, l, n)) {
                        INFO("curve level " << l << ", fitted level " << f);
                        CHECK(curve.levelError(clip, l).rms_m <= held.levelError(clip, f).rms_m * 1.001 + 1e-5 * diag);
                    }
        }
    }
}


TEST_CASE("skeleton levels do not depend on how the file splits its vertices", "[skeleton][level_error]") {
    // Every vertex copied, as a UV or normal seam (or an unwelded export) copies it, and every
    // other triangle pointed at the copies: the same surface, skinned the same way. The levels,
    // their joints and their errors must not change (each copy was counted again before).
    const std::string path = test::assetPath("cesium-man/CesiumMan.glb");
    Asset a, split;
    REQUIRE(loadAsset(path.c_str(), ImportOptions{}, Logger{}, a) == Result::Ok);
    REQUIRE(loadAsset(path.c_str(), ImportOptions{}, Logger{}, split) == Result::Ok);
    SkinnedMesh& m = split.mesh;
    const uint32_t n = m.vertexCount();
    const std::vector<uint16_t> joints(m.joints.begin(), m.joints.end());  // resizeVertices zeroes them
    const std::vector<float> weights(m.weights.begin(), m.weights.end());
    m.resizeVertices(2 * n, m.hasNormals(), m.hasUv0());
    for (uint32_t v = 0; v < 2 * n; ++v) {
        const uint32_t from = v % n;
        m.positions[v] = m.positions[from];
        if (v >= n && m.hasNormals()) m.normals[v] = -m.normals[from];  // other attributes, the same skinning
        if (v >= n && m.hasUv0()) m.uv0[v] = m.uv0[from] + Vec2(0.5f);
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            m.joints[v * kMaxInfluences + s] = joints[from * kMaxInfluences + s];
            m.weights[v * kMaxInfluences + s] = weights[from * kMaxInfluences + s];
        }
    }
    for (uint32_t t = 1; t < m.triangleCount(); t += 2)
        for (uint32_t c = 0; c < 3; ++c) m.indices[3 * t + c] += n;
    SkeletonLod whole, seamed;
    REQUIRE(whole.build(a, Logger{}) == Result::Ok);
    REQUIRE(seamed.build(split, Logger{}) == Result::Ok);
    for (int32_t clip = kAllClips; clip < static_cast<int32_t>(a.clips.size()); ++clip) {
        INFO("clip " << clip);
        REQUIRE(seamed.levelCount(clip) == whole.levelCount(clip));
        for (uint32_t level = 0; level < whole.levelCount(clip); ++level) {
            INFO("level " << level);
            CHECK(seamed.levelError(clip, level).max_m == whole.levelError(clip, level).max_m);
            CHECK(seamed.levelError(clip, level).rms_m == whole.levelError(clip, level).rms_m);
            ReducedSkeleton r1, r2;
            r1.resize(a.skeleton.jointCount());
            r2.resize(a.skeleton.jointCount());
            whole.extractLevel(clip, level, r1);
            seamed.extractLevel(clip, level, r2);
            CHECK(r1.kept_count == r2.kept_count);
            for (uint32_t j = 0; j < a.skeleton.jointCount(); ++j) {
                CHECK(r1.isKept(j) == r2.isKept(j));
                if (!r1.isKept(j) && !r2.isKept(j)) CHECK(r1.fold(j) == r2.fold(j));  // the same held pose
            }
        }
    }
}

namespace {

// A clip of `keys` keys in which only `joint` swings about Z through a full period (+-angle).
Clip swingClip(const Asset& a, const char* name, uint32_t keys, uint32_t joint, float angle) {
    Clip clip;
    clip.name = name;
    clip.sample_rate = 30.0f;
    test::setZTurnKeys(a.skeleton, clip, keys, joint, [=](uint32_t k) {
        return angle * std::sin(2.0f * 3.14159265f * static_cast<float>(k) / static_cast<float>(keys - 1));
    });
    return clip;
}

}  // namespace

TEST_CASE("the order for every clip weighs each clip by its keys, not by the keys the greedy samples",
          "[skeleton][level_error]") {
    // A 3-joint tube: in "long" (320 keys, of which the greedy samples 32) only the tip swings;
    // in "short" (8 keys, all sampled) only the middle joint, harder. Per key, removing the middle
    // costs about 12x removing the tip: over every key the tip costs more (320 vs 8 x 12), over
    // the sampled keys less (32 vs 8 x 12). The order for every clip must remove the middle first.
    Asset a;
    test::makeTube(a, 3, 400, 2);
    a.clips.clear();
    a.clips.push_back(swingClip(a, "long", 320, 2, 0.4f));
    a.clips.push_back(swingClip(a, "short", 8, 1, 0.5f));
    SkeletonLod lod;
    REQUIRE(lod.build(a, Logger{}) == Result::Ok);
    REQUIRE(lod.dropOrder(kAllClips).order().size() == 2);
    CHECK(lod.dropOrder(kAllClips).order()[0] == 1);
    // Each clip alone removes the joint that does not move in it first.
    CHECK(lod.dropOrder(0).order()[0] == 1);
    CHECK(lod.dropOrder(1).order()[0] == 2);
}
