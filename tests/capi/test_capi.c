/* Tests of the C ABI through mlod.h only (C99). Run with no argument for every test, or
 * with a test name (ctest registers each); `bad_file PATH` checks one file of tests/data/bad.
 * Prints "N passed, N failed" and exits non-zero on any failure. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capi_test_util.h"

#ifndef MLOD_TEST_ASSET_DIR
#error "tests/capi/CMakeLists.txt defines MLOD_TEST_ASSET_DIR and MLOD_TEST_TMP_DIR"
#endif


/* Loads `path` with a counting heap and a capturing logger. */
static mlod_result load(const char* path, counting_heap* heap, captured_log* log, mlod_asset** out) {
    mlod_asset_load_desc desc;
    MLOD_INIT(&desc);
    desc.path = path;
    desc.allocator = counting_allocator(heap);
    desc.logger = capturing_logger(log);
    return mlod_asset_load(&desc, MLOD_HEADER_VERSION, out);
}

static void test_version(test_state* t) {
    const uint32_t v = mlod_get_version();
    CHECK(t, MLOD_VERSION_GET_MAJOR(v) == MLOD_VERSION_MAJOR);
    CHECK(t, MLOD_VERSION_GET_MINOR(v) >= MLOD_VERSION_MINOR);
    CHECK(t, MLOD_HEADER_VERSION == MLOD_MAKE_VERSION(MLOD_VERSION_MAJOR, MLOD_VERSION_MINOR, MLOD_VERSION_PATCH));
    CHECK(t, MLOD_VERSION_GET_PATCH(MLOD_MAKE_VERSION(3, 7, 11)) == 11);
    CHECK(t, MLOD_VERSION_GET_MINOR(MLOD_MAKE_VERSION(3, 7, 11)) == 7);
    CHECK(t, MLOD_VERSION_GET_MAJOR(MLOD_MAKE_VERSION(3, 7, 11)) == 3);
}

static void test_result_strings(test_state* t) {
    const mlod_result codes[] = {MLOD_OK, MLOD_ERROR_INVALID_ARGUMENT, MLOD_ERROR_INVALID_HANDLE,
                                 MLOD_ERROR_OUT_OF_MEMORY, MLOD_ERROR_VERSION_MISMATCH, MLOD_ERROR_FILE_NOT_FOUND,
                                 MLOD_ERROR_IO, MLOD_ERROR_INVALID_FORMAT, MLOD_ERROR_INVALID_DATA,
                                 MLOD_ERROR_UNSUPPORTED, MLOD_ERROR_NOT_FOUND, MLOD_ERROR_LIMIT_EXCEEDED,
                                 MLOD_ERROR_CALL_ORDER, MLOD_ERROR_INTERNAL};
    const size_t n = sizeof(codes) / sizeof(codes[0]);
    const char* unknown = mlod_result_string(12345);
    size_t i, k;
    CHECK(t, unknown != NULL && strlen(unknown) > 0);
    CHECK(t, mlod_result_string(-13) == unknown || strcmp(mlod_result_string(-13), unknown) == 0);
    for (i = 0; i < n; ++i) {
        const char* s = mlod_result_string(codes[i]);
        CHECK(t, s != NULL && strlen(s) > 0 && strcmp(s, unknown) != 0);
        for (k = 0; k < i; ++k) CHECK(t, strcmp(s, mlod_result_string(codes[k])) != 0);
    }
}

static int near(float a, float b, float tolerance) { return fabsf(a - b) <= tolerance; }

