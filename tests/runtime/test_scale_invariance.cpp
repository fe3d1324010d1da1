// A character does not get other levels for being stored in other units: RiggedSimple with every
// length x128 (a centimetre-class rig; a power of two, so every product scales exactly) at 128x
// the distance picks the levels the metre file picks, its errors x128, with the default radius
// (0: the type's own reach). Before, a radius 0 meant 1 unit whatever the rig's size, and the
// motion tree's 3 cm points were absolute.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "mlod/io/import.hpp"
#include "mlod/offline/character_type.hpp"
#include "mlod/runtime/crowd_context.hpp"
#include "crowd_test_util.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

struct Levels {
    std::vector<uint32_t> level[3];
};

Levels levelsAt(const CharacterType& type, float s, const std::vector<float>& distances) {
    CrowdContextOptions options;
    options.max_characters = static_cast<uint32_t>(distances.size());
    CrowdContext ctx;
    REQUIRE(ctx.create(type, options, Logger{}) == Result::Ok);
    std::vector<CharacterId> ids;
    for (size_t i = 0; i < distances.size(); ++i) {
        CharacterDesc d;
        d.radius = 0.0f;  // the type's (with 1 for both, the x128 rig went coarser at 13.7)
        d.position = Vec3(distances[i] * s, 0.0f, 0.0f);
        d.time = 0.1f * static_cast<float>(i);
        CharacterId id = kNoCharacter;
        REQUIRE(ctx.spawn(d, &id) == Result::Ok);
        ids.push_back(id);
    }
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    CrowdFrame frame;
    frame.camera.vertical_fov = test::kTestFov;
    frame.camera.viewport_height = test::kTestViewportHeight;
    frame.dt = 1.0f / 60.0f;
    test::runFrame(ctx, frame, scratch);
    Levels out;
    for (CharacterId id : ids) {
        CharacterLod lod;
        REQUIRE(ctx.characterLod(id, &lod) == Result::Ok);
        for (uint32_t l = 0; l < 3; ++l) out.level[l].push_back(lod.level[l]);
    }
    return out;
}

}  // namespace

TEST_CASE("scale invariance: a rig x128 at 128x the distance picks the same levels (radius 0)", "[screen_error]") {
    Asset metres, scaled;
    const std::string path = test::assetPath("rigged-simple/RiggedSimple.glb");
    REQUIRE(ok(loadAsset(path.c_str(), ImportOptions{}, Logger{}, metres)));
    REQUIRE(ok(loadAsset(path.c_str(), ImportOptions{}, Logger{}, scaled)));
    test::scaleLengths(scaled, 128.0f);
    CharacterType a, b;
    REQUIRE(ok(a.build(metres, CharacterTypeOptions{}, "metres", Logger{})));
    REQUIRE(ok(b.build(scaled, CharacterTypeOptions{}, "x128", Logger{})));
    CHECK(b.boundingRadius() == Approx(a.boundingRadius() * 128.0f).epsilon(1e-5));
    for (uint32_t l = 0; l < 3; ++l) {
        REQUIRE(a.levelCount(l) == b.levelCount(l));
        for (uint32_t v = 0; v < a.levelCount(l); ++v)
            CHECK(b.levelMaxErrors(l, 0)[v] == Approx(a.levelMaxErrors(l, 0)[v] * 128.0f).epsilon(1e-4).margin(1e-30));
    }
    // From inside the bounding sphere to far away: the near ones are where the radius decides.
    std::vector<float> distances;
    for (uint32_t i = 0; i < 48; ++i) distances.push_back(2.0f * std::pow(1.12f, static_cast<float>(i)));  // 2 .. 410
    const Levels la = levelsAt(a, 1.0f, distances), lb = levelsAt(b, 128.0f, distances);
    for (uint32_t l = 0; l < 3; ++l) CHECK(la.level[l] == lb.level[l]);
    // Some distance leaves full detail: the test sees levels, not only level 0.
    uint32_t coarse = 0;
    for (uint32_t l = 0; l < 3; ++l)
        for (uint32_t v : la.level[l]) coarse += v > 0;
    CHECK(coarse > 0);
}
