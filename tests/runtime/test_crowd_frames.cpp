// Crowd frames across threads and mesh modes: bit-identical whatever the split, SIMD
// skinning against the scalar reference, incremental mesh levels that undo exactly.
#include <algorithm>
#include <array>
#include <cstring>
#include <thread>

#include "crowd_test_util.hpp"
#include "mlod/core/pose.hpp"

using namespace mlod;
using test::cesiumCrowd;

namespace {

CrowdFrame frameAt(Vec3 eye, float dt = 1.0f / 30.0f) {
    CrowdFrame f;
    f.camera.eye = eye;
    f.dt = dt;
    return f;
}

// Spawns the same crowd on a grid: 1..~90 m from the camera path's start.
std::vector<CharacterId> spawnGrid(CrowdContext& ctx, uint32_t count) {
    std::vector<CharacterId> ids;
    for (uint32_t i = 0; i < count; ++i) {
        CharacterDesc d;
        d.position = Vec3(3.0f * static_cast<float>(i % 10), 0.0f, 9.0f * static_cast<float>(i / 10));
        d.time = 0.11f * static_cast<float>(i);
        d.speed = 0.8f + 0.01f * static_cast<float>(i % 40);
        d.yaw = 0.3f * static_cast<float>(i);
        d.view_dependent = (i % 3) == 0;
        CharacterId id = kNoCharacter;
        REQUIRE(ctx.spawn(d, &id) == Result::Ok);
        ids.push_back(id);
    }
    return ids;
}

struct Snapshot {
    std::vector<Mat4> palettes;
    std::vector<float> positions;
    std::vector<uint32_t> indices;
};

Snapshot snapshot(const CrowdContext& ctx, const std::vector<CharacterId>& ids, std::vector<unsigned char>& scratch) {
    Snapshot s;
    const uint32_t nv = ctx.vertexBufferSize();
    std::vector<float> positions(3 * static_cast<size_t>(nv)), normals(positions.size());
    std::vector<uint32_t> indices(3 * ctx.asset()->mesh().totalTriangleCount());
    for (CharacterId id : ids) {
        const Mat4* palette = nullptr;
        REQUIRE(ctx.palette(id, &palette) == Result::Ok);
        s.palettes.insert(s.palettes.end(), palette, palette + ctx.jointCount());
        std::fill(positions.begin(), positions.end(), 0.0f);
        SkinningOutput out;
        out.positions = positions.data();
        out.normals = normals.data();
        REQUIRE(ctx.skin(id, scratch.data(), scratch.size(), out, nv) == Result::Ok);
        s.positions.insert(s.positions.end(), positions.begin(), positions.end());
        size_t written = 0;
        REQUIRE(ctx.writeIndices(id, indices.data(), indices.size(), &written) == Result::Ok);
        s.indices.insert(s.indices.end(), indices.begin(), indices.begin() + static_cast<std::ptrdiff_t>(written));
    }
    return s;
}

}  // namespace