static void check_mesh_arrays(test_state* t, const mlod_asset* asset, const mlod_asset_info* info) {
    const uint32_t nv = info->vertex_count, nt = info->triangle_count;
    float* positions = (float*)malloc(sizeof(float) * 3 * nv);
    float* normals = (float*)malloc(sizeof(float) * 3 * nv);
    float* uv = (float*)malloc(sizeof(float) * 2 * nv);
    uint16_t* joints = (uint16_t*)malloc(sizeof(uint16_t) * 8 * nv);
    float* weights = (float*)malloc(sizeof(float) * 8 * nv);
    uint16_t* joints4 = (uint16_t*)malloc(sizeof(uint16_t) * 4 * nv);
    float* weights4 = (float*)malloc(sizeof(float) * 4 * nv);
    uint32_t* indices = (uint32_t*)malloc(sizeof(uint32_t) * 3 * nt);
    mlod_material_range ranges[64];
    uint32_t v, s, i, next = 0;
    int bad_position = 0, bad_weights = 0, bad_joints = 0, bad_indices = 0, bad_four = 0;

    CHECK_RESULT(t, mlod_asset_get_mesh_positions(asset, positions, nv), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_mesh_normals(asset, normals, nv),
                 (info->flags & MLOD_ASSET_HAS_NORMALS) ? MLOD_OK : MLOD_ERROR_NOT_FOUND);
    CHECK_RESULT(t, mlod_asset_get_mesh_uv0(asset, uv, nv),
                 (info->flags & MLOD_ASSET_HAS_UV0) ? MLOD_OK : MLOD_ERROR_NOT_FOUND);
    CHECK_RESULT(t, mlod_asset_get_mesh_joints(asset, 8, joints, nv), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_mesh_weights(asset, 8, weights, nv), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_mesh_joints(asset, 4, joints4, nv), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_mesh_weights(asset, 4, weights4, nv), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_mesh_indices(asset, indices, nt * 3), MLOD_OK);
    CHECK(t, info->material_range_count <= 64);
    CHECK_RESULT(t, mlod_asset_get_mesh_material_ranges(asset, ranges, 64), MLOD_OK);
    for (v = 0; v < nv; ++v) {
        float sum = 0.0f, sum4 = 0.0f;
        uint32_t used = 0;
        for (i = 0; i < 3; ++i) bad_position |= !isfinite(positions[v * 3 + i]);
        for (s = 0; s < 8; ++s) {
            const float w = weights[v * 8 + s];
            sum += w;
            used += w > 0.0f;
            bad_joints |= joints[v * 8 + s] >= info->joint_count;
            if (s > 0) bad_weights |= w > weights[v * 8 + s - 1]; /* sorted, largest first */
        }
        for (s = 0; s < 4; ++s) {
            sum4 += weights4[v * 4 + s];
            bad_four |= joints4[v * 4 + s] != joints[v * 8 + s];
        }
        bad_weights |= !near(sum, 1.0f, 1e-5f) || used > info->max_influences;
        bad_four |= !near(sum4, 1.0f, 1e-5f);
    }
    for (i = 0; i < nt * 3; ++i) bad_indices |= indices[i] >= nv;
    for (i = 0; i < info->material_range_count && i < 64; ++i) {
        CHECK(t, ranges[i].first_triangle == next);
        next += ranges[i].triangle_count;
    }
    CHECK(t, info->material_range_count == 0 || next == nt);
    CHECK(t, !bad_position);
    CHECK(t, !bad_weights);
    CHECK(t, !bad_joints);
    CHECK(t, !bad_indices);
    CHECK(t, !bad_four);
    free(positions);
    free(normals);
    free(uv);
    free(joints);
    free(weights);
    free(joints4);
    free(weights4);
    free(indices);
}

