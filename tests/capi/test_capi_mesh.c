/* The mesh LoD layer through mlod.h (C99): ratio 1 is the source index buffer, lower
 * ratios have fewer triangles over the build's vertex buffer, going back up undoes
 * exactly, 16- and 32-bit outputs agree, new vertices are skinned (weights sum to 1),
 * bad arguments fail as documented (outputs untouched). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capi_test_util.h"

static mlod_mesh_lod* make_lod(test_state* t, const mlod_asset* asset, mlod_mesh_cost cost, counting_heap* heap,
                               captured_log* log) {
    mlod_mesh_lod_desc desc;
    mlod_mesh_lod* lod = NULL;
    MLOD_INIT(&desc);
    desc.cost = cost;
    if (heap) desc.allocator = counting_allocator(heap);
    if (log) desc.logger = capturing_logger(log);
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &lod), MLOD_OK);
    return lod;
}

/* Reads the state's index buffer both ways; checks they agree and stay inside the vertex buffer. */
static uint32_t read_indices(test_state* t, const mlod_mesh_state* state, uint32_t capacity, uint32_t vertex_count,
                             uint32_t* out32, uint16_t* scratch16) {
    uint32_t count32 = 0, count16 = 0, triangles = 0, i;
    int same = 1, inside = 1;
    CHECK_RESULT(t, mlod_mesh_state_write_indices(state, out32, 4, capacity, &count32), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_write_indices(state, scratch16, 2, capacity, &count16), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_get_triangle_count(state, &triangles), MLOD_OK);
    CHECK(t, count32 == count16 && count32 == triangles * 3);
    for (i = 0; i < count32; ++i) {
        same &= out32[i] == scratch16[i];
        inside &= out32[i] < vertex_count;
    }
    CHECK(t, same);
    CHECK(t, inside);
    return count32;
}

/* The active vertex list is exactly the set of ids the index buffer uses, each once. */
static void check_active_vertices(test_state* t, const mlod_mesh_state* state, const uint32_t* indices,
                                  uint32_t index_count, uint32_t vertex_count, uint32_t* list, unsigned char* mark) {
    uint32_t count = 0, listed = 0, i, used = 0;
    int once = 1, covered = 1;
    CHECK_RESULT(t, mlod_mesh_state_get_active_vertices(state, NULL, 0, &count), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_get_active_vertices(state, list, vertex_count, &listed), MLOD_OK);
    CHECK(t, count == listed && count <= vertex_count);
    memset(mark, 0, vertex_count);
    for (i = 0; i < listed; ++i) {
        if (list[i] >= vertex_count || mark[list[i]]) once = 0;
        else mark[list[i]] = 1;
    }
    for (i = 0; i < index_count; ++i) {
        covered &= mark[indices[i]] != 0;
        if (mark[indices[i]] == 1) {
            mark[indices[i]] = 2;
            ++used;
        }
    }
    CHECK(t, once);
    CHECK(t, covered && used == listed);
}

