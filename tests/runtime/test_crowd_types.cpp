// Character types shared by contexts and mixed in one crowd: a type built once serves any
// number of contexts on any threads with identical outputs; a crowd of several types runs
// under one budget across them, identically for any thread split; a clip-less asset stands
// in its bind pose.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>

#include "crowd_test_util.hpp"
#include "mlod/core/pose.hpp"

using namespace mlod;
using test::bundledType;

namespace {

const char* const kThreeTypes[3] = {"cesium-man/CesiumMan.glb", "fox/Fox.glb", "rigged-figure/RiggedFigure.glb"};

CrowdFrame frameAt(Vec3 eye, float dt = 1.0f / 30.0f) {
    CrowdFrame f;
    f.camera.eye = eye;
    f.dt = dt;
    return f;
}

// Everything a frame hands out for `ids`: levels, costs, palettes, index buffers, skinned positions.
struct Outputs {
    std::vector<uint32_t> lods;
    std::vector<Mat4> palettes;
    std::vector<uint32_t> indices;
    std::vector<float> positions;
    bool operator==(const Outputs& o) const {
        return lods == o.lods && indices == o.indices && palettes.size() == o.palettes.size() &&
               std::memcmp(palettes.data(), o.palettes.data(), palettes.size() * sizeof(Mat4)) == 0 &&
               positions.size() == o.positions.size() &&
               std::memcmp(positions.data(), o.positions.data(), positions.size() * sizeof(float)) == 0;
    }
};

Outputs outputs(const CrowdContext& ctx, const std::vector<CharacterId>& ids, std::vector<unsigned char>& scratch) {
    Outputs o;
    std::vector<float> positions(3 * static_cast<size_t>(ctx.vertexBufferSize()));
    std::vector<uint32_t> indices(3 * 100000);
    for (CharacterId id : ids) {
        uint32_t type = 0;
        REQUIRE(ctx.characterType(id, &type) == Result::Ok);
        CharacterLod lod;
        REQUIRE(ctx.characterLod(id, &lod) == Result::Ok);
        o.lods.insert(o.lods.end(), {type, lod.level[0], lod.level[1], lod.level[2], lod.kept_joints, lod.triangles,
                                     lod.vertices, lod.motion_keys});
        const Mat4* palette = nullptr;
        REQUIRE(ctx.palette(id, &palette) == Result::Ok);
        o.palettes.insert(o.palettes.end(), palette, palette + ctx.type(type).jointCount());
        size_t written = 0;
        REQUIRE(ctx.writeIndices(id, indices.data(), indices.size(), &written) == Result::Ok);
        o.indices.insert(o.indices.end(), indices.begin(), indices.begin() + static_cast<std::ptrdiff_t>(written));
        std::fill(positions.begin(), positions.end(), 0.0f);
        SkinningOutput out;
        out.positions = positions.data();
        REQUIRE(ctx.skin(id, scratch.data(), scratch.size(), out, ctx.vertexBufferSize()) == Result::Ok);
        o.positions.insert(o.positions.end(), positions.begin(),
                           positions.begin() + 3 * static_cast<std::ptrdiff_t>(ctx.type(type).mesh().vertexCount()));
    }
    return o;
}

// `count` characters on a grid, types taken in turn.
std::vector<CharacterId> spawnMixed(CrowdContext& ctx, uint32_t count) {
    std::vector<CharacterId> ids;
    for (uint32_t i = 0; i < count; ++i) {
        CharacterDesc d;
        d.type = i % ctx.typeCount();
        d.clip = i % ctx.type(d.type).clipCount();
        d.position = Vec3(4.0f * static_cast<float>(i % 8), 0.0f, 6.0f * static_cast<float>(i / 8));
        d.time = 0.13f * static_cast<float>(i);
        d.speed = 0.9f + 0.02f * static_cast<float>(i % 10);
        CharacterId id = kNoCharacter;
        REQUIRE(ctx.spawn(d, &id) == Result::Ok);
        ids.push_back(id);
    }
    return ids;
}

// Runs `frames` frames with the camera walking away; updateRange split over `threads` threads.
std::vector<Outputs> runFrames(CrowdContext& ctx, const std::vector<CharacterId>& ids, uint32_t frames,
                               uint32_t threads, CrowdFrame frame, std::vector<CrowdStats>* stats = nullptr) {
    std::vector<std::vector<unsigned char>> scratch(threads, std::vector<unsigned char>(ctx.scratchBytes()));
    std::vector<Outputs> out;
    for (uint32_t f = 0; f < frames; ++f) {
        frame.camera.eye = Vec3(0.0f, 1.0f, -5.0f - 4.0f * static_cast<float>(f));
        REQUIRE(ctx.beginFrame(frame) == Result::Ok);
        const uint32_t n = ctx.slotCount(), per = (n + threads - 1) / threads;
        std::vector<std::thread> pool;
        std::vector<Result> results(threads, Result::Ok);
        for (uint32_t t = 0; t < threads; ++t) {
            const uint32_t first = std::min(n, t * per), count = std::min(per, n - first);
            pool.emplace_back([&, t, first, count] {
                results[t] = ctx.updateRange(first, count, scratch[t].data(), scratch[t].size());
            });
        }
        for (std::thread& th : pool) th.join();
        for (Result r : results) REQUIRE(r == Result::Ok);
        if (stats) stats->push_back(ctx.stats());
        out.push_back(outputs(ctx, ids, scratch[0]));
    }
    return out;
}

}  // namespace

