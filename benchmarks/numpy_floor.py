"""How close can NumPy come? Two lower bounds, timed side by side with the peers.

Not a test: nothing here asserts a time. From the top of a clone, with the peers of
``benchmarks/requirements.txt`` installed::

    python benchmarks/numpy_floor.py

writes ``benchmarks/results/numpy_floor.md`` (and prints it).

1. **The quaternion product.** Any NumPy program for the Hamilton product of N pairs
   has to make its 16 real multiplications per pair in vectorised calls. The fewest
   and cheapest such calls known here are the Cayley-Dickson form in complex
   arithmetic: four complex products, two conjugations and two complex additions
   (``rot3d.quaternion.multiply_kernel``). The *floor* runs exactly these eight calls on
   data already laid out as four contiguous, aligned complex arrays (a layout that no
   caller has: the ``(N, 4)`` rows interleave them), in blocks that stay in cache,
   with no finiteness check. It is compared with numpy-quaternion's product (its C
   loop), objects built inside the call as in ``run.py``. At N = 10^4 the script also
   times the formulations that take fewer NumPy calls, each with its operands built
   beforehand (untimed): the batched product of the 2 x 2 complex SU(2) matrices
   (``rot3d.quaternion_to_su2``), the 4 x 4 matrix of left multiplication by p applied
   to q (``np.matmul`` and ``np.einsum``), ``np.einsum`` over the structure constants,
   and one ``np.vecdot`` of the rows, which makes only a quarter of the
   multiplications. Each result is checked against rot3d's product.
2. **One rotation applied to N points.** SciPy's ``Rotation.apply`` returns the same
   bits as ``R @ v.T`` transposed, one BLAS product. rot3d computes the same product
   and then checks one row of it for NaN and infinity (validation is required by the
   project). The floor is the product alone; the check is also timed on its own, on a
   row of a product computed beforehand.

Timing is ``run.py``'s: each round takes one sample (about 0.02 s of calls) of every
entry in turn; the tables give medians and the median of the per-round ratios.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

# run.py re-executes the process without OpenBLAS overrides (as for the main
# benchmark) and provides its round-robin timer and formatting.
import run as bench

import rot3d
from rot3d import _kernels
from rot3d._blocks import BLOCK_ROWS, aligned_rows
from rot3d.quaternion import rotate_by_matrix

RESULTS = Path(__file__).resolve().parent / "results"
TARGET = 0.02  # seconds per sample, as run.py's default


def _product_floor(n: int) -> Callable[[], None]:
    """The eight complex calls of the Cayley-Dickson product on contiguous aligned
    arrays, block by block (``BLOCK_ROWS`` pairs, as the kernel)."""
    rng = np.random.default_rng(1)
    m = min(n, BLOCK_ROWS)
    rows = aligned_rows(7, 2 * m)  # seven complex rows of m
    a0, a1, b0, b1, o0, o1, t = (r.view(np.complex128) for r in rows)
    for r in (a0, a1, b0, b1):
        r[:] = rng.standard_normal(m) + 1j * rng.standard_normal(m)
    # the block lengths of n pairs: full blocks of m, then the rest
    lengths = [m] * (n // m) + ([n % m] if n % m else [])

    def run() -> None:
        for k in lengths:
            x0, x1, y0, y1, r0, r1, s = (a[:k] for a in (a0, a1, b0, b1, o0, o1, t))
            np.multiply(x0, y0, out=r0)
            np.conjugate(y1, out=s)
            np.multiply(x1, s, out=s)
            np.subtract(r0, s, out=r0)
            np.multiply(x0, y1, out=r1)
            np.conjugate(y0, out=s)
            np.multiply(x1, s, out=s)
            np.add(r1, s, out=r1)

    return run


def _fewer_call_formulations(p: np.ndarray, q: np.ndarray
                             ) -> dict[str, Callable[[], np.ndarray]]:
    """The Hamilton product of the rows of ``p`` and ``q`` in one NumPy call each, with
    the operands built beforehand. Each one is checked against rot3d's product."""
    n = p.shape[0]
    basis = np.eye(4)
    # (p q)_i = sum_j L[i, j] q_j and (p q)_i = sum_jk p_j q_k S[j, k, i]
    left = np.stack([rot3d.quaternion_multiply(p, np.broadcast_to(basis[j], (n, 4)))
                     for j in range(4)], -1)
    structure = np.array([[rot3d.quaternion_multiply(basis[j], basis[k]) for k in range(4)]
                          for j in range(4)])
    # U(p q) = U(p) U(q) for rot3d's SU(2) matrices of the (unit) quaternions
    cp, cq = rot3d.quaternion_to_su2(p), rot3d.quaternion_to_su2(q)
    q_columns = q[:, :, None]
    # name: (the timed call, its result as (N, 4) quaternions)
    formulations: dict[str, tuple[Callable[[], np.ndarray], Callable[..., np.ndarray]]] = {
        "2 x 2 complex matrices, np.matmul": (lambda: np.matmul(cp, cq),
                                              rot3d.su2_to_quaternion),
        "4 x 4 matrix L(p) times q, np.matmul": (lambda: np.matmul(left, q_columns),
                                                 lambda result: result[:, :, 0]),
        "4 x 4 matrix L(p) times q, np.einsum": (lambda: np.einsum("nij,nj->ni", left, q),
                                                 np.asarray),
        "structure constants, np.einsum": (
            lambda: np.einsum("nj,nk,jki->ni", p, q, structure), np.asarray),
    }
    expected = rot3d.quaternion_multiply(p, q)
    for name, (run, as_quaternions) in formulations.items():
        if not np.allclose(as_quaternions(run()), expected, rtol=0, atol=1e-14):
            raise RuntimeError(f"{name} does not compute the Hamilton product")
    timed = {name: run for name, (run, _) in formulations.items()}
    if hasattr(np, "vecdot"):  # NumPy 2
        timed["np.vecdot of the rows (4 of the 16 products)"] = lambda: np.vecdot(p, q)
    return timed


