// Run-time layer benchmarks. Skinning part (this file's skinning functions):
//   BM_Skinning/<isa>/<asset>          cache-resident mesh, 4 influences, positions + blended
//                                      normals, written in original vertex order (the host's buffers)
//   BM_Skinning/yardstick/<asset>      the frozen scalar kernel of b02338a (skinning_yardstick.hpp)
//   BM_SkinningUnitNormals/<isa>/<a>   the same as BM_Skinning with unit normals
//   BM_SkinningGrouped/<isa>/<asset>   the same, written in stream order (host remaps)
//   BM_SkinningCompact/<isa>/<asset>   BM_Skinning on the compact stream (SkinningStreamOptions::compact)
//   BM_SkinningByInfluence/<isa>/<a>   BM_Skinning on a stream in influence order (SkinningStreamOptions::influence_order)
//   BM_SkinningCrowd/<isa>|yardstick   many copies of CesiumMan's stream, out of cache
//   BM_SkinningCrowd/compact-<isa>     the same with compact streams
//   BM_SkinningCrowdShare/<isa>        the share of bandwidth, paired: each iteration runs the
//                                      bandwidth probe (bandwidth_probe.hpp: as many bytes read and
//                                      written as the kernel, in its ratio) and BM_SkinningCrowd's
//                                      kernel back to back; counters: the pairs' median share and spread
//   BM_SkinningCrowdShare/<isa>/2M     the same with the crowd in 2 MB pages (huge_page_arena.hpp)
//   BM_SkinningCrowdShare/<isa>/Fox    the same with copies of Fox (positions only, no normals)
//   BM_SkinningCrowdShare/<isa>/2T     the same on two threads (probe, kernel and cached calls
//                                      each over halves), a host using every core
//   BM_SkinningCrowdShare/pattern-<p>  the same pairs with the kernel replaced by its memory access
//                                      pattern alone (crowd_access_pattern.hpp): the pattern's ceiling
//   BM_StreamBandwidth                 read+write of buffers larger than the LLC, plain stores
//                                      like the kernels': the ceiling for BM_SkinningCrowd's bytes/s
//   BM_StreamBandwidth/nt              the same with non-temporal stores (no read for ownership
//                                      of the written lines): what streaming stores could reach
// Every available ISA is registered by name, so ratios come from one run, e.g.
//   build/simd-rel/benchmarks/bench_runtime --benchmark_filter='BM_Skinning/'
// Crowd frames: crowd_benchmarks.hpp (BM_Crowd, BM_CrowdLayer), registered from main().
#include <benchmark/benchmark.h>

#include <time.h>
#include <unistd.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <memory_resource>
#include <string>
#include <vector>

#include "mlod/core/pose.hpp"
#include "mlod/io/import.hpp"
#include "mlod/simd/skinning_kernels.hpp"
#include "support/test_support.hpp"
#include "bandwidth_probe.hpp"
#include "crowd_access_pattern.hpp"
#include "crowd_benchmarks.hpp"
#include "huge_page_arena.hpp"
#include "skinning_yardstick.hpp"
#include "step_worker.hpp"

using namespace mlod;

namespace {

// ---- skinning ------------------------------------------------------------------------

struct SkinningAsset {
    const char* path;
    const char* name;
};

constexpr SkinningAsset kSkinningAssets[] = {
    {"cesium-man/CesiumMan.glb", "CesiumMan"},
    {"rigged-figure/RiggedFigure.glb", "RiggedFigure"},
    {"rigged-simple/RiggedSimple.glb", "RiggedSimple"},
    {"fox/Fox.glb", "Fox"},
    {"simple-skin/SimpleSkin.gltf", "SimpleSkin"},
    {"robot-expressive/RobotExpressive.glb", "RobotExpressive"},
    {"quaternius-wizard/Wizard.glb", "Wizard"},
    {"male-base-mesh/male_base_mesh.glb", "MaleBaseMesh"},
};

// One posed character: its K=4 stream, the frozen yardstick's layout, palette and packed
// output buffers.
struct SkinningFixture {
    Asset asset;
    SkinningStream stream, compact_stream, influence_stream;
    std::unique_ptr<bench::YardstickSkinning> yardstick;
    std::vector<Mat4> palette_storage;
    Mat4* palette = nullptr;  // kPaletteAlignment-aligned inside palette_storage, as the crowd's palettes
    uint32_t joints = 0;
    std::vector<float> positions, normals;