TEST_CASE("eight contexts over one type on two threads give identical outputs", "[control][types][threads]") {
    const CharacterType& type = bundledType(kThreeTypes[0]).crowd;
    CrowdContextOptions o;
    o.metric = LodMetric::Distance;  // distance ranges (the screen-error budget: test_screen_error.cpp)
    o.max_characters = 24;
    std::vector<std::unique_ptr<CrowdContext>> contexts;
    std::vector<std::vector<CharacterId>> ids(8);
    for (uint32_t c = 0; c < 8; ++c) {
        contexts.push_back(std::make_unique<CrowdContext>());
        REQUIRE(contexts.back()->create(type, o, Logger{}) == Result::Ok);
        ids[c] = spawnMixed(*contexts.back(), 24);
    }
    // Two threads, four contexts each, at the same time over the same type.
    std::vector<std::vector<Outputs>> results(8);
    std::vector<std::thread> threads;
    for (uint32_t t = 0; t < 2; ++t)
        threads.emplace_back([&, t] {
            for (uint32_t c = t; c < 8; c += 2) results[c] = runFrames(*contexts[c], ids[c], 12, 1, frameAt(Vec3(0.0f)));
        });
    for (std::thread& th : threads) th.join();
    for (uint32_t c = 1; c < 8; ++c) {
        REQUIRE(results[c].size() == results[0].size());
        for (size_t f = 0; f < results[0].size(); ++f) CHECK(results[c][f] == results[0][f]);
    }
    // The crowd really moved through levels (the comparison is not of twelve bind poses).
    CHECK(results[0].front().lods != results[0].back().lods);
}

