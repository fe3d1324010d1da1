/* The LoD cache file through mlod.h only (C99): a type saved to memory and to a file loads
 * back (after its asset is gone) with the same info, vertex buffer, level errors, the same
 * bytes when saved again and the same crowd outputs; bad files, bad arguments, limits and
 * allocation failures are refused as documented, naming the file. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capi_test_util.h"

#define CACHE_PATH MLOD_TEST_TMP_DIR "/type_cache_test.mlod"

static mlod_character_type* build_with(test_state* t, const char* path, uint32_t flags) {
    mlod_asset* asset = load_plain(t, path);
    mlod_character_type_desc desc;
    mlod_character_type* type = NULL;
    if (!asset) return NULL;
    MLOD_INIT(&desc);
    desc.flags = flags;
    CHECK_RESULT(t, mlod_character_type_create(asset, &desc, MLOD_HEADER_VERSION, &type), MLOD_OK);
    mlod_asset_destroy(asset); /* the type is self-contained */
    return type;
}

static mlod_character_type* build(test_state* t, const char* path) { return build_with(t, path, 0u); }

static unsigned char* save(test_state* t, const mlod_character_type* type, size_t* out_size) {
    unsigned char* bytes;
    *out_size = 0;
    CHECK_RESULT(t, mlod_character_type_save_to_memory(type, NULL, 0, out_size), MLOD_OK);
    bytes = (unsigned char*)malloc(*out_size);
    CHECK_RESULT(t, mlod_character_type_save_to_memory(type, bytes, *out_size, out_size), MLOD_OK);
    return bytes;
}

static mlod_result load(const char* path, const void* data, size_t size, const mlod_limits* limits,
                        counting_heap* heap, captured_log* log, mlod_character_type** out) {
    mlod_character_type_load_desc desc;
    MLOD_INIT(&desc);
    desc.path = path;
    desc.data = data;
    desc.size = size;
    desc.limits = limits;
    if (heap) desc.allocator = counting_allocator(heap);
    if (log) desc.logger = capturing_logger(log);
    return mlod_character_type_load(&desc, MLOD_HEADER_VERSION, out);
}

/* FNV-1a over every palette, index buffer and skinned position of a few frames. */
static uint64_t crowd_hash(test_state* t, const mlod_character_type* type) {
    mlod_context_desc desc;
    mlod_context_info info;
    mlod_context* ctx = NULL;
    mlod_character_id ids[8];
    uint64_t hash = 1469598103934665603ull;
    float *palette, *positions;
    uint32_t* indices;
    void* scratch;
    uint32_t i, f;
    MLOD_INIT(&desc);
    desc.max_characters = 8;
    CHECK_RESULT(t, mlod_context_create_for_types(&type, 1, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_OK);
    if (!ctx) return 0;
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_context_get_info(ctx, &info), MLOD_OK);
    palette = (float*)malloc(sizeof(float) * 16 * info.joint_count);
    positions = (float*)malloc(sizeof(float) * 3 * info.vertex_buffer_size);
    indices = (uint32_t*)malloc(sizeof(uint32_t) * info.max_index_count);
    scratch = malloc(info.scratch_size);
    for (i = 0; i < 8; ++i) {
        mlod_character_desc d;
        MLOD_INIT(&d);
        d.position[0] = 2.0f * (float)i;
        d.position[2] = 3.0f + 6.0f * (float)i;
        d.time = 0.2f * (float)i;
        CHECK_RESULT(t, mlod_character_create(ctx, &d, &ids[i]), MLOD_OK);
    }
    for (f = 0; f < 3; ++f) {
        mlod_frame_desc frame;
        MLOD_INIT(&frame);
        frame.eye[1] = 1.0f;
        frame.eye[2] = -4.0f - 20.0f * (float)f;
        frame.dt = 1.0f / 30.0f;
        CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_OK);
        CHECK_RESULT(t, mlod_context_update_range(ctx, 0, info.max_characters, scratch, info.scratch_size), MLOD_OK);
        for (i = 0; i < 8; ++i) {
            uint32_t n = 0, b;
            const unsigned char* bytes;
            CHECK_RESULT(t, mlod_character_write_indices(ctx, ids[i], 4, indices, info.max_index_count, &n), MLOD_OK);
            for (bytes = (const unsigned char*)indices, b = 0; b < 4 * n; ++b) hash = (hash ^ bytes[b]) * 1099511628211ull;
            CHECK_RESULT(t, mlod_character_get_palette(ctx, ids[i], palette, info.joint_count), MLOD_OK);
            for (bytes = (const unsigned char*)palette, b = 0; b < 64 * info.joint_count; ++b)
                hash = (hash ^ bytes[b]) * 1099511628211ull;
            memset(positions, 0, sizeof(float) * 3 * info.vertex_buffer_size);
            CHECK_RESULT(t, mlod_character_skin(ctx, ids[i], scratch, info.scratch_size, positions, 12, NULL, 0,
                                                info.vertex_buffer_size), MLOD_OK);
            for (bytes = (const unsigned char*)positions, b = 0; b < 12 * info.vertex_buffer_size; ++b)
                hash = (hash ^ bytes[b]) * 1099511628211ull;
        }
    }
    free(palette);
    free(positions);
    free(indices);
    free(scratch);
    mlod_context_destroy(ctx);
    return hash;
}

