// Crowd frames (bench_runtime.cpp registers them):
//   BM_Crowd/<full|lod>/<count>[/threads:2]   CesiumMan characters spread evenly in distance from
//        1 to 200 m around the camera (slots in golden-ratio order of distance, so both halves
//        of the crowd cost the same). One frame = beginFrame + updateRange over every slot +
//        CPU skinning (positions and normals) of every character into a host buffer; "full" holds
//        every layer at level 0, "lod" drives all three. threads:2 splits updateRange and the
//        skinning over two threads (the host's job system), one frame at a time (real time).
//        Not a host's method: one cache-hot output buffer per thread, no index buffers, and
//        each thread skins while the other may still be in updateRange (no phase barrier);
//        bench_crowd_host.cpp (BM_CrowdHost) measures the host method through mlod.h.
//   BM_CrowdLayer/<skeleton|mesh|motion>/1000  one layer driven, the others at full detail:
//        each layer's own gain against BM_Crowd/full/1000.
//   BM_CrowdPose/<full|lod|skeleton|motion>/1000  the GPU-skinning host's frame: the same
//        without CPU skinning (motion, reduced skeleton, palette, mesh level only).
//   BM_CrowdError/<full|distance|0.5px|1px|1px-extrapolated|2px|4px>/1000 and BM_CrowdErrorPose/...: the
//        screen-error metric at each pixel tolerance beside the distance metric (BM_Crowd's
//        frame, and its GPU-skinning variant); max_px is the largest error of a sampled frame
//        measured independently (crowd_error_measure.hpp), ctrl_max_px the controller's own.
//        The "-unbaked" variants turn the baked palettes off (CrowdContextOptions::baked_palettes),
//        side by side with the default; baked% is the share of characters shown from them.
//   BM_PosePath/<exact|baked>  one full-detail CesiumMan re-pose (motion sampling, local to model,
//        palette) against one from the baked palettes, at times spread over the clip: the ratio
//        is the controller's kBakedPoseCost.
#pragma once
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "mlod/io/import.hpp"
#include "crowd_error_measure.hpp"
#include "mlod/runtime/crowd_context.hpp"
#include "mlod/skeleton/skeleton_pose.hpp"
#include "step_worker.hpp"
#include "support/test_support.hpp"

namespace mlod::bench {

struct CharacterTypeFixture {
    Asset asset;
    CharacterType crowd;
    bool ok = false;
};

inline std::unique_ptr<CharacterTypeFixture> buildType(const char* relative) {
    auto fixture = std::make_unique<CharacterTypeFixture>();
    fixture->ok = ok(loadAsset(test::assetPath(relative).c_str(), ImportOptions{}, Logger{}, fixture->asset)) &&
                  ok(fixture->crowd.build(fixture->asset, CharacterTypeOptions{}, relative, Logger{}));
    return fixture;
}

inline CharacterTypeFixture* crowdAsset() {
    static std::unique_ptr<CharacterTypeFixture> fixture;  // benchmark-only: built once per process
    if (!fixture) fixture = buildType("cesium-man/CesiumMan.glb");
    return fixture.get();
}

// The mixed crowd's three bundled types (CesiumMan, Fox, RiggedFigure), built once per process.
inline std::vector<const CharacterType*> mixedTypes() {
    static std::vector<std::unique_ptr<CharacterTypeFixture>> fixtures;
    if (fixtures.empty())
        for (const char* path : {"cesium-man/CesiumMan.glb", "fox/Fox.glb", "rigged-figure/RiggedFigure.glb"})
            fixtures.push_back(buildType(path));
    std::vector<const CharacterType*> types;
    for (const auto& f : fixtures)
        if (f->ok) types.push_back(&f->crowd);
    return types.size() == fixtures.size() ? types : std::vector<const CharacterType*>{};
}

struct CrowdRun {
    CrowdContext ctx;
    std::vector<CharacterId> ids;
    CrowdFrame frame;

