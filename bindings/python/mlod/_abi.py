"""mlod.h as ctypes: constants, every public struct (field names as in C, in C order, so an
appended field is one line here) and every function's signature. tests/test_layout.py checks
these layouts against the library's (tests/abi/print_layout.c)."""
import ctypes
import enum

VERSION_MAJOR, VERSION_MINOR, VERSION_PATCH = 0, 1, 0
HEADER_VERSION = (VERSION_MAJOR << 22) | (VERSION_MINOR << 12) | VERSION_PATCH
ALL_CLIPS = -1
LAYER_COUNT = 3


class Layer(enum.IntEnum):
    SKELETON = 0
    MESH = 1
    MOTION = 2


class MeshMode(enum.IntEnum):
    SHARED_LEVELS = 0
    INCREMENTAL = 1


class Metric(enum.IntEnum):
    DEFAULT = 0       # SCREEN_ERROR
    SCREEN_SIZE = 1
    SCREEN_ERROR = 2
    DISTANCE = 3      # was 0 in 0.1.0 headers (the library reads a shorter desc that way)


class Budget(enum.IntEnum):
    NONE = 0
    JOINTS = 1
    TRIANGLES = 2
    SKINNED_VERTICES = 3


class Isa(enum.IntEnum):
    BEST = 0
    SCALAR = 1
    SSE41 = 2
    AVX2 = 3
    AVX512 = 4


class Label(enum.IntEnum):
    ROOT = 0
    END_EFFECTOR = 1
    MAJOR = 2
    EXTREME = 3
    MINOR = 4


class MotionCost(enum.IntEnum):
    MODEL_SPACE = 0
    PAIR_ENERGY = 1
    DEVIATION = 2


class MeshCost(enum.IntEnum):
    POSE_QUADRIC = 0
    COMPACTNESS = 1


class SkeletonHold(enum.IntEnum):
    """mlod_skeleton_lod_desc.hold: what a removed joint holds (docs/skeleton_lod.md)."""
    CLIP_MEAN = 0
    BIND = 1  # the paper's freeze
    FIT = 2  # character types' hold
    CURVE = 3  # the fitted hold per quarter of the clip (a step curve)


class SkeletonOrder(enum.IntEnum):
    """mlod_skeleton_lod_desc.order: the order joints drop in."""
    MEASURED = 0
    ENERGY = 1  # the paper's


class Eligibility(enum.IntEnum):
    BLEND_ZONE_LOCK = 0
    PAPER_LITERAL = 1
    ALL = 2


class CharacterFlags(enum.IntFlag):
    CLAMP = 0x1
    PAUSED = 0x2
    VIEW_DEPENDENT = 0x4


class SampleFlags(enum.IntFlag):
    LOOP = 0x1
    CLAMP = 0x2
    NLERP = 0x4
    SKIN_UNIT_NORMALS = 0x8  # mlod_context_desc.flags only: unit skinned normals (default blended)
    HOLD_EXTRAPOLATED = 0x10  # mlod_context_desc.flags only: held poses extrapolated (default frozen)
    UNBAKED_POSES = 0x20  # mlod_context_desc.flags only: never pose from baked palettes (default: where they fit)


TYPE_COMPACT_SKINNING = 0x1  # mlod_character_type_desc.flags: compact skinning streams (docs/skinning.md)
TYPE_NO_BAKED_PALETTES = 0x2  # mlod_character_type_desc.flags: bake no palettes (docs/lod_control.md)


class RecordStatus(enum.IntFlag):
    APPLIED = 0x1
    CAN_APPLY = 0x2
    CAN_UNDO = 0x4


class AssetFlags(enum.IntFlag):
    HAS_MESH = 0x1
    HAS_NORMALS = 0x2
    HAS_UV0 = 0x4


LOG_FN = ctypes.CFUNCTYPE(None, ctypes.c_int32, ctypes.c_char_p, ctypes.c_void_p)
ALLOC_FN = ctypes.CFUNCTYPE(ctypes.c_void_p, ctypes.c_size_t, ctypes.c_size_t, ctypes.c_void_p)
FREE_FN = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p)

u16, u32, i32, u64, f32 = ctypes.c_uint16, ctypes.c_uint32, ctypes.c_int32, ctypes.c_uint64, ctypes.c_float
vp, cp = ctypes.c_void_p, ctypes.c_char_p
L3 = LAYER_COUNT


def _struct(c_name, fields):
    cls = type(c_name, (ctypes.Structure,), {"_fields_": fields, "c_name": c_name})
    return cls


