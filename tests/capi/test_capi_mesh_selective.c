/* Selective, view-dependent and shared mesh LoD through mlod.h (C99), on CesiumMan: the
 * record DAG is consistent (parents < record < children, both directions listed), single
 * records apply and undo only when their dependencies hold (state unchanged otherwise),
 * undoing in reverse restores the source index buffer exactly, view-dependent selection
 * reaches the count and keeps what faces the eye, shared levels equal the progressive
 * state at their record level, and every bad argument fails as documented. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capi_test_util.h"


typedef struct mesh_fixture {
    mlod_asset* asset;
    mlod_mesh_lod* lod;
    mlod_mesh_lod_info info;
    uint32_t capacity;  /* indices of the source mesh (the most any level has) */
    uint32_t* source;   /* the asset's index buffer */
    uint32_t* indices;  /* scratch index buffers */
    uint32_t* indices2;
    uint16_t* indices16;
} mesh_fixture;

static int open_fixture(test_state* t, mesh_fixture* f, uint32_t shared_levels, counting_heap* heap,
                        captured_log* log) {
    mlod_mesh_lod_desc desc;
    memset(f, 0, sizeof(*f));
    f->asset = load_plain(t, CESIUM_MAN);
    if (!f->asset) return 0;
    MLOD_INIT(&desc);
    desc.shared_level_count = shared_levels;
    if (heap) desc.allocator = counting_allocator(heap);
    if (log) desc.logger = capturing_logger(log);
    CHECK_RESULT(t, mlod_mesh_lod_create(f->asset, &desc, MLOD_HEADER_VERSION, &f->lod), MLOD_OK);
    if (!f->lod) return 0;
    MLOD_INIT(&f->info);
    CHECK_RESULT(t, mlod_mesh_lod_get_info(f->lod, &f->info), MLOD_OK);
    f->capacity = f->info.source_triangle_count * 3;
    f->source = (uint32_t*)malloc(sizeof(uint32_t) * f->capacity);
    f->indices = (uint32_t*)malloc(sizeof(uint32_t) * f->capacity);
    f->indices2 = (uint32_t*)malloc(sizeof(uint32_t) * f->capacity);
    f->indices16 = (uint16_t*)malloc(sizeof(uint16_t) * f->capacity);
    CHECK_RESULT(t, mlod_asset_get_mesh_indices(f->asset, f->source, f->capacity), MLOD_OK);
    return f->info.record_count > 0;
}

static void close_fixture(test_state* t, mesh_fixture* f) {
    CHECK_RESULT(t, mlod_mesh_lod_destroy(f->lod), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_destroy(f->asset), MLOD_OK);
    free(f->source);
    free(f->indices);
    free(f->indices2);
    free(f->indices16);
}

static uint32_t write_state(test_state* t, const mesh_fixture* f, const mlod_mesh_state* state, uint32_t* out) {
    uint32_t count = 0;
    CHECK_RESULT(t, mlod_mesh_state_write_indices(state, out, 4, f->capacity, &count), MLOD_OK);
    return count;
}

static int same_indices(const uint32_t* a, const uint32_t* b, uint32_t count) {
    return memcmp(a, b, sizeof(uint32_t) * count) == 0;
}

static int compare_triangles(const void* pa, const void* pb) {
    const uint32_t* a = (const uint32_t*)pa;
    const uint32_t* b = (const uint32_t*)pb;
    int i;
    for (i = 0; i < 3; ++i)
        if (a[i] != b[i]) return a[i] < b[i] ? -1 : 1;
    return 0;
}

/* The same triangles (vertex order inside each kept), in any order. Sorts both buffers. */
static int same_triangle_set(uint32_t* a, uint32_t* b, uint32_t count) {
    qsort(a, count / 3, sizeof(uint32_t) * 3, compare_triangles);
    qsort(b, count / 3, sizeof(uint32_t) * 3, compare_triangles);
    return same_indices(a, b, count);
}

static mlod_mesh_state_level level_of(test_state* t, const mlod_mesh_state* state) {
    mlod_mesh_state_level level;
    MLOD_INIT(&level);
    CHECK_RESULT(t, mlod_mesh_state_get_level(state, &level), MLOD_OK);
    return level;
}

static uint32_t status_of(test_state* t, const mlod_mesh_state* state, uint32_t record) {
    uint32_t status = 0xFFu;
    CHECK_RESULT(t, mlod_mesh_state_get_record_status(state, record, &status), MLOD_OK);
    return status;
}

static uint32_t* record_parents(test_state* t, const mlod_mesh_lod* lod, uint32_t record, uint32_t* out_count) {
    mlod_mesh_record_info info;
    uint32_t* parents;
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_mesh_lod_get_record(lod, record, &info), MLOD_OK);
    parents = (uint32_t*)malloc(sizeof(uint32_t) * (info.parent_count + 1));
    CHECK_RESULT(t, mlod_mesh_lod_get_record_dependencies(lod, record, parents, info.parent_count, NULL, 0), MLOD_OK);
    *out_count = info.parent_count;
    return parents;
}

