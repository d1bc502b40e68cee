"""Block-wise evaluation of row kernels, so that large batches stay in cache.

Whole-array NumPy code makes every intermediate a fresh array of the batch size; for a
million rotations each of them is megabytes that go out to main memory and back. The
same formulas applied to blocks of a few thousand rows keep every intermediate in the
L2 cache. Element-wise arithmetic does not depend on where a row sits, so the block-wise
result of an element-wise kernel is bit-identical to the whole-array one (tested).

A kernel here is ``kernel(out, *blocks)``: ``blocks[i]`` has shape ``(m, k_i)`` (or
``(1, k_i)`` for an input shared by the whole batch) and ``out`` has shape
``(m, k_out)``; the kernel fills ``out``. :func:`map_rows` flattens the batch, calls the
kernel once for each block and reshapes the result.
"""

from __future__ import annotations

import contextlib
import functools
import threading
import warnings
from collections.abc import Callable, Sequence
from math import prod
from typing import Any, TypeVar

import numpy as np

from rot3d._checks import broadcast_batch

_F = TypeVar("_F", bound=Callable[..., Any])

#: Rows per block: 8192 rows of a few float64 components and a dozen intermediates
#: (64 KiB each) stay inside a 2 MiB L2 cache; smaller blocks pay more per-call overhead.
BLOCK_ROWS = 8192


def _rows(arr: np.ndarray, core: tuple[int, ...], batch: tuple[int, ...], n: int) -> np.ndarray:
    """``arr`` (batch shape broadcastable to ``batch``) as ``(n, k)`` or ``(1, k)``."""
    width = prod(core)
    own = arr.shape[: arr.ndim - len(core)]
    if own == batch:
        return arr.reshape(n, width)
    if prod(own) == 1:
        return arr.reshape(1, width)
    # A partial broadcast such as (3, 1) against (3, 5): materialise it (rare).
    return np.broadcast_to(arr, batch + core).reshape(n, width)


def _batch(inputs: Sequence[np.ndarray], cores: Sequence[tuple[int, ...]],
           names: Sequence[str] | None) -> tuple[int, ...]:
    """The broadcast batch shape of ``inputs``; a ValueError naming the arguments and
    their batch shapes if they do not broadcast."""
    shapes = [a.shape[: a.ndim - len(c)] for a, c in zip(inputs, cores, strict=True)]
    if all(s == shapes[0] for s in shapes):  # the common case, without NumPy's 4 us
        return shapes[0]
    if names is None:
        names = [f"input {i}" for i in range(len(shapes))]
    return broadcast_batch(shapes, names)


def map_rows(
    kernel: Callable[..., None],
    inputs: Sequence[np.ndarray],
    cores: Sequence[tuple[int, ...]],
    out_core: tuple[int, ...],
    block_rows: int = BLOCK_ROWS,
    names: Sequence[str] | None = None,
) -> np.ndarray:
    """Apply a row kernel to broadcast inputs block by block.

    Parameters
    ----------
    kernel : callable
        ``kernel(out, *blocks)`` fills ``out`` of shape ``(m, prod(out_core))`` from
        blocks of shape ``(m, prod(cores[i]))`` or ``(1, prod(cores[i]))``.
    inputs : sequence of numpy.ndarray
        Arrays of shape ``batch_i + cores[i]``; the batch shapes broadcast.
    cores : sequence of tuple of int
        Trailing (per-row) shape of each input; ``()`` for scalars such as angles.
    out_core : tuple of int
        Trailing shape of the output.
    block_rows : int, optional
        Rows per block.
    names : sequence of str, optional
        The arguments' names, for the error raised when the batch shapes do not
        broadcast (by default ``input 0``, ``input 1``, ...).

    Returns
    -------
    numpy.ndarray, shape ``batch + out_core``
    """
    batch = _batch(inputs, cores, names)
    n = prod(batch)
    rows = [_rows(a, c, batch, n) for a, c in zip(inputs, cores, strict=True)]
    out = np.empty((n, prod(out_core)))
    if n <= 2 * block_rows:  # one call: fewer, longer NumPy calls win up to here
        if n:
            kernel(out, *rows)
        return out.reshape(batch + out_core)
    for start in range(0, n, block_rows):
        stop = min(start + block_rows, n)
        kernel(out[start:stop], *(r if r.shape[0] == 1 else r[start:stop] for r in rows))
    return out.reshape(batch + out_core)


