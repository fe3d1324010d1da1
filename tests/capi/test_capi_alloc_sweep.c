/* Allocation-failure sweeps through every creation path of the C ABI: for each k below the
 * number of allocations a successful call makes, only the k-th allocation fails (later ones
 * would succeed, as a transient failure). Every such call must return OUT_OF_MEMORY, leave
 * its output NULL and hold no block of the heap; what was made before it (the asset, the
 * layer a state or reduced skeleton comes from, the type a context is made of) must still
 * work afterwards. Under the asan preset LeakSanitizer checks the C++ side at exit.
 * C99, mlod.h only. Usage: mlod_test_capi_alloc_sweep NAME. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capi_test_util.h"

#define SMALL MLOD_TEST_ASSET_DIR "/rigged-simple/RiggedSimple.glb"
#define SMALL_BVH MLOD_TEST_ASSET_DIR "/../../tests/data/bvh/tiny.bvh"

/* A heap whose `fail_at`-th call (counting from 0) returns NULL; every other call succeeds. */
typedef struct sweep_heap {
    long calls;
    long live;
    long fail_at; /* < 0: never */
} sweep_heap;

static void* MLOD_CALL sweep_alloc(size_t size, size_t alignment, void* user) {
    sweep_heap* h = (sweep_heap*)user;
    unsigned char* raw;
    uintptr_t at;
    if (h->calls++ == h->fail_at) return NULL;
    if (alignment < sizeof(void*)) alignment = sizeof(void*);
    raw = (unsigned char*)malloc(size + alignment + sizeof(void*));
    if (!raw) return NULL;
    at = ((uintptr_t)(raw + sizeof(void*)) + alignment - 1) & ~(uintptr_t)(alignment - 1);
    ((void**)at)[-1] = raw;
    ++h->live;
    return (void*)at;
}

static void MLOD_CALL sweep_free(void* p, size_t size, void* user) {
    sweep_heap* h = (sweep_heap*)user;
    (void)size;
    if (!p) return;
    --h->live;
    free(((void**)p)[-1]);
}

static mlod_allocator sweep_allocator(sweep_heap* h) {
    mlod_allocator a;
    a.alloc = sweep_alloc;
    a.free = sweep_free;
    a.user_data = h;
    return a;
}

/* One creation path: make() creates into *out with `heap`; destroy() frees it. */
typedef struct sweep_path {
    const char* name;
    mlod_result (*make)(void* env, sweep_heap* heap, void** out);
    void (*destroy)(void* obj);
    void* env;
    /* Allocations before this one are failed only every kSparseStride-th: a prefix another path
     * already sweeps one by one (the type build inside mlod_context_create), which would
     * otherwise make the sweep quadratic in the build twice over. 0: every k. */
    long sparse_before;
} sweep_path;

enum { kSparseStride = 7 };

/* Sweeps every k for a path whose allocations all come from a fresh heap; returns their count. */
static long sweep(test_state* t, const sweep_path* p) {
    sweep_heap heap = {0, 0, -1};
    void* obj = NULL;
    long total, k, wrong = 0;
    CHECK_RESULT(t, p->make(p->env, &heap, &obj), MLOD_OK);
    total = heap.calls;
    if (obj) p->destroy(obj);
    CHECK(t, heap.live == 0);
    CHECK(t, total > 0);
    for (k = 0; k < total; k += k < p->sparse_before ? kSparseStride : 1) {
        sweep_heap failing = {0, 0, k};
        mlod_result r;
        obj = NULL;
        r = p->make(p->env, &failing, &obj);
        if (r != MLOD_ERROR_OUT_OF_MEMORY || obj != NULL || failing.live != 0) {
            if (wrong++ < 5)
                fprintf(stderr, "%s: allocation %ld of %ld failing: result %d, out %p, %ld blocks held\n", p->name, k,
                        total, (int)r, obj, failing.live);
            if (obj) p->destroy(obj);
        }
    }
    CHECK(t, wrong == 0);
    if (p->sparse_before > 0)
        printf("%s: %ld allocations, every %dth of the first %ld and each later one failed once: OUT_OF_MEMORY, "
               "nothing held\n", p->name, total, (int)kSparseStride, p->sparse_before);
    else
        printf("%s: %ld allocations, each failed once: OUT_OF_MEMORY, nothing held\n", p->name, total);
    return total;
}

