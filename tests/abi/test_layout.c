/* Layout of every public struct of mlod.h, frozen: a field moved, inserted or retyped
 * fails this file at compile time (C99: negative array size) and at run time. Appending a
 * field means adding its line here and bumping the struct's size (docs/abi_policy.md). */
#include <stdio.h>
#include <string.h>

#include "mlod/mlod.h"

#define MLOD_CONCAT2(a, b) a##b
#define MLOD_CONCAT(a, b) MLOD_CONCAT2(a, b)
#define STATIC_CHECK(cond) typedef char MLOD_CONCAT(static_check_line_, __LINE__)[(cond) ? 1 : -1]

static int failures = 0;
#define RUNTIME_CHECK(cond, what, actual, expected)                                              \
    do {                                                                                         \
        if (!(cond)) {                                                                           \
            ++failures;                                                                          \
            fprintf(stderr, "%s is %lu, expected %lu\n", what, (unsigned long)(actual),         \
                    (unsigned long)(expected));                                                  \
        }                                                                                        \
    } while (0)

#if UINTPTR_MAX == 0xFFFFFFFFFFFFFFFFu
#define LAYOUT_LP64 1
#elif UINTPTR_MAX == 0xFFFFFFFFu
#define LAYOUT_LP64 0
#else
#error "a data model without a frozen layout: add one"
#endif

/* Fixed-width types and frozen values. */
STATIC_CHECK(sizeof(mlod_result) == 4);
STATIC_CHECK(sizeof(mlod_log_level) == 4);
STATIC_CHECK(MLOD_OK == 0 && MLOD_ERROR_INVALID_ARGUMENT == -1 && MLOD_ERROR_INVALID_HANDLE == -2);
STATIC_CHECK(MLOD_ERROR_OUT_OF_MEMORY == -3 && MLOD_ERROR_VERSION_MISMATCH == -4 && MLOD_ERROR_FILE_NOT_FOUND == -5);
STATIC_CHECK(MLOD_ERROR_IO == -6 && MLOD_ERROR_INVALID_FORMAT == -7 && MLOD_ERROR_INVALID_DATA == -8);
STATIC_CHECK(MLOD_ERROR_UNSUPPORTED == -9 && MLOD_ERROR_NOT_FOUND == -10 && MLOD_ERROR_INTERNAL == -100);
STATIC_CHECK(MLOD_ERROR_LIMIT_EXCEEDED == -11 && MLOD_ERROR_CALL_ORDER == -12);
STATIC_CHECK(MLOD_LOG_ERROR == 0 && MLOD_LOG_WARNING == 1 && MLOD_LOG_INFO == 2);
STATIC_CHECK(MLOD_ASSET_HAS_MESH == 1u && MLOD_ASSET_HAS_NORMALS == 2u && MLOD_ASSET_HAS_UV0 == 4u);
STATIC_CHECK(MLOD_MAKE_VERSION(1, 2, 3) == ((1u << 22) | (2u << 12) | 3u));
STATIC_CHECK(sizeof(mlod_joint_label) == 4 && sizeof(mlod_motion_cost) == 4 && MLOD_ALL_CLIPS == -1);
STATIC_CHECK(MLOD_LABEL_ROOT == 0u && MLOD_LABEL_END_EFFECTOR == 1u && MLOD_LABEL_MAJOR == 2u);
STATIC_CHECK(MLOD_LABEL_EXTREME == 3u && MLOD_LABEL_MINOR == 4u);
STATIC_CHECK(MLOD_SAMPLE_LOOP == 1u && MLOD_SAMPLE_CLAMP == 2u && MLOD_SAMPLE_NLERP == 4u);
STATIC_CHECK(MLOD_MOTION_COST_MODEL_SPACE == 0u && MLOD_MOTION_COST_PAIR_ENERGY == 1u && MLOD_MOTION_COST_DEVIATION == 2u);
STATIC_CHECK(sizeof(mlod_mesh_cost) == 4 && sizeof(mlod_mesh_eligibility) == 4 && MLOD_MESH_LOCK_SEAMS == 1u);
STATIC_CHECK(MLOD_MESH_COST_POSE_QUADRIC == 0u && MLOD_MESH_COST_COMPACTNESS == 1u);
STATIC_CHECK(MLOD_MESH_ELIGIBILITY_BLEND_ZONE_LOCK == 0u && MLOD_MESH_ELIGIBILITY_PAPER_LITERAL == 1u);
STATIC_CHECK(MLOD_MESH_ELIGIBILITY_ALL == 2u);
STATIC_CHECK(MLOD_MESH_RECORD_APPLIED == 1u && MLOD_MESH_RECORD_CAN_APPLY == 2u && MLOD_MESH_RECORD_CAN_UNDO == 4u);
STATIC_CHECK(MLOD_MESH_VIEW_FRUSTUM == 1u);
STATIC_CHECK(MLOD_JOB_UPDATE == 1u && MLOD_JOB_SKIN == 2u && MLOD_MAX_JOBS == 65536u);
STATIC_CHECK(MLOD_CHARACTER_SLOT(((uint64_t)7u << 32) | 5u) == 5u);

/* A prefix of its own: the included lines' numbers restart at 1 and must not collide with
 * this file's STATIC_CHECK typedefs (C99 forbids repeating a typedef). */
#define LAYOUT_CHECK(cond) typedef char MLOD_CONCAT(layout_check_line_, __LINE__)[(cond) ? 1 : -1]
#define CHECK_SIZE(T, n) LAYOUT_CHECK(sizeof(T) == (n))
#define CHECK_OFFSET(T, f, n) LAYOUT_CHECK(offsetof(T, f) == (n))
#if LAYOUT_LP64
#include "layout_lp64.inc"
#else
#include "layout_ilp32.inc"
#endif
#undef CHECK_SIZE
#undef CHECK_OFFSET

/* The same, at run time, so a report shows every difference at once. */
#define CHECK_SIZE(T, n) RUNTIME_CHECK(sizeof(T) == (n), "sizeof(" #T ")", sizeof(T), (n))
#define CHECK_OFFSET(T, f, n) RUNTIME_CHECK(offsetof(T, f) == (n), "offsetof(" #T ", " #f ")", offsetof(T, f), (n))

int main(void) {
    mlod_asset_create_desc desc;
    unsigned char zero[sizeof(desc)];
#if LAYOUT_LP64
#include "layout_lp64.inc"
#else
#include "layout_ilp32.inc"
#endif
    /* MLOD_INIT zeroes everything and sets struct_size. */
    memset(&desc, 0xFF, sizeof(desc));
    MLOD_INIT(&desc);
    RUNTIME_CHECK(desc.struct_size == sizeof(desc), "MLOD_INIT struct_size", desc.struct_size, sizeof(desc));
    desc.struct_size = 0;
    memset(zero, 0, sizeof(zero));
    RUNTIME_CHECK(memcmp(&desc, zero, sizeof(desc)) == 0, "MLOD_INIT leaves non-zero bytes", 1, 0);
    printf("%s layout: %d failures\n", LAYOUT_LP64 ? "LP64" : "ILP32", failures);
    return failures ? 1 : 0;
}