/* Every applied record has its parents applied, every record's status bits agree. */
static void check_dependency_closed(test_state* t, const mesh_fixture* f, const mlod_mesh_state* state) {
    uint32_t r, i, applied = 0;
    int closed = 1, bits = 1;
    for (r = 0; r < f->info.record_count; ++r) {
        const uint32_t status = status_of(t, state, r);
        uint32_t n = 0;
        uint32_t* parents;
        int parents_applied = 1;
        if (!(status & MLOD_MESH_RECORD_APPLIED)) {
            if (status & MLOD_MESH_RECORD_CAN_UNDO) bits = 0;
            parents = record_parents(t, f->lod, r, &n);
            for (i = 0; i < n; ++i) parents_applied &= (status_of(t, state, parents[i]) & MLOD_MESH_RECORD_APPLIED) != 0;
            if (parents_applied != ((status & MLOD_MESH_RECORD_CAN_APPLY) != 0)) bits = 0;
            free(parents);
            continue;
        }
        ++applied;
        if (status & MLOD_MESH_RECORD_CAN_APPLY) bits = 0;
        parents = record_parents(t, f->lod, r, &n);
        for (i = 0; i < n; ++i) closed &= (status_of(t, state, parents[i]) & MLOD_MESH_RECORD_APPLIED) != 0;
        free(parents);
    }
    CHECK(t, closed);
    CHECK(t, bits);
    CHECK(t, level_of(t, state).applied_count == applied);
}

/* The record DAG as the ABI reports it. */
void test_mesh_records(test_state* t) {
    mesh_fixture f;
    uint32_t r, i, j, next_vertex, removed_net = 0, parent_links = 0, child_links = 0, max_links = 0;
    int order = 1, vertices = 1, shrink = 1, mirrored = 1;
    uint32_t *parents = NULL, *children = NULL, *others = NULL;
    if (!open_fixture(t, &f, 0, NULL, NULL)) goto done;
    for (r = 0; r < f.info.record_count; ++r) {
        mlod_mesh_record_info rec;
        MLOD_INIT(&rec);
        CHECK_RESULT(t, mlod_mesh_lod_get_record(f.lod, r, &rec), MLOD_OK);
        if (rec.parent_count > max_links) max_links = rec.parent_count;
        if (rec.child_count > max_links) max_links = rec.child_count;
    }
    parents = (uint32_t*)malloc(sizeof(uint32_t) * (max_links + 1));
    children = (uint32_t*)malloc(sizeof(uint32_t) * (max_links + 1));
    others = (uint32_t*)malloc(sizeof(uint32_t) * (max_links + 1));
    next_vertex = f.info.source_vertex_count;
    for (r = 0; r < f.info.record_count; ++r) {
        mlod_mesh_record_info rec;
        MLOD_INIT(&rec);
        CHECK_RESULT(t, mlod_mesh_lod_get_record(f.lod, r, &rec), MLOD_OK);
        /* New vertices: record after record, right after the source vertices (a half-edge
         * step adds none: its triangles use the kept end's vertices). */
        vertices &= rec.vertex_first == next_vertex;
        next_vertex = rec.vertex_first + rec.vertex_count;
        shrink &= rec.removed_triangle_count > rec.added_triangle_count;
        removed_net += rec.removed_triangle_count - rec.added_triangle_count;
        parent_links += rec.parent_count;
        child_links += rec.child_count;
        CHECK_RESULT(t, mlod_mesh_lod_get_record_dependencies(f.lod, r, parents, rec.parent_count, children,
                                                              rec.child_count),
                     MLOD_OK);
        for (i = 0; i < rec.parent_count; ++i) {
            uint32_t n = 0, found = 0;
            order &= parents[i] < r;
            for (j = 0; j < i; ++j) order &= parents[j] != parents[i];
            /* r is among the children of each of its parents. */
            {
                mlod_mesh_record_info p;
                MLOD_INIT(&p);
                CHECK_RESULT(t, mlod_mesh_lod_get_record(f.lod, parents[i], &p), MLOD_OK);
                n = p.child_count;
                if (n > max_links) n = 0;
                CHECK_RESULT(t, mlod_mesh_lod_get_record_dependencies(f.lod, parents[i], NULL, 0, others, n), MLOD_OK);
                for (j = 0; j < n; ++j) found |= others[j] == r;
            }
            mirrored &= found != 0;
        }
        for (i = 0; i < rec.child_count; ++i) {
            order &= children[i] > r;
            for (j = 0; j < i; ++j) order &= children[j] != children[i];
        }
    }
    CHECK(t, order);
    CHECK(t, vertices && next_vertex == f.info.vertex_count);
    CHECK(t, shrink);
    CHECK(t, removed_net == f.info.source_triangle_count - f.info.min_triangle_count);
    CHECK(t, mirrored && parent_links == child_links && parent_links > 0);
done:
    close_fixture(t, &f);
    free(parents);
    free(children);
    free(others);
}

