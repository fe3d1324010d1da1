// The crowd context: pool ids, the controller across layers, palettes against the
// reference pose, budgets, bad input.
#include <cstring>
#include <memory_resource>

#include "crowd_test_util.hpp"
#include "mlod/core/bits.hpp"
#include "mlod/core/pose.hpp"

using namespace mlod;
using test::cesiumCrowd;

namespace {

CrowdContextOptions smallOptions(uint32_t max_characters = 16) {
    CrowdContextOptions o;
    o.max_characters = max_characters;
    o.metric = LodMetric::Distance;  // these tests check the distance ranges (screen error: test_screen_error.cpp)
    return o;
}

CrowdFrame frameAt(Vec3 eye, float dt = 1.0f / 60.0f) {
    CrowdFrame f;
    f.camera.eye = eye;
    f.dt = dt;
    return f;
}

}  // namespace

TEST_CASE("crowd ids carry a generation: stale, forged and foreign ids are refused", "[control]") {
    const auto& fx = cesiumCrowd();
    test::CapturedLog log;
    CrowdContext ctx;
    REQUIRE(ctx.create(fx.crowd, smallOptions(4), log.logger()) == Result::Ok);
    CharacterId a = kNoCharacter, b = kNoCharacter;
    REQUIRE(ctx.spawn(CharacterDesc{}, &a) == Result::Ok);
    REQUIRE(ctx.despawn(a) == Result::Ok);
    REQUIRE(ctx.spawn(CharacterDesc{}, &b) == Result::Ok);
    CHECK((a & 0xFFFFFFFFu) == (b & 0xFFFFFFFFu));  // the slot is reused...
    CHECK(a != b);                                   // ...under a new generation
    CharacterLod lod;
    CHECK(ctx.characterLod(a, &lod) == Result::InvalidHandle);
    CHECK(log.contains("stale"));
    CHECK(ctx.despawn(a) == Result::InvalidHandle);
    CHECK(ctx.characterLod(kNoCharacter, &lod) == Result::InvalidHandle);
    CHECK(ctx.characterLod(b + 1, &lod) == Result::InvalidHandle);                       // a free slot
    CHECK(ctx.characterLod((b & ~0xFFFFFFFFull) | 1000u, &lod) == Result::InvalidHandle);  // beyond the pool
    CHECK(ctx.characterLod(b + (1ull << 32), &lod) == Result::InvalidHandle);           // future generation
    CHECK(ctx.characterLod(b, &lod) == Result::Ok);

    CrowdContext other;
    REQUIRE(other.create(fx.crowd, smallOptions(4), log.logger()) == Result::Ok);
    CharacterId c = kNoCharacter;
    REQUIRE(other.spawn(CharacterDesc{}, &c) == Result::Ok);
    CHECK(ctx.despawn(c + (5ull << 32)) == Result::InvalidHandle);
}

TEST_CASE("crowd pool: fills up, refuses more, and frees slots for reuse", "[control]") {
    const auto& fx = cesiumCrowd();
    test::CapturedLog log;
    CrowdContext ctx;
    REQUIRE(ctx.create(fx.crowd, smallOptions(3), log.logger()) == Result::Ok);
    std::vector<CharacterId> ids = test::spawnRow(ctx, 3, 1.0f);
    CharacterId extra = kNoCharacter;
    CHECK(ctx.spawn(CharacterDesc{}, &extra) == Result::LimitExceeded);  // a code of its own (issue 14)
    CHECK(log.contains("pool is full"));
    CHECK(extra == kNoCharacter);
    REQUIRE(ctx.despawn(ids[1]) == Result::Ok);
    CHECK(ctx.liveCount() == 2);
    CHECK(ctx.spawn(CharacterDesc{}, &extra) == Result::Ok);
    CHECK((extra & 0xFFFFFFFFu) == 1u);
}

