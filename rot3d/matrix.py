"""Rotation matrices: elementary rotations, the SO(3) test, projection onto SO(3) and the
eigenvector method of extracting an axis and an angle.

All functions broadcast over leading axes: angles ``(...)``, matrices ``(..., 3, 3)``.
Rotations are active, ``v_rotated = R @ v``, and angles are counter-clockwise (right-hand
rule) in radians.
"""

from __future__ import annotations

from collections.abc import Callable
from math import prod
from typing import Any

import numpy as np

from rot3d import _checks
from rot3d._blocks import BLOCK_ROWS, blockwise
from rot3d._checks import (
    ORTHOGONALITY_ATOL,
    angles_in_radians,
    as_angles,
    as_real_array,
    as_rotation_matrices,
    as_square_matrices,
    check_tolerance,
    check_trailing_shape,
    orthogonality_error,
)
from rot3d._dtypes import keeps_float32
from rot3d._kernels import (
    SMALL_BLOCK,
    _add,
    _fail,
    _mul,
    _sub,
    finite,
)
from rot3d._numerics import _canonical_axes

__all__ = [
    "rotation_matrix_x",
    "rotation_matrix_y",
    "rotation_matrix_z",
    "is_rotation_matrix",
    "nearest_rotation_matrix",
    "matrix_to_axis_angle_eigen",
]


def _elementary_rotation(angle: Any, axis: int, degrees: Any) -> np.ndarray:
    theta = as_angles(angles_in_radians(angle, "angle", degrees))
    c = np.cos(theta)
    s = np.sin(theta)
    R = np.zeros(theta.shape + (3, 3))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]  # the plane rotated, in right-handed order
    R[..., axis, axis] = 1.0
    R[..., i, i] = c
    R[..., j, j] = c
    R[..., i, j] = -s
    R[..., j, i] = s
    return R


@keeps_float32("angle")
def rotation_matrix_x(angle: Any, *, degrees: bool = False) -> np.ndarray:
    """Rotation by ``angle`` about the x axis.

    Parameters
    ----------
    angle : array_like, shape (...)
        Counter-clockwise angle in radians.
    degrees : bool, optional
        Angles in degrees instead of radians (default ``False``).

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        ``[[1, 0, 0], [0, c, -s], [0, s, c]]`` with ``c, s = cos(angle), sin(angle)``.
    """
    return _elementary_rotation(angle, 0, degrees)


@keeps_float32("angle")
def rotation_matrix_y(angle: Any, *, degrees: bool = False) -> np.ndarray:
    """Rotation by ``angle`` about the y axis.

    Parameters
    ----------
    angle : array_like, shape (...)
        Counter-clockwise angle in radians.
    degrees : bool, optional
        Angles in degrees instead of radians (default ``False``).

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        ``[[c, 0, s], [0, 1, 0], [-s, 0, c]]`` with ``c, s = cos(angle), sin(angle)``.
    """
    return _elementary_rotation(angle, 1, degrees)


@keeps_float32("angle")
def rotation_matrix_z(angle: Any, *, degrees: bool = False) -> np.ndarray:
    """Rotation by ``angle`` about the z axis.

    Parameters
    ----------
    angle : array_like, shape (...)
        Counter-clockwise angle in radians.
    degrees : bool, optional
        Angles in degrees instead of radians (default ``False``).

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        ``[[c, -s, 0], [s, c, 0], [0, 0, 1]]`` with ``c, s = cos(angle), sin(angle)``.
    """
    return _elementary_rotation(angle, 2, degrees)


def is_rotation_matrix(R: Any, atol: float = ORTHOGONALITY_ATOL) -> np.ndarray:
    """Test whether matrices lie in SO(3): ``R^T R = I`` within ``atol`` and ``det R > 0``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Matrices to test.
    atol : float, optional
        Absolute tolerance on every entry of ``R^T R - I``.

    Returns
    -------
    numpy.ndarray of bool, shape (...)
        True where the matrix is a rotation. Matrices containing NaN or infinity are not
        rotations (False). A NumPy bool for a single matrix.

    Raises
    ------
    TypeError
        If ``R`` is not real numeric data.
    ValueError
        If ``R`` does not have shape ``(..., 3, 3)`` or ``atol`` is negative or not finite.
    """
    arr = check_trailing_shape(as_real_array(R, "R"), (3, 3), "R")
    tol = check_tolerance(atol, "atol")
    batch = arr.shape[:-2]
    n = prod(batch)
    if n <= 2 * BLOCK_ROWS:
        return _is_rotation(arr, tol)
    # Block by block: the checks' temporaries (a dozen arrays of the batch size, and
    # LAPACK's copies for det) stay a few thousand rows; the rows are independent.
    flat = arr.reshape(n, 3, 3)
    ok = np.empty(n, dtype=bool)
    for start in range(0, n, BLOCK_ROWS):
        stop = min(start + BLOCK_ROWS, n)
        ok[start:stop] = _is_rotation(flat[start:stop], tol)
    return ok.reshape(batch)


