/* Helpers for the C ABI tests: a check macro that counts failures, a counting (and
 * optionally failing) allocator, and a logger that records what it is told. C99, mlod.h only. */
#ifndef MLOD_CAPI_TEST_UTIL_H
#define MLOD_CAPI_TEST_UTIL_H

#include <stddef.h>

#include "mlod/mlod.h"

typedef struct test_state {
    int checks;
    int failures;
} test_state;

#define CHECK(t, cond)                                                              \
    do {                                                                            \
        ++(t)->checks;                                                              \
        if (!(cond)) {                                                              \
            ++(t)->failures;                                                        \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
        }                                                                           \
    } while (0)

#define CHECK_RESULT(t, call, expected)                                                              \
    do {                                                                                             \
        const mlod_result check_result_ = (call);                                                    \
        ++(t)->checks;                                                                               \
        if (check_result_ != (expected)) {                                                           \
            ++(t)->failures;                                                                         \
            fprintf(stderr, "%s:%d: %s returned %d (%s), expected %s\n", __FILE__, __LINE__, #call, \
                    (int)check_result_, mlod_result_string(check_result_), #expected);               \
        }                                                                                            \
    } while (0)

/* Every block is tracked; free checks that it is told the size alloc was asked for. */
typedef struct counting_heap {
    long live_blocks;
    size_t live_bytes;
    long total_allocs;
    long size_mismatches;   /* free told a size other than the allocated one */
    long misaligned;        /* alignment not a power of two */
    long fail_after;        /* allocations that succeed before every later one fails; < 0: never */
} counting_heap;

void counting_heap_init(counting_heap* heap);
mlod_allocator counting_allocator(counting_heap* heap);

typedef struct captured_log {
    int messages;
    int errors;
    char all[16384]; /* every message, one per line (truncated) */
} captured_log;

void captured_log_init(captured_log* log);
mlod_logger capturing_logger(captured_log* log);
int captured_log_contains(const captured_log* log, const char* needle);

/* One named test of a test binary. */
typedef struct test_case {
    const char* name;
    void (*run)(test_state*);
} test_case;

/* A test binary's main: runs the test named argv[1] (each of them without an argument), then
 * `after_each` (NULL: nothing; e.g. freeing what the binary's tests share), and prints the
 * checks passed and failed; returns 0 when every check passed, 1 on a failure, 2 for an
 * unknown name. */
int run_tests(int argc, char** argv, const test_case* tests, size_t count, void (*after_each)(void));

/* Bundled assets the tests use (tests/capi/CMakeLists.txt defines MLOD_TEST_ASSET_DIR). */
#define CESIUM_MAN MLOD_TEST_ASSET_DIR "/cesium-man/CesiumMan.glb"
#define CMU_BVH MLOD_TEST_ASSET_DIR "/mocap-cmu-bvh/131_01.bvh"
#define RIGGED_FIGURE MLOD_TEST_ASSET_DIR "/rigged-figure/RiggedFigure.glb"
#define SIMPLE_SKIN MLOD_TEST_ASSET_DIR "/simple-skin/SimpleSkin.gltf"

/* Loads `path` with default hooks, counting a check that it loads; NULL on failure. */
mlod_asset* load_plain(test_state* t, const char* path);

/* The default character type of `asset` (mlod_character_type_create, default desc), or the
 * copy of it cooked earlier in this ctest run under `key` (capi_test_util.c), drawing from
 * `allocator` (NULL: malloc); NULL on failure. */
mlod_character_type* default_type(test_state* t, const mlod_asset* asset, const char* key,
                                  const mlod_allocator* allocator);

/* Writes `size` bytes of `bytes` to `path`; returns 0 on success. */
int write_file(const char* path, const void* bytes, size_t size);

/* Test groups, each in its own file. */
void test_host_data_round_trip(test_state* t);
void test_host_data_rejected(test_state* t);
void test_host_data_out_of_memory(test_state* t);
void test_host_data_wide_influences(test_state* t);
void test_skeleton_sweep(test_state* t);
void test_skeleton_palette(test_state* t);
void test_skeleton_level_info(test_state* t);
void test_skeleton_bad_arguments(test_state* t);
void test_skeleton_out_of_memory(test_state* t);
void test_motion_levels(test_state* t);
void test_motion_cursor(test_state* t);
void test_motion_bad_arguments(test_state* t);
void test_motion_out_of_memory(test_state* t);
void test_mesh_levels(test_state* t);
void test_mesh_steps(test_state* t);
void test_mesh_state_material_ranges(test_state* t);
void test_mesh_vertex_buffer(test_state* t);
void test_mesh_bad_arguments(test_state* t);
void test_mesh_out_of_memory(test_state* t);
void test_mesh_records(test_state* t);
void test_mesh_selective(test_state* t);
void test_mesh_view_dependent(test_state* t);
void test_mesh_shared_levels(test_state* t);
void test_mesh_selective_bad_arguments(test_state* t);
void test_mesh_shared_levels_out_of_memory(test_state* t);

#endif
