// The extrapolated hold (PoseHold::Extrapolated, docs/lod_control.md "Held poses") checked
// independently of its bound: a GPU-skinning host (it skins every character's current palette
// every frame, never calls skin(), so no hold is frozen for it) shows characters from 1 to 200 m
// in screen-error mode; each displayed mesh is compared with a full-detail context by the
// fidelity module and must stay within the tolerance projected at its distance, on every bundled
// skinned asset with a clip. The frozen hold in the same crowd must re-pose more often somewhere.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "mlod/core/pose.hpp"
#include "mlod/fidelity/surface_distance.hpp"
#include "mlod/runtime/crowd_context.hpp"
#include "crowd_test_util.hpp"
#include "support/address_sanitizer.hpp"

using namespace mlod;

namespace {

constexpr uint32_t kCharacters = 16;
constexpr uint32_t kFrames = MLOD_TEST_UNDER_ASAN ? 8 : 16;

struct Shown {
    std::vector<Vec3> positions;
    std::vector<uint32_t> indices;
};

// The GPU host's view: the type's vertex buffer skinned with the current palette (reference
// linear blend), at the current index buffer.
void showPalette(const CrowdContext& ctx, CharacterId id, Shown& out) {
    const SkinnedMesh& mesh = ctx.asset()->mesh().vertices;
    out.positions.resize(mesh.vertexCount());
    const Mat4* palette = nullptr;
    REQUIRE(ctx.palette(id, &palette) == Result::Ok);
    skinMesh(mesh, palette, out.positions.data(), nullptr);
    out.indices.resize(static_cast<size_t>(ctx.asset()->mesh().source_triangle_count) * 3);
    size_t written = 0;
    REQUIRE(ctx.writeIndices(id, out.indices.data(), out.indices.size(), &written) == Result::Ok);
    out.indices.resize(written);
}

PosedMesh posed(const Shown& s) {
    PosedMesh m;
    m.positions = s.positions.data();
    m.vertex_count = static_cast<uint32_t>(s.positions.size());
    m.indices = s.indices.data();
    m.triangle_count = static_cast<uint32_t>(s.indices.size() / 3);
    return m;
}

struct HoldRun {
    float worst = 0.0f;       // measured error / allowed, over the measured frames
    uint64_t reposed = 0;     // re-posings over the frames after the first
    uint64_t extrapolated = 0;  // held frames shown extrapolated
};

HoldRun run(const CharacterType& type, PoseHold hold, bool measure) {
    CrowdContextOptions options;
    options.metric = LodMetric::ScreenError;
    options.pose_hold = hold;
    test::PairedCrowd c;
    test::makePairedCrowd(type, options, kCharacters, c);
    CrowdContext &lod = c.lod, &full = c.full;
    SurfaceDistanceScratch distance_scratch;
    SamplingOptions sampling;
    sampling.samples = 512;
    HoldRun out;
    Shown shown, reference;
    for (uint32_t f = 0; f < kFrames; ++f) {
        test::stepPaired(c);
        if (f > 0) out.reposed += lod.stats().updated;
        for (uint32_t i = 0; i < kCharacters; ++i) {
            CharacterLod l;
            REQUIRE(lod.characterLod(c.lod_ids[i], &l) == Result::Ok);
            out.extrapolated += l.extrapolated ? 1 : 0;
            if (!measure || f % 4 != 3) continue;  // every 4th frame: held poses in between count
            showPalette(lod, c.lod_ids[i], shown);
            showPalette(full, c.full_ids[i], reference);
            SurfaceDistance sd;
            REQUIRE(symmetricDistance(posed(shown), posed(reference), sampling, Logger{}, distance_scratch, sd) ==
                    Result::Ok);
            const double allowed = test::allowedError(1.0f, c.distance[i]);
            out.worst = std::max(out.worst, static_cast<float>(sd.max / allowed));
        }
    }
    return out;
}

void checkExtrapolatedHold(const char* file) {
    if (!test::swept(file)) return;  // the release run covers the files a sanitizer run skips
    const CharacterType& type = test::bundledType(file).crowd;
    const HoldRun x = run(type, PoseHold::Extrapolated, true);
    const HoldRun frozen = run(type, PoseHold::Frozen, false);
    if (std::getenv("MLOD_TEST_VERBOSE"))
        std::printf("%-40s worst %.3f of 1 px; re-posings %llu extrapolated / %llu frozen; %llu frames extrapolated\n",
                    file, x.worst, static_cast<unsigned long long>(x.reposed),
                    static_cast<unsigned long long>(frozen.reposed), static_cast<unsigned long long>(x.extrapolated));
    INFO(file << ": worst character at " << x.worst << " of 1 px; re-posings " << x.reposed << " extrapolated, "
              << frozen.reposed << " frozen");
    CHECK(x.worst <= 1.0f);
    // Extrapolating never costs re-posings: a held frame shows the frozen pose while it fits.
    CHECK(x.reposed <= frozen.reposed);
}

// A CesiumMan crowd with the extrapolated hold and room for `characters`.
void createExtrapolated(CrowdContext& ctx, uint32_t characters) {
    CrowdContextOptions options;
    options.max_characters = characters;
    options.pose_hold = PoseHold::Extrapolated;
    REQUIRE(ctx.create(test::cesiumCrowd().crowd, options, Logger{}) == Result::Ok);
}

}  // namespace