static void check_skeleton_arrays(test_state* t, const mlod_asset* asset, const mlod_asset_info* info) {
    const uint32_t n = info->joint_count;
    int32_t* parents = (int32_t*)malloc(sizeof(int32_t) * n);
    float* bind = (float*)malloc(sizeof(float) * 10 * n);
    float* inverse_bind = (float*)malloc(sizeof(float) * 16 * n);
    uint32_t j, k;
    CHECK_RESULT(t, mlod_asset_get_joint_parents(asset, parents, n), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_bind_pose(asset, bind, n), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_inverse_bind_matrices(asset, inverse_bind, n), MLOD_OK);
    for (j = 0; j < n; ++j) {
        const char* name = NULL;
        uint32_t found = 12345;
        const float* q = bind + j * 10 + 3;
        CHECK(t, parents[j] == -1 || (parents[j] >= 0 && (uint32_t)parents[j] < j));
        CHECK(t, near(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0f, 1e-4f));
        for (k = 0; k < 16; ++k) CHECK(t, isfinite(inverse_bind[j * 16 + k]));
        CHECK(t, near(inverse_bind[j * 16 + 15], 1.0f, 1e-5f)); /* affine */
        CHECK_RESULT(t, mlod_asset_get_joint_name(asset, j, &name), MLOD_OK);
        CHECK(t, name != NULL);
        if (name) {
            CHECK_RESULT(t, mlod_asset_find_joint(asset, name, &found), MLOD_OK);
            CHECK(t, found <= j); /* the first joint of that name */
        }
    }
    free(parents);
    free(bind);
    free(inverse_bind);
}

static void test_load_cesium_man(test_state* t) {
    counting_heap heap;
    captured_log log;
    mlod_asset* asset = NULL;
    mlod_asset_info info;
    mlod_clip_info clip;
    uint32_t index = 99;
    const char* name = NULL;
    counting_heap_init(&heap);
    captured_log_init(&log);
    CHECK_RESULT(t, load(CESIUM_MAN, &heap, &log, &asset), MLOD_OK);
    if (!asset) {
        fprintf(stderr, "log:\n%s", log.all);
        return;
    }
    CHECK(t, heap.total_allocs > 0 && heap.live_blocks > 0);
    CHECK(t, log.errors == 0);

    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_asset_get_info(asset, &info), MLOD_OK);
    CHECK(t, info.joint_count == 19);
    CHECK(t, info.vertex_count == 3273);
    CHECK(t, info.triangle_count == 4672);
    CHECK(t, info.source_vertex_count == 3273);
    CHECK(t, info.source_triangle_count == 4672);
    CHECK(t, info.clip_count == 1);
    CHECK(t, info.max_influences == 4);
    CHECK(t, (info.flags & MLOD_ASSET_HAS_MESH) != 0);
    check_skeleton_arrays(t, asset, &info);
    check_mesh_arrays(t, asset, &info);

    MLOD_INIT(&clip);
    CHECK_RESULT(t, mlod_asset_get_clip_info(asset, 0, &clip), MLOD_OK);
    CHECK(t, clip.key_count == 48);
    CHECK(t, near(clip.duration, 2.0f, 1e-3f));
    CHECK(t, clip.sample_rate > 0.0f && clip.name != NULL);
    if (clip.name) {
        CHECK_RESULT(t, mlod_asset_find_clip(asset, clip.name, &index), MLOD_OK);
        CHECK(t, index == 0);
    }
    {
        float* keys = (float*)malloc(sizeof(float) * 10 * info.joint_count * clip.key_count);
        uint32_t i;
        int bad = 0;
        CHECK_RESULT(t, mlod_asset_get_clip_keys(asset, 0, keys, clip.key_count), MLOD_OK);
        for (i = 0; i < 10 * info.joint_count * clip.key_count; ++i) bad |= !isfinite(keys[i]);
        CHECK(t, !bad);
        CHECK_RESULT(t, mlod_asset_get_clip_keys(asset, 0, keys, clip.key_count - 1), MLOD_ERROR_INVALID_ARGUMENT);
        free(keys);
    }
    CHECK_RESULT(t, mlod_asset_find_clip(asset, "no such clip", &index), MLOD_ERROR_NOT_FOUND);
    CHECK(t, captured_log_contains(&log, "no such clip"));
    CHECK_RESULT(t, mlod_asset_find_joint(asset, "no such joint", &index), MLOD_ERROR_NOT_FOUND);
    CHECK(t, captured_log_contains(&log, "no such joint"));
    CHECK_RESULT(t, mlod_asset_get_clip_info(asset, 1, &clip), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_asset_get_joint_name(asset, 19, &name), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_asset_get_joint_name(asset, 0, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_asset_get_mesh_joints(asset, 3, NULL, 0), MLOD_ERROR_INVALID_ARGUMENT);

    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    CHECK(t, heap.live_blocks == 0 && heap.live_bytes == 0);
    CHECK(t, heap.size_mismatches == 0 && heap.misaligned == 0);
}

