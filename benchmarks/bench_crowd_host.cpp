// Crowd frames the way a host drives mlod.h (the C ABI only), the method of issue 13's
// independent harness (docs/benchmarks.md, "Crowd frames: the host method"):
//   - every re-posed character is skinned into its own vertex buffer (a host that keeps last
//     frame's output for update-rate LoD must: buffers are out of cache, as in a game);
//   - every character's index buffer is taken, and its vertices written, one of three ways:
//     `compact`: mlod_character_skin_compact writes the level's vertices densely and
//       mlod_character_get_compact_indices gives the pointer to its level's compact buffer;
//     `shared`: mlod_character_skin writes them at their ids in the full vertex buffer (a
//       coarse level's few vertices spread over all of it) and mlod_character_get_shared_indices
//       gives the pointer to its level's shared buffer (no copy);
//     `copy`: as `shared`, but every character's index buffer is copied every frame into its
//       own memory (mlod_character_write_indices), re-posed or not;
//   - a barrier between update_range and the outputs, as mlod.h's threading rules require.
// 1000 CesiumMan evenly from 1 to 200 m, distance metric with the default ranges:
//   BM_CrowdHost/<full|lod>/<near_far|random>/<split>/<compact|shared|copy>
//     split: threads:1; threads:2/slots (update_range and outputs split by slot halves: the
//     old way); threads:2/balanced (mlod_context_get_job_ranges, 2 jobs per phase: the
//     update_range ranges by MLOD_JOB_UPDATE cost, the outputs' by MLOD_JOB_SKIN cost).
//   near_far: slots spawned from the nearest character to the farthest; random: a fixed
//   shuffle of the same positions.
// Counters (per frame, CPU time from CLOCK_THREAD_CPUTIME_ID, not disturbed by other
// processes taking the cores): cpu_ms = begin_frame + every job; crit_ms = begin_frame +
// the slowest job (the frame's critical path on idle cores); balance = max job / mean job;
// cpu_speedup = cpu_ms / crit_ms. Wall time is real time (noisy on a shared machine).
//   build/release/benchmarks/bench_crowd_host --benchmark_repetitions=5
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "mlod/mlod.h"
#include "step_worker.hpp"
#include "support/test_support.hpp"

namespace {

constexpr uint32_t kCharacters = 1000;
constexpr uint32_t kMaxThreads = 2;

double threadSeconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// CesiumMan's character type, built once per process through the C ABI.
struct HostType {
    mlod_asset* asset = nullptr;
    mlod_character_type* type = nullptr;
    bool normals = false;
    HostType() {
        const std::string path = mlod::test::assetPath("cesium-man/CesiumMan.glb");
        mlod_asset_load_desc load;
        MLOD_INIT(&load);
        load.path = path.c_str();
        mlod_character_type_desc desc;
        MLOD_INIT(&desc);
        mlod_asset_info info;
        MLOD_INIT(&info);
        if (mlod_asset_load(&load, MLOD_HEADER_VERSION, &asset) != MLOD_OK ||
            mlod_asset_get_info(asset, &info) != MLOD_OK ||
            mlod_character_type_create(asset, &desc, MLOD_HEADER_VERSION, &type) != MLOD_OK)
            type = nullptr;
        normals = (info.flags & MLOD_ASSET_HAS_NORMALS) != 0u;
    }
};

HostType& hostType() {
    static HostType t;  // benchmark-only: lives for the process
    return t;
}

enum class Split { One, Slots, Balanced };
enum class Output { Compact, Shared, Copy };

struct HostCrowd {
    mlod_context* ctx = nullptr;
    mlod_context_info info{};
    bool normals = false;
    Output mode = Output::Compact;
    std::vector<mlod_character_id> by_slot;   // the host's table from slot to character
    std::vector<float> vertices;              // per slot: vertex_buffer_size * 6 floats
    std::vector<uint32_t> indices;            // per slot: max_index_count (copy)
    std::vector<const uint32_t*> shared;      // per slot: its level's buffer (shared)
    std::vector<uint32_t> index_count;
    std::vector<unsigned char> scratch[kMaxThreads];
    bool failed = false;

    ~HostCrowd() { mlod_context_destroy(ctx); }