    CrowdContextOptions options;

    // Characters take the types in turn.
    bool setUp(const std::vector<const CharacterType*>& types, uint32_t count, uint32_t layers,
               LodMetric metric = LodMetric::ScreenError, float tolerance_px = kDefaultPixelTolerance,
               PoseHold hold = PoseHold::Frozen, bool baked = true) {
        CrowdContextOptions& o = options;
        o.pose_hold = hold;
        o.baked_palettes = baked;
        o.max_characters = count;
        o.lod_layers = layers;
        o.metric = metric;
        o.screen_error.pixel_tolerance = tolerance_px;
        if (types.empty() || !ok(ctx.create(types.data(), static_cast<uint32_t>(types.size()), o, Logger{})))
            return false;
        ids.resize(count);
        for (uint32_t i = 0; i < count; ++i) {
            CharacterDesc d;
            d.type = i % static_cast<uint32_t>(types.size());
            // Evenly spread over [1, 200] m, in golden-ratio order: any run of slots (a thread's
            // range) mixes near and far characters, as a real crowd's spawn order does.
            const double u = std::fmod(0.6180339887498949 * static_cast<double>(i), 1.0);
            const float distance = 1.0f + 199.0f * static_cast<float>(u);
            const float angle = 2.39996323f * static_cast<float>(i);  // golden angle: no two in line
            d.position = Vec3(distance * std::cos(angle), 0.0f, distance * std::sin(angle));
            d.time = 0.013f * static_cast<float>(i);
            d.yaw = angle;
            if (!ok(ctx.spawn(d, &ids[i]))) return false;
        }
        frame.camera.eye = Vec3(0.0f, 1.7f, 0.0f);
        frame.dt = 1.0f / 60.0f;
        return true;
    }

