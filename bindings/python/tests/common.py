"""What every test needs, from the environment ctest sets (bindings/python/CMakeLists.txt):
MLOD_LIBRARY, MLOD_ASSETS, MLOD_ABI_LAYOUT, MLOD_SCENARIO_CHECKSUM."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import mlod  # noqa: E402

LIBRARY_PATH = os.environ["MLOD_LIBRARY"]
ASSETS = os.environ["MLOD_ASSETS"]
CESIUM = os.path.join(ASSETS, "cesium-man", "CesiumMan.glb")
_library = None


def library() -> "mlod.Library":
    global _library
    if _library is None:
        _library = mlod.Library(LIBRARY_PATH)
    return _library


_cesium_type = None


def cesium_type() -> "mlod.CharacterType":
    """CesiumMan's default type, built once for the whole run and shared by the tests (building
    is the expensive step); never closed by a test. Its asset stays open with it."""
    global _cesium_type
    if _cesium_type is None:
        _cesium_type = library().load_asset(CESIUM).create_character_type()
    return _cesium_type


def fnv1a64(*arrays) -> int:
    """FNV-1a 64 over the little-endian bytes of each array in turn (docs/bindings.md)."""
    h = 0xCBF29CE484222325
    for a in arrays:
        for byte in a.astype(a.dtype.newbyteorder("<"), copy=False).tobytes():
            h = ((h ^ byte) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h

import logging  # noqa: E402

# The library's messages are asserted through the exceptions; keep them off the test output.
logging.getLogger("mlod").addHandler(logging.NullHandler())
logging.getLogger("mlod").propagate = False
