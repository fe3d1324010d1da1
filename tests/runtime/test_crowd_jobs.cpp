// Balanced job ranges (CrowdContext::jobRanges, splitByCost): every slot in exactly one
// contiguous range, the same ranges for the same frame, cost balanced whatever the spawn
// order, and outputs bit-identical for 1, 2 and 3 jobs run on as many threads (tagged
// [threads]: the tsan step of scripts/test runs it). Also the shared index pointer.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <thread>
#include <vector>

#include "mlod/runtime/job_split.hpp"
#include "runtime/crowd_test_util.hpp"

using namespace mlod;

namespace {

// Ranges are in order, contiguous, and cover [0, n): every item exactly once.
void requireCover(const std::vector<CrowdJobRange>& ranges, uint32_t n) {
    uint32_t next = 0;
    for (const CrowdJobRange& r : ranges) {
        REQUIRE(r.first == next);
        REQUIRE(r.count <= n - r.first);
        next = r.first + r.count;
    }
    REQUIRE(next == n);
}

// Characters from `near` to `far` m along +X (near to far in slot order), distance metric.
CrowdContextOptions distanceOptions(uint32_t count, CrowdMeshMode mode = CrowdMeshMode::SharedLevels) {
    CrowdContextOptions o;
    o.max_characters = count;
    o.metric = LodMetric::Distance;
    o.mesh_mode = mode;
    return o;
}

uint64_t rangeCost(const CrowdContext& ctx, const CrowdJobRange& r, uint32_t phases) {
    uint64_t c = 0;
    for (uint32_t s = r.first; s < r.first + r.count; ++s) c += ctx.slotCost(s, phases);
    return c;
}

}  // namespace

TEST_CASE("splitByCost covers every item once, in order, within one item of the even share", "[control][jobs]") {
    uint64_t x = 88172645463325252ull;
    auto next = [&] { return x ^= x << 13, x ^= x >> 7, x ^= x << 17; };
    for (int trial = 0; trial < 200; ++trial) {
        const uint32_t n = static_cast<uint32_t>(next() % 300);
        std::vector<uint64_t> cost(n);
        uint64_t total = 0, largest = 0;
        for (uint64_t& c : cost) {
            // Zero-cost runs (free slots), cheap far characters and a few expensive near ones.
            const uint64_t k = next() % 10;
            c = k < 2 ? 0 : k < 8 ? 10 + next() % 50 : 1000 + next() % 9000;
            total += c;
            largest = std::max(largest, c);
        }
        for (uint32_t jobs : {1u, 2u, 3u, 7u, 64u}) {
            std::vector<CrowdJobRange> ranges(jobs), again(jobs);
            splitByCost(n, jobs, [&](uint32_t i) { return cost[i]; }, ranges.data());
            splitByCost(n, jobs, [&](uint32_t i) { return cost[i]; }, again.data());
            requireCover(ranges, n);
            for (uint32_t j = 0; j < jobs; ++j) {
                REQUIRE(ranges[j].first == again[j].first);
                REQUIRE(ranges[j].count == again[j].count);
                uint64_t c = 0;
                for (uint32_t i = ranges[j].first; i < ranges[j].first + ranges[j].count; ++i) c += cost[i];
                // A cut lands within half an item of its target, so a job is off the share by at most one item.
                CHECK(static_cast<double>(c) <= static_cast<double>(total) / jobs + static_cast<double>(largest));
            }
        }
    }
}

