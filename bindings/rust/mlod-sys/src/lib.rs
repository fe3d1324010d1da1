//! Raw declarations of mlod.h, by hand: constants, `#[repr(C)]` structs and the functions.
//! Every struct is declared once through `c_struct!`, which also records its field offsets
//! (`Layout`), so the tests compare them with the library's (tests/abi/print_layout.c) and
//! an appended field is one line here. Safe wrappers: the `mlod` crate.
#![allow(non_camel_case_types)]

use std::mem::MaybeUninit;
use std::os::raw::{c_char, c_void};

pub type mlod_result = i32;
pub type mlod_character_id = u64;

pub const MLOD_VERSION_MAJOR: u32 = 0;
pub const MLOD_VERSION_MINOR: u32 = 1;
pub const MLOD_VERSION_PATCH: u32 = 0;
pub const MLOD_HEADER_VERSION: u32 = (MLOD_VERSION_MAJOR << 22) | (MLOD_VERSION_MINOR << 12) | MLOD_VERSION_PATCH;

pub const MLOD_OK: mlod_result = 0;
pub const MLOD_ERROR_INVALID_ARGUMENT: mlod_result = -1;
pub const MLOD_ERROR_INVALID_HANDLE: mlod_result = -2;
pub const MLOD_ERROR_OUT_OF_MEMORY: mlod_result = -3;
pub const MLOD_ERROR_VERSION_MISMATCH: mlod_result = -4;
pub const MLOD_ERROR_FILE_NOT_FOUND: mlod_result = -5;
pub const MLOD_ERROR_IO: mlod_result = -6;
pub const MLOD_ERROR_INVALID_FORMAT: mlod_result = -7;
pub const MLOD_ERROR_INVALID_DATA: mlod_result = -8;
pub const MLOD_ERROR_UNSUPPORTED: mlod_result = -9;
pub const MLOD_ERROR_NOT_FOUND: mlod_result = -10;
pub const MLOD_ERROR_LIMIT_EXCEEDED: mlod_result = -11;
pub const MLOD_ERROR_CALL_ORDER: mlod_result = -12;
pub const MLOD_ERROR_INTERNAL: mlod_result = -100;

pub const MLOD_LOG_ERROR: i32 = 0;
pub const MLOD_LOG_WARNING: i32 = 1;
pub const MLOD_LOG_INFO: i32 = 2;

pub const MLOD_LAYER_SKELETON: u32 = 0;
pub const MLOD_LAYER_MESH: u32 = 1;
pub const MLOD_LAYER_MOTION: u32 = 2;
pub const MLOD_LAYER_COUNT: usize = 3;
pub const MLOD_CROWD_MESH_SHARED_LEVELS: u32 = 0;
pub const MLOD_CROWD_MESH_INCREMENTAL: u32 = 1;
pub const MLOD_LOD_DEFAULT: u32 = 0; // MLOD_LOD_SCREEN_ERROR
pub const MLOD_LOD_SCREEN_SIZE: u32 = 1;
pub const MLOD_LOD_SCREEN_ERROR: u32 = 2;
pub const MLOD_LOD_DISTANCE: u32 = 3; // was 0 in 0.1.0 headers
pub const MLOD_BUDGET_NONE: u32 = 0;
pub const MLOD_BUDGET_JOINTS: u32 = 1;
pub const MLOD_BUDGET_TRIANGLES: u32 = 2;
pub const MLOD_BUDGET_SKINNED_VERTICES: u32 = 3;
pub const MLOD_CHARACTER_CLAMP: u32 = 0x1;
pub const MLOD_CHARACTER_PAUSED: u32 = 0x2;
pub const MLOD_CHARACTER_VIEW_DEPENDENT: u32 = 0x4;
pub const MLOD_ALL_CLIPS: i32 = -1;
pub const MLOD_SAMPLE_LOOP: u32 = 0x1;
pub const MLOD_SAMPLE_CLAMP: u32 = 0x2;
pub const MLOD_SAMPLE_NLERP: u32 = 0x4;
pub const MLOD_SKIN_UNIT_NORMALS: u32 = 0x8;
pub const MLOD_HOLD_EXTRAPOLATED: u32 = 0x10;
pub const MLOD_UNBAKED_POSES: u32 = 0x20;
pub const MLOD_TYPE_COMPACT_SKINNING: u32 = 0x1;
pub const MLOD_TYPE_NO_BAKED_PALETTES: u32 = 0x2;
pub const MLOD_SKELETON_HOLD_CLIP_MEAN: u32 = 0;
pub const MLOD_SKELETON_HOLD_BIND: u32 = 1;
pub const MLOD_SKELETON_HOLD_FIT: u32 = 2;
pub const MLOD_SKELETON_HOLD_CURVE: u32 = 3;
pub const MLOD_SKELETON_ORDER_MEASURED: u32 = 0;
pub const MLOD_SKELETON_ORDER_ENERGY: u32 = 1;