static int same_queries(test_state* t, const mlod_character_type* a, const mlod_character_type* b) {
    mlod_character_type_info ia, ib;
    uint32_t layer, level, same = 1;
    float *va, *vb;
    MLOD_INIT(&ia);
    MLOD_INIT(&ib);
    CHECK_RESULT(t, mlod_character_type_get_info(a, &ia), MLOD_OK);
    CHECK_RESULT(t, mlod_character_type_get_info(b, &ib), MLOD_OK);
    if (memcmp(&ia, &ib, sizeof ia) != 0) return 0;
    va = (float*)malloc(sizeof(float) * 3 * ia.vertex_buffer_size);
    vb = (float*)malloc(sizeof(float) * 3 * ia.vertex_buffer_size);
    CHECK_RESULT(t, mlod_character_type_get_vertex_buffer(a, va, NULL, NULL, NULL, NULL, ia.vertex_buffer_size), MLOD_OK);
    CHECK_RESULT(t, mlod_character_type_get_vertex_buffer(b, vb, NULL, NULL, NULL, NULL, ia.vertex_buffer_size), MLOD_OK);
    if (memcmp(va, vb, sizeof(float) * 3 * ia.vertex_buffer_size) != 0) same = 0;
    for (layer = 0; layer < MLOD_LAYER_COUNT; ++layer)
        for (level = 0; level < ia.level_count[layer]; ++level) {
            mlod_level_error ea, eb;
            MLOD_INIT(&ea);
            MLOD_INIT(&eb);
            CHECK_RESULT(t, mlod_character_type_get_level_error(a, layer, 0, level, &ea), MLOD_OK);
            CHECK_RESULT(t, mlod_character_type_get_level_error(b, layer, 0, level, &eb), MLOD_OK);
            if (memcmp(&ea, &eb, sizeof ea) != 0) same = 0;
        }
    free(va);
    free(vb);
    return (int)same;
}

static void test_type_cache_round_trip(test_state* t) {
    mlod_character_type *built = build(t, RIGGED_FIGURE), *from_memory = NULL, *from_file = NULL;
    unsigned char *bytes, *again = NULL;
    size_t size = 0, size_again = 0;
    if (!built) return;
    bytes = save(t, built, &size);
    CHECK(t, size > 64 && memcmp(bytes, "MLODTYPE", 8) == 0);
    CHECK_RESULT(t, load(NULL, bytes, size, NULL, NULL, NULL, &from_memory), MLOD_OK);
    CHECK_RESULT(t, mlod_character_type_save(built, CACHE_PATH), MLOD_OK);
    CHECK_RESULT(t, load(CACHE_PATH, NULL, 0, NULL, NULL, NULL, &from_file), MLOD_OK);
    if (from_memory && from_file) {
        CHECK(t, same_queries(t, built, from_memory));
        CHECK(t, same_queries(t, built, from_file));
        again = save(t, from_file, &size_again);
        CHECK(t, size_again == size && memcmp(again, bytes, size) == 0);
        CHECK(t, crowd_hash(t, built) == crowd_hash(t, from_memory));
        CHECK(t, crowd_hash(t, built) == crowd_hash(t, from_file));
    }
    free(bytes);
    free(again);
    mlod_character_type_destroy(from_memory);
    mlod_character_type_destroy(from_file);
    mlod_character_type_destroy(built);
}

