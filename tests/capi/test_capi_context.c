/* The crowd context through mlod.h only (C99): a crowd runs frames with no allocation,
 * LoD follows distance, outputs are consistent, ids are checked, every bad argument fails
 * as documented, and creation survives running out of memory at any point. Run with no
 * argument for every test, or with a test name (ctest registers each). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capi_test_util.h"


/* CesiumMan's default type, built (or loaded: default_type) once per process and shared by the
 * contexts of a test; main destroys it after the test. */
static mlod_character_type* g_cesium_type = NULL;

static const mlod_character_type* const* cesium_type(test_state* t, const mlod_asset* asset) {
    if (!g_cesium_type) g_cesium_type = default_type(t, asset, "CesiumMan", NULL);
    return (const mlod_character_type* const*)&g_cesium_type;
}

/* A context over CesiumMan's shared type; with a counting heap, one built from the asset by
 * mlod_context_create (the heap then sees the type build's allocations, as the sweep counts). */
static mlod_context* make_context(test_state* t, const mlod_asset* asset, uint32_t max_characters, uint32_t mesh_mode,
                                  counting_heap* heap, captured_log* log) {
    mlod_context_desc desc;
    mlod_context* ctx = NULL;
    MLOD_INIT(&desc);
    desc.max_characters = max_characters;
    desc.mesh_mode = mesh_mode;
    desc.metric = MLOD_LOD_DISTANCE; /* these tests follow the distance ranges (screen error: context_screen_error) */
    if (heap) desc.allocator = counting_allocator(heap);
    if (log) desc.logger = capturing_logger(log);
    if (heap) CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_OK);
    else if (cesium_type(t, asset)[0])
        CHECK_RESULT(t, mlod_context_create_for_types(cesium_type(t, asset), 1, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_OK);
    return ctx;
}

static void frame_at(mlod_frame_desc* f, float x, float y, float z, float dt) {
    MLOD_INIT(f);
    f->eye[0] = x;
    f->eye[1] = y;
    f->eye[2] = z;
    f->dt = dt;
}

/* 30 characters in a row from 1 to 117 m, 60 frames with a camera walking along them. */
static void crowd_mode(test_state* t, uint32_t mesh_mode) {
    enum { kCount = 30 };
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    counting_heap heap;
    mlod_context* ctx;
    mlod_context_info info;
    mlod_character_id ids[kCount];
    mlod_frame_desc frame;
    mlod_frame_stats stats;
    void* scratch = NULL;
    float *positions = NULL, *interleaved = NULL, *palette = NULL, *bind = NULL;
    uint32_t* indices = NULL;
    uint16_t* indices16 = NULL;
    uint32_t histogram[256];
    uint32_t i, f, count = 0, count16 = 0, previous_triangles = 0xFFFFFFFFu;
    long allocs_after_create;
    mlod_allocator allocator;
    mlod_character_type* type;
    counting_heap_init(&heap);
    /* Type and context both draw from the heap, so any allocation a frame makes shows. */
    allocator = counting_allocator(&heap);
    type = asset ? default_type(t, asset, "CesiumMan", &allocator) : NULL;
    ctx = NULL;
    if (type) {
        mlod_context_desc desc;
        MLOD_INIT(&desc);
        desc.max_characters = kCount;
        desc.mesh_mode = mesh_mode;
        desc.metric = MLOD_LOD_DISTANCE;
        desc.allocator = allocator;
        CHECK_RESULT(t, mlod_context_create_for_types((const mlod_character_type* const*)&type, 1, &desc,
                                                      MLOD_HEADER_VERSION, &ctx), MLOD_OK);
    }
    if (!ctx) goto done;
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_context_get_info(ctx, &info), MLOD_OK);
    CHECK(t, info.max_characters == kCount && info.live_characters == 0 && info.joint_count == 19);
    CHECK(t, info.vertex_buffer_size >= 3273 && info.max_index_count == 3 * 4672);
    /* The default levels: several per layer (every skeleton error step, geometric mesh and motion levels). */
    CHECK(t, info.level_count[0] >= 4 && info.level_count[1] >= 4 && info.level_count[2] >= 4);
    CHECK(t, info.level_count[0] <= 255 && info.level_count[1] <= 255 && info.level_count[2] <= 255);
    CHECK(t, info.scratch_size > 0 && info.isa >= MLOD_ISA_SCALAR);
    if (mesh_mode == MLOD_CROWD_MESH_SHARED_LEVELS) CHECK(t, info.state_bytes_per_character <= 512);
    for (i = 0; i < kCount; ++i) {
        mlod_character_desc d;
        MLOD_INIT(&d);
        d.position[0] = 1.0f + 4.0f * (float)i;
        d.time = 0.05f * (float)i;
        d.flags = (i % 4 == 0) ? MLOD_CHARACTER_VIEW_DEPENDENT : 0u;
        CHECK_RESULT(t, mlod_character_create(ctx, &d, &ids[i]), MLOD_OK);
    }
    scratch = malloc(info.scratch_size);
    positions = (float*)malloc(sizeof(float) * 3 * info.vertex_buffer_size);
    interleaved = (float*)calloc((size_t)8 * info.vertex_buffer_size, sizeof(float));
    bind = (float*)malloc(sizeof(float) * 3 * info.vertex_buffer_size);
    palette = (float*)malloc(sizeof(float) * 16 * info.joint_count);
    indices = (uint32_t*)malloc(sizeof(uint32_t) * info.max_index_count);
    indices16 = (uint16_t*)malloc(sizeof(uint16_t) * info.max_index_count);
    CHECK_RESULT(t, mlod_context_get_vertex_buffer(ctx, bind, NULL, NULL, NULL, NULL, info.vertex_buffer_size), MLOD_OK);
    allocs_after_create = heap.total_allocs;
    for (f = 0; f < 60; ++f) {
        frame_at(&frame, -20.0f + (float)f, 1.7f, 3.0f, 1.0f / 30.0f);
        CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_OK);
        CHECK_RESULT(t, mlod_context_update_range(ctx, 0, 13, scratch, info.scratch_size), MLOD_OK);
        CHECK_RESULT(t, mlod_context_update_range(ctx, 13, kCount - 13, scratch, info.scratch_size), MLOD_OK);
    }
    CHECK(t, heap.total_allocs == allocs_after_create); /* frames allocate nothing */

    /* Per character: levels never get finer with distance (the camera ends at x = 39). */
    for (i = 0; i < kCount; ++i) {
        mlod_character_lod lod;
        MLOD_INIT(&lod);
        CHECK_RESULT(t, mlod_character_get_lod(ctx, ids[i], &lod), MLOD_OK);
        CHECK(t, lod.kept_joints >= 1 && lod.kept_joints <= info.joint_count);
        if (1.0f + 4.0f * (float)i > 39.0f) {
            CHECK(t, lod.triangles <= previous_triangles);
            previous_triangles = lod.triangles;
        }
        CHECK_RESULT(t, mlod_character_write_indices(ctx, ids[i], 4, indices, info.max_index_count, &count), MLOD_OK);
        CHECK_RESULT(t, mlod_character_write_indices(ctx, ids[i], 2, indices16, info.max_index_count, &count16),
                     MLOD_OK);
        CHECK(t, count == 3 * lod.triangles && count16 == count);
        CHECK(t, count == 0 || (indices[0] == indices16[0] && indices[count - 1] == indices16[count - 1]));
    }
    CHECK(t, previous_triangles < 4672); /* the far end is reduced */

    /* Skinning into a tight and an interleaved buffer gives the same positions. */
    CHECK_RESULT(t,
                 mlod_character_skin(ctx, ids[kCount - 1], scratch, info.scratch_size, positions, 12, NULL, 0,
                                     info.vertex_buffer_size),
                 MLOD_OK);
    CHECK_RESULT(t,
                 mlod_character_skin(ctx, ids[kCount - 1], scratch, info.scratch_size, interleaved, 32,
                                     interleaved + 3, 32, info.vertex_buffer_size),
                 MLOD_OK);
    CHECK_RESULT(t, mlod_character_write_indices(ctx, ids[kCount - 1], 4, indices, info.max_index_count, &count),
                 MLOD_OK);
    {
        int same = 1, unit = 1, moved = 0;
        for (i = 0; i < count; ++i) {
            const uint32_t v = indices[i];
            const float* p = positions + 3 * v;
            const float* q = interleaved + 8 * v;
            const float nl = sqrtf(q[3] * q[3] + q[4] * q[4] + q[5] * q[5]);
            same &= p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
            unit &= nl > 0.5f && nl < 1.01f; /* blended normals (the default): the blend's shrink only */
            moved |= fabsf(p[0] - bind[3 * v]) > 1e-4f || fabsf(p[2] - bind[3 * v + 2]) > 1e-4f;
        }
        CHECK(t, same && unit && moved);
    }
    CHECK_RESULT(t, mlod_character_get_palette(ctx, ids[0], palette, info.joint_count), MLOD_OK);
    CHECK(t, palette[15] == 1.0f); /* column-major 4x4: the last element of an affine matrix */

    MLOD_INIT(&stats);
    CHECK_RESULT(t, mlod_context_get_stats(ctx, &stats), MLOD_OK);
    CHECK(t, stats.characters == kCount && stats.full_joints == 19u * kCount && stats.full_triangles == 4672u * kCount);
    CHECK(t, stats.joints < stats.full_joints && stats.triangles < stats.full_triangles);
    for (i = 0; i < MLOD_LAYER_COUNT; ++i) {
        uint32_t l, total = 0;
        CHECK_RESULT(t, mlod_context_get_level_histogram(ctx, i, histogram, 256), MLOD_OK);
        for (l = 0; l < info.level_count[i]; ++l) total += histogram[l];
        CHECK(t, total == kCount);
        /* Near characters at full detail, farther ones coarser (the farthest reach their posed
           coarse levels only after their update interval: not asserted here). */
        CHECK(t, histogram[0] > 0 && histogram[0] < kCount);
    }
    CHECK(t, heap.total_allocs == allocs_after_create);
