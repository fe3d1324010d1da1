"""The motion LoD layer: one multiresolution motion per clip, sampled at a level."""
import ctypes
from typing import Any, Dict, Optional

import numpy as np

from . import _abi
from ._buffers import output
from .library import Handle


class MotionLod(Handle):
    _destroy = "mlod_motion_lod_destroy"

    @classmethod
    def _create(cls, asset, clip: int, cost: int = _abi.MotionCost.MODEL_SPACE, point_distance: float = 0.0,
                materialized_levels: int = 0) -> "MotionLod":
        lib = asset._lib
        desc = _abi.new(_abi.MotionLodDesc, clip_index=clip, cost=cost, point_distance=point_distance,
                        materialized_levels=materialized_levels, logger=lib.logger())
        handle = ctypes.c_void_p()
        lib.call("mlod_motion_lod_create", asset._handle, ctypes.byref(desc), _abi.HEADER_VERSION,
                 ctypes.byref(handle))
        lod = cls(lib, handle, asset)
        lod.joint_count = asset.joint_count
        return lod

    @property
    def level_count(self) -> int:
        out = ctypes.c_uint32()
        self._lib.call("mlod_motion_lod_get_level_count", self._handle, ctypes.byref(out))
        return out.value

    def level_info(self, level: int) -> Dict[str, Any]:
        out = _abi.new(_abi.MotionLevelInfo)
        self._lib.call("mlod_motion_lod_get_level_info", self._handle, level, ctypes.byref(out))
        return _abi.as_dict(out)

    def level_for_alpha(self, alpha: float) -> int:
        out = ctypes.c_uint32()
        self._lib.call("mlod_motion_lod_level_for_alpha", self._handle, alpha, ctypes.byref(out))
        return out.value

    def sample(self, level: int, time: float, flags: int = 0, cursor: Optional[ctypes.c_uint32] = None,
               out: Optional[np.ndarray] = None) -> np.ndarray:
        """(joints, 10) float32 local TRS at `time`; `cursor` (a ctypes.c_uint32 kept per
        character) speeds up forward playback and never changes the result."""
        out = output(out, (self.joint_count, 10), np.float32, "sample out")
        self._lib.call("mlod_motion_lod_sample", self._handle, level, time, flags,
                       ctypes.byref(cursor) if cursor is not None else None, out.ctypes.data, self.joint_count)
        return out
