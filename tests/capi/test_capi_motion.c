/* The motion LoD layer through mlod.h (C99): level 0 is the clip, coarser levels have
 * fewer keys, alpha picks levels monotonically, the cursor changes nothing, bad
 * arguments fail as documented (outputs untouched). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capi_test_util.h"

static mlod_motion_lod* make_lod(test_state* t, const mlod_asset* asset, mlod_motion_cost cost, counting_heap* heap,
                                 captured_log* log) {
    mlod_motion_lod_desc desc;
    mlod_motion_lod* lod = NULL;
    MLOD_INIT(&desc);
    desc.clip_index = 0;
    desc.cost = cost;
    if (heap) desc.allocator = counting_allocator(heap);
    if (log) desc.logger = capturing_logger(log);
    CHECK_RESULT(t, mlod_motion_lod_create(asset, &desc, MLOD_HEADER_VERSION, &lod), MLOD_OK);
    return lod;
}

static void levels_asset(test_state* t, const char* path, mlod_motion_cost cost) {
    mlod_asset* asset = load_plain(t, path);
    mlod_motion_lod* lod = asset ? make_lod(t, asset, cost, NULL, NULL) : NULL;
    mlod_asset_info info;
    mlod_clip_info clip;
    uint32_t level_count = 0, level, k, previous_keys = 0, previous_level = 0, n;
    float* keys = NULL;
    float* pose = NULL;
    int exact = 1, step;
    if (!lod) goto done;
    MLOD_INIT(&info);
    MLOD_INIT(&clip);
    CHECK_RESULT(t, mlod_asset_get_info(asset, &info), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_clip_info(asset, 0, &clip), MLOD_OK);
    n = info.joint_count;
    keys = (float*)malloc(sizeof(float) * 10 * n * clip.key_count);
    pose = (float*)malloc(sizeof(float) * 10 * n);
    CHECK_RESULT(t, mlod_asset_get_clip_keys(asset, 0, keys, clip.key_count), MLOD_OK);
    CHECK_RESULT(t, mlod_motion_lod_get_level_count(lod, &level_count), MLOD_OK);
    CHECK(t, level_count >= 2);
    for (level = 0; level < level_count; ++level) {
        mlod_motion_level_info li;
        MLOD_INIT(&li);
        CHECK_RESULT(t, mlod_motion_lod_get_level_info(lod, level, &li), MLOD_OK);
        if (level == 0) CHECK(t, li.key_count == clip.key_count && li.tree_level == 0);
        else CHECK(t, li.key_count < previous_keys && li.key_count >= 1);
        CHECK(t, li.tree_level == clip.key_count - li.key_count);
        /* Skinned error against the full clip: zero at level 0, measured (positive) below it. */
        if (level == 0) CHECK(t, li.max_error_m == 0.0f && li.rms_error_m == 0.0f);
        else CHECK(t, li.max_error_m > 0.0f && li.rms_error_m > 0.0f && li.rms_error_m <= li.max_error_m);
        previous_keys = li.key_count;
    }
    /* Level 0 at every key time is that key, bit for bit (clamped: the last key stays). */
    for (k = 0; k < clip.key_count; ++k) {
        const float time = clip.first_key_time + (float)k / clip.sample_rate;
        CHECK_RESULT(t, mlod_motion_lod_sample(lod, 0, time, MLOD_SAMPLE_CLAMP, NULL, pose, n), MLOD_OK);
        exact &= memcmp(pose, keys + (size_t)k * n * 10, sizeof(float) * 10 * n) == 0;
    }
    CHECK(t, exact);
    /* Alpha 0 is the full clip, 1 the coarsest, monotone between. */
    for (step = 0; step <= 20; ++step) {
        CHECK_RESULT(t, mlod_motion_lod_level_for_alpha(lod, (float)step / 20.0f, &level), MLOD_OK);
        if (step == 0) CHECK(t, level == 0);
        if (step == 20) CHECK(t, level == level_count - 1);
        CHECK(t, level >= previous_level && level < level_count);
        previous_level = level;
    }
    CHECK_RESULT(t, mlod_motion_lod_level_for_alpha(lod, -3.0f, &level), MLOD_OK);
    CHECK(t, level == 0);
    CHECK_RESULT(t, mlod_motion_lod_level_for_alpha(lod, 7.0f, &level), MLOD_OK);
    CHECK(t, level == level_count - 1);
done:
    CHECK_RESULT(t, mlod_motion_lod_destroy(lod), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    free(keys);
    free(pose);
}