def _is_rotation(arr: np.ndarray, tol: float) -> np.ndarray:
    finite = np.isfinite(arr).all(axis=(-2, -1))
    if not finite.all():
        arr = np.where(finite[..., None, None], arr, 0.0)  # keep NaN out of the arithmetic
    ok = orthogonality_error(arr) <= tol
    if arr.size:
        # Orthogonal within atol means det is within a few atol of +-1: the sign decides.
        ok &= np.linalg.det(arr) > 0
    return ok & finite


@keeps_float32("M")
def nearest_rotation_matrix(M: Any) -> np.ndarray:
    """Project square matrices onto the nearest rotation (the special orthogonal
    Procrustes problem).

    For ``M = U S V^T`` (singular value decomposition) the rotation closest to ``M`` in the
    Frobenius norm is ``U D V^T`` with ``D = diag(1, ..., 1, det(U V^T))``: the sign
    correction keeps the determinant at +1 (a reflection is never returned).

    Parameters
    ----------
    M : array_like, shape (..., n, n)
        Real square matrices, typically noisy or drifted rotation matrices (``n = 3``).

    Returns
    -------
    numpy.ndarray, shape (..., n, n)
        Rotation matrices. For a rank-deficient ``M`` the nearest rotation is not unique
        and one of them is returned.

    Raises
    ------
    ValueError
        If ``M`` is not a stack of square matrices or contains NaN or infinity.
    """
    arr = as_square_matrices(M, "M")
    n = arr.shape[-1]
    # Block by block: the SVD's U, S, V^T and LAPACK's workspace are several times M.
    return blockwise(_nearest_rotation, [arr], [(n, n)], [(n, n)])


def _nearest_rotation(arr: np.ndarray) -> np.ndarray:
    U, _, Vt = np.linalg.svd(arr)
    sign = np.where(np.linalg.det(U) * np.linalg.det(Vt) < 0, -1.0, 1.0)
    U[..., :, -1] *= sign[..., None]  # flip the direction of the smallest singular value
    return np.matmul(U, Vt)


def matrix_to_axis_angle_eigen(R: Any, atol: float = ORTHOGONALITY_ATOL) -> tuple:
    """Axis and angle of rotation matrices by the eigenvector method (kept for the book).

    The axis is the eigenvector of the eigenvalue 1. The other two eigenvalues are
    ``exp(+i angle)`` and ``exp(-i angle)``; with ``v`` the eigenvector of
    ``exp(+i angle)`` (``Im > 0``) and ``w = conj(v)``, ``v x w = i c u`` with ``c > 0``
    when ``u`` is the axis about which the rotation is counter-clockwise (for the z axis,
    ``v = [1, -i, 0] / sqrt(2)`` and ``v x w = i e_z``). That fixes the sign of the axis.
    The angle is ``arccos`` of the real part of the complex pair, which is inaccurate for
    angles near 0 and pi (``arccos`` has an infinite derivative at +-1): use
    :func:`rot3d.matrix_to_axis_angle` for a stable result. This function loops over the
    batch in Python.

    Conventions (the same as :func:`rot3d.matrix_to_axis_angle`): the angle is in
    ``[0, pi]``; an angle of 0 (the identity, or an angle too small for ``arccos`` to
    see) returns the axis ``[0, 0, 1]``; when the complex pair is numerically real and
    near -1 the rotation is a half turn and, as for every angle equal to ``pi``, the axis
    is given the sign that makes its first non-zero component positive.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.
    atol : float, optional
        Tolerance of the rotation-matrix check.

    Returns
    -------
    axis : numpy.ndarray, shape (..., 3)
        Unit axes.
    angle : numpy.ndarray, shape (...)
        Angles in ``[0, pi]``.

    Raises
    ------
    ValueError
        If ``R`` is not a stack of rotation matrices within ``atol``.
    """
    mats = as_rotation_matrices(R, "R", atol=atol)
    batch = mats.shape[:-2]
    flat = mats.reshape(-1, 3, 3)
    axes = np.empty((flat.shape[0], 3))
    angles = np.empty(flat.shape[0])
    for n, m in enumerate(flat):
        axes[n], angles[n] = _axis_angle_by_eig(m)
    at_pi = angles == np.pi
    if np.any(at_pi):
        axes[at_pi] = _canonical_axes(axes[at_pi])
    return axes.reshape(batch + (3,)), angles.reshape(batch)


def _axis_angle_by_eig(m: np.ndarray) -> tuple[np.ndarray, float]:
    values, vectors = np.linalg.eig(m)
    real = values.imag == 0  # LAPACK returns real eigenvalues of a real matrix exactly real
    if real.all():
        # Angle 0 or pi, or too close to them for the pair to separate from the real axis.
        one = int(np.argmin(np.abs(values - 1)))
        others = [k for k in range(3) if k != one]
        cos_angle = float(np.clip(np.mean(values.real[others]), -1.0, 1.0))
        if cos_angle > 0:
            return np.array([0.0, 0.0, 1.0]), 0.0
        axis = vectors[:, one].real
        return axis / np.linalg.norm(axis), float(np.pi)
    one = int(np.flatnonzero(real)[0])
    plus = int(np.flatnonzero(values.imag > 0)[0])  # the eigenvalue exp(+i angle)
    axis = vectors[:, one].real
    axis = axis / np.linalg.norm(axis)
    v = vectors[:, plus]
    # v x conj(v) = i * (positive) * axis fixes the sign; the phase of v cancels.
    cross = np.cross(v, v.conj()).imag
    if cross @ axis < 0:
        axis = -axis
    angle = float(np.arccos(np.clip(values[plus].real, -1.0, 1.0)))
    if angle == 0.0:
        return np.array([0.0, 0.0, 1.0]), 0.0
    return axis, angle