static void test_too_small_buffers(test_state* t) {
    counting_heap heap;
    captured_log log;
    mlod_asset* asset = NULL;
    float sentinel[4] = {7.0f, 7.0f, 7.0f, 7.0f};
    int32_t parents[18];
    counting_heap_init(&heap);
    captured_log_init(&log);
    CHECK_RESULT(t, load(CESIUM_MAN, &heap, &log, &asset), MLOD_OK);
    if (!asset) return;
    CHECK_RESULT(t, mlod_asset_get_mesh_positions(asset, sentinel, 1), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, sentinel[0] == 7.0f && sentinel[3] == 7.0f); /* untouched on failure */
    CHECK(t, captured_log_contains(&log, "vertex_capacity"));
    CHECK_RESULT(t, mlod_asset_get_joint_parents(asset, parents, 18), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "joint_capacity"));
    CHECK_RESULT(t, mlod_asset_get_bind_pose(asset, sentinel, 0), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_asset_get_inverse_bind_matrices(asset, sentinel, 0), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_asset_get_mesh_weights(asset, 4, sentinel, 1), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_asset_get_mesh_indices(asset, NULL, 0), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_asset_get_mesh_positions(asset, NULL, 3273), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "NULL"));
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    CHECK(t, heap.live_blocks == 0);
}

static void test_missing_file(test_state* t) {
    counting_heap heap;
    captured_log log;
    mlod_asset* sentinel = (mlod_asset*)&heap; /* must stay as it is on failure */
    mlod_asset* asset = sentinel;
    const char* path = MLOD_TEST_TMP_DIR "/does-not-exist.glb";
    counting_heap_init(&heap);
    captured_log_init(&log);
    CHECK_RESULT(t, load(path, &heap, &log, &asset), MLOD_ERROR_FILE_NOT_FOUND);
    CHECK(t, asset == sentinel);
    CHECK(t, log.errors >= 1 && captured_log_contains(&log, path));
    CHECK(t, heap.live_blocks == 0);

    captured_log_init(&log);
    CHECK_RESULT(t, load(MLOD_TEST_ASSET_DIR, &heap, &log, &asset), MLOD_ERROR_FILE_NOT_FOUND); /* a directory */
    CHECK(t, captured_log_contains(&log, MLOD_TEST_ASSET_DIR));
    CHECK(t, heap.live_blocks == 0);
}

static void test_bad_files_written_here(test_state* t) {
    static const unsigned char garbage[] = "glTF\x02\0\0\0this is not a binary glTF container at all";
    const char* empty = MLOD_TEST_TMP_DIR "/empty.glb";
    const char* bad_glb = MLOD_TEST_TMP_DIR "/garbage.glb";
    const char* bad_gltf = MLOD_TEST_TMP_DIR "/truncated.gltf";
    const char* bad_bvh = MLOD_TEST_TMP_DIR "/garbage.bvh";
    const char* text = "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [";
    const char* bvh = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0\n";
    const char* paths[4];
    const mlod_result expected_empty = MLOD_ERROR_INVALID_FORMAT;
    int i;
    paths[0] = empty;
    paths[1] = bad_glb;
    paths[2] = bad_gltf;
    paths[3] = bad_bvh;
    CHECK(t, write_file(empty, "", 0) == 0);
    CHECK(t, write_file(bad_glb, garbage, sizeof(garbage) - 1) == 0);
    CHECK(t, write_file(bad_gltf, text, strlen(text)) == 0);
    CHECK(t, write_file(bad_bvh, bvh, strlen(bvh)) == 0);
    for (i = 0; i < 4; ++i) {
        counting_heap heap;
        captured_log log;
        mlod_asset* asset = NULL;
        mlod_result r;
        counting_heap_init(&heap);
        captured_log_init(&log);
        r = load(paths[i], &heap, &log, &asset);
        CHECK(t, r < 0 && r != MLOD_ERROR_INTERNAL && r != MLOD_ERROR_FILE_NOT_FOUND);
        if (i == 0) CHECK(t, r == expected_empty);
        CHECK(t, asset == NULL);
        CHECK(t, log.errors >= 1 && captured_log_contains(&log, paths[i]));
        CHECK(t, heap.live_blocks == 0);
        if (r >= 0 || !captured_log_contains(&log, paths[i])) fprintf(stderr, "  %s -> %d\n%s", paths[i], (int)r, log.all);
        mlod_asset_destroy(asset);
    }
}