_ALIGN = 64  # bytes: a cache line, and the width of an AVX-512 register
_CACHED_SCRATCH = 1 << 20  # float64 entries kept per thread (8 MiB)
_scratch = threading.local()


def scratch(k: int, m: int) -> np.ndarray:
    """``k`` rows of ``m`` float64 scratch entries, each row starting on a 64-byte
    boundary.

    NumPy's own arrays start on 16-byte boundaries; on a CPU with 64-byte vector
    registers, arithmetic on a misaligned row runs at about half the speed (every load
    straddles two cache lines). The memory is reused between calls (one buffer per
    thread), so a kernel must not hold its rows while it calls code that takes rows, and
    must copy its results out before returning.
    """
    stride = _row_stride(m)
    need = k * stride + _ALIGN // 8
    if need > _CACHED_SCRATCH:
        return aligned_rows(k, m)
    cached = getattr(_scratch, "buffer", None)
    if cached is None or cached[0].size < need:
        fresh = np.empty(max(need, _CACHED_SCRATCH // 4))
        # reading the address costs microseconds: once per buffer
        cached = _scratch.buffer = (fresh, (-fresh.ctypes.data % _ALIGN) // 8)
    buf, offset = cached
    return buf[offset : offset + k * stride].reshape(k, stride)[:, :m]


def _row_stride(m: int) -> int:
    """float64 entries between row starts: whole cache lines, plus one so that rows do
    not alias in the cache."""
    return -(-m // 8) * 8 + 8


def aligned_rows(k: int, m: int) -> np.ndarray:
    """``k`` fresh rows of ``m`` float64 entries, each starting on a 64-byte boundary, as
    :func:`scratch` lays them out but not shared with anything."""
    stride = _row_stride(m)
    buf = np.empty(k * stride + _ALIGN // 8)
    offset = (-buf.ctypes.data % _ALIGN) // 8
    return buf[offset : offset + k * stride].reshape(k, stride)[:, :m]


def columns(block: np.ndarray) -> np.ndarray:
    """The components of a ``(m, k)`` block as a ``(k, m)`` array of aligned rows (a
    transposed copy in :func:`scratch` memory), so that the arithmetic runs on
    contiguous memory."""
    cols = scratch(block.shape[1], block.shape[0])
    np.copyto(cols, block.T)
    return cols


def blockwise(
    fn: Callable[..., Any],
    inputs: Sequence[np.ndarray],
    cores: Sequence[tuple[int, ...]],
    out_cores: Sequence[tuple[int, ...]],
    block_rows: int = BLOCK_ROWS,
    names: Sequence[str] | None = None,
) -> Any:
    """Evaluate the whole-array function ``fn(*inputs)`` block by block for large
    batches (its results, one array per entry of ``out_cores``, are returned as a
    tuple when there are several). Small batches call ``fn`` directly. If a block
    raises ValueError, ``fn`` is run on the whole input so that the error is exactly
    the one of the simple path. ``names`` as in :func:`map_rows`."""
    batch = _batch(inputs, cores, names)
    n = prod(batch)
    if n <= 2 * block_rows:
        return fn(*inputs)
    rows = [_rows(a, c, batch, n) for a, c in zip(inputs, cores, strict=True)]
    outs = [np.empty((n,) + tuple(core)) for core in out_cores]
    for start in range(0, n, block_rows):
        stop = min(start + block_rows, n)
        blocks = [(r if r.shape[0] == 1 else r[start:stop]).reshape((-1,) + tuple(c))
                  for r, c in zip(rows, cores, strict=True)]
        try:
            res = fn(*blocks)
        except ValueError:
            fn(*inputs)
            raise
        if len(outs) == 1:
            res = (res,)
        for o, r in zip(outs, res, strict=True):
            o[start:stop] = r
    shaped = tuple(o.reshape(batch + tuple(core)) for o, core in zip(outs, out_cores,
                                                                    strict=True))
    return shaped[0] if len(shaped) == 1 else shaped


def small_batches(*cores: tuple[int, ...], rows: int = 1, warns: bool = False
                  ) -> Callable[[_F], _F]:
    """Serve a batch of one rotation, and batches of up to ``rows`` rotations, by the
    function's single-rotation code, one row at a time, and give the result its batch
    axes back.

    The first ``len(cores)`` positional arguments are the arrays, with trailing shapes
    ``cores`` (``()`` for a scalar such as ``t``). The fast route is taken only when each
    of them is a float64 ``numpy.ndarray`` (or, for a scalar core, a Python float or int)
    that is unbatched or has a batch of one or, for the loop, the batch shape of the
    others; anything else is passed through unchanged. A single rotation and a row of a
    batch give the same bits (tests/test_one_answer.py), so only the time changes: the
    block machinery costs tens of microseconds, a single rotation a few. ``rows`` is the
    measured break-even of each function (its single-rotation time against the block
    code's: ``benchmarks/small_batches.py``). If a row raises, the function runs on the whole
    input, so that the error is the batch's own. ``warns``: the function may warn; a
    loop that warned is run again on the whole input, which warns once for all rows.
    """
    sizes = [prod(core) for core in cores]
    largest = [rows * size for size in sizes]
    one, rank = len(cores) == 1, len(cores[0])

    def decorate(func: _F) -> _F:
        @functools.wraps(func)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            if len(args) < len(cores) or (type(args[0]) is np.ndarray and (
                    args[0].size > largest[0] or (one and args[0].ndim <= rank))):
                return func(*args, **kwargs)  # the common cases first: large, or single
            arrays, rest = args[: len(cores)], args[len(cores) :]
            depth = 0
            every_one = True  # every array unbatched or a batch of one
            shapes = []  # batch shapes of the arrays
            for a, core, size, most in zip(arrays, cores, sizes, largest, strict=True):
                if type(a) is not np.ndarray:
                    if core == () and (type(a) is float or type(a) is int):
                        continue
                    return func(*args, **kwargs)
                extra = a.ndim - len(core)
                if (a.size > most or a.dtype != np.float64 or extra < 0
                        or a.shape[extra:] != core):
                    return func(*args, **kwargs)  # the first test: large batches
                if extra > depth:
                    depth = extra
                if a.size != size:
                    every_one = False
                shapes.append(a.shape[:extra])
            if not depth:
                return func(*args, **kwargs)
            if every_one:  # a batch of one
                batch = (1,) * depth
                result = func(*[a.reshape(core) if type(a) is np.ndarray else a
                                for a, core in zip(arrays, cores, strict=True)],
                              *rest, **kwargs)
                if type(result) is np.ndarray:
                    return result.reshape(batch + result.shape)
                return _with_batch(result, batch)
            # The loop only for arrays of one batch shape: a broadcast argument may
            # select other code (one rotation of many points is one BLAS product).
            batch = shapes[0]
            n = prod(batch)
            if not 1 < n <= rows or any(shape != batch for shape in shapes):
                return func(*args, **kwargs)
            flat = [a.reshape((n,) + core) if type(a) is np.ndarray else None
                    for a, core in zip(arrays, cores, strict=True)]
            try:
                with warnings.catch_warnings(record=True) if warns else _NO_CONTEXT as w:
                    if warns:
                        warnings.simplefilter("always")
                    results = [func(*[a if f is None else f[k]
                                      for a, f in zip(arrays, flat, strict=True)],
                                    *rest, **kwargs) for k in range(n)]
            except (ValueError, TypeError):
                return func(*args, **kwargs)  # raises the batch's own error
            if warns and w:
                return func(*args, **kwargs)  # one warning for the batch
            if isinstance(results[0], tuple):
                return tuple(_with_batch(np.array(part), batch, stacked=True)
                             for part in zip(*results, strict=True))
            return _with_batch(np.array(results), batch, stacked=True)

        return wrapper  # type: ignore[return-value]

    return decorate


_NO_CONTEXT = contextlib.nullcontext()


def _with_batch(result: Any, batch: tuple[int, ...], stacked: bool = False) -> Any:
    """``result`` (or each part of a tuple) reshaped to ``batch`` + its own shape (its
    shape after the first axis if ``stacked``)."""
    if isinstance(result, tuple):
        return tuple(_with_batch(part, batch, stacked) for part in result)
    shape = np.shape(result)[1:] if stacked else np.shape(result)
    return np.reshape(result, batch + shape)