    explicit SkinningFixture(const char* relative) {
        const std::string path = test::assetPath(relative);
        if (!ok(loadAsset(path.c_str(), ImportOptions{}, Logger{}, asset)) ||
            !ok(stream.build(asset.mesh, asset.skeleton.jointCount(), SkinningStreamOptions{}, path.c_str(), Logger{}))) {
            std::fprintf(stderr, "bench_runtime: cannot prepare %s\n", path.c_str());
            std::abort();
        }
        SkinningStreamOptions compact;
        compact.compact = true;
        if (!ok(compact_stream.build(asset.mesh, asset.skeleton.jointCount(), compact, path.c_str(), Logger{}))) std::abort();
        SkinningStreamOptions by_influence;
        by_influence.influence_order = true;
        if (!ok(influence_stream.build(asset.mesh, asset.skeleton.jointCount(), by_influence, path.c_str(), Logger{})))
            std::abort();
        yardstick = std::make_unique<bench::YardstickSkinning>(asset.mesh);
        const uint32_t n = asset.skeleton.jointCount();
        std::vector<Transform> locals(asset.skeleton.bind_local.begin(), asset.skeleton.bind_local.end());
        if (!asset.clips.empty()) sampleClip(asset.clips[0], n, 0.37f * asset.clips[0].duration, true, locals.data());
        std::vector<Mat4> model(n);
        palette_storage.resize(n + 1);
        static_assert(kPaletteAlignment == sizeof(Mat4), "one spare matrix covers the alignment");
        const uintptr_t base = reinterpret_cast<uintptr_t>(palette_storage.data());
        palette = reinterpret_cast<Mat4*>((base + kPaletteAlignment - 1) & ~uintptr_t{kPaletteAlignment - 1});
        joints = n;
        localToModel(asset.skeleton, locals.data(), model.data());
        skinningPalette(asset.skeleton, model.data(), palette);
        positions.resize(3 * static_cast<size_t>(stream.vertexCount()));
        normals.resize(stream.hasNormals() ? positions.size() : 0);
    }