    bool setUp(const HostType& t, bool lod, bool random_order, Output output) {
        normals = t.normals;
        mode = output;
        mlod_context_desc desc;
        MLOD_INIT(&desc);
        desc.max_characters = kCharacters;
        desc.metric = MLOD_LOD_DISTANCE;  // ranges 0: the defaults (5-60, 5-80, 10-100 m)
        desc.full_detail_layers = lod ? 0u : 0x7u;
        const mlod_character_type* types[1] = {t.type};
        if (!t.type || mlod_context_create_for_types(types, 1, &desc, MLOD_HEADER_VERSION, &ctx) != MLOD_OK) return false;
        MLOD_INIT(&info);
        if (mlod_context_get_info(ctx, &info) != MLOD_OK) return false;
        // Distances 1..200 m evenly; slot k holds rank order[k] (near to far, or a fixed shuffle).
        std::vector<uint32_t> order(kCharacters);
        for (uint32_t i = 0; i < kCharacters; ++i) order[i] = i;
        if (random_order) {
            uint64_t x = 0x9E3779B97F4A7C15ull;  // xorshift64: the same shuffle on every platform
            for (uint32_t i = kCharacters - 1; i > 0; --i) {
                x ^= x << 13, x ^= x >> 7, x ^= x << 17;
                std::swap(order[i], order[x % (i + 1)]);
            }
        }
        by_slot.assign(info.max_characters, MLOD_CHARACTER_NONE);
        for (uint32_t k = 0; k < kCharacters; ++k) {
            const float distance = 1.0f + 199.0f * static_cast<float>(order[k]) / static_cast<float>(kCharacters - 1);
            const float angle = 2.39996323f * static_cast<float>(order[k]);  // golden angle: no two in line
            mlod_character_desc c;
            MLOD_INIT(&c);
            c.position[0] = distance * std::cos(angle);
            c.position[2] = distance * std::sin(angle);
            c.time = 0.013f * static_cast<float>(k);
            c.yaw = angle;
            mlod_character_id id = MLOD_CHARACTER_NONE;
            if (mlod_character_create(ctx, &c, &id) != MLOD_OK) return false;
            by_slot[MLOD_CHARACTER_SLOT(id)] = id;
        }
        vertices.assign(static_cast<size_t>(info.max_characters) * info.vertex_buffer_size * 6, 0.0f);
        if (mode == Output::Copy) indices.assign(static_cast<size_t>(info.max_characters) * info.max_index_count, 0u);
        shared.assign(info.max_characters, nullptr);
        index_count.assign(info.max_characters, 0u);
        for (auto& s : scratch) s.assign(info.scratch_size, 0);
        return true;
    }

    void update(const mlod_job_range& r, uint32_t thread) {
        if (mlod_context_update_range(ctx, r.first, r.count, scratch[thread].data(), info.scratch_size) != MLOD_OK)
            failed = true;
    }

