/* mlod_asset_create from hand-made host arrays: a two-joint bar bent by one clip. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "capi_test_util.h"

#define BAR_RINGS 3
#define BAR_SIDES 4
#define BAR_VERTS (BAR_RINGS * BAR_SIDES)
#define BAR_TRIS ((BAR_RINGS - 1) * BAR_SIDES * 2)
#define BAR_KEYS 3

/* Every array of the bar, owned here so a test can break one value at a time. */
typedef struct bar {
    const char* names[2];
    int32_t parents[2];
    float bind[2 * 10];
    float positions[BAR_VERTS * 3];
    float normals[BAR_VERTS * 3];
    float uv[BAR_VERTS * 2];
    uint16_t joints[BAR_VERTS * 2];
    float weights[BAR_VERTS * 2];
    uint32_t indices[BAR_TRIS * 3];
    mlod_material_range ranges[2];
    float keys[BAR_KEYS * 2 * 10];
    mlod_clip_data clip;
} bar;

static void set_trs(float* trs, float tx, float ty, float tz, float angle_z) {
    const float values[10] = {tx, ty, tz, 0.0f, 0.0f, sinf(angle_z * 0.5f), cosf(angle_z * 0.5f), 1.0f, 1.0f, 1.0f};
    memcpy(trs, values, sizeof(values));
}

static void make_bar(bar* b) {
    int r, s, k, i = 0;
    memset(b, 0, sizeof(*b));
    b->names[0] = "root";
    b->names[1] = "tip";
    b->parents[0] = -1;
    b->parents[1] = 0;
    set_trs(b->bind + 0, 0.0f, 0.0f, 0.0f, 0.0f);
    set_trs(b->bind + 10, 0.0f, 1.0f, 0.0f, 0.0f);
    for (r = 0; r < BAR_RINGS; ++r) {
        for (s = 0; s < BAR_SIDES; ++s) {
            const int v = r * BAR_SIDES + s;
            const float x = (s == 0 || s == 3) ? 0.1f : -0.1f, z = s < 2 ? 0.1f : -0.1f;
            b->positions[v * 3 + 0] = x;
            b->positions[v * 3 + 1] = (float)r;
            b->positions[v * 3 + 2] = z;
            b->normals[v * 3 + 0] = x * 7.0710678f;
            b->normals[v * 3 + 2] = z * 7.0710678f;
            b->uv[v * 2 + 0] = (float)r / (BAR_RINGS - 1);
            b->uv[v * 2 + 1] = (float)s / BAR_SIDES;
            /* Deliberately unsorted and unnormalized: the library sorts and renormalizes. */
            b->joints[v * 2 + 0] = 1;
            b->joints[v * 2 + 1] = 0;
            b->weights[v * 2 + 0] = r == 0 ? 0.0f : r == 1 ? 2.0f : 1.0f;
            b->weights[v * 2 + 1] = r == 0 ? 1.0f : r == 1 ? 2.0f : 0.0f;
        }
    }
    for (r = 0; r + 1 < BAR_RINGS; ++r) {
        for (s = 0; s < BAR_SIDES; ++s) {
            const uint32_t a = (uint32_t)(r * BAR_SIDES + s), c = (uint32_t)(r * BAR_SIDES + (s + 1) % BAR_SIDES);
            const uint32_t quad[6] = {a, c, a + BAR_SIDES, c, c + BAR_SIDES, a + BAR_SIDES};
            memcpy(b->indices + i, quad, sizeof(quad));
            i += 6;
        }
    }
    b->ranges[0].first_triangle = 0;
    b->ranges[0].triangle_count = BAR_TRIS / 2;
    b->ranges[0].material = 0;
    b->ranges[1].first_triangle = BAR_TRIS / 2;
    b->ranges[1].triangle_count = BAR_TRIS / 2;
    b->ranges[1].material = 1;
    for (k = 0; k < BAR_KEYS; ++k) {
        set_trs(b->keys + (k * 2 + 0) * 10, 0.0f, 0.0f, 0.0f, 0.0f);
        set_trs(b->keys + (k * 2 + 1) * 10, 0.0f, 1.0f, 0.0f, 0.785398163f * (float)k);
    }
    b->clip.name = "bend";
    b->clip.key_count = BAR_KEYS;
    b->clip.sample_rate = 30.0f;
    b->clip.first_key_time = 0.0f;
    b->clip.duration = 0.0f; /* -> the last key's time */
    b->clip.keys = b->keys;
}

