"""The skeleton LoD layer: labels, energies and drop orders per asset; reduced skeletons
per character."""
import ctypes
from typing import Dict, Optional

import numpy as np

from . import _abi
from ._buffers import output
from .library import Handle


class SkeletonLod(Handle):
    _destroy = "mlod_skeleton_lod_destroy"

    @classmethod
    def _create(cls, asset, hold: int = 0, order: int = 0) -> "SkeletonLod":
        lib = asset._lib
        desc = _abi.new(_abi.SkeletonLodDesc, logger=lib.logger(), hold=int(hold), order=int(order))
        handle = ctypes.c_void_p()
        lib.call("mlod_skeleton_lod_create", asset._handle, ctypes.byref(desc), _abi.HEADER_VERSION,
                 ctypes.byref(handle))
        lod = cls(lib, handle, asset)
        lod.joint_count = asset.joint_count
        return lod

    def labels(self, out: Optional[np.ndarray] = None) -> np.ndarray:
        """Label.* of every joint (uint32)."""
        out = output(out, (self.joint_count,), np.uint32, "labels out")
        self._lib.call("mlod_skeleton_lod_get_labels", self._handle, out.ctypes.data, self.joint_count)
        return out

    def energies(self, clip: int = _abi.ALL_CLIPS, out: Optional[np.ndarray] = None) -> np.ndarray:
        out = output(out, (self.joint_count,), np.float32, "energies out")
        self._lib.call("mlod_skeleton_lod_get_energies", self._handle, clip, out.ctypes.data, self.joint_count)
        return out

    def level_count(self, clip: int = _abi.ALL_CLIPS) -> int:
        out = ctypes.c_uint32()
        self._lib.call("mlod_skeleton_lod_get_level_count", self._handle, clip, ctypes.byref(out))
        return out.value

    def level_info(self, clip: int, level: int) -> Dict[str, float]:
        """kept_count, threshold and the measured max_error_m / rms_error_m of one level."""
        out = _abi.new(_abi.SkeletonLevelInfo)
        self._lib.call("mlod_skeleton_lod_get_level_info", self._handle, clip, level, ctypes.byref(out))
        return _abi.as_dict(out)

    def create_reduced(self) -> "ReducedSkeleton":
        handle = ctypes.c_void_p()
        self._lib.call("mlod_reduced_skeleton_create", self._handle, _abi.HEADER_VERSION, ctypes.byref(handle))
        reduced = ReducedSkeleton(self._lib, handle, self)
        reduced.joint_count = self.joint_count
        return reduced


class ReducedSkeleton(Handle):
    """One character's reduced skeleton (starts with every joint kept)."""
    _destroy = "mlod_reduced_skeleton_destroy"

    def extract(self, clip: int, threshold: float) -> None:
        self._lib.call("mlod_reduced_skeleton_extract", self._handle, clip, threshold)

    def joints(self) -> Dict[str, object]:
        """kept_joints and kept_parents (kept_count entries), remap (every joint), level."""
        n = self.joint_count
        kept, parents, remap = np.zeros(n, np.uint16), np.zeros(n, np.int32), np.zeros(n, np.uint16)
        count, level = ctypes.c_uint32(), ctypes.c_uint32()
        self._lib.call("mlod_reduced_skeleton_get_joints", self._handle, n, kept.ctypes.data, parents.ctypes.data,
                       remap.ctypes.data, ctypes.byref(count), ctypes.byref(level))
        return {"kept_joints": kept[:count.value], "kept_parents": parents[:count.value], "remap": remap,
                "level": level.value}

    def evaluate_palette(self, clip: int, time: float, flags: int = 0,
                         out: Optional[np.ndarray] = None) -> np.ndarray:
        """(joints, 4, 4) float32 skinning palette, [joint][column][row]."""
        out = output(out, (self.joint_count, 4, 4), np.float32, "palette out")
        self._lib.call("mlod_reduced_skeleton_evaluate_palette", self._handle, clip, time, flags, out.ctypes.data,
                       self.joint_count)
        return out
