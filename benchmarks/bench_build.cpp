// The offline side against the run-time's creation, in one run so the ratios hold:
//   BM_CharacterTypeBuild/<asset>   every layer of a bundled asset (what a type costs, once)
//   BM_TypeCacheLoad/<asset>        the same type loaded from its cache file's bytes in memory
//                                   (every check and the validation included; the file read is not)
//   BM_ContextCreate/<characters>   a context over CesiumMan's prebuilt type (pool only)
//   build/release/benchmarks/bench_build --benchmark_min_time=0.3
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "mlod/io/import.hpp"
#include "mlod/offline/type_cache.hpp"
#include "mlod/runtime/crowd_context.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

struct BundledAsset {
    const char* path;
    const char* name;
};
constexpr BundledAsset kAssets[] = {{"cesium-man/CesiumMan.glb", "CesiumMan"},
                                    {"fox/Fox.glb", "Fox"},
                                    {"rigged-figure/RiggedFigure.glb", "RiggedFigure"},
                                    {"robot-expressive/RobotExpressive.glb", "RobotExpressive"}};

void loadOrDie(const char* relative, Asset& asset) {
    const std::string path = test::assetPath(relative);
    if (!ok(loadAsset(path.c_str(), ImportOptions{}, Logger{}, asset))) {
        std::fprintf(stderr, "bench_build: cannot load %s\n", path.c_str());
        std::abort();
    }
}

void BM_CharacterTypeBuild(benchmark::State& state, const char* relative) {
    Asset asset;
    loadOrDie(relative, asset);
    for (auto _ : state) {
        CharacterType type;
        if (!ok(type.build(asset, CharacterTypeOptions{}, relative, Logger{}))) state.SkipWithError("build failed");
        benchmark::DoNotOptimize(&type);
    }
}

void BM_TypeCacheLoad(benchmark::State& state, const char* relative) {
    Asset asset;
    loadOrDie(relative, asset);
    std::vector<unsigned char> bytes;
    {
        CharacterType built;
        if (!ok(built.build(asset, CharacterTypeOptions{}, relative, Logger{}))) std::abort();
        bytes.resize(typeCacheSize(built));
        if (!ok(writeTypeCache(built, bytes.data(), bytes.size(), Logger{}))) std::abort();
    }
    for (auto _ : state) {
        CharacterType type;
        if (!ok(loadTypeCache(bytes.data(), bytes.size(), InputLimits{}, relative, Logger{}, type)))
            state.SkipWithError("load failed");
        benchmark::DoNotOptimize(&type);
    }
    state.counters["file_MB"] = static_cast<double>(bytes.size()) / 1e6;
}

void BM_ContextCreate(benchmark::State& state) {
    static Asset asset;  // benchmark-only: loaded and built once per process
    static CharacterType type;
    if (!type.built()) {
        loadOrDie(kAssets[0].path, asset);
        if (!ok(type.build(asset, CharacterTypeOptions{}, kAssets[0].path, Logger{}))) std::abort();
    }
    CrowdContextOptions o;
    o.max_characters = static_cast<uint32_t>(state.range(0));
    for (auto _ : state) {
        CrowdContext ctx;
        if (!ok(ctx.create(type, o, Logger{}))) state.SkipWithError("create failed");
        benchmark::DoNotOptimize(&ctx);
    }
}

}  // namespace

BENCHMARK(BM_ContextCreate)->Arg(64)->Arg(1024)->Unit(benchmark::kMicrosecond);

int main(int argc, char** argv) {
    for (const BundledAsset& a : kAssets)
        benchmark::RegisterBenchmark((std::string("BM_CharacterTypeBuild/") + a.name).c_str(), BM_CharacterTypeBuild,
                                     a.path)
            ->Unit(benchmark::kMillisecond);
    for (const BundledAsset& a : kAssets)
        benchmark::RegisterBenchmark((std::string("BM_TypeCacheLoad/") + a.name).c_str(), BM_TypeCacheLoad, a.path)
            ->Unit(benchmark::kMillisecond);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
