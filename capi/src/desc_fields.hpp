// The fields of every versioned struct of mlod.h (those that start with struct_size), in
// order: what readDesc / writeOutput check a caller's struct_size against (a size that ends
// inside a field is refused). Appending a field to mlod.h without listing it here fails to
// compile (the static_assert: the last field must reach the struct's end).
#pragma once
#include <cstddef>

#include "mlod/mlod.h"

namespace mlod::capi {

struct FieldSpan {
    size_t offset;
    size_t end;
};

template <class T>
struct DescFields;  // specialized below: static constexpr FieldSpan list[]

#define MLOD_FIELD(T, f) FieldSpan{offsetof(T, f), offsetof(T, f) + sizeof(T::f)}

template <>
struct DescFields<mlod_limits> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_limits, struct_size),
        MLOD_FIELD(mlod_limits, max_joints),
        MLOD_FIELD(mlod_limits, max_chain_depth),
        MLOD_FIELD(mlod_limits, max_vertices),
        MLOD_FIELD(mlod_limits, max_triangles),
        MLOD_FIELD(mlod_limits, max_clip_keys),
        MLOD_FIELD(mlod_limits, max_clip_seconds),
        MLOD_FIELD(mlod_limits, max_sample_rate),
        MLOD_FIELD(mlod_limits, max_file_bytes)};
};

template <>
struct DescFields<mlod_asset_load_desc> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_asset_load_desc, struct_size),
        MLOD_FIELD(mlod_asset_load_desc, path),
        MLOD_FIELD(mlod_asset_load_desc, resample_rate),
        MLOD_FIELD(mlod_asset_load_desc, allocator),
        MLOD_FIELD(mlod_asset_load_desc, logger),
        MLOD_FIELD(mlod_asset_load_desc, bvh_unit_metres),
        MLOD_FIELD(mlod_asset_load_desc, limits)};
};

template <>
struct DescFields<mlod_asset_create_desc> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_asset_create_desc, struct_size),
        MLOD_FIELD(mlod_asset_create_desc, joint_count),
        MLOD_FIELD(mlod_asset_create_desc, joint_names),
        MLOD_FIELD(mlod_asset_create_desc, joint_parents),
        MLOD_FIELD(mlod_asset_create_desc, bind_pose),
        MLOD_FIELD(mlod_asset_create_desc, inverse_bind_matrices),
        MLOD_FIELD(mlod_asset_create_desc, vertex_count),
        MLOD_FIELD(mlod_asset_create_desc, influences_per_vertex),
        MLOD_FIELD(mlod_asset_create_desc, positions),
        MLOD_FIELD(mlod_asset_create_desc, normals),
        MLOD_FIELD(mlod_asset_create_desc, uv0),
        MLOD_FIELD(mlod_asset_create_desc, joints),
        MLOD_FIELD(mlod_asset_create_desc, weights),
        MLOD_FIELD(mlod_asset_create_desc, indices),
        MLOD_FIELD(mlod_asset_create_desc, index_count),
        MLOD_FIELD(mlod_asset_create_desc, material_range_count),
        MLOD_FIELD(mlod_asset_create_desc, material_ranges),
        MLOD_FIELD(mlod_asset_create_desc, clips),
        MLOD_FIELD(mlod_asset_create_desc, clip_count),
        MLOD_FIELD(mlod_asset_create_desc, allocator),
        MLOD_FIELD(mlod_asset_create_desc, logger)};
};

template <>
struct DescFields<mlod_asset_info> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_asset_info, struct_size),
        MLOD_FIELD(mlod_asset_info, joint_count),
        MLOD_FIELD(mlod_asset_info, vertex_count),
        MLOD_FIELD(mlod_asset_info, triangle_count),
        MLOD_FIELD(mlod_asset_info, clip_count),
        MLOD_FIELD(mlod_asset_info, max_influences),
        MLOD_FIELD(mlod_asset_info, material_range_count),
        MLOD_FIELD(mlod_asset_info, source_vertex_count),
        MLOD_FIELD(mlod_asset_info, source_triangle_count),
        MLOD_FIELD(mlod_asset_info, rigid_attachment_count),
        MLOD_FIELD(mlod_asset_info, flags),
        MLOD_FIELD(mlod_asset_info, unit_metres)};
};

template <>
struct DescFields<mlod_clip_info> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_clip_info, struct_size),
        MLOD_FIELD(mlod_clip_info, key_count),
        MLOD_FIELD(mlod_clip_info, name),
        MLOD_FIELD(mlod_clip_info, duration),
        MLOD_FIELD(mlod_clip_info, sample_rate),
        MLOD_FIELD(mlod_clip_info, first_key_time)};
};