/* ---- paths ---- */

static mlod_asset* g_asset; /* made before every sweep; checked to still work after */

static mlod_result make_load(void* env, sweep_heap* heap, void** out) {
    mlod_asset_load_desc d;
    MLOD_INIT(&d);
    d.path = (const char*)env;
    d.allocator = sweep_allocator(heap);
    return mlod_asset_load(&d, MLOD_HEADER_VERSION, (mlod_asset**)out);
}
static void destroy_asset(void* o) { mlod_asset_destroy((mlod_asset*)o); }

static mlod_result make_skeleton_lod(void* env, sweep_heap* heap, void** out) {
    mlod_skeleton_lod_desc d;
    (void)env;
    MLOD_INIT(&d);
    d.allocator = sweep_allocator(heap);
    return mlod_skeleton_lod_create(g_asset, &d, MLOD_HEADER_VERSION, (mlod_skeleton_lod**)out);
}
static void destroy_skeleton_lod(void* o) { mlod_skeleton_lod_destroy((mlod_skeleton_lod*)o); }

static mlod_result make_motion_lod(void* env, sweep_heap* heap, void** out) {
    mlod_motion_lod_desc d;
    (void)env;
    MLOD_INIT(&d);
    d.allocator = sweep_allocator(heap);
    return mlod_motion_lod_create(g_asset, &d, MLOD_HEADER_VERSION, (mlod_motion_lod**)out);
}
static void destroy_motion_lod(void* o) { mlod_motion_lod_destroy((mlod_motion_lod*)o); }

static mlod_result make_mesh_lod(void* env, sweep_heap* heap, void** out) {
    mlod_mesh_lod_desc d;
    (void)env;
    MLOD_INIT(&d);
    d.shared_level_count = 3;
    d.allocator = sweep_allocator(heap);
    return mlod_mesh_lod_create(g_asset, &d, MLOD_HEADER_VERSION, (mlod_mesh_lod**)out);
}
static void destroy_mesh_lod(void* o) { mlod_mesh_lod_destroy((mlod_mesh_lod*)o); }

static mlod_result make_type(void* env, sweep_heap* heap, void** out) {
    mlod_character_type_desc d;
    (void)env;
    MLOD_INIT(&d);
    d.allocator = sweep_allocator(heap);
    return mlod_character_type_create(g_asset, &d, MLOD_HEADER_VERSION, (mlod_character_type**)out);
}
static void destroy_type(void* o) { mlod_character_type_destroy((mlod_character_type*)o); }

static mlod_result make_context(void* env, sweep_heap* heap, void** out) {
    mlod_context_desc d;
    MLOD_INIT(&d);
    d.max_characters = 6;
    d.mesh_mode = (mlod_crowd_mesh_mode)(uintptr_t)env;
    d.allocator = sweep_allocator(heap);
    return mlod_context_create(g_asset, &d, MLOD_HEADER_VERSION, (mlod_context**)out);
}
static void destroy_context(void* o) { mlod_context_destroy((mlod_context*)o); }

static mlod_result make_context_for_type(void* env, sweep_heap* heap, void** out) {
    const mlod_character_type* types[1];
    mlod_context_desc d;
    types[0] = (const mlod_character_type*)env;
    MLOD_INIT(&d);
    d.max_characters = 6;
    d.mesh_mode = MLOD_CROWD_MESH_INCREMENTAL;
    d.allocator = sweep_allocator(heap);
    return mlod_context_create_for_types(types, 1, &d, MLOD_HEADER_VERSION, (mlod_context**)out);
}

