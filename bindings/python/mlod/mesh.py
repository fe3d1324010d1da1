"""The mesh LoD layer: one build per asset (collapses, Power-Skinned new vertices, shared
levels), per-character states moved by ratio, level, single records or the view."""
import ctypes
import dataclasses
from typing import Any, Dict, Optional, Sequence, Tuple

import numpy as np

from . import _abi
from ._buffers import index_output, output, vec3
from .library import Handle


@dataclasses.dataclass
class MeshOptions:
    """mlod_mesh_lod_desc; zero means the library's default for every field."""
    cost: int = _abi.MeshCost.POSE_QUADRIC
    eligibility: int = _abi.Eligibility.BLEND_ZONE_LOCK
    tau: float = 0.0
    max_influences: int = 0
    max_normal_change_degrees: float = 0.0
    max_valence: int = 0
    flags: int = 0
    pose_samples: int = 0
    max_records: int = 0
    shared_level_count: int = 0

    def to_c(self, lib) -> "_abi.MeshLodDesc":
        return _abi.new(_abi.MeshLodDesc, logger=lib.logger(), **dataclasses.asdict(self))


class MeshLod(Handle):
    _destroy = "mlod_mesh_lod_destroy"

    @classmethod
    def _create(cls, asset, options: Optional[MeshOptions]) -> "MeshLod":
        lib = asset._lib
        desc = (options or MeshOptions()).to_c(lib)
        handle = ctypes.c_void_p()
        lib.call("mlod_mesh_lod_create", asset._handle, ctypes.byref(desc), _abi.HEADER_VERSION, ctypes.byref(handle))
        lod = cls(lib, handle, asset)
        info = _abi.new(_abi.MeshLodInfo)
        lib.call("mlod_mesh_lod_get_info", handle, ctypes.byref(info))
        lod.info = _abi.as_dict(info)
        return lod

    @property
    def vertex_count(self) -> int:
        return self.info["vertex_count"]

    @property
    def record_count(self) -> int:
        return self.info["record_count"]

    def _vertices(self, fn, width, dtype, out, name, *leading):
        out = output(out, (self.vertex_count, width), dtype, name)
        self._lib.call(fn, self._handle, *leading, out.ctypes.data, self.vertex_count)
        return out

    def positions(self, out: Optional[np.ndarray] = None) -> np.ndarray:
        return self._vertices("mlod_mesh_lod_get_positions", 3, np.float32, out, "positions out")

    def normals(self, out: Optional[np.ndarray] = None) -> np.ndarray:
        return self._vertices("mlod_mesh_lod_get_normals", 3, np.float32, out, "normals out")

    def uv0(self, out: Optional[np.ndarray] = None) -> np.ndarray:
        return self._vertices("mlod_mesh_lod_get_uv0", 2, np.float32, out, "uv0 out")

    def joints(self, influences: int = 4, out: Optional[np.ndarray] = None) -> np.ndarray:
        return self._vertices("mlod_mesh_lod_get_joints", influences, np.uint16, out, "joints out", influences)

    def weights(self, influences: int = 4, out: Optional[np.ndarray] = None) -> np.ndarray:
        return self._vertices("mlod_mesh_lod_get_weights", influences, np.float32, out, "weights out", influences)

    def record(self, record: int) -> Dict[str, Any]:
        out = _abi.new(_abi.MeshRecordInfo)
        self._lib.call("mlod_mesh_lod_get_record", self._handle, record, ctypes.byref(out))
        return _abi.as_dict(out)

    def record_dependencies(self, record: int) -> Tuple[np.ndarray, np.ndarray]:
        """(parents, children) of `record`, uint32 record ids."""
        info = self.record(record)
        parents = np.zeros(info["parent_count"], np.uint32)
        children = np.zeros(info["child_count"], np.uint32)
        self._lib.call("mlod_mesh_lod_get_record_dependencies", self._handle, record, parents.ctypes.data,
                       len(parents), children.ctypes.data, len(children))
        return parents, children

    def shared_level_count(self) -> int:
        out = ctypes.c_uint32()
        self._lib.call("mlod_mesh_lod_get_shared_level_count", self._handle, ctypes.byref(out))
        return out.value

    def shared_level(self, level: int) -> Dict[str, Any]:
        out = _abi.new(_abi.MeshSharedLevel)
        self._lib.call("mlod_mesh_lod_get_shared_level", self._handle, level, ctypes.byref(out))
        return _abi.as_dict(out)

    def shared_level_indices(self, level: int, out: Optional[np.ndarray] = None) -> np.ndarray:
        count = 3 * self.shared_level(level)["triangle_count"]
        out, size = index_output(out, count, "shared_level_indices out")
        self._lib.call("mlod_mesh_lod_write_shared_level_indices", self._handle, level, out.ctypes.data, size,
                       count, None)
        return out

    def shared_level_for_ratio(self, ratio: float) -> int:
        out = ctypes.c_uint32()
        self._lib.call("mlod_mesh_lod_shared_level_for_ratio", self._handle, ratio, ctypes.byref(out))
        return out.value

    def create_state(self) -> "MeshState":
        handle = ctypes.c_void_p()
        self._lib.call("mlod_mesh_state_create", self._handle, _abi.HEADER_VERSION, ctypes.byref(handle))
        return MeshState(self._lib, handle, self)