TEST_CASE("crowd at full detail reproduces the reference pose palette", "[control]") {
    const auto& fx = cesiumCrowd();
    CrowdContextOptions o = smallOptions(8);
    o.lod_layers = 0;  // every layer held at full detail
    CrowdContext ctx;
    REQUIRE(ctx.create(fx.crowd, o, Logger{}) == Result::Ok);
    std::vector<CharacterId> ids = test::spawnRow(ctx, 8, 30.0f);
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    const Skeleton& sk = fx.asset.skeleton;
    const uint32_t nj = sk.jointCount();
    std::vector<Transform> locals(nj);
    std::vector<Mat4> model(nj), reference(nj);
    for (int frame = 0; frame < 20; ++frame) {
        test::runFrame(ctx, frameAt(Vec3(0.0f), 0.05f), scratch);
        for (CharacterId id : ids) {
            CharacterDesc d;
            REQUIRE(ctx.character(id, &d) == Result::Ok);
            sampleClip(fx.asset.clips[d.clip], nj, d.time, true, locals.data());
            localToModel(sk, locals.data(), model.data());
            skinningPalette(sk, model.data(), reference.data());
            const Mat4* palette = nullptr;
            REQUIRE(ctx.palette(id, &palette) == Result::Ok);
            CharacterLod lod;
            REQUIRE(ctx.characterLod(id, &lod) == Result::Ok);
            CHECK(lod.kept_joints == nj);
            CHECK(lod.triangles == fx.crowd.mesh().source_triangle_count);
            for (uint32_t j = 0; j < nj; ++j)
                for (int c = 0; c < 4; ++c)
                    for (int r = 0; r < 4; ++r) REQUIRE(palette[j][c][r] == Approx(reference[j][c][r]).margin(1e-4));
        }
    }
}

TEST_CASE("crowd LoD is monotone in distance on every layer", "[control]") {
    const auto& fx = cesiumCrowd();
    CrowdContextOptions o = smallOptions(64);
    o.hysteresis = 0.0f;
    CrowdContext ctx;
    REQUIRE(ctx.create(fx.crowd, o, Logger{}) == Result::Ok);
    std::vector<CharacterId> ids = test::spawnRow(ctx, 64, 2.0f);
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    test::runFrame(ctx, frameAt(Vec3(0.0f)), scratch);
    CharacterLod prev;
    REQUIRE(ctx.characterLod(ids[0], &prev) == Result::Ok);
    CHECK(prev.level[0] == 0);
    CHECK(prev.triangles == fx.crowd.mesh().source_triangle_count);
    for (size_t i = 1; i < ids.size(); ++i) {
        CharacterLod cur;
        REQUIRE(ctx.characterLod(ids[i], &cur) == Result::Ok);
        for (uint32_t l = 0; l < kLodLayerCount; ++l) {
            CHECK(cur.level[l] >= prev.level[l]);
            CHECK(cur.alpha[l] >= prev.alpha[l]);
        }
        CHECK(cur.kept_joints <= prev.kept_joints);
        CHECK(cur.triangles <= prev.triangles);
        CHECK(cur.motion_keys <= prev.motion_keys);
        prev = cur;
    }
    // The far end reaches every layer's coarsest level and really reduces.
    for (uint32_t l = 0; l < kLodLayerCount; ++l) CHECK(prev.level[l] == ctx.levelCount(static_cast<LodLayer>(l)) - 1);
    CHECK(prev.kept_joints < fx.asset.skeleton.jointCount());
    CHECK(prev.triangles < fx.crowd.mesh().source_triangle_count / 2);
    CHECK(prev.motion_keys < fx.asset.clips[0].key_count);
    std::vector<uint32_t> histogram(ctx.levelCount(LodLayer::Mesh));
    ctx.levelHistogram(LodLayer::Mesh, histogram.data());
    uint32_t total = 0;
    for (uint32_t c : histogram) total += c;
    CHECK(total == 64);
}

