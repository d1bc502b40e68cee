"""Issue 18, item 9: one rotation, one answer.

For every public batched function of rot3d, a single input (unbatched), a batch of one
(shape ``(1, ...)``) and the same row inside a batch of 50 rows and of 20,000 rows
(more than two blocks of ``rot3d._blocks.BLOCK_ROWS`` = 8192 rows, so that the
block-wise path runs and rows sit on both sides of block boundaries) give the same
bits: equal values and equal signs of zero. The inputs include the identity, angles
near and at pi, tiny angles, ``w == 0`` quaternions, non-unit quaternions and the exact
zeros that the formulas have.

The large batches are built by repeating the list of cases, starting at row 5, so every
case sits at row 5 (of 50 and of 20,000), at rows around 8192 and 16384, and each of
its copies is compared with the single result.
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import rot3d as r

PI = np.pi
S = np.sqrt(0.5)
SIZES = (50, 20_000)
START = 5  # the row of the first copy of each case in the batches


def _rng(seed: int = 0) -> np.random.Generator:
    return np.random.default_rng(seed)


def _quaternions() -> list[np.ndarray]:
    g = _rng(1)
    rows = [g.standard_normal(4) for _ in range(3)] + [
        [1.0, 0, 0, 0], [-1.0, 0, 0, 0], [S, 0, 0, S], [S, 0, 0, -S], [S, S, 0, 0],
        [0.0, 1, 0, 0], [0.0, 0, 0, 1], [0.0, 0.6, 0, 0.8], [0.0, -0.3776, 2.0428, 0],
        [1e-9, 1, 0, 0], [1, 1e-9, 0, 0], [1, 1e-170, 0, 0], [0.5, 0.5, 0.5, 0.5],
        [-0.5, 0.5, -0.5, 0.5], [3.0, 0, 4, 0], [1.0, 0, 0, 1], [1e-200, 0, 1e-200, 0],
        [2.0, -1, 0.5, 0.25],
    ]
    return [np.asarray(q, dtype=float) for q in rows]


def _unit_quaternions() -> list[np.ndarray]:
    return [r.quaternion_normalize(q) for q in _quaternions()]


def _vectors() -> list[np.ndarray]:
    g = _rng(2)
    rows = [g.standard_normal(3) for _ in range(3)] + [
        [0.0, 0, 0], [1e-9, 0, 0], [1e-170, 2e-170, 0], [PI, 0, 0], [0, 0, -PI],
        [PI - 1e-9, 0, 0], np.array([1.0, 2, 3]) / np.sqrt(14) * PI, [0.5, -0.2, 0.1],
        [4.0, 0, 0], [0, 5.0, 1], [1e-5, -2e-5, 3e-5], [0.0, 0, 1],
    ]
    return [np.asarray(v, dtype=float) for v in rows]


def _small_vectors() -> list[np.ndarray]:
    """Rotation vectors with |v| < 2 pi (the inverse Jacobians)."""
    return [v for v in _vectors() if np.linalg.norm(v) < 6.0]


def _angles() -> list[np.ndarray]:
    return [np.float64(a) for a in (0.0, 1e-9, PI, -PI, 0.5, PI / 2, -2.0, 1.5 * PI, 1e-170)]


def _fractions() -> list[np.ndarray]:
    return [np.float64(t) for t in (0.0, 1.0, 0.5, 1e-9, 0.25, 0.75)]


def _eulers() -> list[np.ndarray]:
    g = _rng(3)
    rows = [g.uniform(-3, 3, 3) for _ in range(3)] + [
        [0.0, 0, 0], [0, PI / 2, 0], [0.3, -PI / 2, 0.2], [PI, 0, 0], [0.1, 0.2, 0.3],
        [PI / 2, PI / 2, PI / 2], [1e-9, 0, -1e-9], [-PI, 0.5, PI],
    ]
    return [np.asarray(e, dtype=float) for e in rows]


def _matrices() -> list[np.ndarray]:
    exact = [np.eye(3), np.diag([1.0, -1, -1]), np.diag([-1.0, -1, 1]),
             np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]]),
             np.array([[0.0, 0, 1], [1, 0, 0], [0, 1, 0]]),
             np.array([[0.0, 1, 0], [1, 0, 0], [0, 0, -1]])]
    return exact + [r.quaternion_to_matrix(q) for q in _unit_quaternions()]


def _noisy_matrices() -> list[np.ndarray]:
    g = _rng(4)
    return [m + 1e-3 * g.standard_normal((3, 3)) for m in _matrices()[:8]] + [
        np.zeros((3, 3)), np.diag([1.0, 1, -1])]


def _su2() -> list[np.ndarray]:
    return [r.quaternion_to_su2(q) for q in _unit_quaternions()]


def _bivectors() -> list[np.ndarray]:
    return [r.hat(v) for v in _vectors()]


def _translations() -> list[np.ndarray]:
    g = _rng(5)
    return [g.standard_normal(3), np.zeros(3), np.array([1e-300, 0, -1.0])]


def _rigid_matrices() -> list[np.ndarray]:
    return [r.rigid_to_matrix(q, t) for q, t in _pairs(_unit_quaternions(), _translations())]


def _twists() -> list[np.ndarray]:
    return [np.concatenate([v, t]) for v, t in _pairs(_vectors(), _translations())]


def _pairs(a: list, b: list) -> list[tuple]:
    """Every entry of ``a`` with some entry of ``b`` (cyclically), and the reverse."""
    return ([(x, b[i % len(b)]) for i, x in enumerate(a)]
            + [(a[i % len(a)], y) for i, y in enumerate(b)])


def _triples(a: list, b: list, c: list) -> list[tuple]:
    n = max(len(a), len(b), len(c))
    return [(a[i % len(a)], b[(i + 1) % len(b)], c[(i + 2) % len(c)]) for i in range(n)]


def _single(rows: list) -> list[tuple]:
    return [(x,) for x in rows]


# name -> (function of the batched arguments, list of cases (tuples of single arguments))
def _cases() -> dict[str, tuple[Callable[..., Any], list[tuple]]]:
    q, u, v, R = _quaternions(), _unit_quaternions(), _vectors(), _matrices()
    xyz = {"extrinsic": True}
    c: dict[str, tuple[Callable[..., Any], list[tuple]]] = {
        "rotation_matrix_x": (r.rotation_matrix_x, _single(_angles())),
        "rotation_matrix_y": (r.rotation_matrix_y, _single(_angles())),
        "rotation_matrix_z": (r.rotation_matrix_z, _single(_angles())),
        "is_rotation_matrix": (r.is_rotation_matrix, _single(R + _noisy_matrices())),
        "nearest_rotation_matrix": (r.nearest_rotation_matrix, _single(R + _noisy_matrices())),
        "matrix_to_axis_angle_eigen": (r.matrix_to_axis_angle_eigen, _single(R)),
        "axis_angle_to_matrix": (r.axis_angle_to_matrix,
                                 _pairs([x for x in v if x.any()], _angles())),
        "matrix_to_axis_angle": (r.matrix_to_axis_angle, _single(R)),
        "rotvec_to_matrix": (r.rotvec_to_matrix, _single(v)),
        "matrix_to_rotvec": (r.matrix_to_rotvec, _single(R)),
        "hat": (r.hat, _single(v)),
        "vee": (r.vee, _single(_bivectors())),
        "orthonormal_complement": (r.orthonormal_complement, _single([x for x in v if x.any()])),
        "axis_angle_to_matrix_by_basis": (r.axis_angle_to_matrix_by_basis,
                                          _pairs([x for x in v if x.any()], _angles())),
        "quaternion_multiply": (r.quaternion_multiply, _pairs(q, q[::-1])),
        "quaternion_conjugate": (r.quaternion_conjugate, _single(q)),
        "quaternion_norm": (r.quaternion_norm, _single(q)),
        "quaternion_normalize": (r.quaternion_normalize, _single(q)),
        "quaternion_canonical": (r.quaternion_canonical, _single(q)),
        "quaternion_rotate": (r.quaternion_rotate, _pairs(q, v)),
        "quaternion_distance": (r.quaternion_distance, _pairs(q, q[::-1]) + [(x, x) for x in q]),
        "quaternion_to_matrix": (r.quaternion_to_matrix, _single(q)),
        "matrix_to_quaternion": (r.matrix_to_quaternion, _single(R)),
        "axis_angle_to_quaternion": (r.axis_angle_to_quaternion,
                                     _pairs([x for x in v if x.any()], _angles())),
        "quaternion_to_axis_angle": (r.quaternion_to_axis_angle, _single(q)),
        "rotvec_to_quaternion": (r.rotvec_to_quaternion, _single(v)),
        "quaternion_to_rotvec": (r.quaternion_to_rotvec, _single(q)),
        "quaternion_exp": (r.quaternion_exp, _single(v)),
        "quaternion_log": (r.quaternion_log, _single(q)),
        "quaternion_to_exp_form": (r.quaternion_to_exp_form, _single(q)),
        "slerp": (r.slerp, _triples(q, q[::-1], _fractions()) + [(x, x, _fractions()[2])
                                                                 for x in q]),
        "quaternion_from_scalar_last": (r.quaternion_from_scalar_last, _single(q)),
        "quaternion_to_scalar_last": (r.quaternion_to_scalar_last, _single(q)),
        "euler_to_matrix": (lambda a: r.euler_to_matrix(a, "xyz", **xyz), _single(_eulers())),
        "euler_to_matrix_zyz_intrinsic": (
            lambda a: r.euler_to_matrix(a, "zyz", extrinsic=False), _single(_eulers())),
        "matrix_to_euler": (lambda m: r.matrix_to_euler(m, "xyz", **xyz), _single(R)),
        "matrix_to_euler_zyz_intrinsic": (
            lambda m: r.matrix_to_euler(m, "zyz", extrinsic=False), _single(R)),
        "euler_to_quaternion": (lambda a: r.euler_to_quaternion(a, "xyz", **xyz),
                                _single(_eulers())),
        "euler_to_quaternion_zyz_intrinsic": (
            lambda a: r.euler_to_quaternion(a, "zyz", extrinsic=False), _single(_eulers())),
        "quaternion_to_euler": (lambda x: r.quaternion_to_euler(x, "xyz", **xyz), _single(q)),
        "quaternion_to_euler_zyz_intrinsic": (
            lambda x: r.quaternion_to_euler(x, "zyz", extrinsic=False), _single(q)),
        "quaternion_to_su2": (r.quaternion_to_su2, _single(q)),
        "su2_to_quaternion": (r.su2_to_quaternion, _single(_su2())),
        "su2_to_matrix": (r.su2_to_matrix, _single(_su2())),
        "bivector_to_rotation": (r.bivector_to_rotation, _single(_bivectors())),
        "bivector_to_rotation_4d": (
            r.bivector_to_rotation,
            _single([np.pad(b, ((0, 1), (0, 1))) for b in _bivectors()[:6]])),
        "rotation_to_bivector": (r.rotation_to_bivector, _single(R)),
        "plane_rotation": (lambda a: r.plane_rotation(4, 1, 3, a), _single(_angles())),
        "wedge": (r.wedge, _pairs(v, v[::-1])),
        "quaternion_derivative": (r.quaternion_derivative, _pairs(u, v)),
        "quaternion_derivative_space": (
            lambda a, b: r.quaternion_derivative(a, b, frame="space"), _pairs(u, v)),
        "so3_left_jacobian": (r.so3_left_jacobian, _single(v)),
        "so3_right_jacobian": (r.so3_right_jacobian, _single(v)),
        "so3_left_jacobian_inverse": (r.so3_left_jacobian_inverse, _single(_small_vectors())),
        "so3_right_jacobian_inverse": (r.so3_right_jacobian_inverse,
                                       _single(_small_vectors())),
        "quaternion_plus": (r.quaternion_plus, _pairs(q, v)),
        "quaternion_plus_space": (lambda a, b: r.quaternion_plus(a, b, frame="space"),
                                  _pairs(q, v)),
        "quaternion_minus": (r.quaternion_minus, _pairs(q, q[::-1]) + [(x, x) for x in q]),
        "quaternion_minus_space": (lambda a, b: r.quaternion_minus(a, b, frame="space"),
                                   _pairs(q, q[::-1])),
        "rigid_compose": (r.rigid_compose, [(a, t, b, s) for (a, t), (b, s) in zip(
            _pairs(q, _translations()), _pairs(q[::-1], _translations()[::-1]), strict=True)]),
        "rigid_inverse": (r.rigid_inverse, _pairs(q, _translations())),
        "rigid_apply": (r.rigid_apply, _triples(q, _translations(), v)),
        "rigid_to_matrix": (r.rigid_to_matrix, _pairs(q, _translations())),
        "matrix_to_rigid": (r.matrix_to_rigid, _single(_rigid_matrices())),
        "se3_exp": (r.se3_exp, _single(_twists())),
        "se3_log": (r.se3_log, _single(_rigid_matrices())),
    }
    # sets along the second-last axis (one result per set)
    g = _rng(6)
    sets = [np.stack([q[i % len(q)] for i in range(k, k + 5)]) for k in range(0, len(q), 3)]
    sets.append(np.stack([u[0]] * 5))  # all equal
    sets.append(np.stack([u[5], -u[5], u[5], u[6], u[6]]))  # signs mixed
    a_sets = [g.standard_normal((4, 3)) for _ in range(3)] + [
        np.outer([1.0, 2, -1, 0.5], [1.0, 0, 0]),  # collinear
        np.array([[1.0, 0, 0], [0, 1, 0], [1, 1, 0], [-1, 2, 0]]),  # coplanar
        np.array([[1.0, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]])]
    b_sets = [r.quaternion_rotate(x, a) for x, a in zip(u[3:], a_sets, strict=False)]
    b_sets[-1] = a_sets[-1]  # the identity
    c["rotation_mean"] = (r.rotation_mean, _single(sets))
    c["rotation_mean_geodesic"] = (lambda x: r.rotation_mean(x, method="geodesic"),
                                   _single(sets))
    c["align_vectors"] = (r.align_vectors, list(zip(a_sets, b_sets, strict=True)))
    # sets of one pair (shape (1, 3)): random, parallel, opposite, nearly opposite,
    # tiny and huge vectors
    one_a = [g.standard_normal(3) for _ in range(4)]
    one_b = [g.standard_normal(3) for _ in range(4)]
    one_a += [one_b[0] * 2.0, -one_b[1], -one_b[2] + 1e-9, one_b[3] * 1e-200,
              one_b[3] * 1e150, one_b[0] + 1e-17]
    one_b += [one_b[0], one_b[1], one_b[2], one_b[3], one_b[3], one_b[0]]
    c["align_vectors_one_pair"] = (r.align_vectors, [
        (a[None], b[None]) for a, b in zip(one_a, one_b, strict=True)])
    c["align_points"] = (r.align_points, list(zip(a_sets, b_sets, strict=True)))
    c["align_points_scaled"] = (lambda a, b: r.align_points(a, b, scale=True),
                                list(zip(a_sets, b_sets, strict=True)))
    # interpolation: one interpolator, batched over the times
    times = np.array([0.0, 1.0, 2.5, 3.0, 4.0])
    keys = np.stack([u[0], u[2], u[12], u[5], u[15]])
    ts = [np.float64(t) for t in (0.0, 1.0, 0.3, 2.5, 2.75, 4.0, 3.999999999, 1e-12)]
    for method in ("slerp", "squad", "spline"):
        interp = r.QuaternionInterpolator(times, keys, method=method)
        c[f"QuaternionInterpolator_{method}"] = (interp, _single(ts))
        c[f"QuaternionInterpolator_{method}_angular_velocity"] = (
            interp.angular_velocity, _single(ts))
    return c


CASES = _cases()

# Sequences along the first axis with a batch behind it: (function of the sequence
# with its batch axis first, list of single sequences).
_W = _unit_quaternions()
_SEQS = [np.stack([_W[(k + i) % 8] * (1 if i % 2 else -1) for i in range(5)])
         for k in range(4)]
_SEQS = [r.quaternion_unflip(x) for x in _SEQS]
_OMEGAS = [_rng(7).standard_normal((6, 3)), np.zeros((6, 3)),
           np.array([[PI, 0, 0]] * 6), 1e-9 * np.ones((6, 3))]
_TIMES = np.array([0.0, 0.5, 1.5, 1.75, 3.0])


def _first_axis_batch(fn: Callable[..., Any]) -> Callable[..., Any]:
    """``fn`` of an array ``(N, B, ...)`` called with ``(B, N, ...)`` (batch first)."""
    return lambda x: np.moveaxis(fn(np.moveaxis(x, 0, 1)), 1, 0)


SEQUENCE_CASES: dict[str, tuple[Callable[..., Any], Callable[..., Any], list[tuple]]] = {
    # name -> (single call, batched call, cases)
    "angular_velocity": (lambda x: r.angular_velocity(x, _TIMES),
                         _first_axis_batch(lambda x: r.angular_velocity(x, _TIMES)),
                         _single(_SEQS)),
    "angular_velocity_space": (
        lambda x: r.angular_velocity(x, _TIMES, frame="space"),
        _first_axis_batch(lambda x: r.angular_velocity(x, _TIMES, frame="space")),
        _single(_SEQS)),
    "quaternion_unflip": (r.quaternion_unflip, _first_axis_batch(r.quaternion_unflip),
                          _single([x * np.array([[1], [-1], [-1], [1], [-1]]) for x in _SEQS])),
}
for _method in ("exact", "euler", "midpoint", "rk4"):
    for _frame in ("body", "space"):
        def _integrate(x: np.ndarray, method: str = _method, frame: str = _frame
                       ) -> np.ndarray:
            return r.integrate_angular_velocity(x, 0.1, method=method, frame=frame)
        SEQUENCE_CASES[f"integrate_angular_velocity_{_method}_{_frame}"] = (
            _integrate, _first_axis_batch(_integrate), _single(_OMEGAS))


# Known mismatches, each an xfail(strict=True) until it is fixed: "name[case]" ->
# reason. None is left: every public function gives one rotation the bits of its row
# in a batch.
KNOWN: dict[str, str] = {}


def _outputs(res: Any) -> tuple[np.ndarray, ...]:
    return tuple(np.asarray(x) for x in res) if isinstance(res, tuple) else (np.asarray(res),)


def _same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype.kind in "fc":
        return bool(np.array_equal(a, b, equal_nan=True)
                    and np.array_equal(np.signbit(a.real), np.signbit(b.real))
                    and np.array_equal(np.signbit(a.imag), np.signbit(b.imag)))
    return bool(np.array_equal(a, b))


def _quiet(call: Callable[[], Any]) -> Any:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", r.GimbalLockWarning)
        return call()


@functools.cache
def _results(name: str) -> dict[str, Any]:
    """Single results, batch-of-one results and the batched results of every case."""
    if name in CASES:
        fn, cases = CASES[name]
        batched, stack_axis = fn, 0
    else:
        fn, batched, cases = SEQUENCE_CASES[name]
        stack_axis = 0
    k = len(cases)
    out: dict[str, Any] = {"k": k}
    out["single"] = [_outputs(_quiet(lambda c=c: fn(*c))) for c in cases]
    out["one"] = [_outputs(_quiet(lambda c=c: batched(*(np.asarray(a)[None] for a in c))))
                  for c in cases]
    sizes = SIZES if name != "matrix_to_axis_angle_eigen" else SIZES[:1]  # a Python loop
    for n in sizes:
        order = (np.arange(n) - START) % k  # row i holds case order[i]
        args = [np.stack([np.asarray(cases[j][a]) for j in order], axis=stack_axis)
                for a in range(len(cases[0]))]
        out[n] = (order, _outputs(_quiet(lambda args=args: batched(*args))))
    return out


def _mismatches(name: str, case: int) -> list[str]:
    res = _results(name)
    single = res["single"][case]
    found = []
    for label, got in [("batch of one", tuple(o[0] for o in res["one"][case]))] + [
            (f"rows of a batch of {n}", None) for n in SIZES if n in res]:
        if got is not None:
            if not all(_same_bits(s, g) for s, g in zip(single, got, strict=True)):
                found.append(f"{label}: {got} != single {single}")
            continue
        n = int(label.rsplit(" ", 1)[1])
        order, outs = res[n]
        rows = np.flatnonzero(order == case)
        for s, o in zip(single, outs, strict=True):
            bad = [i for i in rows if not _same_bits(s, o[i])]
            if bad:
                found.append(f"{label}, rows {bad[:4]}{'...' if len(bad) > 4 else ''}: "
                             f"{o[bad[0]]!r} != single {s!r}")
    return found


def _params() -> list[Any]:
    params = []
    for name in list(CASES) + list(SEQUENCE_CASES):
        cases = (CASES[name][1] if name in CASES else SEQUENCE_CASES[name][2])
        for i in range(len(cases)):
            marks = []
            reason = KNOWN.get(f"{name}[{i}]", KNOWN.get(name))
            if reason:
                marks.append(pytest.mark.xfail(strict=True, reason=reason))
            params.append(pytest.param(name, i, marks=marks, id=f"{name}[{i}]"))
    return params


@pytest.mark.parametrize(("name", "case"), _params())
def test_single_batch_of_one_and_batched_rows_agree(name, case):
    found = _mismatches(name, case)
    assert not found, f"{name}, case {case}: " + "; ".join(found)


def test_every_public_batched_function_is_covered():
    import inspect

    functions = {n for n in r.__all__ if inspect.isfunction(getattr(r, n))}
    covered = {n.split("_zyz")[0].removesuffix("_space").removesuffix("_geodesic")
               .removesuffix("_scaled").removesuffix("_4d") for n in CASES}
    covered |= {"angular_velocity", "quaternion_unflip", "integrate_angular_velocity"}
    random = {"random_quaternions", "random_rotation_matrices", "random_rotations_nd",
              "random_small_quaternions", "random_unit_vectors"}
    assert functions - covered - random == {"pauli_matrices"}  # no input


# ------------------------------------------------------------------ random samplers


@pytest.mark.parametrize("name", ["random_quaternions", "random_rotation_matrices",
                                  "random_unit_vectors", "random_rotations_nd"])
@pytest.mark.parametrize("seed", [0, 1, 12345])
def test_a_single_draw_is_the_first_row_of_every_batch(name, seed):
    fn = getattr(r, name)
    pre = (3,) if name in ("random_unit_vectors", "random_rotations_nd") else ()
    single = fn(*pre, None, seed)
    for n in (1, 50, 20_000):
        batch = fn(*pre, n, seed)
        assert _same_bits(single, batch[0]), (n, single, batch[0])


@pytest.mark.parametrize("method", ["haar", "ball"])
@pytest.mark.parametrize("max_angle", [0.0, 1e-9, 0.3, PI])
def test_a_single_small_rotation_is_a_batch_of_one(method, max_angle):
    # the axes of a whole batch are drawn before its angles: only a batch of one draws
    # the numbers of a single draw
    single = r.random_small_quaternions(max_angle, None, 4, method=method)
    assert _same_bits(single, r.random_small_quaternions(max_angle, 1, 4, method=method)[0])


# ---------------------------------------------------------------- exact zeros

# (function, single input, expected exact output): zeros that the formula has stay
# exact (and positive) on every path.
EXACT = {
    # w == z and x == y == 0: R[0, 0] = w^2 + x^2 - y^2 - z^2 and R[1, 1] are exactly 0
    "quaternion_to_matrix_w_equals_z": (
        r.quaternion_to_matrix, r.quaternion_normalize(np.array([1.0, 0, 0, 1])),
        np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])),
    "quaternion_to_matrix_half_turn": (r.quaternion_to_matrix, np.array([0.0, 1, 0, 0]),
                                       np.diag([1.0, -1, -1])),
    "quaternion_to_matrix_identity": (r.quaternion_to_matrix, np.array([1.0, 0, 0, 0]),
                                      np.eye(3)),
    "rotvec_to_matrix_zero": (r.rotvec_to_matrix, np.zeros(3), np.eye(3)),
    "matrix_to_quaternion_identity": (r.matrix_to_quaternion, np.eye(3),
                                      np.array([1.0, 0, 0, 0])),
    "quaternion_to_rotvec_identity": (r.quaternion_to_rotvec, np.array([1.0, 0, 0, 0]),
                                      np.zeros(3)),
    "so3_left_jacobian_zero": (r.so3_left_jacobian, np.zeros(3), np.eye(3)),
}
EXACT_KNOWN: dict[str, str] = {}


def _exact_params() -> list[Any]:
    return [pytest.param(name, shape, id=f"{name}-{shape}", marks=(
        [pytest.mark.xfail(strict=True, reason=EXACT_KNOWN[f"{name}-{shape}"])]
        if f"{name}-{shape}" in EXACT_KNOWN else []))
        for name in EXACT for shape in ((), (1,), (50,), (20_000,))]


@pytest.mark.parametrize(("name", "shape"), _exact_params())
def test_exact_zeros_of_the_formulas_stay_exact_on_every_path(name, shape):
    fn, x, want = EXACT[name]
    out = fn(np.broadcast_to(x, shape + x.shape).copy())
    rows = out.reshape((-1,) + want.shape)
    for i in sorted({0, min(START, len(rows) - 1), len(rows) - 1}):
        assert _same_bits(rows[i], want), (i, rows[i])