class MeshState(Handle):
    """One character's mesh: starts at the source mesh (ratio 1)."""
    _destroy = "mlod_mesh_state_destroy"

    def set_triangle_ratio(self, ratio: float) -> None:
        self._lib.call("mlod_mesh_state_set_triangle_ratio", self._handle, ratio)

    def set_triangle_count(self, count: int) -> None:
        self._lib.call("mlod_mesh_state_set_triangle_count", self._handle, count)

    def set_level(self, level: int) -> None:
        self._lib.call("mlod_mesh_state_set_level", self._handle, level)

    def apply(self, record: int) -> None:
        self._lib.call("mlod_mesh_state_apply_record", self._handle, record)

    def undo(self, record: int) -> None:
        self._lib.call("mlod_mesh_state_undo_record", self._handle, record)

    def record_status(self, record: int) -> _abi.RecordStatus:
        out = ctypes.c_uint32()
        self._lib.call("mlod_mesh_state_get_record_status", self._handle, record, ctypes.byref(out))
        return _abi.RecordStatus(out.value)

    def level(self) -> Dict[str, Any]:
        out = _abi.new(_abi.MeshStateLevel)
        self._lib.call("mlod_mesh_state_get_level", self._handle, ctypes.byref(out))
        return _abi.as_dict(out)

    @property
    def triangle_count(self) -> int:
        out = ctypes.c_uint32()
        self._lib.call("mlod_mesh_state_get_triangle_count", self._handle, ctypes.byref(out))
        return out.value

    def indices(self, out: Optional[np.ndarray] = None) -> np.ndarray:
        """The current index buffer: uint32, or uint16 when `out` is a uint16 array."""
        count = 3 * self.triangle_count
        out, size = index_output(out, count, "indices out")
        self._lib.call("mlod_mesh_state_write_indices", self._handle, out.ctypes.data, size, count, None)
        return out

    def active_vertices(self) -> np.ndarray:
        n = ctypes.c_uint32()
        self._lib.call("mlod_mesh_state_get_active_vertices", self._handle, None, 0, ctypes.byref(n))
        out = np.zeros(n.value, np.uint32)
        self._lib.call("mlod_mesh_state_get_active_vertices", self._handle, out.ctypes.data, n.value, None)
        return out

    def set_view_dependent(self, triangle_count: int, eye: Sequence[float],
                           planes: Optional[Sequence[Sequence[float]]] = None) -> None:
        """Select records for an eye in the mesh's model space; `planes`: 6 (a, b, c, d) to cull by."""
        view = _abi.new(_abi.MeshView)
        view.eye[:] = vec3(eye, "eye")
        if planes is not None:
            flat = np.asarray(planes, dtype=np.float32).reshape(-1)
            if flat.size != 24:
                raise ValueError("planes: expected 6 planes of 4 values, got %d values" % flat.size)
            view.planes[:] = flat.tolist()
            view.flags = 1  # MLOD_MESH_VIEW_FRUSTUM
        self._lib.call("mlod_mesh_state_set_view_dependent", self._handle, triangle_count, ctypes.byref(view))