TEST_CASE("crowd job ranges balance a near-to-far crowd that slot halves do not", "[control][jobs]") {
    const auto& fx = test::cesiumCrowd();
    CrowdContext ctx;
    REQUIRE(ctx.create(fx.crowd, distanceOptions(120), Logger{}) == Result::Ok);
    test::spawnRow(ctx, 120, 1.5f);  // 1 to 180 m, nearest first
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    CrowdFrame f;
    f.camera.eye = Vec3(0.0f, 1.7f, 0.0f);
    f.dt = 1.0f / 60.0f;
    for (int frame = 0; frame < 6; ++frame) {
        REQUIRE(ctx.beginFrame(f) == Result::Ok);
        const uint32_t phases = kCrowdJobUpdate | kCrowdJobSkin;
        uint64_t total = 0, largest = 0;
        for (uint32_t s = 0; s < ctx.slotCount(); ++s) {
            total += ctx.slotCost(s, phases);
            largest = std::max(largest, ctx.slotCost(s, phases));
        }
        std::vector<CrowdJobRange> two(2), before(2), after(2);
        REQUIRE(ctx.jobRanges(phases, 2, two.data()) == Result::Ok);
        REQUIRE(ctx.jobRanges(0, 2, before.data()) == Result::Ok);  // 0: both phases
        requireCover(two, ctx.slotCount());
        CHECK(before[0].count == two[0].count);
        for (const CrowdJobRange& r : two)
            CHECK(static_cast<double>(rangeCost(ctx, r, phases)) <= total / 2.0 + static_cast<double>(largest));
        // The scenario matters: by slot halves the near half costs far more.
        const uint64_t near_half = rangeCost(ctx, {0, 60}, phases), far_half = rangeCost(ctx, {60, 60}, phases);
        CHECK(near_half > 2 * far_half);
        // Asked again after the update (who was re-posed is then known): the same ranges.
        REQUIRE(ctx.updateRange(0, ctx.slotCount(), scratch.data(), scratch.size()) == Result::Ok);
        REQUIRE(ctx.jobRanges(phases, 2, after.data()) == Result::Ok);
        CHECK(after[0].count == two[0].count);
    }
}

TEST_CASE("outputs are bit-identical for 1, 2 and 3 balanced jobs on as many threads in both mesh modes",
          "[control][jobs][threads]") {
    const auto& fx = test::cesiumCrowd();
    constexpr uint32_t kCount = 40;
    for (CrowdMeshMode mode : {CrowdMeshMode::SharedLevels, CrowdMeshMode::Incremental}) {
        CrowdContext ctx[3];
        std::vector<CharacterId> ids[3];
        for (uint32_t k = 0; k < 3; ++k) {
            REQUIRE(ctx[k].create(fx.crowd, distanceOptions(kCount, mode), Logger{}) == Result::Ok);
            ids[k] = test::spawnRow(ctx[k], kCount, 3.0f);
        }
        const size_t nv = ctx[0].vertexBufferSize(), ni = 3 * static_cast<size_t>(fx.crowd.mesh().totalTriangleCount());
        std::vector<std::vector<unsigned char>> scratch(3, std::vector<unsigned char>(ctx[0].scratchBytes()));
        std::vector<float> pos[3];
        std::vector<uint32_t> idx[3];
        for (uint32_t k = 0; k < 3; ++k) pos[k].assign(kCount * nv * 3, 0.0f), idx[k].assign(kCount * ni, 0u);
        for (int frame = 0; frame < 10; ++frame) {
            CrowdFrame f;
            f.camera.eye = Vec3(6.0f * static_cast<float>(frame), 1.7f, 0.0f);  // levels change as it walks
            f.dt = 1.0f / 30.0f;
            for (uint32_t k = 0; k < 3; ++k) {
                REQUIRE(ctx[k].beginFrame(f) == Result::Ok);
                std::vector<CrowdJobRange> ranges(k + 1);
                REQUIRE(ctx[k].jobRanges(0, k + 1, ranges.data()) == Result::Ok);
                requireCover(ranges, ctx[k].slotCount());
                // Each job on its own thread with its own scratch: its update, then (once every
                // update is done, as the frame order asks) its characters' outputs. No Catch
                // assertion inside the threads (Catch is not thread-safe): each job records its
                // first failure.
                std::vector<Result> failed(ranges.size(), Result::Ok);
                auto onThreads = [&](auto job) {
                    std::vector<std::thread> pool;
                    for (size_t j = 0; j < ranges.size(); ++j) pool.emplace_back([&, j] { job(j); });
                    for (std::thread& t : pool) t.join();
                };
                onThreads([&](size_t j) {
                    failed[j] = ctx[k].updateRange(ranges[j].first, ranges[j].count, scratch[j].data(), scratch[j].size());
                });
                onThreads([&](size_t j) {
                    for (uint32_t c = ranges[j].first; c < ranges[j].first + ranges[j].count && failed[j] == Result::Ok; ++c) {
                        SkinningOutput o;
                        o.positions = &pos[k][c * nv * 3];
                        failed[j] = ctx[k].skin(ids[k][c], scratch[j].data(), scratch[j].size(), o, static_cast<uint32_t>(nv));
                        size_t written = 0;
                        if (failed[j] == Result::Ok) failed[j] = ctx[k].writeIndices(ids[k][c], &idx[k][c * ni], ni, &written);
                    }
                });
                for (Result r : failed) REQUIRE(r == Result::Ok);
            }
            for (uint32_t k = 1; k < 3; ++k) {
                REQUIRE(std::memcmp(pos[k].data(), pos[0].data(), pos[0].size() * sizeof(float)) == 0);
                REQUIRE(idx[k] == idx[0]);
                for (uint32_t c = 0; c < kCount; ++c) {
                    const Mat4 *a = nullptr, *b = nullptr;
                    REQUIRE(ctx[0].palette(ids[0][c], &a) == Result::Ok);
                    REQUIRE(ctx[k].palette(ids[k][c], &b) == Result::Ok);
                    REQUIRE(std::memcmp(a, b, ctx[0].jointCount() * sizeof(Mat4)) == 0);
                }
            }
        }
    }
}

