// The incremental mesh mode beside the shared-level mode, same levels, one process:
//   BM_IncrementalSkin/<shared|incremental>/L<l>   one CesiumMan character's CPU skinning
//        (positions + normals into an interleaved 24-byte vertex) at shared mesh level l: the
//        level's own stream (skinWith) against the active vertices of a MeshLodState at the
//        same records, from the type's stream of every vertex (skinSelectedWith).
//   BM_IncrementalCrowd/<shared|incremental>/<screen1px|screen4px|distance>/1000   the host_c
//        frame: 1000 CesiumMan on host_c's grid (1 to 200 m), its camera walk (each repetition
//        the whole walk, 200 frames, one per iteration), beginFrame + updateRange + the outputs an engine takes (an index buffer when
//        the mesh changed, skinning of the re-posed characters). Screen error at 1 px (the
//        default: the meshes stay at full detail) and 4 px (they reduce), where an incremental
//        character applies exactly its shared level's records; the distance metric (today's
//        default ranges), where it follows alpha continuously (other levels, a new index
//        buffer almost every frame).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "mlod/core/bits.hpp"
#include "mlod/io/import.hpp"
#include "mlod/runtime/crowd_context.hpp"
#include "mlod/simd/skinning_selection.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

struct TypeFixture {
    Asset asset;
    CharacterType type;
    bool ok = false;
};

TypeFixture* cesium() {
    static std::unique_ptr<TypeFixture> fixture;  // benchmark-only: built once per process
    if (!fixture) {
        fixture = std::make_unique<TypeFixture>();
        const char* path = "cesium-man/CesiumMan.glb";
        fixture->ok = ok(loadAsset(test::assetPath(path).c_str(), ImportOptions{}, Logger{}, fixture->asset)) &&
                      ok(fixture->type.build(fixture->asset, CharacterTypeOptions{}, path, Logger{}));
    }
    return fixture.get();
}

// A walking-pose palette: the bind palette is the identity, which no real frame skins with.
std::vector<Mat4> posePalette(const CharacterType& type) {
    std::vector<Mat4> palette(type.jointCount(), Mat4(1.0f));
    for (uint32_t j = 0; j < type.jointCount(); ++j) {
        const float a = 0.05f * static_cast<float>(j % 7);
        palette[j] = glm::rotate(Mat4(1.0f), a, Vec3(0.3f, 1.0f, 0.2f));
        palette[j][3] = Vec4(0.01f * static_cast<float>(j), 0.0f, 0.0f, 1.0f);
    }
    return palette;
}

// Kernel calls' pieces: the stream's spans, or the runs of selected vertices inside them.
uint32_t pieces(const SkinningStream& stream, const uint64_t* bits) {
    if (!bits) return stream.spanCount();
    uint32_t runs = 0;
    for (uint32_t si = 0; si < stream.spanCount(); ++si) {
        const SkinningSpan& sp = stream.spans()[si];
        bool in = false;
        for (uint32_t i = sp.first_vertex; i < sp.first_vertex + sp.vertex_count; ++i) {
            const bool set = (bits[i >> 6] >> (i & 63)) & 1u;
            runs += set && !in;
            in = set;
        }
    }
    return runs;
}

