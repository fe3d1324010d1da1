"""A character type (mlod_character_type): every layer of an asset, built once, shared by
any number of contexts (Context.for_types); saved to and loaded from an LoD cache file
(docs/cache_format.md)."""
import ctypes
import os
from typing import Any, Dict, Optional, Sequence

import numpy as np

from . import _abi
from .library import Handle
from .mesh import MeshOptions


def vertex_buffer_arrays(n: int) -> Dict[str, np.ndarray]:
    return {"positions": np.zeros((n, 3), np.float32), "normals": np.zeros((n, 3), np.float32),
            "uv0": np.zeros((n, 2), np.float32), "joints": np.zeros((n, 4), np.uint16),
            "weights": np.zeros((n, 4), np.float32)}


class CharacterType(Handle):
    """Immutable and shareable by threads; keeps its asset alive (a loaded type has none)."""
    _destroy = "mlod_character_type_destroy"

    @classmethod
    def _load(cls, lib, path=None, data: Optional[bytes] = None,
              limits: Optional[Dict[str, Any]] = None) -> "CharacterType":
        if (path is None) == (data is None):
            raise ValueError("load_character_type: give exactly one of path and data")
        desc = _abi.new(_abi.CharacterTypeLoadDesc, logger=lib.logger())
        keep = None
        if path is not None:
            desc.path = os.fsencode(path)
        else:
            keep = ctypes.create_string_buffer(bytes(data), len(data))
            desc.data = ctypes.cast(keep, ctypes.c_void_p)
            desc.size = len(data)
        if limits is not None:
            desc.limits = _abi.limits_pointer(limits)
        handle = ctypes.c_void_p()
        lib.call("mlod_character_type_load", ctypes.byref(desc), _abi.HEADER_VERSION, ctypes.byref(handle))
        del keep  # only read during the call
        t = cls(lib, handle)
        info = _abi.new(_abi.CharacterTypeInfo)
        lib.call("mlod_character_type_get_info", handle, ctypes.byref(info))
        t.info = _abi.as_dict(info)
        return t

    def save(self, path) -> None:
        """Write this type's LoD cache file (mlod_character_type_save)."""
        self._lib.call("mlod_character_type_save", self._handle, os.fsencode(path))

    def to_bytes(self) -> bytes:
        """This type's LoD cache file as bytes (mlod_character_type_save_to_memory)."""
        size = ctypes.c_size_t()
        self._lib.call("mlod_character_type_save_to_memory", self._handle, None, 0, ctypes.byref(size))
        out = ctypes.create_string_buffer(size.value)
        self._lib.call("mlod_character_type_save_to_memory", self._handle, out, size.value, ctypes.byref(size))
        return out.raw[:size.value]

    @classmethod
    def _create(cls, asset, level_counts: Sequence[int] = (0, 0, 0),
                mesh: Optional[MeshOptions] = None, compact_skinning: bool = False,
                baked_palettes: bool = True) -> "CharacterType":
        lib = asset._lib
        if len(level_counts) != _abi.LAYER_COUNT:
            raise ValueError("level_counts: expected %d values, got %d" % (_abi.LAYER_COUNT, len(level_counts)))
        desc = _abi.new(_abi.CharacterTypeDesc, logger=lib.logger())
        desc.level_count[:] = [int(n) for n in level_counts]
        desc.flags = ((_abi.TYPE_COMPACT_SKINNING if compact_skinning else 0) |
                      (0 if baked_palettes else _abi.TYPE_NO_BAKED_PALETTES))
        mesh_desc = mesh.to_c(lib) if mesh is not None else None
        if mesh_desc is not None:
            desc.mesh = ctypes.pointer(mesh_desc)
        handle = ctypes.c_void_p()
        lib.call("mlod_character_type_create", asset._handle, ctypes.byref(desc), _abi.HEADER_VERSION,
                 ctypes.byref(handle))
        t = cls(lib, handle, asset)
        info = _abi.new(_abi.CharacterTypeInfo)
        lib.call("mlod_character_type_get_info", handle, ctypes.byref(info))
        t.info = _abi.as_dict(info)
        return t

    @property
    def joint_count(self) -> int:
        return self.info["joint_count"]

    @property
    def vertex_buffer_size(self) -> int:
        return self.info["vertex_buffer_size"]

    def level_error(self, layer: int, clip: int, level: int) -> Dict[str, float]:
        """The measured error of `level` of `layer` for `clip` (max_error_m, rms_error_m)."""
        out = _abi.new(_abi.LevelError)
        self._lib.call("mlod_character_type_get_level_error", self._handle, layer, clip, level, ctypes.byref(out))
        return _abi.as_dict(out)

    def vertex_buffer(self) -> Dict[str, np.ndarray]:
        """The vertex buffer every index buffer of this type's characters refers to."""
        out = vertex_buffer_arrays(self.vertex_buffer_size)
        self._lib.call("mlod_character_type_get_vertex_buffer", self._handle, out["positions"].ctypes.data,
                       out["normals"].ctypes.data, out["uv0"].ctypes.data, out["joints"].ctypes.data,
                       out["weights"].ctypes.data, self.vertex_buffer_size)
        return out


def load_character_type(path=None, data: Optional[bytes] = None, limits: Optional[Dict[str, Any]] = None,
                        library=None) -> CharacterType:
    """A character type from an LoD cache file (`mlod cook`, CharacterType.save) or its bytes
    (exactly one of path and data); limits: mlod_limits fields by name, 0 = default."""
    from .library import default_library
    return CharacterType._load(library or default_library(), path, data, limits)