void test_motion_levels(test_state* t) {
    levels_asset(t, CESIUM_MAN, MLOD_MOTION_COST_MODEL_SPACE);
    levels_asset(t, CESIUM_MAN, MLOD_MOTION_COST_PAIR_ENERGY);
    levels_asset(t, CMU_BVH, MLOD_MOTION_COST_PAIR_ENERGY);
}

/* Forward playback with a cursor (looping past the end, and with nlerp) equals random access. */
void test_motion_cursor(test_state* t) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    mlod_motion_lod* lod = asset ? make_lod(t, asset, MLOD_MOTION_COST_MODEL_SPACE, NULL, NULL) : NULL;
    mlod_asset_info info;
    mlod_clip_info clip;
    uint32_t level_count = 0, level, n;
    float *with_cursor, *random_access;
    int same = 1, moved = 0, frame;
    if (!lod) return;
    MLOD_INIT(&info);
    MLOD_INIT(&clip);
    CHECK_RESULT(t, mlod_asset_get_info(asset, &info), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_clip_info(asset, 0, &clip), MLOD_OK);
    n = info.joint_count;
    with_cursor = (float*)malloc(sizeof(float) * 10 * n);
    random_access = (float*)malloc(sizeof(float) * 10 * n);
    CHECK_RESULT(t, mlod_motion_lod_get_level_count(lod, &level_count), MLOD_OK);
    for (level = 0; level < level_count; ++level) {
        const uint32_t flag_sets[3] = {0u, MLOD_SAMPLE_CLAMP, MLOD_SAMPLE_LOOP | MLOD_SAMPLE_NLERP};
        int f;
        for (f = 0; f < 3; ++f) {
            uint32_t cursor = level == 1 ? 0xFFFFFFFFu : 0u; /* a garbage start is safe */
            for (frame = 0; frame < (int)(clip.duration * 60.0f * 1.5f); ++frame) {
                const float time = (float)frame / 60.0f;
                CHECK_RESULT(t, mlod_motion_lod_sample(lod, level, time, flag_sets[f], &cursor, with_cursor, n), MLOD_OK);
                CHECK_RESULT(t, mlod_motion_lod_sample(lod, level, time, flag_sets[f], NULL, random_access, n), MLOD_OK);
                same &= memcmp(with_cursor, random_access, sizeof(float) * 10 * n) == 0;
                moved |= cursor != 0u;
            }
        }
    }
    CHECK(t, same);
    CHECK(t, moved);
    CHECK_RESULT(t, mlod_motion_lod_destroy(lod), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    free(with_cursor);
    free(random_access);
}

