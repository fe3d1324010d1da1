// Random pool churn, camera moves, desc changes and budgets against the crowd's invariants:
// live ids answer and dead ones do not, totals add up, every index refers to a vertex the
// character's level uses, palettes stay finite, levels stay in range.
#include <random>
#include <set>

#include "crowd_test_util.hpp"

using namespace mlod;

TEST_CASE("crowd keeps its invariants under random churn", "[control]") {
    const auto& fx = test::cesiumCrowd();
    for (CrowdMeshMode mode : {CrowdMeshMode::SharedLevels, CrowdMeshMode::Incremental}) {
        CrowdContextOptions o;
        o.max_characters = 24;
        o.mesh_mode = mode;
        CrowdContext ctx;
        REQUIRE(ctx.create(fx.crowd, o, Logger{}) == Result::Ok);
        std::mt19937 rng(1234u + static_cast<unsigned>(mode));
        std::uniform_real_distribution<float> coord(-120.0f, 120.0f);
        std::vector<CharacterId> live, dead;
        std::vector<unsigned char> scratch(ctx.scratchBytes());
        std::vector<uint32_t> indices(3 * fx.crowd.mesh().source_triangle_count);
        std::vector<float> positions(3 * ctx.vertexBufferSize());
        for (int step = 0; step < 200; ++step) {
            const unsigned action = rng() % 10;
            if (action < 3 && live.size() < o.max_characters) {
                CharacterDesc d;
                d.position = Vec3(coord(rng), 0.0f, coord(rng));
                d.time = static_cast<float>(rng() % 100) * 0.01f;
                d.bias = static_cast<float>(static_cast<int>(rng() % 5) - 2);
                d.view_dependent = rng() % 2 == 0;
                d.loop = rng() % 4 != 0;
                CharacterId id = kNoCharacter;
                REQUIRE(ctx.spawn(d, &id) == Result::Ok);
                live.push_back(id);
            } else if (action < 5 && !live.empty()) {
                const size_t k = rng() % live.size();
                REQUIRE(ctx.despawn(live[k]) == Result::Ok);
                dead.push_back(live[k]);
                live.erase(live.begin() + static_cast<std::ptrdiff_t>(k));
            } else if (action < 6 && !live.empty()) {
                CharacterDesc d;
                REQUIRE(ctx.character(live[rng() % live.size()], &d) == Result::Ok);
                d.position = Vec3(coord(rng), 0.0f, coord(rng));
                d.speed = 0.5f + static_cast<float>(rng() % 3);
                REQUIRE(ctx.setCharacter(live[rng() % live.size()], d) == Result::Ok);
            }
            CrowdFrame f;
            f.camera.eye = Vec3(coord(rng), 1.7f, coord(rng));
            f.dt = static_cast<float>(rng() % 5) / 60.0f;
            if (rng() % 3 == 0) {
                f.budget = static_cast<CrowdBudget>(1 + rng() % 3);
                f.budget_limit = rng() % 60000;
            }
            REQUIRE(ctx.beginFrame(f) == Result::Ok);
            const uint32_t split = rng() % (ctx.slotCount() + 1);
            REQUIRE(ctx.updateRange(0, split, scratch.data(), scratch.size()) == Result::Ok);
            REQUIRE(ctx.updateRange(split, ctx.slotCount() - split, scratch.data(), scratch.size()) == Result::Ok);

            REQUIRE(ctx.liveCount() == live.size());
            const CrowdStats st = ctx.stats();
            REQUIRE(st.characters == live.size());
            uint64_t triangles = 0;
            for (CharacterId id : live) {
                CharacterLod lod;
                REQUIRE(ctx.characterLod(id, &lod) == Result::Ok);
                for (uint32_t l = 0; l < kLodLayerCount; ++l) REQUIRE(lod.level[l] < ctx.levelCount(LodLayer(l)));
                triangles += lod.triangles;
                size_t n = 0;
                REQUIRE(ctx.writeIndices(id, indices.data(), indices.size(), &n) == Result::Ok);
                REQUIRE(n == 3ull * lod.triangles);
                std::set<uint32_t> used(indices.begin(), indices.begin() + static_cast<std::ptrdiff_t>(n));
                REQUIRE(used.size() == lod.vertices);
                REQUIRE(*used.rbegin() < ctx.vertexBufferSize());
                const Mat4* p = nullptr;
                REQUIRE(ctx.palette(id, &p) == Result::Ok);
                for (uint32_t j = 0; j < ctx.jointCount(); ++j)
                    for (int c = 0; c < 4; ++c) REQUIRE(std::isfinite(p[j][c][0] + p[j][c][1] + p[j][c][2] + p[j][c][3]));
            }
            REQUIRE(st.triangles == triangles);
            for (CharacterId id : dead) {
                CharacterLod lod;
                REQUIRE(ctx.characterLod(id, &lod) == Result::InvalidHandle);
            }
        }
        // Skinning the survivors writes finite positions at every used vertex.
        for (CharacterId id : live) {
            SkinningOutput out;
            out.positions = positions.data();
            REQUIRE(ctx.skin(id, scratch.data(), scratch.size(), out, ctx.vertexBufferSize()) == Result::Ok);
        }
        for (float v : positions) REQUIRE(std::isfinite(v));
    }
}