static void test_type_cache_bad(test_state* t) {
    mlod_character_type *built = build(t, RIGGED_FIGURE), *out = NULL;
    mlod_character_type_load_desc desc;
    mlod_limits limits;
    unsigned char* bytes;
    size_t size = 0, small = 0;
    captured_log log;
    if (!built) return;
    bytes = save(t, built, &size);

    CHECK_RESULT(t, mlod_character_type_load(NULL, MLOD_HEADER_VERSION, &out), MLOD_ERROR_INVALID_ARGUMENT);
    MLOD_INIT(&desc);
    desc.data = bytes;
    desc.size = size;
    CHECK_RESULT(t, mlod_character_type_load(&desc, MLOD_HEADER_VERSION + (1u << 22), &out), MLOD_ERROR_VERSION_MISMATCH);
    desc.struct_size = 8;
    CHECK_RESULT(t, mlod_character_type_load(&desc, MLOD_HEADER_VERSION, &out), MLOD_ERROR_INVALID_ARGUMENT);
    captured_log_init(&log);
    CHECK_RESULT(t, load(CACHE_PATH, bytes, size, NULL, NULL, &log, &out), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "exactly one of desc->path and desc->data"));
    CHECK_RESULT(t, load(NULL, NULL, 0, NULL, NULL, NULL, &out), MLOD_ERROR_INVALID_ARGUMENT);
    captured_log_init(&log);
    CHECK_RESULT(t, load(MLOD_TEST_TMP_DIR "/no_such.mlod", NULL, 0, NULL, NULL, &log, &out), MLOD_ERROR_FILE_NOT_FOUND);
    CHECK(t, captured_log_contains(&log, "no_such.mlod"));
    captured_log_init(&log);
    CHECK_RESULT(t, load(RIGGED_FIGURE, NULL, 0, NULL, NULL, &log, &out), MLOD_ERROR_INVALID_FORMAT);
    CHECK(t, captured_log_contains(&log, "RiggedFigure.glb: not an mlod cache file"));
    captured_log_init(&log);
    CHECK_RESULT(t, load(NULL, bytes, size / 2, NULL, NULL, &log, &out), MLOD_ERROR_INVALID_FORMAT);
    CHECK(t, captured_log_contains(&log, "memory: cache file:"));
    bytes[8] ^= 0x7; /* the format version */
    captured_log_init(&log);
    CHECK_RESULT(t, load(NULL, bytes, size, NULL, NULL, &log, &out), MLOD_ERROR_VERSION_MISMATCH);
    CHECK(t, captured_log_contains(&log, "format version"));
    bytes[8] ^= 0x7;
    bytes[size - 3] ^= 0x10;
    CHECK_RESULT(t, load(NULL, bytes, size, NULL, NULL, NULL, &out), MLOD_ERROR_INVALID_FORMAT);
    bytes[size - 3] ^= 0x10;
    MLOD_INIT(&limits);
    limits.max_joints = 3;
    captured_log_init(&log);
    CHECK_RESULT(t, load(NULL, bytes, size, &limits, NULL, &log, &out), MLOD_ERROR_LIMIT_EXCEEDED);
    CHECK(t, captured_log_contains(&log, "max_joints"));
    MLOD_INIT(&limits);
    limits.max_file_bytes = 100;
    CHECK_RESULT(t, load(NULL, bytes, size, &limits, NULL, NULL, &out), MLOD_ERROR_LIMIT_EXCEEDED);
    CHECK(t, out == NULL);

    CHECK_RESULT(t, mlod_character_type_save_to_memory(built, bytes, size - 1, &small), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, small == 0);
    CHECK_RESULT(t, mlod_character_type_save_to_memory(built, NULL, 0, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_character_type_save_to_memory(NULL, NULL, 0, &small), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_character_type_save(built, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_character_type_save(built, MLOD_TEST_TMP_DIR "/no_dir/x.mlod"), MLOD_ERROR_IO);
    CHECK_RESULT(t, mlod_character_type_save(NULL, CACHE_PATH), MLOD_ERROR_INVALID_HANDLE);
    free(bytes);
    mlod_character_type_destroy(built);
}

/* The k-th allocation of a load fails, for every k: OUT_OF_MEMORY and nothing left allocated. */
static void test_type_cache_out_of_memory(test_state* t) {
    mlod_character_type* built = build(t, RIGGED_FIGURE);
    unsigned char* bytes;
    size_t size = 0;
    long k, total;
    counting_heap heap;
    mlod_character_type* out = NULL;
    if (!built) return;
    bytes = save(t, built, &size);
    counting_heap_init(&heap);
    CHECK_RESULT(t, load(NULL, bytes, size, NULL, &heap, NULL, &out), MLOD_OK);
    total = heap.total_allocs;
    mlod_character_type_destroy(out);
    CHECK(t, heap.live_blocks == 0 && total > 10);
    for (k = 0; k < total; k += 1 + total / 200) {
        counting_heap_init(&heap);
        heap.fail_after = k;
        out = NULL;
        CHECK_RESULT(t, load(NULL, bytes, size, NULL, &heap, NULL, &out), MLOD_ERROR_OUT_OF_MEMORY);
        CHECK(t, out == NULL && heap.live_blocks == 0 && heap.size_mismatches == 0);
    }
    free(bytes);
    mlod_character_type_destroy(built);
}

/* One character at full detail (near the eye), skinned: positions into out (vertex_buffer_size * 3). */
static void skin_near(test_state* t, const mlod_character_type* type, float* out, uint32_t vertex_count) {
    mlod_context_desc desc;
    mlod_context_info info;
    mlod_context* ctx = NULL;
    mlod_character_desc d;
    mlod_character_id id;
    mlod_frame_desc frame;
    void* scratch;
    MLOD_INIT(&desc);
    desc.max_characters = 1;
    CHECK_RESULT(t, mlod_context_create_for_types(&type, 1, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_OK);
    if (!ctx) return;
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_context_get_info(ctx, &info), MLOD_OK);
    scratch = malloc(info.scratch_size);
    MLOD_INIT(&d);
    d.position[2] = 2.0f;
    d.time = 0.3f;
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &id), MLOD_OK);
    MLOD_INIT(&frame);
    frame.eye[1] = 1.0f;
    frame.dt = 1.0f / 30.0f;
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_OK);
    CHECK_RESULT(t, mlod_context_update_range(ctx, 0, info.max_characters, scratch, info.scratch_size), MLOD_OK);
    CHECK_RESULT(t, mlod_character_skin(ctx, id, scratch, info.scratch_size, out, 12, NULL, 0, vertex_count), MLOD_OK);
    free(scratch);
    mlod_context_destroy(ctx);
}

