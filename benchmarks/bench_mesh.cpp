// Skinned-mesh LoD: the paper's Table 1 (BindGraphMesh + whole collapse sequence) on the
// bundled characters, on RiggedFigure refined to the paper's sizes (982, 3928, 7186
// triangles), and on a 100k-triangle tube; meshoptimizer's simplifier to the same final
// triangle count side by side; the shared levels' extraction and measured errors (the pass
// the character type runs after the build, timed apart); and the run-time cost of applying
// or undoing 10 collapses.
//   build/mesh-rel/benchmarks/bench_mesh --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mlod/io/import.hpp"
#include "mlod/mesh/mesh_lod.hpp"
#include "mlod/mesh/mesh_lod_state.hpp"
#include "mlod/mesh/power_skinning.hpp"
#include "mlod/mesh/shared_mesh_levels.hpp"
#include "support/generated_rigs.hpp"
#include "support/test_support.hpp"

#if MLOD_HAVE_MESHOPTIMIZER
#include <meshoptimizer.h>
#endif

namespace {

using namespace mlod;

void copyAsset(const Asset& src, Asset& out) {
    out.skeleton.names = src.skeleton.names;
    out.skeleton.parents = src.skeleton.parents;
    out.skeleton.bind_local = src.skeleton.bind_local;
    out.skeleton.inverse_bind = src.skeleton.inverse_bind;
    out.skeleton.rotation_range = src.skeleton.rotation_range;
    out.mesh.positions = src.mesh.positions;
    out.mesh.normals = src.mesh.normals;
    out.mesh.uv0 = src.mesh.uv0;
    out.mesh.joints = src.mesh.joints;
    out.mesh.weights = src.mesh.weights;
    out.mesh.indices = src.mesh.indices;
    out.mesh.materials = src.mesh.materials;
    out.mesh.max_influences = src.mesh.max_influences;
    for (const Clip& c : src.clips) out.clips.push_back(c);
}

// Longest-edge bisection of a real asset up to exactly `target` triangles (closed mesh:
// +2 per split). The midpoint of each split edge gets the averaged attributes and the
// 50/50 blend of the endpoints' influences; seam copies of an edge get one midpoint each
// (at the same position), so the welded surface stays closed.
void refineToTriangleCount(const Asset& src, uint32_t target, Asset& out) {
    copyAsset(src, out);
    SkinnedMesh& m = out.mesh;
    std::vector<uint32_t> weld(m.vertexCount());
    for (uint32_t v = 0; v < m.vertexCount(); ++v) {
        weld[v] = v;
        for (uint32_t u = 0; u < v; ++u)
            if (m.positions[u] == m.positions[v]) {
                weld[v] = weld[u];
                break;
            }
    }
    while (m.triangleCount() + 2 <= target) {
        float best = -1.0f;
        uint32_t bp = 0, bq = 0;
        for (uint32_t t = 0; t < m.triangleCount(); ++t)
            for (uint32_t i = 0; i < 3; ++i) {
                const uint32_t a = m.indices[t * 3 + i], b = m.indices[t * 3 + (i + 1) % 3];
                const float len = glm::length(m.positions[a] - m.positions[b]);
                if (len > best) {
                    best = len;
                    bp = weld[a];
                    bq = weld[b];
                }
            }
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> mids;
        const uint32_t count = m.triangleCount();
        for (uint32_t t = 0; t < count; ++t)
            for (uint32_t i = 0; i < 3; ++i) {
                const uint32_t a = m.indices[t * 3 + i], b = m.indices[t * 3 + (i + 1) % 3];
                if (!((weld[a] == bp && weld[b] == bq) || (weld[a] == bq && weld[b] == bp))) continue;
                const auto key = std::make_pair(std::min(a, b), std::max(a, b));
                uint32_t mid;
                auto it = mids.find(key);
                if (it != mids.end()) {
                    mid = it->second;
                } else {
                    mid = m.vertexCount();
                    const uint32_t lo = key.first, hi = key.second;
                    m.positions.push_back((m.positions[lo] + m.positions[hi]) * 0.5f);
                    if (m.hasNormals()) m.normals.push_back(glm::normalize(m.normals[lo] + m.normals[hi]));
                    if (m.hasUv0()) m.uv0.push_back((m.uv0[lo] + m.uv0[hi]) * 0.5f);
                    const uint16_t* sj[2] = {&m.joints[lo * kMaxInfluences], &m.joints[hi * kMaxInfluences]};
                    const float* sw[2] = {&m.weights[lo * kMaxInfluences], &m.weights[hi * kMaxInfluences]};
                    const float half[2] = {0.5f, 0.5f};
                    uint16_t j[kMaxInfluences];
                    float w[kMaxInfluences];
                    blendInfluences(sj, sw, half, 2, kMaxInfluences, j, w);
                    m.joints.insert(m.joints.end(), j, j + kMaxInfluences);
                    m.weights.insert(m.weights.end(), w, w + kMaxInfluences);
                    weld.push_back(mid);
                    for (uint32_t u = 0; u < mid; ++u)  // weld with the other seam copy's midpoint
                        if (m.positions[u] == m.positions[mid]) {
                            weld[mid] = weld[u];
                            break;
                        }
                    mids[key] = mid;
                }
                const uint32_t c = m.indices[t * 3 + (i + 2) % 3];
                m.indices[t * 3] = a;
                m.indices[t * 3 + 1] = mid;
                m.indices[t * 3 + 2] = c;
                m.indices.insert(m.indices.end(), {mid, b, c});
                break;
            }
    }
    if (m.materials.size() == 1) m.materials[0].triangle_count = m.triangleCount();
    normalizeInfluences(m, out.skeleton.jointCount(), "refined", Logger{}, nullptr);
}

struct Row {
    std::string name;
    std::unique_ptr<Asset> asset;
};

const char* const kBundled[][2] = {
    {"CesiumMan", "cesium-man/CesiumMan.glb"},       {"RiggedFigure", "rigged-figure/RiggedFigure.glb"},
    {"RiggedSimple", "rigged-simple/RiggedSimple.glb"}, {"Fox", "fox/Fox.glb"},
    {"SimpleSkin", "simple-skin/SimpleSkin.gltf"},   {"RobotExpressive", "robot-expressive/RobotExpressive.glb"},
    {"Wizard", "quaternius-wizard/Wizard.glb"},      {"male_base_mesh", "male-base-mesh/male_base_mesh.glb"},
};

std::vector<Row>& rows() {
    static std::vector<Row> all;  // benchmark fixture data, built once
    if (!all.empty()) return all;
    for (const auto& b : kBundled) {
        auto a = std::make_unique<Asset>();
        if (!ok(loadAsset(test::assetPath(b[1]).c_str(), ImportOptions{}, Logger{}, *a))) continue;
        all.push_back({b[0], std::move(a)});
    }
    const Asset* figure = nullptr;
    for (const Row& r : all)
        if (r.name == "RiggedFigure") figure = r.asset.get();
    if (figure)
        for (uint32_t n : {982u, 3928u, 7186u}) {
            auto a = std::make_unique<Asset>();
            refineToTriangleCount(*figure, n, *a);
            all.push_back({"RiggedFigure" + std::to_string(n), std::move(a)});
        }
    auto tube = std::make_unique<Asset>();
    test::makeTube(*tube, 16, 100000);
    all.push_back({"Tube100k", std::move(tube)});
    return all;
}

// The modes measured: the default (edge step) and the paper's (triangle step, compactness order).
MeshLodOptions modeOptions(bool paper, CollapseCost cost = CollapseCost::Compactness) {
    MeshLodOptions o;
    if (paper) {
        o.step = CollapseStep::Triangle;
        o.cost = cost;
    }
    return o;
}

void BM_MeshBuild(benchmark::State& state, const Asset* asset, MeshLodOptions o) {
    uint32_t final_triangles = 0, records = 0;
    MeshLodMemory mem;
    for (auto _ : state) {
        MeshLod lod;
        buildMeshLod(*asset, o, "bench", Logger{}, lod);
        final_triangles = lod.triangleCountAtLevel(lod.recordCount());
        records = lod.recordCount();
        mem = meshLodMemory(lod);
        benchmark::DoNotOptimize(lod.records.data());
    }
    state.counters["tris"] = asset->mesh.triangleCount();
    state.counters["final_tris"] = final_triangles;
    state.counters["records"] = records;
    state.counters["lod_bytes"] = static_cast<double>(mem.record_bytes + mem.new_vertex_bytes);
    state.counters["source_bytes"] = static_cast<double>(mem.source_bytes);
    state.counters["bytes_ratio"] = static_cast<double>(mem.record_bytes + mem.new_vertex_bytes) / mem.source_bytes;
}

// What the character type adds after the build (not in BM_MeshBuild): 4 shared levels, each
// one's index buffer and its measured pose-space error (measureMeshLevelError) over the
// build's sampled poses.
void BM_MeshSharedLevels(benchmark::State& state, const Asset* asset, MeshLodOptions o) {
    MeshLod lod;
    buildMeshLod(*asset, o, "bench", Logger{}, lod);
    for (auto _ : state) {
        SharedMeshLevels levels;
        buildSharedMeshLevels(lod, 4, Logger{}, levels);
        benchmark::DoNotOptimize(levels.errors.data());
    }
    state.counters["tris"] = asset->mesh.triangleCount();
    state.counters["records"] = lod.recordCount();
}

#if MLOD_HAVE_MESHOPTIMIZER
// To the final triangle count of the build with options `o` (the same run's BM_MeshBuild row).
void BM_MeshoptSimplify(benchmark::State& state, const Asset* asset, MeshLodOptions o) {
    MeshLod lod;
    buildMeshLod(*asset, o, "bench", Logger{}, lod);
    const size_t target = static_cast<size_t>(lod.triangleCountAtLevel(lod.recordCount())) * 3;
    const SkinnedMesh& m = asset->mesh;
    std::vector<uint32_t> dst(m.indices.size());
    size_t result = 0;
    for (auto _ : state) {
        result = meshopt_simplify(dst.data(), m.indices.data(), m.indices.size(), &m.positions[0].x, m.vertexCount(),
                                  sizeof(Vec3), target, 1.0f, 0, nullptr);
        benchmark::DoNotOptimize(dst.data());
    }
    state.counters["tris"] = m.triangleCount();
    state.counters["final_tris"] = static_cast<double>(result / 3);
}
#endif

// Apply 10 records, then undo them, on alternate iterations (each iteration moves 10 levels).
void BM_MeshApplyUndo10(benchmark::State& state) {
    Asset a;
    test::makeTube(a, 8, static_cast<uint32_t>(state.range(0)));
    const MeshLodOptions o = modeOptions(state.range(1) != 0);
    MeshLod lod;
    buildMeshLod(a, o, "bench", Logger{}, lod);
    MeshLodState s;
    s.init(lod);
    const uint32_t mid = lod.recordCount() / 2;
    s.setLevel(mid);
    bool up = true;
    for (auto _ : state) {
        s.setLevel(up ? mid + 10 : mid);
        up = !up;
        benchmark::DoNotOptimize(s.triangleCount());
    }
    state.counters["tris"] = a.mesh.triangleCount();
    state.counters["records"] = lod.recordCount();
}
// Second argument: 0 the default edge step, 1 the paper's triangle step.
BENCHMARK(BM_MeshApplyUndo10)
    ->ArgsProduct({{1000, 10000, 100000}, {0, 1}})
    ->Unit(benchmark::kNanosecond);

[[maybe_unused]] const int kRegistered = [] {
    for (const Row& r : rows()) {
        const Asset* a = r.asset.get();
        // Default (edge step) and the paper's mode (triangle step, compactness), each beside
        // meshopt_simplify to the same final triangle count; the triangle step by quadric too.
        benchmark::RegisterBenchmark(("BM_MeshBuild/" + r.name).c_str(), BM_MeshBuild, a, modeOptions(false))
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("BM_MeshBuildPaper/" + r.name).c_str(), BM_MeshBuild, a, modeOptions(true))
            ->Unit(benchmark::kMillisecond);
#if MLOD_HAVE_MESHOPTIMIZER
        benchmark::RegisterBenchmark(("BM_MeshoptSimplify/" + r.name).c_str(), BM_MeshoptSimplify, a,
                                     modeOptions(false))
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("BM_MeshoptSimplifyPaper/" + r.name).c_str(), BM_MeshoptSimplify, a,
                                     modeOptions(true))
            ->Unit(benchmark::kMillisecond);
#endif
        benchmark::RegisterBenchmark(("BM_MeshBuildTriangleQuadric/" + r.name).c_str(), BM_MeshBuild, a,
                                     modeOptions(true, CollapseCost::PoseQuadric))
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("BM_MeshSharedLevels/" + r.name).c_str(), BM_MeshSharedLevels, a,
                                     modeOptions(false))
            ->Unit(benchmark::kMillisecond);
    }
    return 0;
}();

}  // namespace

BENCHMARK_MAIN();
