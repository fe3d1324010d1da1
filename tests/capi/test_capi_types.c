/* Character types through mlod.h only (C99): a type built once serves many contexts with
 * identical outputs, a context over types allocates only its pool, a mixed crowd of three
 * types runs under one budget, a clip-less asset stands in its bind pose, and bad arguments
 * and allocation failures are refused as documented. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capi_test_util.h"

#define FOX MLOD_TEST_ASSET_DIR "/fox/Fox.glb"
#define MALE_BASE_MESH MLOD_TEST_ASSET_DIR "/male-base-mesh/male_base_mesh.glb"

static mlod_character_type* make_type(test_state* t, const mlod_asset* asset, counting_heap* heap) {
    mlod_character_type_desc desc;
    mlod_character_type* type = NULL;
    MLOD_INIT(&desc);
    if (heap) desc.allocator = counting_allocator(heap);
    CHECK_RESULT(t, mlod_character_type_create(asset, &desc, MLOD_HEADER_VERSION, &type), MLOD_OK);
    return type;
}

static mlod_context* make_crowd(test_state* t, const mlod_character_type* const* types, uint32_t count,
                                uint32_t max_characters, counting_heap* heap) {
    mlod_context_desc desc;
    mlod_context* ctx = NULL;
    MLOD_INIT(&desc);
    desc.max_characters = max_characters;
    if (heap) desc.allocator = counting_allocator(heap);
    CHECK_RESULT(t, mlod_context_create_for_types(types, count, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_OK);
    return ctx;
}

/* Spawns `count` characters, types in turn, and runs `frames` frames; returns a checksum of
 * every palette and index buffer (FNV-1a over the bytes), 0 on failure. */
static uint64_t run_crowd(test_state* t, mlod_context* ctx, uint32_t type_count, uint32_t count, uint32_t frames,
                          uint64_t budget) {
    mlod_context_info info;
    mlod_frame_desc frame;
    uint64_t hash = 1469598103934665603ull;
    float* palette;
    uint32_t* indices;
    void* scratch;
    uint32_t i, f;
    mlod_character_id ids[64];
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_context_get_info(ctx, &info), MLOD_OK);
    palette = (float*)malloc(sizeof(float) * 16 * info.joint_count);
    indices = (uint32_t*)malloc(sizeof(uint32_t) * info.max_index_count);
    scratch = malloc(info.scratch_size);
    for (i = 0; i < count && i < 64; ++i) {
        mlod_character_desc d;
        MLOD_INIT(&d);
        d.type = i % type_count;
        d.position[0] = 3.0f * (float)(i % 8);
        d.position[2] = 5.0f * (float)(i / 8);
        d.time = 0.1f * (float)i;
        CHECK_RESULT(t, mlod_character_create(ctx, &d, &ids[i]), MLOD_OK);
    }
    for (f = 0; f < frames; ++f) {
        MLOD_INIT(&frame);
        frame.eye[1] = 1.0f;
        frame.eye[2] = -5.0f - 5.0f * (float)f;
        frame.dt = 1.0f / 30.0f;
        if (budget) {
            frame.budget = MLOD_BUDGET_TRIANGLES;
            frame.budget_limit = budget;
        }
        CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_OK);
        CHECK_RESULT(t, mlod_context_update_range(ctx, 0, info.max_characters, scratch, info.scratch_size), MLOD_OK);
        for (i = 0; i < count && i < 64; ++i) {
            uint32_t n = 0, b;
            const unsigned char* bytes;
            CHECK_RESULT(t, mlod_character_write_indices(ctx, ids[i], 4, indices, info.max_index_count, &n), MLOD_OK);
            bytes = (const unsigned char*)indices;
            for (b = 0; b < 4 * n; ++b) hash = (hash ^ bytes[b]) * 1099511628211ull;
            CHECK_RESULT(t, mlod_character_get_palette(ctx, ids[i], palette, info.joint_count), MLOD_OK);
            bytes = (const unsigned char*)palette;
            for (b = 0; b < 16 * 4; ++b) hash = (hash ^ bytes[b]) * 1099511628211ull;  /* the root's matrix */
        }
    }
    free(palette);
    free(indices);
    free(scratch);
    return hash;
}

