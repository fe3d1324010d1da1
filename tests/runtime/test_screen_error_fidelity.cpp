// The screen-error controller checked independently of the build-time numbers: on every
// bundled skinned asset with a clip, characters from 1 to 200 m in screen-error mode are
// compared with a full-detail context by the fidelity module (symmetric surface distance
// between the displayed skinned meshes, the host keeping a character's last output when
// update-rate LoD skips it); each must stay within the tolerance projected at its distance.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "mlod/offline/character_type.hpp"
#include "mlod/fidelity/surface_distance.hpp"
#include "mlod/io/import.hpp"
#include "mlod/runtime/crowd_context.hpp"
#include "crowd_test_util.hpp"
#include "support/address_sanitizer.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

constexpr uint32_t kCharacters = 16;
constexpr uint32_t kFrames = 6;

struct Displayed {
    std::vector<float> positions;  // the host's buffer: the last skinned output
    std::vector<uint32_t> indices;
};

void display(const CrowdContext& ctx, CharacterId id, std::vector<unsigned char>& scratch, Displayed& d, bool force) {
    CharacterLod lod;
    REQUIRE(ctx.characterLod(id, &lod) == Result::Ok);
    if (!lod.updated && !force) return;  // the host keeps last time's output
    const uint32_t nv = ctx.vertexBufferSize();
    d.positions.resize(static_cast<size_t>(nv) * 3);
    SkinningOutput out;
    out.positions = d.positions.data();
    REQUIRE(ctx.skin(id, scratch.data(), scratch.size(), out, nv) == Result::Ok);
    d.indices.resize(static_cast<size_t>(ctx.asset()->mesh().source_triangle_count) * 3);
    size_t written = 0;
    REQUIRE(ctx.writeIndices(id, d.indices.data(), d.indices.size(), &written) == Result::Ok);
    d.indices.resize(written);
}

PosedMesh posed(const Displayed& d) {
    PosedMesh m;
    m.positions = reinterpret_cast<const Vec3*>(d.positions.data());
    m.vertex_count = static_cast<uint32_t>(d.positions.size() / 3);
    m.indices = d.indices.data();
    m.triangle_count = static_cast<uint32_t>(d.indices.size() / 3);
    return m;
}

// Worst measured error / allowed error over every character and measured frame.
float worstRatio(const CharacterType& type, float tolerance_px, float* out_max_px) {
    CrowdContextOptions lod_options;
    lod_options.metric = LodMetric::ScreenError;
    lod_options.screen_error.pixel_tolerance = tolerance_px;
    if (const char* m = std::getenv("MLOD_TEST_LAYERS")) lod_options.lod_layers = static_cast<uint32_t>(std::atoi(m));
    test::PairedCrowd c;
    test::makePairedCrowd(type, lod_options, kCharacters, c);
    std::vector<Displayed> shown(kCharacters), reference(kCharacters);
    SurfaceDistanceScratch distance_scratch;
    SamplingOptions sampling;
    sampling.samples = 1024;
    float worst = 0.0f, max_px = 0.0f;
    for (uint32_t f = 0; f < kFrames; ++f) {
        test::stepPaired(c);
        for (uint32_t i = 0; i < kCharacters; ++i) {
            display(c.lod, c.lod_ids[i], c.scratch, shown[i], f == 0);
            display(c.full, c.full_ids[i], c.scratch, reference[i], true);
        }
        if (f % 2 == 0) continue;  // measure every other frame (held poses in between count)
        for (uint32_t i = 0; i < kCharacters; ++i) {
            SurfaceDistance sd;
            REQUIRE(symmetricDistance(posed(shown[i]), posed(reference[i]), sampling, Logger{}, distance_scratch, sd) ==
                    Result::Ok);
            const double allowed = test::allowedError(tolerance_px, c.distance[i]);
            worst = std::max(worst, static_cast<float>(sd.max / allowed));
            max_px = std::max(max_px, static_cast<float>(sd.max / allowed * tolerance_px));
        }
    }
    if (out_max_px) *out_max_px = max_px;
    return worst;
}

// One case per asset, so ctest runs them side by side.
void checkWithinTolerance(const char* file) {
    if (!test::swept(file)) return;  // the release run covers the files a sanitizer run skips
    const bool verbose = std::getenv("MLOD_TEST_VERBOSE") != nullptr;
    const CharacterType& type = test::bundledType(file).crowd;
    // Under ASan the surface-distance queries run ~30x slower: the default tolerance alone there
    // (the same code paths); the release run checks all three.
    static constexpr float kTolerances[] = {0.5f, 1.0f, 4.0f};
    const size_t first = MLOD_TEST_UNDER_ASAN ? 1 : 0, last = MLOD_TEST_UNDER_ASAN ? 2 : 3;
    for (size_t t = first; t < last; ++t) {
        const float tolerance = kTolerances[t];
        float max_px = 0.0f;
        const float worst = worstRatio(type, tolerance, &max_px);
        if (verbose) std::printf("%-40s %4.1f px: worst %.3f of the tolerance (%.3f px)\n", file, tolerance, worst, max_px);
        INFO(file << " at " << tolerance << " px: worst character at " << worst << " of its tolerance");
        CHECK(worst <= 1.0f);
    }
}

}  // namespace

#define MLOD_WITHIN_TOLERANCE_CASE(file)                                                                      \
    TEST_CASE("screen-error mode keeps every character within the tolerance: " file, "[screen_error]") { \
        checkWithinTolerance(file);                                                                        \
    }
MLOD_WITHIN_TOLERANCE_CASE("cesium-man/CesiumMan.glb")
MLOD_WITHIN_TOLERANCE_CASE("fox/Fox.glb")
MLOD_WITHIN_TOLERANCE_CASE("quaternius-wizard/Wizard.glb")
MLOD_WITHIN_TOLERANCE_CASE("rigged-figure/RiggedFigure.glb")
MLOD_WITHIN_TOLERANCE_CASE("rigged-simple/RiggedSimple.glb")
MLOD_WITHIN_TOLERANCE_CASE("robot-expressive/RobotExpressive.glb")
MLOD_WITHIN_TOLERANCE_CASE("simple-skin/SimpleSkin.gltf")