TEST_CASE("a mixed crowd of three types under one triangle budget, identical on one and two threads",
          "[control][types][threads]") {
    const CharacterType* types[3] = {&bundledType(kThreeTypes[0]).crowd, &bundledType(kThreeTypes[1]).crowd,
                                     &bundledType(kThreeTypes[2]).crowd};
    CrowdContextOptions o;
    o.metric = LodMetric::Distance;  // distance ranges (the screen-error budget: test_screen_error.cpp)
    o.max_characters = 48;
    CrowdContext one, two;
    REQUIRE(one.create(types, 3, o, Logger{}) == Result::Ok);
    REQUIRE(two.create(types, 3, o, Logger{}) == Result::Ok);
    CHECK(one.typeCount() == 3);
    CHECK(one.jointCount() == 24);  // Fox's 24: the largest palette of the three
    const std::vector<CharacterId> ids_one = spawnMixed(one, 45), ids_two = spawnMixed(two, 45);

    uint64_t full = 0;
    for (uint32_t i = 0; i < 45; ++i) full += types[i % 3]->mesh().source_triangle_count;
    CrowdFrame frame = frameAt(Vec3(0.0f));
    frame.budget = CrowdBudget::Triangles;
    frame.budget_limit = full / 3;
    std::vector<CrowdStats> stats;
    const std::vector<Outputs> a = runFrames(one, ids_one, 10, 1, frame, &stats);
    const std::vector<Outputs> b = runFrames(two, ids_two, 10, 2, frame);
    REQUIRE(a.size() == b.size());
    for (size_t f = 0; f < a.size(); ++f) CHECK(a[f] == b[f]);

    for (size_t f = 0; f < stats.size(); ++f) {
        const CrowdStats& st = stats[f];
        CHECK(st.characters == 45);
        CHECK(st.full_triangles == full);
        REQUIRE(st.budget_feasible);
        CHECK(st.triangles <= frame.budget_limit);  // one budget across every type
        if (f == 0) CHECK(st.budget_demoted > 0);  // near the camera only the budget makes them coarser
        // The stats are the sum over the characters of every type, each within its type's levels.
        uint64_t sum = 0;
        uint32_t demoted_types = 0;
        bool coarse[3] = {};
        for (size_t i = 0; i < 45; ++i) {
            const uint32_t* lod = &a[f].lods[8 * i];
            REQUIRE(lod[0] == i % 3);
            for (uint32_t l = 0; l < 3; ++l) CHECK(lod[1 + l] < types[lod[0]]->levelCount(l));
            CHECK(lod[5] == types[lod[0]]->sharedLevels().levelTriangleCount(lod[2]));
            sum += lod[5];
            coarse[lod[0]] |= lod[2] > 0;
        }
        for (bool c : coarse) demoted_types += c;
        CHECK(sum == st.triangles);
        CHECK(demoted_types == 3);  // the budget reached characters of every type
    }
    // The histogram spans every type.
    std::vector<uint32_t> histogram(one.levelCount(LodLayer::Mesh));
    one.levelHistogram(LodLayer::Mesh, histogram.data());
    uint32_t total = 0;
    for (uint32_t h : histogram) total += h;
    CHECK(total == 45);
}

TEST_CASE("mixed crowds: a character names a type of its context, fixed at creation", "[control][types]") {
    const CharacterType* types[2] = {&bundledType(kThreeTypes[0]).crowd, &bundledType(kThreeTypes[2]).crowd};
    CrowdContextOptions o;
    o.metric = LodMetric::Distance;  // the camera walks set the levels by distance here
    o.max_characters = 4;
    CrowdContext ctx;
    test::CapturedLog log;
    REQUIRE(ctx.create(types, 2, o, log.logger()) == Result::Ok);
    CharacterDesc d;
    d.type = 2;
    CharacterId id = kNoCharacter;
    CHECK(ctx.spawn(d, &id) == Result::InvalidArgument);
    CHECK(log.contains("character type 2 of 2"));
    d.type = 1;
    REQUIRE(ctx.spawn(d, &id) == Result::Ok);
    CharacterDesc back;
    REQUIRE(ctx.character(id, &back) == Result::Ok);
    CHECK(back.type == 1);
    back.type = 0;
    CHECK(ctx.setCharacter(id, back) == Result::InvalidArgument);
    CHECK(log.contains("fixed at creation"));
    const CharacterType* none[1] = {nullptr};
    CrowdContext bad;
    CHECK(bad.create(none, 1, o, log.logger()) == Result::InvalidArgument);
    CHECK(bad.create(types, 0, o, log.logger()) == Result::InvalidArgument);
}

