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

#define CHECK_SIZE(T, n) STATIC_CHECK(sizeof(T) == (n))
#define CHECK_OFFSET(T, f, n) STATIC_CHECK(offsetof(T, f) == (n))
#if LAYOUT_LP64
    CHECK_SIZE(mlod_allocator, 24);
    CHECK_OFFSET(mlod_allocator, alloc, 0);
    CHECK_OFFSET(mlod_allocator, free, 8);
    CHECK_OFFSET(mlod_allocator, user_data, 16);
    CHECK_SIZE(mlod_logger, 16);
    CHECK_OFFSET(mlod_logger, log, 0);
    CHECK_OFFSET(mlod_logger, user_data, 8);
    CHECK_SIZE(mlod_asset_load_desc, 64);
    CHECK_OFFSET(mlod_asset_load_desc, struct_size, 0);
    CHECK_OFFSET(mlod_asset_load_desc, path, 8);
    CHECK_OFFSET(mlod_asset_load_desc, resample_rate, 16);
    CHECK_OFFSET(mlod_asset_load_desc, allocator, 24);
    CHECK_OFFSET(mlod_asset_load_desc, logger, 48);
    CHECK_SIZE(mlod_material_range, 12);
    CHECK_OFFSET(mlod_material_range, first_triangle, 0);
    CHECK_OFFSET(mlod_material_range, triangle_count, 4);
    CHECK_OFFSET(mlod_material_range, material, 8);
    CHECK_SIZE(mlod_clip_data, 32);
    CHECK_OFFSET(mlod_clip_data, name, 0);
    CHECK_OFFSET(mlod_clip_data, key_count, 8);
    CHECK_OFFSET(mlod_clip_data, sample_rate, 12);
    CHECK_OFFSET(mlod_clip_data, first_key_time, 16);
    CHECK_OFFSET(mlod_clip_data, duration, 20);
    CHECK_OFFSET(mlod_clip_data, keys, 24);
    CHECK_SIZE(mlod_asset_create_desc, 168);
    CHECK_OFFSET(mlod_asset_create_desc, struct_size, 0);
    CHECK_OFFSET(mlod_asset_create_desc, joint_count, 4);
    CHECK_OFFSET(mlod_asset_create_desc, joint_names, 8);
    CHECK_OFFSET(mlod_asset_create_desc, joint_parents, 16);
    CHECK_OFFSET(mlod_asset_create_desc, bind_pose, 24);
    CHECK_OFFSET(mlod_asset_create_desc, inverse_bind_matrices, 32);
    CHECK_OFFSET(mlod_asset_create_desc, vertex_count, 40);
    CHECK_OFFSET(mlod_asset_create_desc, influences_per_vertex, 44);
    CHECK_OFFSET(mlod_asset_create_desc, positions, 48);
    CHECK_OFFSET(mlod_asset_create_desc, normals, 56);
    CHECK_OFFSET(mlod_asset_create_desc, uv0, 64);
    CHECK_OFFSET(mlod_asset_create_desc, joints, 72);
    CHECK_OFFSET(mlod_asset_create_desc, weights, 80);
    CHECK_OFFSET(mlod_asset_create_desc, indices, 88);
    CHECK_OFFSET(mlod_asset_create_desc, index_count, 96);
    CHECK_OFFSET(mlod_asset_create_desc, material_range_count, 100);
    CHECK_OFFSET(mlod_asset_create_desc, material_ranges, 104);
    CHECK_OFFSET(mlod_asset_create_desc, clips, 112);
    CHECK_OFFSET(mlod_asset_create_desc, clip_count, 120);
    CHECK_OFFSET(mlod_asset_create_desc, allocator, 128);
    CHECK_OFFSET(mlod_asset_create_desc, logger, 152);
    CHECK_SIZE(mlod_asset_info, 44);
    CHECK_OFFSET(mlod_asset_info, struct_size, 0);
    CHECK_OFFSET(mlod_asset_info, joint_count, 4);
    CHECK_OFFSET(mlod_asset_info, vertex_count, 8);
    CHECK_OFFSET(mlod_asset_info, triangle_count, 12);
    CHECK_OFFSET(mlod_asset_info, clip_count, 16);
    CHECK_OFFSET(mlod_asset_info, max_influences, 20);
    CHECK_OFFSET(mlod_asset_info, material_range_count, 24);
    CHECK_OFFSET(mlod_asset_info, source_vertex_count, 28);
    CHECK_OFFSET(mlod_asset_info, source_triangle_count, 32);
    CHECK_OFFSET(mlod_asset_info, rigid_attachment_count, 36);
    CHECK_OFFSET(mlod_asset_info, flags, 40);
    CHECK_SIZE(mlod_clip_info, 32);
    CHECK_OFFSET(mlod_clip_info, struct_size, 0);
    CHECK_OFFSET(mlod_clip_info, key_count, 4);
    CHECK_OFFSET(mlod_clip_info, name, 8);
    CHECK_OFFSET(mlod_clip_info, duration, 16);
    CHECK_OFFSET(mlod_clip_info, sample_rate, 20);
    CHECK_OFFSET(mlod_clip_info, first_key_time, 24);
    CHECK_SIZE(mlod_skeleton_lod_desc, 48);
    CHECK_OFFSET(mlod_skeleton_lod_desc, struct_size, 0);
    CHECK_OFFSET(mlod_skeleton_lod_desc, allocator, 8);
    CHECK_OFFSET(mlod_skeleton_lod_desc, logger, 32);
    CHECK_SIZE(mlod_motion_lod_desc, 64);
    CHECK_OFFSET(mlod_motion_lod_desc, struct_size, 0);
    CHECK_OFFSET(mlod_motion_lod_desc, clip_index, 4);
    CHECK_OFFSET(mlod_motion_lod_desc, cost, 8);
    CHECK_OFFSET(mlod_motion_lod_desc, point_distance, 12);
    CHECK_OFFSET(mlod_motion_lod_desc, materialized_levels, 16);
    CHECK_OFFSET(mlod_motion_lod_desc, allocator, 24);
    CHECK_OFFSET(mlod_motion_lod_desc, logger, 48);
    CHECK_SIZE(mlod_motion_level_info, 12);
    CHECK_OFFSET(mlod_motion_level_info, struct_size, 0);
    CHECK_OFFSET(mlod_motion_level_info, key_count, 4);
    CHECK_OFFSET(mlod_motion_level_info, tree_level, 8);
    CHECK_SIZE(mlod_mesh_lod_desc, 80);
    CHECK_OFFSET(mlod_mesh_lod_desc, struct_size, 0);
    CHECK_OFFSET(mlod_mesh_lod_desc, cost, 4);
    CHECK_OFFSET(mlod_mesh_lod_desc, eligibility, 8);
    CHECK_OFFSET(mlod_mesh_lod_desc, tau, 12);
    CHECK_OFFSET(mlod_mesh_lod_desc, max_influences, 16);
    CHECK_OFFSET(mlod_mesh_lod_desc, max_normal_change_degrees, 20);
    CHECK_OFFSET(mlod_mesh_lod_desc, max_valence, 24);
    CHECK_OFFSET(mlod_mesh_lod_desc, flags, 28);
    CHECK_OFFSET(mlod_mesh_lod_desc, pose_samples, 32);
    CHECK_OFFSET(mlod_mesh_lod_desc, max_records, 36);
    CHECK_OFFSET(mlod_mesh_lod_desc, allocator, 40);
    CHECK_OFFSET(mlod_mesh_lod_desc, logger, 64);
    CHECK_SIZE(mlod_mesh_lod_info, 24);
    CHECK_OFFSET(mlod_mesh_lod_info, struct_size, 0);
    CHECK_OFFSET(mlod_mesh_lod_info, vertex_count, 4);
    CHECK_OFFSET(mlod_mesh_lod_info, source_vertex_count, 8);
    CHECK_OFFSET(mlod_mesh_lod_info, source_triangle_count, 12);
    CHECK_OFFSET(mlod_mesh_lod_info, record_count, 16);
    CHECK_OFFSET(mlod_mesh_lod_info, min_triangle_count, 20);
