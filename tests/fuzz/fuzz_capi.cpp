// libFuzzer target for C ABI call sequences on small assets: each input makes a context
// (over one to three prebuilt character types, mixed crowds included, or now and then
// straight from an asset; options from the bytes, valid or not), then up to 96 calls (spawn, despawn, set,
// begin_frame, update_range, LoD, palette, indices, skinning, stats, histogram) with fields
// from the bytes (NaN, inf, huge, negative included). Checked against invariants: every call
// returns OK or its documented error; the frame order follows its model (docs/crowd.md);
// outputs are in range (levels below their count, indices inside the vertex buffer, finite
// palettes and positions); live counts agree. A broken invariant traps. Only mlod.h is used.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "mlod/mlod.h"

#ifndef MLOD_FUZZ_ASSET
#define MLOD_FUZZ_ASSET "samples/assets/rigged-simple/RiggedSimple.glb"
#endif
#ifndef MLOD_FUZZ_ASSET_2
#define MLOD_FUZZ_ASSET_2 "samples/assets/simple-skin/SimpleSkin.gltf"
#endif

namespace {

#define EXPECT(cond)                 \
    do {                             \
        if (!(cond)) __builtin_trap(); \
    } while (0)

mlod_asset* g_asset = nullptr;
mlod_asset_info g_info;
// Built once (a type is what is expensive): level counts 4/4/4 and 1/6/2 of the first asset,
// 2/3/5 of the second (another skeleton and vertex buffer).
constexpr uint32_t kTypes = 3;
mlod_character_type* g_types[kTypes] = {};
mlod_character_type_info g_type_info[kTypes];

struct Bytes {
    const uint8_t* p;
    size_t n;
    uint8_t u8() {
        if (n == 0) return 0;
        --n;
        return *p++;
    }
    uint32_t u32() { return uint32_t(u8()) | uint32_t(u8()) << 8 | uint32_t(u8()) << 16 | uint32_t(u8()) << 24; }
    // Mostly ordinary values, with the edges every float field must survive.
    float f() {
        static const float kEdges[] = {0.0f, 1.0f, -1.0f, 0.5f, 2.0f, 10.0f, 100.0f, 1e4f, 1e30f, -1e30f, 1e-30f,
                                       -0.0f, INFINITY, -INFINITY, NAN, 3.0e38f};
        const uint8_t k = u8();
        if (k < 128) return static_cast<float>(k) * 0.25f - 8.0f;
        if (k < 240) return kEdges[k % 16];
        uint32_t bits = u32();
        float v;
        std::memcpy(&v, &bits, sizeof v);
        return v;
    }
    bool done() const { return n == 0; }
};

bool isError(mlod_result r, std::initializer_list<mlod_result> allowed) {
    for (mlod_result a : allowed)
        if (r == a) return true;
    return false;
}

void fillCharacter(Bytes& in, uint32_t type_count, mlod_character_desc& d) {
    MLOD_INIT(&d);
    d.type = in.u8() % (type_count + 1);  // one past the last: refused
    d.clip = in.u8() % (g_info.clip_count + 2);
    d.time = in.f();
    d.speed = in.f();
    for (float& p : d.position) p = in.f();
    d.yaw = in.f();
    d.radius = in.f();
    d.lod_bias = in.f();
    d.flags = in.u8() % 16;
}

struct Model {  // what the fuzzer expects of the context
    std::vector<mlod_character_id> live;
    std::vector<uint32_t> live_type;  // the type info index of each live character
    std::vector<mlod_character_id> dead;
    int phase = 0;  // 0 no frame, 1 begun, 2 updated
    bool isLive(mlod_character_id id) const {
        for (mlod_character_id l : live)
            if (l == id) return true;
        return false;
    }
    uint32_t typeOf(mlod_character_id id) const {
        for (size_t i = 0; i < live.size(); ++i)
            if (live[i] == id) return live_type[i];
        return 0;
    }
};

mlod_character_id pickId(Bytes& in, const Model& m) {
    const uint8_t k = in.u8();
    if (!m.live.empty() && k < 200) return m.live[k % m.live.size()];
    if (!m.dead.empty() && k < 240) return m.dead[k % m.dead.size()];
    return (uint64_t(in.u32()) << 32) | in.u32();  // made up
}

void run(Bytes& in) {
    mlod_context_desc desc;
    MLOD_INIT(&desc);
    // Which types the context holds (the context's type i is g_types[chosen[i]]), or none:
    // straight from the asset, with level counts from the bytes (slow: builds every layer).
    const uint8_t pick = in.u8();
    const bool from_asset = pick % 16 == 0;
    std::vector<uint32_t> chosen;
    for (uint32_t t = 0; t < kTypes && !from_asset; ++t)
        if ((pick >> (4 + t)) & 1u) chosen.push_back(t);
    if (!from_asset && chosen.empty()) chosen.push_back(pick % kTypes);
    desc.max_characters = 1 + in.u8() % 8;
    desc.mesh_mode = in.u8() % 3;
    desc.metric = in.u8() % 5;  // 4: unknown, refused
    for (uint32_t l = 0; l < MLOD_LAYER_COUNT; ++l) {
        if (from_asset) desc.level_count[l] = in.u8() % 7;
        if (in.u8() < 32) {
            desc.range_near[l] = in.f();
            desc.range_far[l] = in.f();
        }
    }
    desc.hysteresis = in.u8() < 200 ? 0.0f : in.f();
    if (in.u8() < 32) desc.pixel_tolerance = in.f();
    desc.full_detail_layers = in.u8() % 9;
    desc.flags = in.u8() % 3;
    desc.isa = in.u8() % 4;  // what this machine runs (AVX-512 refusal is another issue's test)
    desc.max_update_interval = in.u8() % 8;
    mlod_context* ctx = nullptr;
    std::vector<const mlod_character_type*> types;
    for (uint32_t t : chosen) types.push_back(g_types[t]);
    const mlod_result created =
        from_asset ? mlod_context_create(g_asset, &desc, MLOD_HEADER_VERSION, &ctx)
                   : mlod_context_create_for_types(types.data(), static_cast<uint32_t>(types.size()), &desc,
                                                   MLOD_HEADER_VERSION, &ctx);
    if (created != MLOD_OK) {
        EXPECT(ctx == nullptr);
        EXPECT(isError(created, {MLOD_ERROR_INVALID_ARGUMENT, MLOD_ERROR_NOT_FOUND, MLOD_ERROR_UNSUPPORTED}));
        return;
    }
    mlod_context_info info;
    MLOD_INIT(&info);
    EXPECT(mlod_context_get_info(ctx, &info) == MLOD_OK);
    EXPECT(info.max_characters == desc.max_characters);
    // Per context type: the limits its characters' outputs must respect.
    std::vector<mlod_character_type_info> type_info;
    if (from_asset) {
        mlod_character_type_info t;
        MLOD_INIT(&t);
        t.joint_count = info.joint_count;
        t.vertex_buffer_size = info.vertex_buffer_size;
        t.max_index_count = info.max_index_count;
        for (uint32_t l = 0; l < MLOD_LAYER_COUNT; ++l) t.level_count[l] = info.level_count[l];
        type_info.push_back(t);
    } else {
        for (uint32_t t : chosen) type_info.push_back(g_type_info[t]);
    }
    uint32_t max_vertices = 0, max_indices = 0, max_joints = 0;
    for (const auto& t : type_info) {
        max_vertices = t.vertex_buffer_size > max_vertices ? t.vertex_buffer_size : max_vertices;
        max_indices = t.max_index_count > max_indices ? t.max_index_count : max_indices;
        max_joints = t.joint_count > max_joints ? t.joint_count : max_joints;
    }
    const uint32_t type_count = static_cast<uint32_t>(type_info.size());
    std::vector<unsigned char> scratch(info.scratch_size + 64);
    std::vector<uint32_t> indices(max_indices);
    std::vector<float> positions(static_cast<size_t>(max_vertices) * 3);
    std::vector<float> palette(static_cast<size_t>(max_joints) * 16);
    std::vector<uint32_t> histogram(256);
    Model m;
    for (int op = 0; op < 96 && !in.done(); ++op) {
        switch (in.u8() % 12) {
            case 0: {  // spawn
                mlod_character_desc d;
                fillCharacter(in, type_count, d);
                mlod_character_id id = MLOD_CHARACTER_NONE;
                const mlod_result r = mlod_character_create(ctx, &d, &id);
                if (r == MLOD_OK) {
                    EXPECT(id != MLOD_CHARACTER_NONE && !m.isLive(id) && m.live.size() < info.max_characters);
                    EXPECT(d.type < type_count);
                    m.live.push_back(id);
                    m.live_type.push_back(d.type);
                } else {
                    EXPECT(id == MLOD_CHARACTER_NONE);
                    EXPECT(isError(r, {MLOD_ERROR_INVALID_ARGUMENT, MLOD_ERROR_LIMIT_EXCEEDED}));
                    if (r == MLOD_ERROR_LIMIT_EXCEEDED) EXPECT(m.live.size() == info.max_characters);
                }
                break;
            }
            case 1: {  // despawn
                const mlod_character_id id = pickId(in, m);
                const mlod_result r = mlod_character_destroy(ctx, id);
                EXPECT((r == MLOD_OK) == m.isLive(id));
                if (r == MLOD_OK) {
                    for (size_t i = 0; i < m.live.size(); ++i)
                        if (m.live[i] == id) {
                            m.live.erase(m.live.begin() + static_cast<long>(i));
                            m.live_type.erase(m.live_type.begin() + static_cast<long>(i));
                            break;
                        }
                    m.dead.push_back(id);
                } else {
                    EXPECT(r == MLOD_ERROR_INVALID_HANDLE);
                }
                break;
            }
            case 2: {  // set
                const mlod_character_id id = pickId(in, m);
                mlod_character_desc d;
                fillCharacter(in, type_count, d);
                d.type = m.typeOf(id);  // fixed at creation
                const mlod_result r = mlod_character_set(ctx, id, &d);
                // A bad desc may be reported before a stale id: either code, never OK.
                if (!m.isLive(id)) EXPECT(isError(r, {MLOD_ERROR_INVALID_HANDLE, MLOD_ERROR_INVALID_ARGUMENT}));
                else EXPECT(isError(r, {MLOD_OK, MLOD_ERROR_INVALID_ARGUMENT}));
                break;
            }
            case 3: {  // begin_frame
                mlod_frame_desc f;
                MLOD_INIT(&f);
                for (float& e : f.eye) e = in.f();
                f.dt = in.u8() < 200 ? static_cast<float>(in.u8()) / 240.0f : in.f();
                if (in.u8() < 64) {
                    f.vertical_fov = in.f();
                    f.viewport_height = in.f();
                }
                f.budget = in.u8() % 5;
                f.budget_limit = in.u32();
                const mlod_result r = mlod_context_begin_frame(ctx, &f);
                if (m.phase == 1) {
                    EXPECT(isError(r, {MLOD_ERROR_CALL_ORDER, MLOD_ERROR_INVALID_ARGUMENT}));
                } else {
                    EXPECT(isError(r, {MLOD_OK, MLOD_ERROR_INVALID_ARGUMENT}));
                    if (r == MLOD_OK) m.phase = 1;
                }
                break;
            }
            case 4: {  // update_range
                const uint32_t first = in.u8() % (info.max_characters + 2);
                const uint32_t count = in.u8() % (info.max_characters + 2);
                const uint32_t size = in.u8() < 16 ? info.scratch_size - 1 : info.scratch_size;
                unsigned char* s = scratch.data() + in.u8() % 64;  // any alignment
                const mlod_result r = mlod_context_update_range(ctx, first, count, s, size);
                const bool bad_range = first > info.max_characters || count > info.max_characters - first;
                if (bad_range || size < info.scratch_size) EXPECT(r == MLOD_ERROR_INVALID_ARGUMENT);
                else if (m.phase == 0) EXPECT(r == MLOD_ERROR_CALL_ORDER);
                else {
                    EXPECT(r == MLOD_OK);
                    m.phase = 2;
                }
                break;
            }
            case 5: {  // LoD
                const mlod_character_id id = pickId(in, m);
                mlod_character_lod lod;
                MLOD_INIT(&lod);
                const mlod_result r = mlod_character_get_lod(ctx, id, &lod);
                EXPECT((r == MLOD_OK) == m.isLive(id));
                if (r != MLOD_OK) break;
                const mlod_character_type_info& t = type_info[m.typeOf(id)];
                for (uint32_t l = 0; l < MLOD_LAYER_COUNT; ++l) {
                    EXPECT(lod.level[l] < t.level_count[l]);
                    EXPECT(lod.alpha[l] >= 0.0f && lod.alpha[l] <= 1.0f);
                }
                EXPECT(lod.kept_joints >= 1 && lod.kept_joints <= t.joint_count);
                EXPECT(lod.triangles * 3u <= t.max_index_count);
                EXPECT(lod.vertices <= t.vertex_buffer_size);
                EXPECT(lod.update_interval >= 1);
                break;
            }
            case 6: {  // palette
                const mlod_character_id id = pickId(in, m);
                const uint32_t joints = type_info[m.typeOf(id)].joint_count;
                const mlod_result r = mlod_character_get_palette(ctx, id, palette.data(), max_joints);
                EXPECT((r == MLOD_OK) == m.isLive(id));
                if (r == MLOD_OK)
                    for (uint32_t v = 0; v < joints * 16; ++v) EXPECT(std::isfinite(palette[v]));
                break;
            }
            case 7: {  // indices
                const mlod_character_id id = pickId(in, m);
                uint32_t count = 0;
                const mlod_result r = mlod_character_write_indices(ctx, id, 4, indices.data(), max_indices, &count);
                EXPECT((r == MLOD_OK) == m.isLive(id));
                if (r != MLOD_OK) break;
                const mlod_character_type_info& t = type_info[m.typeOf(id)];
                EXPECT(count <= t.max_index_count && count % 3 == 0);
                for (uint32_t i = 0; i < count; ++i) EXPECT(indices[i] < t.vertex_buffer_size);
                break;
            }
            case 8: {  // skinning
                const mlod_character_id id = pickId(in, m);
                for (float& p : positions) p = 0.0f;
                const mlod_result r = mlod_character_skin(ctx, id, scratch.data(), info.scratch_size, positions.data(),
                                                          12, nullptr, 0, max_vertices);
                EXPECT((r == MLOD_OK) == m.isLive(id));
                if (r == MLOD_OK)
                    for (float p : positions) EXPECT(std::isfinite(p));
                break;
            }
            case 9: {  // stats
                mlod_frame_stats stats;
                MLOD_INIT(&stats);
                EXPECT(mlod_context_get_stats(ctx, &stats) == MLOD_OK);
                EXPECT(stats.characters == m.live.size());
                EXPECT(stats.joints <= stats.full_joints && stats.vertices <= stats.full_vertices);
                break;
            }
            case 10: {  // get
                const mlod_character_id id = pickId(in, m);
                mlod_character_desc d;
                MLOD_INIT(&d);
                const mlod_result r = mlod_character_get(ctx, id, &d);
                EXPECT((r == MLOD_OK) == m.isLive(id));
                break;
            }
            default: {  // histogram
                const uint32_t layer = in.u8() % (MLOD_LAYER_COUNT + 1);
                const mlod_result r = mlod_context_get_level_histogram(ctx, layer, histogram.data(), 256);
                EXPECT((r == MLOD_OK) == (layer < MLOD_LAYER_COUNT));
                break;
            }
        }
    }
    mlod_context_info after;
    MLOD_INIT(&after);
    EXPECT(mlod_context_get_info(ctx, &after) == MLOD_OK && after.live_characters == m.live.size());
    EXPECT(mlod_context_destroy(ctx) == MLOD_OK);
}

}  // namespace