TEST_CASE("crowd hysteresis keeps a character on a level boundary from flickering", "[control]") {
    const auto& fx = cesiumCrowd();
    CrowdContextOptions o = smallOptions(1);
    // Mesh range [5, 80] with n levels: the boundary between levels 0 and 1 at alpha 1 / n; a
    // margin of 0.02 alpha (1.5 m) covers the metre of jitter below.
    const uint32_t n = fx.crowd.levelCount(static_cast<uint32_t>(LodLayer::Mesh));
    REQUIRE(n >= 2);
    o.hysteresis = 0.02f;
    CrowdContext ctx;
    REQUIRE(ctx.create(fx.crowd, o, Logger{}) == Result::Ok);
    const float boundary = 5.0f + 75.0f / static_cast<float>(n);
    CharacterDesc d;
    d.position = Vec3(boundary + 0.5f, 0.0f, 0.0f);
    CharacterId id = kNoCharacter;
    REQUIRE(ctx.spawn(d, &id) == Result::Ok);
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    test::runFrame(ctx, frameAt(Vec3(0.0f)), scratch);
    CharacterLod lod;
    REQUIRE(ctx.characterLod(id, &lod) == Result::Ok);
    const uint8_t start = lod.level[1];
    CHECK(start == 1);
    for (int i = 0; i < 10; ++i) {  // jitter by a metre around the boundary
        d.position.x = boundary + ((i % 2) ? 0.5f : -0.5f);
        REQUIRE(ctx.setCharacter(id, d) == Result::Ok);
        test::runFrame(ctx, frameAt(Vec3(0.0f)), scratch);
        REQUIRE(ctx.characterLod(id, &lod) == Result::Ok);
        CHECK(lod.level[1] == start);
    }
    d.position.x = 5.0f;  // well inside level 0
    REQUIRE(ctx.setCharacter(id, d) == Result::Ok);
    test::runFrame(ctx, frameAt(Vec3(0.0f)), scratch);
    REQUIRE(ctx.characterLod(id, &lod) == Result::Ok);
    CHECK(lod.level[1] == 0);
}

TEST_CASE("crowd budget keeps the crowd's triangles within the limit, nearest first", "[control]") {
    const auto& fx = cesiumCrowd();
    CrowdContext ctx;
    REQUIRE(ctx.create(fx.crowd, smallOptions(32), Logger{}) == Result::Ok);
    std::vector<CharacterId> ids = test::spawnRow(ctx, 32, 0.1f);  // all within d_near: full detail
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    CrowdFrame f = frameAt(Vec3(0.0f));
    test::runFrame(ctx, f, scratch);
    const uint64_t full = ctx.stats().triangles;
    CHECK(full == 32ull * fx.crowd.mesh().source_triangle_count);
    f.budget = CrowdBudget::Triangles;
    f.budget_limit = full / 2;
    test::runFrame(ctx, f, scratch);
    CrowdStats st = ctx.stats();
    CHECK(st.budget_feasible);
    CHECK(st.triangles <= f.budget_limit);
    CHECK(st.budget_demoted > 0);
    CharacterLod nearest, farthest;
    REQUIRE(ctx.characterLod(ids.front(), &nearest) == Result::Ok);
    REQUIRE(ctx.characterLod(ids.back(), &farthest) == Result::Ok);
    CHECK(nearest.triangles >= farthest.triangles);
    f.budget_limit = 10;  // below even the coarsest crowd
    test::runFrame(ctx, f, scratch);
    st = ctx.stats();
    CHECK_FALSE(st.budget_feasible);
    CHECK(st.triangles == 32ull * fx.crowd.sharedLevels().levelTriangleCount(ctx.levelCount(LodLayer::Mesh) - 1));
    f.budget = CrowdBudget::Joints;
    f.budget_limit = 32ull * fx.asset.skeleton.jointCount() * 3 / 4;
    test::runFrame(ctx, f, scratch);
    CHECK(ctx.stats().joints <= f.budget_limit);
}

