// Skeleton layer: graph build, extraction at a new threshold, and pose evaluation with
// ~40% of the joints removed vs the full skeleton (same clip, same run).
// Rig: male_base_mesh.glb (56 joints) driven by a generated clip.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <cstdlib>
#include <vector>

#include "mlod/core/pose.hpp"
#include "mlod/io/import.hpp"
#include "mlod/skeleton/skeleton_lod.hpp"
#include "mlod/skeleton/skeleton_pose.hpp"
#include "core/pose_palette.hpp"
#include "skeleton/reduced_palette.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

// male_base_mesh.glb (56 joints, no clips of its own) driven by a generated clip: every
// joint swings about its own axis with its own amplitude, so energies are all distinct.
void makeRig56(Asset& a) {
    const std::string path = test::assetPath("male-base-mesh/male_base_mesh.glb");
    if (!ok(loadAsset(path.c_str(), ImportOptions{}, Logger{}, a))) {
        std::fprintf(stderr, "bench_skeleton: cannot load %s\n", path.c_str());
        std::abort();
    }
    const uint32_t n = a.skeleton.jointCount();
    Clip clip(a.resource);
    clip.name = "generated_swing";
    clip.key_count = 60;
    clip.sample_rate = 30.0f;
    clip.duration = 59.0f / 30.0f;
    for (uint32_t k = 0; k < clip.key_count; ++k)
        for (uint32_t j = 0; j < n; ++j) {
            const float golden = std::fmod(0.6180339f * static_cast<float>(j + 1), 1.0f);
            const float amplitude = 0.05f + 0.5f * golden;
            const float phase = 6.2831853f * (static_cast<float>(k) / static_cast<float>(clip.key_count) + golden);
            const Vec3 axis = glm::normalize(Vec3(1.0f, golden, 1.0f - golden));
            Transform t = a.skeleton.bind_local[j];
            t.rotation = glm::normalize(t.rotation * glm::angleAxis(amplitude * std::sin(phase), axis));
            clip.keys.push_back(t);
        }
    a.clips.push_back(std::move(clip));
}

// The level of `lod`'s clip 0 whose removed count is nearest `fraction` of the joints.
void extractNearest(const SkeletonLod& lod, uint32_t joints, double fraction, ReducedSkeleton& out) {
    const DropOrder& order = lod.dropOrder(0);
    const double target = fraction * joints;
    uint32_t best = 0;
    for (uint32_t l = 0; l < order.levelCount(); ++l)
        if (std::fabs(order.removedCount(l) - target) < std::fabs(order.removedCount(best) - target)) best = l;
    out.resize(joints);
    lod.extractLevel(0, best, out);
}

struct Fixture {
    Asset asset;
    SkeletonLod lod;
    ReducedSkeleton reduced[3];  // about 20%, 40% and 60% of the joints removed
    SkeletonLod paper_lod;       // the paper's mode (bind freeze, energy order): every removed joint merges
    ReducedSkeleton paper40;
    SkeletonLod curve_lod;       // the Curve hold (character types' default): a reduced skeleton per hold window
    ReducedSkeleton curve40[kHoldCurveKeys];
    Fixture() {
        makeRig56(asset);
        if (!ok(lod.build(asset, Logger{}))) std::abort();
        const double fractions[3] = {0.2, 0.4, 0.6};
        for (int i = 0; i < 3; ++i) extractNearest(lod, asset.skeleton.jointCount(), fractions[i], reduced[i]);
        SkeletonLodOptions paper;
        paper.hold = SkeletonHold::BindPose;
        paper.order = SkeletonOrder::Energy;
        if (!ok(paper_lod.build(asset, paper, Logger{}))) std::abort();
        extractNearest(paper_lod, asset.skeleton.jointCount(), 0.4, paper40);
        SkeletonLodOptions curve;
        curve.hold = SkeletonHold::Curve;
        if (!ok(curve_lod.build(asset, curve, Logger{}))) std::abort();
        extractNearest(curve_lod, asset.skeleton.jointCount(), 0.4, curve40[0]);
        for (uint32_t w = 1; w < kHoldCurveKeys; ++w) {
            curve40[w].resize(asset.skeleton.jointCount());
            curve_lod.extractLevel(0, curve40[0].level, curve40[w], w);
        }
    }
};

