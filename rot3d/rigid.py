"""Rigid motions (SE(3)): rotations with translations, as ``(q, t)`` pairs and as 4x4
homogeneous matrices, their composition, inverse and action, and the exponential map
of twists.

A rigid motion ``(q, t)`` is the map ``x -> R(q) x + t`` (an active rotation, then a
translation), with ``q`` a scalar-first quaternion ``[w, x, y, z]`` of any non-zero norm
(normalised) and ``t`` a translation. Its homogeneous matrix is

``T = [[R, t], [0, 0, 0, 1]]``, so that ``T @ [x, 1] = [R x + t, 1]``.

Read as a pose, ``(q, t)`` of frame B in frame A maps B-coordinates of a point to its
A-coordinates (SciPy's ``tf_A_B``); its columns are the axes of B and the position of
B's origin, written in A. Composition follows the matrices: ``rigid_compose(T1, T2)`` is
``T1 @ T2``, which applies ``T2`` first (SciPy's ``tf1 * tf2``). Points move with the
translation; a direction (a difference of points, a velocity, a normal) only rotates:
use :func:`rot3d.quaternion_rotate`, which is ``T @ [d, 0]``.

Shapes broadcast over leading axes: quaternions ``(..., 4)``, translations and points
``(..., 3)``, homogeneous matrices ``(..., 4, 4)``, twists ``(..., 6)``.

Twists ``xi = [omega, v]`` put the rotation first, as SciPy's exponential coordinates
(``RigidTransform.from_exp_coords``) and Lynch and Park's *Modern Robotics* do
(Sola's *micro Lie theory* puts ``v`` first). ``se3_exp(xi)`` is the matrix exponential
of ``[[hat(omega), v], [0, 0]]``; ``se3_log`` inverts it with ``|omega|`` in ``[0, pi]``.

Design: functions, not a class. The rest of :mod:`rot3d` is array functions on plain
NumPy arrays, and a rigid motion is two of them that every caller already has (a
quaternion from a filter, a translation from odometry) or one 4x4 array that every
graphics and vision library exchanges. Functions on ``(q, t)`` broadcast like the
quaternion functions they are built from, need no conversion at the boundary of other
code, and keep the two halves visible, which is what the book wants to show. A class
would add a third representation with its own indexing and printing rules for no new
capability; the 4x4 matrix already is the interchange format
(:func:`rot3d.rigid_to_matrix`, :func:`rot3d.matrix_to_rigid`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rot3d import _kernels
from rot3d._blocks import blockwise
from rot3d._checks import (
    ORTHOGONALITY_ATOL,
    as_float_array,
    as_quaternions,
    as_rotation_matrices,
    as_vectors,
    broadcast_batch,
    check_tolerance,
    check_trailing_shape,
)
from rot3d.axis_angle import matrix_to_rotvec, rotvec_to_matrix
from rot3d.motion import so3_left_jacobian, so3_left_jacobian_inverse
from rot3d.quaternion import (
    matrix_to_quaternion,
    quaternion_multiply,
    quaternion_rotate,
    quaternion_to_matrix,
)

__all__ = [
    "rigid_compose",
    "rigid_inverse",
    "rigid_apply",
    "rigid_to_matrix",
    "matrix_to_rigid",
    "se3_exp",
    "se3_log",
]


def _broadcast_pair(q: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``q`` (..., 4) and ``t`` (..., 3) with their batch shapes broadcast together."""
    shape = broadcast_batch([q.shape[:-1], t.shape[:-1]], ["q", "t"])
    if q.shape[:-1] != shape:
        q = np.broadcast_to(q, shape + (4,)).copy()
    if t.shape[:-1] != shape:
        t = np.broadcast_to(t, shape + (3,)).copy()
    return q, t


# ------------------------------------------------------------------ (q, t) pairs


def rigid_compose(q1: Any, t1: Any, q2: Any, t2: Any) -> tuple[np.ndarray, np.ndarray]:
    """Composition of rigid motions: ``(q1, t1)`` after ``(q2, t2)``.

    ``x -> R1 (R2 x + t2) + t1``, that is ``(q1 q2, R1 t2 + t1)``; as matrices,
    ``T1 @ T2`` (SciPy's ``tf1 * tf2``).

    Parameters
    ----------
    q1, q2 : array_like, shape (..., 4)
        Rotations as quaternions (normalised here).
    t1, t2 : array_like, shape (..., 3)
        Translations. All four broadcast.

    Returns
    -------
    q : numpy.ndarray, shape (..., 4)
        The unit quaternion ``q1 q2`` (Hamilton product of the normalised inputs; not
        canonicalised, like :func:`rot3d.quaternion_multiply`).
    t : numpy.ndarray, shape (..., 3)
        ``R(q1) t2 + t1``. ``q`` and ``t`` have the broadcast batch shape of all four
        inputs.

    Raises
    ------
    ValueError
        For wrong shapes, zero quaternions, NaN or infinity.
    """
    u1 = as_quaternions(q1, "q1")
    u2 = as_quaternions(q2, "q2")
    first = as_vectors(t1, "t1")
    second = as_vectors(t2, "t2")
    broadcast_batch([u1.shape[:-1], first.shape[:-1], u2.shape[:-1], second.shape[:-1]],
                    ["q1", "t1", "q2", "t2"])
    return _broadcast_pair(quaternion_multiply(u1, u2), quaternion_rotate(u1, second) + first)