/* One type, eight contexts: identical outputs; a context allocates only its pool, and the
 * type's build is not repeated (its allocations dwarf a context's). */
static void test_type_shared(test_state* t) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    counting_heap type_heap, heap;
    mlod_character_type* type;
    mlod_character_type_info info;
    mlod_context_info cinfo;
    mlod_context* contexts[8];
    uint64_t hashes[8];
    size_t pool_bytes;
    int c;
    if (!asset) return;
    counting_heap_init(&type_heap);
    type = make_type(t, asset, &type_heap);
    if (!type) goto done;
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_character_type_get_info(type, &info), MLOD_OK);
    CHECK(t, info.joint_count == 19 && info.clip_count == 1 && info.vertex_buffer_size >= 3273);
    CHECK(t, info.max_index_count == 3 * 4672 && info.level_count[0] >= 4 && info.level_count[1] >= 4);
    for (c = 0; c < 8; ++c) {
        counting_heap_init(&heap);
        contexts[c] = make_crowd(t, (const mlod_character_type* const*)&type, 1, 32, &heap);
        if (!contexts[c]) goto done;
        MLOD_INIT(&cinfo);
        CHECK_RESULT(t, mlod_context_get_info(contexts[c], &cinfo), MLOD_OK);
        CHECK(t, cinfo.type_count == 1 && cinfo.joint_count == 19);
        /* The pool: per-character state and palette, the handle and the budget's scratch. */
        pool_bytes = 32u * (cinfo.state_bytes_per_character + cinfo.palette_bytes_per_character + 64u) + 16384u;
        CHECK(t, heap.live_bytes <= pool_bytes);
        CHECK(t, heap.total_allocs <= 16);
        CHECK(t, heap.live_bytes * 10 < type_heap.live_bytes);
    }
    for (c = 0; c < 8; ++c) hashes[c] = run_crowd(t, contexts[c], 1, 32, 8, 0);
    for (c = 1; c < 8; ++c) CHECK(t, hashes[c] == hashes[0]);
    for (c = 0; c < 8; ++c) CHECK_RESULT(t, mlod_context_destroy(contexts[c]), MLOD_OK);
    /* The legacy one-asset context gives the same outputs as a context over a type. */
    {
        mlod_context_desc desc;
        mlod_context* legacy = NULL;
        MLOD_INIT(&desc);
        desc.max_characters = 32;
        CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &legacy), MLOD_OK);
        if (legacy) CHECK(t, run_crowd(t, legacy, 1, 32, 8, 0) == hashes[0]);
        mlod_context_destroy(legacy);
    }
done:
    CHECK_RESULT(t, mlod_character_type_destroy(type), MLOD_OK);
    CHECK(t, type_heap.live_blocks == 0);
    mlod_asset_destroy(asset);
}

/* Three bundled types in one context under one triangle budget. */
static void test_type_mixed(test_state* t) {
    const char* paths[3] = {CESIUM_MAN, FOX, RIGGED_FIGURE};
    const char* keys[3] = {"CesiumMan", "Fox", "RiggedFigure"};
    mlod_asset* assets[3] = {NULL, NULL, NULL};
    mlod_character_type* types[3] = {NULL, NULL, NULL};
    mlod_context* ctx = NULL;
    mlod_context_info info;
    mlod_frame_stats stats;
    uint32_t histogram[256], total = 0, i;
    uint64_t full = 0;
    for (i = 0; i < 3; ++i) {
        assets[i] = load_plain(t, paths[i]);
        if (!assets[i]) goto done;
        types[i] = default_type(t, assets[i], keys[i], NULL);
        if (!types[i]) goto done;
    }
    ctx = make_crowd(t, (const mlod_character_type* const*)types, 3, 30, NULL);
    if (!ctx) goto done;
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_context_get_info(ctx, &info), MLOD_OK);
    CHECK(t, info.type_count == 3 && info.joint_count == 24);
    run_crowd(t, ctx, 3, 30, 1, 0);
    MLOD_INIT(&stats);
    CHECK_RESULT(t, mlod_context_get_stats(ctx, &stats), MLOD_OK);
    full = stats.full_triangles;
    CHECK(t, stats.characters == 30 && full == 10u * (4672u + 576u + 256u));
    /* Same crowd again under a budget of a third of full detail: the budget holds across types. */
    mlod_context_destroy(ctx);
    ctx = make_crowd(t, (const mlod_character_type* const*)types, 3, 30, NULL);
    if (!ctx) goto done;
    run_crowd(t, ctx, 3, 30, 3, full / 3);
    MLOD_INIT(&stats);
    CHECK_RESULT(t, mlod_context_get_stats(ctx, &stats), MLOD_OK);
    CHECK(t, stats.budget_feasible && stats.triangles <= full / 3);
    CHECK_RESULT(t, mlod_context_get_level_histogram(ctx, MLOD_LAYER_MESH, histogram, 256), MLOD_OK);
    for (i = 0; i < info.level_count[MLOD_LAYER_MESH]; ++i) total += histogram[i];
    CHECK(t, total == 30);
