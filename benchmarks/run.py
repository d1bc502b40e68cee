"""rot3d against scipy, numpy-quaternion, quaternionic, pytransform3d and transforms3d.

Run from the repository root (after ``pip install -r benchmarks/requirements.txt``)::

    python benchmarks/run.py            # the full table -> benchmarks/results/latest.{md,json}
    python benchmarks/run.py --quick    # N up to 10^4, fewer repeats -> results/quick.{md,json}
    python benchmarks/run.py --blas-threads 1   # one BLAS thread -> results/latest_blas1.*
    python benchmarks/run.py --busy     # every core kept busy -> results/latest_busy.*

N = 1 is one rotation without a batch axis (shapes (4,), (3, 3)); "1 (batch)" the same
with a batch axis of length one (shapes (1, 4), (1, 3, 3)); then 2, 10, ..., 10^6.

Every implementation is timed in its native layout (scipy: scalar-last quaternions in a
``Rotation``; numpy-quaternion and quaternionic: their quaternion arrays; the others:
scalar-first float arrays), with the construction of its objects from plain arrays
included, in one process. Each measurement warms up first, then the implementations are
timed round-robin (one sample of each per round) so that a slow moment of a shared
machine hits all of them alike; the table gives the median and the **paired** ratio
rot3d/peer (the median over rounds of the per-round ratio). A memory-bandwidth floor, a
copy of as many bytes as the operation reads and writes, tells how far each figure is
from the physical limit. This is a benchmark, not a test: nothing here asserts a time.

Per-element libraries (transforms3d, the per-element functions of pytransform3d) and the
eigen-decomposition paths are run only up to ``--max-loop-n`` elements (Python loops).
The article's reference code (eigen-decomposition per matrix, a Python quaternion class)
is timed at N = 1000 as the baseline this project replaces.
"""

from __future__ import annotations

import argparse
import contextlib
import datetime as _dt
import gc
import importlib
import json
import os
import platform
import signal
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

_OPENBLAS_VARS = ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE")
#: set to K by ``--blas-threads K`` before NumPy (and its BLAS) is loaded
_THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _blas_threads_arg(argv: list[str]) -> str | None:
    """The value of ``--blas-threads`` in ``argv`` (read before argparse runs)."""
    for i, arg in enumerate(argv):
        if arg == "--blas-threads" and i + 1 < len(argv):
            return argv[i + 1]
        if arg.startswith("--blas-threads="):
            return arg.split("=", 1)[1]
    return None


def _reexec_without_openblas_overrides() -> list[str]:
    """OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE (set on some machines for old OpenBLAS builds)
    slow a current NumPy down. Unset both for this benchmark process only. With
    ``--blas-threads K``, also set OPENBLAS_NUM_THREADS, OMP_NUM_THREADS and
    MKL_NUM_THREADS to K: the process is re-executed with that environment, so that the
    BLAS library starts with K threads (the report records the threads it then has)."""
    if os.environ.get("_ROT3D_BENCH_EXEC"):
        return [s for s in os.environ.get("_ROT3D_BENCH", "").split(",") if s]
    found = [] if "--keep-openblas-env" in sys.argv else [
        v for v in _OPENBLAS_VARS if v in os.environ]
    threads = _blas_threads_arg(sys.argv)
    env = {k: v for k, v in os.environ.items() if k not in found}
    if threads is not None and threads.isdigit() and int(threads) > 0:
        env.update(dict.fromkeys(_THREAD_VARS, threads))
    if found or env != dict(os.environ):
        env["_ROT3D_BENCH"] = ",".join(f"{v}={os.environ[v]}" for v in found)
        env["_ROT3D_BENCH_EXEC"] = "1"
        os.execve(sys.executable, [sys.executable, *sys.argv], env)
    return []


_UNSET_OPENBLAS = _reexec_without_openblas_overrides()

import numpy as np  # noqa: E402  (after the environment is settled)

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(1, str(Path(__file__).resolve().parent.parent))

import article_reference  # noqa: E402

import rot3d  # noqa: E402

PEERS = {
    "scipy": "scipy",
    "numpy-quaternion": "quaternion",
    "quaternionic": "quaternionic",
    "pytransform3d": "pytransform3d",
    "transforms3d": "transforms3d",
}


def _load(module: str) -> Any:
    try:
        return importlib.import_module(module)
    except ImportError:
        return None


# ----------------------------------------------------------------------------- data


@dataclass
class Data:
    """Inputs of size N shared by all implementations (each gets its native layout)."""

    n: int
    q: np.ndarray  # (N, 4) canonical unit quaternions, scalar first
    p: np.ndarray  # (N, 4) more of them
    q_xyzw: np.ndarray
    p_xyzw: np.ndarray
    R: np.ndarray  # (N, 3, 3)
    euler: np.ndarray  # (N, 3) x-y-z extrinsic angles (scipy "xyz")
    rotvec: np.ndarray  # (N, 3)
    points: np.ndarray  # (N, 3)
    t: np.ndarray  # (N,) slerp parameters
    targets: np.ndarray  # (N, 3): the points rotated by the first rotation, plus noise
    batch: bool = True  # False: one rotation without a batch axis (N = 1 only)
    extra: dict = field(default_factory=dict)


#: The sizes of the default run: (N, batched). (1, False) is one rotation without a
#: batch axis (shapes (4,), (3, 3), ...; "N = 1" in the tables), (1, True) a batch of one
#: (shapes (1, 4), (1, 3, 3), ...; "N = 1 (batch)").
DEFAULT_SIZES = [(1, False), (1, True), (2, True), (10, True), (100, True), (1000, True),
                 (10**4, True), (10**6, True)]


def parse_sizes(text: str) -> list[tuple[int, bool]]:
    """``--sizes``: comma-separated N; ``1`` is the single rotation, ``1b`` (or ``1batch``)
    the batch of one; ``1e4`` etc. are accepted."""
    sizes = []
    for token in text.split(","):
        token = token.strip().lower()
        if not token:
            continue
        if token in ("1b", "1batch", "1(batch)"):
            sizes.append((1, True))
            continue
        n = int(float(token))
        if n < 1:
            raise argparse.ArgumentTypeError(f"N must be at least 1, got {token}")
        sizes.append((n, n > 1))
    return sizes


