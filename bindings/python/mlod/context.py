"""The crowd context (mlod_context): characters, frames, and their outputs as numpy arrays."""
import ctypes
from typing import Any, Dict, NamedTuple, Optional, Sequence, Tuple

import numpy as np

from . import _abi
from ._buffers import index_output, output, vec3
from .library import Handle
from .character_type import CharacterType, vertex_buffer_arrays
from .mesh import MeshOptions


class Skinned(NamedTuple):
    positions: np.ndarray          # (vertex_buffer_size, 3) float32
    normals: Optional[np.ndarray]  # same, or None when not asked for


def _context_desc(lib, max_characters, mesh_mode, metric, ranges, level_counts, hysteresis, full_detail_layers,
                  flags, isa, max_update_interval, mesh, pixel_tolerance=0.0):
    desc = _abi.new(_abi.ContextDesc, max_characters=max_characters, mesh_mode=mesh_mode, metric=metric,
                    pixel_tolerance=pixel_tolerance,
                    hysteresis=hysteresis, full_detail_layers=full_detail_layers, flags=flags, isa=isa,
                    max_update_interval=max_update_interval, logger=lib.logger())
    if ranges is not None:
        if len(ranges) != _abi.LAYER_COUNT:
            raise ValueError("ranges: expected one (near, far) per layer (%d), got %d" % (_abi.LAYER_COUNT, len(ranges)))
        desc.range_near[:] = [float(near) for near, _ in ranges]
        desc.range_far[:] = [float(far) for _, far in ranges]
    if len(level_counts) != _abi.LAYER_COUNT:
        raise ValueError("level_counts: expected %d values, got %d" % (_abi.LAYER_COUNT, len(level_counts)))
    desc.level_count[:] = [int(n) for n in level_counts]
    mesh_desc = mesh.to_c(lib) if mesh is not None else None
    if mesh_desc is not None:
        desc.mesh = ctypes.pointer(mesh_desc)
    return desc, mesh_desc  # the caller keeps mesh_desc alive for the call


