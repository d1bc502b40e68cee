"""rot3d._blocks: aligned scratch rows and block-wise evaluation."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from rot3d import _blocks


@pytest.mark.parametrize("k, m", [(1, 1), (4, 7), (15, 8192), (26, 10000), (3, 200_000)])
def test_scratch_rows_are_aligned_and_do_not_overlap(k, m):
    rows = _blocks.scratch(k, m)
    assert rows.shape == (k, m)
    for row in rows:
        assert row.ctypes.data % 64 == 0
        assert row.flags.c_contiguous
    rows[...] = np.arange(k)[:, None]  # every row its own memory
    np.testing.assert_array_equal(rows[:, -1], np.arange(k))


def test_scratch_memory_is_reused_and_large_requests_are_not_cached():
    a = _blocks.scratch(4, 1000)
    b = _blocks.scratch(4, 1000)
    assert a.ctypes.data == b.ctypes.data
    m = _blocks._CACHED_SCRATCH // 2  # two rows of it exceed the cached size
    assert not np.shares_memory(_blocks.scratch(2, m), _blocks.scratch(2, m))


def test_scratch_memory_is_one_buffer_per_thread():
    seen = []
    thread = threading.Thread(target=lambda: seen.append(_blocks.scratch(3, 10)))
    thread.start()
    thread.join()
    assert not np.shares_memory(seen[0], _blocks.scratch(3, 10))


def test_map_rows_broadcasts_and_blocks():
    def kernel(out, a, b):
        np.add(a, b, out=out)

    n = 2 * _blocks.BLOCK_ROWS + 5
    a = np.arange(3.0 * n).reshape(n, 3)
    b = np.array([10.0, 20.0, 30.0])
    got = _blocks.map_rows(kernel, [a, b], [(3,), (3,)], (3,))
    np.testing.assert_array_equal(got, a + b)
    small = _blocks.map_rows(kernel, [a[:2].reshape(2, 1, 3), b], [(3,), (3,)], (3,))
    assert small.shape == (2, 1, 3)