/* Apply / undo single records: dependencies enforced, state unchanged on refusal, LIFO undo exact. */
void test_mesh_selective(test_state* t) {
    mesh_fixture f;
    captured_log log;
    mlod_mesh_state* state = NULL;
    mlod_mesh_state_level level;
    unsigned char* needed = NULL;
    uint32_t *order = NULL, *parents = NULL;
    uint32_t r, i, target = 0, applied = 0, parent_count = 0, count, triangles = 0, expected_triangles, prefix;
    int applied_ok = 1, undone_ok = 1;
    captured_log_init(&log);
    if (!open_fixture(t, &f, 0, NULL, &log)) goto done;
    CHECK_RESULT(t, mlod_mesh_state_create(f.lod, MLOD_HEADER_VERSION, &state), MLOD_OK);
    if (!state) goto done;
    needed = (unsigned char*)malloc(f.info.record_count);
    order = (uint32_t*)malloc(sizeof(uint32_t) * f.info.record_count);

    /* A record with parents whose ancestors are not a prefix of the build order. */
    for (r = 1; r < f.info.record_count && !target; ++r) {
        uint32_t n = 0, k;
        memset(needed, 0, f.info.record_count);
        needed[r] = 1;
        for (k = r + 1; k-- > 0;) {
            uint32_t* p;
            if (!needed[k]) continue;
            p = record_parents(t, f.lod, k, &n);
            for (i = 0; i < n; ++i) needed[p[i]] = 1;
            free(p);
        }
        free(parents);
        parents = record_parents(t, f.lod, r, &parent_count);
        if (parent_count == 0) continue;
        for (k = 0; k < r; ++k)
            if (!needed[k]) target = r;
    }
    CHECK(t, target > 0);
    if (!target) goto done;

    /* The parent is missing: refused, logged with the parent's id, nothing changed. */
    CHECK(t, status_of(t, state, target) == 0u);
    CHECK_RESULT(t, mlod_mesh_state_apply_record(state, target), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "needs its parent"));
    count = write_state(t, &f, state, f.indices);
    CHECK(t, count == f.capacity && same_indices(f.indices, f.source, count));
    level = level_of(t, state);
    CHECK(t, level.level == 0 && level.applied_count == 0 && level.progressive == 1);

    /* Ancestors in ascending order (parents have smaller ids), then the record itself. */
    expected_triangles = f.info.source_triangle_count;
    for (r = 0; r <= target; ++r) {
        mlod_mesh_record_info rec;
        if (!needed[r]) continue;
        applied_ok &= (status_of(t, state, r) & MLOD_MESH_RECORD_CAN_APPLY) != 0;
        applied_ok &= mlod_mesh_state_apply_record(state, r) == MLOD_OK;
        applied_ok &= status_of(t, state, r) == (MLOD_MESH_RECORD_APPLIED | MLOD_MESH_RECORD_CAN_UNDO);
        MLOD_INIT(&rec);
        CHECK_RESULT(t, mlod_mesh_lod_get_record(f.lod, r, &rec), MLOD_OK);
        expected_triangles -= rec.removed_triangle_count - rec.added_triangle_count;
        order[applied++] = r;
    }
    CHECK(t, applied_ok);
    CHECK_RESULT(t, mlod_mesh_state_apply_record(state, target), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "already applied"));
    for (prefix = 0; prefix < f.info.record_count && needed[prefix] && prefix <= target;) ++prefix;
    level = level_of(t, state);
    CHECK(t, level.applied_count == applied && level.progressive == 0 && level.level == prefix);
    CHECK_RESULT(t, mlod_mesh_state_get_triangle_count(state, &triangles), MLOD_OK);
    CHECK(t, triangles == expected_triangles && level.triangle_count == triangles);
    check_dependency_closed(t, &f, state);

    /* A parent cannot be undone under its applied child: refused, nothing changed. */
    count = write_state(t, &f, state, f.indices);
    CHECK_RESULT(t, mlod_mesh_state_undo_record(state, parents[0]), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "needs its child"));
    CHECK(t, write_state(t, &f, state, f.indices2) == count && same_indices(f.indices, f.indices2, count));
    CHECK(t, (status_of(t, state, parents[0]) & MLOD_MESH_RECORD_CAN_UNDO) == 0);

    /* Undo in reverse: the source index buffer, index for index. */
    for (i = applied; i-- > 0;) undone_ok &= mlod_mesh_state_undo_record(state, order[i]) == MLOD_OK;
    CHECK(t, undone_ok);
    count = write_state(t, &f, state, f.indices);
    CHECK(t, count == f.capacity && same_indices(f.indices, f.source, count));
    level = level_of(t, state);
    CHECK(t, level.level == 0 && level.applied_count == 0 && level.progressive == 1);
    CHECK_RESULT(t, mlod_mesh_state_undo_record(state, target), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "is not applied"));

    /* Progressive levels from a selective cut: set_level applies exactly the first L. */
    for (i = 0; i < applied; ++i) CHECK_RESULT(t, mlod_mesh_state_apply_record(state, order[i]), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_set_level(state, f.info.record_count / 2), MLOD_OK);
    level = level_of(t, state);
    CHECK(t, level.level == f.info.record_count / 2 && level.applied_count == level.level && level.progressive == 1);
    CHECK(t, status_of(t, state, level.level - 1) & MLOD_MESH_RECORD_APPLIED);
    CHECK(t, !(status_of(t, state, level.level) & MLOD_MESH_RECORD_APPLIED));
    CHECK_RESULT(t, mlod_mesh_state_set_triangle_count(state, level.triangle_count), MLOD_OK);
    CHECK(t, level_of(t, state).level == level.level);
    CHECK_RESULT(t, mlod_mesh_state_set_level(state, f.info.record_count), MLOD_OK);
    CHECK(t, level_of(t, state).triangle_count == f.info.min_triangle_count);
    /* Back at level 0 after a selective cut: the source triangles (their order may differ). */
    CHECK_RESULT(t, mlod_mesh_state_set_level(state, 0), MLOD_OK);
    count = write_state(t, &f, state, f.indices);
    memcpy(f.indices2, f.source, sizeof(uint32_t) * f.capacity);
    CHECK(t, count == f.capacity && same_triangle_set(f.indices, f.indices2, count));
done:
    CHECK_RESULT(t, mlod_mesh_state_destroy(state), MLOD_OK);
    close_fixture(t, &f);
    free(needed);
    free(order);
    free(parents);
}

/* Triangles of `indices` whose face turns towards `eye` (positions: 3 floats per vertex). */
static uint32_t facing_count(const float* positions, const uint32_t* indices, uint32_t count, const float* eye) {
    uint32_t i, facing = 0;
    for (i = 0; i < count; i += 3) {
        const float* a = positions + 3 * indices[i];
        const float* b = positions + 3 * indices[i + 1];
        const float* c = positions + 3 * indices[i + 2];
        const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        const double d = n[0] * (eye[0] - a[0]) + n[1] * (eye[1] - a[1]) + n[2] * (eye[2] - a[2]);
        facing += d > 0.0;
    }
    return facing;
}

