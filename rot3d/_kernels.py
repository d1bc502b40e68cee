"""Machinery of the fast paths: input preparation, the finiteness check, the simple
path's errors and the sum of squares, shared by the block kernels and the Python-float
single-rotation code. The kernels themselves live with their formulas, in the
representation modules (:mod:`rot3d.quaternion`, :mod:`rot3d.axis_angle`,
:mod:`rot3d.matrix`); this module imports none of them.

The block kernels work on cache-sized blocks of a few thousand rows, in aligned scratch
rows (:func:`rot3d._blocks.scratch`) and into preallocated buffers (``out=``). What makes
them fast on this kind of hardware, each measured:

- contiguous, 64-byte aligned operands (about twice the speed of NumPy's own 16-byte
  aligned temporaries on AVX-512 hardware);
- no NumPy arithmetic into strided output columns (several times slower than into
  contiguous rows): results that are linear in a few products (a rotation matrix, the
  Hamilton product, Markley's matrix) are assembled by one small BLAS matrix product
  that writes the output rows directly;
- no per-element branches (``np.where`` or masked writes on random data): signs are
  products with +-1, selections sums of products with one-hot weights;
- ``tan`` instead of ``sin`` and ``cos`` (where NumPy dispatches its AVX-512 kernels,
  float64 ``tan`` is vectorised and ``sin`` and ``cos`` are not; on AVX2-only CPUs
  ``tan`` is no faster, and the choice costs nothing there).

Element-wise kernels perform the operations of the simple whole-array formulas in the
same order, so they give the same bits. The BLAS-assembled ones round differently (by
an ulp or two; the tests compare both with 100-bit references). Each scalar path
performs the simple formulas on Python floats.

Validation stays: every kernel rejects non-finite input, and the matrix kernels check
orthogonality and ``det R > 0`` per block. When a check fails, the original whole-array
check is run, so that the error message is exactly the one of the simple path; rows
that need care (zero, subnormal or huge quaternions) are handed to the general code.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from rot3d import _checks

_mul, _add, _sub, _div = np.multiply, np.add, np.subtract, np.divide
_SAFE_MIN = _checks._SAFE_SQUARED_MIN
_SAFE_MAX = _checks._SAFE_SQUARED_MAX


#: Rows up to which a kernel may trade its branch-free per-row form (many NumPy calls on
#: rows of scratch memory, fastest for large blocks) for fewer, wider calls (gathers and
#: argmax, which branch per element but cost one call each); both give the same bits.
#: Measured on the AMD EPYC of the benchmark files (us, small form / per-row form):
#: rotation check 18 / 35 at 100 rows, 26 / 42 at 512, 71 / 61 at 2048; Markley's row
#: selection 8 / 31, 23 / 36, 74 / 50.
SMALL_BLOCK = 512


def prepare(x: Any, name: str, core: tuple[int, ...]) -> np.ndarray:
    """A float64 array with trailing shape ``core``, not yet checked for finiteness
    (the kernels check each block). Errors are those of the simple path: a non-finite
    value is reported before a wrong shape, as :func:`rot3d._checks.as_float_array`
    followed by :func:`rot3d._checks.check_trailing_shape` would."""
    arr = _checks.as_real_array(x, name)
    k = len(core)
    if arr.ndim < k or arr.shape[arr.ndim - k :] != core:
        _checks.as_float_array(arr, name)
        _checks.check_trailing_shape(arr, core, name)
    return arr


#: ``np.vecdot`` (NumPy 2): one BLAS dot product per row of a 2-D array.
_vecdot = getattr(np, "vecdot", None)

#: OpenBLAS computes a dot product of more than 10,000 entries on several threads. On a
#: busy machine each such call waits for a core (measured: a 10^6-entry check 50 times
#: slower under load), so long dot products are cut into rows of this many entries,
#: each one a single-threaded BLAS call of one ``np.vecdot``.
DOT_PIECE = 8192


def finite(a: np.ndarray) -> bool:
    """True if every entry of the non-empty float64 array ``a`` is finite.

    One pass of BLAS dot products: the sum of the squares is NaN or infinite if any
    entry is (the squares are not negative, so nothing cancels). Only if it is, ``min``
    and ``max`` tell a real NaN or infinity from finite entries whose squares overflow
    (above 1e154). No temporary; measured two to three times faster than
    ``np.add.reduce``, which adds one element per cycle."""
    with np.errstate(over="ignore", invalid="ignore"):
        if a.flags.c_contiguous:
            total = _sum_of_squares_flat(a.reshape(-1))
        elif _vecdot is not None and a.ndim == 2 and a.strides[1] == a.itemsize:
            total = np.add.reduce(_vecdot(a, a))  # rows of scratch memory
        else:
            total = np.add.reduce(a, axis=None)
        if np.isfinite(total):
            return True
    return bool(np.isfinite(a.min()) and np.isfinite(a.max()))


#: Rows (or columns) per BLAS call of the kernels' small matrix products. OpenBLAS
#: computes a product of at most 2^18 multiply-adds on one thread, and 2048 x 10 x 9
#: stays below that; a multi-threaded product waits for a free core on a busy machine
#: (measured: matrix -> quaternion at N = 10^4 19 times slower than SciPy under load).
PRODUCT_ROWS = 2048


def product_into(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> None:
    """``out = a @ b`` for a long ``(m, k)`` ``a`` and a small ``(k, n)`` ``b``, or a
    small ``(n, k)`` ``a`` and a long ``(k, m)`` ``b``, in pieces of
    :data:`PRODUCT_ROWS` along the long axis. The kernels' products have coefficients 0
    and +-1 and at most two non-zero terms per entry, so the pieces round as one
    product would."""
    if a.shape[0] >= b.shape[1]:
        for start in range(0, a.shape[0], PRODUCT_ROWS):
            stop = start + PRODUCT_ROWS
            np.matmul(a[start:stop], b, out=out[start:stop])
    else:
        for start in range(0, b.shape[1], PRODUCT_ROWS):
            stop = start + PRODUCT_ROWS
            np.matmul(a, b[:, start:stop], out=out[:, start:stop])


def _sum_of_squares_flat(flat: np.ndarray) -> Any:
    """``flat @ flat`` for a contiguous 1-D array, by single-threaded BLAS calls (see
    :data:`DOT_PIECE`)."""
    pieces = flat.size // DOT_PIECE
    if pieces < 2 or _vecdot is None:
        return np.dot(flat, flat)
    head = flat[: pieces * DOT_PIECE].reshape(pieces, DOT_PIECE)
    tail = flat[pieces * DOT_PIECE :]
    return np.add.reduce(_vecdot(head, head)) + np.dot(tail, tail)


def plain_or_zero(sq: np.ndarray) -> bool:
    """Whether every squared norm in ``sq`` is 0 or in ``[_SAFE_MIN, _SAFE_MAX]`` (the
    test after the cheaper ``min``/``max`` one failed; False for NaN)."""
    return bool((((sq >= _SAFE_MIN) & (sq <= _SAFE_MAX)) | (sq == 0)).all())


def _fail(check: Callable[[], Any]) -> None:
    """Run the simple path's whole-array check, which raises its own error."""
    check()
    raise ValueError("invalid input")  # not reached: the check raises


