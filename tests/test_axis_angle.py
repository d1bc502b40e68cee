"""Tests of rot3d.axis_angle: Rodrigues, the stable inverse, rotation vectors, hat/vee and
basis completion."""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from conftest import (
    ADVERSARIAL_AXES,
    adversarial_axis_angles,
    rotvecs,
    unit_vectors,
    vectors,
)
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from rot3d import (
    axis_angle_to_matrix,
    axis_angle_to_matrix_by_basis,
    hat,
    is_rotation_matrix,
    matrix_to_axis_angle,
    matrix_to_rotvec,
    orthonormal_complement,
    rotation_matrix_x,
    rotation_matrix_z,
    rotvec_to_matrix,
    vee,
)
from rot3d._numerics import _one_minus_cos_over_square, _sinc

ROUND_TRIP_ATOL = 4e-15
U = np.array([1.0, 2.0, 3.0]) / np.sqrt(14.0)


def _scipy_matrix(axes, angles):
    return Rotation.from_rotvec(axes * np.asarray(angles)[..., None]).as_matrix()


# ---------------------------------------------------------------------- hat and vee


def test_hat_reference():
    assert hat([1.0, 2.0, 3.0]).tolist() == [[0, -3, 2], [3, 0, -1], [-2, 1, 0]]


@given(vectors(), vectors())
@settings(max_examples=80, deadline=None)
def test_hat_is_the_cross_product(a, b):
    np.testing.assert_allclose(hat(a) @ b, np.cross(a, b), rtol=0, atol=1e-12)


@given(vectors())
@settings(max_examples=60, deadline=None)
def test_vee_inverts_hat(v):
    assert np.array_equal(vee(hat(v)), v)


@given(st.integers(0, 2**32 - 1), vectors())
@settings(max_examples=60, deadline=None)
def test_hat_is_equivariant(seed, v):
    R = Rotation.random(random_state=seed).as_matrix()
    np.testing.assert_allclose(hat(R @ v), R @ hat(v) @ R.T, rtol=0, atol=1e-13)


@pytest.mark.parametrize("shape", [(), (5,), (2, 3, 4)])
def test_hat_vee_shapes(shape, rng):
    v = rng.normal(size=shape + (3,))
    S = hat(v)
    assert S.shape == shape + (3, 3)
    np.testing.assert_array_equal(vee(S), v)


def test_vee_accepts_rounding_noise_and_rejects_symmetric_parts():
    S = hat([1.0, -2.0, 0.5])
    S_noisy = S + 1e-12 * np.array([[0, 1, 0], [1, 0, 0], [0, 0, 0]])
    np.testing.assert_allclose(vee(S_noisy), [1.0, -2.0, 0.5], atol=1e-12)
    with pytest.raises(ValueError, match="not antisymmetric"):
        vee(S + 1e-3 * np.eye(3))
    with pytest.raises(ValueError, match="not antisymmetric"):
        vee(np.ones((3, 3)))
    assert vee(S + 1e-3 * np.eye(3), atol=1e-2).tolist() == [1.0, -2.0, 0.5]


def test_hat_vee_bad_input():
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        hat([1.0, 2.0])
    with pytest.raises(ValueError, match="NaN"):
        hat([np.nan, 0.0, 0.0])
    with pytest.raises(TypeError, match="real numbers"):
        hat(["a", "b", "c"])
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3, 3\)"):
        vee(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="NaN"):
        vee(np.full((3, 3), np.inf))
    with pytest.raises(ValueError, match="non-negative"):
        vee(np.zeros((3, 3)), atol=-1)


# ------------------------------------------------------------- Taylor-safe factors


@pytest.mark.parametrize("x", [0.0, 1e-300, 1e-150, 1e-20, 1e-12, 1e-8, 9.9e-5, 1e-4, 1e-3,
                               0.1, 1.0, 2.0, np.pi - 1e-12, np.pi, 5.0])
