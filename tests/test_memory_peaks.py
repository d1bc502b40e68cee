"""Issue 18 item 5: the functions that allocated several times their output now run
block by block (rot3d._blocks.blockwise): a bounded peak, and the same bits as the
whole-array formula on each block."""

import tracemalloc

import numpy as np
import pytest

import rot3d as r

N = 200_000
MiB = 2**20


def _inputs(n, seed=0):
    rng = np.random.default_rng(seed)
    q = r.random_quaternions(n, rng=rng)
    p = r.random_quaternions(n, rng=rng)
    v = rng.standard_normal((n, 3))
    ang = rng.uniform(-3, 3, n)
    R = r.quaternion_to_matrix(q)
    M = R + 1e-3 * rng.standard_normal((n, 3, 3))
    U = r.quaternion_to_su2(q)
    xi = rng.standard_normal((n, 6))
    return {
        "su2_to_matrix": (r.su2_to_matrix, (U,)),
        "su2_to_quaternion": (r.su2_to_quaternion, (U,)),
        "quaternion_distance": (r.quaternion_distance, (p, q)),
        "bivector_to_rotation": (r.bivector_to_rotation, (r.hat(v),)),
        "bivector_to_rotation_4d": (r.bivector_to_rotation,
                                    (np.pad(r.hat(v), ((0, 0), (0, 1), (0, 1))),)),
        "quaternion_log": (r.quaternion_log, (q,)),
        "quaternion_to_axis_angle": (r.quaternion_to_axis_angle, (q,)),
        "nearest_rotation_matrix": (r.nearest_rotation_matrix, (M,)),
        "axis_angle_to_matrix": (r.axis_angle_to_matrix, (v, ang)),
        "vee": (r.vee, (r.hat(v),)),
        "is_rotation_matrix": (r.is_rotation_matrix, (M,)),
        "axis_angle_to_matrix_by_basis": (r.axis_angle_to_matrix_by_basis, (v, ang)),
        "so3_left_jacobian": (r.so3_left_jacobian, (v,)),
        "so3_right_jacobian": (r.so3_right_jacobian, (v,)),
        "so3_left_jacobian_inverse": (r.so3_left_jacobian_inverse, (v,)),
        "so3_right_jacobian_inverse": (r.so3_right_jacobian_inverse, (v,)),
        "quaternion_plus": (r.quaternion_plus, (q, v)),
        "quaternion_minus": (r.quaternion_minus, (p, q)),
        "se3_exp": (r.se3_exp, (xi,)),
        "se3_log": (r.se3_log, (r.se3_exp(xi),)),
    }


NAMES = list(_inputs(1))


def _nbytes(out):
    return sum(o.nbytes for o in out) if isinstance(out, tuple) else out.nbytes


@pytest.mark.parametrize("name", [n for n in NAMES if not n.endswith("_4d")])
def test_peak_is_bounded(name):
    fn, args = _inputs(N)[name]
    fn(*args)  # warm-up (imports, scratch buffers)
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        out = fn(*args)
        peak = tracemalloc.get_traced_memory()[1] - base
    finally:
        tracemalloc.stop()
    assert peak <= 1.5 * _nbytes(out) + 8 * MiB, (peak / MiB, _nbytes(out) / MiB)


@pytest.mark.parametrize("name", NAMES)
def test_blocks_give_the_bits_of_the_whole_array_formula(name):
    n = 40_000 if not name.endswith("_4d") else 20_000
    fn, args = _inputs(n, seed=1)[name]
    whole = fn(*args)
    step = 10_000  # each slice takes the direct (whole-array) path
    parts = [fn(*(a[i:i + step] for a in args)) for i in range(0, n, step)]
    if isinstance(whole, tuple):
        for k, w in enumerate(whole):
            np.testing.assert_array_equal(w, np.concatenate([p[k] for p in parts]))
    else:
        np.testing.assert_array_equal(whole, np.concatenate(parts))


def test_block_path_errors_are_those_of_the_whole_array():
    U = r.quaternion_to_su2(r.random_quaternions(40_000, rng=0))
    U[30_000] *= 2
    with pytest.raises(ValueError, match="U is not unitary"):
        r.su2_to_matrix(U)
    q = r.random_quaternions(40_000, rng=0)
    q[35_000] = 0
    with pytest.raises(ValueError, match="q contains a zero quaternion"):
        r.quaternion_distance(np.ones(4), q)
    with pytest.raises(ValueError, match="q contains a zero quaternion"):
        r.quaternion_log(q)
    B = r.hat(np.ones((40_000, 3)))
    B[20_000, 0, 1] = 5
    with pytest.raises(ValueError, match="antisymmetric"):
        r.bivector_to_rotation(B)
    with pytest.raises(ValueError, match="not antisymmetric|antisymmetric"):
        r.vee(B)
    with pytest.raises(ValueError, match="zero vector paired with a non-zero angle"):
        r.axis_angle_to_matrix(np.zeros((40_000, 3)), np.ones(40_000))