/* The asset made before the sweeps still answers and still builds a working crowd. */
static void check_asset_still_works(test_state* t, const mlod_asset_info* before) {
    mlod_asset_info now;
    mlod_context* ctx = NULL;
    mlod_context_desc d;
    mlod_character_desc c;
    mlod_character_id id = 0;
    mlod_frame_desc f;
    mlod_context_info info;
    void* scratch;
    MLOD_INIT(&now);
    CHECK_RESULT(t, mlod_asset_get_info(g_asset, &now), MLOD_OK);
    CHECK(t, memcmp(&now, before, sizeof now) == 0);
    MLOD_INIT(&d);
    d.max_characters = 2;
    CHECK_RESULT(t, mlod_context_create(g_asset, &d, MLOD_HEADER_VERSION, &ctx), MLOD_OK);
    if (!ctx) return;
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_context_get_info(ctx, &info), MLOD_OK);
    MLOD_INIT(&c);
    CHECK_RESULT(t, mlod_character_create(ctx, &c, &id), MLOD_OK);
    MLOD_INIT(&f);
    f.dt = 0.1f;
    scratch = malloc(info.scratch_size);
    CHECK_RESULT(t, mlod_context_begin_frame(ctx, &f), MLOD_OK);
    CHECK_RESULT(t, mlod_context_update_range(ctx, 0, 2, scratch, info.scratch_size), MLOD_OK);
    free(scratch);
    mlod_context_destroy(ctx);
}

static void test_sweep_loads(test_state* t) {
    const sweep_path gltf = {"mlod_asset_load (RiggedSimple.glb)", make_load, destroy_asset, (void*)SMALL, 0};
    const sweep_path bvh = {"mlod_asset_load (tiny.bvh)", make_load, destroy_asset, (void*)SMALL_BVH, 0};
    sweep(t, &gltf);
    sweep(t, &bvh);
}

static void test_sweep_layers(test_state* t) {
    const sweep_path paths[] = {
        {"mlod_skeleton_lod_create", make_skeleton_lod, destroy_skeleton_lod, NULL, 0},
        {"mlod_motion_lod_create", make_motion_lod, destroy_motion_lod, NULL, 0},
        {"mlod_mesh_lod_create", make_mesh_lod, destroy_mesh_lod, NULL, 0},
    };
    size_t i;
    for (i = 0; i < sizeof(paths) / sizeof(paths[0]); ++i) sweep(t, &paths[i]);
}

/* Children from a parent's allocator: the k-th allocation after the parent's fails; the
 * parent must keep working (a later child succeeds and works). */
static void test_sweep_children(test_state* t) {
    sweep_heap heap = {0, 0, -1};
    mlod_skeleton_lod_desc sd;
    mlod_mesh_lod_desc md;
    mlod_skeleton_lod* skeleton = NULL;
    mlod_mesh_lod* mesh = NULL;
    long base, total, k, wrong = 0;
    MLOD_INIT(&sd);
    sd.allocator = sweep_allocator(&heap);
    CHECK_RESULT(t, mlod_skeleton_lod_create(g_asset, &sd, MLOD_HEADER_VERSION, &skeleton), MLOD_OK);
    MLOD_INIT(&md);
    md.allocator = sweep_allocator(&heap);
    CHECK_RESULT(t, mlod_mesh_lod_create(g_asset, &md, MLOD_HEADER_VERSION, &mesh), MLOD_OK);
    if (!skeleton || !mesh) goto done;
    {
        mlod_reduced_skeleton* r = NULL;
        base = heap.calls;
        CHECK_RESULT(t, mlod_reduced_skeleton_create(skeleton, MLOD_HEADER_VERSION, &r), MLOD_OK);
        total = heap.calls - base;
        mlod_reduced_skeleton_destroy(r);
        for (k = 0; k < total; ++k) {
            const long live = heap.live;
            r = NULL;
            heap.fail_at = heap.calls + k;
            if (mlod_reduced_skeleton_create(skeleton, MLOD_HEADER_VERSION, &r) != MLOD_ERROR_OUT_OF_MEMORY || r ||
                heap.live != live)
                ++wrong;
            if (r) mlod_reduced_skeleton_destroy(r);
        }
        heap.fail_at = -1;
        r = NULL;
        CHECK_RESULT(t, mlod_reduced_skeleton_create(skeleton, MLOD_HEADER_VERSION, &r), MLOD_OK);
        CHECK_RESULT(t, mlod_reduced_skeleton_extract(r, -1, 0.5f), MLOD_OK);
        mlod_reduced_skeleton_destroy(r);
        printf("mlod_reduced_skeleton_create: %ld allocations, each failed once\n", total);
    }
    {
        mlod_mesh_state* s = NULL;
        uint32_t triangles = 0;
        base = heap.calls;
        CHECK_RESULT(t, mlod_mesh_state_create(mesh, MLOD_HEADER_VERSION, &s), MLOD_OK);
        total = heap.calls - base;
        mlod_mesh_state_destroy(s);
        for (k = 0; k < total; ++k) {
            const long live = heap.live;
            s = NULL;
            heap.fail_at = heap.calls + k;
            if (mlod_mesh_state_create(mesh, MLOD_HEADER_VERSION, &s) != MLOD_ERROR_OUT_OF_MEMORY || s ||
                heap.live != live)
                ++wrong;
            if (s) mlod_mesh_state_destroy(s);
        }
        heap.fail_at = -1;
        s = NULL;
        CHECK_RESULT(t, mlod_mesh_state_create(mesh, MLOD_HEADER_VERSION, &s), MLOD_OK);
        CHECK_RESULT(t, mlod_mesh_state_set_triangle_ratio(s, 0.5f), MLOD_OK);
        CHECK_RESULT(t, mlod_mesh_state_get_triangle_count(s, &triangles), MLOD_OK);
        CHECK(t, triangles > 0);
        mlod_mesh_state_destroy(s);
        printf("mlod_mesh_state_create: %ld allocations, each failed once\n", total);
    }
    CHECK(t, wrong == 0);
done:
    mlod_mesh_lod_destroy(mesh);
    mlod_skeleton_lod_destroy(skeleton);
    CHECK(t, heap.live == 0);
}