#define MLOD_EXTRAPOLATED_HOLD_CASE(file)                                                                     \
    TEST_CASE("extrapolated hold keeps every character within the tolerance: " file, "[screen_error][hold]") { \
        checkExtrapolatedHold(file);                                                                        \
    }
MLOD_EXTRAPOLATED_HOLD_CASE("cesium-man/CesiumMan.glb")
MLOD_EXTRAPOLATED_HOLD_CASE("fox/Fox.glb")
MLOD_EXTRAPOLATED_HOLD_CASE("quaternius-wizard/Wizard.glb")
MLOD_EXTRAPOLATED_HOLD_CASE("rigged-figure/RiggedFigure.glb")
MLOD_EXTRAPOLATED_HOLD_CASE("rigged-simple/RiggedSimple.glb")
MLOD_EXTRAPOLATED_HOLD_CASE("robot-expressive/RobotExpressive.glb")
MLOD_EXTRAPOLATED_HOLD_CASE("simple-skin/SimpleSkin.gltf")

TEST_CASE("the frozen hold re-poses a walking crowd more often than the extrapolated one", "[screen_error][hold]") {
    const CharacterType& type = test::cesiumCrowd().crowd;
    const HoldRun x = run(type, PoseHold::Extrapolated, false);
    const HoldRun frozen = run(type, PoseHold::Frozen, false);
    INFO("re-posings " << x.reposed << " extrapolated, " << frozen.reposed << " frozen; " << x.extrapolated
                       << " frames extrapolated");
    CHECK(x.extrapolated > 0);
    CHECK(frozen.reposed > x.reposed);
}

TEST_CASE("a character CPU-skinned since its posing holds frozen; skinning an extrapolated one re-poses it",
          "[screen_error][hold]") {
    CrowdContext ctx;
    createExtrapolated(ctx, 2);
    CharacterDesc d;
    d.position = Vec3(0.0f, 0.0f, 150.0f);  // far: holds several frames at 1 px
    CharacterId gpu = kNoCharacter, cpu = kNoCharacter;
    REQUIRE(ctx.spawn(d, &gpu) == Result::Ok);
    d.position = Vec3(0.0f, 0.0f, -150.0f);
    REQUIRE(ctx.spawn(d, &cpu) == Result::Ok);
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    std::vector<float> positions(static_cast<size_t>(ctx.vertexBufferSize()) * 3);
    SkinningOutput out;
    out.positions = positions.data();
    CrowdFrame frame;
    frame.dt = 1.0f / 60.0f;
    uint32_t gpu_extrapolated = 0;
    for (int f = 0; f < 40; ++f) {
        REQUIRE(ctx.beginFrame(frame) == Result::Ok);
        REQUIRE(ctx.updateRange(0, ctx.slotCount(), scratch.data(), scratch.size()) == Result::Ok);
        CharacterLod a, b;
        REQUIRE(ctx.characterLod(gpu, &a) == Result::Ok);
        REQUIRE(ctx.characterLod(cpu, &b) == Result::Ok);
        CHECK_FALSE(b.extrapolated);  // the CPU host skins it whenever it is updated: always frozen
        if (b.updated) REQUIRE(ctx.skin(cpu, scratch.data(), scratch.size(), out, ctx.vertexBufferSize()) == Result::Ok);
        gpu_extrapolated += a.extrapolated ? 1 : 0;
        if (a.extrapolated && f > 30) {  // a host that skins an extrapolated palette once: re-posed next frame
            REQUIRE(ctx.skin(gpu, scratch.data(), scratch.size(), out, ctx.vertexBufferSize()) == Result::Ok);
            REQUIRE(ctx.beginFrame(frame) == Result::Ok);
            REQUIRE(ctx.updateRange(0, ctx.slotCount(), scratch.data(), scratch.size()) == Result::Ok);
            REQUIRE(ctx.characterLod(gpu, &a) == Result::Ok);
            CHECK(a.updated);
            CHECK_FALSE(a.extrapolated);
            break;
        }
    }
    CHECK(gpu_extrapolated > 0);
}