def make_data(n: int, seed: int = 12345, batch: bool | None = None) -> Data:
    """N = 1 without ``batch`` is one rotation (shapes (4,), (3, 3), ...: no batch axis),
    as a user with a single rotation would call; ``batch=True`` and larger N are batches
    (N = 1: shapes (1, 4), (1, 3, 3), ...)."""
    batch = n > 1 if batch is None else batch or n > 1
    rng = np.random.default_rng(seed)
    size = n if batch else None
    q = rot3d.random_quaternions(size, rng)
    p = rot3d.random_quaternions(size, rng)
    R = rot3d.quaternion_to_matrix(q)
    euler = rot3d.matrix_to_euler(R, "xyz", extrinsic=True)
    points = rng.standard_normal(q.shape[:-1] + (3,))
    targets = rot3d.quaternion_rotate(first(q), points) + 0.01 * rng.standard_normal(
        points.shape)
    return Data(n=n, q=q, p=p, q_xyzw=np.ascontiguousarray(np.roll(q, -1, axis=-1)),
                p_xyzw=np.ascontiguousarray(np.roll(p, -1, axis=-1)), R=R, euler=euler,
                rotvec=rot3d.quaternion_to_rotvec(q), points=points,
                t=rng.random(size) if size else float(rng.random()), targets=targets,
                batch=batch)


def each(a: np.ndarray, core: int = 1) -> Any:
    """The elements of a batch for per-element loops (a single element as a batch of one)."""
    return a[None] if a.ndim == core else a


def first(a: np.ndarray, core: int = 1) -> np.ndarray:
    """One element: the first of a batch, or the single one."""
    return a if a.ndim == core else a[0]


# ------------------------------------------------------------------------ operations


@dataclass
class Impl:
    name: str  # "rot3d" or a peer
    make: Callable[[Data], Callable[[], Any]]
    note: str = ""
    loop: bool = False  # a Python loop over elements (run only up to --max-loop-n)


@dataclass
class Operation:
    key: str
    title: str
    row_floats: tuple[int, int]  # float64 values read and written per element
    impls: list[Impl]
    note: str = ""
    scipy_name: str | None = "scipy"  # the scipy entry the goal compares against