TEST_CASE("crowd updates split over two threads are bit-identical to one thread", "[control][threads]") {
    const auto& fx = cesiumCrowd();
    for (CrowdMeshMode mode : {CrowdMeshMode::SharedLevels, CrowdMeshMode::Incremental}) {
        CrowdContextOptions o;
        o.max_characters = 60;
        o.mesh_mode = mode;
        CrowdContext one, two;
        REQUIRE(one.create(fx.crowd, o, Logger{}) == Result::Ok);
        REQUIRE(two.create(fx.crowd, o, Logger{}) == Result::Ok);
        std::vector<CharacterId> ids = spawnGrid(one, 60);
        REQUIRE(spawnGrid(two, 60) == ids);
        std::vector<unsigned char> s1(one.scratchBytes()), s2a(two.scratchBytes()), s2b(two.scratchBytes());
        for (int frame = 0; frame < 40; ++frame) {
            const CrowdFrame f = frameAt(Vec3(1.5f * static_cast<float>(frame), 1.7f, -5.0f));
            REQUIRE(one.beginFrame(f) == Result::Ok);
            REQUIRE(one.updateRange(0, one.slotCount(), s1.data(), s1.size()) == Result::Ok);
            REQUIRE(two.beginFrame(f) == Result::Ok);
            const uint32_t split = 23 + static_cast<uint32_t>(frame % 7);
            Result ra = Result::Internal, rb = Result::Internal;
            std::thread t([&] { ra = two.updateRange(0, split, s2a.data(), s2a.size()); });
            rb = two.updateRange(split, two.slotCount() - split, s2b.data(), s2b.size());
            t.join();
            REQUIRE(ra == Result::Ok);
            REQUIRE(rb == Result::Ok);
        }
        const Snapshot a = snapshot(one, ids, s1), b = snapshot(two, ids, s2a);
        REQUIRE(a.palettes.size() == b.palettes.size());
        CHECK(std::memcmp(a.palettes.data(), b.palettes.data(), a.palettes.size() * sizeof(Mat4)) == 0);
        CHECK(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(float)) == 0);
        CHECK(a.indices == b.indices);
    }
}

TEST_CASE("crowd SIMD skinning matches the scalar kernel and the reference skinning", "[control]") {
    const auto& fx = cesiumCrowd();
    CrowdContextOptions o;
    o.max_characters = 30;
    CrowdContext best, scalar;
    REQUIRE(best.create(fx.crowd, o, Logger{}) == Result::Ok);
    o.isa = IsaPreference::Scalar;
    REQUIRE(scalar.create(fx.crowd, o, Logger{}) == Result::Ok);
    CHECK(scalar.isa() == Isa::Scalar);
    std::vector<CharacterId> ids = spawnGrid(best, 30);
    spawnGrid(scalar, 30);
    std::vector<unsigned char> scratch(best.scratchBytes());
    for (int frame = 0; frame < 5; ++frame) {
        test::runFrame(best, frameAt(Vec3(0.0f, 1.7f, -5.0f)), scratch);
        test::runFrame(scalar, frameAt(Vec3(0.0f, 1.7f, -5.0f)), scratch);
    }
    const Snapshot a = snapshot(best, ids, scratch), b = snapshot(scalar, ids, scratch);
    const MeshLod& lod = fx.crowd.mesh();
    const float tolerance = 1e-5f * test::bindDiagonal(fx.asset.mesh);
    const uint32_t nv = lod.vertexCount();
    std::vector<Vec3> reference(nv);
    float worst = 0.0f;
    for (size_t c = 0; c < ids.size(); ++c) {
        // Reference: core linear blend skinning of the build's whole vertex buffer.
        skinMesh(lod.vertices, &a.palettes[c * best.jointCount()], reference.data(), nullptr);
        CharacterLod cl;
        REQUIRE(best.characterLod(ids[c], &cl) == Result::Ok);
        const uint32_t* idx = fx.crowd.sharedLevels().levelIndices(cl.level[1]);
        for (uint32_t i = 0; i < 3 * cl.triangles; ++i) {
            const uint32_t v = idx[i];
            const float* pa = &a.positions[(c * nv + v) * 3];
            const float* pb = &b.positions[(c * nv + v) * 3];
            for (int k = 0; k < 3; ++k) {
                worst = std::max(worst, std::fabs(pa[k] - pb[k]));
                worst = std::max(worst, std::fabs(pa[k] - reference[v][k]));
            }
        }
    }
    CHECK(worst <= tolerance);
}

