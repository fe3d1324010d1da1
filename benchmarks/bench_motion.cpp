// Motion layer: tree build, run-time sampling (ns per joint per character), update-rate
// playback, and (with --quality-table) the tree against uniform resampling on every
// bundled clip, plus per-track keys against whole frames at equal error.
//   build/motion-rel/benchmarks/bench_motion                       # Google Benchmark
//   build/motion-rel/benchmarks/bench_motion --quality-table       # markdown tables, then exit
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <string>
#include <vector>

#include "mlod/core/pose.hpp"
#include "mlod/io/import.hpp"
#include "mlod/motion/motion_level.hpp"
#include "mlod/motion/track_keys.hpp"
#include "mlod/motion/update_rate.hpp"
#include "support/generated_rigs.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

constexpr uint32_t kCrowd = 256;  // characters per iteration, each at its own time

// 56 joints x 1000 keys: the brief's size for the build target.
const Asset& tube56() {
    static Asset* asset = [] {
        auto* a = new Asset;
        test::makeTube(*a, 56, 2000, 1000);
        return a;
    }();
    return *asset;
}

// 01_03.bvh cut to its first 1000 frames (31 joints), or null when it does not load.
const Asset* bvh1000() {
    static Asset* asset = [] {
        auto* a = new Asset;
        if (!ok(loadAsset(test::assetPath("mocap-cmu-bvh/01_03.bvh").c_str(), {}, Logger{}, *a)) || a->clips.empty()) {
            delete a;
            return static_cast<Asset*>(nullptr);
        }
        Clip& c = a->clips[0];
        const uint32_t n = std::min(1000u, c.key_count);
        c.keys.resize(static_cast<size_t>(n) * a->skeleton.jointCount());
        c.key_count = n;
        c.duration = static_cast<float>(n - 1) / c.sample_rate;
        return a;
    }();
    return asset;
}

void buildTree(benchmark::State& state, const Asset& a, MergeCost cost) {
    MotionTreeOptions opt;
    opt.cost = cost;
    opt.point_distance = kVirtualVertexMetres / assetUnitMetres(a);
    for (auto _ : state) {
        MotionTree tree;
        if (!ok(buildMotionTree(a.skeleton, a.clips[0], opt, Logger{}, tree))) state.SkipWithError("build failed");
        benchmark::DoNotOptimize(tree.removal_order.data());
    }
    state.counters["keys"] = a.clips[0].key_count;
    state.counters["joints"] = a.skeleton.jointCount();
}

// range(0): the MergeCost value: 0 ModelSpace (the default), 1 PairEnergy (the spec), 2 Deviation.
void BM_MotionTreeBuild(benchmark::State& state) { buildTree(state, tube56(), static_cast<MergeCost>(state.range(0))); }
void BM_MotionTreeBuildBvh1000(benchmark::State& state) {
    if (!bvh1000()) return state.SkipWithError("01_03.bvh did not load");
    buildTree(state, *bvh1000(), static_cast<MergeCost>(state.range(0)));
}
void BM_TrackKeyTreeBuild(benchmark::State& state) {
    const Asset& a = tube56();
    for (auto _ : state) {
        TrackKeyTree tree;
        buildTrackKeyTree(a.skeleton, a.clips[0], {}, Logger{}, tree);
        benchmark::DoNotOptimize(tree.removal_key.data());
    }
}

// Sampling runs on motion capture (01_03.bvh, 1000 frames, 31 joints) when it loads, else on the tube.
const Asset& sampledAsset() { return bvh1000() ? *bvh1000() : tube56(); }

// A crowd playing the clip forward at 60 Hz, each character with its own phase and cursor.
struct Crowd {
    MotionKeys keys;
    std::vector<MotionCursor> cursors = std::vector<MotionCursor>(kCrowd);
    std::vector<float> times = std::vector<float>(kCrowd);
    std::vector<Transform> out;
    uint32_t joints = 0;
    explicit Crowd(uint32_t percent) {
        const Asset& a = sampledAsset();
        MotionTree tree;
        buildMotionTree(a.skeleton, a.clips[0], {}, Logger{}, tree);
        uint32_t level = 0;
        levelForKeyCount(tree, std::max(2u, a.clips[0].key_count * percent / 100), Logger{}, level);
        buildLevelKeys(tree, a.clips[0], level, Logger{}, keys);
        joints = a.skeleton.jointCount();
        out.resize(static_cast<size_t>(kCrowd) * joints);
        for (uint32_t c = 0; c < kCrowd; ++c) times[c] = a.clips[0].duration * static_cast<float>(c) / kCrowd;
    }
};