    // updateRange and skinning of slots [first, first + n) with one thread's buffers.
    void work(uint32_t first, uint32_t n, std::vector<unsigned char>& scratch, std::vector<float>& out, bool skin) {
        ctx.updateRange(first, n, scratch.data(), scratch.size());
        if (!skin) return;
        SkinningOutput o;
        o.positions = out.data();
        o.position_stride = 6 * sizeof(float);
        o.normals = out.data() + 3;
        o.normal_stride = 6 * sizeof(float);
        for (uint32_t i = first; i < first + n; ++i) {
            CharacterLod lod;
            ctx.characterLod(ids[i], &lod);
            if (lod.updated) ctx.skin(ids[i], scratch.data(), scratch.size(), o, ctx.vertexBufferSize());
        }
    }
};

inline void crowdFrames(benchmark::State& state, uint32_t count, uint32_t layers, uint32_t threads, bool skin = true,
                        bool mixed = false, LodMetric metric = LodMetric::ScreenError,
                        float tolerance_px = kDefaultPixelTolerance, bool measure = false,
                        PoseHold hold = PoseHold::Frozen, bool baked = true) {
    CharacterTypeFixture* fx = crowdAsset();
    auto run = std::make_unique<CrowdRun>();
    const std::vector<const CharacterType*> types =
        mixed ? mixedTypes() : (fx->ok ? std::vector<const CharacterType*>{&fx->crowd} : std::vector<const CharacterType*>{});
    if (!run->setUp(types, count, layers, metric, tolerance_px, hold, baked)) {
        state.SkipWithError(mixed ? "mixed crowd set-up failed" : "CesiumMan crowd set-up failed");
        return;
    }
    const size_t out_floats = 6 * static_cast<size_t>(run->ctx.vertexBufferSize());
    std::vector<unsigned char> scratch0(run->ctx.scratchBytes()), scratch1(run->ctx.scratchBytes());
    std::vector<float> out0(out_floats), out1(out_floats);
    const uint32_t half = threads > 1 ? count / 2 : count;
    std::unique_ptr<StepWorker> worker;
    if (threads > 1) worker = std::make_unique<StepWorker>([&] { run->work(half, count - half, scratch1, out1, skin); });
    for (auto _ : state) {
        run->ctx.beginFrame(run->frame);
        if (worker) worker->start();
        run->work(0, half, scratch0, out0, skin);
        if (worker) worker->wait();
        benchmark::DoNotOptimize(out0.data());
        benchmark::ClobberMemory();
    }
    const CrowdStats st = run->ctx.stats();
    state.counters["joints%"] = 100.0 * static_cast<double>(st.joints) / static_cast<double>(st.full_joints);
    state.counters["tris%"] = 100.0 * static_cast<double>(st.triangles) / static_cast<double>(st.full_triangles);
    state.counters["verts%"] = 100.0 * static_cast<double>(st.vertices) / static_cast<double>(st.full_vertices);
    state.counters["reposed%"] = 100.0 * static_cast<double>(st.updated) / static_cast<double>(st.characters);
    uint32_t baked_count = 0;
    for (CharacterId id : run->ids) {
        CharacterLod lod;
        if (ok(run->ctx.characterLod(id, &lod)) && lod.baked) ++baked_count;
    }
    state.counters["baked%"] = 100.0 * baked_count / static_cast<double>(count);
    state.counters["chars/s"] =
        benchmark::Counter(static_cast<double>(count) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    if (measure) {
        state.counters["ctrl_max_px"] = st.max_error_px;
        state.counters["max_px"] = measureShownErrorPx(run->ctx, run->ids, run->frame, run->options, 8, 4, !skin);
    }
}

// One full-detail re-pose of CesiumMan: the pose path at level 0 (what an unbaked character's
// re-pose costs) or the baked palettes, 64 times spread over the clip per iteration.
inline void posePath(benchmark::State& state, bool baked) {
    CharacterTypeFixture* fx = crowdAsset();
    if (!fx->ok || !fx->crowd.baked(0)) {
        state.SkipWithError("CesiumMan type not built or not baked");
        return;
    }
    const CharacterType& type = fx->crowd;
    const uint32_t joints = type.jointCount();
    std::vector<Transform> locals(joints);
    std::vector<Mat4> model(joints), palette(joints);
    const ReducedSkeleton& full = type.reducedSkeleton(0, 0);
    const MotionKeys& keys = type.motionKeys(0, 0);
    const float duration = type.clip(0).duration;
    MotionCursor cursor;
    for (auto _ : state) {
        for (uint32_t i = 0; i < 64; ++i) {
            const float t = duration * static_cast<float>(i) / 64.0f + 0.003f;
            if (baked) {
                type.bakedPalette(0, t, true, palette.data());
            } else {  // the crowd's updateCharacter at skeleton and motion level 0
                sampleMotionJoints(keys, t, MotionSampleOptions{}, &cursor, full.kept.data(), full.kept_count, locals.data());
                reducedLocalToModel(type.skeletonLod().graph(), full, locals.data(), model.data());
                reducedSkinningPalette(type.skeleton(), full, model.data(), palette.data());
            }
            benchmark::DoNotOptimize(palette.data());
            benchmark::ClobberMemory();
        }
    }
    state.counters["poses/s"] = benchmark::Counter(64.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

inline void registerCrowdBenchmarks() {
    for (uint32_t count : {50u, 250u, 1000u, 10000u})
        for (const char* mode : {"full", "lod"}) {
            const uint32_t layers = std::string(mode) == "lod" ? kLodLayerMaskAll : 0u;
            const std::string name = std::string("BM_Crowd/") + mode + "/" + std::to_string(count);
            benchmark::RegisterBenchmark(name.c_str(), [count, layers](benchmark::State& s) { crowdFrames(s, count, layers, 1); })
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime();
            benchmark::RegisterBenchmark((name + "/threads:2").c_str(),
                                         [count, layers](benchmark::State& s) { crowdFrames(s, count, layers, 2); })
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime();
        }
    // A mixed crowd: CesiumMan, Fox and RiggedFigure in turn, one context, one controller.
    for (const char* mode : {"full", "lod"}) {
        const uint32_t layers = std::string(mode) == "lod" ? kLodLayerMaskAll : 0u;
        const std::string name = std::string("BM_CrowdMixed/") + mode + "/1000";
        benchmark::RegisterBenchmark(name.c_str(),
                                     [layers](benchmark::State& s) { crowdFrames(s, 1000, layers, 1, true, true); })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
        benchmark::RegisterBenchmark((name + "/threads:2").c_str(),
                                     [layers](benchmark::State& s) { crowdFrames(s, 1000, layers, 2, true, true); })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    }
    const char* layer_names[kLodLayerCount] = {"skeleton", "mesh", "motion"};
    for (uint32_t l = 0; l < kLodLayerCount; ++l)
        benchmark::RegisterBenchmark((std::string("BM_CrowdLayer/") + layer_names[l] + "/1000").c_str(),
                                     [l](benchmark::State& s) { crowdFrames(s, 1000, 1u << l, 1); })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    struct ErrorMode {
        const char* name;
        uint32_t layers;
        LodMetric metric;
        float tolerance;
        PoseHold hold;
        bool baked = true;
    };
    constexpr PoseHold kX = PoseHold::Extrapolated, kF = PoseHold::Frozen;  // kF: the default
    const ErrorMode error_modes[] = {{"full", 0u, LodMetric::ScreenError, 1.0f, kF},
                                     {"distance", kLodLayerMaskAll, LodMetric::Distance, 1.0f, kF},
                                     {"0.5px", kLodLayerMaskAll, LodMetric::ScreenError, 0.5f, kF},
                                     {"1px", kLodLayerMaskAll, LodMetric::ScreenError, 1.0f, kF},
                                     {"1px-extrapolated", kLodLayerMaskAll, LodMetric::ScreenError, 1.0f, kX},
                                     {"2px", kLodLayerMaskAll, LodMetric::ScreenError, 2.0f, kF},
                                     {"4px", kLodLayerMaskAll, LodMetric::ScreenError, 4.0f, kF},
                                     {"0.5px-unbaked", kLodLayerMaskAll, LodMetric::ScreenError, 0.5f, kF, false},
                                     {"1px-unbaked", kLodLayerMaskAll, LodMetric::ScreenError, 1.0f, kF, false},
                                     {"2px-unbaked", kLodLayerMaskAll, LodMetric::ScreenError, 2.0f, kF, false},
                                     {"4px-unbaked", kLodLayerMaskAll, LodMetric::ScreenError, 4.0f, kF, false}};
    for (const bool skin : {true, false})
        for (const ErrorMode& m : error_modes)
            benchmark::RegisterBenchmark(
                (std::string(skin ? "BM_CrowdError/" : "BM_CrowdErrorPose/") + m.name + "/1000").c_str(),
                [m, skin](benchmark::State& s) {
                    crowdFrames(s, 1000, m.layers, 1, skin, false, m.metric, m.tolerance, true, m.hold, m.baked);
                })
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime();
    for (const bool baked : {false, true})
        benchmark::RegisterBenchmark(baked ? "BM_PosePath/baked" : "BM_PosePath/exact", [baked](benchmark::State& s) {
            posePath(s, baked);
        });
    const std::pair<const char*, uint32_t> pose_modes[] = {
        {"full", 0u}, {"lod", kLodLayerMaskAll}, {"skeleton", 1u << 0}, {"motion", 1u << 2}};
    for (const auto& [name, layers] : pose_modes)
        benchmark::RegisterBenchmark((std::string("BM_CrowdPose/") + name + "/1000").c_str(),
                                     [layers = layers](benchmark::State& s) { crowdFrames(s, 1000, layers, 1, false); })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
}

}  // namespace mlod::bench