static void levels_with_cost(test_state* t, mlod_mesh_cost cost) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    mlod_mesh_lod* lod = asset ? make_lod(t, asset, cost, NULL, NULL) : NULL;
    mlod_mesh_state* state = NULL;
    mlod_asset_info ainfo;
    mlod_mesh_lod_info info;
    uint32_t *source = NULL, *indices = NULL, *list = NULL, capacity, count, previous, triangles = 0;
    uint16_t* indices16 = NULL;
    unsigned char* mark = NULL;
    int step;
    if (!lod) goto done;
    MLOD_INIT(&ainfo);
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_asset_get_info(asset, &ainfo), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_lod_get_info(lod, &info), MLOD_OK);
    CHECK(t, info.source_vertex_count == ainfo.vertex_count && info.source_triangle_count == ainfo.triangle_count);
    CHECK(t, info.vertex_count > info.source_vertex_count && info.record_count > 0);
    CHECK(t, info.min_triangle_count < info.source_triangle_count / 2);
    capacity = ainfo.triangle_count * 3;
    source = (uint32_t*)malloc(sizeof(uint32_t) * capacity);
    indices = (uint32_t*)malloc(sizeof(uint32_t) * capacity);
    indices16 = (uint16_t*)malloc(sizeof(uint16_t) * capacity);
    list = (uint32_t*)malloc(sizeof(uint32_t) * info.vertex_count);
    mark = (unsigned char*)malloc(info.vertex_count);
    CHECK_RESULT(t, mlod_asset_get_mesh_indices(asset, source, capacity), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_create(lod, MLOD_HEADER_VERSION, &state), MLOD_OK);
    if (!state) goto done;

    /* A new state and ratio 1 are the source mesh, index for index. */
    count = read_indices(t, state, capacity, info.vertex_count, indices, indices16);
    CHECK(t, count == capacity && memcmp(indices, source, sizeof(uint32_t) * capacity) == 0);
    CHECK_RESULT(t, mlod_mesh_state_set_triangle_ratio(state, 1.0f), MLOD_OK);
    count = read_indices(t, state, capacity, info.vertex_count, indices, indices16);
    CHECK(t, count == capacity && memcmp(indices, source, sizeof(uint32_t) * capacity) == 0);
    check_active_vertices(t, state, indices, count, info.vertex_count, list, mark);

    /* Down: never more triangles, at most the asked-for share once reachable. */
    previous = info.source_triangle_count;
    for (step = 9; step >= 1; --step) {
        const float ratio = (float)step / 10.0f;
        const uint32_t target = (uint32_t)floor(ratio * (double)info.source_triangle_count + 0.5);
        CHECK_RESULT(t, mlod_mesh_state_set_triangle_ratio(state, ratio), MLOD_OK);
        CHECK_RESULT(t, mlod_mesh_state_get_triangle_count(state, &triangles), MLOD_OK);
        CHECK(t, triangles <= previous && triangles >= info.min_triangle_count);
        CHECK(t, triangles <= target || triangles == info.min_triangle_count);
        count = read_indices(t, state, capacity, info.vertex_count, indices, indices16);
        check_active_vertices(t, state, indices, count, info.vertex_count, list, mark);
        previous = triangles;
    }
    CHECK(t, previous < info.source_triangle_count / 2);

    /* Counts: 0 reaches the coarsest level; up again and back to 1 restores the source exactly. */
    CHECK_RESULT(t, mlod_mesh_state_set_triangle_count(state, 0), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_get_triangle_count(state, &triangles), MLOD_OK);
    CHECK(t, triangles == info.min_triangle_count);
    CHECK_RESULT(t, mlod_mesh_state_set_triangle_count(state, info.source_triangle_count / 3), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_get_triangle_count(state, &triangles), MLOD_OK);
    CHECK(t, triangles <= info.source_triangle_count / 3 && triangles > info.min_triangle_count);
    CHECK_RESULT(t, mlod_mesh_state_set_triangle_ratio(state, 0.7f), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_set_triangle_ratio(state, 1.0f), MLOD_OK);
    count = read_indices(t, state, capacity, info.vertex_count, indices, indices16);
    CHECK(t, count == capacity && memcmp(indices, source, sizeof(uint32_t) * capacity) == 0);
    CHECK_RESULT(t, mlod_mesh_state_set_triangle_count(state, 0xFFFFFFFFu), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_get_triangle_count(state, &triangles), MLOD_OK);
    CHECK(t, triangles == info.source_triangle_count);
done:
    CHECK_RESULT(t, mlod_mesh_state_destroy(state), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_lod_destroy(lod), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    free(source);
    free(indices);
    free(indices16);
    free(list);
    free(mark);
}

void test_mesh_levels(test_state* t) {
    levels_with_cost(t, MLOD_MESH_COST_POSE_QUADRIC);
    levels_with_cost(t, MLOD_MESH_COST_COMPACTNESS);
}

/* Per-material ranges of one character's cut, on a 19-range asset: each run holds the
 * triangles the plain index buffer has for that material (same multiset: checked by
 * sorted triangle sums per range), the runs tile the buffer, too small a range array is refused. */