    SkinningJob job(SkinOutputOrder order, bool unit_normals = false, bool use_compact = false,
                    bool by_influence = false) {
        SkinningJob j;
        j.stream = use_compact ? &compact_stream : by_influence ? &influence_stream : &stream;
        j.palette = palette;
        j.palette_size = joints;
        j.output.positions = positions.data();
        j.output.normals = normals.empty() ? nullptr : normals.data();
        j.output.order = order;
        j.output.unit_normals = unit_normals;
        return j;
    }
    size_t outputBytes() const { return (positions.size() + normals.size()) * sizeof(float); }
    size_t bytesPerCall(bool use_compact = false) const {
        return (use_compact ? compact_stream : stream).streamBytes() + outputBytes();
    }
    size_t yardstickBytesPerCall() const { return yardstick->streamBytes() + outputBytes(); }
};

void reportSkinning(benchmark::State& state, double vertices, double stream_bytes, double moved_bytes) {
    state.counters["vertices/s"] = benchmark::Counter(vertices * static_cast<double>(state.iterations()),
                                                      benchmark::Counter::kIsRate);
    state.counters["stream_B_per_vertex"] = stream_bytes / vertices;
    state.counters["moved_B_per_vertex"] = moved_bytes / vertices;
    state.SetBytesProcessed(static_cast<int64_t>(moved_bytes * static_cast<double>(state.iterations())));
}

void skinResident(benchmark::State& state, SkinningFixture* f, SkinningKernels kernels, SkinOutputOrder order,
                  bool unit_normals, bool use_compact = false, bool by_influence = false) {
    const SkinningJob job = f->job(order, unit_normals, use_compact, by_influence);
    if (!ok(validateSkinningJob(job, Logger{}))) {
        state.SkipWithError("invalid skinning job");
        return;
    }
    for (auto _ : state) {
        kernels.skin(job);
        benchmark::ClobberMemory();
    }
    state.counters["spans"] = job.stream->spanCount();
    state.counters["slots_per_vertex"] = static_cast<double>(job.stream->slotCount()) / job.stream->vertexCount();
    reportSkinning(state, f->stream.vertexCount(), static_cast<double>(job.stream->streamBytes()),
                   static_cast<double>(job.stream->streamBytes() + f->outputBytes()));
}

void skinYardstick(benchmark::State& state, SkinningFixture* f) {
    float* normals = f->normals.empty() ? nullptr : f->normals.data();
    for (auto _ : state) {
        f->yardstick->skin(f->palette, f->positions.data(), normals);
        benchmark::ClobberMemory();
    }
    reportSkinning(state, f->stream.vertexCount(), static_cast<double>(f->yardstick->streamBytes()),
                   static_cast<double>(f->yardstickBytesPerCall()));
}

// Total bytes the out-of-cache cases move: twice the last-level cache, at least 64 MiB,
// at most 1 GiB (a VM may report a host-sized LLC).
size_t outOfCacheBytes() {
    long llc = sysconf(_SC_LEVEL3_CACHE_SIZE);
    if (llc <= 0) llc = sysconf(_SC_LEVEL2_CACHE_SIZE);
    return std::min<size_t>(size_t{1} << 30, std::max<size_t>(size_t{64} << 20, 2 * static_cast<size_t>(std::max(llc, 0L))));
}

// Copies of CesiumMan's stream (or the yardstick's), each with its own output, until
// outOfCacheBytes() is covered. huge_pages: the streams and outputs in one arena advised for
// 2 MB pages (huge_page_arena.hpp), else each in its own heap allocation (4 KB pages).
struct SkinningCrowd {
    SkinningFixture source;
    std::unique_ptr<bench::HugePageArena> arena;  // before the containers: outlives them
    std::vector<std::unique_ptr<SkinningStream>> streams;
    std::vector<std::unique_ptr<bench::YardstickSkinning>> yardsticks;
    std::vector<std::pmr::vector<float>> outputs;  // positions then normals, per character
    std::vector<SkinningJob> jobs;
    std::unique_ptr<bench::BandwidthProbe> probe;  // BM_SkinningCrowdShare's, made on first use (in the same memory)
    size_t bytes = 0, stream_bytes = 0;