template <>
struct DescFields<mlod_skeleton_lod_desc> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_skeleton_lod_desc, struct_size),
        MLOD_FIELD(mlod_skeleton_lod_desc, allocator),
        MLOD_FIELD(mlod_skeleton_lod_desc, logger),
        MLOD_FIELD(mlod_skeleton_lod_desc, hold),
        MLOD_FIELD(mlod_skeleton_lod_desc, order)};
};

template <>
struct DescFields<mlod_skeleton_level_info> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_skeleton_level_info, struct_size),
        MLOD_FIELD(mlod_skeleton_level_info, kept_count),
        MLOD_FIELD(mlod_skeleton_level_info, threshold),
        MLOD_FIELD(mlod_skeleton_level_info, max_error_m),
        MLOD_FIELD(mlod_skeleton_level_info, rms_error_m)};
};

template <>
struct DescFields<mlod_motion_lod_desc> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_motion_lod_desc, struct_size),
        MLOD_FIELD(mlod_motion_lod_desc, clip_index),
        MLOD_FIELD(mlod_motion_lod_desc, cost),
        MLOD_FIELD(mlod_motion_lod_desc, point_distance),
        MLOD_FIELD(mlod_motion_lod_desc, materialized_levels),
        MLOD_FIELD(mlod_motion_lod_desc, allocator),
        MLOD_FIELD(mlod_motion_lod_desc, logger)};
};

template <>
struct DescFields<mlod_motion_level_info> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_motion_level_info, struct_size),
        MLOD_FIELD(mlod_motion_level_info, key_count),
        MLOD_FIELD(mlod_motion_level_info, tree_level),
        MLOD_FIELD(mlod_motion_level_info, max_error_m),
        MLOD_FIELD(mlod_motion_level_info, rms_error_m)};
};

template <>
struct DescFields<mlod_mesh_lod_desc> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_mesh_lod_desc, struct_size),
        MLOD_FIELD(mlod_mesh_lod_desc, cost),
        MLOD_FIELD(mlod_mesh_lod_desc, eligibility),
        MLOD_FIELD(mlod_mesh_lod_desc, tau),
        MLOD_FIELD(mlod_mesh_lod_desc, max_influences),
        MLOD_FIELD(mlod_mesh_lod_desc, max_normal_change_degrees),
        MLOD_FIELD(mlod_mesh_lod_desc, max_valence),
        MLOD_FIELD(mlod_mesh_lod_desc, flags),
        MLOD_FIELD(mlod_mesh_lod_desc, pose_samples),
        MLOD_FIELD(mlod_mesh_lod_desc, max_records),
        MLOD_FIELD(mlod_mesh_lod_desc, allocator),
        MLOD_FIELD(mlod_mesh_lod_desc, logger),
        MLOD_FIELD(mlod_mesh_lod_desc, shared_level_count)};
};

template <>
struct DescFields<mlod_mesh_lod_info> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_mesh_lod_info, struct_size),
        MLOD_FIELD(mlod_mesh_lod_info, vertex_count),
        MLOD_FIELD(mlod_mesh_lod_info, source_vertex_count),
        MLOD_FIELD(mlod_mesh_lod_info, source_triangle_count),
        MLOD_FIELD(mlod_mesh_lod_info, record_count),
        MLOD_FIELD(mlod_mesh_lod_info, min_triangle_count)};
};

template <>
struct DescFields<mlod_mesh_record_info> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_mesh_record_info, struct_size),
        MLOD_FIELD(mlod_mesh_record_info, removed_triangle_count),
        MLOD_FIELD(mlod_mesh_record_info, added_triangle_count),
        MLOD_FIELD(mlod_mesh_record_info, vertex_first),
        MLOD_FIELD(mlod_mesh_record_info, vertex_count),
        MLOD_FIELD(mlod_mesh_record_info, parent_count),
        MLOD_FIELD(mlod_mesh_record_info, child_count)};
};

template <>
struct DescFields<mlod_mesh_state_level> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_mesh_state_level, struct_size),
        MLOD_FIELD(mlod_mesh_state_level, level),
        MLOD_FIELD(mlod_mesh_state_level, applied_count),
        MLOD_FIELD(mlod_mesh_state_level, progressive),
        MLOD_FIELD(mlod_mesh_state_level, triangle_count),
        MLOD_FIELD(mlod_mesh_state_level, vertex_count)};
};

template <>
struct DescFields<mlod_mesh_view> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_mesh_view, struct_size),
        MLOD_FIELD(mlod_mesh_view, flags),
        MLOD_FIELD(mlod_mesh_view, eye),
        MLOD_FIELD(mlod_mesh_view, planes)};
};

