"""Python binding of mlod over its C ABI (mlod.h, through ctypes; numpy arrays out).

    import mlod
    with mlod.load_asset("samples/assets/cesium-man/CesiumMan.glb") as asset, \\
         asset.create_character_type() as kind, \\
         mlod.Context.for_types([kind], max_characters=100) as crowd:
        ids = [crowd.spawn(position=(1.0 + 2.0 * i, 0.0, 0.0)) for i in range(100)]
        for frame in range(60):
            crowd.begin_frame(eye=(0.0, 1.5, 0.0), dt=1 / 60)
            crowd.update()
        indices = crowd.indices(ids[30])              # uint32, the character's current level
        positions, _ = crowd.skin(ids[30])            # (vertex_buffer_size, 3) float32

The library is found through MLOD_LIBRARY, next to this package, in the repository's build
tree, or by the system loader (mlod.library.candidates()); a failing call raises mlod.Error
with .code (a Result) and the library's message. docs/bindings.md has the rules.
"""
from ._abi import (ALL_CLIPS, HEADER_VERSION, AssetFlags, Budget, CharacterFlags, Eligibility, Isa, Label, SkeletonHold, SkeletonOrder,
                   Layer, MeshCost, MeshMode, Metric, MotionCost, RecordStatus, SampleFlags)
from .asset import Asset, create_asset, load_asset
from .character_type import CharacterType, load_character_type
from .context import Context, Skinned
from .errors import Error, LibraryNotFoundError, Result
from .library import Library, candidates, default_library
from .mesh import MeshLod, MeshOptions, MeshState
from .motion import MotionLod
from .skeleton import ReducedSkeleton, SkeletonLod

__version__ = "0.1.0"
__all__ = ["ALL_CLIPS", "HEADER_VERSION", "Asset", "AssetFlags", "Budget", "CharacterFlags", "CharacterType", "load_character_type", "Context", "Eligibility", "SkeletonHold", "SkeletonOrder",
           "Error", "Isa", "Label", "Layer", "Library", "LibraryNotFoundError", "MeshCost", "MeshLod", "MeshMode",
           "MeshOptions", "MeshState", "Metric", "MotionCost", "MotionLod", "RecordStatus", "ReducedSkeleton", "Result",
           "SampleFlags", "SkeletonLod", "Skinned", "candidates", "create_asset", "default_library", "load_asset"]