def _sum_of_squares(c: np.ndarray, sq: np.ndarray, tmp: np.ndarray) -> np.ndarray:
    """``c[0]**2 + c[1]**2 + ...`` of the ``(k, m)`` columns ``c`` into ``sq``: the ``k``
    squares in one call into the ``(k, m)`` scratch ``tmp``, then summed left to right,
    as :func:`rot3d._checks.squared_norm`."""
    with np.errstate(over="ignore"):  # an overflow to inf is detected by the callers
        _mul(c, c, out=tmp)
        _add(tmp[0], tmp[1], out=sq)
        for k in range(2, c.shape[0]):
            _add(sq, tmp[k], out=sq)
    return sq


#: ``out = cols.T @ I`` writes the rows of ``out`` from finite columns exactly
#: (``x * 1 + 0 + ...``), twice as fast as NumPy's transposing copy. Non-finite columns
#: must take the copy: ``inf * 0`` would spread NaN to the other entries.
_IDENTITY_3 = np.eye(3)


_IDENTITY_4 = np.eye(4)


def single_floats_finite(x: Any, n: int) -> list[float] | None:
    """``single_floats(x, n)`` when all are finite, else None."""
    v = _checks.single_floats(x, n)
    return v if v is not None and _checks.all_finite(v) else None


def single_rotation_vector(v: Any) -> tuple[float, float, float, float] | None:
    """``x, y, z`` and ``|v|^2`` of one rotation vector as Python floats when it is the
    zero vector (``|v|^2 == 0``) or its squared norm lies in ``[_SAFE_MIN, _SAFE_MAX]``
    (the rows the kernels compute); else None (extreme or non-finite: the array path)."""
    vec = _checks.single_floats(v, 3)
    if vec is None:
        return None
    x, y, z = vec
    sq = x * x + y * y + z * z
    if x == 0.0 and y == 0.0 and z == 0.0:
        return x, y, z, 0.0
    if not _SAFE_MIN <= sq <= _SAFE_MAX:  # also False for NaN
        return None
    return x, y, z, sq
