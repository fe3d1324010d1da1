// Run-time layer benchmarks. Skinning part (this file's skinning functions):
//   BM_Skinning/<isa>/<asset>          cache-resident mesh, 4 influences, positions + normals,
//                                      written in original vertex order (the host's buffers)
//   BM_SkinningGrouped/<isa>/<asset>   the same, written in grouped order (host remaps)
//   BM_SkinningCrowd/<isa>             many copies of CesiumMan's stream, out of cache
//   BM_StreamBandwidth                 read+write of a buffer larger than the LLC: the
//                                      ceiling for BM_SkinningCrowd's bytes/s
// Every available ISA is registered by name, so ratios come from one run, e.g.
//   build/simd-rel/benchmarks/bench_runtime --benchmark_filter='BM_Skinning/'
// Crowd frames: crowd_benchmarks.hpp (BM_Crowd, BM_CrowdLayer), registered from main().
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "mlod/core/pose.hpp"
#include "mlod/io/import.hpp"
#include "mlod/simd/skinning_kernels.hpp"
#include "support/test_support.hpp"
#include "crowd_benchmarks.hpp"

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

// One posed character: its K=4 stream, palette, scratch and packed output buffers.
struct SkinningFixture {
    Asset asset;
    SkinningStream stream;
    std::vector<Mat4> palette;
    std::vector<float> scratch;
    std::vector<float> positions, normals;

    explicit SkinningFixture(const char* relative) {
        const std::string path = test::assetPath(relative);
        if (!ok(loadAsset(path.c_str(), ImportOptions{}, Logger{}, asset)) ||
            !ok(stream.build(asset.mesh, asset.skeleton.jointCount(), SkinningStreamOptions{}, path.c_str(), Logger{}))) {
            std::fprintf(stderr, "bench_runtime: cannot prepare %s\n", path.c_str());
            std::abort();
        }
        const uint32_t n = asset.skeleton.jointCount();
        std::vector<Transform> locals(asset.skeleton.bind_local.begin(), asset.skeleton.bind_local.end());
        if (!asset.clips.empty()) sampleClip(asset.clips[0], n, 0.37f * asset.clips[0].duration, true, locals.data());
        std::vector<Mat4> model(n);
        palette.resize(n);
        localToModel(asset.skeleton, locals.data(), model.data());
        skinningPalette(asset.skeleton, model.data(), palette.data());
        scratch.resize(paletteScratchFloats(stream));
        positions.resize(3 * static_cast<size_t>(stream.vertexCount()));
        normals.resize(stream.hasNormals() ? positions.size() : 0);
    }

    SkinningJob job(SkinOutputOrder order) {
        SkinningJob j;
        j.stream = &stream;
        j.palette = palette.data();
        j.palette_size = static_cast<uint32_t>(palette.size());
        j.palette_scratch = scratch.data();
        j.output.positions = positions.data();
        j.output.normals = normals.empty() ? nullptr : normals.data();
        j.output.order = order;
        return j;
    }
    size_t bytesPerCall() const {
        return stream.streamBytes() + (positions.size() + normals.size()) * sizeof(float);
    }
};

void reportSkinning(benchmark::State& state, double vertices, double bytes) {
    state.counters["vertices/s"] = benchmark::Counter(vertices * static_cast<double>(state.iterations()),
                                                      benchmark::Counter::kIsRate);
    state.SetBytesProcessed(static_cast<int64_t>(bytes * static_cast<double>(state.iterations())));
}

void skinResident(benchmark::State& state, SkinningFixture* f, SkinningKernels kernels, SkinOutputOrder order) {
    const SkinningJob job = f->job(order);
    if (!ok(validateSkinningJob(job, Logger{}))) {
        state.SkipWithError("invalid skinning job");
        return;
    }
    for (auto _ : state) {
        kernels.skin(job);
        benchmark::ClobberMemory();
    }
    reportSkinning(state, f->stream.vertexCount(), static_cast<double>(f->bytesPerCall()));
}