def test_sinc_and_versine_factors_are_accurate(x):
    mpmath.mp.dps = 40
    mx = mpmath.mpf(x)
    exact_sinc = 1 if x == 0 else mpmath.sin(mx) / mx
    # 1 - cos x = 2 sin(x/2)**2 has no cancellation, even in 40 digits at x = 1e-300.
    exact_vers = mpmath.mpf(1) / 2 if x == 0 else 2 * mpmath.sin(mx / 2) ** 2 / mx**2
    got_sinc = float(_sinc(np.float64(x)))
    got_vers = float(_one_minus_cos_over_square(np.float64(x)))
    assert abs(got_sinc - exact_sinc) <= 2.3e-16 * abs(exact_sinc)
    assert abs(got_vers - exact_vers) <= 4.5e-16 * abs(exact_vers)


def test_rotvec_to_matrix_tiny_angle_entries_are_relatively_accurate():
    """Off-diagonal entries of a 1e-12 rotation are ~1e-12: check them to ~1 ulp against
    40-digit arithmetic, which a cancelling 1 - cos(t) would fail by many orders."""
    mpmath.mp.dps = 40
    v = 1e-12 * U
    R = rotvec_to_matrix(v)
    mv = [mpmath.mpf(c) for c in v]
    t = mpmath.sqrt(sum(c * c for c in mv))
    a, b = mpmath.sin(t) / t, 2 * mpmath.sin(t / 2) ** 2 / t**2
    K = mpmath.matrix([[0, -mv[2], mv[1]], [mv[2], 0, -mv[0]], [-mv[1], mv[0], 0]])
    exact = mpmath.eye(3) + a * K + b * K * K
    for i in range(3):
        for j in range(3):
            assert abs(R[i, j] - exact[i, j]) <= 2.5e-16 * abs(exact[i, j])


# ------------------------------------------------------------ axis_angle_to_matrix


def test_axis_angle_reference_values():
    np.testing.assert_allclose(axis_angle_to_matrix([0, 0, 1], 0.3), rotation_matrix_z(0.3),
                               atol=1e-16)
    np.testing.assert_allclose(axis_angle_to_matrix([2, 0, 0], -1.1), rotation_matrix_x(-1.1),
                               atol=1e-16)
    # A third of a turn about (1, 1, 1) permutes the axes cyclically.
    np.testing.assert_allclose(axis_angle_to_matrix([1, 1, 1], 2 * np.pi / 3),
                               [[0, 0, 1], [1, 0, 0], [0, 1, 0]], atol=1e-15)


def test_axis_angle_to_matrix_matches_scipy_on_adversarial_cases():
    axes, angles = adversarial_axis_angles()
    np.testing.assert_allclose(axis_angle_to_matrix(axes, angles), _scipy_matrix(axes, angles),
                               rtol=0, atol=ROUND_TRIP_ATOL)
    np.testing.assert_allclose(rotvec_to_matrix(axes * angles[:, None]),
                               _scipy_matrix(axes, angles), rtol=0, atol=ROUND_TRIP_ATOL)


@given(vectors(), st.floats(-10, 10))
@settings(max_examples=80, deadline=None)
def test_axis_angle_to_matrix_is_a_rotation_fixing_the_axis(axis, angle):
    if np.linalg.norm(axis) < 1e-6:
        axis = axis + 1.0
    R = axis_angle_to_matrix(axis, angle)
    assert is_rotation_matrix(R, atol=1e-14)
    np.testing.assert_allclose(R @ axis, axis, rtol=0, atol=1e-13 * max(1, np.abs(axis).max()))
    assert np.trace(R) == pytest.approx(1 + 2 * np.cos(angle), abs=1e-14)


