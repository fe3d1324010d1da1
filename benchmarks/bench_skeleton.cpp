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

struct Fixture {
    Asset asset;
    SkeletonLod lod;
    ReducedSkeleton reduced[3];  // about 20%, 40% and 60% of the joints removed
    Fixture() {
        makeRig56(asset);
        if (!ok(lod.build(asset, Logger{}))) std::abort();
        const DropOrder& order = lod.dropOrder(0);
        const double fractions[3] = {0.2, 0.4, 0.6};
        for (int i = 0; i < 3; ++i) {
            // The level whose removed count is nearest the target fraction of the joints.
            const double target = fractions[i] * asset.skeleton.jointCount();
            uint32_t best = 0;
            for (uint32_t l = 0; l < order.levelCount(); ++l)
                if (std::fabs(order.removedCount(l) - target) < std::fabs(order.removedCount(best) - target)) best = l;
            reduced[i].resize(asset.skeleton.jointCount());
            lod.extractLevel(0, best, reduced[i]);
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

void BM_PoseFull(benchmark::State& state) {
    const Fixture& f = fixture();
    const Skeleton& s = f.asset.skeleton;
    const Clip& clip = f.asset.clips[0];
    std::vector<Transform> locals(s.jointCount());
    std::vector<Mat4> model(s.jointCount()), palette(s.jointCount());
    float time = 0.0f;
    for (auto _ : state) {
        sampleClip(clip, s.jointCount(), time, true, locals.data());
        localToModel(s, locals.data(), model.data());
        skinningPalette(s, model.data(), palette.data());
        benchmark::DoNotOptimize(palette.data());
        benchmark::ClobberMemory();
        time += 1.0f / 60.0f;
    }
    state.counters["joints"] = s.jointCount();
}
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

void BM_PoseReduced(benchmark::State& state) {
    const Fixture& f = fixture();
    const ReducedSkeleton& reduced = f.reduced[state.range(0) / 20 - 1];
    const Skeleton& s = f.asset.skeleton;
    const Clip& clip = f.asset.clips[0];
    std::vector<Transform> locals(s.bind_local.begin(), s.bind_local.end());
    std::vector<Mat4> model(s.jointCount()), palette(s.jointCount());
    float time = 0.0f;
    for (auto _ : state) {
        sampleKeptJoints(clip, reduced, time, true, locals.data());
        reducedLocalToModel(f.lod.graph(), reduced, locals.data(), model.data());
        reducedSkinningPalette(s, reduced, model.data(), palette.data());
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
}
BENCHMARK(BM_PoseReduced)->Arg(40)->Arg(20)->Arg(60)->Unit(benchmark::kNanosecond);  // Arg: % removed (target)

}  // namespace

BENCHMARK_MAIN();