void sampleCrowd(benchmark::State& state, RotationBlend blend) {
    Crowd crowd(static_cast<uint32_t>(state.range(0)));
    const MotionSampleOptions opt{true, blend};
    for (auto _ : state) {
        for (uint32_t c = 0; c < kCrowd; ++c) {
            crowd.times[c] += 1.0f / 60.0f;
            sampleMotion(crowd.keys, crowd.times[c], opt, &crowd.cursors[c], crowd.out.data() + c * crowd.joints,
                         crowd.joints, Logger{});
        }
        benchmark::ClobberMemory();
    }
    const double joint_samples = static_cast<double>(state.iterations()) * kCrowd * crowd.joints;
    state.counters["ns_per_joint"] = benchmark::Counter(joint_samples * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    state.counters["level_keys"] = crowd.keys.keyCount();
}

void BM_MotionSample(benchmark::State& state) { sampleCrowd(state, RotationBlend::Slerp); }
void BM_MotionSampleNlerp(benchmark::State& state) { sampleCrowd(state, RotationBlend::Nlerp); }

// Per-track keys at the whole-frame level's track-key budget (range(0) percent of the keys).
void BM_TrackKeysSample(benchmark::State& state) {
    const Asset& a = sampledAsset();
    const uint32_t joints = a.skeleton.jointCount();
    TrackKeyTree tree;
    buildTrackKeyTree(a.skeleton, a.clips[0], {}, Logger{}, tree);
    const uint64_t budget = static_cast<uint64_t>(std::max(2u, a.clips[0].key_count * static_cast<uint32_t>(state.range(0)) / 100)) * joints;
    TrackKeys keys;
    buildTrackKeys(tree, a.clips[0], static_cast<uint32_t>(tree.trackKeysAfter(0) - std::max<uint64_t>(budget, 2ull * joints)),
                   Logger{}, keys);
    std::vector<uint32_t> cursors(static_cast<size_t>(kCrowd) * joints, 0);
    std::vector<float> times(kCrowd);
    std::vector<Transform> out(static_cast<size_t>(kCrowd) * joints);
    for (uint32_t c = 0; c < kCrowd; ++c) times[c] = a.clips[0].duration * static_cast<float>(c) / kCrowd;
    for (auto _ : state) {
        for (uint32_t c = 0; c < kCrowd; ++c) {
            times[c] += 1.0f / 60.0f;
            sampleTrackKeys(keys, times[c], MotionSampleOptions{true}, cursors.data() + c * joints, out.data() + c * joints,
                            joints, Logger{});
        }
        benchmark::ClobberMemory();
    }
    const double joint_samples = static_cast<double>(state.iterations()) * kCrowd * joints;
    state.counters["ns_per_joint"] = benchmark::Counter(joint_samples * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    state.counters["track_keys"] = keys.storedKeys();
}

// core/pose.hpp sampleClip (trigonometric slerp, random access) on the same crowd, for the ratio.
void BM_ReferenceSampleClip(benchmark::State& state) {
    const Asset& a = sampledAsset();
    const uint32_t joints = a.skeleton.jointCount();
    std::vector<float> times(kCrowd);
    std::vector<Transform> out(static_cast<size_t>(kCrowd) * joints);
    for (uint32_t c = 0; c < kCrowd; ++c) times[c] = a.clips[0].duration * static_cast<float>(c) / kCrowd;
    for (auto _ : state) {
        for (uint32_t c = 0; c < kCrowd; ++c) {
            times[c] += 1.0f / 60.0f;
            sampleClip(a.clips[0], joints, times[c], true, out.data() + c * joints);
        }
        benchmark::ClobberMemory();
    }
    const double joint_samples = static_cast<double>(state.iterations()) * kCrowd * joints;
    state.counters["ns_per_joint"] = benchmark::Counter(joint_samples * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Update-rate playback at alpha = range(0) / 100 (k from 1 to 8 frames), full-detail keys.
void BM_UpdateRateSample(benchmark::State& state) {
    Crowd crowd(100);
    const float alpha = static_cast<float>(state.range(0)) / 100.0f;
    std::vector<UpdateRateState> states(kCrowd);
    std::vector<Transform> cache(static_cast<size_t>(kCrowd) * 2 * crowd.joints);
    const UpdateRateOptions opt;
    for (auto _ : state) {
        for (uint32_t c = 0; c < kCrowd; ++c) {
            crowd.times[c] += 1.0f / 60.0f;
            sampleUpdateRate(crowd.keys, crowd.times[c], 1.0f / 60.0f, alpha, opt, MotionSampleOptions{true}, states[c],
                             cache.data() + c * 2 * crowd.joints, 2 * crowd.joints, crowd.out.data() + c * crowd.joints,
                             crowd.joints, Logger{});
        }
        benchmark::ClobberMemory();
    }
    const double joint_samples = static_cast<double>(state.iterations()) * kCrowd * crowd.joints;
    state.counters["ns_per_joint"] = benchmark::Counter(joint_samples * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    state.counters["k_frames"] = updateIntervalFrames(alpha, opt);
}

BENCHMARK(BM_MotionTreeBuild)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MotionTreeBuildBvh1000)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrackKeyTreeBuild)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MotionSample)->Arg(100)->Arg(50)->Arg(25)->Arg(10)->Arg(0)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MotionSampleNlerp)->Arg(100)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TrackKeysSample)->Arg(100)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ReferenceSampleClip)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_UpdateRateSample)->Arg(0)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);

