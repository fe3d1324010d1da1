"""Python binding of mlod's crowd context over the C ABI (ctypes, mlod.h only).

    import mlod
    lib = mlod.Library("build/release/capi/libmlod.so")   # or MLOD_LIBRARY, or the default search
    with lib.load_asset("samples/assets/cesium-man/CesiumMan.glb") as asset, \\
         asset.create_context(max_characters=100) as crowd:
        ids = [crowd.spawn(position=(3.0 * i, 0.0, 0.0)) for i in range(100)]
        crowd.begin_frame(eye=(0.0, 1.7, 0.0), dt=1 / 60)
        crowd.update()                                   # one range; split it over threads if you like
        palette = crowd.palette(ids[0])                  # numpy (joints, 4, 4), column-major per matrix
        positions, normals = crowd.skin(ids[0])          # numpy (vertex_buffer_size, 3) each

Every failing call raises mlod.Error with the result code and the library's last logged
message (which names the file or the argument). The struct layouts mirror mlod.h and are
checked against the sizes tests/abi freezes (test_mlod.py).
"""
import ctypes
import os

import numpy as np

VERSION_MAJOR, VERSION_MINOR, VERSION_PATCH = 0, 1, 0
HEADER_VERSION = (VERSION_MAJOR << 22) | (VERSION_MINOR << 12) | VERSION_PATCH

LAYER_SKELETON, LAYER_MESH, LAYER_MOTION = 0, 1, 2
MESH_SHARED_LEVELS, MESH_INCREMENTAL = 0, 1
BUDGET_NONE, BUDGET_JOINTS, BUDGET_TRIANGLES, BUDGET_SKINNED_VERTICES = 0, 1, 2, 3
CHARACTER_CLAMP, CHARACTER_PAUSED, CHARACTER_VIEW_DEPENDENT = 0x1, 0x2, 0x4

_LOG_FN = ctypes.CFUNCTYPE(None, ctypes.c_int32, ctypes.c_char_p, ctypes.c_void_p)
_ALLOC_FN = ctypes.CFUNCTYPE(ctypes.c_void_p, ctypes.c_size_t, ctypes.c_size_t, ctypes.c_void_p)
_FREE_FN = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p)
_u32, _f32, _u64 = ctypes.c_uint32, ctypes.c_float, ctypes.c_uint64


class _Allocator(ctypes.Structure):
    _fields_ = [("alloc", _ALLOC_FN), ("free", _FREE_FN), ("user_data", ctypes.c_void_p)]


class _Logger(ctypes.Structure):
    _fields_ = [("log", _LOG_FN), ("user_data", ctypes.c_void_p)]


class _AssetLoadDesc(ctypes.Structure):
    _fields_ = [("struct_size", _u32), ("path", ctypes.c_char_p), ("resample_rate", _f32),
                ("allocator", _Allocator), ("logger", _Logger)]


class _ContextDesc(ctypes.Structure):
    _fields_ = [("struct_size", _u32), ("max_characters", _u32), ("mesh_mode", _u32), ("metric", _u32),
                ("range_near", _f32 * 3), ("range_far", _f32 * 3), ("level_count", _u32 * 3),
                ("hysteresis", _f32), ("full_detail_layers", _u32), ("flags", _u32), ("isa", _u32),
                ("max_update_interval", _u32), ("mesh", ctypes.c_void_p), ("allocator", _Allocator),
                ("logger", _Logger)]


class _ContextInfo(ctypes.Structure):
    _fields_ = [("struct_size", _u32), ("max_characters", _u32), ("live_characters", _u32), ("joint_count", _u32),
                ("vertex_buffer_size", _u32), ("max_index_count", _u32), ("scratch_size", _u32),
                ("level_count", _u32 * 3), ("state_bytes_per_character", _u32),
                ("palette_bytes_per_character", _u32), ("isa", _u32)]


class _CharacterDesc(ctypes.Structure):
    _fields_ = [("struct_size", _u32), ("clip", _u32), ("time", _f32), ("speed", _f32), ("position", _f32 * 3),
                ("yaw", _f32), ("radius", _f32), ("lod_bias", _f32), ("flags", _u32)]


class _FrameDesc(ctypes.Structure):
    _fields_ = [("struct_size", _u32), ("eye", _f32 * 3), ("dt", _f32), ("vertical_fov", _f32),
                ("viewport_height", _f32), ("budget", _u32), ("reserved", _u32 * 2), ("budget_limit", _u64)]