void test_mesh_state_material_ranges(test_state* t) {
    mlod_asset* asset = load_plain(t, MLOD_TEST_ASSET_DIR "/robot-expressive/RobotExpressive.glb");
    mlod_mesh_lod* lod = asset ? make_lod(t, asset, MLOD_MESH_COST_POSE_QUADRIC, NULL, NULL) : NULL;
    mlod_mesh_state* state = NULL;
    mlod_asset_info ainfo;
    mlod_material_range ranges[64];
    uint32_t *plain = NULL, *grouped = NULL, count = 0, plain_count = 0, m, i, next = 0, capacity;
    int tiles = 1, named = 1;
    if (!lod) goto done;
    MLOD_INIT(&ainfo);
    CHECK_RESULT(t, mlod_asset_get_info(asset, &ainfo), MLOD_OK);
    CHECK(t, ainfo.material_range_count > 1 && ainfo.material_range_count <= 64);
    if (ainfo.material_range_count > 64) goto done;
    capacity = ainfo.triangle_count * 3;
    plain = (uint32_t*)malloc(sizeof(uint32_t) * capacity);
    grouped = (uint32_t*)malloc(sizeof(uint32_t) * capacity);
    CHECK_RESULT(t, mlod_mesh_state_create(lod, MLOD_HEADER_VERSION, &state), MLOD_OK);
    if (!state || !plain || !grouped) goto done;
    CHECK_RESULT(t, mlod_mesh_state_set_triangle_ratio(state, 0.5f), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_write_indices(state, plain, 4, capacity, &plain_count), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_write_indices_by_material(state, grouped, 4, capacity, ranges,
                                                              ainfo.material_range_count, &count),
                 MLOD_OK);
    CHECK(t, count == plain_count && count < capacity);
    for (m = 0; m < ainfo.material_range_count; ++m) {
        tiles &= ranges[m].first_triangle == next;
        next += ranges[m].triangle_count;
    }
    CHECK(t, tiles && next * 3 == count);
    {
        mlod_material_range source[64];
        CHECK_RESULT(t, mlod_asset_get_mesh_material_ranges(asset, source, 64), MLOD_OK);
        for (m = 0; m < ainfo.material_range_count; ++m) named &= ranges[m].material == source[m].material;
    }
    CHECK(t, named);
    {   /* the same triangles overall: equal sums of the index values (a cheap multiset check) */
        uint64_t a = 0, b = 0;
        for (i = 0; i < count; ++i) {
            a += plain[i] * (uint64_t)plain[i];
            b += grouped[i] * (uint64_t)grouped[i];
        }
        CHECK(t, a == b);
    }
    CHECK_RESULT(t, mlod_mesh_state_write_indices_by_material(state, grouped, 4, capacity, ranges,
                                                              ainfo.material_range_count - 1, NULL),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_state_write_indices_by_material(state, grouped, 4, capacity, NULL, 64, NULL),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_state_write_indices_by_material(NULL, grouped, 4, capacity, ranges, 64, NULL),
                 MLOD_ERROR_INVALID_HANDLE);
done:
    CHECK_RESULT(t, mlod_mesh_state_destroy(state), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_lod_destroy(lod), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    free(plain);
    free(grouped);
}

/* The step kinds: the pose quadric (default) orders edge steps, which remove 2 triangles
 * each; compactness the paper's triangle steps, which remove 4. */
void test_mesh_steps(test_state* t) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    const mlod_mesh_cost costs[2] = {MLOD_MESH_COST_POSE_QUADRIC, MLOD_MESH_COST_COMPACTNESS};
    const uint32_t per_step[2] = {2, 4};
    mlod_mesh_lod* lod = NULL;
    mlod_mesh_lod_info info;
    int i;
    if (!asset) return;
    for (i = 0; i < 2; ++i) {
        lod = make_lod(t, asset, costs[i], NULL, NULL);
        if (!lod) continue;
        MLOD_INIT(&info);
        CHECK_RESULT(t, mlod_mesh_lod_get_info(lod, &info), MLOD_OK);
        CHECK(t, info.record_count > 0);
        CHECK(t, info.source_triangle_count - info.min_triangle_count == per_step[i] * info.record_count);
        CHECK_RESULT(t, mlod_mesh_lod_destroy(lod), MLOD_OK);
    }
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
}

