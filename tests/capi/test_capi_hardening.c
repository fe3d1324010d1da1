/* Issue 14 through the C ABI: files told by content (a GLB named .vrm), the BVH unit and the
 * limits as load options, MLOD_ERROR_LIMIT_EXCEEDED for a full pool, MLOD_ERROR_CALL_ORDER
 * for frame calls out of order. C99, mlod.h only. Usage: mlod_test_capi_hardening NAME. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capi_test_util.h"

#define FOX MLOD_TEST_ASSET_DIR "/fox/Fox.glb"

/* Copies a file byte for byte; 0 on success. */
static int copy_file(const char* from, const char* to) {
    FILE* in = fopen(from, "rb");
    char* bytes;
    long size;
    int status = -1;
    if (!in) return -1;
    fseek(in, 0, SEEK_END);
    size = ftell(in);
    fseek(in, 0, SEEK_SET);
    bytes = (char*)malloc((size_t)size);
    if (bytes && fread(bytes, 1, (size_t)size, in) == (size_t)size) status = write_file(to, bytes, (size_t)size);
    free(bytes);
    fclose(in);
    return status;
}

static mlod_result load_with(const char* path, float unit, const mlod_limits* limits, captured_log* log,
                             mlod_asset** out) {
    mlod_asset_load_desc desc;
    MLOD_INIT(&desc);
    desc.path = path;
    desc.bvh_unit_metres = unit;
    desc.limits = limits;
    desc.logger = capturing_logger(log);
    return mlod_asset_load(&desc, MLOD_HEADER_VERSION, out);
}

static void test_load_by_content(test_state* t) {
    const char* vrm = MLOD_TEST_TMP_DIR "/Fox.vrm";
    captured_log log;
    mlod_asset* asset = NULL;
    mlod_asset_info info;
    captured_log_init(&log);
    CHECK(t, copy_file(FOX, vrm) == 0);
    CHECK_RESULT(t, load_with(vrm, 0.0f, NULL, &log, &asset), MLOD_OK);
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_asset_get_info(asset, &info), MLOD_OK);
    CHECK(t, info.joint_count == 24 && info.source_vertex_count == 1728 && info.clip_count == 3);
    CHECK(t, info.unit_metres == 1.0f);
    mlod_asset_destroy(asset);
    remove(vrm);
}

static void test_load_bvh_unit(test_state* t) {
    captured_log log;
    mlod_asset* asset = NULL;
    mlod_asset_info info;
    captured_log_init(&log);
    CHECK_RESULT(t, load_with(CMU_BVH, 0.0f, NULL, &log, &asset), MLOD_OK);
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_asset_get_info(asset, &info), MLOD_OK);
    CHECK(t, fabsf(info.unit_metres - 0.056444f) < 1e-7f); /* the documented default */
    mlod_asset_destroy(asset);
    asset = NULL;
    CHECK_RESULT(t, load_with(CMU_BVH, 0.01f, NULL, &log, &asset), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_info(asset, &info), MLOD_OK);
    CHECK(t, info.unit_metres == 0.01f);
    mlod_asset_destroy(asset);
    asset = NULL;
    CHECK_RESULT(t, load_with(CMU_BVH, -1.0f, NULL, &log, &asset), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, load_with(CMU_BVH, NAN, NULL, &log, &asset), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, asset == NULL);
    CHECK(t, captured_log_contains(&log, "BVH unit"));
    /* An older caller's desc (no unit, no limits fields) still loads with the defaults. */
    {
        mlod_asset_load_desc desc;
        MLOD_INIT(&desc);
        desc.path = CMU_BVH;
        desc.struct_size = (uint32_t)offsetof(mlod_asset_load_desc, bvh_unit_metres);
        desc.bvh_unit_metres = -5.0f; /* past the caller's struct_size: never read */
        CHECK_RESULT(t, mlod_asset_load(&desc, MLOD_HEADER_VERSION, &asset), MLOD_OK);
        mlod_asset_destroy(asset);
    }
}

