// How each build stage's time grows with its input, up to 10x the largest bundled input
// (docs/reliability.md, "Cost of each stage"). Google Benchmark fits the complexity
// (the _BigO and _RMS rows):
//   BM_BvhImport/<frames>        the BVH importer on 01_03.bvh's hierarchy (31 joints) with
//                                its frames repeated: 4511 (the largest bundled BVH) .. 45110
//   BM_TypeBuild/<triangles>     every layer of a character type (skeleton, mesh, motion) of a
//                                32-joint tube: 5376 triangles (Wizard, the largest bundled
//                                mesh) .. 53760, one 120-key clip
//   BM_SkeletonBuild/<depth>     the skeleton layer of a chain `depth` joints deep (its
//                                closure is the stage that grows fastest with depth)
//   build/release/benchmarks/bench_scaling --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "mlod/io/import.hpp"
#include "mlod/runtime/crowd_context.hpp"
#include "mlod/skeleton/skeleton_lod.hpp"
#include "support/generated_rigs.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

// 01_03.bvh with its motion repeated to `frames` frames (in memory).
std::string bvhWithFrames(int64_t frames) {
    std::ifstream in(test::assetPath("mocap-cmu-bvh/01_03.bvh"), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t motion = text.find("MOTION");
    const size_t first = text.find('\n', text.find("Frame Time:", motion)) + 1;
    if (motion == std::string::npos || first == 0) std::abort();
    std::string out = text.substr(0, motion) + "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: .0083333\n";
    std::string lines = text.substr(first);
    if (!lines.empty() && lines.back() != '\n') lines += '\n';
    size_t at = 0;
    for (int64_t f = 0; f < frames; ++f) {
        if (at >= lines.size()) at = 0;
        const size_t end = lines.find('\n', at);
        out.append(lines, at, end - at + 1);
        at = end + 1;
    }
    return out;
}

void BM_BvhImport(benchmark::State& state) {
    const std::string text = bvhWithFrames(state.range(0));
    const std::string path = "/tmp/mlod_bench_scaling.bvh";
    std::ofstream(path, std::ios::binary) << text;
    ImportOptions o;
    for (auto _ : state) {
        Asset a;
        if (!ok(importBvh(path.c_str(), o, Logger{}, a))) state.SkipWithError("import failed");
        benchmark::DoNotOptimize(&a);
    }
    std::remove(path.c_str());
    state.SetComplexityN(state.range(0));
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(text.size()));
}

void BM_TypeBuild(benchmark::State& state) {
    Asset asset;
    test::makeTube(asset, 32, static_cast<uint32_t>(state.range(0)), 120);
    for (auto _ : state) {
        CharacterType type;
        if (!ok(type.build(asset, CharacterTypeOptions{}, "tube", Logger{}))) state.SkipWithError("build failed");
        benchmark::DoNotOptimize(&type);
    }
    state.SetComplexityN(asset.mesh.triangleCount());
}

void BM_SkeletonBuild(benchmark::State& state) {
    Asset asset;
    test::makeTube(asset, static_cast<uint32_t>(state.range(0)), 2000, 30);
    for (auto _ : state) {
        SkeletonLod lod;
        if (!ok(lod.build(asset, Logger{}))) state.SkipWithError("build failed");
        benchmark::DoNotOptimize(&lod);
    }
    state.SetComplexityN(state.range(0));
}

}  // namespace

BENCHMARK(BM_BvhImport)->Arg(4511)->Arg(9022)->Arg(22555)->Arg(45110)->Unit(benchmark::kMillisecond)->Complexity();
BENCHMARK(BM_TypeBuild)->Arg(5376)->Arg(10752)->Arg(26880)->Arg(53760)->Unit(benchmark::kMillisecond)->Complexity();
BENCHMARK(BM_SkeletonBuild)->Arg(32)->Arg(64)->Arg(160)->Arg(320)->Unit(benchmark::kMillisecond)->Complexity();
BENCHMARK_MAIN();