    // The host's outputs of the characters in r: skin the re-posed ones into their own
    // buffers, and take every index buffer.
    void outputs(const mlod_job_range& r, uint32_t thread) {
        uint32_t vertex_count = 0;
        for (uint32_t slot = r.first; slot < r.first + r.count; ++slot) {
            const mlod_character_id id = by_slot[slot];
            if (id == MLOD_CHARACTER_NONE) continue;
            mlod_character_lod lod;
            MLOD_INIT(&lod);
            if (mlod_character_get_lod(ctx, id, &lod) != MLOD_OK) failed = true;
            if (mode == Output::Copy &&
                mlod_character_write_indices(ctx, id, 4, &indices[static_cast<size_t>(slot) * info.max_index_count],
                                             info.max_index_count, &index_count[slot]) != MLOD_OK)
                failed = true;
            if (!lod.updated) continue;  // a level changes only with a re-posing: the others keep their outputs
            if (mode == Output::Shared && mlod_character_get_shared_indices(ctx, id, &shared[slot], &index_count[slot]))
                failed = true;
            if (mode == Output::Compact && mlod_character_get_compact_indices(ctx, id, &shared[slot], &index_count[slot]))
                failed = true;
            float* v = &vertices[static_cast<size_t>(slot) * info.vertex_buffer_size * 6];
            float* n = normals ? v + 3 : nullptr;
            const mlod_result skinned =
                mode == Output::Compact
                    ? mlod_character_skin_compact(ctx, id, scratch[thread].data(), info.scratch_size, v, 6 * sizeof(float),
                                                  n, 6 * sizeof(float), info.vertex_buffer_size, &vertex_count)
                    : mlod_character_skin(ctx, id, scratch[thread].data(), info.scratch_size, v, 6 * sizeof(float), n,
                                          6 * sizeof(float), info.vertex_buffer_size);
            if (skinned != MLOD_OK) failed = true;
        }
    }
};

void crowdHostFrames(benchmark::State& state, bool lod, bool random_order, Split split, Output output) {
    HostType& t = hostType();
    auto crowd = std::make_unique<HostCrowd>();
    if (!crowd->setUp(t, lod, random_order, output)) {
        state.SkipWithError("CesiumMan host crowd set-up failed");
        return;
    }
    HostCrowd& c = *crowd;
    const uint32_t threads = split == Split::One ? 1u : 2u;
    const uint32_t slots = c.info.max_characters;
    // Per phase (update_range, outputs), one range per thread: a split per phase balances
    // each phase on its own (their costs are not proportional across characters).
    mlod_job_range jobs[2][kMaxThreads] = {{{0, slots}, {slots, 0}}, {{0, slots}, {slots, 0}}};
    double job_cpu[kMaxThreads] = {0.0, 0.0};
    double phase_cpu[2][kMaxThreads] = {};  // per phase and thread, summed over the timed frames
    int phase = 0;  // 0: update_range, 1: outputs
    auto runJob = [&](uint32_t thread) {
        const double start = threadSeconds();
        if (phase == 0) c.update(jobs[0][thread], thread);
        else c.outputs(jobs[1][thread], thread);
        const double spent = threadSeconds() - start;
        job_cpu[thread] += spent;
        phase_cpu[phase][thread] += spent;
    };
    std::unique_ptr<mlod::bench::StepWorker> worker;
    if (threads > 1) worker = std::make_unique<mlod::bench::StepWorker>([&] { runJob(1); });
    mlod_frame_desc f;
    MLOD_INIT(&f);
    f.eye[1] = 1.7f;
    f.dt = 1.0f / 60.0f;
    auto frame = [&](double* begin_cpu) {
        const double start = threadSeconds();
        if (mlod_context_begin_frame(c.ctx, &f) != MLOD_OK) c.failed = true;
        if (split == Split::Slots) {
            for (auto& j : jobs) j[0] = {0, slots / 2}, j[1] = {slots / 2, slots - slots / 2};
        } else if (split == Split::Balanced &&
                   (mlod_context_get_job_ranges(c.ctx, MLOD_JOB_UPDATE, 2, jobs[0]) != MLOD_OK ||
                    mlod_context_get_job_ranges(c.ctx, MLOD_JOB_SKIN, 2, jobs[1]) != MLOD_OK)) {
            c.failed = true;
        }
        *begin_cpu = threadSeconds() - start;
        job_cpu[0] = job_cpu[1] = 0.0;
        for (phase = 0; phase < 2; ++phase) {  // the barrier: every update_range returns before any output
            if (worker) worker->start();
            runJob(0);
            if (worker) worker->wait();
        }
    };
    double begin_cpu = 0.0;
    for (int warm = 0; warm < 8; ++warm) frame(&begin_cpu);  // levels and hysteresis settle
    double cpu = 0.0, crit = 0.0, balance = 0.0, begin = 0.0;
    for (auto& p : phase_cpu) p[0] = p[1] = 0.0;
    for (auto _ : state) {
        frame(&begin_cpu);
        const double slowest = std::max(job_cpu[0], job_cpu[1]);
        const double sum = job_cpu[0] + (threads > 1 ? job_cpu[1] : 0.0);
        cpu += begin_cpu + sum;
        begin += begin_cpu;
        crit += begin_cpu + slowest;
        balance += threads > 1 && sum > 0.0 ? slowest / (sum / threads) : 1.0;
        benchmark::ClobberMemory();
    }
    if (c.failed) {
        state.SkipWithError("a call failed during the frames");
        return;
    }
    mlod_frame_stats st;
    MLOD_INIT(&st);
    mlod_context_get_stats(c.ctx, &st);
    const double n = static_cast<double>(state.iterations());
    state.counters["cpu_ms"] = 1e3 * cpu / n;
    state.counters["crit_ms"] = 1e3 * crit / n;
    state.counters["balance"] = balance / n;
    state.counters["cpu_speedup"] = crit > 0.0 ? cpu / crit : 0.0;
    state.counters["begin_ms"] = 1e3 * begin / n;  // begin_frame and the job split
    state.counters["update_ms"] = 1e3 * (phase_cpu[0][0] + phase_cpu[0][1]) / n;
    state.counters["outputs_ms"] = 1e3 * (phase_cpu[1][0] + phase_cpu[1][1]) / n;
    if (threads > 1)  // each phase's split over the run: thread 1 / thread 0
        for (int p = 0; p < 2; ++p)
            state.counters[p == 0 ? "t1/t0_update" : "t1/t0_outputs"] =
                phase_cpu[p][0] > 0.0 ? phase_cpu[p][1] / phase_cpu[p][0] : 0.0;
    state.counters["updated"] = st.updated;
    state.counters["verts%"] = 100.0 * static_cast<double>(st.vertices) / static_cast<double>(st.full_vertices);
    state.counters["tris%"] = 100.0 * static_cast<double>(st.triangles) / static_cast<double>(st.full_triangles);
}

void registerCrowdHostBenchmarks() {
    const std::pair<Split, const char*> splits[] = {
        {Split::One, "threads:1"}, {Split::Slots, "threads:2/slots"}, {Split::Balanced, "threads:2/balanced"}};
    const std::pair<Output, const char*> outputs[] = {
        {Output::Compact, "compact"}, {Output::Shared, "shared"}, {Output::Copy, "copy"}};
    for (const auto& [output, output_name] : outputs)
        for (const bool lod : {false, true})
            for (const bool random_order : {false, true})
                for (const auto& [split, split_name] : splits) {
                    if (output == Output::Copy && split != Split::One) continue;  // the copy variant: one thread only
                    const std::string name = std::string("BM_CrowdHost/") + (lod ? "lod" : "full") + "/" +
                                             (random_order ? "random" : "near_far") + "/" + split_name + "/" +
                                             output_name;
                    benchmark::RegisterBenchmark(name.c_str(), [=, split = split, output = output](benchmark::State& s) {
                        crowdHostFrames(s, lod, random_order, split, output);
                    })->Unit(benchmark::kMillisecond)->UseRealTime();
                }
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    registerCrowdHostBenchmarks();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