mlod_asset* loadOrDie(const char* path) {
    mlod_asset_load_desc load;
    MLOD_INIT(&load);
    load.path = path;
    mlod_asset* a = nullptr;
    if (mlod_asset_load(&load, MLOD_HEADER_VERSION, &a) != MLOD_OK) std::abort();
    return a;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    static mlod_asset* second = nullptr;  // lives as long as the process (its type refers to it)
    g_asset = loadOrDie(MLOD_FUZZ_ASSET);
    second = loadOrDie(MLOD_FUZZ_ASSET_2);
    MLOD_INIT(&g_info);
    if (mlod_asset_get_info(g_asset, &g_info) != MLOD_OK) std::abort();
    const uint32_t levels[kTypes][MLOD_LAYER_COUNT] = {{4, 4, 4}, {1, 6, 2}, {2, 3, 5}};
    for (uint32_t t = 0; t < kTypes; ++t) {
        mlod_character_type_desc d;
        MLOD_INIT(&d);
        for (uint32_t l = 0; l < MLOD_LAYER_COUNT; ++l) d.level_count[l] = levels[t][l];
        if (mlod_character_type_create(t == 2 ? second : g_asset, &d, MLOD_HEADER_VERSION, &g_types[t]) != MLOD_OK)
            std::abort();
        MLOD_INIT(&g_type_info[t]);
        if (mlod_character_type_get_info(g_types[t], &g_type_info[t]) != MLOD_OK) std::abort();
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    Bytes in{data, size};
    run(in);
    return 0;
}