template <>
struct DescFields<mlod_mesh_shared_level> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_mesh_shared_level, struct_size),
        MLOD_FIELD(mlod_mesh_shared_level, triangle_count),
        MLOD_FIELD(mlod_mesh_shared_level, record_level),
        MLOD_FIELD(mlod_mesh_shared_level, max_error_m),
        MLOD_FIELD(mlod_mesh_shared_level, rms_error_m)};
};

template <>
struct DescFields<mlod_character_type_desc> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_character_type_desc, struct_size),
        MLOD_FIELD(mlod_character_type_desc, level_count),
        MLOD_FIELD(mlod_character_type_desc, mesh),
        MLOD_FIELD(mlod_character_type_desc, allocator),
        MLOD_FIELD(mlod_character_type_desc, logger),
        MLOD_FIELD(mlod_character_type_desc, flags)};
};

template <>
struct DescFields<mlod_character_type_info> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_character_type_info, struct_size),
        MLOD_FIELD(mlod_character_type_info, joint_count),
        MLOD_FIELD(mlod_character_type_info, clip_count),
        MLOD_FIELD(mlod_character_type_info, vertex_buffer_size),
        MLOD_FIELD(mlod_character_type_info, max_index_count),
        MLOD_FIELD(mlod_character_type_info, level_count),
        MLOD_FIELD(mlod_character_type_info, flags),
        MLOD_FIELD(mlod_character_type_info, baked_palette_bytes)};
};

template <>
struct DescFields<mlod_character_type_load_desc> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_character_type_load_desc, struct_size),
        MLOD_FIELD(mlod_character_type_load_desc, path),
        MLOD_FIELD(mlod_character_type_load_desc, data),
        MLOD_FIELD(mlod_character_type_load_desc, size),
        MLOD_FIELD(mlod_character_type_load_desc, allocator),
        MLOD_FIELD(mlod_character_type_load_desc, logger),
        MLOD_FIELD(mlod_character_type_load_desc, limits)};
};

template <>
struct DescFields<mlod_level_error> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_level_error, struct_size),
        MLOD_FIELD(mlod_level_error, max_error_m),
        MLOD_FIELD(mlod_level_error, rms_error_m),
        MLOD_FIELD(mlod_level_error, baked_max_error_m),
        MLOD_FIELD(mlod_level_error, baked_rms_error_m),
        MLOD_FIELD(mlod_level_error, baked_bytes)};
};

template <>
struct DescFields<mlod_context_desc> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_context_desc, struct_size),
        MLOD_FIELD(mlod_context_desc, max_characters),
        MLOD_FIELD(mlod_context_desc, mesh_mode),
        MLOD_FIELD(mlod_context_desc, metric),
        MLOD_FIELD(mlod_context_desc, range_near),
        MLOD_FIELD(mlod_context_desc, range_far),
        MLOD_FIELD(mlod_context_desc, level_count),
        MLOD_FIELD(mlod_context_desc, hysteresis),
        MLOD_FIELD(mlod_context_desc, full_detail_layers),
        MLOD_FIELD(mlod_context_desc, flags),
        MLOD_FIELD(mlod_context_desc, isa),
        MLOD_FIELD(mlod_context_desc, max_update_interval),
        MLOD_FIELD(mlod_context_desc, mesh),
        MLOD_FIELD(mlod_context_desc, allocator),
        MLOD_FIELD(mlod_context_desc, logger),
        MLOD_FIELD(mlod_context_desc, pixel_tolerance)};
};

template <>
struct DescFields<mlod_context_info> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_context_info, struct_size),
        MLOD_FIELD(mlod_context_info, max_characters),
        MLOD_FIELD(mlod_context_info, live_characters),
        MLOD_FIELD(mlod_context_info, joint_count),
        MLOD_FIELD(mlod_context_info, vertex_buffer_size),
        MLOD_FIELD(mlod_context_info, max_index_count),
        MLOD_FIELD(mlod_context_info, scratch_size),
        MLOD_FIELD(mlod_context_info, level_count),
        MLOD_FIELD(mlod_context_info, state_bytes_per_character),
        MLOD_FIELD(mlod_context_info, palette_bytes_per_character),
        MLOD_FIELD(mlod_context_info, isa),
        MLOD_FIELD(mlod_context_info, type_count)};
};

template <>
struct DescFields<mlod_character_desc> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_character_desc, struct_size),
        MLOD_FIELD(mlod_character_desc, clip),
        MLOD_FIELD(mlod_character_desc, time),
        MLOD_FIELD(mlod_character_desc, speed),
        MLOD_FIELD(mlod_character_desc, position),
        MLOD_FIELD(mlod_character_desc, yaw),
        MLOD_FIELD(mlod_character_desc, radius),
        MLOD_FIELD(mlod_character_desc, lod_bias),
        MLOD_FIELD(mlod_character_desc, flags),
        MLOD_FIELD(mlod_character_desc, type)};
};

