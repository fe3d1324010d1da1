"""An immutable character asset (mlod_asset) and its queries."""
import ctypes
import os
from typing import Any, Dict, Optional

import numpy as np

from . import _abi
from ._buffers import output
from .library import Handle, Library, default_library


class Asset(Handle):
    """Skeleton, skinned mesh and clips; immutable, shareable by threads."""
    _destroy = "mlod_asset_destroy"

    @classmethod
    def _load(cls, lib: Library, path, resample_rate: float) -> "Asset":
        desc = _abi.new(_abi.AssetLoadDesc, path=os.fsencode(path), resample_rate=resample_rate, logger=lib.logger())
        handle = ctypes.c_void_p()
        lib.call("mlod_asset_load", ctypes.byref(desc), _abi.HEADER_VERSION, ctypes.byref(handle))
        asset = cls(lib, handle)
        asset.info = asset._info()
        return asset

    def _info(self) -> Dict[str, Any]:
        out = _abi.new(_abi.AssetInfo)
        self._lib.call("mlod_asset_get_info", self._handle, ctypes.byref(out))
        return _abi.as_dict(out)

    @property
    def joint_count(self) -> int:
        return self.info["joint_count"]

    @property
    def vertex_count(self) -> int:
        return self.info["vertex_count"]

    def joint_name(self, joint: int) -> str:
        out = ctypes.c_char_p()
        self._lib.call("mlod_asset_get_joint_name", self._handle, joint, ctypes.byref(out))
        return out.value.decode("utf-8", "replace")

    def find_joint(self, name: str) -> int:
        out = ctypes.c_uint32()
        self._lib.call("mlod_asset_find_joint", self._handle, name.encode(), ctypes.byref(out))
        return out.value

    def find_clip(self, name: str) -> int:
        out = ctypes.c_uint32()
        self._lib.call("mlod_asset_find_clip", self._handle, name.encode(), ctypes.byref(out))
        return out.value

    def clip_info(self, clip: int) -> Dict[str, Any]:
        out = _abi.new(_abi.ClipInfo)
        self._lib.call("mlod_asset_get_clip_info", self._handle, clip, ctypes.byref(out))
        info = _abi.as_dict(out)
        info["name"] = (info["name"] or b"").decode("utf-8", "replace")
        return info

    def _per_joint(self, fn: str, width: Optional[int], dtype, out, name):
        shape = (self.joint_count,) if width is None else (self.joint_count, width)
        out = output(out, shape, dtype, name)
        self._lib.call(fn, self._handle, out.ctypes.data, self.joint_count)
        return out

    def joint_parents(self, out: Optional[np.ndarray] = None) -> np.ndarray:
        return self._per_joint("mlod_asset_get_joint_parents", None, np.int32, out, "joint_parents out")

    def bind_pose(self, out: Optional[np.ndarray] = None) -> np.ndarray:
        """(joints, 10) float32: t xyz, r xyzw, s xyz, local to the parent."""
        return self._per_joint("mlod_asset_get_bind_pose", 10, np.float32, out, "bind_pose out")

    def inverse_bind_matrices(self, out: Optional[np.ndarray] = None) -> np.ndarray:
        """(joints, 4, 4) float32, [joint][column][row] (column-major)."""
        shape = (self.joint_count, 4, 4)
        out = output(out, shape, np.float32, "inverse_bind_matrices out")
        self._lib.call("mlod_asset_get_inverse_bind_matrices", self._handle, out.ctypes.data, self.joint_count)
        return out

    def _per_vertex(self, fn: str, width: int, dtype, out, name, *leading):
        out = output(out, (self.vertex_count, width), dtype, name)
        self._lib.call(fn, self._handle, *leading, out.ctypes.data, self.vertex_count)
        return out

    def mesh_positions(self, out: Optional[np.ndarray] = None) -> np.ndarray:
        return self._per_vertex("mlod_asset_get_mesh_positions", 3, np.float32, out, "mesh_positions out")

    def mesh_normals(self, out: Optional[np.ndarray] = None) -> np.ndarray:
        return self._per_vertex("mlod_asset_get_mesh_normals", 3, np.float32, out, "mesh_normals out")

    def mesh_uv0(self, out: Optional[np.ndarray] = None) -> np.ndarray:
        return self._per_vertex("mlod_asset_get_mesh_uv0", 2, np.float32, out, "mesh_uv0 out")

    def mesh_joints(self, influences: int = 4, out: Optional[np.ndarray] = None) -> np.ndarray:
        return self._per_vertex("mlod_asset_get_mesh_joints", influences, np.uint16, out, "mesh_joints out",
                                influences)

    def mesh_weights(self, influences: int = 4, out: Optional[np.ndarray] = None) -> np.ndarray:
        return self._per_vertex("mlod_asset_get_mesh_weights", influences, np.float32, out, "mesh_weights out",
                                influences)

    def mesh_indices(self, out: Optional[np.ndarray] = None) -> np.ndarray:
        count = 3 * self.info["triangle_count"]
        out = output(out, (count,), np.uint32, "mesh_indices out")
        self._lib.call("mlod_asset_get_mesh_indices", self._handle, out.ctypes.data, count)
        return out

    def clip_keys(self, clip: int, out: Optional[np.ndarray] = None) -> np.ndarray:
        """(keys, joints, 10) float32."""
        keys = self.clip_info(clip)["key_count"]
        out = output(out, (keys, self.joint_count, 10), np.float32, "clip_keys out")
        self._lib.call("mlod_asset_get_clip_keys", self._handle, clip, out.ctypes.data, keys)
        return out

    # Layers and the crowd, built from this asset (each keeps the asset alive).
    def create_context(self, **options) -> "Context":
        """A one-type crowd context of this asset (mlod_context_create, deprecated in favour of
        create_character_type + Context.for_types); options as Context._create."""
        from .context import Context
        return Context._create(self, **options)

    def create_character_type(self, level_counts=(0, 0, 0), mesh: Optional["MeshOptions"] = None) -> "CharacterType":
        """Every layer of this asset built once (mlod_character_type_create), for contexts
        made with Context.for_types."""
        from .character_type import CharacterType
        return CharacterType._create(self, level_counts, mesh)

    def create_skeleton_lod(self) -> "SkeletonLod":
        from .skeleton import SkeletonLod
        return SkeletonLod._create(self)

    def create_motion_lod(self, clip: int = 0, **options) -> "MotionLod":
        from .motion import MotionLod
        return MotionLod._create(self, clip, **options)

    def create_mesh_lod(self, options: Optional["MeshOptions"] = None) -> "MeshLod":
        from .mesh import MeshLod
        return MeshLod._create(self, options)


def load_asset(path, resample_rate: float = 0.0, library: Optional[Library] = None) -> Asset:
    """Load a .gltf, .glb or .bvh file with `library` (default: the default search)."""
    return Asset._load(library or default_library(), path, resample_rate)