def _table(rows: list[tuple[str, ...]], header: tuple[str, ...]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def product_section(quaternion: object, sizes: list[int], rounds: int) -> str:
    rows, others = [], []
    for n in sizes:
        rng = np.random.default_rng(0)
        p = rot3d.random_quaternions(n, rng)
        q = rot3d.random_quaternions(n, rng)
        entries = {
            "numpy-quaternion": lambda p=p, q=q, nq=quaternion: nq.as_float_array(
                nq.from_float_array(p) * nq.from_float_array(q)),
            "floor": _product_floor(n),
            "rot3d": lambda p=p, q=q: rot3d.quaternion_multiply(p, q),
        }
        fewer = _fewer_call_formulations(p, q) if n == 10_000 else {}
        times = bench.time_round_robin({**entries, **fewer}, rounds, TARGET)
        peer = times["numpy-quaternion"]
        ratio = {k: bench.paired_ratio(v, peer) for k, v in times.items()}
        median = {k: statistics.median(v) for k, v in times.items()}
        rows.append((bench._n_label(n), bench._fmt(median["numpy-quaternion"]),
                     bench._fmt(median["floor"]), f"{ratio['floor']:.2f}",
                     bench._fmt(median["rot3d"]), f"{ratio['rot3d']:.2f}"))
        others += [(bench._n_label(n), name, bench._fmt(median[name]), f"{ratio[name]:.2f}",
                    f"{bench.paired_ratio(times[name], times['floor']):.2f}")
                   for name in fewer]
    text = _table(rows, ("N", "numpy-quaternion", "NumPy floor", "floor / numpy-quaternion",
                         "rot3d", "rot3d / numpy-quaternion"))
    if others:
        text += (
            "\n\nFormulations with fewer NumPy calls, in the same rounds, each with its"
            " operands built beforehand (not timed) and its result checked against"
            " rot3d's. Each call loops over tiny matrices or rows; a ratio to the floor"
            " above 1 means that it is slower than the eight calls.\n\n"
            + _table(others, ("N", "one call", "median", "/ numpy-quaternion",
                              "/ NumPy floor")))
    return text


def rotation_section(n: int, rounds: int) -> str:
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(0)
    q = rot3d.random_quaternions(rng=rng)
    v = rng.standard_normal((n, 3))
    R = rot3d.quaternion_to_matrix(q)
    q_xyzw = np.roll(q, -1)
    row = np.matmul(R, v.T)[0].copy()
    same = np.array_equal(Rotation.from_quat(q_xyzw).apply(v), rot3d.quaternion_rotate(q, v))
    entries = {
        "scipy apply": lambda: Rotation.from_quat(q_xyzw).apply(v),
        "R @ v.T alone": lambda: np.matmul(R, v.T),
        "the check alone (one row)": lambda: _kernels.finite(row),
        "R @ v.T, then the check": lambda: rotate_by_matrix(v, R),
        "rot3d quaternion_rotate": lambda: rot3d.quaternion_rotate(q, v),
    }
    times = bench.time_round_robin(entries, rounds, TARGET)
    base = times["scipy apply"]
    rows = [(name, bench._fmt(statistics.median(t)), f"{bench.paired_ratio(t, base):.2f}")
            for name, t in times.items()]
    return (_table(rows, ("N = " + bench._n_label(n), "median", "/ scipy"))
            + f"\n\nscipy and rot3d return the same bits: {same}.")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=31)
    parser.add_argument("--no-write", action="store_true")
    args = parser.parse_args(argv)
    try:
        import quaternion
    except ImportError:
        print("numpy-quaternion is missing: pip install -r benchmarks/requirements.txt")
        return 1
    load = os.getloadavg()
    parts = [
        "# How close NumPy can come: two lower bounds",
        "",
        f"Measured {time.strftime('%Y-%m-%dT%H:%M:%S')} on "
        f"{bench._cpu_name()} ({os.cpu_count()} cores), "
        f"numpy {np.__version__}; load average before "
        f"{load[0]:.2f}, {load[1]:.2f}, {load[2]:.2f}. Command: "
        "python benchmarks/numpy_floor.py. Medians of "
        f"{args.rounds} rounds of samples of about {TARGET} s; ratios are medians of"
        " per-round ratios.",
        "",
        "The quaternion product. The NumPy floor is the eight vectorised complex calls"
        " that the Hamilton product needs at least (four products, two conjugations, two"
        " additions), on contiguous aligned complex arrays in cache-sized blocks, with no"
        " layout change and no check. A floor above 1.5 means that a NumPy program made of"
        " these calls cannot come within 1.5 times numpy-quaternion's C loop.",
        "",
        product_section(quaternion, [10_000, 1_000_000], args.rounds),
        "",
        "One rotation applied to N points. SciPy's apply is one BLAS product; rot3d"
        " computes the same product and checks one row of it for NaN and infinity.",
        "",
        rotation_section(1_000_000, args.rounds),
        "",
    ]
    text = "\n".join(parts)
    print(text)
    if not args.no_write:
        RESULTS.mkdir(exist_ok=True)
        (RESULTS / "numpy_floor.md").write_text(text, encoding="utf-8")
        print(f"wrote {RESULTS / 'numpy_floor.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