static void bar_desc(bar* b, mlod_asset_create_desc* d, counting_heap* heap, captured_log* log) {
    MLOD_INIT(d);
    d->joint_count = 2;
    d->joint_names = b->names;
    d->joint_parents = b->parents;
    d->bind_pose = b->bind;
    d->vertex_count = BAR_VERTS;
    d->influences_per_vertex = 2;
    d->positions = b->positions;
    d->normals = b->normals;
    d->uv0 = b->uv;
    d->joints = b->joints;
    d->weights = b->weights;
    d->indices = b->indices;
    d->index_count = BAR_TRIS * 3;
    d->material_ranges = b->ranges;
    d->material_range_count = 2;
    d->clips = &b->clip;
    d->clip_count = 1;
    d->allocator = counting_allocator(heap);
    d->logger = capturing_logger(log);
}

static int near(float a, float b) { return fabsf(a - b) <= 1e-6f; }

static void check_round_trip(test_state* t, const mlod_asset* asset, const bar* b) {
    mlod_asset_info info;
    mlod_clip_info clip;
    int32_t parents[2];
    float bind[20], inverse_bind[32], positions[BAR_VERTS * 3], normals[BAR_VERTS * 3], uv[BAR_VERTS * 2];
    uint16_t joints[BAR_VERTS * 4];
    float weights[BAR_VERTS * 4], keys[BAR_KEYS * 20];
    uint32_t indices[BAR_TRIS * 3], index = 99, v;
    mlod_material_range ranges[2];
    const char* name = NULL;
    int i, same = 1;

    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_asset_get_info(asset, &info), MLOD_OK);
    CHECK(t, info.joint_count == 2 && info.vertex_count == BAR_VERTS && info.triangle_count == BAR_TRIS);
    CHECK(t, info.clip_count == 1 && info.max_influences == 2 && info.material_range_count == 2);
    CHECK(t, info.source_vertex_count == BAR_VERTS && info.source_triangle_count == BAR_TRIS);
    CHECK(t, info.rigid_attachment_count == 0);
    CHECK(t, info.flags == (MLOD_ASSET_HAS_MESH | MLOD_ASSET_HAS_NORMALS | MLOD_ASSET_HAS_UV0));

    CHECK_RESULT(t, mlod_asset_get_joint_name(asset, 1, &name), MLOD_OK);
    CHECK(t, name && strcmp(name, "tip") == 0);
    CHECK_RESULT(t, mlod_asset_find_joint(asset, "tip", &index), MLOD_OK);
    CHECK(t, index == 1);
    CHECK_RESULT(t, mlod_asset_get_joint_parents(asset, parents, 2), MLOD_OK);
    CHECK(t, parents[0] == -1 && parents[1] == 0);
    CHECK_RESULT(t, mlod_asset_get_bind_pose(asset, bind, 2), MLOD_OK);
    for (i = 0; i < 20; ++i) same &= near(bind[i], b->bind[i]);
    CHECK(t, same);
    /* Computed from the bind pose: the root is the identity, the tip undoes its +1 y. */
    CHECK_RESULT(t, mlod_asset_get_inverse_bind_matrices(asset, inverse_bind, 2), MLOD_OK);
    for (i = 0, same = 1; i < 16; ++i) {
        const float identity = (i % 5 == 0) ? 1.0f : 0.0f;
        same &= near(inverse_bind[i], identity);
        same &= near(inverse_bind[16 + i], i == 13 ? -1.0f : identity);
    }
    CHECK(t, same);

    CHECK_RESULT(t, mlod_asset_get_mesh_positions(asset, positions, BAR_VERTS), MLOD_OK);
    CHECK(t, memcmp(positions, b->positions, sizeof(positions)) == 0);
    CHECK_RESULT(t, mlod_asset_get_mesh_normals(asset, normals, BAR_VERTS), MLOD_OK);
    CHECK(t, memcmp(normals, b->normals, sizeof(normals)) == 0);
    CHECK_RESULT(t, mlod_asset_get_mesh_uv0(asset, uv, BAR_VERTS), MLOD_OK);
    CHECK(t, memcmp(uv, b->uv, sizeof(uv)) == 0);
    CHECK_RESULT(t, mlod_asset_get_mesh_indices(asset, indices, BAR_TRIS * 3), MLOD_OK);
    CHECK(t, memcmp(indices, b->indices, sizeof(indices)) == 0);
    CHECK_RESULT(t, mlod_asset_get_mesh_material_ranges(asset, ranges, 2), MLOD_OK);
    CHECK(t, ranges[1].first_triangle == BAR_TRIS / 2 && ranges[1].triangle_count == BAR_TRIS / 2 &&
                 ranges[1].material == 1);

    /* Influences come back sorted (ties by joint index), renormalized, padded with zero slots. */
    CHECK_RESULT(t, mlod_asset_get_mesh_joints(asset, 4, joints, BAR_VERTS), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_mesh_weights(asset, 4, weights, BAR_VERTS), MLOD_OK);
    for (v = 0, same = 1; v < BAR_VERTS; ++v) {
        const uint32_t ring = v / BAR_SIDES;
        const uint16_t* jv = joints + v * 4;
        const float* wv = weights + v * 4;
        if (ring == 0) same &= jv[0] == 0 && wv[0] == 1.0f && wv[1] == 0.0f;
        if (ring == 1) same &= jv[0] == 0 && jv[1] == 1 && wv[0] == 0.5f && wv[1] == 0.5f;
        if (ring == 2) same &= jv[0] == 1 && wv[0] == 1.0f && wv[1] == 0.0f;
        same &= jv[2] == 0 && jv[3] == 0 && wv[2] == 0.0f && wv[3] == 0.0f;
    }
    CHECK(t, same);

    MLOD_INIT(&clip);
    CHECK_RESULT(t, mlod_asset_get_clip_info(asset, 0, &clip), MLOD_OK);
    CHECK(t, clip.key_count == BAR_KEYS && clip.sample_rate == 30.0f && clip.first_key_time == 0.0f);
    CHECK(t, near(clip.duration, 2.0f / 30.0f));
    CHECK(t, clip.name && strcmp(clip.name, "bend") == 0);
    CHECK_RESULT(t, mlod_asset_find_clip(asset, "bend", &index), MLOD_OK);
    CHECK(t, index == 0);
    CHECK_RESULT(t, mlod_asset_get_clip_keys(asset, 0, keys, BAR_KEYS), MLOD_OK);
    for (i = 0, same = 1; i < BAR_KEYS * 20; ++i) same &= near(keys[i], b->keys[i]);
    CHECK(t, same);
}