#else
    CHECK_SIZE(mlod_allocator, 12);
    CHECK_OFFSET(mlod_allocator, alloc, 0);
    CHECK_OFFSET(mlod_allocator, free, 4);
    CHECK_OFFSET(mlod_allocator, user_data, 8);
    CHECK_SIZE(mlod_logger, 8);
    CHECK_OFFSET(mlod_logger, log, 0);
    CHECK_OFFSET(mlod_logger, user_data, 4);
    CHECK_SIZE(mlod_asset_load_desc, 32);
    CHECK_OFFSET(mlod_asset_load_desc, struct_size, 0);
    CHECK_OFFSET(mlod_asset_load_desc, path, 4);
    CHECK_OFFSET(mlod_asset_load_desc, resample_rate, 8);
    CHECK_OFFSET(mlod_asset_load_desc, allocator, 12);
    CHECK_OFFSET(mlod_asset_load_desc, logger, 24);
    CHECK_SIZE(mlod_material_range, 12);
    CHECK_OFFSET(mlod_material_range, first_triangle, 0);
    CHECK_OFFSET(mlod_material_range, triangle_count, 4);
    CHECK_OFFSET(mlod_material_range, material, 8);
    CHECK_SIZE(mlod_clip_data, 24);
    CHECK_OFFSET(mlod_clip_data, name, 0);
    CHECK_OFFSET(mlod_clip_data, key_count, 4);
    CHECK_OFFSET(mlod_clip_data, sample_rate, 8);
    CHECK_OFFSET(mlod_clip_data, first_key_time, 12);
    CHECK_OFFSET(mlod_clip_data, duration, 16);
    CHECK_OFFSET(mlod_clip_data, keys, 20);
    CHECK_SIZE(mlod_asset_create_desc, 96);
    CHECK_OFFSET(mlod_asset_create_desc, struct_size, 0);
    CHECK_OFFSET(mlod_asset_create_desc, joint_count, 4);
    CHECK_OFFSET(mlod_asset_create_desc, joint_names, 8);
    CHECK_OFFSET(mlod_asset_create_desc, joint_parents, 12);
    CHECK_OFFSET(mlod_asset_create_desc, bind_pose, 16);
    CHECK_OFFSET(mlod_asset_create_desc, inverse_bind_matrices, 20);
    CHECK_OFFSET(mlod_asset_create_desc, vertex_count, 24);
    CHECK_OFFSET(mlod_asset_create_desc, influences_per_vertex, 28);
    CHECK_OFFSET(mlod_asset_create_desc, positions, 32);
    CHECK_OFFSET(mlod_asset_create_desc, normals, 36);
    CHECK_OFFSET(mlod_asset_create_desc, uv0, 40);
    CHECK_OFFSET(mlod_asset_create_desc, joints, 44);
    CHECK_OFFSET(mlod_asset_create_desc, weights, 48);
    CHECK_OFFSET(mlod_asset_create_desc, indices, 52);
    CHECK_OFFSET(mlod_asset_create_desc, index_count, 56);
    CHECK_OFFSET(mlod_asset_create_desc, material_range_count, 60);
    CHECK_OFFSET(mlod_asset_create_desc, material_ranges, 64);
    CHECK_OFFSET(mlod_asset_create_desc, clips, 68);
    CHECK_OFFSET(mlod_asset_create_desc, clip_count, 72);
    CHECK_OFFSET(mlod_asset_create_desc, allocator, 76);
    CHECK_OFFSET(mlod_asset_create_desc, logger, 88);
    CHECK_SIZE(mlod_asset_info, 44);
    CHECK_OFFSET(mlod_asset_info, struct_size, 0);
    CHECK_OFFSET(mlod_asset_info, joint_count, 4);
    CHECK_OFFSET(mlod_asset_info, vertex_count, 8);
    CHECK_OFFSET(mlod_asset_info, triangle_count, 12);
    CHECK_OFFSET(mlod_asset_info, clip_count, 16);
    CHECK_OFFSET(mlod_asset_info, max_influences, 20);
    CHECK_OFFSET(mlod_asset_info, material_range_count, 24);
    CHECK_OFFSET(mlod_asset_info, source_vertex_count, 28);
    CHECK_OFFSET(mlod_asset_info, source_triangle_count, 32);
    CHECK_OFFSET(mlod_asset_info, rigid_attachment_count, 36);
    CHECK_OFFSET(mlod_asset_info, flags, 40);
    CHECK_SIZE(mlod_clip_info, 24);
    CHECK_OFFSET(mlod_clip_info, struct_size, 0);
    CHECK_OFFSET(mlod_clip_info, key_count, 4);
    CHECK_OFFSET(mlod_clip_info, name, 8);
    CHECK_OFFSET(mlod_clip_info, duration, 12);
    CHECK_OFFSET(mlod_clip_info, sample_rate, 16);
    CHECK_OFFSET(mlod_clip_info, first_key_time, 20);
    CHECK_SIZE(mlod_skeleton_lod_desc, 24);
    CHECK_OFFSET(mlod_skeleton_lod_desc, struct_size, 0);
    CHECK_OFFSET(mlod_skeleton_lod_desc, allocator, 4);
    CHECK_OFFSET(mlod_skeleton_lod_desc, logger, 16);
    CHECK_SIZE(mlod_motion_lod_desc, 40);
    CHECK_OFFSET(mlod_motion_lod_desc, struct_size, 0);
    CHECK_OFFSET(mlod_motion_lod_desc, clip_index, 4);
    CHECK_OFFSET(mlod_motion_lod_desc, cost, 8);
    CHECK_OFFSET(mlod_motion_lod_desc, point_distance, 12);
    CHECK_OFFSET(mlod_motion_lod_desc, materialized_levels, 16);
    CHECK_OFFSET(mlod_motion_lod_desc, allocator, 20);
    CHECK_OFFSET(mlod_motion_lod_desc, logger, 32);
    CHECK_SIZE(mlod_motion_level_info, 12);
    CHECK_OFFSET(mlod_motion_level_info, struct_size, 0);
    CHECK_OFFSET(mlod_motion_level_info, key_count, 4);
    CHECK_OFFSET(mlod_motion_level_info, tree_level, 8);
    CHECK_SIZE(mlod_mesh_lod_desc, 60);
    CHECK_OFFSET(mlod_mesh_lod_desc, struct_size, 0);
    CHECK_OFFSET(mlod_mesh_lod_desc, cost, 4);
    CHECK_OFFSET(mlod_mesh_lod_desc, eligibility, 8);
    CHECK_OFFSET(mlod_mesh_lod_desc, tau, 12);
    CHECK_OFFSET(mlod_mesh_lod_desc, max_influences, 16);
    CHECK_OFFSET(mlod_mesh_lod_desc, max_normal_change_degrees, 20);
    CHECK_OFFSET(mlod_mesh_lod_desc, max_valence, 24);
    CHECK_OFFSET(mlod_mesh_lod_desc, flags, 28);
    CHECK_OFFSET(mlod_mesh_lod_desc, pose_samples, 32);
    CHECK_OFFSET(mlod_mesh_lod_desc, max_records, 36);
    CHECK_OFFSET(mlod_mesh_lod_desc, allocator, 40);
    CHECK_OFFSET(mlod_mesh_lod_desc, logger, 52);
    CHECK_SIZE(mlod_mesh_lod_info, 24);
    CHECK_OFFSET(mlod_mesh_lod_info, struct_size, 0);
    CHECK_OFFSET(mlod_mesh_lod_info, vertex_count, 4);
    CHECK_OFFSET(mlod_mesh_lod_info, source_vertex_count, 8);
    CHECK_OFFSET(mlod_mesh_lod_info, source_triangle_count, 12);
    CHECK_OFFSET(mlod_mesh_lod_info, record_count, 16);
    CHECK_OFFSET(mlod_mesh_lod_info, min_triangle_count, 20);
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
    CHECK_SIZE(mlod_allocator, 24);
    CHECK_OFFSET(mlod_allocator, alloc, 0);
    CHECK_OFFSET(mlod_allocator, free, 8);
    CHECK_OFFSET(mlod_allocator, user_data, 16);
    CHECK_SIZE(mlod_logger, 16);
    CHECK_OFFSET(mlod_logger, log, 0);
    CHECK_OFFSET(mlod_logger, user_data, 8);
    CHECK_SIZE(mlod_asset_load_desc, 64);
    CHECK_OFFSET(mlod_asset_load_desc, struct_size, 0);
    CHECK_OFFSET(mlod_asset_load_desc, path, 8);
    CHECK_OFFSET(mlod_asset_load_desc, resample_rate, 16);
    CHECK_OFFSET(mlod_asset_load_desc, allocator, 24);
    CHECK_OFFSET(mlod_asset_load_desc, logger, 48);
    CHECK_SIZE(mlod_material_range, 12);
    CHECK_OFFSET(mlod_material_range, first_triangle, 0);
    CHECK_OFFSET(mlod_material_range, triangle_count, 4);
    CHECK_OFFSET(mlod_material_range, material, 8);
    CHECK_SIZE(mlod_clip_data, 32);
    CHECK_OFFSET(mlod_clip_data, name, 0);
    CHECK_OFFSET(mlod_clip_data, key_count, 8);
    CHECK_OFFSET(mlod_clip_data, sample_rate, 12);
    CHECK_OFFSET(mlod_clip_data, first_key_time, 16);
    CHECK_OFFSET(mlod_clip_data, duration, 20);
    CHECK_OFFSET(mlod_clip_data, keys, 24);
    CHECK_SIZE(mlod_asset_create_desc, 168);
    CHECK_OFFSET(mlod_asset_create_desc, struct_size, 0);
    CHECK_OFFSET(mlod_asset_create_desc, joint_count, 4);
    CHECK_OFFSET(mlod_asset_create_desc, joint_names, 8);
    CHECK_OFFSET(mlod_asset_create_desc, joint_parents, 16);
    CHECK_OFFSET(mlod_asset_create_desc, bind_pose, 24);
    CHECK_OFFSET(mlod_asset_create_desc, inverse_bind_matrices, 32);
    CHECK_OFFSET(mlod_asset_create_desc, vertex_count, 40);
    CHECK_OFFSET(mlod_asset_create_desc, influences_per_vertex, 44);
    CHECK_OFFSET(mlod_asset_create_desc, positions, 48);
    CHECK_OFFSET(mlod_asset_create_desc, normals, 56);
    CHECK_OFFSET(mlod_asset_create_desc, uv0, 64);
    CHECK_OFFSET(mlod_asset_create_desc, joints, 72);
    CHECK_OFFSET(mlod_asset_create_desc, weights, 80);
    CHECK_OFFSET(mlod_asset_create_desc, indices, 88);
    CHECK_OFFSET(mlod_asset_create_desc, index_count, 96);
    CHECK_OFFSET(mlod_asset_create_desc, material_range_count, 100);
    CHECK_OFFSET(mlod_asset_create_desc, material_ranges, 104);
    CHECK_OFFSET(mlod_asset_create_desc, clips, 112);
    CHECK_OFFSET(mlod_asset_create_desc, clip_count, 120);
    CHECK_OFFSET(mlod_asset_create_desc, allocator, 128);
    CHECK_OFFSET(mlod_asset_create_desc, logger, 152);
    CHECK_SIZE(mlod_asset_info, 44);
    CHECK_OFFSET(mlod_asset_info, struct_size, 0);
    CHECK_OFFSET(mlod_asset_info, joint_count, 4);
    CHECK_OFFSET(mlod_asset_info, vertex_count, 8);
    CHECK_OFFSET(mlod_asset_info, triangle_count, 12);
    CHECK_OFFSET(mlod_asset_info, clip_count, 16);
    CHECK_OFFSET(mlod_asset_info, max_influences, 20);
    CHECK_OFFSET(mlod_asset_info, material_range_count, 24);
    CHECK_OFFSET(mlod_asset_info, source_vertex_count, 28);
    CHECK_OFFSET(mlod_asset_info, source_triangle_count, 32);
    CHECK_OFFSET(mlod_asset_info, rigid_attachment_count, 36);
    CHECK_OFFSET(mlod_asset_info, flags, 40);
    CHECK_SIZE(mlod_clip_info, 32);
    CHECK_OFFSET(mlod_clip_info, struct_size, 0);
    CHECK_OFFSET(mlod_clip_info, key_count, 4);
    CHECK_OFFSET(mlod_clip_info, name, 8);
    CHECK_OFFSET(mlod_clip_info, duration, 16);
    CHECK_OFFSET(mlod_clip_info, sample_rate, 20);
    CHECK_OFFSET(mlod_clip_info, first_key_time, 24);
    CHECK_SIZE(mlod_skeleton_lod_desc, 48);
    CHECK_OFFSET(mlod_skeleton_lod_desc, struct_size, 0);
    CHECK_OFFSET(mlod_skeleton_lod_desc, allocator, 8);
    CHECK_OFFSET(mlod_skeleton_lod_desc, logger, 32);
    CHECK_SIZE(mlod_motion_lod_desc, 64);
    CHECK_OFFSET(mlod_motion_lod_desc, struct_size, 0);
    CHECK_OFFSET(mlod_motion_lod_desc, clip_index, 4);
    CHECK_OFFSET(mlod_motion_lod_desc, cost, 8);
    CHECK_OFFSET(mlod_motion_lod_desc, point_distance, 12);
    CHECK_OFFSET(mlod_motion_lod_desc, materialized_levels, 16);
    CHECK_OFFSET(mlod_motion_lod_desc, allocator, 24);
    CHECK_OFFSET(mlod_motion_lod_desc, logger, 48);
    CHECK_SIZE(mlod_motion_level_info, 12);
    CHECK_OFFSET(mlod_motion_level_info, struct_size, 0);
    CHECK_OFFSET(mlod_motion_level_info, key_count, 4);
    CHECK_OFFSET(mlod_motion_level_info, tree_level, 8);
    CHECK_SIZE(mlod_mesh_lod_desc, 80);
    CHECK_OFFSET(mlod_mesh_lod_desc, struct_size, 0);
    CHECK_OFFSET(mlod_mesh_lod_desc, cost, 4);
    CHECK_OFFSET(mlod_mesh_lod_desc, eligibility, 8);
    CHECK_OFFSET(mlod_mesh_lod_desc, tau, 12);
    CHECK_OFFSET(mlod_mesh_lod_desc, max_influences, 16);
    CHECK_OFFSET(mlod_mesh_lod_desc, max_normal_change_degrees, 20);
    CHECK_OFFSET(mlod_mesh_lod_desc, max_valence, 24);
    CHECK_OFFSET(mlod_mesh_lod_desc, flags, 28);
    CHECK_OFFSET(mlod_mesh_lod_desc, pose_samples, 32);
    CHECK_OFFSET(mlod_mesh_lod_desc, max_records, 36);
    CHECK_OFFSET(mlod_mesh_lod_desc, allocator, 40);
    CHECK_OFFSET(mlod_mesh_lod_desc, logger, 64);
    CHECK_SIZE(mlod_mesh_lod_info, 24);
    CHECK_OFFSET(mlod_mesh_lod_info, struct_size, 0);
    CHECK_OFFSET(mlod_mesh_lod_info, vertex_count, 4);
    CHECK_OFFSET(mlod_mesh_lod_info, source_vertex_count, 8);
    CHECK_OFFSET(mlod_mesh_lod_info, source_triangle_count, 12);
    CHECK_OFFSET(mlod_mesh_lod_info, record_count, 16);
    CHECK_OFFSET(mlod_mesh_lod_info, min_triangle_count, 20);