    explicit SkinningCrowd(bool yardstick, bool use_compact = false, bool huge_pages = false,
                           const char* asset = "cesium-man/CesiumMan.glb")
        : source(asset) {
        const size_t target = outOfCacheBytes();
        const size_t per = yardstick ? source.yardstickBytesPerCall() : source.bytesPerCall(use_compact);
        const size_t count = (target + per - 1) / per;
        const size_t floats = 3 * static_cast<size_t>(source.stream.vertexCount());
        // Room for each copy's bytes, the arrays the kernels do not read (groupedToOriginal),
        // alignment, and the bandwidth probe's two buffers (as many bytes again).
        if (huge_pages) arena = std::make_unique<bench::HugePageArena>(count * (2 * per + 4 * floats + 4096));
        std::pmr::memory_resource* r = arena ? arena.get() : std::pmr::get_default_resource();
        for (size_t c = 0; c < count; ++c) {
            if (yardstick) yardsticks.push_back(std::make_unique<bench::YardstickSkinning>(*source.yardstick));
            else {
                streams.push_back(std::make_unique<SkinningStream>(r));
                *streams.back() = use_compact ? source.compact_stream : source.stream;  // keeps r (pmr copy assignment)
            }
            outputs.emplace_back(2 * floats, 0.0f, r);
        }
        for (size_t c = 0; c < count && !yardstick; ++c) {
            SkinningJob j = source.job(SkinOutputOrder::Original);
            j.stream = streams[c].get();
            j.output.positions = outputs[c].data();
            j.output.normals = source.normals.empty() ? nullptr : outputs[c].data() + floats;
            jobs.push_back(j);
        }
        bytes = count * per;
        stream_bytes = count * (yardstick          ? source.yardstick->streamBytes()
                                : use_compact ? source.compact_stream.streamBytes()
                                              : source.stream.streamBytes());
    }
    size_t characters() const { return outputs.size(); }
};

// Built on first use (about 2x LLC each), shared by the ISAs and the paired share.
// positions_only: copies of Fox (no normals) instead of CesiumMan.
SkinningCrowd& kernelCrowd(bool use_compact, bool huge_pages = false, bool positions_only = false) {
    if (positions_only) {
        static SkinningCrowd fox_crowd(false, false, false, "fox/Fox.glb");
        return fox_crowd;
    }
    if (huge_pages) {
        static SkinningCrowd huge_float_crowd(false, false, true);
        return huge_float_crowd;
    }
    if (use_compact) {
        static SkinningCrowd compact_crowd(false, true);
        return compact_crowd;
    }
    static SkinningCrowd float_crowd(false);
    return float_crowd;
}

void BM_SkinningCrowd(benchmark::State& state, SkinningKernels kernels, bool use_compact) {
    SkinningCrowd& crowd = kernelCrowd(use_compact);
    for (auto _ : state) {
        for (const SkinningJob& j : crowd.jobs) kernels.skin(j);
        benchmark::ClobberMemory();
    }
    const double vertices = static_cast<double>(crowd.characters()) * crowd.source.stream.vertexCount();
    state.counters["characters"] = static_cast<double>(crowd.characters());
    state.counters["MiB"] = static_cast<double>(crowd.bytes) / (1 << 20);
    reportSkinning(state, vertices, static_cast<double>(crowd.stream_bytes), static_cast<double>(crowd.bytes));
}

double threadSeconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

// The share of bandwidth measured in pairs, for a loaded machine where the bandwidth itself
// moves between runs: each iteration runs the probe (bandwidth_probe.hpp: the kernel's bytes
// read and written, in its ratio, in the same kind of memory) and the kernel over the crowd
// back to back, alternating which goes first; the pair's share is the kernel's bytes/s over
// the probe's. Thread CPU time, so a preempted pair is not charged for the wait. Also per
// pair: the kernel's in-cache time for the same calls (cached_ms) and how much of the
// shorter of memory and compute time the kernel hides (overlap).
// huge_pages: the crowd in a 2 MB-page arena (the float stream only); positions_only: Fox's
// crowd (no normals). pattern >= 0: the kernel replaced by its access pattern alone
// (crowd_access_pattern.hpp, AccessPattern(pattern)): the ceiling of that pattern. threads 2: probe, kernel and cached calls each split in halves over
// the benchmark's thread and one worker (StepWorker: the benchmark's threads, the SDK has
// none), a host skinning its crowd on every core; each part's time is the longer of the two
// threads' CPU times.
void BM_SkinningCrowdShare(benchmark::State& state, SkinningKernels kernels, bool use_compact, bool huge_pages,
                           bool positions_only, unsigned threads, int pattern) {
    SkinningCrowd& crowd = kernelCrowd(use_compact, huge_pages, positions_only);
    if (!crowd.probe)
        crowd.probe = std::make_unique<bench::BandwidthProbe>(
            crowd.stream_bytes, crowd.bytes - crowd.stream_bytes,
            crowd.arena ? static_cast<std::pmr::memory_resource*>(crowd.arena.get()) : std::pmr::get_default_resource());
    std::vector<double> shares, probe_s, kernel_s;
    uint32_t sinks[2] = {0, 0};
    float seed = 1.0f;
    const size_t n = crowd.jobs.size();
    // Part `t` of `threads`: the probe's part t, the jobs [n t / threads, n (t + 1) / threads),
    // and as many calls on the part's first character (its bytes in cache: the kernel's
    // compute time with no memory wait, what perfect overlap would leave).
    enum class Phase { Probe, Kernel, Cached };
    Phase phase = Phase::Probe;
    double wall[2][2] = {};  // each thread's wall start and end of the last part (steady clock, s)
    const auto wallNow = [] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    };
    const auto part = [&](unsigned t) {
        wall[t][0] = wallNow();
        const double t0 = threadSeconds();
        const size_t first = n * t / threads, last = n * (t + 1) / threads;
        if (phase == Phase::Probe) sinks[t] ^= crowd.probe->run(seed, t, threads);
        else
            for (size_t c = first; c < last; ++c) {
                const SkinningJob& j = crowd.jobs[phase == Phase::Kernel ? c : first];
                if (pattern < 0) kernels.skin(j);
                else sinks[t] ^= bench::walkAccessPattern(static_cast<bench::AccessPattern>(pattern), j);
            }
        benchmark::ClobberMemory();
        const double cpu = threadSeconds() - t0;
        wall[t][1] = wallNow();
        return cpu;
    };
    double worker_s = 0.0;
    std::unique_ptr<bench::StepWorker> worker;
    if (threads > 1) worker = std::make_unique<bench::StepWorker>([&] { worker_s = part(1); });
    // Two threads: how much of the two parts' wall spans ran at the same time (intersection
    // over union: 1 fully concurrent, 0 one after the other; CPU times alone cannot show it),
    // and the part's wall span (the union).
    std::vector<double> concurrent_probe, concurrent_kernel, probe_wall, kernel_wall;
    const auto run = [&](Phase p) {
        phase = p;
        if (worker) worker->start();
        double s = part(0);
        if (worker) {
            worker->wait();
            s = std::max(s, worker_s);
            const double lo = std::max(wall[0][0], wall[1][0]), hi = std::min(wall[0][1], wall[1][1]);
            const double span = std::max(wall[0][1], wall[1][1]) - std::min(wall[0][0], wall[1][0]);
            const double both = span > 0.0 ? std::max(0.0, hi - lo) / span : 0.0;
            if (p == Phase::Probe) concurrent_probe.push_back(both), probe_wall.push_back(span);
            if (p == Phase::Kernel) concurrent_kernel.push_back(both), kernel_wall.push_back(span);
        }
        if (p == Phase::Probe) seed += 1.0f;
        return s;
    };
    std::vector<double> cached_s, overlaps;
    for (auto _ : state) {
        const bool probe_first = shares.size() % 2 == 0;
        const double p1 = probe_first ? run(Phase::Probe) : 0.0;
        const double k = run(Phase::Kernel);
        const double p = probe_first ? p1 : run(Phase::Probe);
        const double c = run(Phase::Cached);
        probe_s.push_back(p);
        kernel_s.push_back(k);
        cached_s.push_back(c);
        shares.push_back(p / k * static_cast<double>(crowd.bytes) / static_cast<double>(crowd.probe->bytes()));
        overlaps.push_back((p + c - k) / std::min(p, c));  // 1: all of the shorter hidden, 0: none
    }
    worker.reset();
    benchmark::DoNotOptimize(sinks[0] ^ sinks[1]);
    state.counters["threads"] = threads;
    if (threads > 1) {
        state.counters["concurrent_probe"] = quantile(concurrent_probe, 0.5);
        state.counters["concurrent_kernel"] = quantile(concurrent_kernel, 0.5);
        std::vector<double> wall_shares;  // the pairs' share from wall spans
        for (size_t i = 0; i < probe_wall.size(); ++i)
            wall_shares.push_back(probe_wall[i] / kernel_wall[i] * static_cast<double>(crowd.bytes) /
                                  static_cast<double>(crowd.probe->bytes()));
        state.counters["share_wall"] = quantile(wall_shares, 0.5);
    }
    state.counters["pairs"] = static_cast<double>(shares.size());
    state.counters["share"] = quantile(shares, 0.5);
    state.counters["share_min"] = quantile(shares, 0.0);
    state.counters["share_max"] = quantile(shares, 1.0);
    state.counters["probe_ms"] = 1e3 * quantile(probe_s, 0.5);
    state.counters["kernel_ms"] = 1e3 * quantile(kernel_s, 0.5);
    state.counters["cached_ms"] = 1e3 * quantile(cached_s, 0.5);
    state.counters["overlap"] = quantile(overlaps, 0.5);
    state.counters["kernel_over_probe"] = quantile(kernel_s, 0.5) / quantile(probe_s, 0.5);
    state.counters["probe_GBps"] = 1e-9 * static_cast<double>(crowd.probe->bytes()) / quantile(probe_s, 0.5);
    if (crowd.arena) state.counters["huge_MiB"] = bench::HugePageArena::processHugeMiB();
    state.counters["moved_B_per_vertex"] =
        static_cast<double>(crowd.bytes) / (static_cast<double>(crowd.characters()) * crowd.source.stream.vertexCount());
}