TEST_CASE("crowd per-character state: within 512 bytes with shared levels, 40 KB in incremental mode", "[control]") {
    const auto& fx = cesiumCrowd();
    CrowdContext shared, incremental;
    REQUIRE(shared.create(fx.crowd, smallOptions(2), Logger{}) == Result::Ok);
    CrowdContextOptions o = smallOptions(2);
    o.mesh_mode = CrowdMeshMode::Incremental;
    REQUIRE(incremental.create(fx.crowd, o, Logger{}) == Result::Ok);
    CHECK(shared.stateBytesPerCharacter() <= 512);
    // The extrapolated hold adds two palettes: the last posed one and its velocity.
    CrowdContextOptions x = smallOptions(2);
    x.metric = LodMetric::ScreenError;
    x.pose_hold = PoseHold::Extrapolated;
    CrowdContext extrapolated;
    REQUIRE(extrapolated.create(fx.crowd, x, Logger{}) == Result::Ok);
    CHECK(extrapolated.stateBytesPerCharacter() ==
          shared.stateBytesPerCharacter() + 2 * shared.paletteBytesPerCharacter());
    CHECK(shared.paletteBytesPerCharacter() == fx.asset.skeleton.jointCount() * sizeof(Mat4));
    // Incremental (issue 13): one bit per record, per triangle of any level and per vertex
    // of the build's buffer (docs/mesh_lod.md, "Per-character state"), besides the slot.
    // Measured 3,816 bytes for CesiumMan (was 238,832 with per-triangle and per-vertex lists).
    const MeshLod& lod = fx.crowd.mesh();
    const size_t bits = bitWords(lod.recordCount()) + bitWords(lod.totalTriangleCount()) + bitWords(lod.vertexCount());
    CHECK(incremental.stateBytesPerCharacter() ==
          shared.stateBytesPerCharacter() + sizeof(MeshLodState) + bits * sizeof(uint64_t));
    CHECK(incremental.stateBytesPerCharacter() <= 40 * 1024);
}

TEST_CASE("crowd context allocates nothing after create, through its memory resource", "[control]") {
    struct Counting : std::pmr::memory_resource {
        long allocations = 0;
        void* do_allocate(size_t bytes, size_t align) override {
            ++allocations;
            return std::pmr::new_delete_resource()->allocate(bytes, align);
        }
        void do_deallocate(void* p, size_t bytes, size_t align) override {
            std::pmr::new_delete_resource()->deallocate(p, bytes, align);
        }
        bool do_is_equal(const std::pmr::memory_resource& o) const noexcept override { return this == &o; }
    };
    const auto& fx = cesiumCrowd();
    for (CrowdMeshMode mode : {CrowdMeshMode::SharedLevels, CrowdMeshMode::Incremental}) {
        Counting counting;
        CrowdContext ctx(&counting);
        CrowdContextOptions o = smallOptions(40);
        o.mesh_mode = mode;
        REQUIRE(ctx.create(fx.crowd, o, Logger{}) == Result::Ok);
        const long after_create = counting.allocations;
        CHECK(after_create > 0);
        std::vector<CharacterId> ids = test::spawnRow(ctx, 40, 5.0f);
        std::vector<unsigned char> scratch(ctx.scratchBytes());
        std::vector<float> positions(3 * ctx.vertexBufferSize()), normals(positions.size());
        std::vector<uint32_t> indices(3 * fx.crowd.mesh().totalTriangleCount());
        SkinningOutput out;
        out.positions = positions.data();
        out.normals = normals.data();
        for (int frame = 0; frame < 1000; ++frame) {
            CrowdFrame f = frameAt(Vec3(2.0f * static_cast<float>(frame % 200), 1.7f, 3.0f));
            if (frame % 3 == 0) {
                f.budget = CrowdBudget::Triangles;
                f.budget_limit = 40ull * 2000;
            }
            test::runFrame(ctx, f, scratch);
            CharacterId id = ids[static_cast<size_t>(frame) % ids.size()];
            size_t written = 0;
            REQUIRE(ctx.writeIndices(id, indices.data(), indices.size(), &written) == Result::Ok);
            REQUIRE(ctx.skin(id, scratch.data(), scratch.size(), out, ctx.vertexBufferSize()) == Result::Ok);
            if (frame % 50 == 0) {  // churn the pool too
                REQUIRE(ctx.despawn(id) == Result::Ok);
                CharacterDesc d;
                d.position = Vec3(static_cast<float>(frame % 97), 0.0f, 1.0f);
                d.view_dependent = (frame % 100) == 0;
                REQUIRE(ctx.spawn(d, &ids[static_cast<size_t>(frame) % ids.size()]) == Result::Ok);
            }
        }
        CHECK(counting.allocations == after_create);
    }
}