done:
    free(scratch);
    free(positions);
    free(interleaved);
    free(bind);
    free(palette);
    free(indices);
    free(indices16);
    CHECK_RESULT(t, mlod_context_destroy(ctx), MLOD_OK);
    mlod_character_type_destroy(type);
    CHECK(t, heap.live_blocks == 0 && heap.size_mismatches == 0);
    mlod_asset_destroy(asset);
}

static void test_context_crowd(test_state* t) {
    crowd_mode(t, MLOD_CROWD_MESH_SHARED_LEVELS);
    crowd_mode(t, MLOD_CROWD_MESH_INCREMENTAL);
}

static void test_context_budget(test_state* t) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    mlod_context* ctx = asset ? make_context(t, asset, 10, 0, NULL, NULL) : NULL;
    mlod_context_info info;
    mlod_frame_desc frame;
    mlod_frame_stats stats;
    void* scratch = NULL;
    uint32_t i;
    if (!ctx) goto done;
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_context_get_info(ctx, &info), MLOD_OK);
    scratch = malloc(info.scratch_size);
    for (i = 0; i < 10; ++i) {
        mlod_character_desc d;
        mlod_character_id id;
        MLOD_INIT(&d);
        d.position[2] = 0.2f * (float)i;
        CHECK_RESULT(t, mlod_character_create(ctx, &d, &id), MLOD_OK);
    }
    frame_at(&frame, 0.0f, 0.0f, 0.0f, 0.0f);
    frame.budget = MLOD_BUDGET_TRIANGLES;
    frame.budget_limit = 10u * 4672u / 2u;
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_OK);
    CHECK_RESULT(t, mlod_context_update_range(ctx, 0, 10, scratch, info.scratch_size), MLOD_OK);
    MLOD_INIT(&stats);
    CHECK_RESULT(t, mlod_context_get_stats(ctx, &stats), MLOD_OK);
    CHECK(t, stats.budget_feasible == 1 && stats.triangles <= frame.budget_limit && stats.budget_demoted > 0);
    frame.budget_limit = 1;
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_OK);
    CHECK_RESULT(t, mlod_context_update_range(ctx, 0, 10, scratch, info.scratch_size), MLOD_OK);
    CHECK_RESULT(t, mlod_context_get_stats(ctx, &stats), MLOD_OK);
    CHECK(t, stats.budget_feasible == 0);
