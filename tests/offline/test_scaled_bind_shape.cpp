// A bind shape stored scaled (the inverse binds carry the scale back: RobotExpressive stores its
// at about 1/72, a Collada-style bind-shape matrix does the same) skins to the same character as
// the plain file. The mesh layer's pose 0 is the bind pose skinned, so its errors are in what
// is shown, not in the stored shape's units.
#include <catch2/catch.hpp>

#include <algorithm>

#include "mlod/core/pose.hpp"
#include "mlod/io/import.hpp"
#include "mlod/mesh/mesh_level_error.hpp"
#include "mlod/mesh/mesh_lod.hpp"
#include "mlod/offline/default_levels.hpp"
#include "mlod/offline/mesh_surface_error.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

// Bind shape x s, inverse binds x 1/s on the right: skinning gives what it gave.
void scaleBindShape(Asset& a, float s) {
    for (Vec3& p : a.mesh.positions) p *= s;
    const Mat4 back = glm::scale(Mat4(1.0f), Vec3(1.0f / s));
    for (Mat4& m : a.skeleton.inverse_bind) m = m * back;
}

float diagonal(const Vec3* p, size_t n) {
    Vec3 lo = p[0], hi = p[0];
    for (size_t i = 1; i < n; ++i) lo = glm::min(lo, p[i]), hi = glm::max(hi, p[i]);
    return glm::length(hi - lo);
}

}  // namespace

TEST_CASE("scaled bind shape: pose 0 skins the stored shape to the character shown", "[offline]") {
    Asset plain, scaled;
    const std::string path = test::assetPath("rigged-simple/RiggedSimple.glb");
    REQUIRE(ok(loadAsset(path.c_str(), ImportOptions{}, Logger{}, plain)));
    REQUIRE(ok(loadAsset(path.c_str(), ImportOptions{}, Logger{}, scaled)));
    scaleBindShape(scaled, 100.0f);
    MeshLodOptions options;
    MeshLod lod;
    REQUIRE(ok(buildMeshLod(scaled, options, "scaled", Logger{}, lod)));
    REQUIRE(lod.pose_count > 1);
    const uint32_t nv = scaled.mesh.vertexCount();
    std::vector<Vec3> shown(nv);
    skinMesh(scaled.mesh, lod.pose_palettes.data(), shown.data(), nullptr);
    // The plain file skinned at its bind pose, as a host shows it.
    const uint32_t joints = plain.skeleton.jointCount();
    std::vector<Mat4> model(joints), palette(joints);
    localToModel(plain.skeleton, plain.skeleton.bind_local.data(), model.data());
    skinningPalette(plain.skeleton, model.data(), palette.data());
    std::vector<Vec3> plain_shown(nv);
    skinMesh(plain.mesh, palette.data(), plain_shown.data(), nullptr);
    const float diag = diagonal(plain_shown.data(), nv);
    float worst = 0.0f;
    for (uint32_t v = 0; v < nv; ++v) worst = std::max(worst, glm::length(shown[v] - plain_shown[v]));
    CHECK(worst <= 1e-5f * diag);  // the identity palette put it 100x too large

    // The surface error of every level is a distance on the character shown: no more than its size
    // (measured on the stored shape, the coarse levels claimed up to 100x that).
    SharedMeshLevels shared;
    REQUIRE(ok(buildTypeMeshLevels(lod, 0, Logger{}, shared)));
    REQUIRE(shared.levelCount() > 2);
    Array<LevelError> errors;
    REQUIRE(ok(measureMeshSurfaceErrors(lod, shared, Logger{}, errors)));
    for (uint32_t l = 1; l < shared.levelCount(); ++l) {
        INFO("level " << l << " of " << shared.levelCount() << ": " << errors[l].max_m << " against diagonal " << diag);
        CHECK(errors[l].max_m <= diag);
    }
}

TEST_CASE("scaled bind shape: the simplifier weighs the sampled poses as for the plain file", "[offline]") {
    // x128 (a power of two: every stored product scales exactly). The bind pose's quadric reads
    // the stored shape, the sampled poses the skinned one; unscaled, the bind pose outweighed them
    // by 128^2 and the build was the clip-less one (RiggedSimple x100: rms 0.0417 at half the
    // records against 0.0386 plain; the Fox 35.6 against 18.2 max).
    for (const char* file : {"rigged-simple/RiggedSimple.glb", "fox/Fox.glb"}) {
        if (!test::swept(file)) continue;
        Asset plain, scaled;
        const std::string path = test::assetPath(file);
        REQUIRE(ok(loadAsset(path.c_str(), ImportOptions{}, Logger{}, plain)));
        REQUIRE(ok(loadAsset(path.c_str(), ImportOptions{}, Logger{}, scaled)));
        scaleBindShape(scaled, 128.0f);
        MeshLod a, b;
        REQUIRE(ok(buildMeshLod(plain, MeshLodOptions{}, "plain", Logger{}, a)));
        REQUIRE(ok(buildMeshLod(scaled, MeshLodOptions{}, "x128", Logger{}, b)));
        REQUIRE(a.recordCount() > 4);
        for (uint32_t level : {a.recordCount() / 2, a.recordCount() * 3 / 4}) {
            const LevelError ea = measureMeshLevelError(a, level), eb = measureMeshLevelError(b, level);
            INFO(file << " level " << level << ": plain max " << ea.max_m << " rms " << ea.rms_m << ", x128 stored max "
                      << eb.max_m << " rms " << eb.rms_m);
            CHECK(eb.rms_m == Approx(ea.rms_m).epsilon(0.01));
            CHECK(eb.max_m == Approx(ea.max_m).epsilon(0.01));
        }
    }
}