def rigid_inverse(q: Any, t: Any) -> tuple[np.ndarray, np.ndarray]:
    """Inverse of rigid motions: ``(q*, -R(q)^T t)``, the map ``y -> R^T (y - t)``.

    ``rigid_compose(q, t, *rigid_inverse(q, t))`` is the identity ``([1, 0, 0, 0],
    0)``. As matrices, ``[[R^T, -R^T t], [0, 1]]``, computed without a matrix inverse.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Rotations as quaternions (normalised here).
    t : array_like, shape (..., 3)
        Translations; broadcasts against ``q``.

    Returns
    -------
    q_inv : numpy.ndarray, shape (..., 4)
        The conjugate of the normalised ``q`` (not canonicalised).
    t_inv : numpy.ndarray, shape (..., 3)
        ``-R(q)^T t``.
    """
    unit = as_quaternions(q, "q")
    shift = as_vectors(t, "t")
    broadcast_batch([unit.shape[:-1], shift.shape[:-1]], ["q", "t"])
    # The conjugate as 0 - q (then w restored): no negative zeros, which print as a
    # wrong-looking "-0.", in one pass; likewise 0 - R^T t.
    inverse = 0.0 - unit
    inverse[..., 0] = unit[..., 0]
    return _broadcast_pair(inverse, 0.0 - quaternion_rotate(inverse, shift))


def rigid_apply(q: Any, t: Any, points: Any) -> np.ndarray:
    """Apply rigid motions to points: ``R(q) p + t``.

    Points move with the translation; to move a direction (a difference of two points,
    a velocity, a surface normal) use :func:`rot3d.quaternion_rotate`, which leaves the
    translation out (``T @ [d, 0]`` in homogeneous coordinates).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Rotations as quaternions (normalised here).
    t : array_like, shape (..., 3)
        Translations.
    points : array_like, shape (..., 3)
        Points; ``q``, ``t`` and ``points`` broadcast (one motion for many points, or
        one motion per point).

    Returns
    -------
    numpy.ndarray, shape (..., 3)
    """
    quat = _kernels.prepare(q, "q", (4,))
    shift = as_vectors(t, "t")
    p = as_vectors(points, "points")
    broadcast_batch([quat.shape[:-1], shift.shape[:-1], p.shape[:-1]], ["q", "t", "points"])
    return quaternion_rotate(quat, p) + shift