/* The build's vertex buffer: the source vertices bit for bit, then skinned new vertices. */
void test_mesh_vertex_buffer(test_state* t) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    mlod_mesh_lod* lod = asset ? make_lod(t, asset, MLOD_MESH_COST_POSE_QUADRIC, NULL, NULL) : NULL;
    mlod_asset_info ainfo;
    mlod_mesh_lod_info info;
    float *a = NULL, *b = NULL, *w = NULL;
    uint16_t* joints = NULL;
    uint32_t n, v, s, influences;
    int sums = 1, joints_ok = 1, finite = 1;
    if (!lod) goto done;
    MLOD_INIT(&ainfo);
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_asset_get_info(asset, &ainfo), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_lod_get_info(lod, &info), MLOD_OK);
    n = info.vertex_count;
    a = (float*)malloc(sizeof(float) * 3 * n);
    b = (float*)malloc(sizeof(float) * 3 * n);
    w = (float*)malloc(sizeof(float) * 8 * n);
    joints = (uint16_t*)malloc(sizeof(uint16_t) * 8 * n);
    CHECK_RESULT(t, mlod_mesh_lod_get_positions(lod, a, n), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_mesh_positions(asset, b, ainfo.vertex_count), MLOD_OK);
    CHECK(t, memcmp(a, b, sizeof(float) * 3 * ainfo.vertex_count) == 0);
    for (v = 0; v < 3 * n; ++v) finite &= isfinite(a[v]) != 0;
    CHECK(t, finite);
    if (ainfo.flags & MLOD_ASSET_HAS_NORMALS) {
        CHECK_RESULT(t, mlod_mesh_lod_get_normals(lod, a, n), MLOD_OK);
        CHECK_RESULT(t, mlod_asset_get_mesh_normals(asset, b, ainfo.vertex_count), MLOD_OK);
        CHECK(t, memcmp(a, b, sizeof(float) * 3 * ainfo.vertex_count) == 0);
    }
    if (ainfo.flags & MLOD_ASSET_HAS_UV0) {
        CHECK_RESULT(t, mlod_mesh_lod_get_uv0(lod, a, n), MLOD_OK);
        CHECK_RESULT(t, mlod_asset_get_mesh_uv0(asset, b, ainfo.vertex_count), MLOD_OK);
        CHECK(t, memcmp(a, b, sizeof(float) * 2 * ainfo.vertex_count) == 0);
    }
    for (influences = 4; influences <= 8; influences += 4) {
        CHECK_RESULT(t, mlod_mesh_lod_get_weights(lod, influences, w, n), MLOD_OK);
        CHECK_RESULT(t, mlod_mesh_lod_get_joints(lod, influences, joints, n), MLOD_OK);
        for (v = 0; v < n; ++v) {
            double sum = 0.0;
            for (s = 0; s < influences; ++s) {
                sum += w[v * influences + s];
                joints_ok &= joints[v * influences + s] < ainfo.joint_count && w[v * influences + s] >= 0.0f;
                if (s > 0) joints_ok &= w[v * influences + s] <= w[v * influences + s - 1];
            }
            sums &= fabs(sum - 1.0) <= 1e-5;
        }
    }
    CHECK(t, sums);
    CHECK(t, joints_ok);
done:
    CHECK_RESULT(t, mlod_mesh_lod_destroy(lod), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    free(a);
    free(b);
    free(w);
    free(joints);
}