# Functions whose rows are not independent (finite differences and prefix products
# along time) or that draw random numbers: they run block by block in their own loops,
# whose block size is the module's BLOCK_ROWS. Patching it to a huge value gives the
# whole-array path, which must give the same bits.


def _sequence_cases(n, seed=0):
    rng = np.random.default_rng(seed)
    omega = rng.standard_normal((n, 3))
    q = r.integrate_angular_velocity(0.1 * omega, 1e-3)
    t = np.cumsum(rng.uniform(0.5, 1.5, n)) * 1e-3
    omega_b = rng.standard_normal((n // 4, 4, 3))
    q_b = r.integrate_angular_velocity(omega_b, 1e-2)
    return {
        "angular_velocity": lambda: r.angular_velocity(q, t),
        "angular_velocity_space_batched": lambda: r.angular_velocity(
            3.0 * q_b, t[: n // 4], frame="space"),
        "integrate_angular_velocity": lambda: r.integrate_angular_velocity(omega, 1e-3),
        "integrate_euler_space_batched": lambda: r.integrate_angular_velocity(
            omega_b, 1e-2, frame="space", method="euler"),
        "random_rotations_nd": lambda: r.random_rotations_nd(3, n, rng=seed),
        "random_rotations_nd_4": lambda: r.random_rotations_nd(4, (2, n // 2), rng=seed),
        "random_small_quaternions": lambda: r.random_small_quaternions(0.3, n, rng=seed),
        "random_small_quaternions_ball": lambda: r.random_small_quaternions(
            0.3, n, rng=seed, method="ball"),
    }


SEQUENCE_NAMES = list(_sequence_cases(8))
PEAK_FACTOR = {"integrate_angular_velocity": 2.0, "random_small_quaternions": 2.0}


@pytest.mark.parametrize("name", ["angular_velocity", "integrate_angular_velocity",
                                  "random_rotations_nd", "random_small_quaternions"])
def test_sequence_and_sampler_peaks_are_bounded(name):
    call = _sequence_cases(N)[name]
    call()
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        out = call()
        peak = tracemalloc.get_traced_memory()[1] - base
    finally:
        tracemalloc.stop()
    bound = PEAK_FACTOR.get(name, 1.5) * out.nbytes + 8 * MiB
    assert peak <= bound, (peak / MiB, out.nbytes / MiB)


@pytest.mark.parametrize("name", SEQUENCE_NAMES)
def test_sequence_and_sampler_blocks_give_the_whole_array_bits(name, monkeypatch):
    import rot3d.motion
    import rot3d.random

    call = _sequence_cases(40_000, seed=2)[name]
    blocked = call()
    for module in (rot3d.motion, rot3d.random):
        monkeypatch.setattr(module, "BLOCK_ROWS", 10**9)
    whole = call()
    np.testing.assert_array_equal(blocked, whole)


def test_is_rotation_matrix_blocks_keep_bools_and_non_finite_rows():
    R = r.random_rotation_matrices(40_000, rng=3)
    R[::7] *= 1.001
    R[::11, 0] *= -1
    R[::13, 1, 2] = np.nan
    ok = r.is_rotation_matrix(R.reshape(2, 20_000, 3, 3))
    assert ok.dtype == bool and ok.shape == (2, 20_000)
    parts = [r.is_rotation_matrix(R[i:i + 10_000]) for i in range(0, 40_000, 10_000)]
    np.testing.assert_array_equal(ok.ravel(), np.concatenate(parts))


def test_sequence_block_errors_are_those_of_the_whole_array():
    q = r.random_quaternions(40_000, rng=0)
    t = np.arange(40_000.0)
    q[30_000] = 0
    with pytest.raises(ValueError, match="q contains a zero quaternion"):
        r.angular_velocity(q, t)
    q[30_000, 0] = np.inf
    with pytest.raises(ValueError, match="q contains NaN or infinite values"):
        r.angular_velocity(q, t)
    with pytest.raises(ValueError, match="q must have shape"):
        r.angular_velocity(r.random_quaternions(39_999, rng=0), t)
    v = np.zeros((40_000, 3))
    v[25_000] = [7.0, 0, 0]
    with pytest.raises(ValueError, match=r"got \|v\| = 7.0"):
        r.so3_left_jacobian_inverse(v)
    T = r.se3_exp(np.zeros((40_000, 6)))
    T[35_000, 3, 0] = 0.5
    with pytest.raises(ValueError, match="differs from it by up to 0.5"):
        r.se3_log(T)
    with pytest.raises(ValueError, match="the batch shapes of p, q do not broadcast"):
        r.quaternion_minus(np.ones((40_000, 4)), np.ones((3, 4)))