TEST_CASE("crowd bad input gets a clear error and changes nothing", "[control]") {
    const auto& fx = cesiumCrowd();
    test::CapturedLog log;
    CrowdContext ctx;
    CrowdContextOptions o = smallOptions(0);
    CHECK(ctx.create(fx.crowd, o, log.logger()) == Result::InvalidArgument);
    CHECK(log.contains("max_characters"));
    o = smallOptions(4);
    o.range[1] = LodRange{10.0f, 5.0f};
    CHECK(ctx.create(fx.crowd, o, log.logger()) == Result::InvalidArgument);
    o = smallOptions(4);
    o.lod_layers = 8;
    CHECK(ctx.create(fx.crowd, o, log.logger()) == Result::InvalidArgument);
    o = smallOptions(4);
    o.mesh_mode = static_cast<CrowdMeshMode>(7);
    CHECK(ctx.create(fx.crowd, o, log.logger()) == Result::InvalidArgument);
    CharacterId id = kNoCharacter;
    CHECK(ctx.spawn(CharacterDesc{}, &id) == Result::InvalidHandle);  // never created
    std::vector<unsigned char> scratch(4096);
    CHECK(ctx.beginFrame(frameAt(Vec3(0.0f))) == Result::InvalidHandle);

    REQUIRE(ctx.create(fx.crowd, smallOptions(4), log.logger()) == Result::Ok);
    CharacterDesc d;
    d.clip = 99;
    CHECK(ctx.spawn(d, &id) == Result::InvalidArgument);
    CHECK(log.contains("clip 99"));
    d = CharacterDesc{};
    d.time = std::nanf("");
    CHECK(ctx.spawn(d, &id) == Result::InvalidArgument);
    d = CharacterDesc{};
    d.radius = -1.0f;  // 0 is valid: the type's bounding radius
    CHECK(ctx.spawn(d, &id) == Result::InvalidArgument);
    CHECK(log.contains("radius"));
    d = CharacterDesc{};
    d.bias = 40.0f;
    CHECK(ctx.spawn(d, &id) == Result::InvalidArgument);
    CHECK(ctx.spawn(CharacterDesc{}, nullptr) == Result::InvalidArgument);
    CHECK(ctx.liveCount() == 0);
    REQUIRE(ctx.spawn(CharacterDesc{}, &id) == Result::Ok);
    d = CharacterDesc{};
    d.speed = INFINITY;
    CHECK(ctx.setCharacter(id, d) == Result::InvalidArgument);

    CrowdFrame f = frameAt(Vec3(0.0f), -1.0f);
    CHECK(ctx.beginFrame(f) == Result::InvalidArgument);
    f = frameAt(Vec3(std::nanf(""), 0.0f, 0.0f));
    CHECK(ctx.beginFrame(f) == Result::InvalidArgument);
    f = frameAt(Vec3(0.0f));
    f.budget = static_cast<CrowdBudget>(9);
    CHECK(ctx.beginFrame(f) == Result::InvalidArgument);
    REQUIRE(ctx.beginFrame(frameAt(Vec3(0.0f))) == Result::Ok);
    CHECK(ctx.updateRange(3, 2, scratch.data(), scratch.size()) == Result::InvalidArgument);
    CHECK(ctx.updateRange(0xFFFFFFFFu, 2, scratch.data(), scratch.size()) == Result::InvalidArgument);
    CHECK(ctx.updateRange(0, 4, scratch.data(), ctx.scratchBytes() - 1) == Result::InvalidArgument);
    CHECK(ctx.updateRange(0, 4, nullptr, 0) == Result::InvalidArgument);
    std::vector<float> positions(3 * ctx.vertexBufferSize());
    SkinningOutput out;
    out.positions = positions.data();
    CHECK(ctx.skin(id, scratch.data(), scratch.size(), out, ctx.vertexBufferSize() - 1) == Result::InvalidArgument);
    std::vector<uint32_t> indices(3);
    size_t written = 0;
    CHECK(ctx.writeIndices(id, indices.data(), indices.size(), &written) == Result::InvalidArgument);
    CHECK(log.contains("capacity"));
}