/* MLOD_TYPE_COMPACT_SKINNING: fewer cache bytes, a round trip with the same outputs, skinned
 * positions near the float type's (docs/skinning.md "Compact stream": under a millimetre on
 * RiggedFigure; 5 mm allowed) but not the same bits (the switch took effect); unknown type
 * flag bits refused. */
static void test_type_cache_compact_skinning(test_state* t) {
    mlod_character_type *floats = build(t, RIGGED_FIGURE), *compact = build_with(t, RIGGED_FIGURE, MLOD_TYPE_COMPACT_SKINNING);
    mlod_character_type *loaded = NULL, *bad = NULL;
    mlod_character_type_info info;
    mlod_asset* asset = load_plain(t, RIGGED_FIGURE);
    mlod_character_type_desc type_desc;
    unsigned char *float_bytes, *compact_bytes;
    size_t float_size = 0, compact_size = 0;
    float *pf, *pc, worst = 0.0f;
    uint32_t i, n;
    if (!floats || !compact || !asset) return;
    float_bytes = save(t, floats, &float_size);
    compact_bytes = save(t, compact, &compact_size);
    CHECK(t, compact_size < float_size);
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_character_type_get_info(floats, &info), MLOD_OK);
    CHECK(t, info.baked_palette_bytes > 0); /* baked by default */
    CHECK_RESULT(t, load(NULL, compact_bytes, compact_size, NULL, NULL, NULL, &loaded), MLOD_OK);
    if (loaded) CHECK(t, crowd_hash(t, loaded) == crowd_hash(t, compact));
    CHECK(t, crowd_hash(t, compact) != crowd_hash(t, floats));
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_character_type_get_info(floats, &info), MLOD_OK);
    n = info.vertex_buffer_size;
    pf = (float*)calloc(3 * (size_t)n, sizeof(float));
    pc = (float*)calloc(3 * (size_t)n, sizeof(float));
    skin_near(t, floats, pf, n);
    skin_near(t, compact, pc, n);
    for (i = 0; i < 3 * n; ++i) {
        const float d = pf[i] > pc[i] ? pf[i] - pc[i] : pc[i] - pf[i];
        worst = d > worst || d != d ? d : worst;
    }
    CHECK(t, worst > 0.0f && worst < 0.005f);

    MLOD_INIT(&type_desc);
    type_desc.flags = 0x4u;
    CHECK_RESULT(t, mlod_character_type_create(asset, &type_desc, MLOD_HEADER_VERSION, &bad), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, bad == NULL);
    free(pf);
    free(pc);
    free(float_bytes);
    free(compact_bytes);
    mlod_asset_destroy(asset);
    mlod_character_type_destroy(loaded);
    mlod_character_type_destroy(compact);
    mlod_character_type_destroy(floats);
}

