// ImportOptions::only_mesh, which `mlod eval --mesh N` uses to pick one LoD level of a file.
#include <catch2/catch.hpp>

#include "mlod/io/import.hpp"
#include "support/test_support.hpp"

using namespace mlod;

TEST_CASE("only_mesh loads one glTF mesh, and the meshes add up to the whole file", "[fidelity][io]") {
    const std::string path = test::assetPath("robot-expressive/RobotExpressive.glb");  // 14 meshes
    Asset all;
    test::CapturedLog log;
    REQUIRE(loadAsset(path.c_str(), ImportOptions{}, log.logger(), all) == Result::Ok);
    uint32_t triangles = 0, loaded = 0;
    for (int32_t m = 0; m < 14; ++m) {
        ImportOptions o;
        o.only_mesh = m;
        Asset one;
        test::CapturedLog one_log;
        const Result r = loadAsset(path.c_str(), o, one_log.logger(), one);
        INFO("mesh " << m << ": " << one_log.joined());
        REQUIRE((r == Result::Ok || r == Result::NotFound));
        if (r != Result::Ok) continue;
        CHECK(one.mesh.triangleCount() < all.mesh.triangleCount());
        CHECK(one.skeleton.jointCount() == all.skeleton.jointCount());
        triangles += one.mesh.triangleCount();
        ++loaded;
    }
    CHECK(loaded >= 2);
    CHECK(triangles == all.mesh.triangleCount());
}

TEST_CASE("only_mesh past the file's meshes is refused with a message", "[fidelity][io]") {
    ImportOptions o;
    o.only_mesh = 1;  // CesiumMan has one mesh
    Asset a;
    test::CapturedLog log;
    CHECK(loadAsset(test::assetPath("cesium-man/CesiumMan.glb").c_str(), o, log.logger(), a) == Result::InvalidArgument);
    CHECK(log.contains("mesh 1 was asked for, but the file has 1 meshes"));
    CHECK(!a.hasMesh());
}
