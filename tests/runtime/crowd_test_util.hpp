// The bundled assets' default types for the crowd tests, built once per process (or loaded from
// the copy cooked earlier in the same ctest run: cooked_test_types.hpp); each test then makes its
// own contexts.
#pragma once
#include <catch2/catch.hpp>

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

inline float bindDiagonal(const SkinnedMesh& mesh) {
    Vec3 lo(1e30f), hi(-1e30f);
    for (const Vec3& p : mesh.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return glm::length(hi - lo);
}

}  // namespace mlod::test