/* Triangles of `indices` whose first vertex has coordinate `axis` above `split`. */
static uint32_t above_count(const float* positions, const uint32_t* indices, uint32_t count, int axis, float split) {
    uint32_t i, above = 0;
    for (i = 0; i < count; i += 3) above += positions[3 * indices[i] + axis] > split;
    return above;
}

/* The count is reached, and what faces the eye is what stays. */
void test_mesh_view_dependent(test_state* t) {
    mesh_fixture f;
    mlod_mesh_state *front = NULL, *back = NULL;
    mlod_mesh_view view_front, view_back;
    float* positions = NULL;
    float lo[3], hi[3], center[3], extent[3], far_distance;
    uint32_t v, target, triangles, max_step = 0, r, count_front, count_back;
    uint32_t front_sees_front, back_sees_front, front_sees_back, back_sees_back;
    int axis, depth = 0, height = 0, c;
    if (!open_fixture(t, &f, 0, NULL, NULL)) goto done;
    positions = (float*)malloc(sizeof(float) * 3 * f.info.vertex_count);
    CHECK_RESULT(t, mlod_mesh_lod_get_positions(f.lod, positions, f.info.vertex_count), MLOD_OK);
    for (c = 0; c < 3; ++c) lo[c] = hi[c] = positions[c];
    for (v = 0; v < f.info.source_vertex_count; ++v)
        for (c = 0; c < 3; ++c) {
            if (positions[3 * v + c] < lo[c]) lo[c] = positions[3 * v + c];
            if (positions[3 * v + c] > hi[c]) hi[c] = positions[3 * v + c];
        }
    for (c = 0; c < 3; ++c) {
        center[c] = 0.5f * (lo[c] + hi[c]);
        extent[c] = hi[c] - lo[c];
    }
    for (axis = 1; axis < 3; ++axis) {
        if (extent[axis] < extent[depth]) depth = axis; /* front to back: the thinnest axis */
        if (extent[axis] > extent[height]) height = axis;
    }
    far_distance = 20.0f * (extent[0] + extent[1] + extent[2]);
    for (r = 0; r < f.info.record_count; ++r) {
        mlod_mesh_record_info rec;
        MLOD_INIT(&rec);
        CHECK_RESULT(t, mlod_mesh_lod_get_record(f.lod, r, &rec), MLOD_OK);
        if (rec.removed_triangle_count - rec.added_triangle_count > max_step)
            max_step = rec.removed_triangle_count - rec.added_triangle_count;
    }
    MLOD_INIT(&view_front);
    MLOD_INIT(&view_back);
    for (c = 0; c < 3; ++c) view_front.eye[c] = view_back.eye[c] = center[c];
    view_front.eye[depth] += far_distance;
    view_back.eye[depth] -= far_distance;
    target = (f.info.source_triangle_count + f.info.min_triangle_count) / 2;
    CHECK_RESULT(t, mlod_mesh_state_create(f.lod, MLOD_HEADER_VERSION, &front), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_create(f.lod, MLOD_HEADER_VERSION, &back), MLOD_OK);
    if (!front || !back) goto done;
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(front, target, &view_front), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(back, target, &view_back), MLOD_OK);

    /* The count: at most the target, within one collapse of it. */
    CHECK_RESULT(t, mlod_mesh_state_get_triangle_count(front, &triangles), MLOD_OK);
    CHECK(t, triangles <= target && triangles + max_step > target);
    CHECK_RESULT(t, mlod_mesh_state_get_triangle_count(back, &triangles), MLOD_OK);
    CHECK(t, triangles <= target && triangles + max_step > target);
    check_dependency_closed(t, &f, front);
    check_dependency_closed(t, &f, back);

    /* Seen from the front, the front keeps more of its detail than when seen from behind; and back. */
    count_front = write_state(t, &f, front, f.indices);
    count_back = write_state(t, &f, back, f.indices2);
    front_sees_front = facing_count(positions, f.indices, count_front, view_front.eye);
    back_sees_front = facing_count(positions, f.indices2, count_back, view_front.eye);
    front_sees_back = facing_count(positions, f.indices, count_front, view_back.eye);
    back_sees_back = facing_count(positions, f.indices2, count_back, view_back.eye);
    /* (Counts across the two states: the mesh itself need not face both eyes equally.) */
    CHECK(t, front_sees_front > back_sees_front + count_front / 3 / 20);
    CHECK(t, back_sees_back > front_sees_back + count_back / 3 / 20);

    /* Turning around re-selects from the current state: same property, count still held. */
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(front, target, &view_back), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_get_triangle_count(front, &triangles), MLOD_OK);
    CHECK(t, triangles <= target && triangles + max_step > target);
    count_front = write_state(t, &f, front, f.indices);
    CHECK(t, facing_count(positions, f.indices, count_front, view_back.eye) > front_sees_back + count_front / 3 / 20);
    CHECK(t, facing_count(positions, f.indices, count_front, view_front.eye) + count_front / 3 / 20 < front_sees_front);
    check_dependency_closed(t, &f, front);

    /* A frustum that keeps the upper half: the lower half loses more than without it. */
    {
        mlod_mesh_view culled = view_front;
        uint32_t p, lower_plain, lower_culled;
        culled.flags = MLOD_MESH_VIEW_FRUSTUM;
        for (p = 0; p < 6; ++p) {
            culled.planes[4 * p + 0] = culled.planes[4 * p + 1] = culled.planes[4 * p + 2] = 0.0f;
            culled.planes[4 * p + 3] = 1.0f; /* always inside */
        }
        culled.planes[height] = 1.0f;
        culled.planes[3] = -center[height]; /* inside: coordinate >= center */
        CHECK_RESULT(t, mlod_mesh_state_set_level(back, 0), MLOD_OK);
        CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(back, target, &culled), MLOD_OK);
        CHECK_RESULT(t, mlod_mesh_state_get_triangle_count(back, &triangles), MLOD_OK);
        CHECK(t, triangles <= target && triangles + max_step > target);
        CHECK_RESULT(t, mlod_mesh_state_set_level(front, 0), MLOD_OK);
        CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(front, target, &view_front), MLOD_OK);
        count_front = write_state(t, &f, front, f.indices);
        count_back = write_state(t, &f, back, f.indices2);
        lower_plain = count_front / 3 - above_count(positions, f.indices, count_front, height, center[height]);
        lower_culled = count_back / 3 - above_count(positions, f.indices2, count_back, height, center[height]);
        CHECK(t, lower_culled < lower_plain);
        check_dependency_closed(t, &f, back);
    }

    /* Extremes: 0 reaches the coarsest mesh, the source count refines everything back. */
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(front, 0, &view_front), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_get_triangle_count(front, &triangles), MLOD_OK);
    CHECK(t, triangles == f.info.min_triangle_count);
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(front, f.info.source_triangle_count, &view_back), MLOD_OK);
    CHECK(t, level_of(t, front).applied_count == 0);
    count_front = write_state(t, &f, front, f.indices);
    memcpy(f.indices2, f.source, sizeof(uint32_t) * f.capacity);
    CHECK(t, count_front == f.capacity && same_triangle_set(f.indices, f.indices2, count_front));