done:
    free(scratch);
    mlod_context_destroy(ctx);
    mlod_asset_destroy(asset);
}

static void test_context_ids(test_state* t) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    captured_log log;
    mlod_context* ctx;
    mlod_context* other;
    mlod_character_desc d;
    mlod_character_id a = MLOD_CHARACTER_NONE, b = MLOD_CHARACTER_NONE, c = MLOD_CHARACTER_NONE;
    mlod_character_lod lod;
    captured_log_init(&log);
    ctx = asset ? make_context(t, asset, 2, 0, NULL, &log) : NULL;
    other = asset ? make_context(t, asset, 2, 0, NULL, NULL) : NULL;
    if (!ctx || !other) goto done;
    MLOD_INIT(&d);
    MLOD_INIT(&lod);
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &a), MLOD_OK);
    CHECK(t, a != MLOD_CHARACTER_NONE);
    CHECK_RESULT(t, mlod_character_destroy(ctx, a), MLOD_OK);
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &b), MLOD_OK);
    CHECK(t, a != b);
    CHECK_RESULT(t, mlod_character_get_lod(ctx, a, &lod), MLOD_ERROR_INVALID_HANDLE);
    CHECK(t, captured_log_contains(&log, "stale"));
    CHECK_RESULT(t, mlod_character_destroy(ctx, a), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_character_set(ctx, a, &d), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_character_get_lod(ctx, MLOD_CHARACTER_NONE, &lod), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_character_get_lod(ctx, b ^ 0xFFFFull, &lod), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_character_get_lod(ctx, b + (7ull << 32), &lod), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_character_create(other, &d, &c), MLOD_OK);
    CHECK_RESULT(t, mlod_character_get_lod(ctx, c + (3ull << 32), &lod), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_character_get_lod(ctx, b, &lod), MLOD_OK);
    CHECK_RESULT(t, mlod_character_get_lod((const mlod_context*)asset, b, &lod), MLOD_ERROR_INVALID_HANDLE);
    {   /* get -> change one field -> set round trip; a stale id and a NULL output fail */
        mlod_character_desc got, moved;
        MLOD_INIT(&got);
        d.position[0] = 12.5f;
        d.lod_bias = -1.0f;
        d.flags = MLOD_CHARACTER_CLAMP;
        CHECK_RESULT(t, mlod_character_set(ctx, b, &d), MLOD_OK);
        CHECK_RESULT(t, mlod_character_get(ctx, b, &got), MLOD_OK);
        CHECK(t, got.position[0] == 12.5f && got.lod_bias == -1.0f && got.flags == MLOD_CHARACTER_CLAMP);
        /* radius 0 reads back as the type's reach from its origin (CesiumMan: about its height), not 1 */
        CHECK(t, got.speed == 1.0f && got.radius > 1.2f && got.radius < 2.5f && got.clip == 0);
        moved = got;
        moved.position[2] = 3.0f;
        CHECK_RESULT(t, mlod_character_set(ctx, b, &moved), MLOD_OK);
        CHECK_RESULT(t, mlod_character_get(ctx, b, &got), MLOD_OK);
        CHECK(t, got.position[2] == 3.0f && got.time == moved.time);
        CHECK_RESULT(t, mlod_character_get(ctx, a, &got), MLOD_ERROR_INVALID_HANDLE);
        CHECK_RESULT(t, mlod_character_get(ctx, b, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    }
done:
    CHECK_RESULT(t, mlod_context_destroy(ctx), MLOD_OK);
    CHECK_RESULT(t, mlod_context_destroy(other), MLOD_OK);
    CHECK_RESULT(t, mlod_context_destroy(NULL), MLOD_OK);
    CHECK_RESULT(t, mlod_context_destroy((mlod_context*)asset), MLOD_ERROR_INVALID_HANDLE);
    mlod_asset_destroy(asset);
}

static void test_context_bad_arguments(test_state* t) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    captured_log log;
    mlod_context_desc desc;
    mlod_mesh_lod_desc mesh;
    mlod_context* ctx = NULL;
    mlod_context_info info;
    mlod_character_desc d;
    mlod_character_id id = MLOD_CHARACTER_NONE;
    mlod_frame_desc frame;
    mlod_character_lod lod;
    mlod_frame_stats stats;
    uint32_t histogram[8], count = 7;
    unsigned char scratch[1];
    float positions[3];
    uint32_t indices[3];
    captured_log_init(&log);
    if (!asset) return;
    MLOD_INIT(&desc);
    desc.logger = capturing_logger(&log);
    CHECK_RESULT(t, mlod_context_create(NULL, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_context_create(asset, NULL, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION + (1u << 24), &ctx),
                 MLOD_ERROR_VERSION_MISMATCH);
    desc.mesh_mode = 9;
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "mesh_mode 9"));
    desc.mesh_mode = 0;
    desc.metric = 5;
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    desc.metric = 0;
    desc.range_near[1] = 50.0f;
    desc.range_far[1] = 10.0f;
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    desc.range_near[1] = desc.range_far[1] = 0.0f;
    desc.level_count[2] = 300;
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    desc.level_count[2] = 0;
    desc.hysteresis = 0.4f;
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    desc.hysteresis = 0.0f;
    desc.full_detail_layers = 0x10u;
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    desc.full_detail_layers = 0;
    desc.flags = 0x80u;
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    desc.flags = 0;
    desc.isa = 17;
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    desc.isa = 0;
    MLOD_INIT(&mesh);
    mesh.cost = 12;
    desc.mesh = &mesh;
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    mesh.cost = 0;
    mesh.tau = -1.0f;
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    desc.mesh = NULL;
    desc.struct_size = 0;
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, ctx == NULL);
    desc.struct_size = sizeof(desc);
    desc.max_characters = 1;
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_OK);
    if (!ctx) goto done;

    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_context_get_info(ctx, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    info.struct_size = 4;
    CHECK_RESULT(t, mlod_context_get_info(ctx, &info), MLOD_ERROR_INVALID_ARGUMENT);
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_context_get_info(ctx, &info), MLOD_OK);
    MLOD_INIT(&d);
    CHECK_RESULT(t, mlod_character_create(ctx, NULL, &id), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_character_create(ctx, &d, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    d.clip = 3;
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &id), MLOD_ERROR_INVALID_ARGUMENT);
    d.clip = 0;
    d.position[1] = NAN;
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &id), MLOD_ERROR_INVALID_ARGUMENT);
    d.position[1] = 0.0f;
    d.radius = -1.0f;
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &id), MLOD_ERROR_INVALID_ARGUMENT);
    d.radius = 0.0f;
    d.lod_bias = 17.0f;
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &id), MLOD_ERROR_INVALID_ARGUMENT);
    d.lod_bias = 0.0f;
    d.flags = 0x100u;
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &id), MLOD_ERROR_INVALID_ARGUMENT);
    d.flags = 0;
    d.struct_size = 0;
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &id), MLOD_ERROR_INVALID_ARGUMENT);
    d.struct_size = sizeof(d);
    CHECK(t, id == MLOD_CHARACTER_NONE);
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &id), MLOD_OK);
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &id), MLOD_ERROR_LIMIT_EXCEEDED); /* pool of 1 is full */
    CHECK(t, captured_log_contains(&log, "pool is full"));
    d.speed = INFINITY;
    CHECK_RESULT(t, mlod_character_set(ctx, id, &d), MLOD_ERROR_INVALID_ARGUMENT);

    frame_at(&frame, 0.0f, 0.0f, 0.0f, -0.1f);
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_ERROR_INVALID_ARGUMENT);
    frame_at(&frame, INFINITY, 0.0f, 0.0f, 0.1f);
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_ERROR_INVALID_ARGUMENT);
    frame_at(&frame, 0.0f, 0.0f, 0.0f, 0.1f);
    frame.budget = 8;
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_ERROR_INVALID_ARGUMENT);
    frame.budget = 0;
    /* The off-axis fields: a unit forward and a width > 0, together (all 0: none). */
    frame.forward[2] = 0.5f;
    frame.viewport_width = 1920.0f;
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "not a finite unit vector"));
    frame.forward[2] = 1.0f;
    frame.viewport_width = 0.0f;
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_ERROR_INVALID_ARGUMENT);
    frame.forward[2] = 0.0f;
    frame.viewport_width = 1920.0f;
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "without a forward direction"));
    /* A size that ends inside the view is refused; one with forward but not the width reads width 0. */
    frame.forward[2] = 1.0f;
    frame.struct_size = (uint32_t)offsetof(mlod_frame_desc, forward) + 4;
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_ERROR_INVALID_ARGUMENT);
    frame.struct_size = (uint32_t)offsetof(mlod_frame_desc, viewport_width);
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "viewport_width 0"));
    frame.viewport_width = 1920.0f;
    frame.struct_size = 8;
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    frame.struct_size = sizeof(frame);
    CHECK_RESULT(t, mlod_context_begin_frame(NULL, &frame), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_OK); /* with a valid forward and width */
    CHECK_RESULT(t, mlod_context_update_range(ctx, 0, 2, scratch, sizeof(scratch)), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_context_update_range(ctx, 0, 1, scratch, sizeof(scratch)), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_context_update_range(ctx, 0, 1, NULL, info.scratch_size), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "scratch"));

    MLOD_INIT(&lod);
    CHECK_RESULT(t, mlod_character_get_lod(ctx, id, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    lod.struct_size = 4;
    CHECK_RESULT(t, mlod_character_get_lod(ctx, id, &lod), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_character_get_palette(ctx, id, positions, 1), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_character_get_palette(ctx, id, NULL, 100), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_character_write_indices(ctx, id, 3, indices, 3, &count), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_character_write_indices(ctx, id, 4, indices, 3, &count), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_character_write_indices(ctx, id, 4, NULL, 100000, &count), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, count == 7);
    CHECK_RESULT(t, mlod_character_skin(ctx, id, scratch, sizeof(scratch), positions, 12, NULL, 0, 1),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_character_skin(ctx, id, NULL, 0, NULL, 12, NULL, 0, info.vertex_buffer_size),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_character_skin(ctx, id, NULL, 0, positions, 8, NULL, 0, info.vertex_buffer_size),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_character_skin(ctx, id, NULL, 0, positions, 12, NULL, 0, info.vertex_buffer_size),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_context_get_vertex_buffer(ctx, positions, NULL, NULL, NULL, NULL, 1),
                 MLOD_ERROR_INVALID_ARGUMENT);
    MLOD_INIT(&stats);
    CHECK_RESULT(t, mlod_context_get_stats(ctx, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    stats.struct_size = 2;
    CHECK_RESULT(t, mlod_context_get_stats(ctx, &stats), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_context_get_level_histogram(ctx, 3, histogram, 8), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_context_get_level_histogram(ctx, 0, histogram, 2), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_context_get_level_histogram(ctx, 0, NULL, 8), MLOD_ERROR_INVALID_ARGUMENT);
done:
    mlod_context_destroy(ctx);
    mlod_asset_destroy(asset);
}

/* Creation fails cleanly (OUT_OF_MEMORY, nothing leaked) wherever the allocator gives out. */
static void test_context_out_of_memory(test_state* t) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    counting_heap heap;
    mlod_context_desc desc;
    mlod_context* ctx = NULL;
    long total, step;
    if (!asset) return;
    counting_heap_init(&heap);
    ctx = make_context(t, asset, 8, MLOD_CROWD_MESH_INCREMENTAL, &heap, NULL);
    total = heap.total_allocs;
    mlod_context_destroy(ctx);
    CHECK(t, total > 10);
    for (step = 0; step < total; step = step < 16 ? step + 1 : step * 3 / 2) {
        mlod_result r;
        counting_heap_init(&heap);
        heap.fail_after = step;
        MLOD_INIT(&desc);
        desc.max_characters = 8;
        desc.mesh_mode = MLOD_CROWD_MESH_INCREMENTAL;
        desc.allocator = counting_allocator(&heap);
        ctx = NULL;
        r = mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx);
        CHECK_RESULT(t, r, MLOD_ERROR_OUT_OF_MEMORY);
        CHECK(t, ctx == NULL && heap.live_blocks == 0);
    }
    mlod_asset_destroy(asset);
}

/* A forced ISA runs exactly that kernel or is refused with MLOD_ERROR_UNSUPPORTED (never a
 * silent fallback); MLOD_SKIN_UNIT_NORMALS gives unit normals, the default the blended ones. */
static void test_context_isa(test_state* t) {
    enum { kMaxIsa = MLOD_ISA_AVX512 };
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    uint32_t isa, unit, v, runs = 0;
    if (!asset || !cesium_type(t, asset)[0]) return;
    for (isa = MLOD_ISA_BEST; isa <= kMaxIsa; ++isa) {
        for (unit = 0; unit < 2; ++unit) {
            mlod_context_desc desc;
            mlod_context* ctx = NULL;
            mlod_context_info info;
            mlod_character_desc cd;
            mlod_character_id id;
            mlod_frame_desc frame;
            mlod_result r;
            void* scratch;
            float* normals;
            float* positions;
            float shortest = 2.0f, longest = 0.0f;
            MLOD_INIT(&desc);
            desc.max_characters = 1;
            desc.isa = isa;
            desc.flags = unit ? MLOD_SKIN_UNIT_NORMALS : 0u;
            desc.full_detail_layers = 0x7u; /* every vertex skinned */
            r = mlod_context_create_for_types(cesium_type(t, asset), 1, &desc, MLOD_HEADER_VERSION, &ctx);
            CHECK(t, r == MLOD_OK || (isa > MLOD_ISA_SCALAR && r == MLOD_ERROR_UNSUPPORTED));
            if (r != MLOD_OK) {
                CHECK(t, ctx == NULL);
                continue;
            }
            MLOD_INIT(&info);
            CHECK_RESULT(t, mlod_context_get_info(ctx, &info), MLOD_OK);
            CHECK(t, isa == MLOD_ISA_BEST ? info.isa >= MLOD_ISA_SCALAR : info.isa == isa);
            MLOD_INIT(&cd);
            cd.time = 0.4f;
            CHECK_RESULT(t, mlod_character_create(ctx, &cd, &id), MLOD_OK);
            frame_at(&frame, 0.0f, 1.7f, 3.0f, 1.0f / 30.0f);
            scratch = malloc(info.scratch_size);
            positions = (float*)malloc(sizeof(float) * 3 * info.vertex_buffer_size);
            normals = (float*)calloc((size_t)3 * info.vertex_buffer_size, sizeof(float));
            if (scratch && positions && normals) {
                CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_OK);
                CHECK_RESULT(t, mlod_context_update_range(ctx, 0, 1, scratch, info.scratch_size), MLOD_OK);
                CHECK_RESULT(t, mlod_character_skin(ctx, id, scratch, info.scratch_size, positions, 12, normals, 12,
                                                    info.vertex_buffer_size),
                             MLOD_OK);
                for (v = 0; v < 3273; ++v) {
                    const float* n = normals + 3 * v;
                    const float len = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
                    if (len == 0.0f) continue; /* not used by the level: left untouched */
                    shortest = len < shortest ? len : shortest;
                    longest = len > longest ? len : longest;
                }
                if (unit) CHECK(t, shortest > 0.99999f && longest < 1.00001f);
                else CHECK(t, shortest < 0.999f); /* a blend between two joints shrinks the normal */
                ++runs;
            }
            free(scratch);
            free(positions);
            free(normals);
            CHECK_RESULT(t, mlod_context_destroy(ctx), MLOD_OK);
        }
    }
    CHECK(t, runs >= 4); /* best and scalar, each with both normal modes */
    mlod_asset_destroy(asset);
}

