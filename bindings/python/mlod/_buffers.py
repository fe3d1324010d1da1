"""Output arrays: allocated when none is given, else checked so that the library never
writes past, around or into the wrong kind of caller memory."""
from typing import Optional, Sequence

import numpy as np


def output(out: Optional[np.ndarray], shape: Sequence[int], dtype, name: str) -> np.ndarray:
    """`out` if it is a writeable C-contiguous ndarray of exactly `shape` and `dtype`;
    a new zeroed one when `out` is None; TypeError / ValueError otherwise."""
    shape, dtype = tuple(int(n) for n in shape), np.dtype(dtype)
    if out is None:
        return np.zeros(shape, dtype=dtype)
    if not isinstance(out, np.ndarray):
        raise TypeError("%s: expected a numpy.ndarray, got %s" % (name, type(out).__name__))
    if out.dtype != dtype:
        raise TypeError("%s: dtype %s, expected %s" % (name, out.dtype, dtype))
    if out.shape != shape:
        raise ValueError("%s: shape %s, expected %s" % (name, out.shape, shape))
    if not out.flags.c_contiguous:
        raise ValueError("%s: not C-contiguous (allocate it with order='C' or use numpy.ascontiguousarray)" % name)
    if not out.flags.writeable:
        raise ValueError("%s: the array is read-only" % name)
    return out


def index_output(out: Optional[np.ndarray], count: int, name: str):
    """An index buffer of `count` entries: uint32 by default, uint16 when `out` is uint16.
    Returns (array, index_size in bytes)."""
    if out is not None and isinstance(out, np.ndarray) and out.dtype == np.uint16:
        return output(out, (count,), np.uint16, name), 2
    return output(out, (count,), np.uint32, name), 4


def vec3(value, name: str):
    """Three finite-or-not floats from any sequence (the library validates the values)."""
    v = tuple(float(x) for x in value)
    if len(v) != 3:
        raise ValueError("%s: expected 3 values, got %d" % (name, len(v)))
    return v