class _CharacterLod(ctypes.Structure):
    _fields_ = [("struct_size", _u32), ("level", _u32 * 3), ("alpha", _f32 * 3), ("kept_joints", _u32),
                ("triangles", _u32), ("vertices", _u32), ("motion_keys", _u32), ("mesh_records", _u32),
                ("update_interval", _u32), ("updated", _u32)]


class _FrameStats(ctypes.Structure):
    _fields_ = [("struct_size", _u32), ("characters", _u32), ("updated", _u32), ("reserved", _u32),
                ("joints", _u64), ("full_joints", _u64), ("triangles", _u64), ("full_triangles", _u64),
                ("vertices", _u64), ("full_vertices", _u64), ("budget_feasible", _u32), ("budget_demoted", _u32)]


def _init(struct_type, **fields):
    s = struct_type()
    s.struct_size = ctypes.sizeof(struct_type)
    for k, v in fields.items():
        setattr(s, k, v)
    return s


class Error(RuntimeError):
    """A failed mlod call: `code` is the mlod_result, the message the library's last log line."""

    def __init__(self, code, call, message):
        super().__init__("%s failed (%d): %s" % (call, code, message or "no message"))
        self.code = code


class Library:
    """The loaded libmlod plus the log hook every object created through it shares."""

    def __init__(self, path=None):
        path = path or os.environ.get("MLOD_LIBRARY") or "libmlod.so.0"
        self._lib = ctypes.CDLL(path)
        self.last_message = ""
        self._log_fn = _LOG_FN(self._on_log)  # kept alive as long as the library object
        self._declare()
        version = self._lib.mlod_get_version()
        if version >> 22 != VERSION_MAJOR:
            raise Error(-4, "mlod_get_version", "library %#x, binding %#x" % (version, HEADER_VERSION))

    def _on_log(self, level, message, _user):
        self.last_message = message.decode("utf-8", "replace")

    def _logger(self):
        return _Logger(self._log_fn, None)

    def _declare(self):
        L, P, R = self._lib, ctypes.POINTER, ctypes.c_int32
        vp = ctypes.c_void_p
        sig = {
            "mlod_get_version": (_u32, []),
            "mlod_asset_load": (R, [P(_AssetLoadDesc), _u32, P(vp)]),
            "mlod_asset_destroy": (R, [vp]),
            "mlod_context_create": (R, [vp, P(_ContextDesc), _u32, P(vp)]),
            "mlod_context_destroy": (R, [vp]),
            "mlod_context_get_info": (R, [vp, P(_ContextInfo)]),
            "mlod_character_create": (R, [vp, P(_CharacterDesc), P(_u64)]),
            "mlod_character_destroy": (R, [vp, _u64]),
            "mlod_character_get": (R, [vp, _u64, P(_CharacterDesc)]),
            "mlod_character_set": (R, [vp, _u64, P(_CharacterDesc)]),
            "mlod_context_begin_frame": (R, [vp, P(_FrameDesc)]),
            "mlod_context_update_range": (R, [vp, _u32, _u32, vp, _u32]),
            "mlod_character_get_lod": (R, [vp, _u64, P(_CharacterLod)]),
            "mlod_character_get_palette": (R, [vp, _u64, vp, _u32]),
            "mlod_character_write_indices": (R, [vp, _u64, _u32, vp, _u32, P(_u32)]),
            "mlod_character_skin": (R, [vp, _u64, vp, _u32, vp, _u32, vp, _u32, _u32]),
            "mlod_context_get_stats": (R, [vp, P(_FrameStats)]),
            "mlod_context_get_level_histogram": (R, [vp, _u32, vp, _u32]),
        }
        for name, (restype, argtypes) in sig.items():
            fn = getattr(L, name)
            fn.restype, fn.argtypes = restype, argtypes

    def call(self, name, *args):
        self.last_message = ""
        code = getattr(self._lib, name)(*args)
        if code != 0:
            raise Error(code, name, self.last_message)

    def load_asset(self, path):
        desc = _init(_AssetLoadDesc, path=os.fsencode(path), logger=self._logger())
        handle = ctypes.c_void_p()
        self.call("mlod_asset_load", ctypes.byref(desc), HEADER_VERSION, ctypes.byref(handle))
        return Asset(self, handle)