# ------------------------------------------------ fast paths (see rot3d._kernels)


#: Entries ``r_ki r_kj`` of the Gram matrix ``R^T R`` for (i, j) = (0, 0), (1, 1),
#: (2, 2), (0, 1), (0, 2), (1, 2), row k = 0, 1, 2 (the columns are r00, r01, ..., r22),
#: and the products of the cofactors r11 r22 - r12 r21, r10 r22 - r12 r20 and
#: r10 r21 - r11 r20.
_GRAM_I, _GRAM_J = np.array([0, 1, 2, 0, 0, 1]), np.array([0, 1, 2, 1, 2, 2])
_GRAM_LEFT = np.concatenate([_GRAM_I, _GRAM_I + 3, _GRAM_I + 6])
_GRAM_RIGHT = np.concatenate([_GRAM_J, _GRAM_J + 3, _GRAM_J + 6])
_COFACTOR_A = np.array([4, 3, 3, 5, 5, 4])
_COFACTOR_B = np.array([8, 8, 7, 7, 6, 6])


def _check_rotation_columns(c: np.ndarray, atol: float, validate: bool,
                            check: Callable[[], Any], tmp: np.ndarray) -> None:
    """Per-block version of :func:`rot3d._checks.as_rotation_matrices` on the ``(9, m)``
    columns ``r00, r01, ..., r22``: finiteness always; orthogonality within ``atol``
    and ``det > 0`` when ``validate``. ``tmp`` is ``(3, m)`` scratch. On failure
    ``check`` raises the simple path's error."""
    if not finite(c):
        _fail(check)
    if not validate:
        return
    if c.shape[1] <= SMALL_BLOCK:
        # the same operations in the same order, six Gram entries and the three
        # cofactor terms at a time
        p = c[_GRAM_LEFT] * c[_GRAM_RIGHT]
        gram = p[0:6] + p[6:12]
        gram += p[12:18]
        gram[0:3] -= 1.0
        if not np.abs(gram, out=gram).max() <= atol:
            _fail(check)
        terms = c[_COFACTOR_A] * c[_COFACTOR_B]
        terms[0:3] -= terms[3:6]
        cofactors = terms[0:3]
        cofactors *= c[0:3]
        det = cofactors[0] - cofactors[1]
        det += cofactors[2]
        if det.min() < 0:
            _fail(check)
        return
    g, t, a = tmp
    for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)):
        _mul(c[i], c[j], out=g)
        _mul(c[3 + i], c[3 + j], out=t)
        _add(g, t, out=g)
        _mul(c[6 + i], c[6 + j], out=t)
        _add(g, t, out=g)
        if i == j:
            _sub(g, 1.0, out=g)
        if not np.abs(g, out=g).max() <= atol:
            _fail(check)
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = c
    # det = r00 (r11 r22 - r12 r21) - r01 (r10 r22 - r12 r20) + r02 (r10 r21 - r11 r20)
    _mul(r11, r22, out=g)
    _mul(r12, r21, out=t)
    _sub(g, t, out=g)
    _mul(r00, g, out=a)  # a: det so far
    _mul(r10, r22, out=g)
    _mul(r12, r20, out=t)
    _sub(g, t, out=g)
    _mul(r01, g, out=g)
    _sub(a, g, out=a)
    _mul(r10, r21, out=g)
    _mul(r11, r20, out=t)
    _sub(g, t, out=g)
    _mul(r02, g, out=g)
    _add(a, g, out=a)
    if a.min() < 0:
        _fail(check)


def _single_rotation_ok(r: list[float], atol: float) -> bool:
    """The scalar version of :func:`_check_rotation_columns` (validate=True)."""
    for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)):
        g = r[i] * r[j] + r[3 + i] * r[3 + j] + r[6 + i] * r[6 + j]
        if i == j:
            g = g - 1.0
        if not abs(g) <= atol:
            return False
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = r
    det = (r00 * (r11 * r22 - r12 * r21) - r01 * (r10 * r22 - r12 * r20)
           + r02 * (r10 * r21 - r11 * r20))
    return not det < 0


def single_rotation(R: Any, atol: float, validate: bool) -> list[float] | None:
    """The nine entries of one valid rotation matrix as Python floats, else None."""
    r = _checks.single_matrix_floats(R)
    if r is None or not _checks.all_finite(r):
        return None
    if validate and not _single_rotation_ok(r, atol):
        return None
    return r