def test_axis_need_not_be_unit_and_may_be_tiny_or_huge():
    reference = axis_angle_to_matrix(U, 0.8)
    for scale in (1e-300, 1e-160, 3.0, 1e300):
        np.testing.assert_allclose(axis_angle_to_matrix(scale * U, 0.8), reference,
                                   rtol=0, atol=4e-16)
    np.testing.assert_allclose(axis_angle_to_matrix(1e-300 * np.array([1.0, 2.0, 3.0]), 0.8),
                               reference, rtol=0, atol=4e-16)
    # Subnormal axes: |axis| itself is inexact there, so the direction is found by scaling.
    np.testing.assert_allclose(axis_angle_to_matrix([5e-324, 5e-324, 0.0], 0.8),
                               axis_angle_to_matrix([1.0, 1.0, 0.0], 0.8), rtol=0, atol=4e-16)


def test_zero_axis_with_zero_angle_is_the_identity():
    assert np.array_equal(axis_angle_to_matrix([0, 0, 0], 0.0), np.eye(3))
    out = axis_angle_to_matrix([[0, 0, 0], [1, 0, 0]], [0.0, np.pi / 2])
    assert np.array_equal(out[0], np.eye(3))
    np.testing.assert_allclose(out[1], rotation_matrix_x(np.pi / 2), atol=1e-16)


@pytest.mark.parametrize("func", [axis_angle_to_matrix, axis_angle_to_matrix_by_basis])
def test_zero_axis_with_nonzero_angle_is_an_error(func):
    with pytest.raises(ValueError, match="zero vector paired with a non-zero angle"):
        func([0.0, 0.0, 0.0], 0.1)
    with pytest.raises(ValueError, match="zero vector paired with a non-zero angle"):
        func([[1.0, 0, 0], [0, 0, 0]], 0.1)
    with pytest.raises(ValueError, match="zero vector paired with a non-zero angle"):
        func([0.0, 0.0, 0.0], [0.0, 1.0])


@pytest.mark.parametrize("func", [axis_angle_to_matrix, axis_angle_to_matrix_by_basis])
def test_axis_angle_to_matrix_broadcasts(func, rng):
    axes = rng.normal(size=(2, 3, 4, 3))
    angles = rng.uniform(-4, 4, size=(2, 3, 4))
    R = func(axes, angles)
    assert R.shape == (2, 3, 4, 3, 3)
    np.testing.assert_allclose(R, _scipy_matrix(axes / np.linalg.norm(axes, axis=-1,
                               keepdims=True), angles), atol=2e-15)
    assert func(U, np.linspace(0, 1, 5)).shape == (5, 3, 3)
    assert func(axes[0, 0], 0.5).shape == (4, 3, 3)
    assert func(U, 0.5).shape == (3, 3)


@pytest.mark.parametrize("func", [axis_angle_to_matrix, axis_angle_to_matrix_by_basis])
def test_axis_angle_to_matrix_bad_input(func):
    with pytest.raises(ValueError, match=r"axis must have shape \(\.\.\., 3\)"):
        func([1.0, 0.0], 0.1)
    with pytest.raises(ValueError, match="axis contains NaN"):
        func([np.nan, 0.0, 1.0], 0.1)
    with pytest.raises(ValueError, match="angle contains NaN"):
        func([0.0, 0.0, 1.0], np.inf)
    with pytest.raises(TypeError, match="angle must be an array of real numbers"):
        func([0.0, 0.0, 1.0], "a")
    with pytest.raises(ValueError, match="shape mismatch|broadcast"):
        func(np.ones((4, 3)), np.ones(5))


def test_by_basis_equals_rodrigues_and_uses_the_correct_change_of_basis():
    axes, angles = adversarial_axis_angles()
    np.testing.assert_allclose(axis_angle_to_matrix_by_basis(axes, angles),
                               axis_angle_to_matrix(axes, angles), rtol=0, atol=1e-15)
    # The article's prose, T^T Rx T with T = [u, v, w] as columns, is the inverse change of
    # basis: it does not even fix the axis.
    u, v, w = orthonormal_complement(U)
    T = np.stack([u, v, w], axis=-1)
    backwards = T.T @ rotation_matrix_x(0.9) @ T
    assert np.linalg.norm(backwards @ U - U) > 0.1


