"""Finding and loading libmlod, the log hook, and the checked call every object goes through."""
import ctypes
import glob
import logging
import os
import sys
import threading
import weakref
from typing import List, Optional

from . import _abi
from .errors import Error, LibraryNotFoundError, Result

_log = logging.getLogger("mlod")
_PY_LEVELS = {0: logging.ERROR, 1: logging.WARNING, 2: logging.INFO}
_NAMES = {"win32": ["mlod.dll"], "darwin": ["libmlod.0.dylib", "libmlod.dylib"]}.get(
    sys.platform, ["libmlod.so.0", "libmlod.so"])


def candidates() -> List[str]:
    """Where Library() looks, in order: $MLOD_LIBRARY; next to this package; a CMake build
    tree of the repository this package sits in (build/*/capi); then the system loader."""
    here = os.path.dirname(os.path.abspath(__file__))
    found = []
    env = os.environ.get("MLOD_LIBRARY")
    if env:
        found.append(env)
    found += [os.path.join(here, name) for name in _NAMES]
    repo = os.path.normpath(os.path.join(here, "..", "..", ".."))
    for build in sorted(glob.glob(os.path.join(repo, "build", "*", "capi"))):
        found += [os.path.join(build, name) for name in _NAMES]
    found += _NAMES  # bare names: the dynamic loader's own search (LD_LIBRARY_PATH, ldconfig)
    return found


def _open(path: Optional[str]) -> ctypes.CDLL:
    tried = []
    for candidate in ([path] if path else candidates()):
        if os.sep in candidate and not os.path.exists(candidate):
            tried.append("%s (no such file)" % candidate)
            continue
        try:
            return ctypes.CDLL(candidate)
        except OSError as e:
            tried.append("%s (%s)" % (candidate, e))
    raise LibraryNotFoundError("libmlod not found; set MLOD_LIBRARY to its path. Tried:\n  " + "\n  ".join(tried))


class Library:
    """The loaded libmlod. Every object created through it logs through Python's `logging`
    ("mlod" logger) and its failures raise Error with the message the library logged on the
    failing thread."""

    def __init__(self, path: Optional[str] = None):
        self._lib = _open(path)
        self.path = self._lib._name
        for name, (restype, argtypes) in _abi.SIGNATURES.items():
            fn = getattr(self._lib, name, None)
            if fn is None:
                raise LibraryNotFoundError("%s lacks %s: a library older than this binding" % (self.path, name))
            fn.restype, fn.argtypes = restype, argtypes
        self._messages = threading.local()
        self._log_fn = _abi.LOG_FN(self._on_log)  # alive as long as the Library (C keeps the pointer)
        self.version = self._lib.mlod_get_version()
        if self.version >> 22 != _abi.VERSION_MAJOR or self.version < _abi.HEADER_VERSION:
            raise Error(Result.VERSION_MISMATCH, "mlod_get_version",
                        "%s is version %#x, the binding needs major %d at least %#x" %
                        (self.path, self.version, _abi.VERSION_MAJOR, _abi.HEADER_VERSION))

    def _on_log(self, level, message, _user):
        text = message.decode("utf-8", "replace")
        if level == 0 or (level == 1 and not getattr(self._messages, "last", "")):
            self._messages.last = text  # the error explains the failure; a warning only if no error
        _log.log(_PY_LEVELS.get(level, logging.INFO), "%s", text)

    def logger(self):
        return _abi.Logger(self._log_fn, None)

    def call(self, name: str, *args) -> None:
        """Call `name`; raise Error with the logged message when it does not return MLOD_OK."""
        self._messages.last = ""
        code = getattr(self._lib, name)(*args)
        if code != 0:
            message = self._messages.last or self._lib.mlod_result_string(code).decode()
            raise Error(code, name, message)

    def result_string(self, code: int) -> str:
        return self._lib.mlod_result_string(code).decode()

    def load_asset(self, path, resample_rate: float = 0.0, bvh_unit_metres: float = 0.0, limits=None):
        """Load a glTF 2.0 or BVH file (mlod_asset_load); see mlod.asset.load_asset."""
        from .asset import Asset
        return Asset._load(self, path, resample_rate, bvh_unit_metres, limits)

    def create_asset(self, joint_parents, bind_pose, **arrays):
        """An asset from host arrays (mlod_asset_create); see mlod.asset.create_asset."""
        from .asset import Asset
        return Asset._create(self, joint_parents, bind_pose, **arrays)


_default: Optional[Library] = None


def default_library() -> Library:
    """The Library found by the default search (created on first use)."""
    global _default
    if _default is None:
        _default = Library()
    return _default


class Handle:
    """A C object: closed by close(), the with-statement or garbage collection. Children
    (states of a build, contexts of an asset) keep their parent alive and are closed first."""
    _destroy = ""

    def __init__(self, lib: Library, handle: ctypes.c_void_p, parent: Optional["Handle"] = None):
        self._lib, self._h, self._parent = lib, handle, parent
        self._children = weakref.WeakSet()
        if parent is not None:
            parent._children.add(self)

    @property
    def _handle(self) -> ctypes.c_void_p:
        if not self._h:
            raise ValueError("%s is closed" % type(self).__name__)
        return self._h

    @property
    def closed(self) -> bool:
        return not self._h

    def close(self) -> None:
        """Destroy the C object (and every child first); later calls raise ValueError."""
        for child in list(self._children):
            child.close()
        if self._h:
            handle, self._h = self._h, None
            self._lib.call(self._destroy, handle)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self):
        try:
            if self._h:
                self.close()
        except Exception:  # interpreter shutdown: nothing left to report to
            pass