done:
    CHECK_RESULT(t, mlod_mesh_state_destroy(front), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_destroy(back), MLOD_OK);
    close_fixture(t, &f);
    free(positions);
}

/* Shared levels: the progressive state's triangles at their record level; level 0 is the source. */
void test_mesh_shared_levels(test_state* t) {
    enum { kLevels = 6 };
    mesh_fixture f;
    mlod_mesh_state* state = NULL;
    uint32_t count = 0, l, i, n, previous_triangles = 0, previous_record = 0, state_count;
    int same16 = 1, monotone = 1, equal = 1, step;
    if (!open_fixture(t, &f, kLevels, NULL, NULL)) goto done;
    CHECK_RESULT(t, mlod_mesh_lod_get_shared_level_count(f.lod, &count), MLOD_OK);
    CHECK(t, count == kLevels);
    CHECK_RESULT(t, mlod_mesh_state_create(f.lod, MLOD_HEADER_VERSION, &state), MLOD_OK);
    if (!state || count != kLevels) goto done;
    for (l = 0; l < kLevels; ++l) {
        mlod_mesh_shared_level level;
        MLOD_INIT(&level);
        CHECK_RESULT(t, mlod_mesh_lod_get_shared_level(f.lod, l, &level), MLOD_OK);
        if (l == 0) CHECK(t, level.triangle_count == f.info.source_triangle_count && level.record_level == 0);
        if (l == 0) CHECK(t, level.max_error_m == 0.0f && level.rms_error_m == 0.0f);
        if (l > 0) CHECK(t, level.rms_error_m > 0.0f && level.rms_error_m <= level.max_error_m);
        if (l == kLevels - 1)
            CHECK(t, level.triangle_count == f.info.min_triangle_count && level.record_level == f.info.record_count);
        if (l > 0) monotone &= level.triangle_count < previous_triangles && level.record_level > previous_record;
        previous_triangles = level.triangle_count;
        previous_record = level.record_level;
        CHECK_RESULT(t, mlod_mesh_lod_write_shared_level_indices(f.lod, l, f.indices, 4, f.capacity, &n), MLOD_OK);
        CHECK(t, n == level.triangle_count * 3);
        CHECK_RESULT(t, mlod_mesh_lod_write_shared_level_indices(f.lod, l, f.indices16, 2, n, NULL), MLOD_OK);
        for (i = 0; i < n; ++i) same16 &= f.indices[i] == f.indices16[i];
        if (l == 0) CHECK(t, n == f.capacity && same_indices(f.indices, f.source, n));
        {   /* material ranges: one per asset range, back to back, covering the level */
            mlod_material_range ranges[8];
            uint32_t range_count = 99, r, next = 0;
            CHECK_RESULT(t, mlod_mesh_lod_get_shared_level_ranges(f.lod, l, ranges, 8, &range_count), MLOD_OK);
            CHECK(t, range_count >= 1 && range_count <= 8);
            for (r = 0; r < range_count && r < 8; ++r) {
                CHECK(t, ranges[r].first_triangle == next);
                next += ranges[r].triangle_count;
            }
            CHECK(t, next == level.triangle_count);
            if (range_count > 0)
                CHECK_RESULT(t, mlod_mesh_lod_get_shared_level_ranges(f.lod, l, ranges, range_count - 1, NULL),
                             MLOD_ERROR_INVALID_ARGUMENT);
        }
        CHECK_RESULT(t, mlod_mesh_state_set_level(state, level.record_level), MLOD_OK);
        state_count = write_state(t, &f, state, f.indices2);
        equal &= state_count == n && same_triangle_set(f.indices, f.indices2, n);
    }
    CHECK(t, monotone);
    CHECK(t, same16);
    CHECK(t, equal);
    {
        mlod_material_range ranges[8];
        CHECK_RESULT(t, mlod_mesh_lod_get_shared_level_ranges(f.lod, kLevels, ranges, 8, NULL),
                     MLOD_ERROR_INVALID_ARGUMENT);
        CHECK_RESULT(t, mlod_mesh_lod_get_shared_level_ranges(NULL, 0, ranges, 8, NULL), MLOD_ERROR_INVALID_HANDLE);
    }

    /* Level for ratio: the finest level at or below round(ratio * source), else the coarsest. */
    CHECK_RESULT(t, mlod_mesh_lod_shared_level_for_ratio(f.lod, 1.0f, &l), MLOD_OK);
    CHECK(t, l == 0);
    CHECK_RESULT(t, mlod_mesh_lod_shared_level_for_ratio(f.lod, 1e-6f, &l), MLOD_OK);
    CHECK(t, l == kLevels - 1);
    previous_record = 0;
    for (step = 20; step >= 1; --step) {
        const float ratio = (float)step / 20.0f;
        const double wanted = floor(ratio * (double)f.info.source_triangle_count + 0.5);
        mlod_mesh_shared_level level, finer;
        CHECK_RESULT(t, mlod_mesh_lod_shared_level_for_ratio(f.lod, ratio, &l), MLOD_OK);
        MLOD_INIT(&level);
        MLOD_INIT(&finer);
        CHECK_RESULT(t, mlod_mesh_lod_get_shared_level(f.lod, l, &level), MLOD_OK);
        CHECK(t, level.triangle_count <= wanted || l == kLevels - 1);
        if (l > 0) {
            CHECK_RESULT(t, mlod_mesh_lod_get_shared_level(f.lod, l - 1, &finer), MLOD_OK);
            CHECK(t, finer.triangle_count > wanted);
        }
        CHECK(t, l >= previous_record);
        previous_record = l;
    }
done:
    CHECK_RESULT(t, mlod_mesh_state_destroy(state), MLOD_OK);
    close_fixture(t, &f);
}