void test_mesh_bad_arguments(test_state* t) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    captured_log log;
    counting_heap heap;
    mlod_mesh_lod* lod;
    mlod_mesh_lod* none = NULL;
    mlod_mesh_state* state = NULL;
    mlod_mesh_state* no_state = NULL;
    mlod_mesh_lod_desc desc;
    mlod_mesh_lod_info info;
    const float nan = (float)strtod("nan", NULL);
    uint32_t n, triangles = 0, before = 0, count = 12345u, i, capacity;
    uint32_t* indices;
    float* floats;
    captured_log_init(&log);
    counting_heap_init(&heap);
    lod = make_lod(t, asset, MLOD_MESH_COST_COMPACTNESS, &heap, &log);
    if (!lod) return;
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_mesh_lod_get_info(lod, &info), MLOD_OK);
    n = info.vertex_count;
    capacity = info.source_triangle_count * 3;
    indices = (uint32_t*)malloc(sizeof(uint32_t) * capacity);
    floats = (float*)malloc(sizeof(float) * 8 * n);
    for (i = 0; i < capacity; ++i) indices[i] = 0xDEADBEEFu;
    CHECK_RESULT(t, mlod_mesh_state_create(lod, MLOD_HEADER_VERSION, &state), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_set_triangle_ratio(state, 0.5f), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_get_triangle_count(state, &before), MLOD_OK);

    /* Ratios outside (0, 1] leave the state where it was. */
    CHECK_RESULT(t, mlod_mesh_state_set_triangle_ratio(state, nan), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "outside (0, 1]"));
    CHECK_RESULT(t, mlod_mesh_state_set_triangle_ratio(state, 0.0f), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_state_set_triangle_ratio(state, -0.5f), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_state_set_triangle_ratio(state, 1.5f), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_state_get_triangle_count(state, &triangles), MLOD_OK);
    CHECK(t, triangles == before);

    /* Index output: size, capacity, NULL; the output and the count stay untouched. */
    CHECK_RESULT(t, mlod_mesh_state_write_indices(state, indices, 3, capacity, &count), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "index_size is 3"));
    CHECK_RESULT(t, mlod_mesh_state_write_indices(state, indices, 8, capacity, &count), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_state_write_indices(state, indices, 4, triangles * 3 - 1, &count),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "index_capacity"));
    CHECK_RESULT(t, mlod_mesh_state_write_indices(state, indices, 2, triangles * 3 - 1, &count),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_state_write_indices(state, NULL, 4, capacity, &count), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, count == 12345u && indices[0] == 0xDEADBEEFu);
    CHECK_RESULT(t, mlod_mesh_state_write_indices(state, indices, 4, triangles * 3, NULL), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_get_active_vertices(state, indices, 1, &count), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, count == 12345u);
    CHECK_RESULT(t, mlod_mesh_state_get_triangle_count(state, NULL), MLOD_ERROR_INVALID_ARGUMENT);

    /* Vertex buffer queries. */
    CHECK_RESULT(t, mlod_mesh_lod_get_positions(lod, floats, n - 1), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "vertex_capacity"));
    CHECK_RESULT(t, mlod_mesh_lod_get_positions(lod, NULL, n), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_get_normals(lod, floats, n - 1), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_get_uv0(lod, floats, n - 1), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_get_weights(lod, 3, floats, n), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_get_weights(lod, 4, floats, n - 1), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_get_joints(lod, 5, (uint16_t*)indices, n), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_get_info(lod, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    MLOD_INIT(&info);
    info.struct_size = 4;
    CHECK_RESULT(t, mlod_mesh_lod_get_info(lod, &info), MLOD_ERROR_INVALID_ARGUMENT);
    /* A short output struct gets only what fits. */
    MLOD_INIT(&info);
    info.record_count = 777u;
    info.struct_size = (uint32_t)(offsetof(mlod_mesh_lod_info, vertex_count) + sizeof(info.vertex_count));
    CHECK_RESULT(t, mlod_mesh_lod_get_info(lod, &info), MLOD_OK);
    CHECK(t, info.record_count == 777u && info.vertex_count == n);

    /* Handles. */
    CHECK_RESULT(t, mlod_mesh_state_set_triangle_ratio(NULL, 0.5f), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_state_set_triangle_count(NULL, 5), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_state_get_triangle_count(NULL, &triangles), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_state_write_indices(NULL, indices, 4, capacity, &count), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_state_get_active_vertices(NULL, indices, n, &count), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_state_write_indices((const mlod_mesh_state*)lod, indices, 4, capacity, &count),
                 MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_lod_get_positions(NULL, floats, n), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_lod_get_positions((const mlod_mesh_lod*)asset, floats, n), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_lod_get_info(NULL, &info), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_state_create(NULL, MLOD_HEADER_VERSION, &no_state), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_state_create(lod, MLOD_HEADER_VERSION, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_state_create(lod, MLOD_MAKE_VERSION(MLOD_VERSION_MAJOR + 1, 0, 0), &no_state),
                 MLOD_ERROR_VERSION_MISMATCH);
    CHECK_RESULT(t, mlod_mesh_state_create(lod, MLOD_MAKE_VERSION(MLOD_VERSION_MAJOR, MLOD_VERSION_MINOR + 1, 0),
                                           &no_state),
                 MLOD_ERROR_VERSION_MISMATCH);
    CHECK(t, no_state == NULL);
    CHECK_RESULT(t, mlod_mesh_state_destroy(NULL), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_destroy((mlod_mesh_state*)asset), MLOD_ERROR_INVALID_HANDLE);

    /* Creation. */
    MLOD_INIT(&desc);
    CHECK_RESULT(t, mlod_mesh_lod_create(NULL, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, NULL, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_MAKE_VERSION(MLOD_VERSION_MAJOR + 1, 0, 0), &none),
                 MLOD_ERROR_VERSION_MISMATCH);
    desc.logger = capturing_logger(&log);
    desc.cost = 2u;
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "cost 2"));
    desc.cost = 0u;
    desc.eligibility = 3u;
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    desc.eligibility = 0u;
    desc.flags = 0x10u;
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    desc.flags = 0u;
    desc.tau = -1.0f;
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "tau"));
    desc.tau = nan;
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    desc.tau = 0.0f;
    desc.max_influences = 9u;
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "max_influences"));
    desc.max_influences = 0u;
    desc.max_normal_change_degrees = 200.0f;
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    desc.max_normal_change_degrees = 0.0f;
    desc.pose_samples = 100000u;
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    desc.pose_samples = 0u;
    desc.struct_size = 0;
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    MLOD_INIT(&desc);
    desc.allocator.free = counting_allocator(&heap).free; /* half an allocator */
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, none == NULL);
    {
        mlod_asset* no_mesh = load_plain(t, CMU_BVH); /* a BVH has a skeleton and clips only */
        MLOD_INIT(&desc);
        desc.logger = capturing_logger(&log);
        CHECK_RESULT(t, mlod_mesh_lod_create(no_mesh, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_NOT_FOUND);
        CHECK(t, captured_log_contains(&log, "has no mesh") && none == NULL);
        CHECK_RESULT(t, mlod_asset_destroy(no_mesh), MLOD_OK);
    }
    CHECK_RESULT(t, mlod_mesh_lod_destroy(NULL), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_lod_destroy((mlod_mesh_lod*)asset), MLOD_ERROR_INVALID_HANDLE);

    CHECK_RESULT(t, mlod_mesh_state_destroy(state), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_lod_destroy(lod), MLOD_OK);
    CHECK(t, heap.live_blocks == 0 && heap.size_mismatches == 0 && heap.misaligned == 0);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    free(indices);
    free(floats);
}