void skinLevel(benchmark::State& state, uint32_t level, bool incremental) {
    TypeFixture* fx = cesium();
    if (!fx->ok) {
        state.SkipWithError("CesiumMan type build failed");
        return;
    }
    const CharacterType& type = fx->type;
    const SkinningKernels kernels = selectKernels();
    const std::vector<Mat4> palette = posePalette(type);
    std::vector<float> out(6 * static_cast<size_t>(type.mesh().vertexCount()));
    MeshLodState mesh_state;
    mesh_state.init(type.mesh());
    mesh_state.setLevel(type.sharedLevels().record_level[level]);
    SkinningJob job;
    job.stream = incremental ? &type.vertexStream(0, 0) : &type.levelStream(0, 0, level);
    job.palette = palette.data();
    job.palette_size = type.jointCount();
    job.output.positions = out.data();
    job.output.position_stride = 6 * sizeof(float);
    job.output.normals = out.data() + 3;
    job.output.normal_stride = 6 * sizeof(float);
    for (auto _ : state) {
        if (incremental) skinSelectedWith(kernels, job, mesh_state.activeVertexBits(), Logger{});
        else skinWith(kernels, job, Logger{});
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.counters["verts"] = mesh_state.vertexCount();
    state.counters["pieces"] = pieces(*job.stream, incremental ? mesh_state.activeVertexBits() : nullptr);
    state.counters["stream_bytes"] = static_cast<double>(job.stream->streamBytes());
    state.counters["verts/s"] = benchmark::Counter(
        static_cast<double>(mesh_state.vertexCount()) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// host_c's crowd and walk (samples/host_c/main.c), one frame per iteration.
void crowdFrames(benchmark::State& state, bool incremental, LodMetric metric, float tolerance_px) {
    TypeFixture* fx = cesium();
    if (!fx->ok) {
        state.SkipWithError("CesiumMan type build failed");
        return;
    }
    constexpr uint32_t kCount = 1000, kWalk = 200;  // kWalk: the registered iteration count
    CrowdContextOptions o;
    o.max_characters = kCount;
    o.metric = metric;
    o.screen_error.pixel_tolerance = tolerance_px;
    o.mesh_mode = incremental ? CrowdMeshMode::Incremental : CrowdMeshMode::SharedLevels;
    auto ctx = std::make_unique<CrowdContext>();
    if (!ok(ctx->create(fx->type, o, Logger{}))) {
        state.SkipWithError("crowd set-up failed");
        return;
    }
    std::vector<CharacterId> ids(kCount);
    const uint32_t side = static_cast<uint32_t>(std::ceil(std::sqrt(static_cast<double>(kCount))));
    for (uint32_t i = 0; i < kCount; ++i) {
        CharacterDesc d;
        const float step = 140.0f / static_cast<float>(side - 1);
        d.position = Vec3(1.0f + step * static_cast<float>(i % side), 0.0f, 1.0f + step * static_cast<float>(i / side));
        d.time = 0.013f * static_cast<float>(i);
        d.speed = 0.9f + 0.002f * static_cast<float>(i % 100);
        d.yaw = 0.7f * static_cast<float>(i);
        if (!ok(ctx->spawn(d, &ids[i]))) {
            state.SkipWithError("spawn failed");
            return;
        }
    }
    std::vector<unsigned char> scratch(ctx->scratchBytes());
    std::vector<uint32_t> indices(3 * static_cast<size_t>(fx->type.mesh().totalTriangleCount()));
    std::vector<float> vertices(6 * static_cast<size_t>(ctx->vertexBufferSize()));
    std::vector<uint32_t> mesh_records(kCount, ~0u);
    SkinningOutput out;
    out.positions = vertices.data();
    out.position_stride = 6 * sizeof(float);
    out.normals = vertices.data() + 3;
    out.normal_stride = 6 * sizeof(float);
    uint32_t frame = 0;
    uint64_t index_writes = 0, skinned = 0;
    for (auto _ : state) {
        const float s = static_cast<float>(frame % kWalk) / static_cast<float>(kWalk - 1);
        CrowdFrame f;
        f.camera.eye = Vec3(70.0f * s + 5.0f * std::sin(6.0f * s), 1.7f, 70.0f * s);
        f.dt = 1.0f / 60.0f;
        ctx->beginFrame(f);
        ctx->updateRange(0, ctx->slotCount(), scratch.data(), scratch.size());
        for (uint32_t i = 0; i < kCount; ++i) {
            CharacterLod lod;
            ctx->characterLod(ids[i], &lod);
            if (lod.mesh_records != mesh_records[i]) {
                size_t written = 0;
                ctx->writeIndices(ids[i], indices.data(), indices.size(), &written);
                mesh_records[i] = lod.mesh_records;
                ++index_writes;
            }
            if (lod.updated) {
                ctx->skin(ids[i], scratch.data(), scratch.size(), out, ctx->vertexBufferSize());
                ++skinned;
            }
        }
        benchmark::DoNotOptimize(vertices.data());
        benchmark::ClobberMemory();
        ++frame;
    }
    const CrowdStats st = ctx->stats();
    state.counters["tris%"] = 100.0 * static_cast<double>(st.triangles) / static_cast<double>(st.full_triangles);
    state.counters["verts%"] = 100.0 * static_cast<double>(st.vertices) / static_cast<double>(st.full_vertices);
    state.counters["index_writes/frame"] = static_cast<double>(index_writes) / static_cast<double>(frame);
    state.counters["skinned/frame"] = static_cast<double>(skinned) / static_cast<double>(frame);
    state.counters["state_bytes"] = static_cast<double>(ctx->stateBytesPerCharacter());
}

}  // namespace

int main(int argc, char** argv) {
    TypeFixture* fx = cesium();
    const uint32_t levels = fx->ok ? fx->type.sharedLevels().levelCount() : 0;
    for (uint32_t l = 0; l < levels; ++l)
        for (bool incremental : {false, true})
            benchmark::RegisterBenchmark(
                ("BM_IncrementalSkin/" + std::string(incremental ? "incremental" : "shared") + "/L" + std::to_string(l)).c_str(),
                skinLevel, l, incremental);
    struct Metric {
        const char* name;
        LodMetric metric;
        float tolerance_px;
    };
    for (const Metric& m : {Metric{"screen1px", LodMetric::ScreenError, 1.0f}, Metric{"screen4px", LodMetric::ScreenError, 4.0f},
                            Metric{"distance", LodMetric::Distance, 1.0f}})
        for (bool incremental : {false, true})
            benchmark::RegisterBenchmark(
                ("BM_IncrementalCrowd/" + std::string(incremental ? "incremental" : "shared") + "/" + m.name + "/1000").c_str(),
                crowdFrames, incremental, m.metric, m.tolerance_px)
                ->Iterations(200)  // one iteration a frame: every repetition is host_c's whole walk
                ->Unit(benchmark::kMillisecond);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