/* One file of tests/data/bad: a clear error naming the file, nothing allocated. */
static void check_bad_file(test_state* t, const char* path) {
    counting_heap heap;
    captured_log log;
    mlod_asset* asset = NULL;
    mlod_result r;
    const char* base = strrchr(path, '/');
    counting_heap_init(&heap);
    captured_log_init(&log);
    r = load(path, &heap, &log, &asset);
    CHECK(t, r < 0 && r != MLOD_ERROR_INTERNAL);
    CHECK(t, asset == NULL);
    CHECK(t, log.errors >= 1 && captured_log_contains(&log, base ? base + 1 : path));
    CHECK(t, heap.live_blocks == 0);
    printf("%s -> %s\n%s", path, mlod_result_string(r), log.all);
    mlod_asset_destroy(asset);
}

static void test_version_mismatch(test_state* t) {
    counting_heap heap;
    captured_log log;
    mlod_asset_load_desc desc;
    mlod_asset* sentinel = (mlod_asset*)&heap;
    mlod_asset* asset = sentinel;
    counting_heap_init(&heap);
    captured_log_init(&log);
    MLOD_INIT(&desc);
    desc.path = CESIUM_MAN;
    desc.allocator = counting_allocator(&heap);
    desc.logger = capturing_logger(&log);
    CHECK_RESULT(t, mlod_asset_load(&desc, MLOD_MAKE_VERSION(MLOD_VERSION_MAJOR + 1, 0, 0), &asset),
                 MLOD_ERROR_VERSION_MISMATCH);
    CHECK(t, log.messages == 0); /* another major's desc layout is unknown: its logger is not called */
    CHECK_RESULT(t, mlod_asset_load(&desc, MLOD_MAKE_VERSION(MLOD_VERSION_MAJOR, MLOD_VERSION_MINOR + 1, 0), &asset),
                 MLOD_ERROR_VERSION_MISMATCH);
    CHECK(t, captured_log_contains(&log, "newer"));
    CHECK(t, asset == sentinel && heap.total_allocs == 0);
    /* An older minor or another patch of the same major is accepted. */
    CHECK_RESULT(t, mlod_asset_load(&desc, MLOD_MAKE_VERSION(MLOD_VERSION_MAJOR, 0, 0), &asset), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    asset = NULL;
    CHECK_RESULT(t, mlod_asset_load(&desc, MLOD_MAKE_VERSION(MLOD_VERSION_MAJOR, MLOD_VERSION_MINOR, 4095), &asset),
                 MLOD_OK);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    CHECK(t, heap.live_blocks == 0);
}

static void test_struct_size(test_state* t) {
    captured_log log;
    mlod_asset_load_desc desc;
    mlod_asset* asset = NULL;
    mlod_asset_info info;
    mlod_clip_info clip;
    /* A newer header's bigger desc: the library reads the prefix it knows. */
    struct {
        mlod_asset_load_desc known;
        uint64_t appended_later[4];
    } bigger;
    captured_log_init(&log);

    memset(&desc, 0, sizeof(desc));
    desc.path = CESIUM_MAN;
    CHECK_RESULT(t, mlod_asset_load(&desc, MLOD_HEADER_VERSION, &asset), MLOD_ERROR_INVALID_ARGUMENT); /* size 0 */
    desc.struct_size = 4;
    desc.logger = capturing_logger(&log);
    CHECK_RESULT(t, mlod_asset_load(&desc, MLOD_HEADER_VERSION, &asset), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, log.messages == 0); /* the logger lies outside a 4-byte prefix */
    CHECK(t, asset == NULL);
    CHECK_RESULT(t, mlod_asset_load(NULL, MLOD_HEADER_VERSION, &asset), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_asset_load(&desc, MLOD_HEADER_VERSION, NULL), MLOD_ERROR_INVALID_ARGUMENT);

    /* The shortest valid prefix (through path): the rest is zero, so malloc and no logger. */
    desc.struct_size = (uint32_t)(offsetof(mlod_asset_load_desc, path) + sizeof(desc.path));
    desc.resample_rate = -1.0f; /* outside the prefix: must not be read */
    CHECK_RESULT(t, mlod_asset_load(&desc, MLOD_HEADER_VERSION, &asset), MLOD_OK);
    CHECK(t, log.messages == 0);

    /* A short output struct gets only the fields it has room for. */
    memset(&info, 0xAB, sizeof(info));
    info.struct_size = (uint32_t)(offsetof(mlod_asset_info, vertex_count) + sizeof(info.vertex_count));
    CHECK_RESULT(t, mlod_asset_get_info(asset, &info), MLOD_OK);
    CHECK(t, info.joint_count == 19 && info.vertex_count == 3273);
    CHECK(t, info.triangle_count == 0xABABABABu && info.flags == 0xABABABABu);
    info.struct_size = 4;
    CHECK_RESULT(t, mlod_asset_get_info(asset, &info), MLOD_ERROR_INVALID_ARGUMENT);
    info.struct_size = 0;
    CHECK_RESULT(t, mlod_asset_get_info(asset, &info), MLOD_ERROR_INVALID_ARGUMENT);
    memset(&clip, 0xAB, sizeof(clip));
    clip.struct_size = (uint32_t)(offsetof(mlod_clip_info, key_count) + sizeof(clip.key_count));
    CHECK_RESULT(t, mlod_asset_get_clip_info(asset, 0, &clip), MLOD_OK);
    CHECK(t, clip.key_count == 48);
    {
        unsigned char name_bytes[sizeof(clip.name)];
        memset(name_bytes, 0xAB, sizeof(name_bytes));
        CHECK(t, memcmp(&clip.name, name_bytes, sizeof(name_bytes)) == 0);
    }
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    asset = NULL;

    memset(&bigger, 0x5A, sizeof(bigger));
    MLOD_INIT(&bigger.known);
    bigger.known.struct_size = (uint32_t)sizeof(bigger);
    bigger.known.path = CESIUM_MAN;
    CHECK_RESULT(t, mlod_asset_load(&bigger.known, MLOD_HEADER_VERSION, &asset), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
}

static void test_invalid_handles(test_state* t) {
    /* A foreign object: right size, wrong contents. */
    uint64_t foreign_storage[64];
    mlod_asset* foreign = (mlod_asset*)(void*)foreign_storage;
    mlod_asset_info info;
    mlod_clip_info clip;
    const char* name = NULL;
    uint32_t index = 0;
    int32_t parents[4];
    float f[16];
    uint16_t j[8];
    uint32_t u[3];
    mlod_material_range range;
    int pass;
    memset(foreign_storage, 0, sizeof(foreign_storage));
    MLOD_INIT(&info);
    MLOD_INIT(&clip);
    for (pass = 0; pass < 2; ++pass) {
        const mlod_asset* a = pass == 0 ? NULL : foreign;
        CHECK_RESULT(t, mlod_asset_get_info(a, &info), MLOD_ERROR_INVALID_HANDLE);
        CHECK_RESULT(t, mlod_asset_get_joint_name(a, 0, &name), MLOD_ERROR_INVALID_HANDLE);
        CHECK_RESULT(t, mlod_asset_find_joint(a, "x", &index), MLOD_ERROR_INVALID_HANDLE);
        CHECK_RESULT(t, mlod_asset_get_joint_parents(a, parents, 4), MLOD_ERROR_INVALID_HANDLE);
        CHECK_RESULT(t, mlod_asset_get_bind_pose(a, f, 1), MLOD_ERROR_INVALID_HANDLE);
        CHECK_RESULT(t, mlod_asset_get_inverse_bind_matrices(a, f, 1), MLOD_ERROR_INVALID_HANDLE);
        CHECK_RESULT(t, mlod_asset_get_mesh_positions(a, f, 1), MLOD_ERROR_INVALID_HANDLE);
        CHECK_RESULT(t, mlod_asset_get_mesh_normals(a, f, 1), MLOD_ERROR_INVALID_HANDLE);
        CHECK_RESULT(t, mlod_asset_get_mesh_uv0(a, f, 1), MLOD_ERROR_INVALID_HANDLE);
        CHECK_RESULT(t, mlod_asset_get_mesh_joints(a, 8, j, 1), MLOD_ERROR_INVALID_HANDLE);
        CHECK_RESULT(t, mlod_asset_get_mesh_weights(a, 8, f, 1), MLOD_ERROR_INVALID_HANDLE);
        CHECK_RESULT(t, mlod_asset_get_mesh_indices(a, u, 3), MLOD_ERROR_INVALID_HANDLE);
        CHECK_RESULT(t, mlod_asset_get_mesh_material_ranges(a, &range, 1), MLOD_ERROR_INVALID_HANDLE);
        CHECK_RESULT(t, mlod_asset_get_clip_info(a, 0, &clip), MLOD_ERROR_INVALID_HANDLE);
        CHECK_RESULT(t, mlod_asset_find_clip(a, "x", &index), MLOD_ERROR_INVALID_HANDLE);
        CHECK_RESULT(t, mlod_asset_get_clip_keys(a, 0, f, 1), MLOD_ERROR_INVALID_HANDLE);
    }
    CHECK_RESULT(t, mlod_asset_destroy(NULL), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_destroy(foreign), MLOD_ERROR_INVALID_HANDLE);
}

static void test_default_allocator(test_state* t) {
    mlod_asset_load_desc desc;
    mlod_asset* asset = NULL;
    mlod_asset_info info;
    counting_heap heap;
    captured_log log;
    counting_heap_init(&heap);
    captured_log_init(&log);
    MLOD_INIT(&desc);
    desc.path = CESIUM_MAN; /* allocator all zero -> malloc/free */
    CHECK_RESULT(t, mlod_asset_load(&desc, MLOD_HEADER_VERSION, &asset), MLOD_OK);
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_asset_get_info(asset, &info), MLOD_OK);
    CHECK(t, info.joint_count == 19);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);

    /* Half an allocator is an error, named in the log. */
    desc.allocator = counting_allocator(&heap);
    desc.allocator.free = NULL;
    desc.logger = capturing_logger(&log);
    asset = NULL;
    CHECK_RESULT(t, mlod_asset_load(&desc, MLOD_HEADER_VERSION, &asset), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, asset == NULL && captured_log_contains(&log, "allocator") && heap.total_allocs == 0);
}