TEST_CASE("mixed crowds in incremental mesh mode re-init a slot's state for its type without allocating",
          "[control][types][threads]") {
    const CharacterType* types[3] = {&bundledType(kThreeTypes[0]).crowd, &bundledType(kThreeTypes[1]).crowd,
                                     &bundledType(kThreeTypes[2]).crowd};
    CrowdContextOptions o;
    o.metric = LodMetric::Distance;  // the camera walks set the levels by distance here
    o.max_characters = 12;
    o.mesh_mode = CrowdMeshMode::Incremental;
    CrowdContext ctx;
    REQUIRE(ctx.create(types, 3, o, Logger{}) == Result::Ok);
    std::vector<CharacterId> ids = spawnMixed(ctx, 12);
    const std::vector<Outputs> first = runFrames(ctx, ids, 6, 2, frameAt(Vec3(0.0f)));
    // Respawn every slot with another type: the states follow (indices stay inside the type's buffer).
    for (CharacterId id : ids) REQUIRE(ctx.despawn(id) == Result::Ok);
    ids.clear();
    for (uint32_t i = 0; i < 12; ++i) {
        CharacterDesc d;
        d.type = (i + 1) % 3;
        d.position = Vec3(3.0f * static_cast<float>(i), 0.0f, 0.0f);
        CharacterId id = kNoCharacter;
        REQUIRE(ctx.spawn(d, &id) == Result::Ok);
        ids.push_back(id);
    }
    const std::vector<Outputs> second = runFrames(ctx, ids, 6, 2, frameAt(Vec3(0.0f)));
    for (size_t i = 0; i < 12; ++i) {
        const Outputs& o2 = second.back();
        const uint32_t type = o2.lods[8 * i];
        CHECK(type == (i + 1) % 3);
    }
    size_t at = 0;
    for (size_t i = 0; i < 12; ++i) {
        const Outputs& o2 = second.back();
        const uint32_t type = o2.lods[8 * i], count = 3 * o2.lods[8 * i + 5];
        for (uint32_t k = 0; k < count; ++k) CHECK(o2.indices[at + k] < types[type]->mesh().vertexCount());
        at += count;
    }
    CHECK(at == second.back().indices.size());
    CHECK(!first.empty());
}

TEST_CASE("a clip-less asset: one bind-pose clip, one skeleton and motion level, characters in the bind pose",
          "[control][types]") {
    const test::CrowdFixture& fx = bundledType("male-base-mesh/male_base_mesh.glb");
    REQUIRE(fx.asset.clips.empty());
    const CharacterType& type = fx.crowd;
    CHECK(type.clipCount() == 1);
    CHECK(type.levelCount(static_cast<uint32_t>(LodLayer::Skeleton)) == 1);
    CHECK(type.levelCount(static_cast<uint32_t>(LodLayer::Motion)) == 1);
    // The mesh layer still reduces: several levels, each with fewer triangles than the last.
    const uint32_t mesh_levels = type.levelCount(static_cast<uint32_t>(LodLayer::Mesh));
    CHECK(mesh_levels > 1);
    for (uint32_t l = 1; l < mesh_levels; ++l)
        CHECK(type.sharedLevels().levelTriangleCount(l) < type.sharedLevels().levelTriangleCount(l - 1));
    CHECK(type.clip(0).key_count == 1);
    CrowdContextOptions o;
    o.metric = LodMetric::Distance;  // distance ranges (the screen-error budget: test_screen_error.cpp)
    o.max_characters = 8;
    CrowdContext ctx;
    REQUIRE(ctx.create(type, o, Logger{}) == Result::Ok);
    const std::vector<CharacterId> ids = spawnMixed(ctx, 8);
    const std::vector<Outputs> frames = runFrames(ctx, ids, 4, 1, frameAt(Vec3(0.0f)));
    // Every palette entry is model(bind) * inverse bind: the identity, up to rounding.
    float worst = 0.0f;
    for (const Mat4& m : frames.back().palettes)
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) worst = std::max(worst, std::fabs(m[c][r] - (c == r ? 1.0f : 0.0f)));
    CHECK(worst < 1e-4f);
    // The mesh layer still reduces with distance.
    bool coarser = false;
    for (size_t i = 0; i < ids.size(); ++i) coarser |= frames.back().lods[8 * i + 2] > 0;
    CHECK(coarser);
}