def rigid_to_matrix(q: Any, t: Any) -> np.ndarray:
    """Homogeneous 4x4 matrices ``[[R(q), t], [0, 0, 0, 1]]`` of rigid motions.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Rotations as quaternions (normalised here).
    t : array_like, shape (..., 3)
        Translations; broadcasts against ``q``.

    Returns
    -------
    numpy.ndarray, shape (..., 4, 4)
    """
    R = quaternion_to_matrix(q)
    shift = as_vectors(t, "t")
    shape = broadcast_batch([R.shape[:-2], shift.shape[:-1]], ["q", "t"])
    T = np.zeros(shape + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = shift
    T[..., 3, 3] = 1.0
    return T


def _rigid_matrices(T: Any, atol: float) -> tuple[np.ndarray, float]:
    """Finite ``(..., 4, 4)`` matrices whose last row is ``[0, 0, 0, 1]`` and whose
    top-left block is a rotation, both within ``atol``."""
    arr = check_trailing_shape(as_float_array(T, "T"), (4, 4), "T")
    tol = check_tolerance(atol, "atol")
    if arr.size:
        last = np.abs(arr[..., 3, :] - np.array([0.0, 0.0, 0.0, 1.0]))
        worst = float(np.max(last))
        if worst > tol:
            raise ValueError(
                f"T is not a rigid motion: its last row must be [0, 0, 0, 1], but differs "
                f"from it by up to {worst:.3g} (atol={tol:g})"
            )
    as_rotation_matrices(arr[..., :3, :3], "T[..., :3, :3]", atol=tol)
    return arr, tol


def matrix_to_rigid(T: Any, atol: float = ORTHOGONALITY_ATOL) -> tuple[np.ndarray, np.ndarray]:
    """The ``(q, t)`` pairs of homogeneous 4x4 matrices.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
        Rigid motions ``[[R, t], [0, 0, 0, 1]]``.
    atol : float, optional
        Tolerance of the checks: ``R`` is a rotation (orthogonal, ``det R = +1``) and the
        last row is ``[0, 0, 0, 1]``, each within ``atol``.

    Returns
    -------
    q : numpy.ndarray, shape (..., 4)
        Canonical unit quaternions of ``R`` (:func:`rot3d.matrix_to_quaternion`).
    t : numpy.ndarray, shape (..., 3)
        The translations ``T[..., :3, 3]``.

    Raises
    ------
    ValueError
        For a wrong shape, NaN or infinity, a last row that is not ``[0, 0, 0, 1]``, or a
        top-left block that is not a rotation (see :func:`rot3d.nearest_rotation_matrix`).
    """
    arr, _ = _rigid_matrices(T, atol)
    q = matrix_to_quaternion(arr[..., :3, :3], validate=False)
    return q, arr[..., :3, 3].copy()


# --------------------------------------------------------------------------- twists


def se3_exp(xi: Any) -> np.ndarray:
    """Exponential of twists: the rigid motions ``exp([[hat(omega), v], [0, 0]])``.

    For ``xi = [omega, v]`` with ``theta = |omega|``,

    ``exp(xi) = [[R, V v], [0, 1]]``, ``R = exp(hat(omega))`` (Rodrigues,
    :func:`rot3d.rotvec_to_matrix`) and
    ``V = I + (1 - cos theta) / theta^2 hat(omega) + (theta - sin theta) / theta^3
    hat(omega)^2``,

    the integral of ``exp(s hat(omega))`` over ``s`` in ``[0, 1]``. Both coefficients
    are evaluated without cancellation: ``V`` is the left Jacobian of SO(3),
    :func:`rot3d.so3_left_jacobian` (Taylor series for small angles), so a twist
    with ``omega = 0`` is the pure translation by ``v``. The motion ``exp(s xi)``,
    ``s`` in ``[0, 1]``, is a screw motion: a rotation by ``s theta`` about a line
    parallel to ``omega`` with a translation ``s h theta`` along it, pitch
    ``h = omega . v / theta^2`` (Chasles' theorem).

    Parameters
    ----------
    xi : array_like, shape (..., 6)
        Twists ``[omega_x, omega_y, omega_z, v_x, v_y, v_z]``: rotation first, as SciPy's
        exponential coordinates (``RigidTransform.from_exp_coords``).

    Returns
    -------
    numpy.ndarray, shape (..., 4, 4)
        Homogeneous matrices.
    """
    try:
        arr = _kernels.prepare(xi, "xi", (6,))
    except (TypeError, ValueError):
        return _se3_exp(xi)  # the errors of the simple path
    # Block by block: the rotation, the Jacobian and the product are batch-sized.
    return blockwise(_se3_exp, [arr], [(6,)], [(4, 4)])


def _se3_exp(xi: Any) -> np.ndarray:
    twist = as_vectors(xi, "xi", dim=6)
    omega, v = twist[..., :3], twist[..., 3:]
    T = np.zeros(twist.shape[:-1] + (4, 4))
    T[..., :3, :3] = rotvec_to_matrix(omega)
    T[..., :3, 3] = np.matmul(so3_left_jacobian(omega), v[..., None])[..., 0]
    T[..., 3, 3] = 1.0
    return T


def se3_log(T: Any, atol: float = ORTHOGONALITY_ATOL) -> np.ndarray:
    """Logarithm of rigid motions: the twists ``xi = [omega, v]`` with
    ``se3_exp(xi) == T`` and ``|omega|`` in ``[0, pi]``.

    ``omega`` is the rotation vector of ``R`` (:func:`rot3d.matrix_to_rotvec`, accurate at
    every angle) and ``v = V^-1 t`` with

    ``V^-1 = I - hat(omega) / 2 + (1 - (theta/2) cot(theta/2)) / theta^2 hat(omega)^2``,

    the inverse left Jacobian of SO(3), :func:`rot3d.so3_left_jacobian_inverse` (exact at
    the identity: a pure translation gives ``[0, 0, 0, t]``). At ``theta = pi`` the axis has
    the canonical sign of :func:`rot3d.matrix_to_rotvec` and ``v`` is computed for that
    ``omega``, so that the round trip still holds.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
        Rigid motions ``[[R, t], [0, 0, 0, 1]]``.
    atol : float, optional
        Tolerance of the checks of ``R`` and of the last row (see
        :func:`rot3d.matrix_to_rigid`).

    Returns
    -------
    numpy.ndarray, shape (..., 6)
        Twists ``[omega, v]`` (SciPy's ``RigidTransform.as_exp_coords``).

    Raises
    ------
    ValueError
        As :func:`rot3d.matrix_to_rigid`.
    """
    try:
        arr = _kernels.prepare(T, "T", (4, 4))
        check_tolerance(atol, "atol")
    except (TypeError, ValueError):
        return _se3_log(T, atol)  # the errors of the simple path, in its order
    # Block by block: the checks, the rotation vectors and the Jacobians are
    # batch-sized; an error in a block is replaced by the one of the whole array.
    return blockwise(lambda b: _se3_log(b, atol), [arr], [(4, 4)], [(6,)])


def _se3_log(T: Any, atol: Any) -> np.ndarray:
    arr, tol = _rigid_matrices(T, atol)
    omega = matrix_to_rotvec(arr[..., :3, :3], atol=tol, validate=False)
    t = arr[..., :3, 3]
    xi = np.empty(arr.shape[:-2] + (6,))
    xi[..., :3] = omega
    xi[..., 3:] = np.matmul(so3_left_jacobian_inverse(omega), t[..., None])[..., 0]
    return xi