def _operations(mods: dict[str, Any]) -> list[Operation]:
    sp = mods.get("scipy")
    Rot = importlib.import_module("scipy.spatial.transform").Rotation if sp else None
    nq = mods.get("numpy-quaternion")
    qn = mods.get("quaternionic")
    pt = mods.get("pytransform3d")
    t3 = mods.get("transforms3d")
    br = importlib.import_module("pytransform3d.batch_rotations") if pt else None
    pr = importlib.import_module("pytransform3d.rotations") if pt else None
    if t3:
        t3q = importlib.import_module("transforms3d.quaternions")
        t3e = importlib.import_module("transforms3d.euler")
        t3a = importlib.import_module("transforms3d.axangles")
    ops: list[Operation] = []

    def add(key: str, title: str, floats: tuple[int, int], impls: list[Impl | None],
            note: str = "", scipy_name: str | None = "scipy") -> None:
        ops.append(Operation(key, title, floats, [i for i in impls if i is not None], note,
                             scipy_name))

    def peer(cond: Any, name: str, make: Callable, note: str = "", loop: bool = False
             ) -> Impl | None:
        return Impl(name, make, note, loop) if cond else None

    add("quat_to_matrix", "quaternion -> matrix", (4, 9), [
        Impl("rot3d", lambda d: lambda: rot3d.quaternion_to_matrix(d.q)),
        peer(sp, "scipy", lambda d: lambda: Rot.from_quat(d.q_xyzw).as_matrix()),
        peer(nq, "numpy-quaternion",
             lambda d: lambda: nq.as_rotation_matrix(nq.from_float_array(d.q))),
        peer(qn, "quaternionic", lambda d: lambda: qn.array(d.q).to_rotation_matrix),
        peer(pt, "pytransform3d", lambda d: lambda: br.matrices_from_quaternions(d.q)),
        peer(t3, "transforms3d", lambda d: lambda: [t3q.quat2mat(x) for x in each(d.q)], loop=True),
    ])
    add("matrix_to_quat_checked", "matrix -> quaternion, input checked", (9, 4), [
        Impl("rot3d", lambda d: lambda: rot3d.matrix_to_quaternion(d.R),
             "rejects non-rotations"),
        peer(sp, "scipy", lambda d: lambda: Rot.from_matrix(d.R).as_quat(),
             "default: orthogonalises"),
        peer(nq, "numpy-quaternion", lambda d: lambda: nq.from_rotation_matrix(d.R),
             "default nonorthogonal=True: eigen-decomposition", loop=True),
        peer(qn, "quaternionic", lambda d: lambda: qn.array.from_rotation_matrix(d.R),
             "default nonorthogonal=True: eigen-decomposition", loop=True),
        peer(t3, "transforms3d", lambda d: lambda: [t3q.mat2quat(m) for m in each(d.R, 2)],
             "eigen-decomposition per matrix", loop=True),
    ], "each library's default, which handles non-orthogonal input in some way")
    add("matrix_to_quat_unchecked", "matrix -> quaternion, no check", (9, 4), [
        Impl("rot3d", lambda d: lambda: rot3d.matrix_to_quaternion(d.R, validate=False),
             "validate=False"),
        peer(sp, "scipy", lambda d: lambda: Rot.from_matrix(d.R, assume_valid=True).as_quat(),
             "assume_valid=True"),
        peer(nq, "numpy-quaternion",
             lambda d: lambda: nq.from_rotation_matrix(d.R, nonorthogonal=False),
             "nonorthogonal=False"),
        peer(qn, "quaternionic",
             lambda d: lambda: qn.array.from_rotation_matrix(d.R, nonorthogonal=False),
             "nonorthogonal=False"),
        peer(pt, "pytransform3d", lambda d: lambda: br.quaternions_from_matrices(d.R)),
    ])
    add("euler_to_matrix", "x-y-z Euler -> matrix", (3, 9), [
        Impl("rot3d", lambda d: lambda: rot3d.euler_to_matrix(d.euler, "xyz", extrinsic=True)),
        peer(sp, "scipy", lambda d: lambda: Rot.from_euler("xyz", d.euler).as_matrix()),
        peer(pt, "pytransform3d",
             lambda d: lambda: br.active_matrices_from_extrinsic_euler_angles(0, 1, 2, d.euler)),
        peer(t3, "transforms3d",
             lambda d: lambda: [t3e.euler2mat(a, b, c, "sxyz") for a, b, c in each(d.euler)],
             loop=True),
    ], "numpy-quaternion and quaternionic offer z-y-z angles only")
    add("matrix_to_euler", "matrix -> x-y-z Euler, input checked", (9, 3), [
        Impl("rot3d", lambda d: lambda: rot3d.matrix_to_euler(d.R, "xyz", extrinsic=True)),
        peer(sp, "scipy", lambda d: lambda: Rot.from_matrix(d.R).as_euler("xyz")),
        peer(pt, "pytransform3d",
             lambda d: lambda: [pr.extrinsic_euler_xyz_from_active_matrix(m) for m in each(d.R, 2)],
             "per-element function", loop=True),
        peer(t3, "transforms3d", lambda d: lambda: [t3e.mat2euler(m, "sxyz") for m in each(d.R, 2)],
             loop=True),
    ])
    add("matrix_to_euler_unchecked", "matrix -> x-y-z Euler, no check", (9, 3), [
        Impl("rot3d", lambda d: lambda: rot3d.matrix_to_euler(d.R, "xyz", extrinsic=True,
                                                               validate=False)),
        peer(sp, "scipy",
             lambda d: lambda: Rot.from_matrix(d.R, assume_valid=True).as_euler("xyz")),
    ])
    add("multiply", "quaternion product of N pairs", (8, 4), [
        Impl("rot3d", lambda d: lambda: rot3d.quaternion_multiply(d.p, d.q)),
        peer(sp, "scipy",
             lambda d: lambda: (Rot.from_quat(d.p_xyzw) * Rot.from_quat(d.q_xyzw)).as_quat()),
        peer(nq, "numpy-quaternion", lambda d: lambda: nq.as_float_array(
            nq.from_float_array(d.p) * nq.from_float_array(d.q))),
        peer(qn, "quaternionic", lambda d: lambda: (qn.array(d.p) * qn.array(d.q)).ndarray),
        peer(pt, "pytransform3d",
             lambda d: lambda: br.batch_concatenate_quaternions(d.p, d.q)),
        peer(t3, "transforms3d", lambda d: lambda: [
            t3q.qmult(a, b) for a, b in zip(each(d.p), each(d.q), strict=True)], loop=True),
    ])
    add("rotate_one", "one rotation applied to N points", (3, 3), [
        Impl("rot3d", lambda d: lambda: rot3d.quaternion_rotate(first(d.q), d.points)),
        peer(sp, "scipy", lambda d: lambda: Rot.from_quat(first(d.q_xyzw)).apply(d.points)),
        peer(nq, "numpy-quaternion",
             lambda d: lambda: nq.rotate_vectors(nq.from_float_array(first(d.q)), d.points)),
        peer(qn, "quaternionic", lambda d: lambda: qn.array(first(d.q)).rotate(d.points)),
        peer(pt, "pytransform3d",
             lambda d: lambda: d.points @ pr.matrix_from_quaternion(first(d.q)).T,
             "matrix_from_quaternion, then points @ R.T"),
        peer(t3, "transforms3d", lambda d: lambda: d.points @ t3q.quat2mat(first(d.q)).T,
             "quat2mat, then points @ R.T"),
    ])
    add("rotate_each", "N rotations applied to N points", (7, 3), [
        Impl("rot3d", lambda d: lambda: rot3d.quaternion_rotate(d.q, d.points)),
        peer(sp, "scipy", lambda d: lambda: Rot.from_quat(d.q_xyzw).apply(d.points)),
        peer(nq, "numpy-quaternion", lambda d: lambda: _nq_rotate_each(nq, d.q, d.points),
             "q v q* with quaternion arrays"),
        peer(qn, "quaternionic", lambda d: lambda: _qn_rotate_each(qn, d.q, d.points),
             "q v q* with quaternion arrays"),
        peer(pt, "pytransform3d", lambda d: lambda: np.einsum(
            "...ij,...j->...i", br.matrices_from_quaternions(d.q), d.points),
            "matrices_from_quaternions, then einsum"),
        peer(t3, "transforms3d",
             lambda d: lambda: [
                 t3q.rotate_vector(v, x) for v, x in zip(each(d.points), each(d.q), strict=True)],
             loop=True),
    ])
    add("random_quaternions", "N Haar-random rotations (quaternions)", (0, 4), [
        Impl("rot3d", lambda d: lambda: rot3d.random_quaternions(_size(d), d.extra["rng"])),
        peer(sp, "scipy",
             lambda d: lambda: Rot.random(_size(d), rng=d.extra["rng"]).as_quat()),
        peer(qn, "quaternionic", lambda d: lambda: qn.array.random(
            (d.n, 4) if d.batch else (4,), normalize=True),
             "normalised Gaussians, global NumPy generator"),
        peer(pt, "pytransform3d",
             lambda d: lambda: [pr.random_quaternion(d.extra["rng"]) for _ in range(d.n)],
             "per-element function", loop=True),
    ], "numpy-quaternion and transforms3d have no sampler")
    add("random_matrices", "N Haar-random rotations (matrices)", (0, 9), [
        Impl("rot3d",
             lambda d: lambda: rot3d.random_rotation_matrices(_size(d), d.extra["rng"])),
        peer(sp, "scipy",
             lambda d: lambda: Rot.random(_size(d), rng=d.extra["rng"]).as_matrix()),
        peer(pt, "pytransform3d",
             lambda d: lambda: [pr.random_matrix(d.extra["rng"]) for _ in range(d.n)],
             "per-element function", loop=True),
    ])
    add("rotvec_to_matrix", "rotation vector -> matrix", (3, 9), [
        Impl("rot3d", lambda d: lambda: rot3d.rotvec_to_matrix(d.rotvec)),
        peer(sp, "scipy", lambda d: lambda: Rot.from_rotvec(d.rotvec).as_matrix()),
        peer(nq, "numpy-quaternion",
             lambda d: lambda: nq.as_rotation_matrix(nq.from_rotation_vector(d.rotvec))),
        peer(qn, "quaternionic",
             lambda d: lambda: qn.array.from_rotation_vector(d.rotvec).to_rotation_matrix),
        peer(pt, "pytransform3d",
             lambda d: lambda: br.matrices_from_compact_axis_angles(d.rotvec)),
        peer(t3, "transforms3d", lambda d: lambda: [
            t3a.axangle2mat(v, np.linalg.norm(v)) for v in each(d.rotvec)], loop=True),
    ])
    add("matrix_to_rotvec", "matrix -> rotation vector, input checked", (9, 3), [
        Impl("rot3d", lambda d: lambda: rot3d.matrix_to_rotvec(d.R)),
        peer(sp, "scipy", lambda d: lambda: Rot.from_matrix(d.R).as_rotvec()),
    ])
    add("matrix_to_rotvec_unchecked", "matrix -> rotation vector, no check", (9, 3), [
        Impl("rot3d", lambda d: lambda: rot3d.matrix_to_rotvec(d.R, validate=False),
             "validate=False"),
        peer(sp, "scipy",
             lambda d: lambda: Rot.from_matrix(d.R, assume_valid=True).as_rotvec()),
        peer(nq, "numpy-quaternion", lambda d: lambda: nq.as_rotation_vector(
            nq.from_rotation_matrix(d.R, nonorthogonal=False))),
        peer(qn, "quaternionic", lambda d: lambda: qn.array.from_rotation_matrix(
            d.R, nonorthogonal=False).to_rotation_vector),
        peer(pt, "pytransform3d", lambda d: lambda: _pt_compact(br, d.R)),
        peer(t3, "transforms3d", lambda d: lambda: [t3a.mat2axangle(m) for m in each(d.R, 2)],
             loop=True),
    ])
    add("slerp", "slerp of N pairs, one t each", (9, 4), [
        Impl("rot3d", lambda d: lambda: rot3d.slerp(d.p, d.q, d.t)),
        peer(sp, "scipy", lambda d: lambda: _scipy_slerp(Rot, d), "p * (p^-1 q)^t via rotvec"),
        peer(nq, "numpy-quaternion", lambda d: lambda: nq.as_float_array(np.slerp_vectorized(
            nq.from_float_array(d.p), nq.from_float_array(d.q), d.t))),
        peer(qn, "quaternionic",
             lambda d: lambda: qn.slerp(qn.array(d.p), qn.array(d.q), d.t).ndarray),
        peer(pt, "pytransform3d", lambda d: lambda: [
            pr.quaternion_slerp(a, b, s, shortest_path=True)
            for a, b, s in zip(each(d.p), each(d.q), np.atleast_1d(d.t), strict=True)],
            "per-element function", loop=True),
    ], "scipy's Slerp interpolates one key sequence; pairs need p * (p^-1 q)^t")
    add("euler_to_quat", "x-y-z Euler -> quaternion", (3, 4), [
        Impl("rot3d",
             lambda d: lambda: rot3d.euler_to_quaternion(d.euler, "xyz", extrinsic=True)),
        peer(sp, "scipy", lambda d: lambda: Rot.from_euler("xyz", d.euler).as_quat()),
        peer(pt, "pytransform3d", lambda d: lambda: [
            pr.quaternion_from_euler(e, 0, 1, 2, extrinsic=True) for e in each(d.euler)],
            "per-element function", loop=True),
        peer(t3, "transforms3d",
             lambda d: lambda: [t3e.euler2quat(a, b, c, "sxyz") for a, b, c in each(d.euler)],
             loop=True),
    ])
    add("quat_to_euler", "quaternion -> x-y-z Euler", (4, 3), [
        Impl("rot3d",
             lambda d: lambda: rot3d.quaternion_to_euler(d.q, "xyz", extrinsic=True)),
        peer(sp, "scipy", lambda d: lambda: Rot.from_quat(d.q_xyzw).as_euler("xyz")),
        peer(pt, "pytransform3d", lambda d: lambda: [
            pr.euler_from_quaternion(x, 0, 1, 2, extrinsic=True) for x in each(d.q)],
            "per-element function", loop=True),
        peer(t3, "transforms3d",
             lambda d: lambda: [t3e.quat2euler(x, "sxyz") for x in each(d.q)], loop=True),
    ])
    add("rotvec_to_quat", "rotation vector -> quaternion", (3, 4), [
        Impl("rot3d", lambda d: lambda: rot3d.rotvec_to_quaternion(d.rotvec)),
        peer(sp, "scipy", lambda d: lambda: Rot.from_rotvec(d.rotvec).as_quat()),
        peer(nq, "numpy-quaternion",
             lambda d: lambda: nq.as_float_array(nq.from_rotation_vector(d.rotvec))),
        peer(qn, "quaternionic",
             lambda d: lambda: qn.array.from_rotation_vector(d.rotvec).ndarray),
        peer(pt, "pytransform3d", lambda d: lambda: [
            pr.quaternion_from_compact_axis_angle(v) for v in each(d.rotvec)],
            "per-element function", loop=True),
    ])
    add("quat_to_rotvec", "quaternion -> rotation vector", (4, 3), [
        Impl("rot3d", lambda d: lambda: rot3d.quaternion_to_rotvec(d.q)),
        peer(sp, "scipy", lambda d: lambda: Rot.from_quat(d.q_xyzw).as_rotvec()),
        peer(nq, "numpy-quaternion",
             lambda d: lambda: nq.as_rotation_vector(nq.from_float_array(d.q))),
        peer(qn, "quaternionic", lambda d: lambda: qn.array(d.q).to_rotation_vector),
        peer(pt, "pytransform3d", lambda d: lambda: [
            pr.compact_axis_angle_from_quaternion(x) for x in each(d.q)],
            "per-element function", loop=True),
    ])
    add("conjugate", "quaternion conjugate (inverse)", (4, 4), [
        Impl("rot3d", lambda d: lambda: rot3d.quaternion_conjugate(d.q)),
        peer(sp, "scipy", lambda d: lambda: Rot.from_quat(d.q_xyzw).inv().as_quat(), "inv"),
        peer(nq, "numpy-quaternion",
             lambda d: lambda: nq.as_float_array(nq.from_float_array(d.q).conjugate())),
        peer(qn, "quaternionic", lambda d: lambda: qn.array(d.q).conj().ndarray),
        peer(pt, "pytransform3d", lambda d: lambda: br.batch_q_conj(d.q)),
        peer(t3, "transforms3d", lambda d: lambda: [t3q.qconjugate(x) for x in each(d.q)],
             loop=True),
    ])
    add("distance", "angle between N pairs of rotations", (8, 1), [
        Impl("rot3d", lambda d: lambda: rot3d.quaternion_distance(d.p, d.q)),
        peer(sp, "scipy", lambda d: lambda: (
            Rot.from_quat(d.p_xyzw).inv() * Rot.from_quat(d.q_xyzw)).magnitude(),
            "(p.inv() * q).magnitude()"),
        peer(nq, "numpy-quaternion", lambda d: lambda: nq.rotation_intrinsic_distance(
            nq.from_float_array(d.p), nq.from_float_array(d.q))),
        peer(qn, "quaternionic", lambda d: lambda: qn.distance.rotation.intrinsic(
            qn.array(d.p), qn.array(d.q))),
    ])
    add("mean", "mean of N rotations (one result)", (4, 0), [
        Impl("rot3d", lambda d: lambda: rot3d.rotation_mean(each(d.q))),
        peer(sp, "scipy", lambda d: lambda: Rot.from_quat(each(d.q_xyzw)).mean().as_quat()),
    ], "chordal L2 mean (rot3d's default, scipy's mean); N = 1: a set of one rotation")
    add("align_vectors", "rotation aligning N vector pairs (one result)", (6, 0), [
        Impl("rot3d", lambda d: lambda: rot3d.align_vectors(d.targets, d.points)),
        peer(sp, "scipy", lambda d: lambda: Rot.align_vectors(d.targets, d.points)),
    ], "Wahba's problem, rotation and residual; N = 1: one pair")
    add("normalize", "quaternion normalisation", (4, 4), [
        Impl("rot3d", lambda d: lambda: rot3d.quaternion_normalize(d.q)),
        peer(sp, "scipy", lambda d: lambda: Rot.from_quat(d.q_xyzw).as_quat(),
             "from_quat(q).as_quat()"),
        peer(qn, "quaternionic", lambda d: lambda: qn.array(d.q).normalized.ndarray),
    ])
    return ops