pub type mlod_log_fn = Option<unsafe extern "C" fn(level: i32, message: *const c_char, user_data: *mut c_void)>;
pub type mlod_alloc_fn = Option<unsafe extern "C" fn(size: usize, alignment: usize, user_data: *mut c_void) -> *mut c_void>;
pub type mlod_free_fn = Option<unsafe extern "C" fn(ptr: *mut c_void, size: usize, user_data: *mut c_void)>;

/// Field offsets of a struct as Rust lays it out, and its C name.
pub trait Layout: Sized {
    const C_NAME: &'static str;
    fn field_offsets() -> Vec<(&'static str, usize)>;
}

/// A struct whose first field is struct_size: `init()` is MLOD_INIT.
pub trait Sized32: Sized {
    fn init() -> Self;
}

macro_rules! c_struct {
    (@layout $name:ident, $cname:literal, $($field:ident),*) => {
        impl Layout for $name {
            const C_NAME: &'static str = $cname;
            fn field_offsets() -> Vec<(&'static str, usize)> {
                let value = MaybeUninit::<$name>::uninit();
                let base = value.as_ptr() as usize;
                // addr_of! takes a field's address without reading (or creating a reference to) it
                vec![$((stringify!($field), unsafe { std::ptr::addr_of!((*value.as_ptr()).$field) } as usize - base)),*]
            }
        }
    };
    (desc $name:ident = $cname:literal { $($field:ident : $ty:ty),* $(,)? }) => {
        #[repr(C)]
        #[derive(Clone, Copy, Debug)]
        pub struct $name { pub struct_size: u32, $(pub $field: $ty),* }
        c_struct!(@layout $name, $cname, struct_size $(, $field)*);
        impl Sized32 for $name {
            fn init() -> Self {
                // every field is an integer, a float, a raw pointer or an Option<fn>: zero is valid
                let mut value: Self = unsafe { std::mem::zeroed() };
                value.struct_size = std::mem::size_of::<Self>() as u32;
                value
            }
        }
    };
    (plain $name:ident = $cname:literal { $($field:ident : $ty:ty),* $(,)? }) => {
        #[repr(C)]
        #[derive(Clone, Copy, Debug)]
        pub struct $name { $(pub $field: $ty),* }
        c_struct!(@layout $name, $cname $(, $field)*);
        impl Default for $name {
            fn default() -> Self {
                unsafe { std::mem::zeroed() }
            }
        }
    };
}

type L3f = [f32; MLOD_LAYER_COUNT];
type L3u = [u32; MLOD_LAYER_COUNT];

c_struct!(plain mlod_allocator = "mlod_allocator" { alloc: mlod_alloc_fn, free: mlod_free_fn, user_data: *mut c_void });
c_struct!(plain mlod_logger = "mlod_logger" { log: mlod_log_fn, user_data: *mut c_void });
c_struct!(desc mlod_limits = "mlod_limits" {
    max_joints: u32, max_chain_depth: u32, max_vertices: u32, max_triangles: u32, max_clip_keys: u32,
    max_clip_seconds: f32, max_sample_rate: f32, max_file_bytes: u64 });
c_struct!(desc mlod_asset_load_desc = "mlod_asset_load_desc" {
    path: *const c_char, resample_rate: f32, allocator: mlod_allocator, logger: mlod_logger, bvh_unit_metres: f32,
    limits: *const mlod_limits });
c_struct!(plain mlod_material_range = "mlod_material_range" { first_triangle: u32, triangle_count: u32, material: i32 });
c_struct!(plain mlod_clip_data = "mlod_clip_data" {
    name: *const c_char, key_count: u32, sample_rate: f32, first_key_time: f32, duration: f32, keys: *const f32 });
c_struct!(desc mlod_asset_create_desc = "mlod_asset_create_desc" {
    joint_count: u32, joint_names: *const *const c_char, joint_parents: *const i32, bind_pose: *const f32,
    inverse_bind_matrices: *const f32, vertex_count: u32, influences_per_vertex: u32, positions: *const f32,
    normals: *const f32, uv0: *const f32, joints: *const u16, weights: *const f32, indices: *const u32,
    index_count: u32, material_range_count: u32, material_ranges: *const mlod_material_range,
    clips: *const mlod_clip_data, clip_count: u32, allocator: mlod_allocator, logger: mlod_logger });
c_struct!(desc mlod_asset_info = "mlod_asset_info" {
    joint_count: u32, vertex_count: u32, triangle_count: u32, clip_count: u32, max_influences: u32,
    material_range_count: u32, source_vertex_count: u32, source_triangle_count: u32, rigid_attachment_count: u32,
    flags: u32, unit_metres: f32 });
c_struct!(desc mlod_clip_info = "mlod_clip_info" {
    key_count: u32, name: *const c_char, duration: f32, sample_rate: f32, first_key_time: f32 });
c_struct!(desc mlod_skeleton_lod_desc = "mlod_skeleton_lod_desc" {
    allocator: mlod_allocator, logger: mlod_logger, hold: u32, order: u32 });
c_struct!(desc mlod_skeleton_level_info = "mlod_skeleton_level_info" {
    kept_count: u32, threshold: f32, max_error_m: f32, rms_error_m: f32 });
c_struct!(desc mlod_motion_lod_desc = "mlod_motion_lod_desc" {
    clip_index: u32, cost: u32, point_distance: f32, materialized_levels: u32, allocator: mlod_allocator,
    logger: mlod_logger });
c_struct!(desc mlod_motion_level_info = "mlod_motion_level_info" {
    key_count: u32, tree_level: u32, max_error_m: f32, rms_error_m: f32 });
c_struct!(desc mlod_level_error = "mlod_level_error" {
    max_error_m: f32, rms_error_m: f32, baked_max_error_m: f32, baked_rms_error_m: f32, baked_bytes: u32 });
c_struct!(desc mlod_mesh_lod_desc = "mlod_mesh_lod_desc" {
    cost: u32, eligibility: u32, tau: f32, max_influences: u32, max_normal_change_degrees: f32, max_valence: u32,
    flags: u32, pose_samples: u32, max_records: u32, allocator: mlod_allocator, logger: mlod_logger,
    shared_level_count: u32 });
c_struct!(desc mlod_mesh_lod_info = "mlod_mesh_lod_info" {
    vertex_count: u32, source_vertex_count: u32, source_triangle_count: u32, record_count: u32,
    min_triangle_count: u32 });
c_struct!(desc mlod_mesh_record_info = "mlod_mesh_record_info" {
    removed_triangle_count: u32, added_triangle_count: u32, vertex_first: u32, vertex_count: u32, parent_count: u32,
    child_count: u32 });
c_struct!(desc mlod_mesh_state_level = "mlod_mesh_state_level" {
    level: u32, applied_count: u32, progressive: u32, triangle_count: u32, vertex_count: u32 });
c_struct!(desc mlod_mesh_view = "mlod_mesh_view" { flags: u32, eye: [f32; 3], planes: [f32; 24] });
c_struct!(desc mlod_mesh_shared_level = "mlod_mesh_shared_level" {
    triangle_count: u32, record_level: u32, max_error_m: f32, rms_error_m: f32 });
c_struct!(desc mlod_character_type_desc = "mlod_character_type_desc" {
    level_count: L3u, mesh: *const mlod_mesh_lod_desc, allocator: mlod_allocator, logger: mlod_logger, flags: u32 });
c_struct!(desc mlod_character_type_info = "mlod_character_type_info" {
    joint_count: u32, clip_count: u32, vertex_buffer_size: u32, max_index_count: u32, level_count: L3u, flags: u32,
    baked_palette_bytes: u32 });
c_struct!(desc mlod_character_type_load_desc = "mlod_character_type_load_desc" {
    path: *const c_char, data: *const c_void, size: usize, allocator: mlod_allocator, logger: mlod_logger,
    limits: *const mlod_limits });
c_struct!(desc mlod_context_desc = "mlod_context_desc" {
    max_characters: u32, mesh_mode: u32, metric: u32, range_near: L3f, range_far: L3f, level_count: L3u,
    hysteresis: f32, full_detail_layers: u32, flags: u32, isa: u32, max_update_interval: u32,
    mesh: *const mlod_mesh_lod_desc, allocator: mlod_allocator, logger: mlod_logger, pixel_tolerance: f32 });
c_struct!(desc mlod_context_info = "mlod_context_info" {
    max_characters: u32, live_characters: u32, joint_count: u32, vertex_buffer_size: u32, max_index_count: u32,
    scratch_size: u32, level_count: L3u, state_bytes_per_character: u32, palette_bytes_per_character: u32,
    isa: u32, type_count: u32 });
c_struct!(desc mlod_character_desc = "mlod_character_desc" {
    clip: u32, time: f32, speed: f32, position: [f32; 3], yaw: f32, radius: f32, lod_bias: f32, flags: u32,
    r#type: u32 });
c_struct!(desc mlod_frame_desc = "mlod_frame_desc" {
    eye: [f32; 3], dt: f32, vertical_fov: f32, viewport_height: f32, budget: u32, reserved: [u32; 2],
    budget_limit: u64, forward: [f32; 3], viewport_width: f32 });
c_struct!(desc mlod_character_lod = "mlod_character_lod" {
    level: L3u, alpha: L3f, kept_joints: u32, triangles: u32, vertices: u32, motion_keys: u32, mesh_records: u32,
    update_interval: u32, updated: u32, error_px: f32, baked: u32 });
c_struct!(desc mlod_frame_stats = "mlod_frame_stats" {
    characters: u32, updated: u32, reserved: u32, joints: u64, full_joints: u64, triangles: u64,
    full_triangles: u64, vertices: u64, full_vertices: u64, budget_feasible: u32, budget_demoted: u32,
    max_error_px: f32, mean_error_px: f32 });

/// (C name, size, field offsets) of every struct declared above, for the layout test.
pub fn layouts() -> Vec<(&'static str, usize, Vec<(&'static str, usize)>)> {
    fn one<T: Layout>() -> (&'static str, usize, Vec<(&'static str, usize)>) {
        (T::C_NAME, std::mem::size_of::<T>(), T::field_offsets())
    }
    vec![
        one::<mlod_allocator>(), one::<mlod_logger>(), one::<mlod_limits>(), one::<mlod_asset_load_desc>(), one::<mlod_material_range>(),
        one::<mlod_clip_data>(), one::<mlod_asset_create_desc>(), one::<mlod_asset_info>(), one::<mlod_clip_info>(),
        one::<mlod_skeleton_lod_desc>(), one::<mlod_skeleton_level_info>(), one::<mlod_motion_lod_desc>(), one::<mlod_motion_level_info>(), one::<mlod_level_error>(),
        one::<mlod_mesh_lod_desc>(), one::<mlod_mesh_lod_info>(), one::<mlod_mesh_record_info>(),
        one::<mlod_mesh_state_level>(), one::<mlod_mesh_view>(), one::<mlod_mesh_shared_level>(),
        one::<mlod_character_type_desc>(), one::<mlod_character_type_info>(), one::<mlod_character_type_load_desc>(),
        one::<mlod_context_desc>(), one::<mlod_context_info>(), one::<mlod_character_desc>(),
        one::<mlod_frame_desc>(), one::<mlod_character_lod>(), one::<mlod_frame_stats>(),
    ]
}

/// Opaque handles.
#[repr(C)]
pub struct mlod_asset {
    _private: [u8; 0],
}
#[repr(C)]
pub struct mlod_character_type {
    _private: [u8; 0],
}
#[repr(C)]
pub struct mlod_context {
    _private: [u8; 0],
}
#[repr(C)]
pub struct mlod_skeleton_lod {
    _private: [u8; 0],
}
#[repr(C)]
pub struct mlod_reduced_skeleton {
    _private: [u8; 0],
}
#[repr(C)]
pub struct mlod_motion_lod {
    _private: [u8; 0],
}
#[repr(C)]
pub struct mlod_mesh_lod {
    _private: [u8; 0],
}
#[repr(C)]
pub struct mlod_mesh_state {
    _private: [u8; 0],
}

extern "C" {
    pub fn mlod_get_version() -> u32;
    pub fn mlod_result_string(result: mlod_result) -> *const c_char;

    pub fn mlod_asset_load(desc: *const mlod_asset_load_desc, header_version: u32, out: *mut *mut mlod_asset)
        -> mlod_result;
    pub fn mlod_asset_create(desc: *const mlod_asset_create_desc, header_version: u32, out: *mut *mut mlod_asset)
        -> mlod_result;
    pub fn mlod_asset_destroy(asset: *mut mlod_asset) -> mlod_result;
    pub fn mlod_asset_get_info(asset: *const mlod_asset, out: *mut mlod_asset_info) -> mlod_result;
    pub fn mlod_asset_get_joint_name(asset: *const mlod_asset, joint: u32, out: *mut *const c_char) -> mlod_result;
    pub fn mlod_asset_find_joint(asset: *const mlod_asset, name: *const c_char, out: *mut u32) -> mlod_result;
    pub fn mlod_asset_get_joint_parents(asset: *const mlod_asset, out: *mut i32, capacity: u32) -> mlod_result;
    pub fn mlod_asset_get_bind_pose(asset: *const mlod_asset, out: *mut f32, capacity: u32) -> mlod_result;
    pub fn mlod_asset_get_inverse_bind_matrices(asset: *const mlod_asset, out: *mut f32, capacity: u32)
        -> mlod_result;
    pub fn mlod_asset_get_mesh_positions(asset: *const mlod_asset, out: *mut f32, capacity: u32) -> mlod_result;
    pub fn mlod_asset_get_mesh_normals(asset: *const mlod_asset, out: *mut f32, capacity: u32) -> mlod_result;
    pub fn mlod_asset_get_mesh_uv0(asset: *const mlod_asset, out: *mut f32, capacity: u32) -> mlod_result;
    pub fn mlod_asset_get_mesh_joints(asset: *const mlod_asset, influences: u32, out: *mut u16, capacity: u32)
        -> mlod_result;
    pub fn mlod_asset_get_mesh_weights(asset: *const mlod_asset, influences: u32, out: *mut f32, capacity: u32)
        -> mlod_result;
    pub fn mlod_asset_get_mesh_indices(asset: *const mlod_asset, out: *mut u32, capacity: u32) -> mlod_result;
    pub fn mlod_asset_get_mesh_material_ranges(asset: *const mlod_asset, out: *mut mlod_material_range,
                                               capacity: u32) -> mlod_result;
    pub fn mlod_asset_get_clip_info(asset: *const mlod_asset, clip: u32, out: *mut mlod_clip_info) -> mlod_result;
    pub fn mlod_asset_find_clip(asset: *const mlod_asset, name: *const c_char, out: *mut u32) -> mlod_result;
    pub fn mlod_asset_get_clip_keys(asset: *const mlod_asset, clip: u32, out: *mut f32, key_capacity: u32)
        -> mlod_result;

    pub fn mlod_skeleton_lod_create(asset: *const mlod_asset, desc: *const mlod_skeleton_lod_desc,
                                    header_version: u32, out: *mut *mut mlod_skeleton_lod) -> mlod_result;
    pub fn mlod_skeleton_lod_destroy(lod: *mut mlod_skeleton_lod) -> mlod_result;
    pub fn mlod_skeleton_lod_get_labels(lod: *const mlod_skeleton_lod, out: *mut u32, capacity: u32) -> mlod_result;
    pub fn mlod_skeleton_lod_get_energies(lod: *const mlod_skeleton_lod, clip: i32, out: *mut f32, capacity: u32)
        -> mlod_result;
    pub fn mlod_skeleton_lod_get_level_count(lod: *const mlod_skeleton_lod, clip: i32, out: *mut u32) -> mlod_result;
    pub fn mlod_skeleton_lod_get_level_info(lod: *const mlod_skeleton_lod, clip: i32, level: u32,
                                            out: *mut mlod_skeleton_level_info) -> mlod_result;
    pub fn mlod_reduced_skeleton_create(lod: *const mlod_skeleton_lod, header_version: u32,
                                        out: *mut *mut mlod_reduced_skeleton) -> mlod_result;
    pub fn mlod_reduced_skeleton_destroy(reduced: *mut mlod_reduced_skeleton) -> mlod_result;
    pub fn mlod_reduced_skeleton_extract(reduced: *mut mlod_reduced_skeleton, clip: i32, threshold: f32)
        -> mlod_result;
    pub fn mlod_reduced_skeleton_get_joints(reduced: *const mlod_reduced_skeleton, capacity: u32,
                                            out_kept_joints: *mut u16, out_kept_parents: *mut i32,
                                            out_remap: *mut u16, out_kept_count: *mut u32, out_level: *mut u32)
        -> mlod_result;
    pub fn mlod_reduced_skeleton_evaluate_palette(reduced: *mut mlod_reduced_skeleton, clip: u32, time: f32,
                                                  flags: u32, out: *mut f32, capacity: u32) -> mlod_result;

    pub fn mlod_motion_lod_create(asset: *const mlod_asset, desc: *const mlod_motion_lod_desc, header_version: u32,
                                  out: *mut *mut mlod_motion_lod) -> mlod_result;
    pub fn mlod_motion_lod_destroy(lod: *mut mlod_motion_lod) -> mlod_result;
    pub fn mlod_motion_lod_get_level_count(lod: *const mlod_motion_lod, out: *mut u32) -> mlod_result;
    pub fn mlod_motion_lod_get_level_info(lod: *const mlod_motion_lod, level: u32, out: *mut mlod_motion_level_info)
        -> mlod_result;
    pub fn mlod_motion_lod_level_for_alpha(lod: *const mlod_motion_lod, alpha: f32, out: *mut u32) -> mlod_result;
    pub fn mlod_motion_lod_sample(lod: *const mlod_motion_lod, level: u32, time: f32, flags: u32,
                                  inout_cursor: *mut u32, out: *mut f32, capacity: u32) -> mlod_result;

    pub fn mlod_mesh_lod_create(asset: *const mlod_asset, desc: *const mlod_mesh_lod_desc, header_version: u32,
                                out: *mut *mut mlod_mesh_lod) -> mlod_result;
    pub fn mlod_mesh_lod_destroy(lod: *mut mlod_mesh_lod) -> mlod_result;
    pub fn mlod_mesh_lod_get_info(lod: *const mlod_mesh_lod, out: *mut mlod_mesh_lod_info) -> mlod_result;
    pub fn mlod_mesh_lod_get_positions(lod: *const mlod_mesh_lod, out: *mut f32, capacity: u32) -> mlod_result;
    pub fn mlod_mesh_lod_get_normals(lod: *const mlod_mesh_lod, out: *mut f32, capacity: u32) -> mlod_result;
    pub fn mlod_mesh_lod_get_uv0(lod: *const mlod_mesh_lod, out: *mut f32, capacity: u32) -> mlod_result;
    pub fn mlod_mesh_lod_get_joints(lod: *const mlod_mesh_lod, influences: u32, out: *mut u16, capacity: u32)
        -> mlod_result;
    pub fn mlod_mesh_lod_get_weights(lod: *const mlod_mesh_lod, influences: u32, out: *mut f32, capacity: u32)
        -> mlod_result;
    pub fn mlod_mesh_state_create(lod: *const mlod_mesh_lod, header_version: u32, out: *mut *mut mlod_mesh_state)
        -> mlod_result;
    pub fn mlod_mesh_state_destroy(state: *mut mlod_mesh_state) -> mlod_result;
    pub fn mlod_mesh_state_set_triangle_ratio(state: *mut mlod_mesh_state, ratio: f32) -> mlod_result;
    pub fn mlod_mesh_state_set_triangle_count(state: *mut mlod_mesh_state, count: u32) -> mlod_result;
    pub fn mlod_mesh_state_get_triangle_count(state: *const mlod_mesh_state, out: *mut u32) -> mlod_result;
    pub fn mlod_mesh_state_write_indices(state: *const mlod_mesh_state, out: *mut c_void, index_size: u32,
                                         capacity: u32, out_count: *mut u32) -> mlod_result;
    pub fn mlod_mesh_state_get_active_vertices(state: *const mlod_mesh_state, out: *mut u32, capacity: u32,
                                               out_count: *mut u32) -> mlod_result;
    pub fn mlod_mesh_lod_get_record(lod: *const mlod_mesh_lod, record: u32, out: *mut mlod_mesh_record_info)
        -> mlod_result;
    pub fn mlod_mesh_lod_get_record_dependencies(lod: *const mlod_mesh_lod, record: u32, out_parents: *mut u32,
                                                 parent_capacity: u32, out_children: *mut u32,
                                                 child_capacity: u32) -> mlod_result;
    pub fn mlod_mesh_state_apply_record(state: *mut mlod_mesh_state, record: u32) -> mlod_result;
    pub fn mlod_mesh_state_undo_record(state: *mut mlod_mesh_state, record: u32) -> mlod_result;
    pub fn mlod_mesh_state_get_record_status(state: *const mlod_mesh_state, record: u32, out: *mut u32)
        -> mlod_result;
    pub fn mlod_mesh_state_set_level(state: *mut mlod_mesh_state, level: u32) -> mlod_result;
    pub fn mlod_mesh_state_get_level(state: *const mlod_mesh_state, out: *mut mlod_mesh_state_level) -> mlod_result;
    pub fn mlod_mesh_state_set_view_dependent(state: *mut mlod_mesh_state, triangle_count: u32,
                                              view: *const mlod_mesh_view) -> mlod_result;
    pub fn mlod_mesh_lod_get_shared_level_count(lod: *const mlod_mesh_lod, out: *mut u32) -> mlod_result;
    pub fn mlod_mesh_lod_get_shared_level(lod: *const mlod_mesh_lod, level: u32, out: *mut mlod_mesh_shared_level)
        -> mlod_result;
    pub fn mlod_mesh_lod_get_shared_level_ranges(lod: *const mlod_mesh_lod, level: u32,
                                                 out: *mut mlod_material_range, capacity: u32, out_count: *mut u32)
        -> mlod_result;
    pub fn mlod_mesh_lod_write_shared_level_indices(lod: *const mlod_mesh_lod, level: u32, out: *mut c_void,
                                                    index_size: u32, capacity: u32, out_count: *mut u32)
        -> mlod_result;
    pub fn mlod_mesh_lod_shared_level_for_ratio(lod: *const mlod_mesh_lod, ratio: f32, out: *mut u32) -> mlod_result;

    pub fn mlod_character_type_create(asset: *const mlod_asset, desc: *const mlod_character_type_desc,
                                      header_version: u32, out: *mut *mut mlod_character_type) -> mlod_result;
    pub fn mlod_character_type_destroy(kind: *mut mlod_character_type) -> mlod_result;
    pub fn mlod_character_type_get_info(kind: *const mlod_character_type, out: *mut mlod_character_type_info)
        -> mlod_result;
    pub fn mlod_character_type_get_vertex_buffer(kind: *const mlod_character_type, out_positions: *mut f32,
                                                 out_normals: *mut f32, out_uv0: *mut f32, out_joints: *mut u16,
                                                 out_weights: *mut f32, vertex_capacity: u32) -> mlod_result;
    pub fn mlod_character_type_get_level_error(kind: *const mlod_character_type, layer: u32, clip: u32, level: u32,
                                               out: *mut mlod_level_error) -> mlod_result;
    pub fn mlod_character_type_load(desc: *const mlod_character_type_load_desc, header_version: u32,
                                    out: *mut *mut mlod_character_type) -> mlod_result;
    pub fn mlod_character_type_save(kind: *const mlod_character_type, path: *const c_char) -> mlod_result;
    pub fn mlod_character_type_save_to_memory(kind: *const mlod_character_type, out_data: *mut c_void,
                                              capacity: usize, out_size: *mut usize) -> mlod_result;
    pub fn mlod_context_create_for_types(types: *const *const mlod_character_type, type_count: u32,
                                         desc: *const mlod_context_desc, header_version: u32,
                                         out: *mut *mut mlod_context) -> mlod_result;
    /// Deprecated: mlod_character_type_create, then mlod_context_create_for_types.
    pub fn mlod_context_create(asset: *const mlod_asset, desc: *const mlod_context_desc, header_version: u32,
                               out: *mut *mut mlod_context) -> mlod_result;
    pub fn mlod_context_destroy(context: *mut mlod_context) -> mlod_result;
    pub fn mlod_context_get_info(context: *const mlod_context, out: *mut mlod_context_info) -> mlod_result;
    pub fn mlod_character_create(context: *mut mlod_context, desc: *const mlod_character_desc,
                                 out: *mut mlod_character_id) -> mlod_result;
    pub fn mlod_character_destroy(context: *mut mlod_context, id: mlod_character_id) -> mlod_result;
    pub fn mlod_character_get(context: *const mlod_context, id: mlod_character_id, out: *mut mlod_character_desc)
        -> mlod_result;
    pub fn mlod_character_set(context: *mut mlod_context, id: mlod_character_id, desc: *const mlod_character_desc)
        -> mlod_result;
    pub fn mlod_context_begin_frame(context: *mut mlod_context, desc: *const mlod_frame_desc) -> mlod_result;
    pub fn mlod_context_update_range(context: *mut mlod_context, first: u32, count: u32, scratch: *mut c_void,
                                     scratch_size: u32) -> mlod_result;
    pub fn mlod_character_get_lod(context: *const mlod_context, id: mlod_character_id, out: *mut mlod_character_lod)
        -> mlod_result;
    pub fn mlod_character_get_palette(context: *const mlod_context, id: mlod_character_id, out: *mut f32,
                                      joint_capacity: u32) -> mlod_result;
    pub fn mlod_character_write_indices(context: *const mlod_context, id: mlod_character_id, index_size: u32,
                                        out: *mut c_void, capacity: u32, out_count: *mut u32) -> mlod_result;
    pub fn mlod_character_skin(context: *const mlod_context, id: mlod_character_id, scratch: *mut c_void,
                               scratch_size: u32, out_positions: *mut f32, position_stride: u32,
                               out_normals: *mut f32, normal_stride: u32, vertex_capacity: u32) -> mlod_result;
    pub fn mlod_context_get_vertex_buffer(context: *const mlod_context, out_positions: *mut f32,
                                          out_normals: *mut f32, out_uv0: *mut f32, out_joints: *mut u16,
                                          out_weights: *mut f32, vertex_capacity: u32) -> mlod_result;
    pub fn mlod_context_get_stats(context: *const mlod_context, out: *mut mlod_frame_stats) -> mlod_result;
    pub fn mlod_context_get_level_histogram(context: *const mlod_context, layer: u32, out: *mut u32, capacity: u32)
        -> mlod_result;
}