const Fixture& fixture() {
    static const Fixture f;  // built once, read-only afterwards
    return f;
}

void BM_SkeletonBuild(benchmark::State& state) {
    const Fixture& f = fixture();
    const float* energies = f.lod.clipEnergies(0);
    SkeletalGraph graph;
    DropOrder order;
    for (auto _ : state) {
        graph.build(f.asset.skeleton, Logger{});
        order.build(graph, energies, Logger{});
        benchmark::DoNotOptimize(order.levelCount());
        benchmark::ClobberMemory();
    }
    state.counters["joints"] = f.asset.skeleton.jointCount();
    state.counters["levels"] = order.levelCount();
}
BENCHMARK(BM_SkeletonBuild)->Unit(benchmark::kMicrosecond);

void BM_SkeletonEnergies(benchmark::State& state) {  // context for the build figure: per-clip energy pass
    const Fixture& f = fixture();
    JointEnergies energies;
    for (auto _ : state) {
        computeJointEnergies(f.asset, Logger{}, energies);
        benchmark::DoNotOptimize(energies.max_over_clips.data());
    }
    state.counters["keys"] = f.asset.clips[0].key_count;
}
BENCHMARK(BM_SkeletonEnergies)->Unit(benchmark::kMicrosecond);

void BM_SkeletonExtract(benchmark::State& state) {
    const Fixture& f = fixture();
    ReducedSkeleton out;
    out.resize(f.asset.skeleton.jointCount());
    const float thresholds[] = {0.05f, 0.5f, 0.13f, 0.9f, 0.0f, 0.3f, 1.0f, 0.21f};
    uint32_t i = 0;
    for (auto _ : state) {
        f.lod.extract(0, thresholds[i++ & 7], out, Logger{});  // a different level every call
        benchmark::DoNotOptimize(out.kept_count);
        benchmark::ClobberMemory();
    }
}
BENCHMARK(BM_SkeletonExtract)->Unit(benchmark::kNanosecond);

// Sampling, local-to-model, palette, on one ISA's palette products (simd/pose/pose_products.hpp).
void poseFull(benchmark::State& state, const simd::PoseProducts& products) {
    const Fixture& f = fixture();
    const Skeleton& s = f.asset.skeleton;
    const Clip& clip = f.asset.clips[0];
    std::vector<Transform> locals(s.jointCount());
    std::vector<Mat4> model(s.jointCount()), palette(s.jointCount());
    float time = 0.0f;
    for (auto _ : state) {
        sampleClip(clip, s.jointCount(), time, true, locals.data());
        localToModel(s, locals.data(), model.data());
        skinningPaletteWith(products, s, model.data(), palette.data());
        benchmark::DoNotOptimize(palette.data());
        benchmark::ClobberMemory();
        time += 1.0f / 60.0f;
    }
    state.counters["joints"] = s.jointCount();
}
// What core skinningPalette runs: the best ISA's products (AVX-512 where the CPU has it).
void BM_PoseFull(benchmark::State& state) { poseFull(state, simd::bestPoseProducts()); }
BENCHMARK(BM_PoseFull)->Unit(benchmark::kNanosecond);

// Local-to-model alone: core localToModel against the loop it replaced (frozen here as
// the yardstick: one joint at a time, toMatrix then glm's 4x4 product).
void yardstickLocalToModel(const Skeleton& skeleton, const Transform* locals, Mat4* out_model) {
    for (uint32_t j = 0; j < skeleton.jointCount(); ++j) {
        const Mat4 local = toMatrix(locals[j]);
        const int32_t p = skeleton.parents[j];
        out_model[j] = p == kNoParent ? local : out_model[p] * local;
    }
}

