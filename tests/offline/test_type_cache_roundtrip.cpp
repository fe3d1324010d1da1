// A type loaded from its cache file is the built type bit for bit: writing it again gives
// the same bytes, and a crowd over each (same characters, same cameras) hands out the same
// bytes in every output (LoD records, palettes, index buffers, skinned vertices, stats,
// histograms), in both mesh modes. One test case per bundled glTF asset.
#include "type_cache_test_util.hpp"

using namespace mlod;

namespace {

void checkRoundTrip(const char* relative) {
    if (!test::swept(relative)) return;  // the release run covers the files a sanitizer run skips
    const auto built = test::buildAndCook(relative);
    CharacterType loaded;
    test::CapturedLog log;
    const Result loaded_result =
        loadTypeCache(built->bytes.data(), built->bytes.size(), InputLimits{}, relative, log.logger(), loaded);
    INFO(log.joined());
    REQUIRE(loaded_result == Result::Ok);
    REQUIRE(loaded.built());
    CHECK(std::string(loaded.source()) == relative);

    std::vector<unsigned char> again(typeCacheSize(loaded));
    REQUIRE(writeTypeCache(loaded, again.data(), again.size(), Logger{}) == Result::Ok);
    CHECK(again == built->bytes);

    CHECK(test::typeQueries(loaded) == test::typeQueries(built->type));
    CHECK(test::crowdOutputs(loaded, CrowdMeshMode::SharedLevels, 4) ==
          test::crowdOutputs(built->type, CrowdMeshMode::SharedLevels, 4));
    CHECK(test::crowdOutputs(loaded, CrowdMeshMode::Incremental, 3) ==
          test::crowdOutputs(built->type, CrowdMeshMode::Incremental, 3));
}

}  // namespace

TEST_CASE("cache round trip: CesiumMan", "[cache]") { checkRoundTrip("cesium-man/CesiumMan.glb"); }
TEST_CASE("cache round trip: Fox", "[cache]") { checkRoundTrip("fox/Fox.glb"); }
TEST_CASE("cache round trip: RiggedFigure", "[cache]") { checkRoundTrip("rigged-figure/RiggedFigure.glb"); }
TEST_CASE("cache round trip: RiggedSimple", "[cache]") { checkRoundTrip("rigged-simple/RiggedSimple.glb"); }
TEST_CASE("cache round trip: SimpleSkin", "[cache]") { checkRoundTrip("simple-skin/SimpleSkin.gltf"); }
TEST_CASE("cache round trip: RobotExpressive", "[cache]") { checkRoundTrip("robot-expressive/RobotExpressive.glb"); }
TEST_CASE("cache round trip: Wizard", "[cache]") { checkRoundTrip("quaternius-wizard/Wizard.glb"); }
TEST_CASE("cache round trip: male base mesh (no clip: bind pose)", "[cache]") {
    checkRoundTrip("male-base-mesh/male_base_mesh.glb");
}

// The options come back as built: a compact type loaded from its cache is still a compact type
// (its options are what a re-cook or a derived build starts from).
TEST_CASE("cache round trip: a compact type's options say compact", "[cache]") {
    CharacterTypeOptions options = test::quickOptions();
    options.compact_streams = true;
    const auto built = test::buildAndCook("rigged-simple/RiggedSimple.glb", options);
    REQUIRE(built->type.options().compact_streams);
    CharacterType loaded;
    REQUIRE(loadTypeCache(built->bytes.data(), built->bytes.size(), InputLimits{}, "compact", Logger{}, loaded) ==
            Result::Ok);
    CHECK(loaded.options().compact_streams);
    CHECK(loaded.options().influence_limit == options.influence_limit);
}