TEST_CASE("crowd incremental mesh mode follows distance and undoes to the source mesh exactly", "[control]") {
    const auto& fx = cesiumCrowd();
    CrowdContextOptions o;
    o.max_characters = 3;
    o.metric = LodMetric::Distance;  // follows the distance ranges
    o.mesh_mode = CrowdMeshMode::Incremental;
    o.max_update_interval = 1;  // every character re-posed (and re-meshed) every frame
    CrowdContext ctx;
    REQUIRE(ctx.create(fx.crowd, o, Logger{}) == Result::Ok);
    CharacterDesc front, back;
    front.position = Vec3(0.0f, 0.0f, 40.0f);
    front.view_dependent = true;
    back = front;
    back.yaw = 3.14159265f;  // turned around: the camera sees its other side
    CharacterId a = kNoCharacter, b = kNoCharacter;
    REQUIRE(ctx.spawn(front, &a) == Result::Ok);
    REQUIRE(ctx.spawn(back, &b) == Result::Ok);
    CharacterDesc plain = front;
    plain.view_dependent = false;
    CharacterId c = kNoCharacter;
    REQUIRE(ctx.spawn(plain, &c) == Result::Ok);
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    const uint32_t source = fx.crowd.mesh().source_triangle_count;
    uint32_t previous = source + 1;
    std::vector<uint32_t> ia(3 * fx.crowd.mesh().totalTriangleCount()), ib(ia.size());
    size_t na = 0, nb = 0;
    for (float z = 30.0f; z >= -60.0f; z -= 10.0f) {  // moving away: triangles only go down
        test::runFrame(ctx, frameAt(Vec3(0.0f, 1.0f, z)), scratch);
        CharacterLod la, lb;
        REQUIRE(ctx.characterLod(a, &la) == Result::Ok);
        REQUIRE(ctx.characterLod(b, &lb) == Result::Ok);
        CHECK(la.triangles <= previous);
        CHECK(la.triangles == lb.triangles);  // same count, chosen by view
        previous = la.triangles;
        if (z == 0.0f) {  // 40 m: about half the records; the view picks which
            REQUIRE(ctx.writeIndices(a, ia.data(), ia.size(), &na) == Result::Ok);
            REQUIRE(ctx.writeIndices(b, ib.data(), ib.size(), &nb) == Result::Ok);
            CHECK(na == nb);
            CHECK(na < 3 * static_cast<size_t>(source));
            // Triangles come in ascending id order, so a different buffer is a different set.
            CHECK(!std::equal(ia.begin(), ia.begin() + static_cast<std::ptrdiff_t>(na), ib.begin()));
        }
    }
    CHECK(previous < source / 2);
    test::runFrame(ctx, frameAt(Vec3(0.0f, 1.0f, 39.0f)), scratch);  // right next to them
    // Progressive undo restores the source index buffer exactly; so does undoing a
    // view-dependent cut (in dependency order, not in reverse of applying).
    REQUIRE(ctx.writeIndices(c, ia.data(), ia.size(), &na) == Result::Ok);
    REQUIRE(na == fx.asset.mesh.indices.size());
    CHECK(std::equal(ia.begin(), ia.begin() + static_cast<std::ptrdiff_t>(na), fx.asset.mesh.indices.begin()));
    const auto sortedTriangles = [](const uint32_t* idx, size_t n) {
        std::vector<std::array<uint32_t, 3>> t(n / 3);
        for (size_t i = 0; i < t.size(); ++i) t[i] = {idx[3 * i], idx[3 * i + 1], idx[3 * i + 2]};
        std::sort(t.begin(), t.end());
        return t;
    };
    REQUIRE(ctx.writeIndices(a, ia.data(), ia.size(), &na) == Result::Ok);
    CHECK(sortedTriangles(ia.data(), na) == sortedTriangles(fx.asset.mesh.indices.data(), fx.asset.mesh.indices.size()));
    // The outputs depend only on the applied records, so that cut's buffer is the source's too, in order.
    REQUIRE(na == fx.asset.mesh.indices.size());
    CHECK(std::equal(ia.begin(), ia.begin() + static_cast<std::ptrdiff_t>(na), fx.asset.mesh.indices.begin()));
}