void BM_LocalToModel(benchmark::State& state, bool yardstick) {
    const Fixture& f = fixture();
    const Skeleton& s = f.asset.skeleton;
    std::vector<Transform> locals(s.jointCount());
    sampleClip(f.asset.clips[0], s.jointCount(), 0.37f, true, locals.data());
    std::vector<Mat4> model(s.jointCount());
    for (auto _ : state) {
        if (yardstick) yardstickLocalToModel(s, locals.data(), model.data());
        else localToModel(s, locals.data(), model.data());
        benchmark::DoNotOptimize(model.data());
        benchmark::ClobberMemory();
    }
    state.counters["joints"] = s.jointCount();
}
BENCHMARK_CAPTURE(BM_LocalToModel, yardstick, true)->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_LocalToModel, soa, false)->Unit(benchmark::kNanosecond);

// Which palette a reduced pose writes.
enum class PaletteKind {
    FullSize,  // reducedSkinningPalette: every joint's entry (GPU hosts, the C API, the crowd context)
    Merged,    // reducedMergedPalette: the entries merged influences read (CPU skinning)
    KeptOnly,  // the kept joints' entries only: a timing bound, not an SDK call (see below)
};

// The kept joints' entries alone. Which consumer can use this depends on the level: at the
// default level here every removed joint keeps an influence of its own (`held_read`), so no
// skinning path could; it times what skipping every removed joint's entry would give.
void keptOnlyPalette(const simd::PoseProducts& products, const Skeleton& s, const ReducedSkeleton& reduced,
                     const Mat4* model, Mat4* palette) {
    products.palette(&model[0][0][0], &s.inverse_bind[0][0][0], reduced.kept.data(), reduced.kept_count,
                     &palette[0][0][0]);
}

void poseReduced(benchmark::State& state, const SkeletonLod& lod, const ReducedSkeleton& reduced, PaletteKind kind,
                 const simd::PoseProducts& products = simd::bestPoseProducts()) {
    const Fixture& f = fixture();
    const Skeleton& s = f.asset.skeleton;
    const Clip& clip = f.asset.clips[0];
    std::vector<Transform> locals(s.bind_local.begin(), s.bind_local.end());
    std::vector<Mat4> model(s.jointCount()), palette(s.jointCount());
    float time = 0.0f;
    for (auto _ : state) {
        sampleKeptJoints(clip, reduced, time, true, locals.data());
        reducedLocalToModel(lod.graph(), reduced, locals.data(), model.data());
        if (kind == PaletteKind::KeptOnly) keptOnlyPalette(products, s, reduced, model.data(), palette.data());
        else reducedPaletteWith(products, s, reduced, model.data(), palette.data(), kind == PaletteKind::FullSize);
        benchmark::DoNotOptimize(palette.data());
        benchmark::ClobberMemory();
        time += 1.0f / 60.0f;
    }
    state.counters["joints"] = s.jointCount();
    state.counters["kept"] = reduced.kept_count;
    uint32_t folded = 0;
    for (uint32_t k = 0; k < reduced.kept_count; ++k) folded += reduced.kept_fold[k] >= 0;
    state.counters["folded"] = folded;
    state.counters["removed_pct"] = 100.0 * (s.jointCount() - reduced.kept_count) / s.jointCount();
    // Removed joints whose own (held) entry merged influences read, and merged ones (a copy
    // of the ancestor's entry in the full-size palette, not written by the merged one).
    std::vector<uint8_t> weighted(s.jointCount(), 0);
    for (size_t i = 0; i < f.asset.mesh.weights.size(); ++i)
        if (f.asset.mesh.weights[i] != 0.0f) weighted[f.asset.mesh.joints[i]] = 1;
    uint32_t held_read = 0, merged = 0;
    for (uint32_t i = 0; i < s.jointCount() - reduced.kept_count; ++i) {
        const uint32_t r = reduced.removed[i];
        merged += reduced.merge[r] != r;
        held_read += reduced.merge[r] == r && weighted[r];
    }
    state.counters["merged"] = merged;
    state.counters["held_read"] = held_read;
}

void BM_PoseReduced(benchmark::State& state) {
    const Fixture& f = fixture();
    poseReduced(state, f.lod, f.reduced[state.range(0) / 20 - 1], PaletteKind::FullSize);
}
BENCHMARK(BM_PoseReduced)->Arg(40)->Arg(20)->Arg(60)->Unit(benchmark::kNanosecond);  // Arg: % removed (target)

