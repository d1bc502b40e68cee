"""Where a loop over the single-rotation code beats the block code, per function.

Run from the repository root::

    python benchmarks/small_batches.py     # -> benchmarks/results/small_batches.md

rot3d serves batches of up to ``rows`` rotations (the argument of
``rot3d._blocks.small_batches`` on each function) by calling its single-rotation code
once per row; larger batches run the block code. For every decorated function this
times, paired in rounds: one rotation; the block code at N = 2, 4, 6, 8, 12 (the
function beneath the decorator, which has no loop); the public function at the same N
(the loop up to ``rows``, the block code above). The break-even is the largest N at
which the loop was faster than the block code. Nothing here asserts anything.
"""

from __future__ import annotations

import os
import statistics
import sys
import time
import timeit
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

# run.py re-executes the process without OpenBLAS overrides (as for the main
# benchmark) and names the processor.
import run as bench  # noqa: E402

import rot3d
from rot3d import _blocks

SIZES = (2, 4, 6, 8, 12)
ROUNDS = 7
RESULTS = Path(__file__).resolve().parent / "results" / "small_batches.md"


def _inputs() -> dict:
    rng = np.random.default_rng(42)
    n = max(SIZES)
    q, p = rot3d.random_quaternions(n, rng), rot3d.random_quaternions(n, rng)
    v, t = rng.standard_normal((n, 3)), rng.uniform(0, 1, n)
    angles, R = rng.uniform(-3, 3, (n, 3)), rot3d.quaternion_to_matrix(q)
    xyz = {"extrinsic": True}
    return {
        "quaternion_multiply": ((p, q), {}),
        "quaternion_normalize": ((2.0 * q,), {}),
        "quaternion_canonical": ((-q,), {}),
        "quaternion_rotate": ((q, v), {}),
        "quaternion_distance": ((p, q), {}),
        "quaternion_to_matrix": ((q,), {}),
        "matrix_to_quaternion": ((R,), {}),
        "rotvec_to_quaternion": ((v,), {}),
        "quaternion_to_rotvec": ((q,), {}),
        "slerp": ((p, q, t), {}),
        "matrix_to_axis_angle": ((R,), {}),
        "rotvec_to_matrix": ((v,), {}),
        "matrix_to_rotvec": ((R,), {}),
        "euler_to_matrix": ((angles, "xyz"), xyz),
        "euler_to_quaternion": ((angles, "xyz"), xyz),
        "quaternion_to_euler": ((q, "xyz"), xyz),
        "matrix_to_euler": ((R, "xyz"), xyz),
    }


def _beneath_loop(fn):
    """The function that the small_batches wrapper of ``fn`` calls (no loop)."""
    f = fn
    while hasattr(f, "__wrapped__"):
        if f.__code__ is _blocks.small_batches((4,))(lambda q: q).__code__:
            return f.__wrapped__
        f = f.__wrapped__
    raise LookupError(f"{fn.__name__} is not decorated with small_batches")


def _rows_setting(fn) -> int:
    f = fn
    while hasattr(f, "__wrapped__"):
        cells = dict(zip(f.__code__.co_freevars, f.__closure__ or (), strict=True))
        if "rows" in cells and "warns" in cells:
            return cells["rows"].cell_contents
        f = f.__wrapped__
    raise LookupError(fn.__name__)


def _time(f, number: int) -> float:
    return timeit.timeit(f, number=number) / number * 1e6


def main() -> None:
    warnings.simplefilter("ignore")  # gimbal lock does not occur; nothing else warns
    lines = [
        "# Small batches: the loop over single rotations against the block code",
        "",
        f"Measured {time.strftime('%Y-%m-%dT%H:%M:%S')} on {bench._cpu_name()} "
        f"({os.cpu_count()} cores), numpy {np.__version__}; load average before "
        "{:.2f}, {:.2f}, {:.2f}. Command: python benchmarks/small_batches.py. ".format(
            *os.getloadavg())
        + f"Medians of {ROUNDS} paired rounds, microseconds. "
        "'block N': the block code; 'public N': the public function (the loop up to "
        "rows, else the block code); rows: the setting in rot3d.",
        "",
        "| function | rows | one | " + " | ".join(f"block {n} | public {n}" for n in SIZES)
        + " | break-even |",
        "|---|---" + "|---" * (1 + 2 * len(SIZES)) + "|---|",
    ]
    for name, (args, kwargs) in _inputs().items():
        fn = getattr(rot3d, name)
        raw = _beneath_loop(fn)
        one = [a[0] if isinstance(a, np.ndarray) else a for a in args]
        calls = {"one": lambda fn=fn, one=one, kw=kwargs: fn(*one, **kw)}
        for n in SIZES:
            cut = [a[:n] if isinstance(a, np.ndarray) else a for a in args]
            calls[f"block {n}"] = lambda f=raw, cut=cut, kw=kwargs: f(*cut, **kw)
            calls[f"public {n}"] = lambda f=fn, cut=cut, kw=kwargs: f(*cut, **kw)
        samples: dict = {key: [] for key in calls}
        for _ in range(ROUNDS):
            for key, call in calls.items():
                samples[key].append(_time(call, 200))
        med = {key: statistics.median(v) for key, v in samples.items()}
        even = max([n for n in SIZES if n * med["one"] < med[f"block {n}"]], default=1)
        cells = " | ".join(f"{med[f'block {n}']:.1f} | {med[f'public {n}']:.1f}"
                           for n in SIZES)
        lines.append(f"| {name} | {_rows_setting(fn)} | {med['one']:.1f} | {cells} | {even} |")
        print(lines[-1], flush=True)
    lines += ["", "break-even: the largest N with N times the single-rotation time below "
              "the block code's (the loop adds a few microseconds of its own)."]
    RESULTS.write_text("\n".join(lines) + "\n")
    print(f"wrote {RESULTS}")


if __name__ == "__main__":
    main()