TEST_CASE("crowd incremental mode at the shared levels' records equals the shared-level mode, bit for bit",
          "[control][skinning]") {
    // Screen error: an incremental character applies exactly its shared level's records, so
    // both modes show the same mesh; a loose tolerance so that most characters reduce it.
    const auto& fx = cesiumCrowd();
    CrowdContextOptions o;
    o.max_characters = 40;
    o.screen_error.pixel_tolerance = 16.0f;
    CrowdContext shared, incremental;
    REQUIRE(shared.create(fx.crowd, o, Logger{}) == Result::Ok);
    o.mesh_mode = CrowdMeshMode::Incremental;
    REQUIRE(incremental.create(fx.crowd, o, Logger{}) == Result::Ok);
    std::vector<CharacterId> ids;
    for (CrowdContext* ctx : {&shared, &incremental}) {
        ids.clear();
        for (uint32_t i = 0; i < 40; ++i) {
            CharacterDesc d;
            d.position = Vec3(2.0f * static_cast<float>(i % 5), 0.0f, 2.0f + 3.0f * static_cast<float>(i));
            d.time = 0.07f * static_cast<float>(i);
            CharacterId id = kNoCharacter;
            REQUIRE(ctx->spawn(d, &id) == Result::Ok);
            ids.push_back(id);
        }
    }
    std::vector<unsigned char> scratch(shared.scratchBytes());
    for (int frame = 0; frame < 8; ++frame)  // the camera walks into the crowd and back: levels change both ways
        for (CrowdContext* ctx : {&shared, &incremental})
            test::runFrame(*ctx, frameAt(Vec3(0.0f, 1.7f, frame < 4 ? 10.0f * frame : 70.0f - 10.0f * frame)), scratch);
    const uint32_t nv = shared.vertexBufferSize();
    std::vector<float> pa(6 * static_cast<size_t>(nv)), pb(pa.size());
    std::vector<uint32_t> ia(3 * fx.crowd.mesh().totalTriangleCount()), ib(ia.size());
    uint32_t reduced = 0;
    for (CharacterId id : ids) {
        CharacterLod la, lb;
        REQUIRE(shared.characterLod(id, &la) == Result::Ok);
        REQUIRE(incremental.characterLod(id, &lb) == Result::Ok);
        REQUIRE(std::memcmp(la.level, lb.level, sizeof(la.level)) == 0);
        CHECK(la.mesh_records == lb.mesh_records);
        CHECK(la.triangles == lb.triangles);
        CHECK(la.vertices == lb.vertices);
        reduced += la.level[static_cast<uint32_t>(LodLayer::Mesh)] > 0;
        size_t na = 0, nb = 0;
        REQUIRE(shared.writeIndices(id, ia.data(), ia.size(), &na) == Result::Ok);
        REQUIRE(incremental.writeIndices(id, ib.data(), ib.size(), &nb) == Result::Ok);
        REQUIRE(na == nb);
        if (fx.crowd.mesh().materials.size() <= 1)  // one range: the same ascending triangle order
            CHECK(std::equal(ia.begin(), ia.begin() + static_cast<std::ptrdiff_t>(na), ib.begin()));
        std::fill(pa.begin(), pa.end(), 0.0f);
        std::fill(pb.begin(), pb.end(), 0.0f);
        SkinningOutput out;
        out.position_stride = out.normal_stride = 6 * sizeof(float);
        out.positions = pa.data();
        out.normals = pa.data() + 3;
        REQUIRE(shared.skin(id, scratch.data(), scratch.size(), out, nv) == Result::Ok);
        out.positions = pb.data();
        out.normals = pb.data() + 3;
        REQUIRE(incremental.skin(id, scratch.data(), scratch.size(), out, nv) == Result::Ok);
        CHECK(std::memcmp(pa.data(), pb.data(), pa.size() * sizeof(float)) == 0);
    }
    CHECK(reduced > 10);
}