TEST_CASE("an unknown pose hold is refused, naming it", "[screen_error][hold]") {
    CrowdContextOptions options;
    options.pose_hold = static_cast<PoseHold>(7);
    test::CapturedLog log;
    CHECK(CrowdContext::checkOptions(options, log.logger()) == Result::InvalidArgument);
    CHECK(log.contains("unknown pose hold 7"));
}

// The host contract: a host that fetches a character's palette only when `updated` is set always
// holds the palette the context shows. An extrapolated hold that falls back to the frozen pose
// (its allowance grew as the camera moved) changes the palette too (found in review: it was
// reported as not updated, and the host kept an extrapolated palette nothing bounded).
TEST_CASE("a host that fetches the palette only when updated holds what the context shows", "[screen_error][hold]") {
    const CharacterType& type = test::cesiumCrowd().crowd;
    CrowdContext ctx;
    createExtrapolated(ctx, 32);
    std::vector<CharacterId> ids;
    for (uint32_t i = 0; i < 32; ++i) {
        CharacterDesc d;
        d.position = Vec3(3.0f * static_cast<float>(i % 8), 0.0f, 5.0f + 4.0f * static_cast<float>(i));
        d.time = 0.173f * static_cast<float>(i);
        CharacterId id = kNoCharacter;
        REQUIRE(ctx.spawn(d, &id) == Result::Ok);
        ids.push_back(id);
    }
    const size_t joints = type.jointCount();
    std::vector<Mat4> host(ids.size() * joints);
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    CrowdFrame frame;
    frame.dt = 1.0f / 60.0f;
    uint32_t stale = 0, extrapolated = 0, fetched = 0;
    for (uint32_t f = 0; f < 800; ++f) {
        frame.camera.eye = Vec3(0.0f, 1.5f, -static_cast<float>(f));  // walking away 1 m a frame: allowances grow
        REQUIRE(ctx.beginFrame(frame) == Result::Ok);
        REQUIRE(ctx.updateRange(0, ctx.slotCount(), scratch.data(), scratch.size()) == Result::Ok);
        for (size_t i = 0; i < ids.size(); ++i) {
            CharacterLod l;
            REQUIRE(ctx.characterLod(ids[i], &l) == Result::Ok);
            const Mat4* palette = nullptr;
            REQUIRE(ctx.palette(ids[i], &palette) == Result::Ok);
            extrapolated += l.extrapolated ? 1 : 0;
            if (l.updated || f == 0) {
                std::copy(palette, palette + joints, host.begin() + static_cast<std::ptrdiff_t>(i * joints));
                ++fetched;
            } else if (std::memcmp(palette, &host[i * joints], joints * sizeof(Mat4)) != 0) {
                ++stale;
            }
        }
    }
    INFO(extrapolated << " extrapolated frames, " << fetched << " fetches");
    CHECK(extrapolated > 0);
    CHECK(stale == 0);
}