TEST_CASE("crowd job ranges refuse bad arguments", "[control][jobs][errors]") {
    const auto& fx = test::cesiumCrowd();
    CrowdContext ctx;
    CrowdJobRange ranges[2];
    CHECK(ctx.jobRanges(0, 2, ranges) == Result::InvalidHandle);  // not created
    REQUIRE(ctx.create(fx.crowd, distanceOptions(4), Logger{}) == Result::Ok);
    CHECK(ctx.jobRanges(0, 0, ranges) == Result::InvalidArgument);
    CHECK(ctx.jobRanges(0, kMaxCrowdJobs + 1, ranges) == Result::InvalidArgument);
    CHECK(ctx.jobRanges(8u, 2, ranges) == Result::InvalidArgument);
    CHECK(ctx.jobRanges(0, 2, static_cast<CrowdJobRange*>(nullptr)) == Result::InvalidArgument);
    // More jobs than slots: empty ranges, still a cover.
    std::vector<CrowdJobRange> many(9);
    REQUIRE(ctx.jobRanges(0, 9, many.data()) == Result::Ok);
    requireCover(many, ctx.slotCount());
}

TEST_CASE("shared indices are the level's buffer, equal to the written copy", "[control][jobs]") {
    const auto& fx = test::cesiumCrowd();
    CrowdContext ctx, incremental;
    REQUIRE(ctx.create(fx.crowd, distanceOptions(8), Logger{}) == Result::Ok);
    REQUIRE(incremental.create(fx.crowd, distanceOptions(8, CrowdMeshMode::Incremental), Logger{}) == Result::Ok);
    const std::vector<CharacterId> ids = test::spawnRow(ctx, 8, 25.0f);
    const std::vector<CharacterId> inc = test::spawnRow(incremental, 8, 25.0f);
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    CrowdFrame f;
    f.dt = 1.0f / 60.0f;
    test::runFrame(ctx, f, scratch);
    std::vector<uint32_t> copy(3 * static_cast<size_t>(fx.crowd.mesh().totalTriangleCount()));
    for (CharacterId id : ids) {
        const uint32_t* shared = nullptr;
        size_t count = 0, written = 0;
        REQUIRE(ctx.sharedIndices(id, &shared, &count) == Result::Ok);
        REQUIRE(ctx.writeIndices(id, copy.data(), copy.size(), &written) == Result::Ok);
        REQUIRE(count == written);
        CHECK(std::equal(shared, shared + count, copy.begin()));
    }
    const uint32_t* p = nullptr;
    size_t n = 0;
    CHECK(ctx.sharedIndices(ids[0], nullptr, &n) == Result::InvalidArgument);
    CHECK(ctx.sharedIndices(kNoCharacter, &p, &n) == Result::InvalidHandle);
    CHECK(incremental.sharedIndices(inc[0], &p, &n) == Result::Unsupported);
}