/* An old caller's desc (struct_size without shared_level_count) gets no shared levels. */
static void check_old_desc_prefix(test_state* t, const mlod_asset* asset) {
    mlod_mesh_lod_desc desc;
    mlod_mesh_lod* lod = NULL;
    uint32_t count = 99;
    MLOD_INIT(&desc);
    desc.max_records = 50;
    desc.shared_level_count = 4;
    desc.struct_size = (uint32_t)offsetof(mlod_mesh_lod_desc, shared_level_count);
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &lod), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_lod_get_shared_level_count(lod, &count), MLOD_OK);
    CHECK(t, count == 0);
    CHECK_RESULT(t, mlod_mesh_lod_destroy(lod), MLOD_OK);
    desc.struct_size = (uint32_t)sizeof(desc);
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &lod), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_lod_get_shared_level_count(lod, &count), MLOD_OK);
    CHECK(t, count == 4);
    CHECK_RESULT(t, mlod_mesh_lod_destroy(lod), MLOD_OK);
}

/* A state that must not move: its level and triangles as before. */
static int state_unchanged(test_state* t, const mlod_mesh_state* state, const mlod_mesh_state_level* before) {
    const mlod_mesh_state_level now = level_of(t, state);
    return memcmp(&now, before, sizeof(now)) == 0;
}

