// The bundled assets' default types for the crowd tests, built once per process (or loaded from
// the copy cooked earlier in the same ctest run: cooked_test_types.hpp); each test then makes its
// own contexts.
#pragma once
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "mlod/io/import.hpp"
#include "mlod/runtime/crowd_context.hpp"
#include "cooked_test_types.hpp"
#include "support/test_support.hpp"

namespace mlod::test {

struct CrowdFixture {
    Asset asset;
    CharacterType crowd;
};

// A bundled asset (path under samples/assets) built once with default options.
inline const CrowdFixture& bundledType(const char* path) {
    // Test-only cache, never destroyed (as cesiumCrowd below): the fixtures stay reachable
    // until exit, so LeakSanitizer does not see them orphaned by the vector's destructor.
    static auto* built = new std::vector<std::pair<std::string, CrowdFixture*>>;
    for (const auto& entry : *built)
        if (entry.first == path) return *entry.second;
    auto* f = new CrowdFixture;
    REQUIRE(loadAsset(assetPath(path).c_str(), ImportOptions{}, Logger{}, f->asset) == Result::Ok);
    buildOrLoadDefaultType(f->asset, path, f->crowd);
    built->emplace_back(path, f);
    return *f;
}

inline const CrowdFixture& cesiumCrowd() { return bundledType("cesium-man/CesiumMan.glb"); }

// A row of characters along +X from the origin, `spacing` apart, camera at the origin.
inline std::vector<CharacterId> spawnRow(CrowdContext& ctx, uint32_t count, float spacing, float first = 1.0f) {
    std::vector<CharacterId> ids;
    for (uint32_t i = 0; i < count; ++i) {
        CharacterDesc d;
        d.position = Vec3(first + spacing * static_cast<float>(i), 0.0f, 0.0f);
        d.time = 0.037f * static_cast<float>(i);
        CharacterId id = kNoCharacter;
        REQUIRE(ctx.spawn(d, &id) == Result::Ok);
        ids.push_back(id);
    }
    return ids;
}

inline void runFrame(CrowdContext& ctx, const CrowdFrame& frame, std::vector<unsigned char>& scratch) {
    REQUIRE(ctx.beginFrame(frame) == Result::Ok);
    REQUIRE(ctx.updateRange(0, ctx.slotCount(), scratch.data(), scratch.size()) == Result::Ok);
}

// The fidelity tests' view: 1080p, 60 degrees vertical.
constexpr float kTestFov = 1.0471976f;
constexpr float kTestViewportHeight = 1080.0f;

// What `tolerance_px` pixels measure in model units at `distance` from the eye (on axis).
inline double allowedError(float tolerance_px, float distance) {
    return tolerance_px * 2.0 * std::tan(0.5 * kTestFov) * distance / kTestViewportHeight;
}

// A crowd beside its full-detail copy (every layer off, re-posed every frame), the same
// characters spawned in both: `count` from 1 to 200 m, geometric (every decade of distance gets
// characters), around the camera at the origin.
struct PairedCrowd {
    CrowdContext lod, full;
    std::vector<CharacterId> lod_ids, full_ids;
    std::vector<float> distance;
    std::vector<unsigned char> scratch;
    CrowdFrame frame;  // kTestFov, kTestViewportHeight, 60 Hz
};

inline void makePairedCrowd(const CharacterType& type, const CrowdContextOptions& options, uint32_t count,
                            PairedCrowd& out) {
    REQUIRE(count >= 2);  // the nearest at 1 m, the farthest at 200 m
    CrowdContextOptions lod_options = options;
    lod_options.max_characters = count;
    CrowdContextOptions full_options = lod_options;
    full_options.lod_layers = 0;
    full_options.max_update_interval = 1;
    REQUIRE(out.lod.create(type, lod_options, Logger{}) == Result::Ok);
    REQUIRE(out.full.create(type, full_options, Logger{}) == Result::Ok);
    for (uint32_t i = 0; i < count; ++i) {
        const float d = std::pow(200.0f, static_cast<float>(i) / static_cast<float>(count - 1));
        const float a = 2.39996f * static_cast<float>(i);
        CharacterDesc desc;
        desc.clip = i % type.clipCount();
        desc.time = 0.173f * static_cast<float>(i);
        desc.position = Vec3(d * std::cos(a), 0.0f, d * std::sin(a));
        CharacterId x = kNoCharacter, y = kNoCharacter;
        REQUIRE(out.lod.spawn(desc, &x) == Result::Ok);
        REQUIRE(out.full.spawn(desc, &y) == Result::Ok);
        out.lod_ids.push_back(x);
        out.full_ids.push_back(y);
        out.distance.push_back(d);
    }
    out.scratch.resize(std::max(out.lod.scratchBytes(), out.full.scratchBytes()));
    out.frame.camera.vertical_fov = kTestFov;
    out.frame.camera.viewport_height = kTestViewportHeight;
    out.frame.dt = 1.0f / 60.0f;
}

// One frame of both contexts.
inline void stepPaired(PairedCrowd& c) {
    for (CrowdContext* ctx : {&c.lod, &c.full}) {
        REQUIRE(ctx->beginFrame(c.frame) == Result::Ok);
        REQUIRE(ctx->updateRange(0, ctx->slotCount(), c.scratch.data(), c.scratch.size()) == Result::Ok);
    }
}

inline float bindDiagonal(const SkinnedMesh& mesh) {
    Vec3 lo(1e30f), hi(-1e30f);
    for (const Vec3& p : mesh.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return glm::length(hi - lo);
}

}  // namespace mlod::test