def _size(d: Data) -> int | None:
    return d.n if d.batch else None


def _nq_rotate_each(nq: Any, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    Q = nq.from_float_array(q)
    return nq.as_vector_part(Q * nq.from_vector_part(v) * Q.conjugate())


def _qn_rotate_each(qn: Any, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    Q = qn.array(q)
    return (Q * qn.array.from_vector_part(v) * Q.conj()).vector


def _pt_compact(br: Any, R: np.ndarray) -> np.ndarray:
    a = br.axis_angles_from_matrices(R)
    return a[..., :3] * a[..., 3:]


def _scipy_slerp(Rot: Any, d: Data) -> np.ndarray:
    p = Rot.from_quat(d.p_xyzw)
    rel = (p.inv() * Rot.from_quat(d.q_xyzw)).as_rotvec()
    return (p * Rot.from_rotvec(np.asarray(d.t)[..., None] * rel)).as_quat()


# --------------------------------------------------------------------------- timing


def _per_call(fn: Callable[[], Any], number: int) -> float:
    start = time.perf_counter()
    for _ in range(number):
        fn()
    return (time.perf_counter() - start) / number


def _calibrate(fn: Callable[[], Any], target: float) -> int:
    """Calls per sample so that a sample lasts about ``target`` seconds."""
    number = 1
    while True:
        t = _per_call(fn, number)
        if t * number >= target or number >= 1 << 16:
            return max(1, int(number * target / max(t * number, 1e-9))) if t * number < target \
                else number
        number *= 4


def time_round_robin(fns: dict[str, Callable[[], Any]], repeats: int, target: float
                     ) -> dict[str, list[float]]:
    """Per-call times of each function, one sample of each per round."""
    numbers = {}
    for name, fn in fns.items():
        warm_up = _per_call(fn, 1)
        # a call that lasts a sample already is taken once per sample (large N)
        numbers[name] = 1 if warm_up >= 2 * target else _calibrate(fn, target)
    samples: dict[str, list[float]] = {name: [] for name in fns}
    gc_was = gc.isenabled()
    gc.disable()
    try:
        for _ in range(repeats):
            for name, fn in fns.items():
                samples[name].append(_per_call(fn, numbers[name]))
    finally:
        if gc_was:
            gc.enable()
    return samples


def paired_ratio(a: list[float], b: list[float]) -> float:
    return statistics.median(x / y for x, y in zip(a, b, strict=True))


def bandwidth_floor(n: int, floats: tuple[int, int]) -> Callable[[], Any]:
    """A copy moving as many bytes as the operation reads plus writes (read + write of
    half of them each), into a preallocated buffer."""
    count = max(1, (n * (floats[0] + floats[1]) + 1) // 2)
    src = np.random.default_rng(0).random(count)
    dst = np.empty_like(src)
    return lambda: np.copyto(dst, src)


# ------------------------------------------------------------------------- running


_LOAD_WORKER = r"""
import os, sys
parent = int(sys.argv[1])
import numpy as np
a = np.random.default_rng(os.getpid()).random(64)
b = np.empty_like(a)
while os.getppid() == parent:  # the benchmark is gone: stop (no orphan keeps running)
    for _ in range(2000):
        np.sin(a, out=b)
        np.multiply(b, 0.5, out=b)
        np.add(a, b, out=b)
        x = 0.0
        for i in range(20):
            x += i * 0.5
"""


def _cpu_seconds(pid: int) -> float | None:
    """User + system CPU time of a process so far (Linux /proc), or None."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError):
        return None


@contextlib.contextmanager
def busy_load(workers: int, record: dict):
    """``workers`` processes that keep the cores busy (each a tight loop of NumPy calls
    on 64-element arrays and Python arithmetic, at the benchmark's own priority) while the
    body runs; stopped (terminate, wait, kill if needed) in a ``finally``, also on
    KeyboardInterrupt or SIGTERM. Each worker also exits by itself when its parent is
    gone. ``record`` gets the workers' niceness and the CPU time they used."""
    env = dict(os.environ, **dict.fromkeys(_THREAD_VARS, "1"))
    procs: list[subprocess.Popen] = []
    started = time.perf_counter()
    try:
        for _ in range(workers):
            procs.append(subprocess.Popen(
                [sys.executable, "-c", _LOAD_WORKER, str(os.getpid())], env=env,
                stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL))
        time.sleep(1.0)  # let them import NumPy and start spinning
        record["workers"] = workers
        record["nice"] = [_nice(pr.pid) for pr in procs]
        record["benchmark_nice"] = _nice(os.getpid())
        yield
    finally:
        used = [_cpu_seconds(pr.pid) for pr in procs]
        for pr in procs:
            if pr.poll() is None:
                pr.terminate()
        for pr in procs:
            try:
                pr.wait(timeout=5)
            except subprocess.TimeoutExpired:
                pr.kill()
                pr.wait()
        wall = time.perf_counter() - started
        record["wall_seconds"] = wall
        if procs and all(u is not None for u in used):
            record["cpu_seconds"] = sum(used)  # type: ignore[arg-type]
            record["cores_kept_busy"] = sum(used) / wall  # type: ignore[arg-type]


def _nice(pid: int) -> int | None:
    try:
        return os.getpriority(os.PRIO_PROCESS, pid)
    except OSError:
        return None


def _sigterm_to_exit(signum: int, frame: Any) -> None:
    print(f"run.py: stopped by signal {signum}", file=sys.stderr, flush=True)
    raise SystemExit(128 + signum)  # runs the finally blocks (stops the busy load)


def run(args: argparse.Namespace) -> dict:
    mods = {name: _load(module) for name, module in PEERS.items()}
    versions = {"rot3d": rot3d.__version__, "numpy": np.__version__}
    for name, mod in mods.items():
        versions[name] = getattr(mod, "__version__", "?") if mod else "not installed"
    ops = _operations(mods)
    if args.ops:
        wanted = set(args.ops.split(","))
        ops = [op for op in ops if op.key in wanted]
    results = []
    busy: dict = {}
    load_before = os.getloadavg()
    started = time.perf_counter()
    with busy_load(os.cpu_count() or 1, busy) if args.busy else contextlib.nullcontext():
        load_busy = os.getloadavg()
        for n, batch in args.sizes:
            data = make_data(n, batch=batch)
            for op in ops:
                results.append(measure(op, data, args))
                _print_entry(results[-1])
        baseline = article_baseline(args)
        load_after = os.getloadavg()
    return {
        "date": _dt.datetime.now().isoformat(timespec="seconds"),
        "machine": {"cpu": _cpu_name(), "cores": os.cpu_count(),
                    "python": platform.python_version(), "platform": platform.platform(),
                    "blas": _blas_info()},
        "load_average": {"before": load_before, "after": load_after,
                         **({"busy_started": load_busy} if args.busy else {})},
        "openblas_env_unset": _UNSET_OPENBLAS,
        "blas_threads": _blas_threads_record(args),
        "busy": busy or None,
        "versions": versions, "sizes": [_label(n, b) for n, b in args.sizes],
        "results": results,
        "article_baseline": baseline, "seconds": time.perf_counter() - started,
        "command": " ".join(["python", "benchmarks/run.py", *sys.argv[1:]]),
    }


def measure(op: Operation, data: Data, args: argparse.Namespace) -> dict:
    """One operation at one size: every implementation and the bandwidth floor, timed
    round-robin."""
    n = data.n
    fns: dict[str, Callable[[], Any]] = {}
    notes = {}
    skipped = {}
    for impl in op.impls:
        if impl.loop and n > args.max_loop_n:
            skipped[impl.name] = f"per-element loop, run only for N <= {args.max_loop_n}"
            continue
        data.extra["rng"] = np.random.default_rng(7)
        fns[impl.name] = impl.make(data)
        notes[impl.name] = impl.note
    fns["bandwidth floor"] = bandwidth_floor(n, op.row_floats)
    repeats = args.repeats if n < 10**5 else args.repeats_large
    samples = time_round_robin(fns, repeats, args.target)
    return {"op": op.key, "title": op.title, "n": n, "batch": data.batch,
            "label": _label(n, data.batch), "note": op.note,
            "times": {k: statistics.median(v) for k, v in samples.items()},
            "ratios": {k: paired_ratio(samples["rot3d"], v)
                       for k, v in samples.items() if k != "rot3d"},
            "notes": notes, "skipped": skipped, "repeats": repeats}


def _blas_threads_record(args: argparse.Namespace) -> dict:
    return {"requested": args.blas_threads,
            "method": ("environment: OPENBLAS_NUM_THREADS, OMP_NUM_THREADS and "
                       "MKL_NUM_THREADS set before NumPy was loaded (process re-executed)"
                       if args.blas_threads else "BLAS default"),
            "environment": {v: os.environ.get(v) for v in _THREAD_VARS}}


def article_baseline(args: argparse.Namespace) -> list[dict]:
    n = 1000
    d = make_data(n)
    rows = []
    for key, title, ours, theirs in (
        ("matrix_to_quat", "matrix -> quaternion",
         lambda: rot3d.matrix_to_quaternion(d.R),
         lambda: article_reference.matrices_to_quaternions(d.R)),
        ("multiply", "quaternion product of N pairs",
         lambda: rot3d.quaternion_multiply(d.p, d.q),
         lambda: article_reference.multiply_pairs(d.p, d.q)),
    ):
        samples = time_round_robin({"rot3d": ours, "article": theirs}, 5, args.target)
        row = {"op": key, "title": title, "n": n,
               "times": {k: statistics.median(v) for k, v in samples.items()},
               "speedup": paired_ratio(samples["article"], samples["rot3d"])}
        rows.append(row)
        print(f"article baseline {title:32s} N={n}: article {_fmt(row['times']['article'])}, "
              f"rot3d {_fmt(row['times']['rot3d'])}, rot3d is {row['speedup']:.0f}x faster")
    return rows


def _cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "?"


def _blas_info() -> list[dict]:
    try:
        import threadpoolctl
    except ImportError:
        return []
    return [{k: info.get(k) for k in ("internal_api", "version", "architecture", "num_threads")}
            for info in threadpoolctl.threadpool_info()]


# ------------------------------------------------------------------------- printing


def _fmt(seconds: float | None) -> str:
    if seconds is None:
        return "-"
    if seconds < 1e-3:
        return f"{seconds * 1e6:.1f} us"
    if seconds < 1:
        return f"{seconds * 1e3:.2f} ms"
    return f"{seconds:.2f} s"


def _n_label(n: int) -> str:
    return f"10^{len(str(n)) - 1}" if n >= 10**4 and str(n).strip("0") == "1" else str(n)


def _label(n: int, batch: bool) -> str:
    """N as the tables show it: "1" is one rotation without a batch axis, "1 (batch)" a
    batch of one."""
    return "1 (batch)" if n == 1 and batch else _n_label(n)


def _elabel(entry: dict) -> str:
    """The size label of a result (results of older runs have no "label": N = 1 was the
    single rotation then)."""
    return entry.get("label") or _label(entry["n"], entry.get("batch", entry["n"] > 1))


def _size_labels(report: dict) -> list[str]:
    return [s if isinstance(s, str) else _label(s, s > 1) for s in report["sizes"]]


def _fastest_peer(entry: dict) -> tuple[str, float] | None:
    peers = {k: v for k, v in entry["times"].items() if k not in ("rot3d", "bandwidth floor")}
    if not peers:
        return None
    name = min(peers, key=peers.get)
    return name, entry["ratios"][name]


def _print_entry(entry: dict) -> None:
    parts = [f"{k} {_fmt(v)}" for k, v in entry["times"].items()]
    print(f"{entry['title']:46s} N={_elabel(entry):>9s}: " + ", ".join(parts),
          flush=True)


def summary_rows(report: dict) -> list[list[str]]:
    rows = []
    for e in report["results"]:
        fastest = _fastest_peer(e)
        scipy_ratio = e["ratios"].get("scipy")
        floor = e["times"]["bandwidth floor"]
        rows.append([
            e["title"], _elabel(e), _fmt(e["times"]["rot3d"]),
            _fmt(e["times"].get("scipy")),
            f"{scipy_ratio:.2f}" if scipy_ratio is not None else "-",
            f"{fastest[0]} ({_fmt(e['times'][fastest[0]])})" if fastest else "-",
            f"{fastest[1]:.2f}" if fastest else "-",
            f"{e['times']['rot3d'] / floor:.1f}" if e["n"] >= 10**4 else "-",
        ])
    return rows


def ratio_table(report: dict) -> list[str]:
    """One row per operation: rot3d/scipy for every N, rot3d/fastest peer for N = 1,
    10^4 and 10^6 (those measured), and rot3d over the bandwidth floor at the largest N
    (the table of the README and the book's appendix, which pick its columns by name)."""
    sizes = _size_labels(report)
    fastest_sizes = [s for s in sizes if s in ("1", "10^4", "10^6")] or sizes
    by_op: dict[str, dict[str, dict]] = {}
    for e in report["results"]:
        by_op.setdefault(e["title"], {})[_elabel(e)] = e
    big = max(report["results"], key=lambda e: e["n"]) if report["results"] else None
    big_label = _elabel(big) if big else "-"
    head = (["operation"] + [f"vs scipy, N={s}" for s in sizes]
            + [f"vs fastest, N={s}" for s in fastest_sizes] + [f"x floor, N={big_label}"])
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for title, entries in by_op.items():
        cells = [title]
        for s in sizes:
            r = entries.get(s, {}).get("ratios", {}).get("scipy")
            cells.append(f"{r:.2f}" if r is not None else "-")
        for s in fastest_sizes:
            e = entries.get(s)
            f = _fastest_peer(e) if e else None
            cells.append(f"{f[1]:.2f} ({f[0]})" if f else "-")
        e = entries.get(big_label)
        cells.append(f"{e['times']['rot3d'] / e['times']['bandwidth floor']:.1f}" if e else "-")
        lines.append("| " + " | ".join(cells) + " |")
    return lines


SUMMARY_HEADER = ["operation", "N", "rot3d", "scipy", "rot3d/scipy", "fastest peer",
                  "rot3d/fastest", "rot3d/floor"]


PART_FOUR = ("motion.md", "estimation.md")


def with_part_four(md: str, results: Path) -> str:
    """``md`` followed by the Part IV tables of ``benchmarks/motion.py`` and
    ``benchmarks/estimation.py`` (run separately; their files name their own machine),
    so that ``latest.md`` holds every benchmark row."""
    parts = []
    for name in PART_FOUR:
        path = results / name
        if path.exists():
            text = path.read_text().strip().splitlines()
            parts.append("\n".join("#" + line if line.startswith("#") else line
                                   for line in text))
    if not parts:
        return md
    return (md.rstrip("\n") + "\n\n## Part IV: motion and estimation\n\n"
            "Copied from `results/motion.md` and `results/estimation.md` (written by "
            "`benchmarks/motion.py` and `benchmarks/estimation.py`).\n\n"
            + "\n\n".join(parts) + "\n")


def markdown(report: dict) -> str:
    load = report["load_average"]
    lines = [
        "# rot3d speed against its peers",
        "",
        f"Measured {report['date']} on {report['machine']['cpu']} "
        f"({report['machine']['cores']} cores), Python {report['machine']['python']}, "
        + ", ".join(f"{k} {v}" for k, v in report["versions"].items()) + ".",
        f"Load average (1, 5, 15 min) before: {', '.join(f'{x:.2f}' for x in load['before'])}; "
        f"after: {', '.join(f'{x:.2f}' for x in load['after'])} "
        "(the machine is shared: ratios are paired per round, medians of "
        f"{_repeats_text(report)}).",
        f"Command: {report['command']}"
        + (f"; unset for this run only: {', '.join(report['openblas_env_unset'])}"
           if report["openblas_env_unset"] else "") + ".",
        _blas_text(report),
        *_busy_text(report),
        "",
        "N = 1 is one rotation without a batch axis (shapes (4,), (3, 3), ...); "
        "N = 1 (batch) is a batch of one (shapes (1, 4), (1, 3, 3), ...).",
        "",
        "Ratios are rot3d time / peer time (below 1: rot3d is faster), paired per round. "
        "Fastest peer: the fastest of scipy, numpy-quaternion, quaternionic, "
        "pytransform3d and transforms3d that offer the operation. rot3d/floor: rot3d's "
        "time over a plain copy of as many bytes as the operation reads and writes "
        "(the memory-bandwidth limit), for N >= 10^4. Each library's objects are built from "
        "plain arrays inside the timed call.",
        "",
        "Ratios rot3d time / peer time (below 1: rot3d is faster) and rot3d time over "
        "the bandwidth floor:",
        "",
        *ratio_table(report),
        "",
        "Times:",
        "",
        "| " + " | ".join(SUMMARY_HEADER) + " |",
        "|" + "|".join("---" for _ in SUMMARY_HEADER) + "|",
    ]
    lines += ["| " + " | ".join(r) + " |" for r in summary_rows(report)]
    names = ["rot3d", *PEERS, "bandwidth floor"]
    lines += ["", "Median time per call of every implementation (- : not offered, or a "
              "per-element loop not run at this N):", "",
              "| operation | N | " + " | ".join(names) + " |",
              "|" + "|".join("---" for _ in range(len(names) + 2)) + "|"]
    for e in report["results"]:
        lines.append(f"| {e['title']} | {_elabel(e)} | "
                     + " | ".join(_fmt(e["times"].get(k)) for k in names) + " |")
    notes: dict[str, list[str]] = {}
    for e in report["results"]:
        for k, v in e["notes"].items():
            if v:
                notes.setdefault(e["title"], [])
                if f"{k}: {v}" not in notes[e["title"]]:
                    notes[e["title"]].append(f"{k}: {v}")
        if e["note"] and e["note"] not in notes.get(e["title"], []):
            notes.setdefault(e["title"], []).append(e["note"])
    lines += ["", "How each library was called, where it matters: "
              + "; ".join(f"{title}: {', '.join(n)}" for title, n in notes.items()) + "."]
    if report["article_baseline"]:
        lines += ["", "The article's reference code (per element: an eigen-decomposition per "
                  "matrix, then the exponential form; its Python quaternion class), "
                  "re-implemented in benchmarks/article_reference.py, against rot3d:", "",
                  "| operation | N | article | rot3d | rot3d speed-up |", "|---|---|---|---|---|"]
        for r in report["article_baseline"]:
            lines.append(f"| {r['title']} | {r['n']} | {_fmt(r['times']['article'])} | "
                         f"{_fmt(r['times']['rot3d'])} | {r['speedup']:.0f}x |")
    return "\n".join(lines) + "\n"


def _blas_text(report: dict) -> str:
    blas = report["machine"].get("blas") or []
    libs = ", ".join(f"{b.get('internal_api')} {b.get('version')} ({b.get('architecture')}), "
                     f"{b.get('num_threads')} threads" for b in blas) or "not recorded"
    record = report.get("blas_threads") or {}
    how = (f"; --blas-threads {record['requested']}: {record['method']}"
           if record.get("requested") else "; the BLAS library's default thread count")
    return f"BLAS (threadpoolctl): {libs}{how}."


def _busy_text(report: dict) -> list[str]:
    busy = report.get("busy")
    if not busy:
        return []
    load = report["load_average"].get("busy_started")
    used = (f"; they used {busy['cpu_seconds']:.0f} CPU-seconds in "
            f"{busy['wall_seconds']:.0f} s, {busy['cores_kept_busy']:.2f} cores on average"
            if busy.get("cpu_seconds") is not None else "")
    return [f"**Busy machine**: during all timings {busy['workers']} load processes "
            "(tight loops of NumPy calls on 64-element arrays and Python arithmetic, nice "
            f"{', '.join(str(x) for x in busy.get('nice', []))}; the benchmark's nice "
            f"{busy.get('benchmark_nice')}) kept the cores busy{used}"
            + (f"; load average when the timings started: "
               f"{', '.join(f'{x:.2f}' for x in load)}" if load else "") + "."]


def _repeats_text(report: dict) -> str:
    reps = sorted({e["repeats"] for e in report["results"]})
    return " or ".join(str(r) for r in reps) + " rounds"


def _default_stem(args: argparse.Namespace) -> str:
    """results/latest (or quick), with the mode in the name: latest_blas1, latest_busy,
    latest_blas1_busy, ..., so that a mode never overwrites the default run's files."""
    stem = "quick" if args.quick else "latest"
    if args.blas_threads:
        stem += f"_blas{args.blas_threads}"
    if args.busy:
        stem += "_busy"
    return stem


def _write_md(md: str, stem: Path) -> None:
    """The .md of a run; the default run's latest.md also gets the Part IV tables."""
    path = stem.with_suffix(".md")
    path.write_text(with_part_four(md, stem.parent) if stem.name == "latest" else md)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true",
                        help="N up to 10^4 and fewer rounds; writes results/quick.*")
    parser.add_argument("--sizes", type=parse_sizes, default=None,
                        help="comma-separated N; 1 is one rotation, 1b a batch of one "
                        "(default 1,1b,2,10,100,1000,1e4,1e6)")
    parser.add_argument("--ops", default="", help="comma-separated operation keys")
    parser.add_argument("--repeats", type=int, default=None, help="rounds for N < 10^5")
    parser.add_argument("--repeats-large", type=int, default=None, help="rounds for N >= 10^5")
    parser.add_argument("--target", type=float, default=0.02,
                        help="seconds per sample (small N are looped to reach it)")
    parser.add_argument("--max-loop-n", type=int, default=10**4,
                        help="largest N for per-element Python loops")
    parser.add_argument("--blas-threads", type=int, default=None, metavar="K",
                        help="run with K BLAS threads (OPENBLAS_NUM_THREADS, OMP_NUM_THREADS, "
                        "MKL_NUM_THREADS; the process re-executes itself); writes "
                        "results/latest_blasK.*")
    parser.add_argument("--busy", action="store_true",
                        help="keep every core busy with load processes while timing; "
                        "writes results/latest_busy.*")
    parser.add_argument("--out", default=None, help="output stem (default results/latest)")
    parser.add_argument("--no-write", action="store_true", help="print only")
    parser.add_argument("--keep-openblas-env", action="store_true",
                        help="do not unset OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE")
    parser.add_argument("--render", metavar="JSON", default=None,
                        help="only rewrite the .md of an earlier run's .json")
    args = parser.parse_args(argv)
    if args.render:
        path = Path(args.render)
        _write_md(markdown(json.loads(path.read_text())), path.with_suffix(""))
        print(f"wrote {path.with_suffix('.md')}")
        return
    if args.blas_threads is not None and args.blas_threads < 1:
        parser.error("--blas-threads must be at least 1")
    if args.sizes is None:
        args.sizes = [s for s in DEFAULT_SIZES if not args.quick or s[0] <= 10**4]
    if args.repeats is None:
        args.repeats = 5 if args.quick else 11
    if args.repeats_large is None:
        args.repeats_large = 3 if args.quick else 5
    if args.quick:
        args.target = min(args.target, 0.005)
    signal.signal(signal.SIGTERM, _sigterm_to_exit)
    report = run(args)
    md = markdown(report)
    print()
    print(md)
    if not args.no_write:
        stem = Path(args.out) if args.out else (
            Path(__file__).resolve().parent / "results" / _default_stem(args))
        stem.parent.mkdir(parents=True, exist_ok=True)
        _write_md(md, stem)
        stem.with_suffix(".json").write_text(json.dumps(report, indent=1))
        print(f"wrote {stem.with_suffix('.md')} and {stem.with_suffix('.json')}")


if __name__ == "__main__":
    main()