// ---- quality tables --------------------------------------------------------------------

struct Named {
    std::string label;
    Asset asset;
};

MotionErrorOptions errorOptions(const Asset& a) {
    MotionErrorOptions o;
    o.virtual_vertex_distance = kVirtualVertexMetres / assetUnitMetres(a);
    return o;
}

float millimetres(const Asset& a, float error) { return error * assetUnitMetres(a) * 1000.0f; }

float treeError(const Asset& a, const Clip& clip, const MotionTree& tree, const MotionKeys& full, uint32_t keys) {
    uint32_t level = 0;
    levelForKeyCount(tree, keys, Logger{}, level);
    MotionKeys reduced;
    buildLevelKeys(tree, clip, level, Logger{}, reduced);
    MotionError e;
    measureMotionError(a.skeleton, full, reduced, errorOptions(a), Logger{}, e);
    return e.max_error;
}

float uniformError(const Asset& a, const Clip& clip, const MotionKeys& full, uint32_t keys) {
    MotionKeys u;
    buildUniformKeys(clip, a.skeleton.jointCount(), keys, Logger{}, u);
    MotionError e;
    measureMotionError(a.skeleton, full, u, errorOptions(a), Logger{}, e);
    return e.max_error;
}

struct TrackSource {
    const TrackKeys* keys;
    std::vector<uint32_t> cursors;
};

Result sampleTracks(void* user, float time, Transform* out, uint32_t count) {
    auto* s = static_cast<TrackSource*>(user);
    return sampleTrackKeys(*s->keys, time, MotionSampleOptions{false}, s->cursors.data(), out, count, Logger{});
}

float trackError(const Asset& a, const Clip& clip, const TrackKeyTree& tree, const MotionKeys& full, uint32_t removals) {
    TrackKeys keys;
    buildTrackKeys(tree, clip, removals, Logger{}, keys);
    TrackSource src{&keys, std::vector<uint32_t>(a.skeleton.jointCount(), 0)};
    MotionError e;
    measurePoseError(a.skeleton, full, PoseSource{sampleTracks, &src}, errorOptions(a), Logger{}, e);
    return e.max_error;
}

MotionTreeOptions modelOptions(const Asset& a) {
    MotionTreeOptions o;
    o.cost = MergeCost::ModelSpace;
    o.point_distance = kVirtualVertexMetres / assetUnitMetres(a);
    return o;
}

std::deque<Named> bundledClips() {
    const char* files[] = {"cesium-man/CesiumMan.glb", "fox/Fox.glb", "robot-expressive/RobotExpressive.glb",
                           "quaternius-wizard/Wizard.glb", "rigged-simple/RiggedSimple.glb", "simple-skin/SimpleSkin.gltf",
                           "rigged-figure/RiggedFigure.glb", "mocap-cmu-bvh/131_01.bvh", "mocap-cmu-bvh/131_02.bvh",
                           "mocap-cmu-bvh/01_03.bvh"};
    std::deque<Named> out;
    for (const char* f : files) {
        out.emplace_back();
        out.back().label = f;
        if (!ok(loadAsset(test::assetPath(f).c_str(), {}, Logger{}, out.back().asset))) {
            std::fprintf(stderr, "skipping %s: does not load\n", f);
            out.pop_back();
        }
    }
    return out;
}