/* MLOD_TYPE_NO_BAKED_PALETTES: the type bakes nothing (0 bytes, 0 baked error), and a cache
 * round trip keeps the baked bytes of a default type (SimpleSkin: a small build). */
static void test_type_cache_no_baked_palettes(test_state* t) {
    mlod_character_type *baked = build(t, SIMPLE_SKIN), *none = build_with(t, SIMPLE_SKIN, MLOD_TYPE_NO_BAKED_PALETTES);
    mlod_character_type_info a, b;
    mlod_level_error e;
    if (baked && none) {
        MLOD_INIT(&a);
        MLOD_INIT(&b);
        CHECK_RESULT(t, mlod_character_type_get_info(baked, &a), MLOD_OK);
        CHECK_RESULT(t, mlod_character_type_get_info(none, &b), MLOD_OK);
        CHECK(t, a.baked_palette_bytes > 0 && b.baked_palette_bytes == 0);
        MLOD_INIT(&e);
        CHECK_RESULT(t, mlod_character_type_get_level_error(none, MLOD_LAYER_MOTION, 0, 0, &e), MLOD_OK);
        CHECK(t, e.baked_bytes == 0 && e.baked_max_error_m == 0.0f);
        MLOD_INIT(&e);
        CHECK_RESULT(t, mlod_character_type_get_level_error(baked, MLOD_LAYER_MOTION, 0, 0, &e), MLOD_OK);
        CHECK(t, e.baked_bytes == a.baked_palette_bytes); /* one clip */
        {
            size_t size = 0;
            unsigned char* bytes = save(t, baked, &size);
            mlod_character_type* back = NULL;
            mlod_character_type_info c;
            mlod_level_error f;
            CHECK_RESULT(t, load(NULL, bytes, size, NULL, NULL, NULL, &back), MLOD_OK);
            if (back) {
                MLOD_INIT(&c);
                MLOD_INIT(&f);
                CHECK_RESULT(t, mlod_character_type_get_info(back, &c), MLOD_OK);
                CHECK_RESULT(t, mlod_character_type_get_level_error(back, MLOD_LAYER_MOTION, 0, 0, &f), MLOD_OK);
                CHECK(t, c.baked_palette_bytes == a.baked_palette_bytes);
                CHECK(t, f.baked_bytes == e.baked_bytes && f.baked_max_error_m == e.baked_max_error_m &&
                             f.baked_rms_error_m == e.baked_rms_error_m);
            }
            mlod_character_type_destroy(back);
            free(bytes);
        }
    }
    mlod_character_type_destroy(baked);
    mlod_character_type_destroy(none);
}

int main(int argc, char** argv) {
    static const test_case kTests[] = {{"type_cache_round_trip", test_type_cache_round_trip},
                                       {"type_cache_bad", test_type_cache_bad},
                                       {"type_cache_out_of_memory", test_type_cache_out_of_memory},
                                       {"type_cache_compact_skinning", test_type_cache_compact_skinning},
                                       {"type_cache_no_baked_palettes", test_type_cache_no_baked_palettes}};
    return run_tests(argc, argv, kTests, sizeof(kTests) / sizeof(kTests[0]), NULL);
}