# ------------------------------------------------------------ matrix_to_axis_angle


def test_matrix_to_axis_angle_reference_values():
    axis, angle = matrix_to_axis_angle(rotation_matrix_z(-0.4))
    np.testing.assert_allclose(axis, [0, 0, -1], atol=1e-16)
    assert angle == pytest.approx(0.4, rel=1e-15)
    axis, angle = matrix_to_axis_angle(np.eye(3))
    assert axis.tolist() == [0.0, 0.0, 1.0] and angle == 0.0
    axis, angle = matrix_to_axis_angle(np.diag([-1.0, 1.0, -1.0]))
    assert axis.tolist() == [0.0, 1.0, 0.0] and angle == np.pi


def test_matrix_to_axis_angle_round_trips_on_adversarial_cases():
    axes, angles = adversarial_axis_angles()
    R = axis_angle_to_matrix(axes, angles)
    axis, angle = matrix_to_axis_angle(R)
    assert np.all((angle >= 0) & (angle <= np.pi))
    np.testing.assert_allclose(angle, angles, rtol=0, atol=2 * np.pi * 2.3e-16)
    not_identity = angles > 0
    not_half_turn = angles < np.pi
    keep = not_identity & not_half_turn
    np.testing.assert_allclose(axis[keep], axes[keep], rtol=0, atol=ROUND_TRIP_ATOL)
    np.testing.assert_array_equal(axis[~not_identity], np.tile([0.0, 0.0, 1.0],
                                                               ((~not_identity).sum(), 1)))
    np.testing.assert_allclose(axis_angle_to_matrix(axis, angle), R, rtol=0,
                               atol=ROUND_TRIP_ATOL)


def test_tiny_angles_are_recovered_to_full_relative_precision():
    for angle in (1e-300, 1e-100, 1e-12, 1e-8):
        got_axis, got_angle = matrix_to_axis_angle(axis_angle_to_matrix(U, angle))
        assert got_angle == pytest.approx(angle, rel=4e-16)
        np.testing.assert_allclose(got_axis, U, rtol=0, atol=4e-16)


def test_half_turn_axis_sign_is_canonical_and_near_half_turn_keeps_the_sign():
    for axis in ADVERSARIAL_AXES:
        got_axis, got_angle = matrix_to_axis_angle(axis_angle_to_matrix(axis, np.pi))
        first = got_axis[np.flatnonzero(got_axis)[0]]
        assert got_angle == np.pi and first > 0
        np.testing.assert_allclose(np.abs(got_axis), np.abs(axis), atol=4e-16)
        got_axis, got_angle = matrix_to_axis_angle(axis_angle_to_matrix(axis, np.pi - 1e-12))
        np.testing.assert_allclose(got_axis, axis, atol=4e-16)
        assert got_angle == pytest.approx(np.pi - 1e-12, abs=4.5e-16)


def test_matrix_to_axis_angle_matches_scipy_on_random_rotations():
    R = Rotation.random(2000, random_state=7)
    axis, angle = matrix_to_axis_angle(R.as_matrix())
    np.testing.assert_allclose(axis * angle[:, None], R.as_rotvec(), rtol=0, atol=2e-15)


@given(rotvecs())
@settings(max_examples=100, deadline=None)
def test_rotvec_round_trip_property(v):
    R = rotvec_to_matrix(v)
    w = matrix_to_rotvec(R)
    assert np.linalg.norm(w) <= np.pi * (1 + 2.3e-16)  # |axis * angle| may round up
    np.testing.assert_allclose(rotvec_to_matrix(w), R, rtol=0, atol=ROUND_TRIP_ATOL)
    if np.linalg.norm(v) < np.pi - 1e-6:
        np.testing.assert_allclose(w, v, rtol=0, atol=4e-15)


