"""An immutable character asset (mlod_asset) and its queries."""
import ctypes
import os
from typing import Any, Dict, Optional, Sequence

import numpy as np

from . import _abi
from ._buffers import output


def _input(value, dtype, shape, name):
    """`value` as a C-contiguous array of `dtype` with `shape` (None: any size there)."""
    a = np.ascontiguousarray(value, dtype=dtype)
    if a.ndim != len(shape) or any(want is not None and have != want for have, want in zip(a.shape, shape)):
        raise ValueError("%s: shape %s, expected %s" % (name, a.shape, tuple("n" if s is None else s for s in shape)))
    return a


def _ptr(a):
    return None if a is None else a.ctypes.data
from .library import Handle, Library, default_library


class Asset(Handle):
    """Skeleton, skinned mesh and clips; immutable, shareable by threads."""
    _destroy = "mlod_asset_destroy"

    @classmethod
    def _load(cls, lib: Library, path, resample_rate: float = 0.0, bvh_unit_metres: float = 0.0,
              limits: Optional[Dict[str, Any]] = None) -> "Asset":
        desc = _abi.new(_abi.AssetLoadDesc, path=os.fsencode(path), resample_rate=resample_rate,
                        bvh_unit_metres=bvh_unit_metres, logger=lib.logger())
        if limits is not None:
            desc.limits = _abi.limits_pointer(limits)
        handle = ctypes.c_void_p()
        lib.call("mlod_asset_load", ctypes.byref(desc), _abi.HEADER_VERSION, ctypes.byref(handle))
        asset = cls(lib, handle)
        asset.info = asset._info()
        return asset

    @classmethod
    def _create(cls, lib: Library, joint_parents, bind_pose, joint_names=None, inverse_bind_matrices=None,
                positions=None, normals=None, uv0=None, joints=None, weights=None, indices=None,
                clips: Sequence[Dict[str, Any]] = ()) -> "Asset":
        parents = _input(joint_parents, np.int32, (None,), "joint_parents")
        n = len(parents)
        keep = [parents, _input(bind_pose, np.float32, (n, 10), "bind_pose")]
        desc = _abi.new(_abi.AssetCreateDesc, joint_count=n, joint_parents=_ptr(keep[0]), bind_pose=_ptr(keep[1]),
                        logger=lib.logger())
        if joint_names is not None:
            if len(joint_names) != n:
                raise ValueError("joint_names: %d names for %d joints" % (len(joint_names), n))
            names = (ctypes.c_char_p * n)(*[name.encode() for name in joint_names])
            keep.append(names)
            desc.joint_names = ctypes.cast(names, ctypes.c_void_p)
        if inverse_bind_matrices is not None:
            keep.append(_input(inverse_bind_matrices, np.float32, (n, 4, 4), "inverse_bind_matrices"))
            desc.inverse_bind_matrices = _ptr(keep[-1])
        if positions is not None:
            p = _input(positions, np.float32, (None, 3), "positions")
            v = len(p)
            j = _input(joints, np.uint16, (v, None), "joints")
            w = _input(weights, np.float32, j.shape, "weights")
            i = _input(indices, np.uint32, (None,), "indices") if np.ndim(indices) == 1 else \
                _input(indices, np.uint32, (None, 3), "indices").reshape(-1)
            keep += [p, j, w, i]
            desc.vertex_count, desc.influences_per_vertex = v, j.shape[1]
            desc.positions, desc.joints, desc.weights = _ptr(p), _ptr(j), _ptr(w)
            desc.indices, desc.index_count = _ptr(i), len(i)
            if normals is not None:
                keep.append(_input(normals, np.float32, (v, 3), "normals"))
                desc.normals = _ptr(keep[-1])
            if uv0 is not None:
                keep.append(_input(uv0, np.float32, (v, 2), "uv0"))
                desc.uv0 = _ptr(keep[-1])
        clip_array = (_abi.ClipData * max(1, len(clips)))()
        for c, clip in enumerate(clips):
            keys = _input(clip["keys"], np.float32, (None, n, 10), "clips[%d].keys" % c)
            name = str(clip.get("name", "")).encode()
            keep += [keys, name]
            clip_array[c] = _abi.ClipData(name, len(keys), float(clip["sample_rate"]),
                                          float(clip.get("first_key_time", 0.0)), float(clip.get("duration", 0.0)),
                                          _ptr(keys))
        desc.clips, desc.clip_count = ctypes.cast(clip_array, ctypes.c_void_p), len(clips)
        handle = ctypes.c_void_p()
        lib.call("mlod_asset_create", ctypes.byref(desc), _abi.HEADER_VERSION, ctypes.byref(handle))
        del keep  # the library copied every array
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

    def create_character_type(self, level_counts=(0, 0, 0), mesh: Optional["MeshOptions"] = None,
                              compact_skinning: bool = False, baked_palettes: bool = True) -> "CharacterType":
        """Every layer of this asset built once (mlod_character_type_create), for contexts
        made with Context.for_types. compact_skinning: MLOD_TYPE_COMPACT_SKINNING;
        baked_palettes=False: MLOD_TYPE_NO_BAKED_PALETTES."""
        from .character_type import CharacterType
        return CharacterType._create(self, level_counts, mesh, compact_skinning, baked_palettes)

    def create_skeleton_lod(self, hold: int = 0, order: int = 0) -> "SkeletonLod":
        """hold: SkeletonHold (C default CLIP_MEAN; character types use FIT); order: SkeletonOrder."""
        from .skeleton import SkeletonLod
        return SkeletonLod._create(self, hold, order)

    def create_motion_lod(self, clip: int = 0, **options) -> "MotionLod":
        from .motion import MotionLod
        return MotionLod._create(self, clip, **options)

    def create_mesh_lod(self, options: Optional["MeshOptions"] = None) -> "MeshLod":
        from .mesh import MeshLod
        return MeshLod._create(self, options)


def load_asset(path, resample_rate: float = 0.0, bvh_unit_metres: float = 0.0,
               limits: Optional[Dict[str, Any]] = None, library: Optional[Library] = None) -> Asset:
    """Load a glTF 2.0 or BVH file with `library` (default: the default search). limits:
    mlod_limits fields by name (max_joints, max_vertices, max_file_bytes, ...), 0 = default."""
    return Asset._load(library or default_library(), path, resample_rate, bvh_unit_metres, limits)


def create_asset(joint_parents, bind_pose, library: Optional[Library] = None, **arrays) -> Asset:
    """An asset from host arrays (mlod_asset_create), validated like a loaded file.
    joint_parents (J,) int32, -1 for roots; bind_pose (J, 10): t xyz, r xyzw, s xyz;
    optional joint_names, inverse_bind_matrices (J, 4, 4) [joint][column][row]; a mesh:
    positions (V, 3), joints and weights (V, K) with K in 1..8, indices (3T,) or (T, 3),
    normals / uv0 optional; clips: dicts with keys (K, J, 10), sample_rate, and optional
    name, first_key_time, duration. Arrays are converted to the C types and copied."""
    return Asset._create(library or default_library(), joint_parents, bind_pose, **arrays)