static void check_every_allocation_failure(test_state* t, const char* path) {
    /* Fail allocation n for n = 0, 1, 2, ... until the load succeeds: every failure is
     * MLOD_ERROR_OUT_OF_MEMORY, logged, and leaves nothing allocated. */
    long n;
    int saw_oom = 0, succeeded = 0;
    for (n = 0; n < 100000 && !succeeded; ++n) {
        counting_heap heap;
        captured_log log;
        mlod_asset* asset = NULL;
        mlod_result r;
        counting_heap_init(&heap);
        captured_log_init(&log);
        heap.fail_after = n;
        r = load(path, &heap, &log, &asset);
        if (r == MLOD_OK) {
            succeeded = 1;
            CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
        } else {
            CHECK_RESULT(t, r, MLOD_ERROR_OUT_OF_MEMORY);
            CHECK(t, asset == NULL && captured_log_contains(&log, "out of memory"));
            saw_oom = 1;
        }
        CHECK(t, heap.live_blocks == 0);
    }
    CHECK(t, saw_oom && succeeded);
}

static void test_load_out_of_memory(test_state* t) {
    check_every_allocation_failure(t, CESIUM_MAN);
    check_every_allocation_failure(t, MLOD_TEST_ASSET_DIR "/mocap-cmu-bvh/131_01.bvh");
}