void test_motion_bad_arguments(test_state* t) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    captured_log log;
    counting_heap heap;
    mlod_motion_lod* lod;
    mlod_motion_lod* none = NULL;
    mlod_motion_lod_desc desc;
    mlod_motion_level_info li;
    mlod_asset_info info;
    const float nan = (float)strtod("nan", NULL);
    uint32_t n, level_count = 0, level = 12345u, cursor = 0, i;
    float* pose;
    float* sentinel;
    captured_log_init(&log);
    counting_heap_init(&heap);
    lod = make_lod(t, asset, MLOD_MOTION_COST_MODEL_SPACE, &heap, &log);
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_asset_get_info(asset, &info), MLOD_OK);
    n = info.joint_count;
    pose = (float*)malloc(sizeof(float) * 10 * n);
    sentinel = (float*)malloc(sizeof(float) * 10 * n);
    for (i = 0; i < 10 * n; ++i) sentinel[i] = pose[i] = -7.0f;
    CHECK_RESULT(t, mlod_motion_lod_get_level_count(lod, &level_count), MLOD_OK);

    /* Sampling: NaN / infinite time, level out of range, flags, buffers; the output stays untouched. */
    CHECK_RESULT(t, mlod_motion_lod_sample(lod, 0, nan, 0u, &cursor, pose, n), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "not a finite number"));
    CHECK_RESULT(t, mlod_motion_lod_sample(lod, 0, (float)HUGE_VAL, 0u, NULL, pose, n), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_motion_lod_sample(lod, level_count, 0.0f, 0u, NULL, pose, n), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "out of range"));
    CHECK_RESULT(t, mlod_motion_lod_sample(lod, 0, 0.0f, MLOD_SAMPLE_LOOP | MLOD_SAMPLE_CLAMP, NULL, pose, n),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_motion_lod_sample(lod, 0, 0.0f, 0x100u, NULL, pose, n), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_motion_lod_sample(lod, 0, 0.0f, 0u, NULL, pose, n - 1), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_motion_lod_sample(lod, 0, 0.0f, 0u, NULL, NULL, n), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, memcmp(pose, sentinel, sizeof(float) * 10 * n) == 0 && cursor == 0);
    CHECK_RESULT(t, mlod_motion_lod_sample(NULL, 0, 0.0f, 0u, NULL, pose, n), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_motion_lod_sample((const mlod_motion_lod*)asset, 0, 0.0f, 0u, NULL, pose, n),
                 MLOD_ERROR_INVALID_HANDLE);

    /* Queries. */
    CHECK_RESULT(t, mlod_motion_lod_level_for_alpha(lod, nan, &level), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, level == 12345u);
    CHECK_RESULT(t, mlod_motion_lod_level_for_alpha(lod, 0.5f, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_motion_lod_get_level_count(lod, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    MLOD_INIT(&li);
    CHECK_RESULT(t, mlod_motion_lod_get_level_info(lod, level_count, &li), MLOD_ERROR_INVALID_ARGUMENT);
    li.struct_size = 4;
    CHECK_RESULT(t, mlod_motion_lod_get_level_info(lod, 0, &li), MLOD_ERROR_INVALID_ARGUMENT);
    /* A short output struct gets only what fits. */
    MLOD_INIT(&li);
    li.tree_level = 777u;
    li.struct_size = (uint32_t)(offsetof(mlod_motion_level_info, key_count) + sizeof(li.key_count));
    CHECK_RESULT(t, mlod_motion_lod_get_level_info(lod, 1, &li), MLOD_OK);
    CHECK(t, li.tree_level == 777u && li.key_count > 0);

    /* Creation. */
    MLOD_INIT(&desc);
    CHECK_RESULT(t, mlod_motion_lod_create(NULL, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_motion_lod_create(asset, NULL, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_motion_lod_create(asset, &desc, MLOD_HEADER_VERSION, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_motion_lod_create(asset, &desc, MLOD_MAKE_VERSION(MLOD_VERSION_MAJOR + 1, 0, 0), &none),
                 MLOD_ERROR_VERSION_MISMATCH);
    desc.logger = capturing_logger(&log);
    desc.clip_index = 99;
    CHECK_RESULT(t, mlod_motion_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_NOT_FOUND);
    CHECK(t, captured_log_contains(&log, "clip 99"));
    desc.clip_index = 0;
    desc.cost = 7u;
    CHECK_RESULT(t, mlod_motion_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    desc.cost = 0u;
    desc.point_distance = -1.0f;
    CHECK_RESULT(t, mlod_motion_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    desc.point_distance = nan;
    CHECK_RESULT(t, mlod_motion_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    desc.point_distance = 0.0f;
    desc.struct_size = 4;
    CHECK_RESULT(t, mlod_motion_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    MLOD_INIT(&desc);
    desc.allocator.free = counting_allocator(&heap).free; /* half an allocator */
    CHECK_RESULT(t, mlod_motion_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, none == NULL);
    CHECK_RESULT(t, mlod_motion_lod_destroy(NULL), MLOD_OK);
    CHECK_RESULT(t, mlod_motion_lod_destroy((mlod_motion_lod*)asset), MLOD_ERROR_INVALID_HANDLE);

    CHECK_RESULT(t, mlod_motion_lod_destroy(lod), MLOD_OK);
    CHECK(t, heap.live_blocks == 0 && heap.size_mismatches == 0 && heap.misaligned == 0);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    free(pose);
    free(sentinel);
}

/* Allocation failures during create: OUT_OF_MEMORY and nothing leaked (a spread of indices). */
void test_motion_out_of_memory(test_state* t) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    counting_heap heap;
    long total, i, step;
    mlod_motion_lod* lod;
    counting_heap_init(&heap);
    lod = make_lod(t, asset, MLOD_MOTION_COST_PAIR_ENERGY, &heap, NULL);
    total = heap.total_allocs;
    CHECK_RESULT(t, mlod_motion_lod_destroy(lod), MLOD_OK);
    CHECK(t, total > 1 && heap.live_blocks == 0);
    step = total > 64 ? total / 64 : 1;
    for (i = 0; i < total; i += (i < 8 ? 1 : step)) {
        mlod_motion_lod_desc desc;
        lod = NULL;
        counting_heap_init(&heap);
        heap.fail_after = i;
        MLOD_INIT(&desc);
        desc.cost = MLOD_MOTION_COST_PAIR_ENERGY;
        desc.allocator = counting_allocator(&heap);
        CHECK_RESULT(t, mlod_motion_lod_create(asset, &desc, MLOD_HEADER_VERSION, &lod), MLOD_ERROR_OUT_OF_MEMORY);
        CHECK(t, lod == NULL && heap.live_blocks == 0);
    }
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
}