// Total bytes the out-of-cache cases move: twice the last-level cache, at least 64 MiB.
size_t outOfCacheBytes() {
    long llc = sysconf(_SC_LEVEL3_CACHE_SIZE);
    if (llc <= 0) llc = sysconf(_SC_LEVEL2_CACHE_SIZE);
    return std::max<size_t>(size_t{64} << 20, 2 * static_cast<size_t>(std::max(llc, 0L)));
}

// Copies of CesiumMan's stream, each with its own output, until outOfCacheBytes() is covered.
struct SkinningCrowd {
    SkinningFixture source{"cesium-man/CesiumMan.glb"};
    std::vector<std::unique_ptr<SkinningStream>> streams;
    std::vector<std::vector<float>> outputs;  // positions then normals, per character
    std::vector<SkinningJob> jobs;
    size_t bytes = 0;

    SkinningCrowd() {
        const size_t target = outOfCacheBytes();
        const size_t per = source.bytesPerCall();
        const size_t count = (target + per - 1) / per;
        const size_t floats = 3 * static_cast<size_t>(source.stream.vertexCount());
        for (size_t c = 0; c < count; ++c) {
            streams.push_back(std::make_unique<SkinningStream>(source.stream));
            outputs.emplace_back(2 * floats, 0.0f);
        }
        for (size_t c = 0; c < count; ++c) {
            SkinningJob j = source.job(SkinOutputOrder::Original);
            j.stream = streams[c].get();
            j.output.positions = outputs[c].data();
            j.output.normals = outputs[c].data() + floats;
            jobs.push_back(j);
        }
        bytes = count * per;
    }
};

void BM_SkinningCrowd(benchmark::State& state, SkinningKernels kernels) {
    static SkinningCrowd crowd;  // built on first use (about 2x LLC), shared by the ISAs
    for (auto _ : state) {
        for (const SkinningJob& j : crowd.jobs) kernels.skin(j);
        benchmark::ClobberMemory();
    }
    state.counters["characters"] = static_cast<double>(crowd.jobs.size());
    state.counters["MiB"] = static_cast<double>(crowd.bytes) / (1 << 20);
    reportSkinning(state, static_cast<double>(crowd.jobs.size()) * crowd.source.stream.vertexCount(),
                   static_cast<double>(crowd.bytes));
}

// Read + write bandwidth (no non-temporal stores, like the kernels): dst = src * s.
void BM_StreamBandwidth(benchmark::State& state) {
    const size_t floats = outOfCacheBytes() / sizeof(float);
    static std::vector<float> src(floats, 1.0f), dst(floats, 0.0f);
    float scale = 1.0f;
    for (auto _ : state) {
        const float* in = src.data();
        float* out = dst.data();
        for (size_t i = 0; i < floats; ++i) out[i] = in[i] * scale;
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
        for (const SkinningKernels& k : tables) {
            const std::string isa = isaName(k.isa);
            benchmark::RegisterBenchmark(("BM_Skinning/" + isa + "/" + a.name).c_str(), skinResident, f, k,
                                         SkinOutputOrder::Original);
        }
    }
    for (size_t i = 0; i < 2; ++i) {  // CesiumMan and RiggedFigure: original vs grouped order
        for (const SkinningKernels& k : tables)
            benchmark::RegisterBenchmark(
                ("BM_SkinningGrouped/" + std::string(isaName(k.isa)) + "/" + kSkinningAssets[i].name).c_str(),
                skinResident, fixtures[i].get(), k, SkinOutputOrder::Grouped);
    }
    for (const SkinningKernels& k : tables)
        benchmark::RegisterBenchmark(("BM_SkinningCrowd/" + std::string(isaName(k.isa))).c_str(), BM_SkinningCrowd, k)
            ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_StreamBandwidth", BM_StreamBandwidth)->Unit(benchmark::kMillisecond);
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