template <>
struct DescFields<mlod_frame_desc> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_frame_desc, struct_size),
        MLOD_FIELD(mlod_frame_desc, eye),
        MLOD_FIELD(mlod_frame_desc, dt),
        MLOD_FIELD(mlod_frame_desc, vertical_fov),
        MLOD_FIELD(mlod_frame_desc, viewport_height),
        MLOD_FIELD(mlod_frame_desc, budget),
        MLOD_FIELD(mlod_frame_desc, reserved),
        MLOD_FIELD(mlod_frame_desc, budget_limit),
        MLOD_FIELD(mlod_frame_desc, forward),
        MLOD_FIELD(mlod_frame_desc, viewport_width)};
};

template <>
struct DescFields<mlod_character_lod> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_character_lod, struct_size),
        MLOD_FIELD(mlod_character_lod, level),
        MLOD_FIELD(mlod_character_lod, alpha),
        MLOD_FIELD(mlod_character_lod, kept_joints),
        MLOD_FIELD(mlod_character_lod, triangles),
        MLOD_FIELD(mlod_character_lod, vertices),
        MLOD_FIELD(mlod_character_lod, motion_keys),
        MLOD_FIELD(mlod_character_lod, mesh_records),
        MLOD_FIELD(mlod_character_lod, update_interval),
        MLOD_FIELD(mlod_character_lod, updated),
        MLOD_FIELD(mlod_character_lod, error_px),
        MLOD_FIELD(mlod_character_lod, baked)};
};

template <>
struct DescFields<mlod_frame_stats> {
    static constexpr FieldSpan list[] = {
        MLOD_FIELD(mlod_frame_stats, struct_size),
        MLOD_FIELD(mlod_frame_stats, characters),
        MLOD_FIELD(mlod_frame_stats, updated),
        MLOD_FIELD(mlod_frame_stats, reserved),
        MLOD_FIELD(mlod_frame_stats, joints),
        MLOD_FIELD(mlod_frame_stats, full_joints),
        MLOD_FIELD(mlod_frame_stats, triangles),
        MLOD_FIELD(mlod_frame_stats, full_triangles),
        MLOD_FIELD(mlod_frame_stats, vertices),
        MLOD_FIELD(mlod_frame_stats, full_vertices),
        MLOD_FIELD(mlod_frame_stats, budget_feasible),
        MLOD_FIELD(mlod_frame_stats, budget_demoted),
        MLOD_FIELD(mlod_frame_stats, max_error_px),
        MLOD_FIELD(mlod_frame_stats, mean_error_px)};
};

#undef MLOD_FIELD

// The last field reaches the end of the struct (only alignment padding after it).
template <class T>
constexpr bool fieldsCoverStruct() {
    constexpr size_t n = sizeof(DescFields<T>::list) / sizeof(FieldSpan);
    constexpr size_t end = DescFields<T>::list[n - 1].end;
    return (end + alignof(T) - 1) / alignof(T) * alignof(T) == sizeof(T);
}

static_assert(fieldsCoverStruct<mlod_limits>(), "mlod_limits: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_character_type_load_desc>(),
              "mlod_character_type_load_desc: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_asset_load_desc>(), "mlod_asset_load_desc: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_asset_create_desc>(), "mlod_asset_create_desc: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_asset_info>(), "mlod_asset_info: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_clip_info>(), "mlod_clip_info: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_skeleton_lod_desc>(), "mlod_skeleton_lod_desc: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_skeleton_level_info>(), "mlod_skeleton_level_info: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_motion_lod_desc>(), "mlod_motion_lod_desc: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_motion_level_info>(), "mlod_motion_level_info: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_mesh_lod_desc>(), "mlod_mesh_lod_desc: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_mesh_lod_info>(), "mlod_mesh_lod_info: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_mesh_record_info>(), "mlod_mesh_record_info: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_mesh_state_level>(), "mlod_mesh_state_level: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_mesh_view>(), "mlod_mesh_view: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_mesh_shared_level>(), "mlod_mesh_shared_level: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_character_type_desc>(), "mlod_character_type_desc: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_character_type_info>(), "mlod_character_type_info: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_level_error>(), "mlod_level_error: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_context_desc>(), "mlod_context_desc: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_context_info>(), "mlod_context_info: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_character_desc>(), "mlod_character_desc: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_frame_desc>(), "mlod_frame_desc: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_character_lod>(), "mlod_character_lod: a field is missing from DescFields");
static_assert(fieldsCoverStruct<mlod_frame_stats>(), "mlod_frame_stats: a field is missing from DescFields");

}  // namespace mlod::capi