void test_mesh_selective_bad_arguments(test_state* t) {
    mesh_fixture f;
    captured_log log;
    counting_heap heap;
    mlod_mesh_state* state = NULL;
    mlod_mesh_lod* plain = NULL;
    mlod_mesh_lod* none = NULL;
    mlod_mesh_lod_desc desc;
    mlod_mesh_record_info rec;
    mlod_mesh_state_level before, level;
    mlod_mesh_shared_level shared;
    mlod_mesh_view view;
    const float nan = (float)strtod("nan", NULL);
    const float inf = (float)strtod("inf", NULL);
    uint32_t sentinel[4] = {0xDEADBEEFu, 0xDEADBEEFu, 0xDEADBEEFu, 0xDEADBEEFu};
    uint32_t value = 12345u, r, n = 0, with_parents = 0, with_children = 0;
    captured_log_init(&log);
    counting_heap_init(&heap);
    if (!open_fixture(t, &f, 3, &heap, &log)) goto done;
    CHECK_RESULT(t, mlod_mesh_state_create(f.lod, MLOD_HEADER_VERSION, &state), MLOD_OK);
    if (!state) goto done;
    CHECK_RESULT(t, mlod_mesh_state_set_level(state, f.info.record_count / 3), MLOD_OK);
    before = level_of(t, state);
    for (r = 0; r < f.info.record_count && (!with_parents || !with_children); ++r) {
        MLOD_INIT(&rec);
        CHECK_RESULT(t, mlod_mesh_lod_get_record(f.lod, r, &rec), MLOD_OK);
        if (rec.parent_count > 0 && !with_parents) with_parents = r;
        if (rec.child_count > 0 && !with_children) with_children = r + 1; /* +1: record 0 may qualify */
    }
    CHECK(t, with_parents > 0 && with_children > 0);
    --with_children;

    /* Records. */
    CHECK_RESULT(t, mlod_mesh_lod_get_record(f.lod, f.info.record_count, &rec), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "out of range"));
    CHECK_RESULT(t, mlod_mesh_lod_get_record(f.lod, 0xFFFFFFFFu, &rec), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_get_record(f.lod, 0, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    MLOD_INIT(&rec);
    rec.struct_size = 8;
    CHECK_RESULT(t, mlod_mesh_lod_get_record(f.lod, 0, &rec), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "struct_size is 8"));
    MLOD_INIT(&rec);
    rec.parent_count = 777u;
    rec.struct_size = (uint32_t)(offsetof(mlod_mesh_record_info, added_triangle_count) + sizeof(uint32_t));
    CHECK_RESULT(t, mlod_mesh_lod_get_record(f.lod, with_parents, &rec), MLOD_OK);
    CHECK(t, rec.parent_count == 777u && rec.removed_triangle_count > rec.added_triangle_count);
    CHECK_RESULT(t, mlod_mesh_lod_get_record_dependencies(f.lod, f.info.record_count, sentinel, 4, sentinel, 4),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_get_record_dependencies(f.lod, with_parents, sentinel, 0, NULL, 0),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "parent_capacity is 0"));
    CHECK_RESULT(t, mlod_mesh_lod_get_record_dependencies(f.lod, with_children, NULL, 0, sentinel, 0),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "child_capacity is 0"));
    CHECK(t, sentinel[0] == 0xDEADBEEFu);
    CHECK_RESULT(t, mlod_mesh_lod_get_record_dependencies(f.lod, with_parents, NULL, 0, NULL, 0), MLOD_OK);

    /* Apply / undo / status / level: out of range and NULL; the state never moves. */
    CHECK_RESULT(t, mlod_mesh_state_apply_record(state, f.info.record_count), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_state_apply_record(state, 0xFFFFFFFFu), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_state_undo_record(state, f.info.record_count), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_state_apply_record(state, 0), MLOD_ERROR_INVALID_ARGUMENT); /* already applied */
    CHECK_RESULT(t, mlod_mesh_state_undo_record(state, f.info.record_count - 1), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_state_get_record_status(state, f.info.record_count, &value), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_state_get_record_status(state, 0, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, value == 12345u);
    CHECK_RESULT(t, mlod_mesh_state_set_level(state, f.info.record_count + 1), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "above the record count"));
    CHECK_RESULT(t, mlod_mesh_state_get_level(state, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    MLOD_INIT(&level);
    level.struct_size = 4;
    CHECK_RESULT(t, mlod_mesh_state_get_level(state, &level), MLOD_ERROR_INVALID_ARGUMENT);
    MLOD_INIT(&level);
    level.applied_count = 777u;
    level.struct_size = (uint32_t)(offsetof(mlod_mesh_state_level, level) + sizeof(uint32_t));
    CHECK_RESULT(t, mlod_mesh_state_get_level(state, &level), MLOD_OK);
    CHECK(t, level.level == before.level && level.applied_count == 777u);
    CHECK(t, state_unchanged(t, state, &before));

    /* Views: NULL, short, unknown flags, NaN / infinite eye, NaN plane, frustum without planes. */
    MLOD_INIT(&view);
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(state, 100, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    view.struct_size = 0;
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(state, 100, &view), MLOD_ERROR_INVALID_ARGUMENT);
    view.struct_size = (uint32_t)offsetof(mlod_mesh_view, eye) + 8;
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(state, 100, &view), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "view->struct_size"));
    MLOD_INIT(&view);
    view.flags = 0x2u;
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(state, 100, &view), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "unknown bits"));
    MLOD_INIT(&view);
    view.eye[1] = nan;
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(state, 100, &view), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "view->eye"));
    view.eye[1] = inf;
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(state, 100, &view), MLOD_ERROR_INVALID_ARGUMENT);
    view.eye[1] = -inf;
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(state, 100, &view), MLOD_ERROR_INVALID_ARGUMENT);
    MLOD_INIT(&view);
    view.flags = MLOD_MESH_VIEW_FRUSTUM;
    view.planes[4 * 5 + 3] = nan;
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(state, 100, &view), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "plane 5 is not finite"));
    view.planes[4 * 5 + 3] = 0.0f;
    view.planes[0] = inf;
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(state, 100, &view), MLOD_ERROR_INVALID_ARGUMENT);
    view.planes[0] = 0.0f;
    view.struct_size = (uint32_t)offsetof(mlod_mesh_view, planes);
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(state, 100, &view), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "too short for the planes"));
    CHECK(t, state_unchanged(t, state, &before));
    /* An eye-only view needs only the prefix through eye (planes are never read). */
    view.flags = 0;
    view.planes[2] = nan;
    view.struct_size = (uint32_t)offsetof(mlod_mesh_view, planes);
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(state, before.triangle_count, &view), MLOD_OK);
    CHECK(t, level_of(t, state).triangle_count <= before.triangle_count);

    /* Shared levels. */
    CHECK_RESULT(t, mlod_mesh_lod_get_shared_level_count(f.lod, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    MLOD_INIT(&shared);
    CHECK_RESULT(t, mlod_mesh_lod_get_shared_level(f.lod, 3, &shared), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "shared level 3 is out of range"));
    CHECK_RESULT(t, mlod_mesh_lod_get_shared_level(f.lod, 0, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    shared.struct_size = 4;
    CHECK_RESULT(t, mlod_mesh_lod_get_shared_level(f.lod, 0, &shared), MLOD_ERROR_INVALID_ARGUMENT);
    MLOD_INIT(&shared);
    shared.record_level = 777u;
    shared.struct_size = (uint32_t)(offsetof(mlod_mesh_shared_level, triangle_count) + sizeof(uint32_t));
    CHECK_RESULT(t, mlod_mesh_lod_get_shared_level(f.lod, 1, &shared), MLOD_OK);
    CHECK(t, shared.record_level == 777u && shared.triangle_count < f.info.source_triangle_count);
    value = 12345u;
    CHECK_RESULT(t, mlod_mesh_lod_write_shared_level_indices(f.lod, 3, f.indices, 4, f.capacity, &value),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_write_shared_level_indices(f.lod, 0, f.indices, 3, f.capacity, &value),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "index_size is 3"));
    CHECK_RESULT(t, mlod_mesh_lod_write_shared_level_indices(f.lod, 0, f.indices, 0, f.capacity, &value),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_write_shared_level_indices(f.lod, 0, sentinel, 4, 4, &value),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "index_capacity is 4"));
    CHECK_RESULT(t, mlod_mesh_lod_write_shared_level_indices(f.lod, 2, f.indices16, 2, 3, &value),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_write_shared_level_indices(f.lod, 0, NULL, 4, f.capacity, &value),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, value == 12345u && sentinel[0] == 0xDEADBEEFu);
    CHECK_RESULT(t, mlod_mesh_lod_shared_level_for_ratio(f.lod, nan, &value), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "outside (0, 1]"));
    CHECK_RESULT(t, mlod_mesh_lod_shared_level_for_ratio(f.lod, 0.0f, &value), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_shared_level_for_ratio(f.lod, 1.5f, &value), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_shared_level_for_ratio(f.lod, inf, &value), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_shared_level_for_ratio(f.lod, 0.5f, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, value == 12345u);

    /* A lod without shared levels; creation limits; an old desc prefix. */
    MLOD_INIT(&desc);
    desc.max_records = 50;
    desc.logger = capturing_logger(&log);
    CHECK_RESULT(t, mlod_mesh_lod_create(f.asset, &desc, MLOD_HEADER_VERSION, &plain), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_lod_get_shared_level_count(plain, &n), MLOD_OK);
    CHECK(t, n == 0);
    CHECK_RESULT(t, mlod_mesh_lod_shared_level_for_ratio(plain, 0.5f, &value), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "no shared levels"));
    MLOD_INIT(&shared);
    CHECK_RESULT(t, mlod_mesh_lod_get_shared_level(plain, 0, &shared), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_mesh_lod_write_shared_level_indices(plain, 0, f.indices, 4, f.capacity, &value),
                 MLOD_ERROR_INVALID_ARGUMENT);
    desc.shared_level_count = 257;
    CHECK_RESULT(t, mlod_mesh_lod_create(f.asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, captured_log_contains(&log, "shared_level_count is 257") && none == NULL);
    check_old_desc_prefix(t, f.asset);

    /* Handles: NULL and foreign. */
    CHECK_RESULT(t, mlod_mesh_lod_get_record(NULL, 0, &rec), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_lod_get_record((const mlod_mesh_lod*)f.asset, 0, &rec), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_lod_get_record_dependencies(NULL, 0, NULL, 0, NULL, 0), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_state_apply_record(NULL, 0), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_state_apply_record((mlod_mesh_state*)f.lod, 0), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_state_undo_record(NULL, 0), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_state_get_record_status(NULL, 0, &value), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_state_set_level(NULL, 0), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_state_get_level(NULL, &level), MLOD_ERROR_INVALID_HANDLE);
    MLOD_INIT(&view);
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent(NULL, 0, &view), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_state_set_view_dependent((mlod_mesh_state*)f.asset, 0, &view),
                 MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_lod_get_shared_level_count(NULL, &n), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_lod_get_shared_level(NULL, 0, &shared), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_lod_write_shared_level_indices(NULL, 0, f.indices, 4, f.capacity, &value),
                 MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_lod_write_shared_level_indices((const mlod_mesh_lod*)state, 0, f.indices, 4,
                                                             f.capacity, &value),
                 MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_mesh_lod_shared_level_for_ratio(NULL, 0.5f, &value), MLOD_ERROR_INVALID_HANDLE);