Allocator = _struct("mlod_allocator", [("alloc", ALLOC_FN), ("free", FREE_FN), ("user_data", vp)])
Logger = _struct("mlod_logger", [("log", LOG_FN), ("user_data", vp)])
Limits = _struct("mlod_limits", [
    ("struct_size", u32), ("max_joints", u32), ("max_chain_depth", u32), ("max_vertices", u32), ("max_triangles", u32),
    ("max_clip_keys", u32), ("max_clip_seconds", f32), ("max_sample_rate", f32), ("max_file_bytes", u64)])
AssetLoadDesc = _struct("mlod_asset_load_desc", [
    ("struct_size", u32), ("path", cp), ("resample_rate", f32), ("allocator", Allocator), ("logger", Logger),
    ("bvh_unit_metres", f32), ("limits", ctypes.POINTER(Limits))])
MaterialRange = _struct("mlod_material_range", [("first_triangle", u32), ("triangle_count", u32), ("material", i32)])
ClipData = _struct("mlod_clip_data", [
    ("name", cp), ("key_count", u32), ("sample_rate", f32), ("first_key_time", f32), ("duration", f32),
    ("keys", vp)])
AssetCreateDesc = _struct("mlod_asset_create_desc", [
    ("struct_size", u32), ("joint_count", u32), ("joint_names", vp), ("joint_parents", vp), ("bind_pose", vp),
    ("inverse_bind_matrices", vp), ("vertex_count", u32), ("influences_per_vertex", u32), ("positions", vp),
    ("normals", vp), ("uv0", vp), ("joints", vp), ("weights", vp), ("indices", vp), ("index_count", u32),
    ("material_range_count", u32), ("material_ranges", vp), ("clips", vp), ("clip_count", u32),
    ("allocator", Allocator), ("logger", Logger)])
AssetInfo = _struct("mlod_asset_info", [
    ("struct_size", u32), ("joint_count", u32), ("vertex_count", u32), ("triangle_count", u32), ("clip_count", u32),
    ("max_influences", u32), ("material_range_count", u32), ("source_vertex_count", u32),
    ("source_triangle_count", u32), ("rigid_attachment_count", u32), ("flags", u32), ("unit_metres", f32)])
ClipInfo = _struct("mlod_clip_info", [
    ("struct_size", u32), ("key_count", u32), ("name", cp), ("duration", f32), ("sample_rate", f32),
    ("first_key_time", f32)])
SkeletonLodDesc = _struct("mlod_skeleton_lod_desc", [
    ("struct_size", u32), ("allocator", Allocator), ("logger", Logger), ("hold", u32), ("order", u32)])
SkeletonLevelInfo = _struct("mlod_skeleton_level_info", [
    ("struct_size", u32), ("kept_count", u32), ("threshold", f32), ("max_error_m", f32), ("rms_error_m", f32)])
MotionLodDesc = _struct("mlod_motion_lod_desc", [
    ("struct_size", u32), ("clip_index", u32), ("cost", u32), ("point_distance", f32), ("materialized_levels", u32),
    ("allocator", Allocator), ("logger", Logger)])
MotionLevelInfo = _struct("mlod_motion_level_info", [
    ("struct_size", u32), ("key_count", u32), ("tree_level", u32), ("max_error_m", f32), ("rms_error_m", f32)])
LevelError = _struct("mlod_level_error", [
    ("struct_size", u32), ("max_error_m", f32), ("rms_error_m", f32), ("baked_max_error_m", f32),
    ("baked_rms_error_m", f32), ("baked_bytes", u32)])
MeshLodDesc = _struct("mlod_mesh_lod_desc", [
    ("struct_size", u32), ("cost", u32), ("eligibility", u32), ("tau", f32), ("max_influences", u32),
    ("max_normal_change_degrees", f32), ("max_valence", u32), ("flags", u32), ("pose_samples", u32),
    ("max_records", u32), ("allocator", Allocator), ("logger", Logger), ("shared_level_count", u32)])
MeshLodInfo = _struct("mlod_mesh_lod_info", [
    ("struct_size", u32), ("vertex_count", u32), ("source_vertex_count", u32), ("source_triangle_count", u32),
    ("record_count", u32), ("min_triangle_count", u32)])
MeshRecordInfo = _struct("mlod_mesh_record_info", [
    ("struct_size", u32), ("removed_triangle_count", u32), ("added_triangle_count", u32), ("vertex_first", u32),
    ("vertex_count", u32), ("parent_count", u32), ("child_count", u32)])