done:
    mlod_context_destroy(ctx);
    for (i = 0; i < 3; ++i) {
        mlod_character_type_destroy(types[i]);
        mlod_asset_destroy(assets[i]);
    }
}

/* A clip-less asset: one clip (its bind pose), one skeleton and motion level; the
 * characters' palettes are the identity. The old one-asset context accepts it too. */
static void test_type_clipless(test_state* t) {
    mlod_asset* asset = load_plain(t, MALE_BASE_MESH);
    mlod_character_type* type = NULL;
    mlod_character_type_info info;
    mlod_context* ctx = NULL;
    mlod_context_desc desc;
    mlod_character_desc d;
    mlod_character_id id = 0;
    mlod_frame_desc frame;
    float palette[16 * 64];
    void* scratch = NULL;
    mlod_context_info cinfo;
    float worst = 0.0f;
    uint32_t j;
    if (!asset) return;
    type = make_type(t, asset, NULL);
    if (!type) goto done;
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_character_type_get_info(type, &info), MLOD_OK);
    CHECK(t, info.clip_count == 1 && info.level_count[MLOD_LAYER_SKELETON] == 1);
    CHECK(t, info.level_count[MLOD_LAYER_MOTION] == 1 && info.level_count[MLOD_LAYER_MESH] > 1);
    MLOD_INIT(&desc);
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_OK);
    if (!ctx) goto done;
    MLOD_INIT(&cinfo);
    CHECK_RESULT(t, mlod_context_get_info(ctx, &cinfo), MLOD_OK);
    MLOD_INIT(&d);
    d.clip = 1;
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &id), MLOD_ERROR_INVALID_ARGUMENT);
    d.clip = 0;
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &id), MLOD_OK);
    MLOD_INIT(&frame);
    frame.dt = 0.5f;
    scratch = malloc(cinfo.scratch_size);
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_OK);
    CHECK_RESULT(t, mlod_context_update_range(ctx, 0, cinfo.max_characters, scratch, cinfo.scratch_size), MLOD_OK);
    CHECK(t, cinfo.joint_count <= 64);
    CHECK_RESULT(t, mlod_character_get_palette(ctx, id, palette, 64), MLOD_OK);
    for (j = 0; j < 16 * cinfo.joint_count; ++j) {
        const float expected = (j % 16) % 5 == 0 ? 1.0f : 0.0f;
        const float e = (float)fabs(palette[j] - expected);
        if (e > worst) worst = e;
    }
    CHECK(t, worst < 1e-4f);
done:
    free(scratch);
    mlod_context_destroy(ctx);
    mlod_character_type_destroy(type);
    mlod_asset_destroy(asset);
}