void test_host_data_round_trip(test_state* t) {
    bar b;
    counting_heap heap;
    captured_log log;
    mlod_asset_create_desc desc;
    mlod_asset* asset = NULL;
    make_bar(&b);
    counting_heap_init(&heap);
    captured_log_init(&log);
    bar_desc(&b, &desc, &heap, &log);
    CHECK_RESULT(t, mlod_asset_create(&desc, MLOD_HEADER_VERSION, &asset), MLOD_OK);
    if (!asset) {
        fprintf(stderr, "%s", log.all);
        return;
    }
    CHECK(t, heap.total_allocs > 0);
    check_round_trip(t, asset, &b);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    CHECK(t, heap.live_blocks == 0 && heap.live_bytes == 0 && heap.size_mismatches == 0);

    /* Given inverse bind matrices are kept as they are; unnamed joints get "joint_<i>". */
    {
        float given[32];
        const char* name = NULL;
        float out[32];
        uint32_t index = 0;
        int i;
        for (i = 0; i < 32; ++i) given[i] = (i % 5 == 0) ? 1.0f : 0.0f;
        given[16 + 13] = -1.0f;
        given[16 + 12] = 0.25f; /* not what the bind pose implies: must survive anyway */
        desc.inverse_bind_matrices = given;
        desc.joint_names = NULL;
        asset = NULL;
        CHECK_RESULT(t, mlod_asset_create(&desc, MLOD_HEADER_VERSION, &asset), MLOD_OK);
        CHECK_RESULT(t, mlod_asset_get_inverse_bind_matrices(asset, out, 2), MLOD_OK);
        CHECK(t, memcmp(out, given, sizeof(out)) == 0);
        CHECK_RESULT(t, mlod_asset_get_joint_name(asset, 1, &name), MLOD_OK);
        CHECK(t, name && strcmp(name, "joint_1") == 0);
        CHECK_RESULT(t, mlod_asset_find_joint(asset, "joint_0", &index), MLOD_OK);
        CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    }

    /* The shortest desc (through bind_pose): a skeleton with no mesh and no clips. */
    {
        mlod_asset_info info;
        float none[3] = {5.0f, 5.0f, 5.0f};
        desc.struct_size = (uint32_t)(offsetof(mlod_asset_create_desc, bind_pose) + sizeof(desc.bind_pose));
        asset = NULL;
        CHECK_RESULT(t, mlod_asset_create(&desc, MLOD_HEADER_VERSION, &asset), MLOD_OK);
        MLOD_INIT(&info);
        CHECK_RESULT(t, mlod_asset_get_info(asset, &info), MLOD_OK);
        CHECK(t, info.joint_count == 2 && info.vertex_count == 0 && info.clip_count == 0 && info.flags == 0);
        CHECK_RESULT(t, mlod_asset_get_mesh_positions(asset, NULL, 0), MLOD_OK); /* nothing to write */
        CHECK_RESULT(t, mlod_asset_get_mesh_normals(asset, none, 1), MLOD_ERROR_NOT_FOUND);
        CHECK(t, none[0] == 5.0f);
        CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
        desc.struct_size = (uint32_t)offsetof(mlod_asset_create_desc, bind_pose);
        asset = NULL;
        CHECK_RESULT(t, mlod_asset_create(&desc, MLOD_HEADER_VERSION, &asset), MLOD_ERROR_INVALID_ARGUMENT);
        CHECK(t, asset == NULL);
    }
}