MeshStateLevel = _struct("mlod_mesh_state_level", [
    ("struct_size", u32), ("level", u32), ("applied_count", u32), ("progressive", u32), ("triangle_count", u32),
    ("vertex_count", u32)])
MeshView = _struct("mlod_mesh_view", [("struct_size", u32), ("flags", u32), ("eye", f32 * 3), ("planes", f32 * 24)])
MeshSharedLevel = _struct("mlod_mesh_shared_level", [
    ("struct_size", u32), ("triangle_count", u32), ("record_level", u32), ("max_error_m", f32), ("rms_error_m", f32)])
CharacterTypeDesc = _struct("mlod_character_type_desc", [
    ("struct_size", u32), ("level_count", u32 * L3), ("mesh", ctypes.POINTER(MeshLodDesc)), ("allocator", Allocator),
    ("logger", Logger), ("flags", u32)])
CharacterTypeInfo = _struct("mlod_character_type_info", [
    ("struct_size", u32), ("joint_count", u32), ("clip_count", u32), ("vertex_buffer_size", u32),
    ("max_index_count", u32), ("level_count", u32 * L3), ("flags", u32), ("baked_palette_bytes", u32)])
CharacterTypeLoadDesc = _struct("mlod_character_type_load_desc", [
    ("struct_size", u32), ("path", cp), ("data", vp), ("size", ctypes.c_size_t), ("allocator", Allocator),
    ("logger", Logger), ("limits", ctypes.POINTER(Limits))])
ContextDesc = _struct("mlod_context_desc", [
    ("struct_size", u32), ("max_characters", u32), ("mesh_mode", u32), ("metric", u32), ("range_near", f32 * L3),
    ("range_far", f32 * L3), ("level_count", u32 * L3), ("hysteresis", f32), ("full_detail_layers", u32),
    ("flags", u32), ("isa", u32), ("max_update_interval", u32), ("mesh", ctypes.POINTER(MeshLodDesc)),
    ("allocator", Allocator), ("logger", Logger), ("pixel_tolerance", f32)])
ContextInfo = _struct("mlod_context_info", [
    ("struct_size", u32), ("max_characters", u32), ("live_characters", u32), ("joint_count", u32),
    ("vertex_buffer_size", u32), ("max_index_count", u32), ("scratch_size", u32), ("level_count", u32 * L3),
    ("state_bytes_per_character", u32), ("palette_bytes_per_character", u32), ("isa", u32), ("type_count", u32)])
CharacterDesc = _struct("mlod_character_desc", [
    ("struct_size", u32), ("clip", u32), ("time", f32), ("speed", f32), ("position", f32 * 3), ("yaw", f32),
    ("radius", f32), ("lod_bias", f32), ("flags", u32), ("type", u32)])
FrameDesc = _struct("mlod_frame_desc", [
    ("struct_size", u32), ("eye", f32 * 3), ("dt", f32), ("vertical_fov", f32), ("viewport_height", f32),
    ("budget", u32), ("reserved", u32 * 2), ("budget_limit", u64), ("forward", f32 * 3), ("viewport_width", f32)])
CharacterLod = _struct("mlod_character_lod", [
    ("struct_size", u32), ("level", u32 * L3), ("alpha", f32 * L3), ("kept_joints", u32), ("triangles", u32),
    ("vertices", u32), ("motion_keys", u32), ("mesh_records", u32), ("update_interval", u32), ("updated", u32), ("error_px", f32),
    ("baked", u32)])
FrameStats = _struct("mlod_frame_stats", [
    ("struct_size", u32), ("characters", u32), ("updated", u32), ("reserved", u32), ("joints", u64),
    ("full_joints", u64), ("triangles", u64), ("full_triangles", u64), ("vertices", u64), ("full_vertices", u64),
    ("budget_feasible", u32), ("budget_demoted", u32), ("max_error_px", f32), ("mean_error_px", f32)])

STRUCTS = [Allocator, Logger, Limits, AssetLoadDesc, MaterialRange, ClipData, AssetCreateDesc, AssetInfo, ClipInfo,
           SkeletonLodDesc, SkeletonLevelInfo, MotionLodDesc, MotionLevelInfo, LevelError, MeshLodDesc, MeshLodInfo, MeshRecordInfo, MeshStateLevel,
           MeshView, MeshSharedLevel, CharacterTypeDesc, CharacterTypeInfo, CharacterTypeLoadDesc, ContextDesc, ContextInfo, CharacterDesc, FrameDesc, CharacterLod, FrameStats]


def new(struct_type, **fields):
    """A zeroed struct with struct_size set (MLOD_INIT), then `fields`."""
    s = struct_type()
    s.struct_size = ctypes.sizeof(struct_type)
    for name, value in fields.items():
        setattr(s, name, value)
    return s