static void test_type_bad_arguments(test_state* t) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    mlod_character_type* type = NULL;
    mlod_character_type_desc tdesc;
    mlod_context_desc desc;
    mlod_context* ctx = NULL;
    mlod_character_type_info info;
    captured_log log;
    const mlod_character_type* list[2];
    int fake = 0;
    if (!asset) return;
    captured_log_init(&log);
    MLOD_INIT(&tdesc);
    tdesc.logger = capturing_logger(&log);
    CHECK_RESULT(t, mlod_character_type_create(NULL, &tdesc, MLOD_HEADER_VERSION, &type), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_character_type_create(asset, NULL, MLOD_HEADER_VERSION, &type), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_character_type_create(asset, &tdesc, MLOD_HEADER_VERSION, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_character_type_create(asset, &tdesc, MLOD_MAKE_VERSION(9, 0, 0), &type),
                 MLOD_ERROR_VERSION_MISMATCH);
    tdesc.level_count[MLOD_LAYER_MESH] = 256;
    CHECK_RESULT(t, mlod_character_type_create(asset, &tdesc, MLOD_HEADER_VERSION, &type), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "mesh level count 256"));
    tdesc.level_count[MLOD_LAYER_MESH] = 0;
    tdesc.struct_size = 0;
    CHECK_RESULT(t, mlod_character_type_create(asset, &tdesc, MLOD_HEADER_VERSION, &type), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, type == NULL);
    type = make_type(t, asset, NULL);
    if (!type) goto done;
    CHECK_RESULT(t, mlod_character_type_get_info(type, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_character_type_get_info((const mlod_character_type*)(void*)&fake, &info),
                 MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_character_type_get_vertex_buffer(type, NULL, NULL, NULL, NULL, NULL, 10),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_character_type_destroy((mlod_character_type*)(void*)&fake), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_character_type_destroy(NULL), MLOD_OK);

    MLOD_INIT(&desc);
    desc.logger = capturing_logger(&log);
    list[0] = type;
    list[1] = (const mlod_character_type*)(void*)&fake;
    CHECK_RESULT(t, mlod_context_create_for_types(list, 1, NULL, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_context_create_for_types(list, 0, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_context_create_for_types(NULL, 1, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_context_create_for_types(list, 2, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_HANDLE);
    CHECK(t, captured_log_contains(&log, "types[1] is NULL or not a character type"));
    CHECK_RESULT(t, mlod_context_create_for_types(list, 1, &desc, MLOD_MAKE_VERSION(9, 0, 0), &ctx),
                 MLOD_ERROR_VERSION_MISMATCH);
    desc.level_count[0] = 3;
    CHECK_RESULT(t, mlod_context_create_for_types(list, 1, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "the character types hold their build options"));
    desc.level_count[0] = 0;
    desc.hysteresis = 0.2f;  /* 0.2 * (at least 4) levels >= 0.5 */
    CHECK_RESULT(t, mlod_context_create_for_types(list, 1, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, ctx == NULL);
done:
    mlod_character_type_destroy(type);
    mlod_asset_destroy(asset);
}

/* Every allocation of a type build and of a context creation may fail: OUT_OF_MEMORY,
 * nothing leaked, nothing returned. */
static void test_type_out_of_memory(test_state* t) {
    mlod_asset* asset = load_plain(t, RIGGED_FIGURE);
    counting_heap heap;
    mlod_character_type* type = NULL;
    mlod_character_type_desc tdesc;
    mlod_context_desc desc;
    mlod_context* ctx = NULL;
    long total, step;
    if (!asset) return;
    counting_heap_init(&heap);
    type = make_type(t, asset, &heap);
    total = heap.total_allocs;
    CHECK(t, total > 10);
    for (step = 0; step < total; step = step < 16 ? step + 1 : step * 3 / 2) {
        counting_heap h;
        mlod_character_type* failed = NULL;
        counting_heap_init(&h);
        h.fail_after = step;
        MLOD_INIT(&tdesc);
        tdesc.allocator = counting_allocator(&h);
        CHECK_RESULT(t, mlod_character_type_create(asset, &tdesc, MLOD_HEADER_VERSION, &failed), MLOD_ERROR_OUT_OF_MEMORY);
        CHECK(t, failed == NULL && h.live_blocks == 0);
    }
    for (step = 0; step < 12; ++step) {
        counting_heap h;
        counting_heap_init(&h);
        h.fail_after = step;
        MLOD_INIT(&desc);
        desc.max_characters = 8;
        desc.mesh_mode = MLOD_CROWD_MESH_INCREMENTAL;
        desc.allocator = counting_allocator(&h);
        ctx = NULL;
        {
            const mlod_result r =
                mlod_context_create_for_types((const mlod_character_type* const*)&type, 1, &desc, MLOD_HEADER_VERSION, &ctx);
            if (r == MLOD_OK) {  /* every allocation made: the sweep is complete */
                mlod_context_destroy(ctx);
                CHECK(t, h.live_blocks == 0);
                break;
            }
            CHECK_RESULT(t, r, MLOD_ERROR_OUT_OF_MEMORY);
            CHECK(t, ctx == NULL && h.live_blocks == 0);
        }
    }
    CHECK(t, step > 4);
    mlod_character_type_destroy(type);
    CHECK(t, heap.live_blocks == 0);
    mlod_asset_destroy(asset);
}

/* One reader for every versioned struct: a struct_size that ends inside a field is refused
 * (in and out), an older caller's shorter struct reads its missing fields as zero, a newer
 * caller's longer struct has its unknown tail ignored. */
static void test_versioned_struct_sizes(test_state* t) {
    mlod_asset* asset = load_plain(t, RIGGED_FIGURE);
    mlod_character_type* type = NULL;
    mlod_context* ctx = NULL;
    mlod_context_desc desc;
    mlod_context_info info;
    mlod_character_desc d;
    mlod_character_id id = 0;
    captured_log log;
    struct {
        mlod_character_desc desc;
        uint32_t future[4]; /* a newer header's fields */
    } newer;
    if (!asset) return;
    captured_log_init(&log);
    type = make_type(t, asset, NULL);
    if (!type) goto done;
    MLOD_INIT(&desc);
    desc.max_characters = 4;
    desc.logger = capturing_logger(&log);
    CHECK_RESULT(t, mlod_context_create_for_types((const mlod_character_type* const*)&type, 1, &desc,
                                                  MLOD_HEADER_VERSION, &ctx), MLOD_OK);
    if (!ctx) goto done;
    /* In: 6 bytes end inside `clip`; offsetof(position) + 4 inside the position array. */
    MLOD_INIT(&d);
    d.struct_size = 6;
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &id), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "desc->struct_size is 6, which ends inside a field"));
    d.struct_size = (uint32_t)(offsetof(mlod_character_desc, position) + 4);
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &id), MLOD_ERROR_INVALID_ARGUMENT);
    /* An older caller that stops before `type`: type reads as 0; position still read. */
    MLOD_INIT(&d);
    d.position[0] = 3.0f;
    d.type = 7; /* past the caller's struct_size: never read */
    d.struct_size = (uint32_t)offsetof(mlod_character_desc, type);
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &id), MLOD_OK);
    /* A newer caller's unknown fields are ignored. */
    memset(&newer, 0xFF, sizeof(newer));
    MLOD_INIT(&newer.desc);
    newer.desc.struct_size = (uint32_t)sizeof(newer);
    CHECK_RESULT(t, mlod_character_create(ctx, &newer.desc, &id), MLOD_OK);
    /* Out: a size inside level_count is refused and nothing is written; an older one gets its prefix. */
    memset(&info, 0xAB, sizeof(info));
    info.struct_size = (uint32_t)(offsetof(mlod_context_info, level_count) + 4);
    CHECK_RESULT(t, mlod_context_get_info(ctx, &info), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, info.max_characters == 0xABABABABu);
    info.struct_size = (uint32_t)offsetof(mlod_context_info, type_count);
    CHECK_RESULT(t, mlod_context_get_info(ctx, &info), MLOD_OK);
    CHECK(t, info.max_characters == 4 && info.live_characters == 2 && info.type_count == 0xABABABABu);
    CHECK(t, info.struct_size == (uint32_t)offsetof(mlod_context_info, type_count));
done:
    mlod_context_destroy(ctx);
    mlod_character_type_destroy(type);
    mlod_asset_destroy(asset);
}

int main(int argc, char** argv) {
    static const test_case kTests[] = {{"type_shared", test_type_shared},
                                       {"type_mixed", test_type_mixed},
                                       {"type_clipless", test_type_clipless},
                                       {"type_bad_arguments", test_type_bad_arguments},
                                       {"type_out_of_memory", test_type_out_of_memory},
                                       {"versioned_struct_sizes", test_versioned_struct_sizes}};
    return run_tests(argc, argv, kTests, sizeof(kTests) / sizeof(kTests[0]), NULL);
}