/* The default metric is screen error: every character's projected error stays within the
 * tolerance (stats and per character), and a desc of the 0.1.0 size still reads 0 as distance. */
static void test_context_screen_error(test_state* t) {
    enum { kCount = 24 };
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    mlod_context_desc desc;
    mlod_context *ctx = NULL, *old = NULL, *distance = NULL, *unbaked = NULL;
    mlod_context_info info;
    mlod_frame_desc frame;
    mlod_frame_stats stats;
    mlod_character_id ids[kCount], old_ids[kCount], distance_ids[kCount], unbaked_ids[kCount];
    uint32_t baked_count = 0;
    mlod_character_type_desc tdesc;
    mlod_character_type* type = NULL;
    mlod_level_error error;
    void* scratch = NULL;
    uint32_t i, f, same_as_distance = 1, any_coarse = 0;
    captured_log log;
    captured_log_init(&log);
    if (!asset) return;
    MLOD_INIT(&desc);
    desc.max_characters = kCount;
    desc.pixel_tolerance = 2.0f;
    if (!cesium_type(t, asset)[0]) goto done;
    CHECK_RESULT(t, mlod_context_create_for_types(cesium_type(t, asset), 1, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_OK);
    desc.struct_size = (uint32_t)offsetof(mlod_context_desc, pixel_tolerance); /* a 0.1.0 caller */
    CHECK_RESULT(t, mlod_context_create_for_types(cesium_type(t, asset), 1, &desc, MLOD_HEADER_VERSION, &old), MLOD_OK);
    MLOD_INIT(&desc);
    desc.max_characters = kCount;
    desc.metric = MLOD_LOD_DISTANCE;
    CHECK_RESULT(t, mlod_context_create_for_types(cesium_type(t, asset), 1, &desc, MLOD_HEADER_VERSION, &distance),
                 MLOD_OK);
    MLOD_INIT(&desc);
    desc.max_characters = kCount;
    desc.pixel_tolerance = 2.0f;
    desc.flags = MLOD_UNBAKED_POSES;
    CHECK_RESULT(t, mlod_context_create_for_types(cesium_type(t, asset), 1, &desc, MLOD_HEADER_VERSION, &unbaked),
                 MLOD_OK);
    if (!ctx || !old || !distance || !unbaked) goto done;
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_context_get_info(ctx, &info), MLOD_OK);
    scratch = malloc(info.scratch_size);
    for (i = 0; i < kCount; ++i) {
        mlod_character_desc d;
        MLOD_INIT(&d);
        d.position[0] = 1.0f + 9.0f * (float)i; /* 1 to 208 m */
        d.time = 0.05f * (float)i;
        CHECK_RESULT(t, mlod_character_create(ctx, &d, &ids[i]), MLOD_OK);
        CHECK_RESULT(t, mlod_character_create(old, &d, &old_ids[i]), MLOD_OK);
        CHECK_RESULT(t, mlod_character_create(distance, &d, &distance_ids[i]), MLOD_OK);
        CHECK_RESULT(t, mlod_character_create(unbaked, &d, &unbaked_ids[i]), MLOD_OK);
    }
    for (f = 0; f < 10; ++f) {
        frame_at(&frame, 0.0f, 1.7f, 0.0f, 1.0f / 60.0f);
        CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_OK);
        CHECK_RESULT(t, mlod_context_update_range(ctx, 0, kCount, scratch, info.scratch_size), MLOD_OK);
        {   /* a caller built before the view fields (struct_size 48): they read as 0, whatever follows */
            mlod_frame_desc short_frame = frame;
            short_frame.struct_size = (uint32_t)offsetof(mlod_frame_desc, forward);
            short_frame.forward[0] = short_frame.forward[1] = short_frame.forward[2] = nanf("");
            short_frame.viewport_width = nanf("");
            CHECK_RESULT(t, mlod_context_begin_frame(old, &short_frame), MLOD_OK);
        }
        CHECK_RESULT(t, mlod_context_update_range(old, 0, kCount, scratch, info.scratch_size), MLOD_OK);
        CHECK_RESULT(t, mlod_context_begin_frame(distance, &frame), MLOD_OK);
        CHECK_RESULT(t, mlod_context_update_range(distance, 0, kCount, scratch, info.scratch_size), MLOD_OK);
        CHECK_RESULT(t, mlod_context_begin_frame(unbaked, &frame), MLOD_OK);
        CHECK_RESULT(t, mlod_context_update_range(unbaked, 0, kCount, scratch, info.scratch_size), MLOD_OK);
        MLOD_INIT(&stats);
        CHECK_RESULT(t, mlod_context_get_stats(ctx, &stats), MLOD_OK);
        CHECK(t, stats.max_error_px <= 2.0f * 1.0001f && stats.mean_error_px <= stats.max_error_px);
    }
    for (i = 0; i < kCount; ++i) {
        mlod_character_lod a, b, c;
        MLOD_INIT(&a);
        MLOD_INIT(&b);
        MLOD_INIT(&c);
        CHECK_RESULT(t, mlod_character_get_lod(ctx, ids[i], &a), MLOD_OK);
        CHECK_RESULT(t, mlod_character_get_lod(old, old_ids[i], &b), MLOD_OK);
        CHECK_RESULT(t, mlod_character_get_lod(distance, distance_ids[i], &c), MLOD_OK);
        CHECK(t, a.error_px >= 0.0f && a.error_px <= 2.0f * 1.0001f);
        any_coarse |= a.level[0] + a.level[1] + a.level[2] > 0;
        baked_count += a.baked;
        CHECK(t, !a.baked || a.level[0] == 0); /* a baked palette is the full skeleton's */
        CHECK(t, b.baked == 0 && c.baked == 0); /* the distance metric never bakes */
        {
            mlod_character_lod u;
            MLOD_INIT(&u);
            CHECK_RESULT(t, mlod_character_get_lod(unbaked, unbaked_ids[i], &u), MLOD_OK);
            CHECK(t, u.baked == 0 && u.error_px <= 2.0f * 1.0001f);
        }
        same_as_distance &= b.level[0] == c.level[0] && b.level[1] == c.level[1] && b.level[2] == c.level[2];
    }
    CHECK(t, any_coarse);
    CHECK(t, baked_count > 0 && baked_count < kCount); /* far ones baked, the 1 m one exact */
    CHECK(t, same_as_distance); /* the short desc's metric 0 is the distance metric */
    /* The type's level errors: zero at full detail, non-decreasing, refused out of range. */
    MLOD_INIT(&tdesc);
    tdesc.logger = capturing_logger(&log);
    CHECK_RESULT(t, mlod_character_type_create(asset, &tdesc, MLOD_HEADER_VERSION, &type), MLOD_OK);
    if (type) {
        uint32_t layer, l;
        mlod_character_type_info tinfo;
        MLOD_INIT(&tinfo);
        CHECK_RESULT(t, mlod_character_type_get_info(type, &tinfo), MLOD_OK);
        for (layer = 0; layer < MLOD_LAYER_COUNT; ++layer) {
            float previous = 0.0f;
            for (l = 0; l < tinfo.level_count[layer]; ++l) {
                MLOD_INIT(&error);
                CHECK_RESULT(t, mlod_character_type_get_level_error(type, layer, 0, l, &error), MLOD_OK);
                CHECK(t, l > 0 || (error.max_error_m == 0.0f && error.rms_error_m == 0.0f));
                CHECK(t, error.max_error_m >= previous && error.rms_error_m <= error.max_error_m);
                /* the clip's baked level: on the motion layer only, the same at every level */
                if (layer == MLOD_LAYER_MOTION)
                    CHECK(t, error.baked_max_error_m > 0.0f && error.baked_rms_error_m <= error.baked_max_error_m &&
                                 error.baked_bytes > 0 && error.baked_bytes <= tinfo.baked_palette_bytes);
                else
                    CHECK(t, error.baked_max_error_m == 0.0f && error.baked_bytes == 0);
                previous = error.max_error_m;
            }
            CHECK(t, previous > 0.0f);
        }
        MLOD_INIT(&error);
        CHECK_RESULT(t, mlod_character_type_get_level_error(type, 3, 0, 0, &error), MLOD_ERROR_INVALID_ARGUMENT);
        CHECK_RESULT(t, mlod_character_type_get_level_error(type, 0, 1, 0, &error), MLOD_ERROR_INVALID_ARGUMENT);
        CHECK_RESULT(t, mlod_character_type_get_level_error(type, 0, 0, tinfo.level_count[0], &error),
                     MLOD_ERROR_INVALID_ARGUMENT);
        CHECK(t, captured_log_contains(&log, "out of range"));
        CHECK_RESULT(t, mlod_character_type_get_level_error(type, 0, 0, 0, NULL), MLOD_ERROR_INVALID_ARGUMENT);
        error.struct_size = 4;
        CHECK_RESULT(t, mlod_character_type_get_level_error(type, 0, 0, 0, &error), MLOD_ERROR_INVALID_ARGUMENT);
        CHECK_RESULT(t, mlod_character_type_get_level_error(NULL, 0, 0, 0, &error), MLOD_ERROR_INVALID_HANDLE);
    }
    /* Bad tolerances and metrics are refused with a message. */
    MLOD_INIT(&desc);
    desc.logger = capturing_logger(&log);
    desc.pixel_tolerance = -1.0f;
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "pixel_tolerance"));
    desc.pixel_tolerance = 1e9f;
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
    desc.pixel_tolerance = 0.0f;
    desc.metric = MLOD_LOD_DISTANCE + 1u;
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_ERROR_INVALID_ARGUMENT);
done:
    free(scratch);
    mlod_character_type_destroy(type);
    mlod_context_destroy(ctx);
    mlod_context_destroy(old);
    mlod_context_destroy(distance);
    mlod_context_destroy(unbaked);
    mlod_asset_destroy(asset);
}