typedef void (*bar_breaker)(bar* b, mlod_asset_create_desc* d);

static void parent_after_child(bar* b, mlod_asset_create_desc* d) { (void)d; b->parents[0] = 1; b->parents[1] = -1; }
static void nan_position(bar* b, mlod_asset_create_desc* d) { (void)d; b->positions[16] = (float)NAN; }
static void index_past_vertices(bar* b, mlod_asset_create_desc* d) { (void)d; b->indices[7] = BAR_VERTS; }
static void joint_past_joints(bar* b, mlod_asset_create_desc* d) { (void)d; b->joints[2 * 5] = 2; b->weights[2 * 5] = 1.0f; }
static void negative_weight(bar* b, mlod_asset_create_desc* d) { (void)d; b->weights[2 * 6 + 1] = -0.5f; }
static void all_zero_weights(bar* b, mlod_asset_create_desc* d) { (void)d; b->weights[0] = b->weights[1] = 0.0f; }
static void nan_bind(bar* b, mlod_asset_create_desc* d) { (void)d; b->bind[10 + 1] = (float)INFINITY; }
static void zero_quaternion(bar* b, mlod_asset_create_desc* d) { (void)d; memset(b->bind + 13, 0, 4 * sizeof(float)); }
static void nan_clip_key(bar* b, mlod_asset_create_desc* d) { (void)d; b->keys[25] = (float)NAN; }
static void zero_rate(bar* b, mlod_asset_create_desc* d) { (void)d; b->clip.sample_rate = 0.0f; }
static void no_keys(bar* b, mlod_asset_create_desc* d) { (void)d; b->clip.key_count = 0; }
static void ragged_indices(bar* b, mlod_asset_create_desc* d) { (void)b; d->index_count = BAR_TRIS * 3 - 1; }
static void gap_in_ranges(bar* b, mlod_asset_create_desc* d) { (void)d; b->ranges[1].first_triangle += 1; }
static void no_joints(bar* b, mlod_asset_create_desc* d) { (void)b; d->joint_count = 0; d->vertex_count = 0; d->index_count = 0; d->clip_count = 0; d->material_range_count = 0; }
static void no_parents(bar* b, mlod_asset_create_desc* d) { (void)b; d->joint_parents = NULL; }
static void no_positions(bar* b, mlod_asset_create_desc* d) { (void)b; d->positions = NULL; }
static void no_weights(bar* b, mlod_asset_create_desc* d) { (void)b; d->weights = NULL; }
static void zero_influences(bar* b, mlod_asset_create_desc* d) { (void)b; d->influences_per_vertex = 0; }
static void nine_influences(bar* b, mlod_asset_create_desc* d) { (void)b; d->influences_per_vertex = 9; }
static void no_indices(bar* b, mlod_asset_create_desc* d) { (void)b; d->indices = NULL; }
static void no_clip_array(bar* b, mlod_asset_create_desc* d) { (void)b; d->clips = NULL; }
static void too_many_joints(bar* b, mlod_asset_create_desc* d) { (void)b; d->joint_count = 70000; }
static void half_allocator(bar* b, mlod_asset_create_desc* d) { (void)b; d->allocator.free = NULL; }