TEST_CASE("crowd update-rate LoD re-poses far characters every few frames, staggered", "[control]") {
    const auto& fx = cesiumCrowd();
    CrowdContextOptions o = smallOptions(8);
    CrowdContext ctx;
    REQUIRE(ctx.create(fx.crowd, o, Logger{}) == Result::Ok);
    std::vector<CharacterId> near_ids = test::spawnRow(ctx, 4, 0.5f, 1.0f);     // within every d_near
    std::vector<CharacterId> far_ids = test::spawnRow(ctx, 4, 1.0f, 150.0f);    // past every d_far
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    test::runFrame(ctx, frameAt(Vec3(0.0f)), scratch);  // first frame: everyone is posed
    CHECK(ctx.stats().updated == 8);
    std::vector<int> far_updates(4, 0);
    for (int frame = 0; frame < 12; ++frame) {
        std::vector<Mat4> before(ctx.jointCount());
        const Mat4* p = nullptr;
        REQUIRE(ctx.palette(far_ids[0], &p) == Result::Ok);
        std::copy(p, p + ctx.jointCount(), before.begin());
        test::runFrame(ctx, frameAt(Vec3(0.0f)), scratch);
        CharacterLod lod;
        for (CharacterId id : near_ids) {
            REQUIRE(ctx.characterLod(id, &lod) == Result::Ok);
            CHECK(lod.updated);
            CHECK(lod.update_interval == 1);
        }
        for (size_t i = 0; i < far_ids.size(); ++i) {
            REQUIRE(ctx.characterLod(far_ids[i], &lod) == Result::Ok);
            CHECK(lod.update_interval == o.max_update_interval);
            far_updates[i] += lod.updated ? 1 : 0;
            if (i == 0 && !lod.updated) {  // a skipped frame keeps the palette bit for bit
                REQUIRE(ctx.palette(far_ids[0], &p) == Result::Ok);
                CHECK(std::memcmp(before.data(), p, before.size() * sizeof(Mat4)) == 0);
            }
        }
        CHECK(ctx.stats().updated == 4 + 1);  // the near four, and one far character per frame (staggered)
    }
    for (int n : far_updates) CHECK(n == 12 / 4);
    // A changed desc re-poses at once.
    CharacterDesc d;
    REQUIRE(ctx.character(far_ids[1], &d) == Result::Ok);
    d.time += 0.5f;
    REQUIRE(ctx.setCharacter(far_ids[1], d) == Result::Ok);
    test::runFrame(ctx, frameAt(Vec3(0.0f)), scratch);
    CharacterLod lod;
    REQUIRE(ctx.characterLod(far_ids[1], &lod) == Result::Ok);
    CHECK(lod.updated);
}