@given(rotvecs(max_angle=20.0))
@settings(max_examples=60, deadline=None)
def test_matrix_to_rotvec_norm_is_at_most_pi(v):
    w = matrix_to_rotvec(rotvec_to_matrix(v))
    assert np.linalg.norm(w) <= np.pi + 1e-15


@pytest.mark.parametrize("shape", [(), (5,), (2, 3, 4)])
def test_matrix_to_axis_angle_and_rotvec_shapes(shape):
    R = Rotation.random(int(np.prod(shape)), random_state=8).as_matrix().reshape(shape + (3, 3))
    axis, angle = matrix_to_axis_angle(R)
    assert axis.shape == shape + (3,) and angle.shape == shape
    assert matrix_to_rotvec(R).shape == shape + (3,)
    assert rotvec_to_matrix(np.zeros(shape + (3,))).shape == shape + (3, 3)


@pytest.mark.parametrize("func", [matrix_to_axis_angle, matrix_to_rotvec])
def test_matrix_conversions_reject_non_rotations(func):
    with pytest.raises(ValueError, match="determinant -1.*reflection"):
        func(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError, match="not orthogonal.*nearest_rotation_matrix"):
        func(np.eye(3) + 1e-3)
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3, 3\)"):
        func(np.eye(2))
    with pytest.raises(ValueError, match="NaN"):
        func(np.full((3, 3), np.nan))
    # A looser tolerance accepts a slightly drifted matrix.
    func(np.eye(3) + 1e-5, atol=1e-4)


def test_rotvec_to_matrix_bad_input():
    with pytest.raises(ValueError, match=r"v must have shape \(\.\.\., 3\)"):
        rotvec_to_matrix(np.zeros(4))
    with pytest.raises(ValueError, match="v contains NaN"):
        rotvec_to_matrix([0.0, np.nan, 0.0])
    with pytest.raises(TypeError, match="complex"):
        rotvec_to_matrix([1j, 0, 0])


# ------------------------------------------------------------ orthonormal_complement


def _check_basis(axis, u, v, w):
    np.testing.assert_allclose(u, axis / np.linalg.norm(axis), rtol=0, atol=3e-16)
    B = np.stack([u, v, w], axis=-1)
    np.testing.assert_allclose(B.T @ B, np.eye(3), rtol=0, atol=1e-15)
    np.testing.assert_allclose(np.cross(u, v), w, rtol=0, atol=1e-15)
    assert np.linalg.det(B) == pytest.approx(1.0, abs=1e-15)


@given(unit_vectors())
@settings(max_examples=100, deadline=None)
def test_orthonormal_complement_is_right_handed(axis):
    _check_basis(axis, *orthonormal_complement(axis))


@pytest.mark.parametrize(
    "axis",
    [[0, 0, 1], [0, 0, -1], [0, 0, -0.0], [1, 0, 0], [0, -1, 0], [1e-300, 2e-300, 3e-300],
     [5e-324, 0, 0], [1e300, -1e300, 1e300], [1, 1e-17, -1e-30], [0, 1e-200, -1]],
)
def test_orthonormal_complement_hard_axes(axis):
    if axis == [0, 0, -0.0]:
        with pytest.raises(ValueError, match="zero vector"):
            orthonormal_complement(axis)
        return
    _check_basis(np.asarray(axis, float) / np.max(np.abs(axis)), *orthonormal_complement(axis))


def test_orthonormal_complement_batches_and_bad_input(rng):
    axes = rng.normal(size=(2, 3, 4, 3))
    u, v, w = orthonormal_complement(axes)
    assert u.shape == v.shape == w.shape == (2, 3, 4, 3)
    np.testing.assert_allclose(np.cross(u, v), w, atol=1e-15)
    with pytest.raises(ValueError, match="zero vector"):
        orthonormal_complement([[1.0, 0, 0], [0, 0, 0]])
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        orthonormal_complement([1.0, 0.0])
    with pytest.raises(ValueError, match="NaN"):
        orthonormal_complement([np.inf, 0.0, 0.0])