def limits_pointer(limits):
    """A pointer to an mlod_limits with `limits` (field name -> value, 0 = default) set, or
    None for None; an unknown field name is a TypeError."""
    if limits is None:
        return None
    caps = new(Limits)
    for name, value in limits.items():
        if name not in dict(Limits._fields_) or name == "struct_size":
            raise TypeError("limits: unknown field %r" % name)
        setattr(caps, name, value)
    return ctypes.pointer(caps)


def as_dict(s):
    """The struct's fields as a dict (arrays as tuples), without struct_size and reserved."""
    out = {}
    for name, _ in type(s)._fields_:
        if name in ("struct_size", "reserved"):
            continue
        value = getattr(s, name)
        out[name] = tuple(value) if isinstance(value, ctypes.Array) else value
    return out


P = ctypes.POINTER
R = ctypes.c_int32  # mlod_result
# name: (restype, argtypes). Outputs that are arrays are void* (numpy's .ctypes.data).
SIGNATURES = {
    "mlod_get_version": (u32, []),
    "mlod_result_string": (cp, [R]),
    "mlod_asset_load": (R, [P(AssetLoadDesc), u32, P(vp)]),
    "mlod_asset_create": (R, [P(AssetCreateDesc), u32, P(vp)]),
    "mlod_asset_destroy": (R, [vp]),
    "mlod_asset_get_info": (R, [vp, P(AssetInfo)]),
    "mlod_asset_get_joint_name": (R, [vp, u32, P(cp)]),
    "mlod_asset_find_joint": (R, [vp, cp, P(u32)]),
    "mlod_asset_get_joint_parents": (R, [vp, vp, u32]),
    "mlod_asset_get_bind_pose": (R, [vp, vp, u32]),
    "mlod_asset_get_inverse_bind_matrices": (R, [vp, vp, u32]),
    "mlod_asset_get_mesh_positions": (R, [vp, vp, u32]),
    "mlod_asset_get_mesh_normals": (R, [vp, vp, u32]),
    "mlod_asset_get_mesh_uv0": (R, [vp, vp, u32]),
    "mlod_asset_get_mesh_joints": (R, [vp, u32, vp, u32]),
    "mlod_asset_get_mesh_weights": (R, [vp, u32, vp, u32]),
    "mlod_asset_get_mesh_indices": (R, [vp, vp, u32]),
    "mlod_asset_get_clip_info": (R, [vp, u32, P(ClipInfo)]),
    "mlod_asset_find_clip": (R, [vp, cp, P(u32)]),
    "mlod_asset_get_clip_keys": (R, [vp, u32, vp, u32]),
    "mlod_skeleton_lod_create": (R, [vp, P(SkeletonLodDesc), u32, P(vp)]),
    "mlod_skeleton_lod_destroy": (R, [vp]),
    "mlod_skeleton_lod_get_labels": (R, [vp, vp, u32]),
    "mlod_skeleton_lod_get_energies": (R, [vp, i32, vp, u32]),
    "mlod_skeleton_lod_get_level_count": (R, [vp, i32, P(u32)]),
    "mlod_skeleton_lod_get_level_info": (R, [vp, i32, u32, P(SkeletonLevelInfo)]),
    "mlod_reduced_skeleton_create": (R, [vp, u32, P(vp)]),
    "mlod_reduced_skeleton_destroy": (R, [vp]),
    "mlod_reduced_skeleton_extract": (R, [vp, i32, f32]),
    "mlod_reduced_skeleton_get_joints": (R, [vp, u32, vp, vp, vp, P(u32), P(u32)]),
    "mlod_reduced_skeleton_evaluate_palette": (R, [vp, u32, f32, u32, vp, u32]),
    "mlod_motion_lod_create": (R, [vp, P(MotionLodDesc), u32, P(vp)]),
    "mlod_motion_lod_destroy": (R, [vp]),
    "mlod_motion_lod_get_level_count": (R, [vp, P(u32)]),
    "mlod_motion_lod_get_level_info": (R, [vp, u32, P(MotionLevelInfo)]),
    "mlod_motion_lod_level_for_alpha": (R, [vp, f32, P(u32)]),
    "mlod_motion_lod_sample": (R, [vp, u32, f32, u32, P(u32), vp, u32]),
    "mlod_mesh_lod_create": (R, [vp, P(MeshLodDesc), u32, P(vp)]),
    "mlod_mesh_lod_destroy": (R, [vp]),
    "mlod_mesh_lod_get_info": (R, [vp, P(MeshLodInfo)]),
    "mlod_mesh_lod_get_positions": (R, [vp, vp, u32]),
    "mlod_mesh_lod_get_normals": (R, [vp, vp, u32]),
    "mlod_mesh_lod_get_uv0": (R, [vp, vp, u32]),
    "mlod_mesh_lod_get_joints": (R, [vp, u32, vp, u32]),
    "mlod_mesh_lod_get_weights": (R, [vp, u32, vp, u32]),
    "mlod_mesh_state_create": (R, [vp, u32, P(vp)]),
    "mlod_mesh_state_destroy": (R, [vp]),
    "mlod_mesh_state_set_triangle_ratio": (R, [vp, f32]),
    "mlod_mesh_state_set_triangle_count": (R, [vp, u32]),
    "mlod_mesh_state_get_triangle_count": (R, [vp, P(u32)]),
    "mlod_mesh_state_write_indices": (R, [vp, vp, u32, u32, P(u32)]),
    "mlod_mesh_state_get_active_vertices": (R, [vp, vp, u32, P(u32)]),
    "mlod_mesh_lod_get_record": (R, [vp, u32, P(MeshRecordInfo)]),
    "mlod_mesh_lod_get_record_dependencies": (R, [vp, u32, vp, u32, vp, u32]),
    "mlod_mesh_state_apply_record": (R, [vp, u32]),
    "mlod_mesh_state_undo_record": (R, [vp, u32]),
    "mlod_mesh_state_get_record_status": (R, [vp, u32, P(u32)]),
    "mlod_mesh_state_set_level": (R, [vp, u32]),
    "mlod_mesh_state_get_level": (R, [vp, P(MeshStateLevel)]),
    "mlod_mesh_state_set_view_dependent": (R, [vp, u32, P(MeshView)]),
    "mlod_mesh_lod_get_shared_level_count": (R, [vp, P(u32)]),
    "mlod_mesh_lod_get_shared_level": (R, [vp, u32, P(MeshSharedLevel)]),
    "mlod_mesh_lod_write_shared_level_indices": (R, [vp, u32, vp, u32, u32, P(u32)]),
    "mlod_mesh_lod_shared_level_for_ratio": (R, [vp, f32, P(u32)]),
    "mlod_character_type_create": (R, [vp, P(CharacterTypeDesc), u32, P(vp)]),
    "mlod_character_type_destroy": (R, [vp]),
    "mlod_character_type_get_info": (R, [vp, P(CharacterTypeInfo)]),
    "mlod_character_type_get_vertex_buffer": (R, [vp, vp, vp, vp, vp, vp, u32]),
    "mlod_character_type_get_level_error": (R, [vp, u32, u32, u32, P(LevelError)]),
    "mlod_character_type_load": (R, [P(CharacterTypeLoadDesc), u32, P(vp)]),
    "mlod_character_type_save": (R, [vp, cp]),
    "mlod_character_type_save_to_memory": (R, [vp, vp, ctypes.c_size_t, P(ctypes.c_size_t)]),
    "mlod_context_create_for_types": (R, [P(vp), u32, P(ContextDesc), u32, P(vp)]),
    "mlod_context_create": (R, [vp, P(ContextDesc), u32, P(vp)]),
    "mlod_context_destroy": (R, [vp]),
    "mlod_context_get_info": (R, [vp, P(ContextInfo)]),
    "mlod_character_create": (R, [vp, P(CharacterDesc), P(u64)]),
    "mlod_character_destroy": (R, [vp, u64]),
    "mlod_character_get": (R, [vp, u64, P(CharacterDesc)]),
    "mlod_character_set": (R, [vp, u64, P(CharacterDesc)]),
    "mlod_context_begin_frame": (R, [vp, P(FrameDesc)]),
    "mlod_context_update_range": (R, [vp, u32, u32, vp, u32]),
    "mlod_character_get_lod": (R, [vp, u64, P(CharacterLod)]),
    "mlod_character_get_palette": (R, [vp, u64, vp, u32]),
    "mlod_character_write_indices": (R, [vp, u64, u32, vp, u32, P(u32)]),
    "mlod_character_skin": (R, [vp, u64, vp, u32, vp, u32, vp, u32, u32]),
    "mlod_context_get_vertex_buffer": (R, [vp, vp, vp, vp, vp, vp, u32]),
    "mlod_context_get_stats": (R, [vp, P(FrameStats)]),
    "mlod_context_get_level_histogram": (R, [vp, u32, vp, u32]),
}