void BM_SkinningCrowdYardstick(benchmark::State& state) {
    static SkinningCrowd crowd(true);
    const size_t floats = 3 * static_cast<size_t>(crowd.source.stream.vertexCount());
    for (auto _ : state) {
        for (size_t c = 0; c < crowd.characters(); ++c)
            crowd.yardsticks[c]->skin(crowd.source.palette, crowd.outputs[c].data(), crowd.outputs[c].data() + floats);
        benchmark::ClobberMemory();
    }
    const double vertices = static_cast<double>(crowd.characters()) * crowd.source.stream.vertexCount();
    state.counters["characters"] = static_cast<double>(crowd.characters());
    state.counters["MiB"] = static_cast<double>(crowd.bytes) / (1 << 20);
    reportSkinning(state, vertices, static_cast<double>(crowd.stream_bytes), static_cast<double>(crowd.bytes));
}

// Read + write bandwidth: dst = src * s, counting the bytes read and written. Plain stores,
// like the kernels: each written line is also read for ownership, which the count leaves
// out on both sides, so BM_SkinningCrowd / BM_StreamBandwidth compares like with like. `nt`:
// non-temporal stores (x86; plain elsewhere), the ceiling a streaming-store kernel would
// be held to (docs/skinning.md, "Out of cache").
void BM_StreamBandwidth(benchmark::State& state, bool nt) {
    const size_t floats = outOfCacheBytes() / sizeof(float) / 2;
    static std::vector<float> src(floats, 1.0f), dst(floats, 0.0f);
    float scale = 1.0f;
    for (auto _ : state) {
        const float* in = src.data();
        float* out = dst.data();
        size_t i = 0;
#if defined(__SSE2__)
        if (nt) {
            for (; i < floats && reinterpret_cast<uintptr_t>(out + i) % 64 != 0; ++i) out[i] = in[i] * scale;
            const __m128 s = _mm_set1_ps(scale);
            for (; i + 16 <= floats; i += 16)
                for (size_t k = 0; k < 16; k += 4) _mm_stream_ps(out + i + k, _mm_mul_ps(_mm_loadu_ps(in + i + k), s));
            _mm_sfence();
        }
#endif
        for (; i < floats; ++i) out[i] = in[i] * scale;
        benchmark::ClobberMemory();
        scale = out[floats / 2] == 0.0f ? 1.0f : scale;  // keeps the loop from being hoisted
    }
    state.counters["MiB"] = static_cast<double>(2 * floats * sizeof(float)) / (1 << 20);
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(2 * floats * sizeof(float)));
}