// The Curve hold at its level nearest 40% removed: per frame the hold window of the time picks
// the reduced skeleton (what the crowd does), then the same pose path.
void BM_PoseReducedCurve(benchmark::State& state) {
    const Fixture& f = fixture();
    const Skeleton& s = f.asset.skeleton;
    const Clip& clip = f.asset.clips[0];
    std::vector<Transform> locals(s.bind_local.begin(), s.bind_local.end());
    std::vector<Mat4> model(s.jointCount()), palette(s.jointCount());
    const simd::PoseProducts& products = simd::bestPoseProducts();
    float time = 0.0f;
    for (auto _ : state) {
        const ReducedSkeleton& reduced = f.curve40[holdWindow(clip, time, true, f.curve_lod.holdWindows())];
        sampleKeptJoints(clip, reduced, time, true, locals.data());
        reducedLocalToModel(f.curve_lod.graph(), reduced, locals.data(), model.data());
        reducedPaletteWith(products, s, reduced, model.data(), palette.data(), true);
        benchmark::DoNotOptimize(palette.data());
        benchmark::ClobberMemory();
        time += 1.0f / 60.0f;
    }
    state.counters["kept"] = f.curve40[0].kept_count;
    uint32_t merged = 0;
    for (uint32_t i = 0; i < s.jointCount() - f.curve40[0].kept_count; ++i)
        merged += f.curve40[0].merge[f.curve40[0].removed[i]] != f.curve40[0].removed[i];
    state.counters["merged"] = merged;
}
BENCHMARK(BM_PoseReducedCurve)->Arg(40)->Unit(benchmark::kNanosecond);

// The same level with the merged palette (no merged joint there: the same entries) and the
// kept-only bound; then the paper's mode, where the merged palette is the kept joints'.
void BM_PoseReducedMerged(benchmark::State& state) {
    poseReduced(state, fixture().lod, fixture().reduced[1], PaletteKind::Merged);
}
BENCHMARK(BM_PoseReducedMerged)->Arg(40)->Unit(benchmark::kNanosecond);
void BM_PoseReducedKeptOnly(benchmark::State& state) {
    poseReduced(state, fixture().lod, fixture().reduced[1], PaletteKind::KeptOnly);
}
BENCHMARK(BM_PoseReducedKeptOnly)->Arg(40)->Unit(benchmark::kNanosecond);
void BM_PoseReducedPaper(benchmark::State& state) {
    poseReduced(state, fixture().paper_lod, fixture().paper40, PaletteKind::FullSize);
}
BENCHMARK(BM_PoseReducedPaper)->Arg(40)->Unit(benchmark::kNanosecond);
void BM_PoseReducedPaperMerged(benchmark::State& state) {
    poseReduced(state, fixture().paper_lod, fixture().paper40, PaletteKind::Merged);
}
BENCHMARK(BM_PoseReducedPaperMerged)->Arg(40)->Unit(benchmark::kNanosecond);

// The full and reduced (40%, full-size palette) poses on each ISA's palette products: the
// rows above take the best one, these name it (AVX2 is the machine; skipped where
// the CPU lacks it).
void BM_PoseFullIsa(benchmark::State& state, simd::PoseIsa isa) {
    if (!simd::poseIsaAvailable(isa)) return state.SkipWithError("ISA not available on this CPU");
    poseFull(state, simd::poseProducts(isa));
}
void BM_PoseReducedIsa(benchmark::State& state, simd::PoseIsa isa) {
    if (!simd::poseIsaAvailable(isa)) return state.SkipWithError("ISA not available on this CPU");
    poseReduced(state, fixture().lod, fixture().reduced[1], PaletteKind::FullSize, simd::poseProducts(isa));
}
BENCHMARK_CAPTURE(BM_PoseFullIsa, baseline, simd::PoseIsa::Baseline)->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_PoseFullIsa, avx2, simd::PoseIsa::Avx2)->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_PoseFullIsa, avx512, simd::PoseIsa::Avx512)->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_PoseReducedIsa, baseline_40, simd::PoseIsa::Baseline)->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_PoseReducedIsa, avx2_40, simd::PoseIsa::Avx2)->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_PoseReducedIsa, avx512_40, simd::PoseIsa::Avx512)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