/* Balanced job ranges and shared index pointers: ranges cover every slot once in order, the
 * pointer is the written copy, and bad arguments are refused. */
static void test_context_jobs(test_state* t) {
    enum { kCount = 24, kJobs = 3 };
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    captured_log log;
    mlod_context* ctx = NULL;
    mlod_context* inc = NULL;
    mlod_context_info info;
    mlod_character_id ids[kCount];
    mlod_job_range ranges[kJobs];
    uint32_t* copy = NULL;
    void* scratch = NULL;
    uint32_t i, j, frame;
    memset(&log, 0, sizeof(log));
    if (!asset) return;
    ctx = make_context(t, asset, kCount, MLOD_CROWD_MESH_SHARED_LEVELS, NULL, &log);
    inc = make_context(t, asset, 2, MLOD_CROWD_MESH_INCREMENTAL, NULL, NULL);
    if (!ctx || !inc) goto done;
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_context_get_info(ctx, &info), MLOD_OK);
    scratch = malloc(info.scratch_size);
    copy = (uint32_t*)malloc(sizeof(uint32_t) * info.max_index_count);
    if (!scratch || !copy) goto done;
    for (i = 0; i < kCount; ++i) {
        mlod_character_desc c;
        MLOD_INIT(&c);
        c.position[0] = 1.0f + 8.0f * (float)i; /* near to far */
        CHECK_RESULT(t, mlod_character_create(ctx, &c, &ids[i]), MLOD_OK);
        CHECK(t, MLOD_CHARACTER_SLOT(ids[i]) == i); /* a fresh pool hands out slots in order */
    }
    for (frame = 0; frame < 4; ++frame) {
        mlod_frame_desc f;
        uint32_t next = 0;
        frame_at(&f, 0.0f, 1.7f, 0.0f, 1.0f / 60.0f);
        CHECK_RESULT(t, mlod_context_begin_frame(ctx, &f), MLOD_OK);
        CHECK_RESULT(t, mlod_context_get_job_ranges(ctx, MLOD_JOB_UPDATE | MLOD_JOB_SKIN, kJobs, ranges), MLOD_OK);
        for (j = 0; j < kJobs; ++j) {
            CHECK(t, ranges[j].first == next);
            next = ranges[j].first + ranges[j].count;
            CHECK_RESULT(t, mlod_context_update_range(ctx, ranges[j].first, ranges[j].count, scratch, info.scratch_size),
                         MLOD_OK);
        }
        CHECK(t, next == info.max_characters);
        CHECK(t, ranges[0].count < kCount / 2); /* the near slots cost more: the first job takes fewer */
        for (i = 0; i < kCount; ++i) {
            const uint32_t* shared = NULL;
            uint32_t count = 0, written = 0, k, same = 1;
            CHECK_RESULT(t, mlod_character_get_shared_indices(ctx, ids[i], &shared, &count), MLOD_OK);
            CHECK_RESULT(t, mlod_character_write_indices(ctx, ids[i], 4, copy, info.max_index_count, &written), MLOD_OK);
            CHECK(t, shared != NULL && count == written && count > 0);
            for (k = 0; shared && k < count && k < written; ++k) same &= shared[k] == copy[k];
            CHECK(t, same);
        }
    }
    /* Compact output: the level's vertices densely, equal to the vertex-id output at the
     * type's level vertex ids; the compact indices name the same vertices. */
    {
        mlod_context_desc desc;
        mlod_character_type* type = NULL;
        mlod_context* typed = NULL;
        mlod_character_id id = MLOD_CHARACTER_NONE;
        mlod_character_desc c;
        mlod_character_lod lod;
        mlod_frame_desc f;
        float* by_id = (float*)malloc(sizeof(float) * 3 * info.vertex_buffer_size);
        float* dense = (float*)malloc(sizeof(float) * 3 * info.vertex_buffer_size);
        uint32_t* level_ids = (uint32_t*)malloc(sizeof(uint32_t) * info.vertex_buffer_size);
        const uint32_t *compact = NULL, *shared = NULL;
        uint32_t n = 0, n_ids = 0, compact_count = 0, shared_count = 0, k, same = 1;
        MLOD_INIT(&desc);
        desc.max_characters = 1;
        desc.metric = MLOD_LOD_DISTANCE;
        MLOD_INIT(&c);
        c.position[0] = 70.0f; /* a reduced mesh level */
        frame_at(&f, 0.0f, 1.7f, 0.0f, 1.0f / 60.0f);
        type = g_cesium_type;
        CHECK_RESULT(t, mlod_context_create_for_types((const mlod_character_type* const*)&type, 1, &desc,
                                                      MLOD_HEADER_VERSION, &typed), MLOD_OK);
        if (!type || !typed || !by_id || !dense || !level_ids) goto compact_done;
        CHECK_RESULT(t, mlod_character_create(typed, &c, &id), MLOD_OK);
        CHECK_RESULT(t, mlod_context_begin_frame(typed, &f), MLOD_OK);
        CHECK_RESULT(t, mlod_context_update_range(typed, 0, 1, scratch, info.scratch_size), MLOD_OK);
        MLOD_INIT(&lod);
        CHECK_RESULT(t, mlod_character_get_lod(typed, id, &lod), MLOD_OK);
        CHECK(t, lod.level[MLOD_LAYER_MESH] > 0);
        CHECK_RESULT(t, mlod_character_skin(typed, id, scratch, info.scratch_size, by_id, 12, NULL, 12,
                                            info.vertex_buffer_size), MLOD_OK);
        CHECK_RESULT(t, mlod_character_skin_compact(typed, id, scratch, info.scratch_size, dense, 12, NULL, 12,
                                                    info.vertex_buffer_size, &n), MLOD_OK);
        CHECK_RESULT(t, mlod_character_type_get_level_vertices(type, lod.level[MLOD_LAYER_MESH], level_ids,
                                                               info.vertex_buffer_size, &n_ids), MLOD_OK);
        CHECK(t, n == lod.vertices && n_ids == n && n < info.vertex_buffer_size);
        for (k = 0; k < n && k < n_ids; ++k) same &= memcmp(&dense[3 * k], &by_id[3 * level_ids[k]], 12) == 0;
        CHECK(t, same);
        CHECK_RESULT(t, mlod_character_get_compact_indices(typed, id, &compact, &compact_count), MLOD_OK);
        CHECK_RESULT(t, mlod_character_get_shared_indices(typed, id, &shared, &shared_count), MLOD_OK);
        CHECK(t, compact_count == shared_count && compact_count == 3 * lod.triangles);
        for (k = 0, same = 1; compact && shared && k < compact_count; ++k) same &= compact[k] < n && level_ids[compact[k]] == shared[k];
        CHECK(t, same);
        /* Refused: a capacity below the level, NULL outputs, a level out of range, a short capacity. */
        CHECK_RESULT(t, mlod_character_skin_compact(typed, id, scratch, info.scratch_size, dense, 12, NULL, 12, n - 1, &n),
                     MLOD_ERROR_INVALID_ARGUMENT);
        CHECK_RESULT(t, mlod_character_skin_compact(typed, id, scratch, info.scratch_size, NULL, 12, NULL, 12,
                                                    info.vertex_buffer_size, &n), MLOD_ERROR_INVALID_ARGUMENT);
        CHECK_RESULT(t, mlod_character_get_compact_indices(typed, id, NULL, &compact_count), MLOD_ERROR_INVALID_ARGUMENT);
        {
            mlod_character_type_info type_info; /* the first level past the type's mesh levels */
            MLOD_INIT(&type_info);
            CHECK_RESULT(t, mlod_character_type_get_info(type, &type_info), MLOD_OK);
            CHECK_RESULT(t, mlod_character_type_get_level_vertices(type, type_info.level_count[MLOD_LAYER_MESH], level_ids,
                                                                   info.vertex_buffer_size, &n_ids),
                         MLOD_ERROR_INVALID_ARGUMENT);
        }
        CHECK_RESULT(t, mlod_character_type_get_level_vertices(type, 0, level_ids, 10, &n_ids), MLOD_ERROR_INVALID_ARGUMENT);
        CHECK_RESULT(t, mlod_character_type_get_level_vertices(type, 0, NULL, info.vertex_buffer_size, &n_ids),
                     MLOD_ERROR_INVALID_ARGUMENT);
        CHECK_RESULT(t, mlod_character_type_get_level_vertices(NULL, 0, level_ids, info.vertex_buffer_size, &n_ids),
                     MLOD_ERROR_INVALID_HANDLE);
    compact_done:
        free(by_id);
        free(dense);
        free(level_ids);
        mlod_context_destroy(typed);
    }
    /* Bad arguments: each refused, nothing written. */
    CHECK_RESULT(t, mlod_context_get_job_ranges(NULL, 0, kJobs, ranges), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_context_get_job_ranges(ctx, 0, kJobs, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_context_get_job_ranges(ctx, 0, 0, ranges), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_context_get_job_ranges(ctx, 0, MLOD_MAX_JOBS + 1u, ranges), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "jobs"));
    CHECK_RESULT(t, mlod_context_get_job_ranges(ctx, 0x8u, kJobs, ranges), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "phase"));
    {
        const uint32_t* shared = NULL;
        uint32_t count = 0;
        mlod_character_id id = MLOD_CHARACTER_NONE;
        mlod_character_desc c;
        CHECK_RESULT(t, mlod_character_get_shared_indices(ctx, ids[0], NULL, &count), MLOD_ERROR_INVALID_ARGUMENT);
        CHECK_RESULT(t, mlod_character_get_shared_indices(ctx, ids[0], &shared, NULL), MLOD_ERROR_INVALID_ARGUMENT);
        CHECK_RESULT(t, mlod_character_get_shared_indices(ctx, MLOD_CHARACTER_NONE, &shared, &count),
                     MLOD_ERROR_INVALID_HANDLE);
        MLOD_INIT(&c);
        CHECK_RESULT(t, mlod_character_create(inc, &c, &id), MLOD_OK);
        CHECK_RESULT(t, mlod_character_get_shared_indices(inc, id, &shared, &count), MLOD_ERROR_UNSUPPORTED);
        CHECK_RESULT(t, mlod_character_get_compact_indices(inc, id, &shared, &count), MLOD_ERROR_UNSUPPORTED);
        CHECK_RESULT(t, mlod_character_skin_compact(inc, id, scratch, info.scratch_size, (float*)copy, 12, NULL, 12,
                                                    info.vertex_buffer_size, &count), MLOD_ERROR_UNSUPPORTED);
    }
done:
    free(scratch);
    free(copy);
    mlod_context_destroy(ctx);
    mlod_context_destroy(inc);
    mlod_asset_destroy(asset);
}

/* After each test, its contexts destroyed: the type they shared. */
static void release_cesium_type(void) {
    mlod_character_type_destroy(g_cesium_type);
    g_cesium_type = NULL;
}

int main(int argc, char** argv) {
    static const test_case kTests[] = {{"context_crowd", test_context_crowd},
                                       {"context_budget", test_context_budget},
                                       {"context_ids", test_context_ids},
                                       {"context_bad_arguments", test_context_bad_arguments},
                                       {"context_out_of_memory", test_context_out_of_memory},
                                       {"context_isa", test_context_isa},
                                       {"context_screen_error", test_context_screen_error},
                                       {"context_jobs", test_context_jobs}};
    return run_tests(argc, argv, kTests, sizeof(kTests) / sizeof(kTests[0]), release_cesium_type);
}