TEST_CASE("crowd budgets survive absurd distances and hold in incremental mode", "[control]") {
    const auto& fx = cesiumCrowd();
    for (CrowdMeshMode mode : {CrowdMeshMode::SharedLevels, CrowdMeshMode::Incremental}) {
        CrowdContextOptions o = smallOptions(40);
        o.mesh_mode = mode;
        CrowdContext ctx;
        REQUIRE(ctx.create(fx.crowd, o, Logger{}) == Result::Ok);
        std::vector<CharacterId> ids = test::spawnRow(ctx, 39, 2.5f);
        CharacterDesc far;
        far.position = Vec3(1e20f, 0.0f, 0.0f);  // finite, but its squared distance overflows
        far.bias = 16.0f;
        CharacterId far_id = kNoCharacter;
        REQUIRE(ctx.spawn(far, &far_id) == Result::Ok);
        std::vector<unsigned char> scratch(ctx.scratchBytes());
        CrowdFrame f = frameAt(Vec3(0.0f));
        test::runFrame(ctx, f, scratch);
        const uint64_t unbudgeted = ctx.stats().triangles;
        f.budget = CrowdBudget::Triangles;
        f.budget_limit = unbudgeted * 3 / 4;
        for (int i = 0; i < 3; ++i) test::runFrame(ctx, f, scratch);
        const CrowdStats st = ctx.stats();
        CHECK(st.budget_feasible);
        CHECK(st.triangles <= f.budget_limit);  // incremental mode included: never finer than charged
        CharacterLod lod;
        REQUIRE(ctx.characterLod(far_id, &lod) == Result::Ok);
        for (uint32_t l = 0; l < kLodLayerCount; ++l) CHECK(lod.level[l] == ctx.levelCount(LodLayer(l)) - 1);
        f.budget = CrowdBudget::Joints;
        f.budget_limit = 40ull * fx.asset.skeleton.jointCount() / 2;
        test::runFrame(ctx, f, scratch);
        CHECK(ctx.stats().characters == 40);
    }
}

TEST_CASE("crowd outputs before the first update, clip changes and moves", "[control]") {
    const auto& fx = cesiumCrowd();
    CrowdContext ctx;
    REQUIRE(ctx.create(fx.crowd, smallOptions(2), Logger{}) == Result::Ok);
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    CharacterDesc d;
    d.position = Vec3(150.0f, 0.0f, 0.0f);  // far: re-posed every 4th frame
    CharacterId a = kNoCharacter;
    REQUIRE(ctx.spawn(d, &a) == Result::Ok);
    for (int i = 0; i < 3; ++i) test::runFrame(ctx, frameAt(Vec3(0.0f)), scratch);
    REQUIRE(ctx.despawn(a) == Result::Ok);
    CharacterId b = kNoCharacter;
    REQUIRE(ctx.spawn(d, &b) == Result::Ok);  // same slot: its palette is the bind pose, not a's
    const Mat4* p = nullptr;
    REQUIRE(ctx.palette(b, &p) == Result::Ok);
    for (uint32_t j = 0; j < ctx.jointCount(); ++j) CHECK(p[j] == Mat4(1.0f));
    // A move alone waits for the character's turn; a time change re-poses at once.
    test::runFrame(ctx, frameAt(Vec3(0.0f)), scratch);
    int moved_updates = 0;
    for (int i = 0; i < 8; ++i) {
        REQUIRE(ctx.character(b, &d) == Result::Ok);
        d.position.z += 0.01f;
        REQUIRE(ctx.setCharacter(b, d) == Result::Ok);
        test::runFrame(ctx, frameAt(Vec3(0.0f)), scratch);
        CharacterLod lod;
        REQUIRE(ctx.characterLod(b, &lod) == Result::Ok);
        moved_updates += lod.updated ? 1 : 0;
    }
    CHECK(moved_updates == 2);
    REQUIRE(ctx.character(b, &d) == Result::Ok);
    d.time += 0.25f;
    REQUIRE(ctx.setCharacter(b, d) == Result::Ok);
    test::runFrame(ctx, frameAt(Vec3(0.0f)), scratch);
    CharacterLod lod;
    REQUIRE(ctx.characterLod(b, &lod) == Result::Ok);
    CHECK(lod.updated);
    d.speed = 5000.0f;
    CHECK(ctx.setCharacter(b, d) == Result::InvalidArgument);
    CharacterType unbuilt;
    CrowdContext other;
    test::CapturedLog log;
    CHECK(other.create(unbuilt, smallOptions(2), log.logger()) == Result::InvalidArgument);
    CHECK(log.contains("not built"));
}