class Asset:
    def __init__(self, lib, handle):
        self._lib, self._handle = lib, handle

    def create_context(self, max_characters=1024, mesh_mode=MESH_SHARED_LEVELS, full_detail_layers=0,
                       max_update_interval=0, level_counts=(0, 0, 0)):
        desc = _init(_ContextDesc, max_characters=max_characters, mesh_mode=mesh_mode,
                     full_detail_layers=full_detail_layers, max_update_interval=max_update_interval,
                     logger=self._lib._logger())
        desc.level_count[:] = list(level_counts)
        handle = ctypes.c_void_p()
        self._lib.call("mlod_context_create", self._handle, ctypes.byref(desc), HEADER_VERSION, ctypes.byref(handle))
        return Context(self._lib, handle, self)

    def close(self):
        if self._handle:
            self._lib.call("mlod_asset_destroy", self._handle)
            self._handle = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Context:
    """A crowd: spawn characters, run frames, read their outputs as numpy arrays."""

    def __init__(self, lib, handle, asset):
        self._lib, self._handle, self._asset = lib, handle, asset  # the asset must outlive the context
        info = _init(_ContextInfo)
        lib.call("mlod_context_get_info", handle, ctypes.byref(info))
        self.info = info
        self._scratch = ctypes.create_string_buffer(max(1, info.scratch_size))

    @property
    def joint_count(self):
        return self.info.joint_count

    @property
    def vertex_buffer_size(self):
        return self.info.vertex_buffer_size

    def spawn(self, clip=0, time=0.0, speed=1.0, position=(0.0, 0.0, 0.0), yaw=0.0, radius=1.0, lod_bias=0.0,
              flags=0):
        desc = _init(_CharacterDesc, clip=clip, time=time, speed=speed, yaw=yaw, radius=radius, lod_bias=lod_bias,
                     flags=flags)
        desc.position[:] = list(position)
        out = _u64()
        self._lib.call("mlod_character_create", self._handle, ctypes.byref(desc), ctypes.byref(out))
        return out.value

    def despawn(self, character):
        self._lib.call("mlod_character_destroy", self._handle, character)

    def move(self, character, position):
        desc = _init(_CharacterDesc)
        self._lib.call("mlod_character_get", self._handle, character, ctypes.byref(desc))
        desc.position[:] = list(position)
        self._lib.call("mlod_character_set", self._handle, character, ctypes.byref(desc))

    def begin_frame(self, eye, dt, budget=BUDGET_NONE, budget_limit=0):
        frame = _init(_FrameDesc, dt=dt, budget=budget, budget_limit=budget_limit)
        frame.eye[:] = list(eye)
        self._lib.call("mlod_context_begin_frame", self._handle, ctypes.byref(frame))

    def update(self, first=0, count=None):
        count = self.info.max_characters - first if count is None else count
        self._lib.call("mlod_context_update_range", self._handle, first, count, self._scratch,
                       len(self._scratch))

    def lod(self, character):
        out = _init(_CharacterLod)
        self._lib.call("mlod_character_get_lod", self._handle, character, ctypes.byref(out))
        return {"level": tuple(out.level), "alpha": tuple(out.alpha), "kept_joints": out.kept_joints,
                "triangles": out.triangles, "vertices": out.vertices, "motion_keys": out.motion_keys,
                "updated": bool(out.updated), "update_interval": out.update_interval}

    def palette(self, character):
        out = np.empty((self.joint_count, 4, 4), dtype=np.float32)  # [joint][column][row]
        self._lib.call("mlod_character_get_palette", self._handle, character, out.ctypes.data, self.joint_count)
        return out

    def indices(self, character):
        out = np.empty(self.info.max_index_count, dtype=np.uint32)
        n = _u32()
        self._lib.call("mlod_character_write_indices", self._handle, character, 4, out.ctypes.data,
                       self.info.max_index_count, ctypes.byref(n))
        return out[: n.value]

    def skin(self, character, positions=None, normals=True):
        """CPU Power-Skinned positions (and normals) of the current level's vertices, at their ids."""
        n = self.vertex_buffer_size
        positions = np.zeros((n, 3), dtype=np.float32) if positions is None else positions
        out_normals = np.zeros((n, 3), dtype=np.float32) if normals else None
        self._lib.call("mlod_character_skin", self._handle, character, self._scratch, len(self._scratch),
                       positions.ctypes.data, 12, out_normals.ctypes.data if normals else None, 12, n)
        return positions, out_normals

    def stats(self):
        out = _init(_FrameStats)
        self._lib.call("mlod_context_get_stats", self._handle, ctypes.byref(out))
        return {name: getattr(out, name) for name, _ in _FrameStats._fields_ if name not in ("struct_size", "reserved")}

    def histogram(self, layer):
        levels = self.info.level_count[layer]
        out = np.zeros(levels, dtype=np.uint32)
        self._lib.call("mlod_context_get_level_histogram", self._handle, layer, out.ctypes.data, levels)
        return out

    def close(self):
        if self._handle:
            self._lib.call("mlod_context_destroy", self._handle)
            self._handle = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