int qualityTable() {
    const std::deque<Named> assets = bundledClips();
    std::printf("## Max error at equal key counts (asset units x 1000: mm for metre rigs; virtual vertices 3 cm from each joint)\n\n");
    std::printf("| clip | source keys | keys | tree PairEnergy | tree Deviation | tree ModelSpace | uniform | ModelSpace / uniform |\n");
    std::printf("|---|---:|---:|---:|---:|---:|---:|---:|\n");
    uint32_t rows = 0, pair_wins = 0, dev_wins = 0, model_wins = 0, model_ties = 0;
    for (const Named& n : assets) {
        for (const Clip& clip : n.asset.clips) {
            MotionTree pair, dev, model;
            MotionTreeOptions popt, dopt, mopt = modelOptions(n.asset);
            popt.cost = MergeCost::PairEnergy;
            dopt.cost = MergeCost::Deviation;
            buildMotionTree(n.asset.skeleton, clip, popt, Logger{}, pair);
            buildMotionTree(n.asset.skeleton, clip, dopt, Logger{}, dev);
            buildMotionTree(n.asset.skeleton, clip, mopt, Logger{}, model);
            MotionKeys full;
            buildLevelKeys(pair, clip, 0, Logger{}, full);
            std::vector<uint32_t> counts;
            for (uint32_t p : {50u, 25u, 10u}) {
                const uint32_t k = std::max(3u, (clip.key_count * p + 50) / 100);
                if (k < clip.key_count && (counts.empty() || counts.back() != k)) counts.push_back(k);
            }
            for (uint32_t k : counts) {
                const float ep = millimetres(n.asset, treeError(n.asset, clip, pair, full, k));
                const float ed = millimetres(n.asset, treeError(n.asset, clip, dev, full, k));
                const float em = millimetres(n.asset, treeError(n.asset, clip, model, full, k));
                const float eu = millimetres(n.asset, uniformError(n.asset, clip, full, k));
                ++rows;
                pair_wins += ep < eu;
                dev_wins += ed < eu;
                model_wins += em < eu;
                model_ties += em == eu;
                std::printf("| %s %s | %u | %u | %.2f | %.2f | %.2f | %.2f | %.2f |\n", n.label.c_str(), clip.name.c_str(),
                            clip.key_count, k, ep, ed, em, eu, eu > 0 ? em / eu : 0.0);
            }
        }
    }
    std::printf("\nrows: %u; below uniform: PairEnergy %u, Deviation %u, ModelSpace %u (%u equal)\n\n", rows, pair_wins,
                dev_wins, model_wins, model_ties);

    std::printf("## Per-track keys vs whole frames at the same max error (ModelSpace cost for both)\n\n");
    std::printf("| clip | joints | whole-frame keys | max error (units x 1000) | track keys, whole frames | track keys, per track | ratio |\n");
    std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
    for (const Named& n : assets) {
        for (const Clip& clip : n.asset.clips) {
            if (clip.key_count < 20) continue;
            const uint32_t joints = n.asset.skeleton.jointCount();
            const MotionTreeOptions dopt = modelOptions(n.asset);
            MotionTree tree;
            buildMotionTree(n.asset.skeleton, clip, dopt, Logger{}, tree);
            TrackKeyTree tracks;
            buildTrackKeyTree(n.asset.skeleton, clip, dopt, Logger{}, tracks);
            MotionKeys full;
            buildLevelKeys(tree, clip, 0, Logger{}, full);
            for (uint32_t p : {25u, 10u}) {
                const uint32_t k = std::max(3u, (clip.key_count * p + 50) / 100);
                const float target = treeError(n.asset, clip, tree, full, k);
                // Most removals whose error stays within the target (bisection; error grows with removals).
                uint32_t lo = 0, hi = tracks.removalCount();
                while (lo < hi) {
                    const uint32_t mid = lo + (hi - lo + 1) / 2;
                    if (trackError(n.asset, clip, tracks, full, mid) <= target) lo = mid;
                    else hi = mid - 1;
                }
                const uint64_t whole = static_cast<uint64_t>(k) * joints;
                const uint64_t per_track = tracks.trackKeysAfter(lo);
                std::printf("| %s %s | %u | %u | %.2f | %llu | %llu | %.2f |\n", n.label.c_str(), clip.name.c_str(), joints,
                            k, millimetres(n.asset, target), static_cast<unsigned long long>(whole),
                            static_cast<unsigned long long>(per_track), static_cast<double>(per_track) / whole);
            }
        }
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    for (int i = 1; i < argc; ++i)
        if (!std::strcmp(argv[i], "--quality-table")) return qualityTable();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
