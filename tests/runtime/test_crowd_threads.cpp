// Four threads on one context (update_range on disjoint ranges, then skinning, palettes and
// index buffers of their characters, all reading one shared character type) against one
// thread on a twin context: bit-identical. Under the tsan preset (scripts/test) this is also
// the data-race check of the threaded paths; tagged [threads] for it.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#include "runtime/crowd_test_util.hpp"

using namespace mlod;

namespace {

constexpr uint32_t kThreads = 4;
constexpr uint32_t kCharacters = 48;

struct Outputs {
    std::vector<float> positions;  // per character: vertexBufferSize() * 3
    std::vector<Mat4> palettes;
    std::vector<uint32_t> indices;
};

// Skins, copies palettes and writes indices of ids[first, first + count) into `out` (each
// character has its own rows, so threads write disjoint memory).
void readCharacters(const CrowdContext& ctx, const std::vector<CharacterId>& ids, uint32_t first, uint32_t count,
                    std::vector<unsigned char>& scratch, Outputs& out) {
    const size_t nv = ctx.vertexBufferSize(), nj = ctx.jointCount();
    const size_t ni = 3 * static_cast<size_t>(ctx.asset()->mesh().totalTriangleCount());
    for (uint32_t c = first; c < first + count; ++c) {
        SkinningOutput o;
        o.positions = &out.positions[c * nv * 3];
        if (ctx.skin(ids[c], scratch.data(), scratch.size(), o, static_cast<uint32_t>(nv)) != Result::Ok) std::abort();
        const Mat4* palette = nullptr;
        if (ctx.palette(ids[c], &palette) != Result::Ok) std::abort();
        std::memcpy(&out.palettes[c * nj], palette, nj * sizeof(Mat4));
        size_t written = 0;
        if (ctx.writeIndices(ids[c], &out.indices[c * ni], ni, &written) != Result::Ok) std::abort();
    }
}

}  // namespace

TEST_CASE("four threads on update_range and skinning over one shared type match one thread bit for bit",
          "[control][threads]") {
    const auto& fx = test::cesiumCrowd();
    for (CrowdMeshMode mode : {CrowdMeshMode::SharedLevels, CrowdMeshMode::Incremental}) {
        CrowdContextOptions o;
        o.max_characters = kCharacters;
        o.mesh_mode = mode;
        CrowdContext serial, threaded;
        REQUIRE(serial.create(fx.crowd, o, Logger{}) == Result::Ok);
        REQUIRE(threaded.create(fx.crowd, o, Logger{}) == Result::Ok);
        const std::vector<CharacterId> ids = test::spawnRow(serial, kCharacters, 2.5f);
        REQUIRE(test::spawnRow(threaded, kCharacters, 2.5f) == ids);
        const size_t nv = serial.vertexBufferSize(), nj = serial.jointCount();
        const size_t ni = 3 * static_cast<size_t>(fx.crowd.mesh().totalTriangleCount());
        Outputs a{std::vector<float>(kCharacters * nv * 3), std::vector<Mat4>(kCharacters * nj),
                  std::vector<uint32_t>(kCharacters * ni)};
        Outputs b = a;
        std::vector<std::vector<unsigned char>> scratch(kThreads + 1, std::vector<unsigned char>(serial.scratchBytes()));
        for (int frame = 0; frame < 12; ++frame) {
            CrowdFrame f;
            f.camera.eye = Vec3(4.0f * static_cast<float>(frame), 1.7f, -3.0f);
            f.dt = 1.0f / 30.0f;
            REQUIRE(serial.beginFrame(f) == Result::Ok);
            REQUIRE(serial.updateRange(0, serial.slotCount(), scratch[kThreads].data(), scratch[kThreads].size()) ==
                    Result::Ok);
            readCharacters(serial, ids, 0, kCharacters, scratch[kThreads], a);

            REQUIRE(threaded.beginFrame(f) == Result::Ok);
            std::vector<Result> results(kThreads, Result::Internal);
            std::vector<std::thread> pool;
            const uint32_t per = kCharacters / kThreads;
            for (uint32_t t = 0; t < kThreads; ++t)
                pool.emplace_back([&, t] {
                    results[t] = threaded.updateRange(t * per, per, scratch[t].data(), scratch[t].size());
                });
            for (std::thread& t : pool) t.join();
            for (Result r : results) REQUIRE(r == Result::Ok);
            pool.clear();
            // Outputs read while other threads read theirs (a reader's work touches only its rows).
            for (uint32_t t = 0; t < kThreads; ++t)
                pool.emplace_back([&, t] { readCharacters(threaded, ids, t * per, per, scratch[t], b); });
            for (std::thread& t : pool) t.join();
            INFO("mode " << static_cast<int>(mode) << " frame " << frame);
            REQUIRE(std::memcmp(a.palettes.data(), b.palettes.data(), a.palettes.size() * sizeof(Mat4)) == 0);
            REQUIRE(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(float)) == 0);
            REQUIRE(a.indices == b.indices);
        }
    }
}