done:
    CHECK_RESULT(t, mlod_mesh_lod_destroy(plain), MLOD_OK);
    CHECK_RESULT(t, mlod_mesh_state_destroy(state), MLOD_OK);
    close_fixture(t, &f);
    CHECK(t, heap.live_blocks == 0 && heap.size_mismatches == 0 && heap.misaligned == 0);
}

/* Allocation failures while the shared levels are built: OUT_OF_MEMORY, nothing leaked. */
void test_mesh_shared_levels_out_of_memory(test_state* t) {
    mlod_asset* asset = NULL;
    mlod_mesh_lod* lod = NULL;
    mlod_mesh_lod_desc desc;
    counting_heap heap;
    long without, with, i;
    asset = load_plain(t, CESIUM_MAN);
    if (!asset) return;
    MLOD_INIT(&desc);
    desc.cost = MLOD_MESH_COST_COMPACTNESS;
    desc.allocator = counting_allocator(&heap);
    counting_heap_init(&heap);
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &lod), MLOD_OK);
    without = heap.total_allocs;
    CHECK_RESULT(t, mlod_mesh_lod_destroy(lod), MLOD_OK);
    desc.shared_level_count = 3;
    counting_heap_init(&heap);
    CHECK_RESULT(t, mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &lod), MLOD_OK);
    with = heap.total_allocs;
    CHECK_RESULT(t, mlod_mesh_lod_destroy(lod), MLOD_OK);
    CHECK(t, with > without && heap.live_blocks == 0);
    /* The build's allocations are the same up to `without`; every later one is the shared levels'. */
    for (i = without; i < with; ++i) {
        mlod_result r;
        lod = NULL;
        counting_heap_init(&heap);
        heap.fail_after = i;
        r = mlod_mesh_lod_create(asset, &desc, MLOD_HEADER_VERSION, &lod);
        CHECK(t, r == MLOD_ERROR_OUT_OF_MEMORY && lod == NULL);
        CHECK_RESULT(t, mlod_mesh_lod_destroy(lod), MLOD_OK);
        CHECK(t, heap.live_blocks == 0);
    }
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
}