class Context(Handle):
    """A crowd of characters of one asset. Thread rules as mlod.h: begin_frame on one thread,
    update() on disjoint ranges from several, outputs from any."""
    _destroy = "mlod_context_destroy"

    @classmethod
    def _create(cls, asset, max_characters: int = 1024, mesh_mode: int = _abi.MeshMode.SHARED_LEVELS,
                metric: int = _abi.Metric.DEFAULT, pixel_tolerance: float = 0.0, ranges: Optional[Sequence[Tuple[float, float]]] = None,
                level_counts: Sequence[int] = (0, 0, 0), hysteresis: float = 0.0, full_detail_layers: int = 0,
                flags: int = 0, isa: int = _abi.Isa.BEST, max_update_interval: int = 0,
                mesh: Optional[MeshOptions] = None) -> "Context":
        """Every field of mlod_context_desc; 0 (or None) means the library's default.
        ranges: per layer (near, far), metres for DISTANCE, pixels for SCREEN_SIZE;
        pixel_tolerance: the SCREEN_ERROR (default) metric's bound, pixels."""
        lib = asset._lib
        desc, _keep = _context_desc(lib, max_characters, mesh_mode, metric, ranges, level_counts, hysteresis,
                                    full_detail_layers, flags, isa, max_update_interval, mesh, pixel_tolerance)
        handle = ctypes.c_void_p()
        lib.call("mlod_context_create", asset._handle, ctypes.byref(desc), _abi.HEADER_VERSION, ctypes.byref(handle))
        return cls._wrap(lib, handle, asset, [])

    @classmethod
    def for_types(cls, types: Sequence[CharacterType], max_characters: int = 1024,
                  mesh_mode: int = _abi.MeshMode.SHARED_LEVELS, metric: int = _abi.Metric.DEFAULT,
                  pixel_tolerance: float = 0.0,
                  ranges: Optional[Sequence[Tuple[float, float]]] = None, hysteresis: float = 0.0,
                  full_detail_layers: int = 0, flags: int = 0, isa: int = _abi.Isa.BEST,
                  max_update_interval: int = 0) -> "Context":
        """A crowd over character types built once (mlod_context_create_for_types): cheap,
        the types are shared. Characters name their type by index (spawn(type=...))."""
        types = list(types)
        if not types or not all(isinstance(t, CharacterType) for t in types):
            raise TypeError("types: expected a non-empty sequence of CharacterType")
        lib = types[0]._lib
        desc, _ = _context_desc(lib, max_characters, mesh_mode, metric, ranges, (0, 0, 0), hysteresis,
                                full_detail_layers, flags, isa, max_update_interval, None, pixel_tolerance)
        handles = (ctypes.c_void_p * len(types))(*[t._handle for t in types])
        handle = ctypes.c_void_p()
        lib.call("mlod_context_create_for_types", handles, len(types), ctypes.byref(desc), _abi.HEADER_VERSION,
                 ctypes.byref(handle))
        ctx = cls._wrap(lib, handle, types[0], types)
        for t in types[1:]:  # every type outlives the context: each one closes it first
            t._children.add(ctx)
        return ctx

    @classmethod
    def _wrap(cls, lib, handle, parent, types) -> "Context":
        ctx = cls(lib, handle, parent)
        ctx._types = list(types)   # strong references: the C context reads them
        ctx._type_of = {}          # character id -> type index, for per-type output shapes
        info = _abi.new(_abi.ContextInfo)
        lib.call("mlod_context_get_info", handle, ctypes.byref(info))
        ctx.info = _abi.as_dict(info)
        ctx._scratch = ctypes.create_string_buffer(max(1, info.scratch_size))
        return ctx

    @property
    def max_characters(self) -> int:
        return self.info["max_characters"]

    @property
    def joint_count(self) -> int:
        return self.info["joint_count"]

    @property
    def vertex_buffer_size(self) -> int:
        return self.info["vertex_buffer_size"]

    def live_characters(self) -> int:
        info = _abi.new(_abi.ContextInfo)
        self._lib.call("mlod_context_get_info", self._handle, ctypes.byref(info))
        return info.live_characters

    @staticmethod
    def _character_desc(clip, time, speed, position, yaw, radius, lod_bias, flags):
        desc = _abi.new(_abi.CharacterDesc, clip=clip, time=time, speed=speed, yaw=yaw, radius=radius,
                        lod_bias=lod_bias, flags=flags)
        desc.position[:] = vec3(position, "position")
        return desc

    def spawn(self, clip: int = 0, time: float = 0.0, speed: float = 0.0, position: Sequence[float] = (0, 0, 0),
              yaw: float = 0.0, radius: float = 0.0, lod_bias: float = 0.0, flags: int = 0, type: int = 0) -> int:
        """Add a character of type `type` (mlod_character_create); returns its id. speed 0 -> 1; radius 0 -> the type's reach."""
        desc = self._character_desc(clip, time, speed, position, yaw, radius, lod_bias, flags)
        desc.type = type
        out = ctypes.c_uint64()
        self._lib.call("mlod_character_create", self._handle, ctypes.byref(desc), ctypes.byref(out))
        self._type_of[out.value] = type
        return out.value

    def despawn(self, character: int) -> None:
        self._lib.call("mlod_character_destroy", self._handle, character)
        self._type_of.pop(character, None)

    def _sizes(self, character: int) -> Tuple[int, int]:
        """(joints, vertex buffer size) of the character's type (the context's for one type)."""
        t = self._type_of.get(character)
        if t is not None and t < len(self._types):
            return self._types[t].joint_count, self._types[t].vertex_buffer_size
        return self.joint_count, self.vertex_buffer_size

    def get(self, character: int) -> Dict[str, Any]:
        """The character's current desc (its time as advanced by the frames)."""
        out = _abi.new(_abi.CharacterDesc)
        self._lib.call("mlod_character_get", self._handle, character, ctypes.byref(out))
        return _abi.as_dict(out)

    def set(self, character: int, **fields) -> None:
        """Change some fields of the character's desc (the others are kept)."""
        desc = _abi.new(_abi.CharacterDesc)
        self._lib.call("mlod_character_get", self._handle, character, ctypes.byref(desc))
        for name, value in fields.items():
            if name == "position":
                desc.position[:] = vec3(value, "position")
            elif name in dict(_abi.CharacterDesc._fields_) and name != "struct_size":
                setattr(desc, name, value)
            else:
                raise TypeError("set: unknown character field %r" % name)
        self._lib.call("mlod_character_set", self._handle, character, ctypes.byref(desc))

    def move(self, character: int, position: Sequence[float]) -> None:
        self.set(character, position=position)

    def begin_frame(self, eye: Sequence[float], dt: float, vertical_fov: float = 0.0, viewport_height: float = 0.0,
                    budget: int = _abi.Budget.NONE, budget_limit: int = 0,
                    forward: Optional[Sequence[float]] = None, viewport_width: float = 0.0) -> None:
        """`forward` (unit view direction) and `viewport_width` (pixels), given together, let the
        screen-error metric bound the pixel scale off the view axis too (docs/lod_control.md)."""
        frame = _abi.new(_abi.FrameDesc, dt=dt, vertical_fov=vertical_fov, viewport_height=viewport_height,
                         budget=budget, budget_limit=budget_limit, viewport_width=viewport_width)
        frame.eye[:] = vec3(eye, "eye")
        if forward is not None:
            frame.forward[:] = vec3(forward, "forward")
        self._lib.call("mlod_context_begin_frame", self._handle, ctypes.byref(frame))

    def update(self, first: int = 0, count: Optional[int] = None, scratch: Optional[ctypes.Array] = None) -> None:
        """Update slots [first, first + count) (default: the rest of the pool). Threads
        updating disjoint ranges at once each pass their own `scratch` (new_scratch())."""
        count = self.max_characters - first if count is None else count
        scratch = self._scratch if scratch is None else scratch
        self._lib.call("mlod_context_update_range", self._handle, first, count, scratch, len(scratch))

    def new_scratch(self) -> ctypes.Array:
        return ctypes.create_string_buffer(max(1, self.info["scratch_size"]))

    def lod(self, character: int) -> Dict[str, Any]:
        out = _abi.new(_abi.CharacterLod)
        self._lib.call("mlod_character_get_lod", self._handle, character, ctypes.byref(out))
        d = _abi.as_dict(out)
        d["updated"] = bool(d["updated"])
        return d

    def palette(self, character: int, out: Optional[np.ndarray] = None) -> np.ndarray:
        """(joints, 4, 4) float32, [joint][column][row] (column-major matrices)."""
        joints, _ = self._sizes(character)
        out = output(out, (joints, 4, 4), np.float32, "palette out")
        self._lib.call("mlod_character_get_palette", self._handle, character, out.ctypes.data, joints)
        return out

    def indices(self, character: int, out: Optional[np.ndarray] = None) -> np.ndarray:
        """The current level's index buffer: uint32, or uint16 into a uint16 `out`. With `out`
        it must hold max_index_count entries; the written prefix is returned."""
        capacity = self.info["max_index_count"]
        out, size = index_output(out, capacity, "indices out")
        n = ctypes.c_uint32()
        self._lib.call("mlod_character_write_indices", self._handle, character, size, out.ctypes.data, capacity,
                       ctypes.byref(n))
        return out[:n.value]

    def skin(self, character: int, positions: Optional[np.ndarray] = None, normals=None) -> Skinned:
        """CPU Power-Skinned positions (and normals: True to allocate, or an array) of the
        vertices the current level uses, at their ids in its type's vertex buffer (shape
        (type's vertex_buffer_size, 3)); other rows are left as they were."""
        _, n = self._sizes(character)
        positions = output(positions, (n, 3), np.float32, "positions")
        out_normals = None
        if normals is not None and normals is not False:
            out_normals = output(None if normals is True else normals, (n, 3), np.float32, "normals")
        self._lib.call("mlod_character_skin", self._handle, character, self._scratch, len(self._scratch),
                       positions.ctypes.data, 12, out_normals.ctypes.data if out_normals is not None else None, 12, n)
        return Skinned(positions, out_normals)

    def vertex_buffer(self) -> Dict[str, np.ndarray]:
        """The first type's vertex buffer (upload once; with several types ask each type)."""
        n = self._types[0].vertex_buffer_size if self._types else self.vertex_buffer_size
        out = vertex_buffer_arrays(n)
        self._lib.call("mlod_context_get_vertex_buffer", self._handle, out["positions"].ctypes.data,
                       out["normals"].ctypes.data, out["uv0"].ctypes.data, out["joints"].ctypes.data,
                       out["weights"].ctypes.data, n)
        return out

    def stats(self) -> Dict[str, Any]:
        out = _abi.new(_abi.FrameStats)
        self._lib.call("mlod_context_get_stats", self._handle, ctypes.byref(out))
        return _abi.as_dict(out)

    def histogram(self, layer: int) -> np.ndarray:
        levels = self.info["level_count"][layer]
        out = np.zeros(levels, dtype=np.uint32)
        self._lib.call("mlod_context_get_level_histogram", self._handle, layer, out.ctypes.data, levels)
        return out