typedef struct bad_case {
    const char* name;
    bar_breaker breaker;
    mlod_result expected;
    const char* message; /* expected in the log */
} bad_case;

void test_host_data_rejected(test_state* t) {
    static const bad_case cases[] = {
        {"parent after child", parent_after_child, MLOD_ERROR_INVALID_DATA, "parent 1"},
        {"NaN position", nan_position, MLOD_ERROR_INVALID_DATA, "vertex 5 has a non-finite position"},
        {"index past vertex count", index_past_vertices, MLOD_ERROR_INVALID_DATA, "index 7"},
        {"joint past joint count", joint_past_joints, MLOD_ERROR_INVALID_DATA, "vertex 5 uses joint 2"},
        {"negative weight", negative_weight, MLOD_ERROR_INVALID_DATA, "vertex 6 has a negative weight"},
        {"all-zero weights", all_zero_weights, MLOD_ERROR_INVALID_DATA, "vertex 0 has all-zero weights"},
        {"infinite bind translation", nan_bind, MLOD_ERROR_INVALID_DATA, "joint 1"},
        {"zero bind quaternion", zero_quaternion, MLOD_ERROR_INVALID_DATA, "zero-length"},
        {"NaN clip key", nan_clip_key, MLOD_ERROR_INVALID_DATA, "clip 'bend' key 1"},
        {"zero sample rate", zero_rate, MLOD_ERROR_INVALID_DATA, "clip 'bend'"},
        {"clip without keys", no_keys, MLOD_ERROR_INVALID_DATA, "no keys"},
        {"index count not a multiple of 3", ragged_indices, MLOD_ERROR_INVALID_DATA, "multiple of 3"},
        {"material ranges with a gap", gap_in_ranges, MLOD_ERROR_INVALID_DATA, "material ranges"},
        {"no joints", no_joints, MLOD_ERROR_INVALID_DATA, "no joints"},
        {"NULL joint_parents", no_parents, MLOD_ERROR_INVALID_ARGUMENT, "joint_parents"},
        {"NULL positions", no_positions, MLOD_ERROR_INVALID_ARGUMENT, "positions"},
        {"NULL weights", no_weights, MLOD_ERROR_INVALID_ARGUMENT, "weights"},
        {"0 influences per vertex", zero_influences, MLOD_ERROR_INVALID_ARGUMENT, "influences_per_vertex"},
        {"9 influences per vertex", nine_influences, MLOD_ERROR_INVALID_ARGUMENT, "influences_per_vertex"},
        {"NULL indices", no_indices, MLOD_ERROR_INVALID_ARGUMENT, "indices"},
        {"NULL clips", no_clip_array, MLOD_ERROR_INVALID_ARGUMENT, "clips"},
        {"70000 joints", too_many_joints, MLOD_ERROR_UNSUPPORTED, "65535"},
        {"half an allocator", half_allocator, MLOD_ERROR_INVALID_ARGUMENT, "allocator"},
    };
    size_t i;
    for (i = 0; i < sizeof(cases) / sizeof(cases[0]); ++i) {
        bar b;
        counting_heap heap;
        captured_log log;
        mlod_asset_create_desc desc;
        mlod_asset* sentinel = (mlod_asset*)&heap;
        mlod_asset* asset = sentinel;
        mlod_result r;
        const int failures_before = t->failures;
        make_bar(&b);
        counting_heap_init(&heap);
        captured_log_init(&log);
        bar_desc(&b, &desc, &heap, &log);
        cases[i].breaker(&b, &desc);
        r = mlod_asset_create(&desc, MLOD_HEADER_VERSION, &asset);
        CHECK(t, r == cases[i].expected);
        CHECK(t, asset == sentinel);
        CHECK(t, log.errors >= 1 && captured_log_contains(&log, cases[i].message));
        CHECK(t, cases[i].expected == MLOD_ERROR_INVALID_ARGUMENT || captured_log_contains(&log, "host data"));
        CHECK(t, heap.live_blocks == 0);
        if (t->failures != failures_before)
            fprintf(stderr, "  case '%s': got %d (%s), log:\n%s", cases[i].name, (int)r, mlod_result_string(r),
                    log.all);
    }
    {
        mlod_asset* asset = NULL;
        CHECK_RESULT(t, mlod_asset_create(NULL, MLOD_HEADER_VERSION, &asset), MLOD_ERROR_INVALID_ARGUMENT);
    }
}