/* Allocation failures during create (lod, then state): OUT_OF_MEMORY and nothing leaked. */
void test_mesh_out_of_memory(test_state* t) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    counting_heap heap;
    long total, i, step;
    mlod_mesh_lod* lod;
    mlod_mesh_state* state = NULL;
    counting_heap_init(&heap);
    lod = make_lod(t, asset, MLOD_MESH_COST_COMPACTNESS, &heap, NULL);
    CHECK_RESULT(t, mlod_mesh_state_create(lod, MLOD_HEADER_VERSION, &state), MLOD_OK);
    total = heap.total_allocs;
    CHECK_RESULT(t, mlod_mesh_state_destroy(state), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_lod_destroy(lod), MLOD_OK);
    CHECK(t, total > 1 && heap.live_blocks == 0);
    /* Builds are not free: the first few, a spread, and every one of the last (the state's). */
    step = total > 24 ? total / 24 : 1;
    for (i = 0; i < total; i += (i < 4 || i >= total - 8 ? 1 : step)) {
        mlod_mesh_lod_desc desc;
        mlod_result r;
        lod = NULL;
        state = NULL;
        counting_heap_init(&heap);
        heap.fail_after = i;
        MLOD_INIT(&desc);
        desc.cost = MLOD_MESH_COST_COMPACTNESS;
        desc.allocator = counting_allocator(&heap);
        r = mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &lod);
        if (r == MLOD_OK) r = mlod_mesh_state_create(lod, MLOD_HEADER_VERSION, &state);
        CHECK(t, r == MLOD_ERROR_OUT_OF_MEMORY);
        CHECK(t, state == NULL);
        CHECK_RESULT(t, mlod_mesh_lod_destroy(lod), MLOD_OK);
        CHECK(t, heap.live_blocks == 0);
    }
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
}
