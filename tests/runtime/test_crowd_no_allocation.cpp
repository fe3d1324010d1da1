// A crowd in steady state allocates nothing: 1000 frames with a moving camera (LoD
// changes on every layer), budgets, index and skinning outputs, in both mesh modes. This
// binary replaces the global operator new with a counting one (test-only global state);
// under AddressSanitizer the sanitizer owns operator new, so the file compiles to nothing
// there (test_crowd_context.cpp counts the context's own memory resource in every build).
#include <catch2/catch.hpp>

#include "support/address_sanitizer.hpp"
#if !MLOD_TEST_UNDER_ASAN

#include "support/counting_operator_new.hpp"
#include <vector>

#include "crowd_test_util.hpp"

using namespace mlod;

TEST_CASE("crowd frames allocate nothing over 1000 steady-state frames", "[control]") {
    const auto& fx = test::cesiumCrowd();
    for (CrowdMeshMode mode : {CrowdMeshMode::SharedLevels, CrowdMeshMode::Incremental}) {
        CrowdContextOptions o;
        o.max_characters = 50;
        o.mesh_mode = mode;
        CrowdContext ctx;
        REQUIRE(ctx.create(fx.crowd, o, Logger{}) == Result::Ok);
        std::vector<CharacterId> ids = test::spawnRow(ctx, 50, 4.0f);
        std::vector<unsigned char> scratch(ctx.scratchBytes());
        std::vector<float> positions(3 * ctx.vertexBufferSize()), normals(positions.size());
        std::vector<uint16_t> indices(3 * fx.crowd.mesh().totalTriangleCount());
        SkinningOutput out;
        out.positions = positions.data();
        out.normals = normals.data();
        std::vector<uint32_t> histogram(256);
        int failures = 0;
        uint64_t triangles = 0;
        const long before = g_allocations.load();
        for (int frame = 0; frame < 1000; ++frame) {
            CrowdFrame f;
            f.camera.eye = Vec3(static_cast<float>(frame % 250) - 20.0f, 1.7f, 2.0f);
            f.dt = 1.0f / 60.0f;
            if (frame % 4 == 1) {
                f.budget = CrowdBudget::SkinnedVertices;
                f.budget_limit = 50ull * 1500;
            }
            failures += !ok(ctx.beginFrame(f));
            failures += !ok(ctx.updateRange(0, 25, scratch.data(), scratch.size()));
            failures += !ok(ctx.updateRange(25, 25, scratch.data(), scratch.size()));
            const CharacterId id = ids[static_cast<size_t>(frame) % ids.size()];
            size_t written = 0;
            failures += !ok(ctx.writeIndices(id, indices.data(), indices.size(), &written));
            failures += !ok(ctx.skin(id, scratch.data(), scratch.size(), out, ctx.vertexBufferSize()));
            triangles += ctx.stats().triangles;
            ctx.levelHistogram(LodLayer::Motion, histogram.data());
            if (frame % 100 == 0) {
                failures += !ok(ctx.despawn(id));
                CharacterDesc d;
                d.position = Vec3(static_cast<float>(frame % 90), 0.0f, 0.0f);
                failures += !ok(ctx.spawn(d, &ids[static_cast<size_t>(frame) % ids.size()]));
            }
        }
        const long during = g_allocations.load() - before;
        CHECK(failures == 0);
        CHECK(during == 0);
        CHECK(triangles > 0);
    }
}

#endif  // !MLOD_TEST_UNDER_ASAN