void test_host_data_out_of_memory(test_state* t) {
    long n;
    int saw_oom = 0, succeeded = 0;
    for (n = 0; n < 100000 && !succeeded; ++n) {
        bar b;
        counting_heap heap;
        captured_log log;
        mlod_asset_create_desc desc;
        mlod_asset* asset = NULL;
        mlod_result r;
        make_bar(&b);
        counting_heap_init(&heap);
        captured_log_init(&log);
        heap.fail_after = n;
        bar_desc(&b, &desc, &heap, &log);
        r = mlod_asset_create(&desc, MLOD_HEADER_VERSION, &asset);
        if (r == MLOD_OK) {
            succeeded = 1;
            check_round_trip(t, asset, &b);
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

void test_host_data_wide_influences(test_state* t) {
    /* Six influences per vertex, read back with 8 (all, sorted) and with 4 (the largest
     * four, renormalized so they still sum to 1). */
    const int32_t parents[6] = {-1, 0, 1, 2, 3, 4};
    float bind[60];
    const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    uint16_t joints[18];
    float weights[18];
    const uint32_t indices[3] = {0, 1, 2};
    uint16_t out_joints8[24], out_joints4[12];
    float out_weights8[24], out_weights4[12];
    counting_heap heap;
    captured_log log;
    mlod_asset_create_desc desc;
    mlod_asset_info info;
    mlod_asset* asset = NULL;
    int v, s, same = 1;
    for (s = 0; s < 6; ++s) set_trs(bind + s * 10, 0.0f, s ? 1.0f : 0.0f, 0.0f, 0.0f);
    for (v = 0; v < 3; ++v)
        for (s = 0; s < 6; ++s) {
            joints[v * 6 + s] = (uint16_t)(5 - s); /* smallest weight first: must be sorted */
            weights[v * 6 + s] = (float)(s + 1);
        }
    counting_heap_init(&heap);
    captured_log_init(&log);
    MLOD_INIT(&desc);
    desc.joint_count = 6;
    desc.joint_parents = parents;
    desc.bind_pose = bind;
    desc.vertex_count = 3;
    desc.influences_per_vertex = 6;
    desc.positions = positions;
    desc.joints = joints;
    desc.weights = weights;
    desc.indices = indices;
    desc.index_count = 3;
    desc.allocator = counting_allocator(&heap);
    desc.logger = capturing_logger(&log);
    CHECK_RESULT(t, mlod_asset_create(&desc, MLOD_HEADER_VERSION, &asset), MLOD_OK);
    if (!asset) {
        fprintf(stderr, "%s", log.all);
        return;
    }
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_asset_get_info(asset, &info), MLOD_OK);
    CHECK(t, info.max_influences == 6 && (info.flags & MLOD_ASSET_HAS_NORMALS) == 0);
    CHECK_RESULT(t, mlod_asset_get_mesh_joints(asset, 8, out_joints8, 3), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_mesh_weights(asset, 8, out_weights8, 3), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_mesh_joints(asset, 4, out_joints4, 3), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_mesh_weights(asset, 4, out_weights4, 3), MLOD_OK);
    for (v = 0; v < 3; ++v) {
        float sum4 = 0.0f;
        for (s = 0; s < 8; ++s) {
            same &= out_joints8[v * 8 + s] == (s < 6 ? s : 0);
            same &= near(out_weights8[v * 8 + s], s < 6 ? (float)(6 - s) / 21.0f : 0.0f);
        }
        for (s = 0; s < 4; ++s) {
            same &= out_joints4[v * 4 + s] == s;
            same &= near(out_weights4[v * 4 + s], (float)(6 - s) / 18.0f);
            sum4 += out_weights4[v * 4 + s];
        }
        same &= near(sum4, 1.0f);
    }
    CHECK(t, same);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    CHECK(t, heap.live_blocks == 0);
}