void registerSkinningBenchmarks() {
    std::vector<SkinningKernels> tables;
    for (uint32_t i = 0; i < kIsaCount; ++i) {
        const Isa isa = static_cast<Isa>(i);
        if (isaAvailable(isa)) tables.push_back(selectKernels(static_cast<IsaPreference>(i + 1)));
    }
    // Fixtures live for the whole run (benchmarks hold raw pointers to them).
    static std::vector<std::unique_ptr<SkinningFixture>> fixtures;
    for (const SkinningAsset& a : kSkinningAssets) {
        fixtures.push_back(std::make_unique<SkinningFixture>(a.path));
        SkinningFixture* f = fixtures.back().get();
        benchmark::RegisterBenchmark(("BM_Skinning/yardstick/" + std::string(a.name)).c_str(), skinYardstick, f);
        for (const SkinningKernels& k : tables) {
            const std::string isa = isaName(k.isa);
            benchmark::RegisterBenchmark(("BM_Skinning/" + isa + "/" + a.name).c_str(), skinResident, f, k,
                                         SkinOutputOrder::Original, false, false, false);
            benchmark::RegisterBenchmark(("BM_SkinningCompact/" + isa + "/" + a.name).c_str(), skinResident, f, k,
                                         SkinOutputOrder::Original, false, true, false);
            benchmark::RegisterBenchmark(("BM_SkinningByInfluence/" + isa + "/" + a.name).c_str(), skinResident, f, k,
                                         SkinOutputOrder::Original, false, false, true);
        }
    }
    for (size_t i = 0; i < 2; ++i) {  // CesiumMan and RiggedFigure: unit normals, and grouped order
        for (const SkinningKernels& k : tables) {
            const std::string suffix = std::string(isaName(k.isa)) + "/" + kSkinningAssets[i].name;
            benchmark::RegisterBenchmark(("BM_SkinningUnitNormals/" + suffix).c_str(), skinResident,
                                         fixtures[i].get(), k, SkinOutputOrder::Original, true, false, false);
            benchmark::RegisterBenchmark(("BM_SkinningGrouped/" + suffix).c_str(), skinResident, fixtures[i].get(), k,
                                         SkinOutputOrder::Grouped, false, false, false);
        }
    }
    benchmark::RegisterBenchmark("BM_SkinningCrowd/yardstick", BM_SkinningCrowdYardstick)->Unit(benchmark::kMillisecond);
    for (const SkinningKernels& k : tables)
        for (bool c : {false, true})
            benchmark::RegisterBenchmark(("BM_SkinningCrowd/" + std::string(c ? "compact-" : "") + isaName(k.isa)).c_str(),
                                         BM_SkinningCrowd, k, c)
                ->Unit(benchmark::kMillisecond);
    for (const SkinningKernels& k : tables) {  // 8 pairs a repetition, whatever --benchmark_min_time says
        const std::string isa = isaName(k.isa);
        for (bool c : {false, true})
            benchmark::RegisterBenchmark(("BM_SkinningCrowdShare/" + std::string(c ? "compact-" : "") + isa).c_str(),
                                         BM_SkinningCrowdShare, k, c, false, false, 1u, -1)
                ->Iterations(8)
                ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("BM_SkinningCrowdShare/" + isa + "/2T").c_str(), BM_SkinningCrowdShare, k, false, false, false, 2u, -1)
            ->Iterations(8)
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("BM_SkinningCrowdShare/" + isa + "/2M").c_str(), BM_SkinningCrowdShare, k, false, true, false, 1u, -1)
            ->Iterations(8)
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("BM_SkinningCrowdShare/" + isa + "/Fox").c_str(), BM_SkinningCrowdShare, k, false, false, true, 1u, -1)
            ->Iterations(8)
            ->Unit(benchmark::kMillisecond);
    }
    for (int p = 0; p <= static_cast<int>(bench::AccessPattern::StoresOnly); ++p)  // ISA-free: the first table's
        benchmark::RegisterBenchmark(
            ("BM_SkinningCrowdShare/pattern-" + std::string(bench::accessPatternName(static_cast<bench::AccessPattern>(p)))).c_str(),
            BM_SkinningCrowdShare, tables[0], false, false, false, 1u, p)
            ->Iterations(8)
            ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_StreamBandwidth", BM_StreamBandwidth, false)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_StreamBandwidth/nt", BM_StreamBandwidth, true)->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    registerSkinningBenchmarks();
    mlod::bench::registerCrowdBenchmarks();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