TEST_CASE("compact skinning writes the level's vertices densely, bit-identical to vertex-id order", "[control][jobs]") {
    const auto& fx = test::cesiumCrowd();
    CrowdContext ctx, incremental;
    REQUIRE(ctx.create(fx.crowd, distanceOptions(8), Logger{}) == Result::Ok);
    REQUIRE(incremental.create(fx.crowd, distanceOptions(1, CrowdMeshMode::Incremental), Logger{}) == Result::Ok);
    const std::vector<CharacterId> ids = test::spawnRow(ctx, 8, 25.0f);  // every mesh level
    const std::vector<CharacterId> inc = test::spawnRow(incremental, 1, 1.0f);
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    CrowdFrame f;
    f.dt = 1.0f / 60.0f;
    test::runFrame(ctx, f, scratch);
    const uint32_t nv = ctx.vertexBufferSize();
    std::vector<float> by_id(6 * static_cast<size_t>(nv)), compact(6 * static_cast<size_t>(nv));
    uint32_t levels_seen = 0;
    for (CharacterId id : ids) {
        CharacterLod lod;
        REQUIRE(ctx.characterLod(id, &lod) == Result::Ok);
        const uint32_t level = lod.level[static_cast<uint32_t>(LodLayer::Mesh)];
        levels_seen |= 1u << level;
        SkinningOutput o;
        o.positions = by_id.data();
        o.position_stride = 6 * sizeof(float);
        o.normals = by_id.data() + 3;
        o.normal_stride = 6 * sizeof(float);
        REQUIRE(ctx.skin(id, scratch.data(), scratch.size(), o, nv) == Result::Ok);
        o.positions = compact.data();
        o.normals = compact.data() + 3;
        uint32_t n = 0;
        REQUIRE(ctx.skinCompact(id, scratch.data(), scratch.size(), o, nv, &n) == Result::Ok);
        REQUIRE(n == fx.crowd.levelVertexCount(level));
        REQUIRE(n == lod.vertices);
        const uint32_t* vertex_ids = fx.crowd.levelVertexIds(level);
        for (uint32_t g = 0; g < n; ++g) {
            if (g > 0) REQUIRE(vertex_ids[g] > vertex_ids[g - 1]);  // ascending ids
            REQUIRE(std::memcmp(&compact[6 * g], &by_id[6 * static_cast<size_t>(vertex_ids[g])], 6 * sizeof(float)) == 0);
        }
        // The compact index buffer names the same triangles as the shared one.
        const uint32_t *shared = nullptr, *dense = nullptr;
        size_t shared_count = 0, dense_count = 0;
        REQUIRE(ctx.sharedIndices(id, &shared, &shared_count) == Result::Ok);
        REQUIRE(ctx.compactIndices(id, &dense, &dense_count) == Result::Ok);
        REQUIRE(dense_count == shared_count);
        for (size_t i = 0; i < dense_count; ++i) {
            REQUIRE(dense[i] < n);
            REQUIRE(vertex_ids[dense[i]] == shared[i]);
        }
        // Too small an output for the level is refused, nothing written.
        if (n > 1) CHECK(ctx.skinCompact(id, scratch.data(), scratch.size(), o, n - 1, &n) == Result::InvalidArgument);
    }
    // 1 to 176 m: full detail and at least three reduced shared levels were checked.
    uint32_t distinct = 0;
    for (uint32_t bits = levels_seen; bits; bits &= bits - 1) ++distinct;
    CHECK((levels_seen & 1u) != 0u);
    CHECK(distinct >= 4);
    SkinningOutput o;
    o.positions = compact.data();
    uint32_t n = 0;
    const uint32_t* p = nullptr;
    size_t count = 0;
    CHECK(incremental.skinCompact(inc[0], scratch.data(), scratch.size(), o, nv, &n) == Result::Unsupported);
    CHECK(incremental.compactIndices(inc[0], &p, &count) == Result::Unsupported);
    CHECK(ctx.compactIndices(ids[0], nullptr, &count) == Result::InvalidArgument);
    CHECK(ctx.skinCompact(ids[0], nullptr, 0, o, nv, &n) == Result::InvalidArgument);  // no scratch
}