#else
    CHECK_SIZE(mlod_allocator, 12);
    CHECK_OFFSET(mlod_allocator, alloc, 0);
    CHECK_OFFSET(mlod_allocator, free, 4);
    CHECK_OFFSET(mlod_allocator, user_data, 8);
    CHECK_SIZE(mlod_logger, 8);
    CHECK_OFFSET(mlod_logger, log, 0);
    CHECK_OFFSET(mlod_logger, user_data, 4);
    CHECK_SIZE(mlod_asset_load_desc, 32);
    CHECK_OFFSET(mlod_asset_load_desc, struct_size, 0);
    CHECK_OFFSET(mlod_asset_load_desc, path, 4);
    CHECK_OFFSET(mlod_asset_load_desc, resample_rate, 8);
    CHECK_OFFSET(mlod_asset_load_desc, allocator, 12);
    CHECK_OFFSET(mlod_asset_load_desc, logger, 24);
    CHECK_SIZE(mlod_material_range, 12);
    CHECK_OFFSET(mlod_material_range, first_triangle, 0);
    CHECK_OFFSET(mlod_material_range, triangle_count, 4);
    CHECK_OFFSET(mlod_material_range, material, 8);
    CHECK_SIZE(mlod_clip_data, 24);
    CHECK_OFFSET(mlod_clip_data, name, 0);
    CHECK_OFFSET(mlod_clip_data, key_count, 4);
    CHECK_OFFSET(mlod_clip_data, sample_rate, 8);
    CHECK_OFFSET(mlod_clip_data, first_key_time, 12);
    CHECK_OFFSET(mlod_clip_data, duration, 16);
    CHECK_OFFSET(mlod_clip_data, keys, 20);
    CHECK_SIZE(mlod_asset_create_desc, 96);
    CHECK_OFFSET(mlod_asset_create_desc, struct_size, 0);
    CHECK_OFFSET(mlod_asset_create_desc, joint_count, 4);
    CHECK_OFFSET(mlod_asset_create_desc, joint_names, 8);
    CHECK_OFFSET(mlod_asset_create_desc, joint_parents, 12);
    CHECK_OFFSET(mlod_asset_create_desc, bind_pose, 16);
    CHECK_OFFSET(mlod_asset_create_desc, inverse_bind_matrices, 20);
    CHECK_OFFSET(mlod_asset_create_desc, vertex_count, 24);
    CHECK_OFFSET(mlod_asset_create_desc, influences_per_vertex, 28);
    CHECK_OFFSET(mlod_asset_create_desc, positions, 32);
    CHECK_OFFSET(mlod_asset_create_desc, normals, 36);
    CHECK_OFFSET(mlod_asset_create_desc, uv0, 40);
    CHECK_OFFSET(mlod_asset_create_desc, joints, 44);
    CHECK_OFFSET(mlod_asset_create_desc, weights, 48);
    CHECK_OFFSET(mlod_asset_create_desc, indices, 52);
    CHECK_OFFSET(mlod_asset_create_desc, index_count, 56);
    CHECK_OFFSET(mlod_asset_create_desc, material_range_count, 60);
    CHECK_OFFSET(mlod_asset_create_desc, material_ranges, 64);
    CHECK_OFFSET(mlod_asset_create_desc, clips, 68);
    CHECK_OFFSET(mlod_asset_create_desc, clip_count, 72);
    CHECK_OFFSET(mlod_asset_create_desc, allocator, 76);
    CHECK_OFFSET(mlod_asset_create_desc, logger, 88);
    CHECK_SIZE(mlod_asset_info, 44);
    CHECK_OFFSET(mlod_asset_info, struct_size, 0);
    CHECK_OFFSET(mlod_asset_info, joint_count, 4);
    CHECK_OFFSET(mlod_asset_info, vertex_count, 8);
    CHECK_OFFSET(mlod_asset_info, triangle_count, 12);
    CHECK_OFFSET(mlod_asset_info, clip_count, 16);
    CHECK_OFFSET(mlod_asset_info, max_influences, 20);
    CHECK_OFFSET(mlod_asset_info, material_range_count, 24);
    CHECK_OFFSET(mlod_asset_info, source_vertex_count, 28);
    CHECK_OFFSET(mlod_asset_info, source_triangle_count, 32);
    CHECK_OFFSET(mlod_asset_info, rigid_attachment_count, 36);
    CHECK_OFFSET(mlod_asset_info, flags, 40);
    CHECK_SIZE(mlod_clip_info, 24);
    CHECK_OFFSET(mlod_clip_info, struct_size, 0);
    CHECK_OFFSET(mlod_clip_info, key_count, 4);
    CHECK_OFFSET(mlod_clip_info, name, 8);
    CHECK_OFFSET(mlod_clip_info, duration, 12);
    CHECK_OFFSET(mlod_clip_info, sample_rate, 16);
    CHECK_OFFSET(mlod_clip_info, first_key_time, 20);
    CHECK_SIZE(mlod_skeleton_lod_desc, 24);
    CHECK_OFFSET(mlod_skeleton_lod_desc, struct_size, 0);
    CHECK_OFFSET(mlod_skeleton_lod_desc, allocator, 4);
    CHECK_OFFSET(mlod_skeleton_lod_desc, logger, 16);
    CHECK_SIZE(mlod_motion_lod_desc, 40);
    CHECK_OFFSET(mlod_motion_lod_desc, struct_size, 0);
    CHECK_OFFSET(mlod_motion_lod_desc, clip_index, 4);
    CHECK_OFFSET(mlod_motion_lod_desc, cost, 8);
    CHECK_OFFSET(mlod_motion_lod_desc, point_distance, 12);
    CHECK_OFFSET(mlod_motion_lod_desc, materialized_levels, 16);
    CHECK_OFFSET(mlod_motion_lod_desc, allocator, 20);
    CHECK_OFFSET(mlod_motion_lod_desc, logger, 32);
    CHECK_SIZE(mlod_motion_level_info, 12);
    CHECK_OFFSET(mlod_motion_level_info, struct_size, 0);
    CHECK_OFFSET(mlod_motion_level_info, key_count, 4);
    CHECK_OFFSET(mlod_motion_level_info, tree_level, 8);
    CHECK_SIZE(mlod_mesh_lod_desc, 60);
    CHECK_OFFSET(mlod_mesh_lod_desc, struct_size, 0);
    CHECK_OFFSET(mlod_mesh_lod_desc, cost, 4);
    CHECK_OFFSET(mlod_mesh_lod_desc, eligibility, 8);
    CHECK_OFFSET(mlod_mesh_lod_desc, tau, 12);
    CHECK_OFFSET(mlod_mesh_lod_desc, max_influences, 16);
    CHECK_OFFSET(mlod_mesh_lod_desc, max_normal_change_degrees, 20);
    CHECK_OFFSET(mlod_mesh_lod_desc, max_valence, 24);
    CHECK_OFFSET(mlod_mesh_lod_desc, flags, 28);
    CHECK_OFFSET(mlod_mesh_lod_desc, pose_samples, 32);
    CHECK_OFFSET(mlod_mesh_lod_desc, max_records, 36);
    CHECK_OFFSET(mlod_mesh_lod_desc, allocator, 40);
    CHECK_OFFSET(mlod_mesh_lod_desc, logger, 52);
    CHECK_SIZE(mlod_mesh_lod_info, 24);
    CHECK_OFFSET(mlod_mesh_lod_info, struct_size, 0);
    CHECK_OFFSET(mlod_mesh_lod_info, vertex_count, 4);
    CHECK_OFFSET(mlod_mesh_lod_info, source_vertex_count, 8);
    CHECK_OFFSET(mlod_mesh_lod_info, source_triangle_count, 12);
    CHECK_OFFSET(mlod_mesh_lod_info, record_count, 16);
    CHECK_OFFSET(mlod_mesh_lod_info, min_triangle_count, 20);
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