TEST_CASE("incremental-mode CPU skinning goes through the SIMD kernels: the reference within 1e-5, only active vertices",
          "[control][types][skinning]") {
    // Blended normals (the default) here; unit normals: the zero-length case in tests/core/test_pose.cpp.
    // Exactness against skinWith on the same stream: tests/simd/test_skinning_selection.cpp.
    const CharacterType* types[3] = {&bundledType(kThreeTypes[0]).crowd, &bundledType(kThreeTypes[1]).crowd,
                                     &bundledType(kThreeTypes[2]).crowd};
    CrowdContextOptions o;
    o.metric = LodMetric::Distance;  // the camera walks set the levels by distance here
    o.max_characters = 9;
    o.mesh_mode = CrowdMeshMode::Incremental;
    CrowdContext ctx;
    REQUIRE(ctx.create(types, 3, o, Logger{}) == Result::Ok);
    const std::vector<CharacterId> ids = spawnMixed(ctx, 9);
    runFrames(ctx, ids, 3, 1, frameAt(Vec3(0.0f)));
    const float kUntouched = 12345.0f;
    std::vector<float> positions(3 * static_cast<size_t>(ctx.vertexBufferSize())), normals(positions.size());
    std::vector<uint32_t> indices(3 * 100000);
    bool reduced = false;
    for (CharacterId id : ids) {
        uint32_t t = 0;
        REQUIRE(ctx.characterType(id, &t) == Result::Ok);
        const SkinnedMesh& mesh = types[t]->mesh().vertices;
        const float tolerance = 1e-5f * test::bindDiagonal(bundledType(kThreeTypes[t]).asset.mesh);
        const Mat4* palette = nullptr;
        REQUIRE(ctx.palette(id, &palette) == Result::Ok);
        std::fill(positions.begin(), positions.end(), kUntouched);
        std::fill(normals.begin(), normals.end(), kUntouched);
        SkinningOutput out;
        out.positions = positions.data();
        out.normals = mesh.hasNormals() ? normals.data() : nullptr;
        REQUIRE(ctx.skin(id, nullptr, 0, out, ctx.vertexBufferSize()) == Result::Ok);  // no scratch needed
        size_t written = 0;
        REQUIRE(ctx.writeIndices(id, indices.data(), indices.size(), &written) == Result::Ok);
        REQUIRE(written > 0);
        std::vector<uint8_t> used(mesh.vertexCount(), 0);
        for (size_t i = 0; i < written; ++i) used[indices[i]] = 1;
        CharacterLod lod;
        REQUIRE(ctx.characterLod(id, &lod) == Result::Ok);
        reduced |= lod.mesh_records > 0;
        CHECK(static_cast<uint32_t>(std::count(used.begin(), used.end(), 1)) == lod.vertices);
        float worst = 0.0f, worst_normal = 0.0f;
        for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
            const float* pv = &positions[3 * static_cast<size_t>(v)];
            if (!used[v]) {  // not in the current mesh: left as it was
                REQUIRE(pv[0] == kUntouched);
                continue;
            }
            Vec3 p, n;
            skinVertex(mesh, v, palette, &p, mesh.hasNormals() ? &n : nullptr, /*unit_normal=*/false);  // the default
            for (int k = 0; k < 3; ++k) {
                worst = std::max(worst, std::fabs(pv[k] - p[k]));
                if (mesh.hasNormals())
                    worst_normal = std::max(worst_normal, std::fabs(normals[3 * static_cast<size_t>(v) + k] - n[k]));
            }
        }
        CHECK(worst <= tolerance);
        CHECK(worst_normal <= 1e-5f);
    }
    CHECK(reduced);  // some character skinned a reduced mesh
}
