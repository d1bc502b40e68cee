"""The fast paths (block-wise kernels for large batches, Python-float code for a single
rotation, ``validate=False``) give the results of the simple whole-array code.

Kernels that evaluate element-wise give the very same bits. Kernels that assemble their
result with a small BLAS matrix product (quaternion -> matrix, rotation vector -> matrix,
matrix -> quaternion and rotation vector, canonical quaternions) round differently
(fused multiply-adds, another order of summation), so they are compared to 2e-15: both
roundings are that close to the exact value (checked in 100-bit arithmetic). The
quaternion product runs in complex arithmetic (another grouping of its sums) and is
compared to a few ulp of ``|p| |q|``."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import rot3d
from rot3d import _blocks, _kernels
from rot3d._checks import as_quaternions, as_rotation_matrices
from rot3d.axis_angle import _axis_angle_from_matrix, _rotvec_to_matrix
from rot3d.euler import GimbalLockWarning
from rot3d.quaternion import _canonical, _from_matrix, _multiply, _rotate, _to_matrix

B = _blocks.BLOCK_ROWS
# Around one block, several blocks and a remainder, and above the block-wise threshold.
SIZES = [1, 5, B - 1, B, B + 1, 2 * B + 1, 3 * B + 17]


def _quaternions(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    q = rng.standard_normal((n, 4)) * rng.uniform(0.1, 10.0, (n, 1))
    q[::7, 0] = 0.0  # half turns: the canonical sign rule for w == 0
    q[::11, 1] = 0.0
    return q


def _rotvec_from_matrix(R: np.ndarray) -> np.ndarray:
    """The rotation vectors of the simple axis-angle algorithm (the reference)."""
    axis, angle = _axis_angle_from_matrix(R)
    return axis * angle[..., None]


def _close(actual: np.ndarray, expected: np.ndarray) -> None:
    """Equal to rounding: the kernels that assemble their result by a BLAS product."""
    np.testing.assert_allclose(actual, expected, rtol=0, atol=2e-15)


def _close_product(actual: np.ndarray, p: np.ndarray, q: np.ndarray) -> None:
    """The kernel's Hamilton product (complex arithmetic, another grouping of the sums)
    against ``_multiply``: to a few ulp of ``|p| |q|`` (``|p q| = |p| |q|``)."""
    expected = _multiply(p, q)
    scale = np.linalg.norm(p, axis=-1) * np.linalg.norm(q, axis=-1)
    error = np.abs(actual - expected).max(axis=-1)
    assert actual.shape == expected.shape
    assert (error <= 4 * np.finfo(float).eps * scale).all(), error.max()


def _matrices(n: int, seed: int = 1) -> np.ndarray:
    return _to_matrix(as_quaternions(_quaternions(n, seed)))


def _simple_euler_matrix(angles: np.ndarray, seq: str, extrinsic: bool) -> np.ndarray:
    first, second, third = (
        {"x": rot3d.rotation_matrix_x, "y": rot3d.rotation_matrix_y,
         "z": rot3d.rotation_matrix_z}[seq[k]](angles[..., k]) for k in range(3))
    return third @ (second @ first) if extrinsic else first @ (second @ third)


# ------------------------------------------------------- block-wise == whole-array


@pytest.mark.parametrize("n", SIZES)
def test_quaternion_kernels_equal_the_simple_formulas(n):
    q, p = _quaternions(n), _quaternions(n, 2)
    v = np.random.default_rng(3).standard_normal((n, 3))
    unit = as_quaternions(q)
    _close(rot3d.quaternion_to_matrix(q), _to_matrix(unit))
    _close_product(rot3d.quaternion_multiply(p, q), p, q)
    np.testing.assert_array_equal(rot3d.quaternion_rotate(q, v), _rotate(q, v))
    _close(rot3d.quaternion_canonical(q), _canonical(unit))
    assert not np.signbit(rot3d.quaternion_canonical(q)[..., 0]).any()


@pytest.mark.parametrize("n", SIZES)
def test_matrix_kernels_equal_the_simple_formulas(n):
    R = _matrices(n)
    expected = _from_matrix(R)
    _close(rot3d.matrix_to_quaternion(R), expected)
    np.testing.assert_array_equal(rot3d.matrix_to_quaternion(R, validate=False),
                                  rot3d.matrix_to_quaternion(R))
    axis, angle = _axis_angle_from_matrix(R)
    got_axis, got_angle = rot3d.matrix_to_axis_angle(R)
    np.testing.assert_array_equal(got_axis, axis)
    np.testing.assert_array_equal(got_angle, angle)
    # matrix -> rotation vector goes through the quaternion kernels
    _close(rot3d.matrix_to_rotvec(R), _rotvec_from_matrix(R))
    np.testing.assert_array_equal(rot3d.matrix_to_rotvec(R, validate=False),
                                  rot3d.matrix_to_rotvec(R))


@pytest.mark.parametrize("n", SIZES)
def test_rotvec_kernel_equals_the_simple_formula(n):
    v = np.random.default_rng(4).standard_normal((n, 3)) * 2.0
    v[::5] *= 1e-6  # tiny angles: the Taylor branch in some blocks
    v[::13] = 0.0  # the identity: the general code for those blocks
    _close(rot3d.rotvec_to_matrix(v), _rotvec_to_matrix(v))


def _same_bits(a: np.ndarray, b: np.ndarray) -> None:
    """Equal including the sign of zeros."""
    np.testing.assert_array_equal(np.signbit(a), np.signbit(b))
    np.testing.assert_array_equal(a, b)


def test_zero_signs_survive_the_kernels():
    # Elementary rotations by 0 hold -0.0 entries (-sin 0).
    angles = np.zeros((2 * B + 3, 3))
    angles[::3, 1] = 0.5
    R = rot3d.euler_to_matrix(angles, "zyx", extrinsic=False)
    _same_bits(rot3d.matrix_to_quaternion(R), _from_matrix(R))
    q = np.zeros((2 * B + 3, 4))
    q[:, 0] = 1.0
    q[::2, 2] = -0.0
    # Canonical quaternions and the matrices of these have no negative zeros at all.
    _same_bits(rot3d.quaternion_to_matrix(q), _to_matrix(as_quaternions(q)) + 0.0)
    _same_bits(rot3d.quaternion_canonical(q), _canonical(as_quaternions(q)))


def test_special_matrices_in_a_large_batch_match_the_simple_path():
    specials = [np.eye(3), np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, 1.0, -1.0]),
                np.diag([-1.0, -1.0, 1.0]), rot3d.rotvec_to_matrix([0.0, 0.0, 1e-12])]
    for R in specials:
        stack = np.broadcast_to(R, (2 * B + 3, 3, 3)).copy()
        np.testing.assert_array_equal(rot3d.matrix_to_quaternion(stack), _from_matrix(stack))
        _close(rot3d.matrix_to_rotvec(stack), _rotvec_from_matrix(stack))


def test_extreme_quaternions_in_a_large_batch_take_the_general_code():
    q = _quaternions(2 * B + 5)
    q[10] = [1e-300, 2e-300, 0.0, 0.0]  # squares underflow
    q[B + 3] = [5e-324, 0.0, 0.0, 0.0]  # subnormal
    q[B + 4] = [1e300, 1e300, 0.0, 0.0]  # squares overflow
    q[B + 5] = [1e154, 1e154, 1e154, 1e154]  # squares finite, their sum overflows
    _close(rot3d.quaternion_to_matrix(q), _to_matrix(as_quaternions(q)))
    _close(rot3d.quaternion_canonical(q), _canonical(as_quaternions(q)))
    # The rotation takes q as given; these rows are normalised first, in a batch and alone.
    v = np.random.default_rng(30).standard_normal((2 * B + 5, 3))
    expected = _rotate(as_quaternions(q), v)
    np.testing.assert_allclose(rot3d.quaternion_rotate(q, v), expected, rtol=0, atol=1e-14)
    for i in (10, B + 3, B + 4, B + 5):
        np.testing.assert_allclose(rot3d.quaternion_rotate(q[i], v[i]), expected[i],
                                   rtol=0, atol=1e-14)


@pytest.mark.parametrize("extrinsic", [True, False])
@pytest.mark.parametrize("seq", ["xyz", "zyx", "zxz", "yxy"])
def test_euler_matrix_kernel_matches_the_elementary_product(seq, extrinsic):
    angles = np.random.default_rng(5).uniform(-np.pi, np.pi, (2 * B + 9, 3))
    got = rot3d.euler_to_matrix(angles, seq, extrinsic=extrinsic)
    np.testing.assert_allclose(got, _simple_euler_matrix(angles, seq, extrinsic),
                               rtol=0, atol=1e-15)
    # Blocks and single rotations run the same operations.
    for i in (0, B - 1, B, 2 * B + 8):
        np.testing.assert_array_equal(
            rot3d.euler_to_matrix(angles[i], seq, extrinsic=extrinsic), got[i])


def test_euler_angles_of_a_large_batch_equal_those_of_its_rows():
    R = _matrices(2 * B + 3)
    q = rot3d.matrix_to_quaternion(R)
    big = rot3d.matrix_to_euler(R, "zyx", extrinsic=False)
    np.testing.assert_array_equal(rot3d.matrix_to_euler(R, "zyx", extrinsic=False,
                                                        validate=False), big)
    # (quaternion_to_euler normalises its input again: equal to rounding, where an angle
    # of pi may come out as the same angle -pi + 4e-16)
    difference = rot3d.quaternion_to_euler(q, "zyx", extrinsic=False) - big
    np.testing.assert_allclose(np.angle(np.exp(1j * difference)), 0.0, rtol=0, atol=4e-15)
    for i in (0, B, 2 * B + 2):
        # one matrix: the quaternion by Python floats, with the kernel's operations
        np.testing.assert_array_equal(rot3d.matrix_to_euler(R[i], "zyx", extrinsic=False),
                                      big[i])
        np.testing.assert_array_equal(rot3d.matrix_to_euler(R[i:i + 1], "zyx",
                                                            extrinsic=False)[0], big[i])


def test_gimbal_lock_warning_is_issued_once_with_the_total_count():
    angles = np.zeros((2 * B + 1, 3))
    angles[:, 1] = np.pi / 2  # every rotation locked, in every block
    R = rot3d.euler_to_matrix(angles, "xyz", extrinsic=True)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        rot3d.matrix_to_euler(R, "xyz", extrinsic=True)
    locks = [w for w in caught if issubclass(w.category, GimbalLockWarning)]
    assert len(locks) == 1
    assert f"{2 * B + 1} of {2 * B + 1} rotations" in str(locks[0].message)
    assert locks[0].filename == __file__  # points at the caller


def test_slerp_and_rotvec_quaternion_conversions_blockwise():
    n = 2 * B + 7
    p, q = as_quaternions(_quaternions(n)), as_quaternions(_quaternions(n, 9))
    t = np.random.default_rng(6).random(n)
    got = rot3d.slerp(p, q, t)
    for i in (0, B, n - 1):
        np.testing.assert_array_equal(rot3d.slerp(p[i:i + 1], q[i:i + 1], t[i:i + 1])[0],
                                      got[i])
    v = rot3d.quaternion_to_rotvec(q)
    np.testing.assert_array_equal(v[B:B + 3], rot3d.quaternion_to_rotvec(q[B:B + 3]))
    back = rot3d.rotvec_to_quaternion(v)
    np.testing.assert_array_equal(back[B:B + 3], rot3d.rotvec_to_quaternion(v[B:B + 3]))


# -------------------------------------------------------------------- broadcasting


def test_broadcast_shapes_through_the_kernels():
    n = B + 3
    q = _quaternions(2 * 3 * n).reshape(2, 3, n, 4)
    p = _quaternions(3 * n, 7).reshape(3, n, 4)
    _close_product(rot3d.quaternion_multiply(p, q), np.broadcast_to(p, q.shape), q)
    one = _quaternions(1, 3)[0]
    _close_product(rot3d.quaternion_multiply(one, q), np.broadcast_to(one, q.shape), q)
    # A partial broadcast, (3, 1) against (1, n): materialised, same result.
    a, b = _quaternions(3, 4)[:, None, :], _quaternions(n, 5)[None, :, :]
    _close_product(rot3d.quaternion_multiply(a, b), *np.broadcast_arrays(a, b))
    R = rot3d.quaternion_to_matrix(q)
    assert R.shape == (2, 3, n, 3, 3)
    np.testing.assert_array_equal(R.reshape(-1, 3, 3),
                                  rot3d.quaternion_to_matrix(q.reshape(-1, 4)))
    assert rot3d.quaternion_to_matrix(np.ones((0, 4))).shape == (0, 3, 3)
    assert rot3d.matrix_to_quaternion(np.ones((2, 0, 3, 3))).shape == (2, 0, 4)


@pytest.mark.parametrize("n", [10, 3 * B, 3 * B + 1, 2**17 + 5])
def test_one_rotation_of_many_vectors(n):
    q = as_quaternions(_quaternions(1, 8))[0]
    v = np.random.default_rng(9).standard_normal((n, 3)) * 10.0
    got = rot3d.quaternion_rotate(q, v)
    np.testing.assert_allclose(got, _rotate(q, v), rtol=0, atol=4e-15 * 10.0 * 3)
    assert rot3d.quaternion_rotate(q[None, None], v).shape == (1, n, 3)
    np.testing.assert_array_equal(rot3d.quaternion_rotate(q[None, None], v)[0], got)


@pytest.mark.parametrize("q", [_quaternions(1, 8)[0], np.array([1.0, 0.0, 0.0, 0.0]),
                               np.array([0.5, 0.5, 0.5, 0.5])],
                         ids=["random", "identity", "permutation"])
@pytest.mark.parametrize("n", [7, 3 * B + 5])
def test_one_rotation_of_many_vectors_rejects_any_bad_vector(q, n):
    # The check reads one row of R @ v.T when the first row of R has no zero (random
    # q), else the whole product (the identity and the cyclic permutation have zeros).
    v = np.random.default_rng(17).standard_normal((n, 3))
    got = rot3d.quaternion_rotate(q, v)
    np.testing.assert_allclose(got, _rotate(as_quaternions(q), v), rtol=0, atol=4e-15 * 5.0)
    for k in range(3):
        for bad in (np.nan, np.inf, -np.inf):
            w = v.copy()
            w[n - 2 - k, k] = bad
            with pytest.raises(ValueError, match="v contains NaN or infinite values"):
                rot3d.quaternion_rotate(q, w)
    big = v.copy()
    big[3] = [1e308, -1e308, 1e308]  # finite input, whose rotation may overflow: no error
    with np.errstate(over="ignore", invalid="ignore"):
        np.testing.assert_array_equal(rot3d.quaternion_rotate(q, big)[4:], got[4:])


def test_finite_sees_every_bad_entry_in_every_layout():
    rng = np.random.default_rng(3)
    rows = _blocks.scratch(9, 1000)  # rows of scratch memory: not C-contiguous
    rows[...] = rng.standard_normal((9, 1000))
    arrays = [rng.standard_normal(1000), rng.standard_normal((1000, 4)), rows,
              rng.standard_normal((1000, 4))[:, 1:],  # rows of contiguous columns
              rng.standard_normal(2000)[::2]]  # strided
    for a in arrays:
        assert _kernels.finite(a)
        for bad in (np.nan, np.inf, -np.inf):
            b = a.copy() if a is not rows else a
            saved = b.flat[577]
            b.flat[577] = bad
            assert not _kernels.finite(b)
            b.flat[577] = saved
        b = a.copy() if a is not rows else a
        saved = b.flat[3]
        b.flat[3] = 1e300  # finite, its square overflows: still finite
        assert _kernels.finite(b)
        b.flat[3] = saved


# ------------------------------------------------------------- single rotations


def test_single_rotation_paths_equal_the_batch_of_one():
    rng = np.random.default_rng(10)
    q = _quaternions(40, 11)
    p = _quaternions(40, 12)
    v = rng.standard_normal((40, 3))
    R = _matrices(40, 13)
    angles = rng.uniform(-3.0, 3.0, (40, 3))
    rotvec = rng.standard_normal((40, 3))
    for i in range(40):
        cases = [
            (rot3d.quaternion_to_matrix, (q[i],)),
            (rot3d.quaternion_multiply, (p[i], q[i])),
            (rot3d.quaternion_rotate, (q[i], v[i])),
            (rot3d.quaternion_canonical, (q[i],)),
            (rot3d.matrix_to_quaternion, (R[i],)),
            (rot3d.matrix_to_rotvec, (R[i],)),
            (rot3d.rotvec_to_matrix, (rotvec[i],)),
            (lambda a: rot3d.euler_to_matrix(a, "xyz", extrinsic=True), (angles[i],)),
            (lambda a: rot3d.matrix_to_euler(a, "xyz", extrinsic=True), (R[i],)),
            (lambda a: rot3d.quaternion_to_euler(a, "zxz", extrinsic=False), (q[i],)),
            (lambda a, b: rot3d.slerp(a, b, 0.3), (p[i], q[i])),
        ]
        for k, (fn, args) in enumerate(cases):
            single = fn(*args)
            batch = fn(*(a[None] for a in args))[0]
            if k == 1:  # the product of non-unit quaternions: relative to |p| |q|
                _close_product(batch[None], p[i][None], q[i][None])
                _close_product(single[None], p[i][None], q[i][None])
            elif k in (0, 3, 4, 5, 6, 8):  # BLAS-assembled kernels: equal to rounding
                np.testing.assert_allclose(single, batch, rtol=0, atol=4e-15)
            else:
                np.testing.assert_array_equal(single, batch)
            listed = fn(*(a.tolist() for a in args))  # lists take the same path
            np.testing.assert_array_equal(listed, single)
        axis, angle = rot3d.matrix_to_axis_angle(R[i])
        axes, angles_ = rot3d.matrix_to_axis_angle(R[i][None])
        np.testing.assert_array_equal(axis, axes[0])
        assert angle == angles_[0]


def test_single_rotation_paths_keep_every_check():
    with pytest.raises(ValueError, match="zero quaternion"):
        rot3d.quaternion_to_matrix([0.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="NaN or infinite"):
        rot3d.quaternion_to_matrix([np.nan, 0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="NaN or infinite"):
        rot3d.quaternion_multiply([1.0, 0.0, 0.0, np.inf], [1.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="NaN or infinite"):
        rot3d.quaternion_rotate([1.0, 0.0, 0.0, 0.0], [np.nan, 0.0, 0.0])
    with pytest.raises(ValueError, match="not orthogonal"):
        rot3d.matrix_to_quaternion(np.eye(3) * 1.01)
    with pytest.raises(ValueError, match="determinant -1"):
        rot3d.matrix_to_quaternion(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError, match="not orthogonal"):
        rot3d.matrix_to_rotvec([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.0]])
    with pytest.raises(ValueError, match="NaN or infinite"):
        rot3d.rotvec_to_matrix([0.0, np.inf, 0.0])
    with pytest.raises(ValueError, match="NaN or infinite"):
        rot3d.euler_to_matrix([0.0, np.nan, 0.0], "xyz", extrinsic=True)
    with pytest.raises(TypeError, match="real"):
        rot3d.quaternion_to_matrix([1j, 0, 0, 0])
    # Python ints are numbers too.
    np.testing.assert_array_equal(rot3d.quaternion_to_matrix([1, 0, 0, 0]), np.eye(3))


# ------------------------------------------------------------ errors in large batches


def test_bad_rows_in_large_batches_give_the_simple_path_errors():
    n = 2 * B + 1
    q = _quaternions(n)
    q[B + 2] = 0.0
    with pytest.raises(ValueError, match="q contains a zero quaternion"):
        rot3d.quaternion_to_matrix(q)
    q[B + 2, 0] = np.nan
    with pytest.raises(ValueError, match="q contains NaN or infinite values"):
        rot3d.quaternion_to_matrix(q)
    with pytest.raises(ValueError, match="p contains NaN or infinite values"):
        rot3d.quaternion_multiply(q, _quaternions(n))
    R = _matrices(n)
    R[n - 1] *= 1.001
    with pytest.raises(ValueError, match="not orthogonal.*nearest_rotation_matrix"):
        rot3d.matrix_to_quaternion(R)
    with pytest.raises(ValueError, match="not orthogonal"):
        rot3d.matrix_to_euler(R, "xyz", extrinsic=True)
    with pytest.raises(ValueError, match="not orthogonal"):
        rot3d.matrix_to_rotvec(R)
    # validate=False takes it as given (only non-finite values are still rejected).
    assert rot3d.matrix_to_quaternion(R, validate=False).shape == (n, 4)
    R[n - 1] /= 1.001
    R[B, :, 2] *= -1.0  # a reflection
    with pytest.raises(ValueError, match="determinant -1"):
        rot3d.matrix_to_quaternion(R)
    R[3, 0, 0] = np.inf
    with pytest.raises(ValueError, match="R contains NaN or infinite values"):
        rot3d.matrix_to_quaternion(R, validate=False)
    with pytest.raises(ValueError, match="atol must be finite and non-negative"):
        rot3d.matrix_to_quaternion(_matrices(n), atol=-1.0)


def test_validation_threshold_is_the_same_in_blocks_and_whole():
    R = _matrices(2 * B + 1)
    noisy = R + 1e-5 * np.random.default_rng(14).standard_normal(R.shape)
    err = float(np.max(np.abs(np.swapaxes(noisy, -1, -2) @ noisy - np.eye(3))))
    rot3d.matrix_to_quaternion(noisy, atol=1.01 * err)  # accepted
    with pytest.raises(ValueError, match="not orthogonal"):
        rot3d.matrix_to_quaternion(noisy, atol=0.99 * err)
    as_rotation_matrices(noisy, atol=1.01 * err)


def test_single_rotation_paths_at_hard_angles():
    u = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
    mats = [np.eye(3), np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, -1.0, 1.0])]
    for angle in (1e-12, 1e-5, 0.5 * np.pi, np.pi - 1e-12, np.pi - 1e-7, np.pi):
        mats.append(rot3d.axis_angle_to_matrix(u, angle))
        mats.append(rot3d.axis_angle_to_matrix(-u, angle))
    for R in mats:
        _close(rot3d.matrix_to_rotvec(R), rot3d.matrix_to_rotvec(R[None])[0])
        _close(rot3d.matrix_to_quaternion(R), rot3d.matrix_to_quaternion(R[None])[0])
        axis, angle = rot3d.matrix_to_axis_angle(R)
        axes, angles = rot3d.matrix_to_axis_angle(R[None])
        np.testing.assert_array_equal(axis, axes[0])
        assert angle == angles[0]
    one = np.array([1.0, 0.0, 0.0, 0.0])
    for p, q in [(one, one), (one, -one), (one, [0.0, 1.0, 0.0, 0.0]),
                 (one, [1.0, 1e-9, 0.0, 0.0]), ([0.0, 0.0, 0.0, 2.0], [0.0, 0.0, 1e-3, -1.0])]:
        for t in (0.0, 0.25, 1.0, 1.5, -0.5):
            single = rot3d.slerp(p, q, t)
            batch = rot3d.slerp(np.asarray(p)[None], np.asarray(q)[None], np.array([t]))[0]
            np.testing.assert_array_equal(single, batch)


def test_non_contiguous_integer_and_read_only_inputs():
    n = 2 * B + 5
    q = _quaternions(2 * n)
    strided = q[::2]  # non-contiguous rows
    fortran = np.asfortranarray(q[:n])
    frozen = q[:n].copy()
    frozen.setflags(write=False)
    for x in (strided, fortran, frozen):
        _close(rot3d.quaternion_to_matrix(x), _to_matrix(as_quaternions(np.ascontiguousarray(x))))
        _close_product(rot3d.quaternion_multiply(x, x), np.ascontiguousarray(x),
                       np.ascontiguousarray(x))
    ints = np.random.default_rng(15).integers(-5, 6, (n, 4))
    ints[ints[:, 0] == 0, 0] = 1
    _close(rot3d.quaternion_to_matrix(ints), _to_matrix(as_quaternions(ints.astype(float))))
    R = _matrices(n)
    _close(rot3d.matrix_to_quaternion(np.swapaxes(np.swapaxes(R, -1, -2).copy(), -1, -2)),
           _from_matrix(R))
    nested = R[:3].tolist()  # a small batch given as nested lists
    _close(rot3d.matrix_to_quaternion(nested), _from_matrix(R[:3]))
    v = np.random.default_rng(16).standard_normal((3, n)).T  # (n, 3) view of a transpose
    _close(rot3d.rotvec_to_matrix(v), _rotvec_to_matrix(np.ascontiguousarray(v)))
    # The input is never modified.
    before = q.copy()
    rot3d.quaternion_to_matrix(q)
    rot3d.quaternion_canonical(q)
    np.testing.assert_array_equal(q, before)


# ---------------------------------------------- a batch of one takes the single path

_RNG = np.random.default_rng(42)
_N = 3 * B + 5
_Q, _P = _RNG.standard_normal((_N, 4)), _RNG.standard_normal((_N, 4))
_V, _T = _RNG.standard_normal((_N, 3)), _RNG.uniform(0, 1, _N)
_ANGLES = _RNG.uniform(-3, 3, (_N, 3))
_R = rot3d.quaternion_to_matrix(_Q)
#: The functions that serve a batch of one by their single-rotation code
#: (rot3d._blocks.small_batches), with batched arguments.
SMALL_BATCHES = {
    "quaternion_canonical": (rot3d.quaternion_canonical, (_Q,)),
    "quaternion_multiply": (rot3d.quaternion_multiply, (_P, _Q)),
    "rotvec_to_matrix": (rot3d.rotvec_to_matrix, (_V,)),
    "rotvec_to_matrix_small": (rot3d.rotvec_to_matrix, (1e-7 * _V,)),
    "matrix_to_rotvec": (rot3d.matrix_to_rotvec, (_R,)),
    "rotvec_to_quaternion": (rot3d.rotvec_to_quaternion, (3 * _V,)),
    "quaternion_rotate": (rot3d.quaternion_rotate, (_Q, _V)),
    "quaternion_to_matrix": (rot3d.quaternion_to_matrix, (_Q,)),
    "slerp": (rot3d.slerp, (_P, _Q, _T)),
    "matrix_to_axis_angle": (lambda R: rot3d.matrix_to_axis_angle(R)[0], (_R,)),
    "euler_to_matrix": (lambda a: rot3d.euler_to_matrix(a, "xyz", extrinsic=True),
                        (_ANGLES,)),
    "euler_to_quaternion": (
        lambda a: rot3d.euler_to_quaternion(a, "zxz", extrinsic=False), (_ANGLES,)),
    "matrix_to_quaternion": (rot3d.matrix_to_quaternion, (_R,)),
    "matrix_to_quaternion_unchecked": (
        lambda R: rot3d.matrix_to_quaternion(R, validate=False), (_R,)),
    "matrix_to_euler": (lambda R: rot3d.matrix_to_euler(R, "zyx", extrinsic=False),
                        (_R,)),
    "quaternion_to_euler": (
        lambda q: rot3d.quaternion_to_euler(q, "zyx", extrinsic=False), (_Q,)),
}


@pytest.mark.parametrize("name", sorted(SMALL_BATCHES))
def test_a_batch_of_one_has_the_bits_of_its_row_in_a_large_batch(name):
    fn, args = SMALL_BATCHES[name]
    big = fn(*args)
    for i in (0, 7, B + 3, _N - 1):
        one = fn(*(a[i : i + 1] for a in args))
        nested = fn(*(a[i : i + 1][None] for a in args))
        single = fn(*(a[i] for a in args))
        assert one.shape == (1,) + big.shape[1:]
        assert nested.shape == (1, 1) + big.shape[1:]
        for got in (one[0], nested[0, 0], single):
            assert np.array_equal(got, big[i]) and np.array_equal(
                np.signbit(got), np.signbit(big[i]))


def test_batch_of_one_passes_other_input_through():
    q = _Q[:1]
    # one batched argument and one unbatched: the broadcast batch shape (1,)
    assert rot3d.quaternion_rotate(q, _V[0]).shape == (1, 3)
    assert rot3d.quaternion_rotate(_Q[0], _V[:1][None]).shape == (1, 1, 3)
    # a batch of one quaternion and many vectors: the general path
    np.testing.assert_array_equal(rot3d.quaternion_rotate(q, _V[:5]),
                                  rot3d.quaternion_rotate(_Q[0], _V[:5]))
    # lists, float32, keyword arguments and empty batches are not touched
    assert rot3d.quaternion_to_matrix([[1.0, 0, 0, 0]]).shape == (1, 3, 3)
    assert rot3d.quaternion_to_matrix(q.astype(np.float32)).dtype == np.float32
    assert rot3d.quaternion_to_matrix(q=q).shape == (1, 3, 3)
    assert rot3d.quaternion_to_matrix(np.empty((0, 4))).shape == (0, 3, 3)
    assert rot3d.slerp(_P[:1], _Q[:1], 0.5).shape == (1, 4)
    # errors are those of the general path
    with pytest.raises(ValueError, match="q contains NaN or infinite values"):
        rot3d.quaternion_to_matrix(np.full((1, 4), np.nan))


def test_rotvec_to_quaternion_kernel_equals_the_simple_formula():
    from rot3d.quaternion import _rotvec_to_quaternion

    rng = np.random.default_rng(8)
    v = rng.standard_normal((3 * B + 5, 3)) * rng.uniform(0.1, 10.0, (3 * B + 5, 1))
    v[::13] = 0.0  # the identity: the general code's rows
    v[1:4] = [[np.pi, 0, 0], [0, -np.pi, 0], [0, 0, 3 * np.pi]]  # w = 0 and w < 0
    v[4] = [1e-9, 0, 0]  # the Taylor branch of sinc
    v[5] = [1e-160, 0, 0]  # a square below the safe range
    got = rot3d.rotvec_to_quaternion(v)
    want = _rotvec_to_quaternion(v)
    assert np.array_equal(got, want) and np.array_equal(np.signbit(got), np.signbit(want))
    for i in range(12):
        assert np.array_equal(rot3d.rotvec_to_quaternion(v[i]), got[i])


def test_one_pair_of_vectors_gives_the_bits_of_its_set_in_a_batch():
    # align_vectors of one pair: the Python-float path for (3,) and (1, 3) vectors, and
    # the array path for a batch of one-pair sets, run the same operations
    rng = np.random.default_rng(12)
    b = rng.standard_normal((40, 1, 3))
    a = rng.standard_normal((40, 1, 3))
    a[:4] = b[:4] * np.array([2.0, -1.0, 1e-200, 1e150])[:, None, None]  # special
    a[4] = -b[4] + 1e-9
    q, rssd = rot3d.align_vectors(a, b)
    for i in range(40):
        for x, y in ((a[i, 0], b[i, 0]), (a[i], b[i]), (a[i, 0].tolist(), b[i, 0].tolist())):
            qi, ri = rot3d.align_vectors(x, y)
            assert qi.shape == (4,) and np.shape(ri) == ()
            assert qi.tobytes() == q[i].tobytes() and ri.tobytes() == rssd[i].tobytes()


def test_slerp_single_paths_have_no_negative_zeros():
    # the kernel writes its rows by a product with the identity, which sums from +0
    p = np.array([-1e-9, -1.0, -0.0, -0.0])
    q = np.array([-np.sqrt(0.5), -0.0, -0.0, -np.sqrt(0.5)])
    batch = rot3d.slerp(np.stack([p] * 50), np.stack([q] * 50), np.zeros(50))[0]
    assert not np.signbit(batch[2:]).any()
    for t in (0.0, np.float64(0.0), np.zeros(1)):
        one = rot3d.slerp(p[None], q[None], t) if np.ndim(t) else rot3d.slerp(p, q, t)
        assert one.reshape(4).tobytes() == batch.tobytes()


@pytest.mark.parametrize("n", SIZES)
def test_normalize_kernel_has_the_bits_of_the_whole_array_code(n):
    q = _quaternions(n, 4)
    q[::5, 1] = -0.0
    if n > 3:
        q[1] = [1e-300, -0.0, 3e-301, 0.0]  # subnormal risk: the block's general code
        q[2] = [1e300, -1e300, 2.0, -0.0]  # overflow risk
    got = rot3d.quaternion_normalize(q)
    assert got.tobytes() == as_quaternions(q).tobytes()
    bad = q.copy()
    bad[n // 2, 3] = np.nan
    with pytest.raises(ValueError) as kernel_error:
        rot3d.quaternion_normalize(bad)
    with pytest.raises(ValueError) as simple_error:
        as_quaternions(bad)
    assert str(kernel_error.value) == str(simple_error.value)


@pytest.mark.parametrize("n", [8, 29119, 29120, 29121, 58247, 100003])
def test_one_rotation_in_pieces_has_the_bits_of_one_product(n):
    from rot3d.quaternion import rotate_by_matrix

    v = np.random.default_rng(n).standard_normal((n, 3))
    R = rot3d.random_rotation_matrices(None, rng=n)
    out, ok = rotate_by_matrix(v, R)
    assert ok and out.tobytes() == np.matmul(R, v.T).T.tobytes()


@pytest.mark.parametrize("name", sorted(SMALL_BATCHES))
def test_small_batches_have_the_bits_of_their_rows_in_a_large_batch(name):
    # batches of 2 to 9 rows: the loop over the single-rotation code (up to each
    # function's break-even) or the block code
    fn, args = SMALL_BATCHES[name]
    big = fn(*args)
    for n in range(2, 10):
        got = fn(*(a[B : B + n] for a in args))
        assert got.tobytes() == big[B : B + n].tobytes()
    square = fn(*(a[:6].reshape((2, 3) + a.shape[1:]) for a in args))
    assert square.tobytes() == big[:6].tobytes() and square.shape[:2] == (2, 3)


def test_small_batches_keep_errors_warnings_and_broadcasting():
    q = _Q[:4].copy()
    q[2, 1] = np.nan
    with pytest.raises(ValueError, match="q contains NaN or infinite values"):
        rot3d.quaternion_to_matrix(q)
    with pytest.raises(ValueError, match="q contains a zero quaternion"):
        rot3d.quaternion_to_matrix(np.array([[1.0, 0, 0, 0], [0.0, 0, 0, 0]]))
    # gimbal lock in two of three rows: one warning that counts both
    R = rot3d.euler_to_matrix([[0.1, np.pi / 2, 0.2], [0.3, 0.4, 0.5], [0.1, -np.pi / 2, 0]],
                              "xyz", extrinsic=True)
    with pytest.warns(rot3d.GimbalLockWarning) as record:
        rot3d.matrix_to_euler(R, "xyz", extrinsic=True)
    assert len(record) == 1 and "2 " in str(record[0].message)
    # one quaternion and a few vectors: the one-matrix product, not the loop
    R = rot3d.quaternion_to_matrix(_Q[0])
    assert rot3d.quaternion_rotate(_Q[0], _V[:3]).tobytes() == np.matmul(R, _V[:3].T).T.tobytes()


@pytest.mark.parametrize("kind", ["mixed", "all small", "zeros", "huge", "ordinary"])
def test_sinc_into_has_the_bits_of_sinc(kind):
    from rot3d._numerics import _sinc, sinc_into

    rng = np.random.default_rng(3)
    x = {"mixed": np.concatenate([rng.uniform(-4, 4, 50), rng.uniform(-1e-4, 1e-4, 50),
                                  [0.0, -0.0, 1e-300, 9.99e-5, 1e-4, np.pi]]),
         "all small": rng.uniform(-1e-4, 1e-4, 100),
         "zeros": np.zeros(7),
         "huge": np.array([1.0, 2.0**201, -3e300, 0.0]),
         "ordinary": rng.uniform(-10, 10, 100)}[kind]
    expected = _sinc(x)
    out, tmp = np.empty_like(x), np.empty((2, x.size))
    sinc_into(x, out, tmp)
    assert out.tobytes() == expected.tobytes()
    inplace = x.copy()
    sinc_into(inplace, inplace, tmp)  # out may be x
    assert inplace.tobytes() == expected.tobytes()