static void test_sweep_crowd(test_state* t) {
    mlod_character_type* type = NULL;
    mlod_character_type_desc td;
    const sweep_path paths[] = {
        {"mlod_character_type_create", make_type, destroy_type, NULL, 0},
        {"mlod_context_create (shared levels)", make_context, destroy_context, (void*)(uintptr_t)0, 0},
        {"mlod_context_create (incremental)", make_context, destroy_context, (void*)(uintptr_t)1, 0},
    };
    size_t i;
    /* The type build is swept one allocation at a time once; inside mlod_context_create the
     * same build is sampled and the context's own allocations after it are swept in full. */
    const long type_allocations = sweep(t, &paths[0]);
    for (i = 1; i < sizeof(paths) / sizeof(paths[0]); ++i) {
        sweep_path p = paths[i];
        p.sparse_before = type_allocations;
        sweep(t, &p);
    }
    MLOD_INIT(&td);
    CHECK_RESULT(t, mlod_character_type_create(g_asset, &td, MLOD_HEADER_VERSION, &type), MLOD_OK);
    if (type) {
        const sweep_path for_type = {"mlod_context_create_for_types", make_context_for_type, destroy_context, type, 0};
        mlod_character_type_info info;
        sweep(t, &for_type);
        MLOD_INIT(&info);
        CHECK_RESULT(t, mlod_character_type_get_info(type, &info), MLOD_OK); /* the type made before still answers */
        mlod_character_type_destroy(type);
    }
}

int main(int argc, char** argv) {
    static const struct {
        const char* name;
        void (*run)(test_state*);
    } kTests[] = {{"sweep_loads", test_sweep_loads},
                  {"sweep_layers", test_sweep_layers},
                  {"sweep_children", test_sweep_children},
                  {"sweep_crowd", test_sweep_crowd}};
    test_state t = {0, 0};
    mlod_asset_info before;
    size_t i;
    if (argc != 2) {
        fprintf(stderr, "usage: mlod_test_capi_alloc_sweep NAME\n");
        return 2;
    }
    g_asset = load_plain(&t, SMALL);
    if (!g_asset) return 1;
    MLOD_INIT(&before);
    CHECK_RESULT(&t, mlod_asset_get_info(g_asset, &before), MLOD_OK);
    for (i = 0; i < sizeof(kTests) / sizeof(kTests[0]); ++i) {
        if (strcmp(argv[1], kTests[i].name) != 0) continue;
        kTests[i].run(&t);
        check_asset_still_works(&t, &before);
        mlod_asset_destroy(g_asset);
        printf("%s: %d checks, %d failures\n", kTests[i].name, t.checks, t.failures);
        return t.failures ? 1 : 0;
    }
    fprintf(stderr, "unknown test %s\n", argv[1]);
    mlod_asset_destroy(g_asset);
    return 2;
}
