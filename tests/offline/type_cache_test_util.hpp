// Shared by the cache tests: a bundled asset's type built once per process, its cache bytes,
// and every output of a few frames of a crowd over a type (to compare two types bit for bit).
#pragma once
#include <catch2/catch.hpp>

#include <cstring>
#include <memory>
#include <vector>

#include "mlod/io/import.hpp"
#include "mlod/offline/type_cache.hpp"
#include "mlod/runtime/crowd_context.hpp"
#include "support/test_support.hpp"

namespace mlod::test {

struct BuiltType {
    Asset asset;
    CharacterType type;
    std::vector<unsigned char> bytes;  // its cache file
};

// Two sampled poses instead of the default keep the mesh build short; the round trip does
// not depend on them. (The skeleton layer's measured order is most of a large asset's build.)
inline CharacterTypeOptions quickOptions() {
    CharacterTypeOptions o;
    o.mesh.pose_samples = 2;
    return o;
}

inline std::unique_ptr<BuiltType> buildAndCook(const char* relative,
                                               const CharacterTypeOptions& options = quickOptions()) {
    auto b = std::make_unique<BuiltType>();
    REQUIRE(loadAsset(assetPath(relative).c_str(), ImportOptions{}, Logger{}, b->asset) == Result::Ok);
    REQUIRE(b->type.build(b->asset, options, relative, Logger{}) == Result::Ok);
    b->bytes.resize(typeCacheSize(b->type));
    REQUIRE(writeTypeCache(b->type, b->bytes.data(), b->bytes.size(), Logger{}) == Result::Ok);
    return b;
}

// Every byte a frame hands out, in one array: per character its LoD record, palette, index
// buffer, skinned positions and normals; then the stats and the level histograms.
inline void appendBytes(std::vector<unsigned char>& out, const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    out.insert(out.end(), b, b + n);
}

inline std::vector<unsigned char> crowdOutputs(const CharacterType& type, CrowdMeshMode mode, uint32_t frames) {
    CrowdContext ctx;
    CrowdContextOptions o;
    o.max_characters = 12;
    o.mesh_mode = mode;
    REQUIRE(ctx.create(type, o, Logger{}) == Result::Ok);
    std::vector<CharacterId> ids;
    for (uint32_t i = 0; i < o.max_characters; ++i) {
        CharacterDesc d;
        d.clip = i % type.clipCount();
        d.position = Vec3(3.0f * static_cast<float>(i % 4), 0.0f, 8.0f * static_cast<float>(i / 4) + 2.0f);
        d.time = 0.11f * static_cast<float>(i);
        CharacterId id = kNoCharacter;
        REQUIRE(ctx.spawn(d, &id) == Result::Ok);
        ids.push_back(id);
    }
    std::vector<unsigned char> scratch(ctx.scratchBytes()), out;
    std::vector<uint32_t> indices(3 * static_cast<size_t>(type.mesh().totalTriangleCount()));
    std::vector<float> positions(3 * static_cast<size_t>(type.mesh().vertexCount()));
    std::vector<float> normals(positions.size());
    for (uint32_t f = 0; f < frames; ++f) {
        CrowdFrame frame;
        frame.camera.eye = Vec3(0.0f, 1.0f, -3.0f - 25.0f * static_cast<float>(f));
        frame.dt = 1.0f / 30.0f;
        REQUIRE(ctx.beginFrame(frame) == Result::Ok);
        REQUIRE(ctx.updateRange(0, ctx.slotCount(), scratch.data(), scratch.size()) == Result::Ok);
        for (CharacterId id : ids) {
            CharacterLod lod;
            REQUIRE(ctx.characterLod(id, &lod) == Result::Ok);
            appendBytes(out, lod.level, sizeof lod.level);
            appendBytes(out, lod.alpha, sizeof lod.alpha);
            const uint32_t counts[6] = {lod.kept_joints, lod.triangles, lod.vertices, lod.motion_keys,
                                        lod.mesh_records, lod.update_interval};
            appendBytes(out, counts, sizeof counts);
            appendBytes(out, &lod.error_px, sizeof lod.error_px);
            const Mat4* palette = nullptr;
            REQUIRE(ctx.palette(id, &palette) == Result::Ok);
            appendBytes(out, palette, sizeof(Mat4) * type.jointCount());
            size_t written = 0;
            REQUIRE(ctx.writeIndices(id, indices.data(), indices.size(), &written) == Result::Ok);
            appendBytes(out, indices.data(), written * sizeof(uint32_t));
            std::fill(positions.begin(), positions.end(), 0.0f);
            std::fill(normals.begin(), normals.end(), 0.0f);
            SkinningOutput skin;
            skin.positions = positions.data();
            if (type.mesh().vertices.hasNormals()) skin.normals = normals.data();
            REQUIRE(ctx.skin(id, scratch.data(), scratch.size(), skin, type.mesh().vertexCount()) == Result::Ok);
            appendBytes(out, positions.data(), positions.size() * sizeof(float));
            appendBytes(out, normals.data(), normals.size() * sizeof(float));
        }
        const CrowdStats s = ctx.stats();
        const uint64_t counts[8] = {s.characters, s.updated, s.joints, s.full_joints, s.triangles, s.full_triangles,
                                    s.vertices, s.full_vertices};
        appendBytes(out, counts, sizeof counts);
        const float errors[2] = {s.max_error_px, s.mean_error_px};
        appendBytes(out, errors, sizeof errors);
        for (uint32_t layer = 0; layer < kLodLayerCount; ++layer) {
            std::vector<uint32_t> histogram(ctx.levelCount(static_cast<LodLayer>(layer)));
            ctx.levelHistogram(static_cast<LodLayer>(layer), histogram.data());
            appendBytes(out, histogram.data(), histogram.size() * sizeof(uint32_t));
        }
    }
    return out;
}

// What the type answers without a context: counts, clips, level errors, vertex speeds.
inline std::vector<unsigned char> typeQueries(const CharacterType& t) {
    std::vector<unsigned char> out;
    const uint32_t counts[6] = {t.jointCount(), t.clipCount(), t.mesh().vertexCount(), t.mesh().source_triangle_count,
                                t.streamCount(), t.mesh().recordCount()};
    appendBytes(out, counts, sizeof counts);
    for (uint32_t c = 0; c < t.clipCount(); ++c) {
        const ClipInfo& clip = t.clip(c);
        appendBytes(out, clip.name.data(), clip.name.size());
        const float timing[3] = {clip.duration, clip.sample_rate, clip.first_key_time};
        appendBytes(out, timing, sizeof timing);
        appendBytes(out, &clip.key_count, sizeof clip.key_count);
        const float speed = t.vertexSpeed(c);
        appendBytes(out, &speed, sizeof speed);
        for (uint32_t layer = 0; layer < 3; ++layer)
            for (uint32_t l = 0; l < t.levelCount(layer); ++l) {
                const LevelError e = t.levelError(layer, c, l);
                appendBytes(out, &e, sizeof e);
                appendBytes(out, t.levelMaxErrors(layer, c) + l, sizeof(float));
            }
    }
    for (uint32_t l = 0; l < t.levelCount(1); ++l) {
        const uint32_t v = t.levelVertexCount(l), tri = t.sharedLevels().levelTriangleCount(l);
        appendBytes(out, &v, sizeof v);
        appendBytes(out, &tri, sizeof tri);
        appendBytes(out, t.levelVertexIds(l), v * sizeof(uint32_t));  // compact outputs: derived at load
        appendBytes(out, t.levelCompactIndices(l), 3 * static_cast<size_t>(tri) * sizeof(uint32_t));
    }
    appendBytes(out, t.skeleton().inverse_bind.data(), t.skeleton().inverse_bind.size() * sizeof(Mat4));
    return out;
}

}  // namespace mlod::test