static void test_load_limits(test_state* t) {
    captured_log log;
    mlod_asset* asset = NULL;
    mlod_limits limits;
    MLOD_INIT(&limits);
    captured_log_init(&log);
    CHECK_RESULT(t, load_with(FOX, 0.0f, &limits, &log, &asset), MLOD_OK); /* all zero: the defaults */
    mlod_asset_destroy(asset);
    asset = NULL;
    limits.max_joints = 23;
    CHECK_RESULT(t, load_with(FOX, 0.0f, &limits, &log, &asset), MLOD_ERROR_LIMIT_EXCEEDED);
    CHECK(t, asset == NULL && captured_log_contains(&log, "limits.max_joints"));
    limits.max_joints = 0;
    limits.max_file_bytes = 4096;
    CHECK_RESULT(t, load_with(CMU_BVH, 0.0f, &limits, &log, &asset), MLOD_ERROR_LIMIT_EXCEEDED);
    CHECK(t, captured_log_contains(&log, "limits.max_file_bytes"));
    limits.max_file_bytes = 0;
    limits.max_clip_seconds = 1.0f;
    CHECK_RESULT(t, load_with(CMU_BVH, 0.0f, &limits, &log, &asset), MLOD_ERROR_LIMIT_EXCEEDED);
    CHECK(t, captured_log_contains(&log, "limits.max_clip_seconds"));
    limits.max_clip_seconds = -1.0f;
    CHECK_RESULT(t, load_with(CMU_BVH, 0.0f, &limits, &log, &asset), MLOD_ERROR_INVALID_ARGUMENT);
    limits.max_clip_seconds = 0.0f;
    limits.struct_size = 0;
    CHECK_RESULT(t, load_with(CMU_BVH, 0.0f, &limits, &log, &asset), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, asset == NULL);
    CHECK(t, strcmp(mlod_result_string(MLOD_ERROR_LIMIT_EXCEEDED), "limit exceeded") == 0);
    CHECK(t, strcmp(mlod_result_string(MLOD_ERROR_CALL_ORDER), "call out of order") == 0);
}

static void frame_desc(mlod_frame_desc* f, float dt) {
    MLOD_INIT(f);
    f->dt = dt;
}

static void test_pool_and_frame_order(test_state* t) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    mlod_context* ctx = NULL;
    mlod_context_desc desc;
    mlod_context_info info;
    mlod_character_desc d;
    mlod_character_id id = MLOD_CHARACTER_NONE, extra = MLOD_CHARACTER_NONE;
    mlod_frame_desc frame;
    captured_log log;
    void* scratch = NULL;
    captured_log_init(&log);
    MLOD_INIT(&desc);
    desc.max_characters = 1;
    desc.logger = capturing_logger(&log);
    CHECK_RESULT(t, mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx), MLOD_OK);
    if (!ctx) goto done;
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_context_get_info(ctx, &info), MLOD_OK);
    scratch = malloc(info.scratch_size);
    MLOD_INIT(&d);
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &id), MLOD_OK);
    CHECK_RESULT(t, mlod_character_create(ctx, &d, &extra), MLOD_ERROR_LIMIT_EXCEEDED);
    CHECK(t, extra == MLOD_CHARACTER_NONE && captured_log_contains(&log, "pool is full"));

    CHECK_RESULT(t, mlod_context_update_range(ctx, 0, 1, scratch, info.scratch_size), MLOD_ERROR_CALL_ORDER);
    CHECK(t, captured_log_contains(&log, "before any begin_frame"));
    frame_desc(&frame, 0.5f);
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_OK);
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_ERROR_CALL_ORDER);
    CHECK(t, captured_log_contains(&log, "begin_frame twice"));
    MLOD_INIT(&d);
    CHECK_RESULT(t, mlod_character_get(ctx, id, &d), MLOD_OK);
    CHECK(t, fabsf(d.time - 0.5f) < 1e-6f); /* the refused call did not advance playback */
    CHECK_RESULT(t, mlod_context_update_range(ctx, 0, 1, scratch, info.scratch_size), MLOD_OK);
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &frame), MLOD_OK);
done:
    free(scratch);
    mlod_context_destroy(ctx);
    mlod_asset_destroy(asset);
}

int main(int argc, char** argv) {
    static const test_case kTests[] = {{"load_by_content", test_load_by_content},
                                       {"load_bvh_unit", test_load_bvh_unit},
                                       {"load_limits", test_load_limits},
                                       {"pool_and_frame_order", test_pool_and_frame_order}};
    return run_tests(argc, argv, kTests, sizeof(kTests) / sizeof(kTests[0]), NULL);
}