typedef struct named_test {
    const char* name;
    void (*run)(test_state*);
} named_test;

static const named_test kTests[] = {
    {"version", test_version},
    {"result_strings", test_result_strings},
    {"load_cesium_man", test_load_cesium_man},
    {"too_small_buffers", test_too_small_buffers},
    {"missing_file", test_missing_file},
    {"bad_files", test_bad_files_written_here},
    {"version_mismatch", test_version_mismatch},
    {"struct_size", test_struct_size},
    {"invalid_handles", test_invalid_handles},
    {"default_allocator", test_default_allocator},
    {"load_out_of_memory", test_load_out_of_memory},
    {"host_data_round_trip", test_host_data_round_trip},
    {"host_data_rejected", test_host_data_rejected},
    {"host_data_out_of_memory", test_host_data_out_of_memory},
    {"host_data_wide_influences", test_host_data_wide_influences},
    {"skeleton_sweep", test_skeleton_sweep},
    {"skeleton_palette", test_skeleton_palette},
    {"skeleton_level_info", test_skeleton_level_info},
    {"skeleton_bad_arguments", test_skeleton_bad_arguments},
    {"skeleton_out_of_memory", test_skeleton_out_of_memory},
    {"motion_levels", test_motion_levels},
    {"motion_cursor", test_motion_cursor},
    {"motion_bad_arguments", test_motion_bad_arguments},
    {"motion_out_of_memory", test_motion_out_of_memory},
    {"mesh_levels", test_mesh_levels},
    {"mesh_steps", test_mesh_steps},
    {"mesh_state_material_ranges", test_mesh_state_material_ranges},
    {"mesh_vertex_buffer", test_mesh_vertex_buffer},
    {"mesh_bad_arguments", test_mesh_bad_arguments},
    {"mesh_out_of_memory", test_mesh_out_of_memory},
    {"mesh_records", test_mesh_records},
    {"mesh_selective", test_mesh_selective},
    {"mesh_view_dependent", test_mesh_view_dependent},
    {"mesh_shared_levels", test_mesh_shared_levels},
    {"mesh_selective_bad_arguments", test_mesh_selective_bad_arguments},
    {"mesh_shared_levels_out_of_memory", test_mesh_shared_levels_out_of_memory},
};

int main(int argc, char** argv) {
    const size_t n = sizeof(kTests) / sizeof(kTests[0]);
    int passed = 0, failed = 0;
    size_t i;
    if (argc == 3 && strcmp(argv[1], "bad_file") == 0) {
        test_state t = {0, 0};
        check_bad_file(&t, argv[2]);
        printf("%d passed, %d failed\n", t.failures ? 0 : 1, t.failures ? 1 : 0);
        return t.failures ? 1 : 0;
    }
    for (i = 0; i < n; ++i) {
        test_state t = {0, 0};
        if (argc > 1 && strcmp(argv[1], kTests[i].name) != 0) continue;
        kTests[i].run(&t);
        if (t.failures) ++failed;
        else ++passed;
        printf("%-26s %s (%d checks, %d failed)\n", kTests[i].name, t.failures ? "FAILED" : "ok", t.checks,
               t.failures);
    }
    if (passed + failed == 0) {
        fprintf(stderr, "no test named '%s'\n", argc > 1 ? argv[1] : "");
        return 1;
    }
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
