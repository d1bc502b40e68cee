"""Quaternions: the :class:`rot3d.Quaternion` class and array functions on ``(..., 4)`` arrays.

Conventions: scalar-first ``[w, x, y, z]``, the Hamilton product (``i j = k``), and a
unit quaternion ``q`` rotates a vector ``v`` as ``q v q*``. Functions that treat their
input as a rotation normalise it first and reject zero, NaN and infinite quaternions.
Quaternions computed from matrices and rotation vectors are canonical: ``w >= 0``, and
for ``w == 0`` the first non-zero of ``x, y, z`` is positive.

Rotation angles are returned in ``[0, pi]``, computed with ``atan2`` (never ``arccos``)
so that they stay accurate near 0 and near ``pi``. The one exception is
:func:`rot3d.quaternion_to_exp_form`, the article's method, kept for the book.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from rot3d import _checks, _kernels
from rot3d._blocks import blockwise, map_rows, scratch, small_batches
from rot3d._checks import (
    ORTHOGONALITY_ATOL,
    angles_in_radians,
    as_angles,
    as_float_array,
    as_quaternions,
    as_real_array,
    as_vectors,
    broadcast_batch,
    check_flag,
    check_tolerance,
    check_trailing_shape,
    safe_norm,
    squared_norm,
    unit_rows,
)
from rot3d._dtypes import keeps_float32
from rot3d._kernels import (
    _IDENTITY_3,
    _IDENTITY_4,
    _SAFE_MAX,
    _SAFE_MIN,
    SMALL_BLOCK,
    _add,
    _div,
    _fail,
    _mul,
    _sub,
    _sum_of_squares,
    finite,
    plain_or_zero,
    product_into,
)
from rot3d._numerics import (
    _canonical_axes,
    _sinc,
    _single_canonical_axis,
    _single_sinc,
    _unit_axes,
    sinc_into,
)
from rot3d.matrix import _check_rotation_columns, single_rotation

__all__ = [
    "quaternion_multiply",
    "quaternion_conjugate",
    "quaternion_norm",
    "quaternion_normalize",
    "quaternion_canonical",
    "quaternion_rotate",
    "quaternion_distance",
    "quaternion_to_matrix",
    "matrix_to_quaternion",
    "axis_angle_to_quaternion",
    "quaternion_to_axis_angle",
    "rotvec_to_quaternion",
    "quaternion_to_rotvec",
    "quaternion_exp",
    "quaternion_log",
    "quaternion_to_exp_form",
    "slerp",
    "quaternion_from_scalar_last",
    "quaternion_to_scalar_last",
]

_E_Z = np.array([0.0, 0.0, 1.0])


def _as_any_quaternions(q: Any, name: str) -> np.ndarray:
    """Finite ``(..., 4)`` float64 arrays, not normalised (for the algebra)."""
    return check_trailing_shape(as_float_array(q, name), (4,), name)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("...i,...i->...", a, b)


# ---------------------------------------------------------------------------- algebra


def _multiply(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    pw, px, py, pz = p[..., 0], p[..., 1], p[..., 2], p[..., 3]
    qw, qx, qy, qz = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    out = np.empty(np.broadcast_shapes(p.shape, q.shape))
    out[..., 0] = pw * qw - px * qx - py * qy - pz * qz
    out[..., 1] = pw * qx + px * qw + py * qz - pz * qy
    out[..., 2] = pw * qy - px * qz + py * qw + pz * qx
    out[..., 3] = pw * qz + px * qy - py * qx + pz * qw
    return out


@keeps_float32("p", "q")
@small_batches((4,), (4,))
def quaternion_multiply(p: Any, q: Any) -> np.ndarray:
    """Hamilton product ``p q`` (``i j = k``), broadcasting over leading axes.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions ``[w, x, y, z]`` (any norm; not normalised).

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        ``[pw qw - pv.qv, pw qv + qw pv + pv x qv]``.
    """
    single = single_multiply(p, q)
    if single is not None:
        return single
    a = _kernels.prepare(p, "p", (4,))
    b = _kernels.prepare(q, "q", (4,))
    return map_rows(multiply_kernel(a, b), [a, b], [(4,), (4,)], (4,),
                    names=("p", "q"))


@keeps_float32("q")
def quaternion_conjugate(q: Any) -> np.ndarray:
    """Conjugate ``[w, -x, -y, -z]`` (the inverse of a unit quaternion).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions (any norm; not normalised).

    Returns
    -------
    numpy.ndarray, shape (..., 4)
    """
    out = -_as_any_quaternions(q, "q")
    out[..., 0] = -out[..., 0]
    return out


@keeps_float32("q")
def quaternion_norm(q: Any) -> np.ndarray:
    """Euclidean norm ``sqrt(w^2 + x^2 + y^2 + z^2)`` (not its square), without under- or
    overflow.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    numpy.ndarray, shape (...)

    Raises
    ------
    ValueError
        For NaN or infinity, a wrong shape, or a norm above the largest float64
        (about 1.8e308; ``quaternion_normalize`` still works for such ``q``).
    """
    return finite_norm(_as_any_quaternions(q, "q"), "q")


def finite_norm(q: np.ndarray, name: str) -> np.ndarray:
    """``|q|`` of finite quaternions, or a ValueError if a norm is not representable."""
    norm = safe_norm(q)
    if not np.isfinite(norm).all():
        raise ValueError(
            f"the norm of {name} overflows: it exceeds the largest float64 "
            f"({np.finfo(np.float64).max:.3g}); normalise {name} or scale it down"
        )
    return norm


@keeps_float32("q")
@small_batches((4,), rows=3)
def quaternion_normalize(q: Any) -> np.ndarray:
    """Unit quaternions ``q / |q|``.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    numpy.ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        For a zero quaternion, NaN or infinity, or a wrong shape.
    """
    single = single_unit_quaternion(q)  # the bits of as_quaternions in its plain range
    if single is not None:
        return np.array(single)
    arr = _kernels.prepare(q, "q", (4,))
    return map_rows(normalize_kernel(arr, "q"), [arr], [(4,)], (4,))


def _canonical(q: np.ndarray) -> np.ndarray:
    first = np.argmax(q != 0, axis=-1)[..., None]
    lead = np.take_along_axis(q, first, axis=-1)
    return np.where(lead < 0, -q, q) + 0.0  # + 0.0: no negative zeros


@keeps_float32("q")
@small_batches((4,), rows=4)
def quaternion_canonical(q: Any) -> np.ndarray:
    """The canonical one of ``+-q``: normalised, ``w >= 0``, and for ``w == 0`` the first
    non-zero of ``x, y, z`` positive. ``q`` and ``-q`` are the same rotation.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        Unit quaternions.
    """
    single = single_canonical(q)
    if single is not None:
        return single
    arr = _kernels.prepare(q, "q", (4,))
    return map_rows(canonical_kernel(arr, "q"), [arr], [(4,)], (4,))


# --------------------------------------------------------------------------- rotation


def _rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``q v q*`` for the normalised ``q``, from ``q`` as given (finite, of a norm whose
    square neither underflows nor overflows; see as_quaternions)."""
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    vx, vy, vz = v[..., 0], v[..., 1], v[..., 2]
    scale = 2.0 / squared_norm(q)
    # t = u x v, then v' = v + 2 / |q|^2 (w t + u x t) (written out: np.cross is slow for
    # small input)
    tx = y * vz - z * vy
    ty = z * vx - x * vz
    tz = x * vy - y * vx
    out = np.empty(np.broadcast_shapes(q.shape[:-1], v.shape[:-1]) + (3,))
    out[..., 0] = vx + (w * tx + (y * tz - z * ty)) * scale
    out[..., 1] = vy + (w * ty + (z * tx - x * tz)) * scale
    out[..., 2] = vz + (w * tz + (x * ty - y * tx)) * scale
    return out


@keeps_float32("v")
@small_batches((4,), (3,), rows=8)
def quaternion_rotate(q: Any, v: Any) -> np.ndarray:
    """Rotate vectors: ``q v q*`` for the normalised ``q``.

    Evaluated as ``v + 2 / |q|^2 (w t + u x t)`` with ``t = u x v`` and ``q = [w, u]``:
    two cross products instead of two quaternion products, and the normalisation as
    one factor (one division per row where normalising ``q`` takes four and a square
    root, and fewer roundings). For a unit ``q`` this is
    ``v + 2 w (u x v) + 2 u x (u x v)``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions (normalised here).
    v : array_like, shape (..., 3)
        Vectors; broadcasts against ``q``.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        For one quaternion and several vectors, computed as one BLAS product
        ``R @ v.T`` and returned as its transpose: a Fortran-ordered array, as scipy's
        ``Rotation.apply`` returns (``np.ascontiguousarray`` gives C order).
    """
    single = single_rotate(q, v)
    if single is not None:
        return single
    quat = _kernels.prepare(q, "q", (4,))
    vec = _kernels.prepare(v, "v", (3,))
    batch = broadcast_batch([quat.shape[:-1], vec.shape[:-1]], ["q", "v"])
    if quat.size == 4 and vec.size > 3:
        # One rotation of many vectors: its matrix once, then one BLAS product.
        R = quaternion_to_matrix(quat.reshape(4))
        shape = batch + (3,)
        out, ok = rotate_by_matrix(vec.reshape(-1, 3), R)
        if not ok:
            as_vectors(vec, "v")  # raises the simple path's error (else: an overflow)
        return out.reshape(shape)
    return map_rows(rotate_kernel(quat, vec), [quat, vec], [(4,), (3,)], (3,),
                    names=("q", "v"))


@keeps_float32("p", "q")
@small_batches((4,), (4,), rows=8)
def quaternion_distance(p: Any, q: Any, *, degrees: bool = False) -> np.ndarray:
    """Angle of the rotation ``p^-1 q`` taking ``p`` to ``q``: the geodesic distance on
    SO(3), in ``[0, pi]`` (the same for ``q`` and ``-q``).

    Computed as ``2 atan2(|vec(p* q)|, |w(p* q)|)``, accurate at every angle.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions (normalised here); they broadcast.
    degrees : bool, optional
        Keyword only. Angles in degrees instead of radians (default ``False``).

    Returns
    -------
    numpy.ndarray, shape (...)
        In ``[0, pi]`` (``[0, 180]`` with ``degrees=True``).
    """
    degrees = check_flag(degrees, "degrees")
    angle = single_distance(p, q)
    if angle is not None:
        return np.rad2deg(angle) if degrees else angle
    a = _kernels.prepare(p, "p", (4,))
    b = _kernels.prepare(q, "q", (4,))
    angle = blockwise(_distance, [a, b], [(4,), (4,)], [()], names=["p", "q"])
    return np.rad2deg(angle) if degrees else angle


def _distance(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    a = as_quaternions(p, "p")
    b = as_quaternions(q, "q")
    broadcast_batch([a.shape[:-1], b.shape[:-1]], ["p", "q"])
    cos_half, *vec = _relative_parts(a[..., 0], a[..., 1], a[..., 2], a[..., 3],
                                     b[..., 0], b[..., 1], b[..., 2], b[..., 3])
    v = np.empty(np.broadcast_shapes(a.shape, b.shape)[:-1] + (3,))
    v[..., 0], v[..., 1], v[..., 2] = vec
    return 2.0 * np.arctan2(safe_norm(v), np.abs(cos_half))


def _relative_parts(pw: Any, px: Any, py: Any, pz: Any,
                    qw: Any, qx: Any, qy: Any, qz: Any) -> tuple[Any, Any, Any, Any]:
    """The scalar and the vector part of ``p* q`` (floats or arrays).

    ``p* q = [pw qw + pv.qv, (pw qv - qw pv) - pv x qv]``, grouped so that swapping
    ``p`` and ``q`` negates the vector part exactly (the distance is symmetric bit for
    bit) and that it is exactly zero for ``p == q`` (each difference is of two equal
    products)."""
    return (pw * qw + px * qx + py * qy + pz * qz,
            (pw * qx - qw * px) - (py * qz - pz * qy),
            (pw * qy - qw * py) - (pz * qx - px * qz),
            (pw * qz - qw * pz) - (px * qy - py * qx))


def single_distance(p: Any, q: Any) -> Any:
    """:func:`_distance` of two single quaternions on Python floats (the same
    operations, so the bits of a row of a batch), or None outside the plain range."""
    a = single_unit_quaternion(p)
    b = single_unit_quaternion(q) if a is not None else None
    if a is None or b is None:
        return None
    cos_half, x, y, z = _relative_parts(*a, *b)
    sq = x * x + y * y + z * z
    if sq < _SAFE_MIN and (x != 0.0 or y != 0.0 or z != 0.0):
        return None  # safe_norm rescales there (sq may have underflowed to 0)
    return 2.0 * np.arctan2(math.sqrt(sq), abs(cos_half))


def _to_matrix(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    R = np.empty(q.shape[:-1] + (3, 3))
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz = x * y, x * z, y * z
    wx, wy, wz = w * x, w * y, w * z
    R[..., 0, 0] = 1.0 - 2.0 * (yy + zz)
    R[..., 0, 1] = 2.0 * (xy - wz)
    R[..., 0, 2] = 2.0 * (xz + wy)
    R[..., 1, 0] = 2.0 * (xy + wz)
    R[..., 1, 1] = 1.0 - 2.0 * (xx + zz)
    R[..., 1, 2] = 2.0 * (yz - wx)
    R[..., 2, 0] = 2.0 * (xz - wy)
    R[..., 2, 1] = 2.0 * (yz + wx)
    R[..., 2, 2] = 1.0 - 2.0 * (xx + yy)
    return R


@keeps_float32("q")
@small_batches((4,), rows=5)
def quaternion_to_matrix(q: Any) -> np.ndarray:
    """Rotation matrices of quaternions (normalised first): ``R @ v == q v q*``.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
    """
    single = single_to_matrix(q)
    if single is not None:
        return single
    arr = _kernels.prepare(q, "q", (4,))
    return map_rows(to_matrix_kernel(arr, "q"), [arr], [(4,)], (3, 3))


def _from_matrix(R: np.ndarray) -> np.ndarray:
    # Markley (2008) form of Shepperd's method. The symmetric matrix
    #   K = [[1 + tr, s^T], [s, R + R^T + (1 - tr) I]],  s = vee(R - R^T),
    # equals 4 q q^T, so each row is 4 q_k q. Use the row with the largest diagonal
    # entry 4 q_k^2 (at least 1): no division by a small number, no sqrt of a cancelling
    # difference.
    tr = R[..., 0, 0] + R[..., 1, 1] + R[..., 2, 2]
    K = np.empty(R.shape[:-2] + (4, 4))
    K[..., 1:, 1:] = R + np.swapaxes(R, -1, -2)
    for i in range(3):
        K[..., i + 1, i + 1] += 1.0 - tr
    K[..., 0, 0] = 1.0 + tr
    K[..., 0, 1] = K[..., 1, 0] = R[..., 2, 1] - R[..., 1, 2]
    K[..., 0, 2] = K[..., 2, 0] = R[..., 0, 2] - R[..., 2, 0]
    K[..., 0, 3] = K[..., 3, 0] = R[..., 1, 0] - R[..., 0, 1]
    k = np.argmax(np.diagonal(K, axis1=-2, axis2=-1), axis=-1)
    q = np.take_along_axis(K, k[..., None, None], axis=-2)[..., 0, :]
    q /= safe_norm(q)[..., None]
    return _canonical(q)


def _matrix_tolerance(R: np.ndarray, atol: Any) -> float:
    """``check_tolerance(atol)``, reporting a non-finite ``R`` first (as the simple path)."""
    try:
        return check_tolerance(atol, "atol")
    except (TypeError, ValueError):
        as_float_array(R, "R")
        raise


@keeps_float32("R")
@small_batches((3, 3), rows=6)
def matrix_to_quaternion(
    R: Any, atol: float = ORTHOGONALITY_ATOL, *, validate: bool = True
) -> np.ndarray:
    """Canonical unit quaternions of rotation matrices (largest-pivot method of Shepperd,
    in the form of Markley 2008).

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.
    atol : float, optional
        Tolerance of the rotation-matrix check (orthogonality and ``det R = +1``).
    validate : bool, optional
        Keyword only. ``True`` (default): reject matrices that are not rotations within
        ``atol``. ``False``: the fast path for input known to be rotations (for example
        produced by this package); the orthogonality and determinant checks are skipped
        (NaN and infinity are still rejected) and the result for a matrix that is not a
        rotation is unspecified.

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        Canonical unit quaternions (``w >= 0``).

    Raises
    ------
    ValueError
        If ``R`` is not a stack of rotation matrices within ``atol`` (see
        :func:`rot3d.nearest_rotation_matrix`).
    """
    validate = check_flag(validate, "validate")
    try:
        tol = check_tolerance(atol, "atol")
    except (TypeError, ValueError):
        tol = None
    if tol is not None:
        single = single_from_matrix(R, tol, validate)
        if single is not None:
            return single
    arr = _kernels.prepare(R, "R", (3, 3))
    tol = _matrix_tolerance(arr, atol)
    kernel = from_matrix_kernel(arr, tol, validate)
    return map_rows(kernel, [arr], [(3, 3)], (4,))


# ---------------------------------------------------------------- axis-angle, rotvec


@keeps_float32("axis")
def axis_angle_to_quaternion(axis: Any, angle: Any, *, degrees: bool = False) -> np.ndarray:
    """Unit quaternions ``[cos(angle/2), sin(angle/2) u]`` with ``u = axis / |axis|``.

    The result is ``exp(angle/2 u)`` exactly, **not** canonicalised, so that the double
    cover stays visible (an angle of ``2 pi`` gives ``-1``); apply
    :func:`rot3d.quaternion_canonical` when a unique representative is wanted.

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Rotation axes (need not be unit; a zero axis only with angle 0).
    angle : array_like, shape (...)
        Counter-clockwise angles in radians; broadcasts against ``axis[..., 0]``.
    degrees : bool, optional
        Keyword only. Angles in degrees instead of radians (default ``False``).

    Returns
    -------
    numpy.ndarray, shape (..., 4)
    """
    u, theta = _unit_axes(axis, angles_in_radians(angle, "angle", degrees))
    half = 0.5 * theta
    shape = np.broadcast_shapes(u.shape[:-1], theta.shape)
    q = np.empty(shape + (4,))
    q[..., 0] = np.cos(half)
    q[..., 1:] = np.sin(half)[..., None] * u
    return q


def _axis_angle(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    q = _canonical(q)
    axis, s = unit_rows(q[..., 1:])
    angle = 2.0 * np.arctan2(s, q[..., 0])
    identity = s == 0
    axis = np.where(identity[..., None], _E_Z, axis)
    at_pi = angle == np.pi
    if np.any(at_pi):
        axis = np.where(at_pi[..., None], _canonical_axes(axis), axis)
    return axis, angle


@keeps_float32("q")
def quaternion_to_axis_angle(q: Any, *, degrees: bool = False) -> tuple:
    """Axis and angle of the rotations of quaternions (normalised first).

    The angle is ``2 atan2(|vec|, w)`` of the canonical quaternion (``w >= 0``), in
    ``[0, pi]``. The identity gives the axis ``[0, 0, 1]``; a half turn (``w == 0``) gives
    the axis with its first non-zero component positive.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    degrees : bool, optional
        Keyword only. Angles in degrees instead of radians (default ``False``).

    Returns
    -------
    axis : numpy.ndarray, shape (..., 3)
    angle : numpy.ndarray, shape (...)
        In ``[0, pi]`` (``[0, 180]`` with ``degrees=True``).
    """
    degrees = check_flag(degrees, "degrees")
    arr = _kernels.prepare(q, "q", (4,))
    axis, angle = blockwise(lambda b: _axis_angle(as_quaternions(b, "q")), [arr], [(4,)],
                            [(3,), ()])
    return axis, (np.rad2deg(angle) if degrees else angle)


@keeps_float32("v")
@small_batches((3,), rows=8)
def rotvec_to_quaternion(v: Any) -> np.ndarray:
    """Canonical unit quaternions of rotation vectors: ``[cos(t/2), sin(t/2)/t v]``,
    ``t = |v|`` (``sin(t/2)/t`` is evaluated by its Taylor series for tiny ``t``).

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Rotation vectors (radians).

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        Canonical (``w >= 0``) unit quaternions.
    """
    single = single_rotvec_to_quaternion(v)
    if single is not None:
        return single
    arr = _kernels.prepare(v, "v", (3,))
    return map_rows(rotvec_to_quaternion_kernel(arr), [arr], [(3,)], (4,))


def _rotvec_to_quaternion(v: np.ndarray) -> np.ndarray:
    vec = as_vectors(v, "v")
    half = 0.5 * safe_norm(vec)
    q = np.empty(vec.shape[:-1] + (4,))
    q[..., 0] = np.cos(half)
    q[..., 1:] = (0.5 * _sinc(half))[..., None] * vec
    return _canonical(q)


@keeps_float32("q")
@small_batches((4,), rows=6)
def quaternion_to_rotvec(q: Any) -> np.ndarray:
    """Rotation vectors ``angle * axis`` of quaternions, ``|v|`` in ``[0, pi]``.

    ``q`` is normalised and canonicalised; then ``v = 2 atan2(|vec|, w) vec / |vec|``,
    accurate near the identity and near a half turn.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    numpy.ndarray, shape (..., 3)
    """
    single = single_unit_quaternion(q)
    if single is not None:
        w, x, y, z = single
        if canonical_flip(w, x, y, z):
            w, x, y, z = -w, -x, -y, -z  # the kernel's product with -1
        rotvec = single_unit_canonical_to_rotvec(np.array([w, x, y, z]))
        if rotvec is not None:
            return rotvec
    arr = _kernels.prepare(q, "q", (4,))
    return map_rows(to_rotvec_kernel(arr, "q"), [arr], [(4,)], (3,))


def _quaternion_to_rotvec(q: np.ndarray) -> np.ndarray:
    unit = _canonical(as_quaternions(q, "q"))
    # Normalise before scaling: angle / |vec| would overflow for a subnormal |vec|.
    axis, s = unit_rows(unit[..., 1:])
    angle = 2.0 * np.arctan2(s, unit[..., 0])
    rotvec = axis * angle[..., None]
    at_pi = angle == np.pi
    if np.any(at_pi):
        rotvec = np.where(at_pi[..., None], _canonical_axes(rotvec), rotvec)
    return rotvec


# --------------------------------------------------------------- exponential forms


@keeps_float32("v")
def quaternion_exp(v: Any) -> np.ndarray:
    """Exponential of pure quaternions: ``exp(a n) = cos(a) + n sin(a)`` for ``v = a n``.

    The unit quaternion returned rotates by the angle ``2 |v|`` about ``v``. Not
    canonicalised (``exp`` of ``pi n`` is ``-1``).

    Parameters
    ----------
    v : array_like, shape (..., 3)
        The vector part ``[x, y, z]`` of a pure quaternion.

    Returns
    -------
    numpy.ndarray, shape (..., 4)
    """
    vec = as_vectors(v, "v")
    a = safe_norm(vec)
    q = np.empty(vec.shape[:-1] + (4,))
    q[..., 0] = np.cos(a)
    q[..., 1:] = _sinc(a)[..., None] * vec
    return q


@keeps_float32("q")
def quaternion_log(q: Any) -> np.ndarray:
    """Principal logarithm of unit quaternions (normalised first), as a pure quaternion.

    For ``q = cos(a) + n sin(a)`` with ``a`` in ``[0, pi]`` returns ``a n``, with
    ``a = atan2(|vec|, w)``; ``quaternion_exp(quaternion_log(q)) == q``. Not
    sign-invariant: ``log(-q)`` has ``a`` replaced by ``pi - a`` and ``n`` by ``-n``. For
    ``q = -1`` (``a = pi``, any ``n``) the axis ``n = [0, 0, 1]`` is returned.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        The vector ``a n``; the rotation vector of ``q`` is twice it when ``w >= 0``.
    """
    arr = _kernels.prepare(q, "q", (4,))
    return blockwise(_log, [arr], [(4,)], [(3,)])


def _log(q: np.ndarray) -> np.ndarray:
    unit = as_quaternions(q, "q")
    # Normalise before scaling: a / |vec| would overflow for a subnormal |vec| at w = -1.
    axis, s = unit_rows(unit[..., 1:])
    w = unit[..., 0]
    out = axis * np.arctan2(s, w)[..., None]
    zero = s == 0
    minus_one = zero & (w < 0)
    if np.any(minus_one):
        out = np.where(minus_one[..., None], np.pi * _E_Z, out)
    return out


def quaternion_to_exp_form(q: Any) -> tuple:
    """The article's exponential form ``q = exp(half_angle n)`` (kept for the book).

    The half angle is ``arccos(w)`` in ``[0, pi]``, as in the article; it is **not
    accurate** near ``w = +-1`` (a rotation by ``1e-12`` has ``w == 1.0`` in float64
    and returns 0): use :func:`rot3d.quaternion_log` or :func:`rot3d.quaternion_to_axis_angle`,
    which use ``atan2``. The article's defects are fixed: the Euclidean norm (not its
    square) normalises ``q``; the axis is the normalised vector part instead of a
    division by ``sin(half_angle)`` that fails at the identity; and every input gets an
    answer (the identity and ``-1`` give the axis ``[0, 0, 1]``). ``q`` is not
    canonicalised, so ``cos(h) + n sin(h)`` rebuilds ``q`` itself.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions (normalised here).

    Returns
    -------
    axis : numpy.ndarray, shape (..., 3)
        Unit vectors ``n``.
    half_angle : numpy.ndarray, shape (...)
        ``h`` in ``[0, pi]``; the rotation angle is ``2 h``.
    """
    unit = as_quaternions(q, "q")
    half = np.arccos(np.clip(unit[..., 0], -1.0, 1.0))
    axis, s = unit_rows(unit[..., 1:])
    axis = np.where((s == 0)[..., None], _E_Z, axis)
    return axis, half


@keeps_float32("p", "q")
@small_batches((4,), (4,), (), rows=6)
def slerp(p: Any, q: Any, t: Any) -> np.ndarray:
    """Spherical linear interpolation along the shorter arc from ``p`` (``t = 0``) to
    ``q`` (``t = 1``).

    ``q`` is replaced by ``-q`` where ``p . q < 0`` (the same rotation, nearer ``p``).
    With ``Omega`` the angle between the unit 4-vectors (``<= pi/2`` after the flip,
    computed as ``2 atan2(|q - p|, |q + p|)``), the weights are
    ``sin((1 - t) Omega) / sin(Omega)`` and ``sin(t Omega) / sin(Omega)``, evaluated as
    ``(1 - t) sinc((1 - t) Omega) / sinc(Omega)`` and ``t sinc(t Omega) / sinc(Omega)``:
    as ``Omega -> 0`` they become the linear weights, so nearly equal ``p`` and ``q``
    give the normalised linear interpolation instead of ``0 / 0``. The result is
    renormalised. ``t`` outside ``[0, 1]`` extrapolates along the same great circle.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions (normalised here).
    t : array_like, shape (...)
        Interpolation parameters.

    Returns
    -------
    numpy.ndarray, shape ``broadcast(p[..., 0], q[..., 0], t).shape + (4,)``
        The shapes broadcast as in NumPy: for one pair and ``t`` of shape ``(n,)`` the
        result is ``(n, 4)``; for ``(n, 4)`` pairs and ``t`` of shape ``(n,)``, each pair
        gets its own ``t``; use ``t[:, None]`` for every ``t`` on every pair.
    """
    single = single_slerp(p, q, t)
    if single is not None:
        return single
    a = _kernels.prepare(p, "p", (4,))
    b = _kernels.prepare(q, "q", (4,))
    tt = as_real_array(t, "t")
    return map_rows(slerp_kernel(a, b, tt), [a, b, tt], [(4,), (4,), ()], (4,),
                    names=("p", "q", "t"))


def _slerp(p: np.ndarray, q: np.ndarray, t: np.ndarray) -> np.ndarray:
    a = as_quaternions(p, "p")
    b = as_quaternions(q, "q")
    tt = as_angles(t, "t")
    b = np.where((_dot(a, b) < 0)[..., None], -b, b)
    omega = 2.0 * np.arctan2(safe_norm(b - a), safe_norm(b + a))
    far = np.abs(tt) > _SLERP_T_MAX
    if np.any(far):
        return _slerp_far(a, b, tt, omega, far)
    s_omega = _sinc(omega)
    wa = (1.0 - tt) * _sinc((1.0 - tt) * omega) / s_omega
    wb = tt * _sinc(tt * omega) / s_omega
    out = wa[..., None] * a + wb[..., None] * b
    return out / safe_norm(out)[..., None]


#: Beyond this |t| the weights of slerp (about |t| each) cancel: _slerp_far takes over.
_SLERP_T_MAX = 2.0**26


def _slerp_far(a: np.ndarray, b: np.ndarray, tt: np.ndarray, omega: np.ndarray,
               far: np.ndarray) -> np.ndarray:
    """slerp for large ``|t|`` as ``cos(t Omega) a + sin(t Omega) e``, ``e`` the unit
    vector of ``b - (a . b) a`` (zero where ``b == a``: the result is then ``a``), in the
    rows ``far``; the ordinary formula elsewhere."""
    with np.errstate(over="ignore", invalid="ignore"):
        angle = tt * omega
    if not np.all(np.isfinite(angle)):
        raise ValueError("t is too large: t times the angle between p and q overflows")
    near = _slerp(a, b, np.where(far, 0.0, tt))
    e, _ = unit_rows(b - _dot(a, b)[..., None] * a)
    out = np.cos(angle)[..., None] * a + np.sin(angle)[..., None] * e
    out = out / safe_norm(out)[..., None]
    return np.where(far[..., None], out, near)


# ------------------------------------------------------------- other storage orders


@keeps_float32("q")
def quaternion_from_scalar_last(q: Any) -> np.ndarray:
    """Scalar-first ``[w, x, y, z]`` from scalar-last ``[x, y, z, w]`` quaternions.

    Scalar-last is the order of SciPy's ``Rotation.as_quat()``/``from_quat()``
    (default), ROS ``geometry_msgs/Quaternion`` and Eigen's ``coeffs()``. Only the
    order changes: the values are copied as given (not normalised or canonicalised).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Finite quaternions ``[x, y, z, w]``.

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        ``[w, x, y, z]``.

    Examples
    --------
    >>> from rot3d import quaternion_from_scalar_last
    >>> quaternion_from_scalar_last([0.0, 0.0, 0.6, 0.8])
    array([0.8, 0. , 0. , 0.6])
    """
    return _as_any_quaternions(q, "q")[..., [3, 0, 1, 2]]


@keeps_float32("q")
def quaternion_to_scalar_last(q: Any) -> np.ndarray:
    """Scalar-last ``[x, y, z, w]`` from scalar-first ``[w, x, y, z]`` quaternions.

    The inverse of :func:`rot3d.quaternion_from_scalar_last`: what SciPy's
    ``Rotation.from_quat`` (default order), ROS and Eigen's coefficient vector take.
    The values are copied as given.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Finite quaternions ``[w, x, y, z]``.

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        ``[x, y, z, w]``.
    """
    return _as_any_quaternions(q, "q")[..., [1, 2, 3, 0]]


# ------------------------------------------------ fast paths (see rot3d._kernels)


def quaternion_norm_columns(block: np.ndarray, whole: np.ndarray, name: str,
                            c: np.ndarray, norm: np.ndarray, tmp: np.ndarray,
                            squared: bool = False) -> None:
    """The ``(m, 4)`` block as ``(4, m)`` columns in ``c``, their norms in ``norm`` (or
    their squared norms, if ``squared``) and the squares of ``c`` in the ``(4, m)``
    scratch ``tmp``. Zero, subnormal, huge or non-finite rows are left to the general
    code: the block is then normalised by ``as_quaternions`` (which raises the simple
    path's error for bad rows) and its norms are 1."""
    np.copyto(c, block.T)  # a (1, 4) block broadcasts
    _sum_of_squares(c, norm, tmp)
    if not (norm.min() >= _SAFE_MIN and norm.max() <= _SAFE_MAX):
        try:
            unit = _checks.as_quaternions(block, name)
        except ValueError:
            _fail(lambda: _checks.as_quaternions(whole, name))
        np.copyto(c, unit.T)
        _sum_of_squares(c, norm, tmp)
        if not squared:
            norm.fill(1.0)  # c is as as_quaternions gives it
        return
    if not squared:
        np.sqrt(norm, out=norm)


def normalize_kernel(whole: np.ndarray, name: str) -> Callable[..., None]:
    """Kernel of ``as_quaternions``: the same division of each row by its norm."""
    def kernel(out: np.ndarray, qb: np.ndarray) -> None:
        t = scratch(5, qb.shape[0])
        norm, tmp = t[0], t[1:5]
        _sum_of_squares(qb.T, norm, tmp)  # strided reads: no copy to columns
        if not (norm.min() >= _SAFE_MIN and norm.max() <= _SAFE_MAX):
            try:  # the rows that need rescaling, and the errors
                np.copyto(out, _checks.as_quaternions(qb, name))
            except ValueError:
                _fail(lambda: _checks.as_quaternions(whole, name))
            return
        np.sqrt(norm, out=norm)
        _div(qb.T, norm, out=out.T)  # measured 1.5x faster than qb / norm[:, None]

    return kernel


def unit_quaternion_columns(block: np.ndarray, whole: np.ndarray, name: str,
                            c: np.ndarray, sq: np.ndarray, tmp: np.ndarray) -> None:
    """The normalised quaternions of a ``(m, 4)`` block as ``(4, m)`` columns in ``c``,
    equal to ``as_quaternions(block).T`` (``sq`` is a scratch row, ``tmp`` (4, m)
    scratch)."""
    quaternion_norm_columns(block, whole, name, c, sq, tmp)
    _div(c, sq, out=c)


def single_quaternion(q: Any) -> tuple[float, float, float, float, float] | None:
    """``w, x, y, z`` and ``|q|^2`` as Python floats when ``q`` is one quaternion in the
    range where the plain formulas hold, else None (the array path then decides)."""
    v = _checks.single_floats(q, 4)
    if v is None:
        return None
    w, x, y, z = v
    sq = w * w + x * x + y * y + z * z
    if not _SAFE_MIN <= sq <= _SAFE_MAX:  # also False for NaN
        return None
    return w, x, y, z, sq


def single_unit_quaternion(q: Any) -> tuple[float, float, float, float] | None:
    """The normalised ``q`` as Python floats (see :func:`single_quaternion`), or None."""
    single = single_quaternion(q)
    if single is None:
        return None
    w, x, y, z, sq = single
    n = math.sqrt(sq)
    return w / n, x / n, y / n, z / n


def canonical_flip(w: Any, x: Any, y: Any, z: Any) -> Any:
    """Mask (or bool) of the quaternions whose first non-zero component is negative."""
    return (w < 0) | ((w == 0) & ((x < 0) | ((x == 0) & ((y < 0) | ((y == 0) & (z < 0))))))


def _single_canonical(w: float, x: float, y: float, z: float) -> tuple[float, ...]:
    if w < 0 or (w == 0 and (x < 0 or (x == 0 and (y < 0 or (y == 0 and z < 0))))):
        w, x, y, z = -w, -x, -y, -z
    # + 0.0 turns -0.0 into 0.0: a printed "-0." reads like a wrong sign
    return w + 0.0, x + 0.0, y + 0.0, z + 0.0


def canonical_kernel(whole: np.ndarray, name: str) -> Callable[..., None]:
    def kernel(out: np.ndarray, qb: np.ndarray) -> None:
        m = qb.shape[0]
        t = scratch(10, m)
        c, norm, sign, tmp = t[0:4], t[4], t[5], t[6:10]
        # extreme rows scaled by a power of two, the others as given (not the whole
        # block normalised): each row's bits are those of single_canonical
        _scaled_quaternion_columns(qb, whole, name, c, norm, tmp)
        np.sqrt(norm, out=norm)
        _canonical_into(out, c, norm, sign)

    return kernel


def single_canonical(q: Any) -> np.ndarray | None:
    """The arithmetic of :func:`_canonical_into` (a product with ``1 / |q|``, then the
    sign) on Python floats: the bits of a row of a batch."""
    single = single_quaternion(q)
    if single is None:
        return None
    w, x, y, z, sq = single
    r = 1.0 / math.sqrt(sq)
    return np.array(_single_canonical(w * r, x * r, y * r, z * r))


def _rotation_of_terms() -> np.ndarray:
    """``R = I + a [v]x + b (v v^T - |v|^2 I)`` (flattened row by row) as the linear map
    ``(10, 9)`` of ``[1, b xx, b yy, b zz, b xy, b xz, b yz, a x, a y, a z]``."""
    terms = np.zeros((10, 9))
    for entry, pairs in (
        (0, ((0, 1), (2, -1), (3, -1))), (4, ((0, 1), (1, -1), (3, -1))),
        (8, ((0, 1), (1, -1), (2, -1))),
        (1, ((4, 1), (9, -1))), (2, ((5, 1), (8, 1))), (3, ((4, 1), (9, 1))),
        (5, ((6, 1), (7, -1))), (6, ((5, 1), (8, -1))), (7, ((6, 1), (7, 1))),
    ):
        for k, coefficient in pairs:
            terms[k, entry] = coefficient
    return terms


#: Rotation vectors: ``a = sin(theta) / theta``, ``b = (1 - cos(theta)) / theta^2``.
#: A quaternion ``[w, u]`` (not necessarily a unit one) is the same form with ``v = u``,
#: ``a = 2 w / |q|^2`` and ``b = 2 / |q|^2``. Its diagonal is then ``1 - b (yy + zz)``
#: and not ``b (ww + xx - yy - zz) / 2``: near the identity its error is relative to the
#: small terms, and products of many small rotations do not drift (chapter 5 measures
#: this).
_MATRIX_OF_ROTVEC_TERMS = _rotation_of_terms()


def _quaternion_matrix_terms() -> np.ndarray:
    """:data:`_MATRIX_OF_ROTVEC_TERMS` with each diagonal entry ``1 - p[k]`` of one
    product: for quaternions ``p[1:4]`` are ``b (yy + zz), b (xx + yy), b (xx + zz)``
    (for the entries ``(0, 0)``, ``(2, 2)`` and ``(1, 1)``), so
    that every entry is a sum of at most two non-zero terms, which rounds the same in
    any order (BLAS may sum in any order; the single path then gives the same bits)."""
    terms = _MATRIX_OF_ROTVEC_TERMS.copy()
    terms[1:4, [0, 4, 8]] = 0.0
    terms[1, 0] = terms[2, 8] = terms[3, 4] = -1.0
    return terms


_MATRIX_OF_QUATERNION_TERMS = _quaternion_matrix_terms()


def _scaled_quaternion_columns(block: np.ndarray, whole: np.ndarray, name: str,
                               c: np.ndarray, sq: np.ndarray, tmp: np.ndarray) -> None:
    """The ``(m, 4)`` block as ``(4, m)`` columns in ``c``, their squared norms in ``sq``
    and their squares in ``tmp``, where each row whose squared norm is outside
    ``[_SAFE_MIN, _SAFE_MAX]`` (tiny or huge) is first scaled by an exact power of two (a
    rotation is the same for every multiple of ``q``, and the other rows keep their
    bits). Zero and non-finite rows raise the simple path's error."""
    np.copyto(c, block.T)  # a (1, 4) block broadcasts
    _sum_of_squares(c, sq, tmp)
    if sq.min() >= _SAFE_MIN and sq.max() <= _SAFE_MAX:
        return
    try:
        _checks.as_quaternions(block, name)
    except ValueError:
        _fail(lambda: _checks.as_quaternions(whole, name))
    bad = ~((sq >= _SAFE_MIN) & (sq <= _SAFE_MAX))
    exponent = np.frexp(np.max(np.abs(c), axis=0))[1]
    np.copyto(c, np.ldexp(c, np.where(bad, -exponent, 0)))
    _sum_of_squares(c, sq, tmp)


def to_matrix_kernel(whole: np.ndarray, name: str) -> Callable[..., None]:
    def kernel(out: np.ndarray, qb: np.ndarray) -> None:
        m = qb.shape[0]
        t = scratch(16, m)
        c, p, s, e = t[0:4], t[4:14], t[14], t[15]
        # The products of q as given, scaled by 2 / |q|^2: no square root and one
        # division per row, where normalising q first takes four (a division costs
        # several multiplications), and one rounding fewer.
        _scaled_quaternion_columns(qb, whole, name, c, s, p[0:4])
        _div(2.0, s, out=s)  # p[1:4] holds xx, yy, zz; p[0] (ww) is not needed
        _add(p[2], p[3], out=e)  # yy + zz
        _add(p[1], p[2], out=p[2])  # xx + yy
        _add(p[1], p[3], out=p[3])  # xx + zz
        np.copyto(p[1], e)
        _mul(c[1], c[2:], out=p[4:6])
        _mul(c[2], c[3], out=p[6])
        _mul(c[0], c[1:], out=p[7:10])
        _mul(p[1:10], s, out=p[1:10])
        p[0] = 1.0
        # One small matrix product assembles all nine entries, written row by row
        # straight into the output (NumPy arithmetic into its strided columns is slow).
        product_into(p.T, _MATRIX_OF_QUATERNION_TERMS, out)

    return kernel


def single_to_matrix(q: Any) -> np.ndarray | None:
    """The block kernel's arithmetic on Python floats (q as given, ``b = 2 / |q|^2``),
    so that one rotation and a row of a batch give the same bits."""
    single = single_quaternion(q)
    if single is None:
        return None
    w, x, y, z, sq = single
    b = 2.0 / sq
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz = b * (x * y), b * (x * z), b * (y * z)
    wx, wy, wz = b * (w * x), b * (w * y), b * (w * z)
    # + 0.0: no negative zeros (the BLAS sum of the kernel adds a +0 term)
    return np.array([
        [1.0 - b * (yy + zz), xy - wz + 0.0, xz + wy + 0.0],
        [xy + wz + 0.0, 1.0 - b * (xx + zz), yz - wx + 0.0],
        [xz - wy + 0.0, yz + wx + 0.0, 1.0 - b * (xx + yy)],
    ])


def _complex_pairs(block: np.ndarray) -> np.ndarray:
    """A ``(m, 4)`` float block as ``(m, 2)`` complex128: ``[w + x i, y + z i]`` (a view
    when the rows are contiguous)."""
    if block.strides[-1] != 8 or block.strides[0] % 16:
        block = np.ascontiguousarray(block)
    return block.view(np.complex128)


def multiply_into(out: np.ndarray, pb: np.ndarray, qb: np.ndarray) -> None:
    """``out = pb qb`` for ``(m, 4)`` rows, unchecked (``out`` must not share memory
    with ``pb`` or ``qb``; a ``(1, 4)`` operand broadcasts). Non-finite rows give
    non-finite results; :func:`multiply_kernel` checks them."""
    # Cayley-Dickson: with p = a1 + a2 j and q = b1 + b2 j for complex a1 = w + x i,
    # a2 = y + z i (and j z = conj(z) j), the Hamilton product is
    #   p q = (a1 b1 - a2 conj(b2)) + (a1 b2 + a2 conj(b1)) j.
    # NumPy multiplies complex128 arrays in one vectorised call each: six calls
    # instead of the 28 real operations.
    m = out.shape[0]
    if m == 1:
        # NumPy runs a one-element complex product by its contiguous loop, which rounds
        # differently (it fuses a multiply and an add) from the strided loop of longer
        # blocks; two equal rows take the strided loop, so that one pair gets the bits
        # of a row of a batch.
        two = np.empty((2, 4))
        multiply_into(two, np.repeat(pb, 2, axis=0), np.repeat(qb, 2, axis=0))
        out[0] = two[0]
        return
    with np.errstate(over="ignore", invalid="ignore"):  # detected by the callers
        _cayley_dickson(out, pb, qb)


def _cayley_dickson(out: np.ndarray, pb: np.ndarray, qb: np.ndarray) -> None:
    """The eight complex calls of :func:`multiply_into` (``m >= 2`` rows)."""
    a, b, o = _complex_pairs(pb), _complex_pairs(qb), out.view(np.complex128)
    t = np.empty(out.shape[0], dtype=np.complex128)
    np.multiply(a[:, 0], b[:, 0], out=o[:, 0])
    np.conjugate(b[:, 1], out=t)
    np.multiply(a[:, 1], t, out=t)
    np.subtract(o[:, 0], t, out=o[:, 0])
    np.multiply(a[:, 0], b[:, 1], out=o[:, 1])
    np.conjugate(b[:, 0], out=t)
    np.multiply(a[:, 1], t, out=t)
    np.add(o[:, 1], t, out=o[:, 1])


def multiply_kernel(p_whole: np.ndarray, q_whole: np.ndarray) -> Callable[..., None]:
    def kernel(out: np.ndarray, pb: np.ndarray, qb: np.ndarray) -> None:
        multiply_into(out, pb, qb)
        # A NaN or infinity in p or q reaches its row of the result (inf * 0 is NaN).
        if not finite(out):
            _checks.as_float_array(p_whole, "p")  # raise the simple path's error;
            _checks.as_float_array(q_whole, "q")  # else finite input overflowed, as there

    return kernel


def single_multiply(p: Any, q: Any) -> np.ndarray | None:
    """The Hamilton product of one pair by :func:`multiply_into`: NumPy's complex
    product rounds as no Python-float formula does, and one pair must get the bits of a
    row of a batch."""
    a = _checks.single_floats(p, 4)
    b = _checks.single_floats(q, 4) if a is not None else None
    if a is None or b is None or not _checks.all_finite(a + b):
        return None
    two = np.empty((2, 4))
    pair = np.array([a, a, b, b])
    if max(map(abs, a)) * max(map(abs, b)) < 1e300:  # no overflow: no errstate needed
        _cayley_dickson(two, pair[0:2], pair[2:4])
        return two[0]
    multiply_into(two, pair[0:2], pair[2:4])
    if not _checks.all_finite(two[0].tolist()):
        return None  # finite input that overflowed: the array path decides
    return two[0]


def rotate_kernel(q_whole: np.ndarray, v_whole: np.ndarray) -> Callable[..., None]:
    def kernel(out: np.ndarray, qb: np.ndarray, vb: np.ndarray) -> None:
        m = out.shape[0]
        t = scratch(16, m)
        c, v, r, scale, a, b = t[0:4], t[4:7], t[7:10], t[10], t[11], t[12]
        tx, ty, tz = t[13], t[14], t[15]
        # q as given and 2 / |q|^2, as single_rotate; a block with zero, non-finite or
        # extreme rows (see rotate_scaled) is handed to rotate_scaled whole
        np.copyto(c, qb.T)  # a (1, 4) block broadcasts
        np.copyto(v, vb.T)  # a (1, 3) block broadcasts
        _sum_of_squares(c, scale, t[12:16])
        _sum_of_squares(v, a, t[13:16])
        lo, hi = _ROTATE_V_BAND
        if not (scale.min() >= _ROTATE_Q_BAND[0] and scale.max() <= _ROTATE_Q_BAND[1]
                and a.max() <= hi and (a.min() >= lo or not v[:, a < lo].any())):
            if not finite(c) or not (scale > 0).all():
                try:
                    _checks.as_quaternions(qb, "q")
                except ValueError:
                    _fail(lambda: _checks.as_quaternions(q_whole, "q"))
            if not finite(v):
                _fail(lambda: _checks.as_vectors(v_whole, "v"))
            shape = (m,)
            out[...] = rotate_scaled(np.broadcast_to(qb, shape + (4,)),
                                     np.broadcast_to(vb, shape + (3,)))
            return
        _div(2.0, scale, out=scale)
        w, x, y, z = c
        vx, vy, vz = v
        # t = u x v, then v' = v + 2 / |q|^2 (w t + u x t)
        for dst, (p, q, s, u) in zip((tx, ty, tz), ((y, vz, z, vy), (z, vx, x, vz),
                                                    (x, vy, y, vx)), strict=True):
            _mul(p, q, out=a)
            _mul(s, u, out=b)
            _sub(a, b, out=dst)
        for dst, vk, tk, (p, q, s, u) in zip(r, (vx, vy, vz), (tx, ty, tz),
                                             ((y, tz, z, ty), (z, tx, x, tz),
                                              (x, ty, y, tx)), strict=True):
            _mul(w, tk, out=dst)
            _mul(p, q, out=a)
            _mul(s, u, out=b)
            _sub(a, b, out=a)
            _add(dst, a, out=dst)
            _mul(dst, scale, out=dst)
            _add(vk, dst, out=dst)
        if finite(r):
            product_into(r.T, _IDENTITY_3, out)  # exact; see _IDENTITY_3
        else:
            np.copyto(out, r.T)  # finite input that overflowed, as in the simple formula

    return kernel


#: quaternion_rotate's products are of size |q|^2 |v|: outside these bands of |q|^2
#: and |v|^2 the rows are first scaled by exact powers of two (see rotate_scaled).
_ROTATE_Q_BAND = (2.0**-200, 2.0**200)


_ROTATE_V_BAND = (2.0**-1000, 2.0**1000)


def _scaling_exponents(a: np.ndarray, sq: np.ndarray, band: tuple[float, float]
                       ) -> np.ndarray:
    """Per row of ``a``, ``-e`` with ``max |a| = m 2^e`` (``m`` in [0.5, 1)) for the rows
    whose sum of squares ``sq`` is outside ``band`` and that are not zero, else 0."""
    exponent = np.frexp(np.max(np.abs(a), axis=-1))[1]
    out = ~((sq >= band[0]) & (sq <= band[1])) & (exponent != 0)
    return np.where(out, -exponent, 0)


def rotate_scaled(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``q v q*`` of finite, non-zero ``(m, 4)`` rows ``q`` and finite ``(m, 3)`` rows
    ``v``, scaling by exact powers of two the rows whose ``|q|^2`` or ``|v|^2`` is outside
    the bands above (so that nothing under- or overflows inside the formula); the other
    rows get the bits of the plain formula."""
    eq = _scaling_exponents(q, _checks.squared_norm(q), _ROTATE_Q_BAND)
    ev = _scaling_exponents(v, _checks.squared_norm(v), _ROTATE_V_BAND)
    q = np.ldexp(q, eq[:, None])
    v = np.ldexp(v, ev[:, None])
    w, x, y, z = q.T
    vx, vy, vz = v.T
    scale = 2.0 / _checks.squared_norm(q)
    tx = y * vz - z * vy
    ty = z * vx - x * vz
    tz = x * vy - y * vx
    out = np.empty(v.shape)
    out[:, 0] = vx + (w * tx + (y * tz - z * ty)) * scale
    out[:, 1] = vy + (w * ty + (z * tx - x * tz)) * scale
    out[:, 2] = vz + (w * tz + (x * ty - y * tx)) * scale
    with np.errstate(over="ignore"):  # a rotated vector above the largest float
        return np.ldexp(out, -ev[:, None])


def _rotate_in_band(sq: float, vec: list[float]) -> bool:
    vx, vy, vz = vec
    vsq = vx * vx + vy * vy + vz * vz
    return (_ROTATE_Q_BAND[0] <= sq <= _ROTATE_Q_BAND[1]
            and (_ROTATE_V_BAND[0] <= vsq <= _ROTATE_V_BAND[1]
                 or (vx == 0.0 and vy == 0.0 and vz == 0.0)))


def single_rotate(q: Any, v: Any) -> np.ndarray | None:
    quat = _checks.single_floats(q, 4)
    vec = _checks.single_floats(v, 3) if quat is not None else None
    if quat is None or vec is None or not _checks.all_finite(quat + vec):
        return None
    w, x, y, z = quat
    sq = w * w + x * x + y * y + z * z
    if not _rotate_in_band(sq, vec):
        if w == 0.0 and x == 0.0 and y == 0.0 and z == 0.0:
            return None  # the array path raises
        return rotate_scaled(np.array([quat]), np.array([vec]))[0]
    scale = 2.0 / sq
    vx, vy, vz = vec
    tx = y * vz - z * vy
    ty = z * vx - x * vz
    tz = x * vy - y * vx
    return np.array([
        vx + (w * tx + (y * tz - z * ty)) * scale,
        vy + (w * ty + (z * tx - x * tz)) * scale,
        vz + (w * tz + (x * ty - y * tx)) * scale,
    ])


#: Vectors per BLAS call of :func:`rotate_by_matrix`: 9 multiply-adds each, so the
#: largest multiple of 8 below OpenBLAS's one-thread limit of 2^18 multiply-adds
#: (a call costs about 10 us more than its arithmetic: measured at 10^6 vectors on
#: one thread, pieces of 4096, 16384 and 65536 took 1.66, 1.53 and 1.06 times one call).
_ROTATE_PIECE = 29120


def rotate_by_matrix(v: np.ndarray, R: np.ndarray) -> tuple[np.ndarray, bool]:
    """``v @ R.T`` for many ``(n, 3)`` vectors and one matrix, returned as the transpose
    of the ``(3, n)`` product ``R @ v.T`` (a Fortran-ordered array, as scipy's
    ``Rotation.apply`` returns).

    A BLAS product whose result has only 3 columns runs far below the memory bandwidth;
    with the long axis last it runs at the speed of a copy (measured for 10^6 vectors:
    1.7 ms, against 2.4 ms for ``v @ R.T`` and 1.8 ms for four vectors per row against
    ``kron(I4, R^T)``).

    A NaN or infinity in row ``k`` of ``v`` reaches column ``k`` of every row of the
    product (``NaN * 0`` and ``inf * 0`` are NaN), so one row of it tells whether ``v``
    is finite: a third of the pass over the result. That holds unless BLAS skips a
    product by an exact zero of ``R``, so a first row of ``R`` with a zero entry falls
    back to the whole result. Returns the result and whether its check found only
    finite values (False also when finite input overflowed)."""
    n = v.shape[0]
    product = np.empty((3, n))
    with np.errstate(invalid="ignore"):  # inf * 0 or inf - inf: the caller rejects v
        # In pieces that OpenBLAS multiplies on one thread (below 2^18 multiply-adds):
        # a multi-threaded product waits for a free core on a busy machine.
        # Pieces of equal length (a multiple of 8), so that no piece is a short tail.
        pieces = -(-n // _ROTATE_PIECE)
        size = -(-n // (8 * pieces)) * 8
        for start in range(0, n, size):
            stop = min(start + size, n)
            np.matmul(R, v[start:stop].T, out=product[:, start:stop])
    probe = product[0] if R[0].all() else product
    return product.T, finite(probe)


def to_rotvec_kernel(whole: np.ndarray, name: str, unit_canonical: bool = False
                     ) -> Callable[..., None]:
    """Kernel of ``quaternion._quaternion_to_rotvec``: ``2 atan2(|u|, w) u / |u|`` of the
    canonical unit quaternion, with the axis canonical at an angle of exactly pi.
    ``unit_canonical=True`` skips normalising and the sign (input from
    :func:`from_matrix_kernel`)."""
    def kernel(out: np.ndarray, qb: np.ndarray) -> None:
        m = qb.shape[0]
        t = scratch(13, m)
        c, sq, tmp, s, f = t[0:4], t[4], t[5:9], t[9], t[10]
        if unit_canonical:
            np.copyto(c, qb.T)
        else:
            unit_quaternion_columns(qb, whole, name, c, sq, tmp)
            flip = _flip_mask(c[0], c[1], c[2], c[3])
            _mul(flip, -2.0, out=f)
            _add(f, 1.0, out=f)
            _mul(c, f, out=c)
        u = c[1:4]
        _sum_of_squares(u, s, tmp[0:3])
        tiny = None
        if s.min() < _SAFE_MIN:
            zero = (u[0] == 0) & (u[1] == 0) & (u[2] == 0)
            tiny = (s < _SAFE_MIN) & ~zero
            # the identity: u = 0, so the rotation vector is 0; |u| below 1e-140 but not
            # 0: those rows only are left to the general code, which keeps their digits
            s[s < _SAFE_MIN] = 1.0
            if not tiny.any():
                tiny = None
        np.sqrt(s, out=s)
        np.arctan2(s, c[0], out=f)
        _add(f, f, out=f)  # the angle
        at_pi = f == np.pi
        _div(f, s, out=s)
        r = tmp[0:3]
        _mul(u, s, out=r)
        product_into(r.T, _IDENTITY_3, out)  # finite: exact (see _IDENTITY_3)
        if at_pi.any():
            out[at_pi] = _canonical_axes(out[at_pi]) + 0.0  # no -0 from the flip
        if tiny is not None:
            out[tiny] = _quaternion_to_rotvec(np.broadcast_to(qb, (m, 4))[tiny])

    return kernel


def single_unit_canonical_to_rotvec(q: np.ndarray) -> np.ndarray | None:
    """:func:`to_rotvec_kernel` (``unit_canonical=True``) for one canonical unit
    quaternion, on Python floats with the kernel's operations; None where the kernel
    hands the row to the general code."""
    w, x, y, z = q.tolist()
    s = x * x + y * y + z * z
    if s < _SAFE_MIN:
        if x == 0.0 and y == 0.0 and z == 0.0:
            return np.zeros(3)
        return None
    s = math.sqrt(s)
    f = float(np.arctan2(s, w))
    f = f + f
    k = f / s
    # + 0.0 as the kernel's product with the identity (x * 1 + 0 * ...)
    r = [x * k + 0.0, y * k + 0.0, z * k + 0.0]
    if f == math.pi:
        r = [c + 0.0 for c in _single_canonical_axis(r)]
    return np.array(r)


def rotvec_to_quaternion_kernel(whole: np.ndarray) -> Callable[..., None]:
    """Kernel of :func:`_rotvec_to_quaternion`, with its operations in its order: the
    half angle, ``cos``, ``0.5 sinc`` times ``v``, then the canonical sign. Zero,
    extreme and non-finite rows are left to the general code."""

    def kernel(out: np.ndarray, vb: np.ndarray) -> None:
        m = vb.shape[0]
        w = scratch(11, m)
        c, q, half, s, tmp = w[0:3], w[3:7], w[7], w[8], w[9:11]
        np.copyto(c, vb.T)  # a (1, 3) block broadcasts
        _sum_of_squares(c, half, q[0:3])
        # zero vectors (the identity) run the formulas too: cos 0 = 1, sinc 0 = 1
        if not (half.min() >= _SAFE_MIN and half.max() <= _SAFE_MAX or plain_or_zero(half)):
            if not finite(c):
                _fail(lambda: as_vectors(whole, "v"))
            np.copyto(out, _rotvec_to_quaternion(np.broadcast_to(vb, (m, 3))))
            return
        np.sqrt(half, out=half)
        _mul(0.5, half, out=half)
        np.cos(half, out=q[0])
        sinc_into(half, s, tmp)
        _mul(0.5, s, out=s)
        _mul(s, c, out=q[1:4])
        if (q[0] == 0).any():  # the full rule: the first non-zero component positive
            np.copysign(1.0, np.subtract(0.5, canonical_flip(*q)), out=s)
        else:
            np.copysign(1.0, q[0], out=s)
        _mul(q, s, out=q)
        # finite: exact (see _IDENTITY_3), and no negative zeros, as _canonical (the
        # product sums from +0)
        product_into(q.T, _IDENTITY_4, out)

    return kernel


def single_rotvec_to_quaternion(v: Any) -> np.ndarray | None:
    """:func:`rotvec_to_quaternion_kernel` for one vector, on Python floats."""
    single = _kernels.single_rotation_vector(v)
    if single is None:
        return None
    x, y, z, sq = single
    if sq == 0.0:
        return np.array([1.0, 0.0, 0.0, 0.0])  # the kernel's row for a zero vector
    half = 0.5 * math.sqrt(sq)
    s = 0.5 * _single_sinc(half)
    return np.array(_single_canonical(float(np.cos(half)), s * x, s * y, s * z))


def _norms_into(c: np.ndarray, norm: np.ndarray, tmp: np.ndarray) -> bool:
    """Euclidean norms of the ``(4, m)`` columns ``c`` into ``norm``, summed left to
    right as :func:`rot3d._checks.squared_norm`; False if some norm needs the rescaled
    path of :func:`rot3d._checks.safe_norm` (an exact 0 does not)."""
    _sum_of_squares(c, norm, tmp)
    if not norm.max() <= _SAFE_MAX:
        return False
    if norm.min() < _SAFE_MIN:
        zero = norm == 0
        exact = (c[0] == 0) & (c[1] == 0) & (c[2] == 0) & (c[3] == 0)
        if not (zero == exact).all() or norm[~zero].min(initial=_SAFE_MIN) < _SAFE_MIN:
            return False
    np.sqrt(norm, out=norm)
    return True


def slerp_kernel(p_whole: np.ndarray, q_whole: np.ndarray, t_whole: np.ndarray
                 ) -> Callable[..., None]:
    """Kernel of ``quaternion._slerp``, with the same operations in the same order."""
    def kernel(out: np.ndarray, pb: np.ndarray, qb: np.ndarray, tb: np.ndarray) -> None:
        m = out.shape[0]
        w = scratch(30, m)
        a, b, d, e, tmp = w[0:4], w[4:8], w[8:12], w[12:16], w[16:20]
        dot, nd, ne, omega, s_omega, t, u, wa, wb, sq = w[20:30]
        unit_quaternion_columns(pb, p_whole, "p", a, sq, tmp)
        unit_quaternion_columns(qb, q_whole, "q", b, sq, tmp)
        np.copyto(t, tb[:, 0])  # a (1, 1) block broadcasts
        if not finite(t):
            _fail(lambda: _checks.as_angles(t_whole, "t"))
        if np.abs(t).max() > _SLERP_T_MAX:
            np.copyto(out, _slerp(pb, qb, tb[:, 0]))  # large |t|: the general code
            return
        _mul(a, b, out=tmp)
        _add(tmp[0], tmp[1], out=dot)
        _add(dot, tmp[2], out=dot)
        _add(dot, tmp[3], out=dot)
        _mul(np.less(dot, 0.0), -2.0, out=dot)  # -q where the dot product is negative
        _add(dot, 1.0, out=dot)
        _mul(b, dot, out=b)
        _sub(b, a, out=d)
        _add(b, a, out=e)
        if not (_norms_into(d, nd, tmp) and _norms_into(e, ne, tmp)):
            np.copyto(out, _slerp(pb, qb, tb[:, 0]))  # tiny differences: the general code
            return
        np.arctan2(nd, ne, out=omega)
        _mul(2.0, omega, out=omega)
        sinc_into(omega, s_omega, tmp[0:2])
        for weight, factor in ((wa, None), (wb, t)):
            if factor is None:
                _sub(1.0, t, out=u)
                factor = u
            _mul(factor, omega, out=weight)
            sinc_into(weight, weight, tmp[0:2])
            _mul(factor, weight, out=weight)
            _div(weight, s_omega, out=weight)
        _mul(wa, a, out=d)
        _mul(wb, b, out=e)
        _add(d, e, out=d)
        if not _norms_into(d, sq, tmp):
            np.copyto(out, _slerp(pb, qb, tb[:, 0]))
            return
        _div(d, sq, out=d)
        product_into(d.T, _IDENTITY_4, out)  # finite: exact (see _IDENTITY_3)

    return kernel


#: Markley's ``K = 4 q q^T`` (see quaternion._from_matrix) is linear in the entries of
#: ``R`` plus 1 on the diagonal; its ten distinct entries, in the order
#: ``K00, K11, K22, K33, K01, K02, K03, K12, K13, K23``, are ``_MARKLEY @ R.ravel()``
#: (plus the 1s).
_MARKLEY = np.array([
    [1, 0, 0, 0, 1, 0, 0, 0, 1],
    [1, 0, 0, 0, -1, 0, 0, 0, -1],
    [-1, 0, 0, 0, 1, 0, 0, 0, -1],
    [-1, 0, 0, 0, -1, 0, 0, 0, 1],
    [0, 0, 0, 0, 0, -1, 0, 1, 0],
    [0, 0, 1, 0, 0, 0, -1, 0, 0],
    [0, -1, 0, 1, 0, 0, 0, 0, 0],
    [0, 1, 0, 1, 0, 0, 0, 0, 0],
    [0, 0, 1, 0, 0, 0, 1, 0, 0],
    [0, 0, 0, 0, 0, 1, 0, 1, 0],
], dtype=float)


#: Row ``k`` of ``K`` as indices into its ten distinct entries.
_MARKLEY_ROWS = np.array([[0, 4, 5, 6], [4, 1, 7, 8], [5, 7, 2, 9], [6, 8, 9, 3]])


def markley_entries(entries: np.ndarray, K: np.ndarray) -> None:
    """The ten distinct entries of ``K`` into the ``(10, m)`` rows ``K``, from the
    ``(9, m)`` entries ``r00, r01, ..., r22`` of ``m`` matrices (rows of scratch memory,
    or the transpose of a ``(m, 9)`` block, which the product reads in its own layout).

    The diagonal ``1 + tr`` and ``2 r_kk + (1 - tr)`` is computed element-wise, in the
    order of :func:`single_from_matrix`; the six off-diagonal entries, sums of two terms
    each (which round the same in any order), by one small matrix product. A BLAS sum of
    three terms could be added in any order, and one matrix would then not get the bits
    of a row of a batch."""
    r00, r11, r22 = entries[0], entries[4], entries[8]
    with np.errstate(over="ignore", invalid="ignore"):  # non-finite R: detected later
        _add(r00, r11, out=K[0])
        _add(K[0], r22, out=K[0])  # tr
        _sub(1.0, K[0], out=K[1])  # 1 - tr
        for k, r in ((2, r11), (3, r22), (4, r00)):  # K[4]: scratch until the product
            _add(r, r, out=K[k])
            _add(K[k], K[1], out=K[k])
        np.copyto(K[1], K[4])
        _add(K[0], 1.0, out=K[0])
        product_into(_MARKLEY[4:], entries, K[4:])


def _flip_mask(w: np.ndarray, x: np.ndarray, y: np.ndarray, z: np.ndarray) -> np.ndarray:
    """``canonical_flip``, with the full test only when some ``w`` is exactly 0."""
    if (w == 0).any():
        return canonical_flip(w, x, y, z)
    return w < 0


def _canonical_into(out: np.ndarray, q: np.ndarray, norm: np.ndarray, sign: np.ndarray
                    ) -> None:
    """``out`` (m, 4) = the canonical unit quaternions of the columns ``q`` (4, m) of
    norms ``norm``, without negative zeros.

    The sign and the normalisation are one product with ``+-1 / norm`` (``copysign``: an
    exact negation where a masked one would branch on every element, which is slow for
    random rotations), and a product with the identity (exact) writes the rows of
    ``out``; :func:`single_canonical` does the same on Python floats."""
    _div(1.0, norm, out=sign)
    zero_w = bool((q[0] == 0).any())
    if zero_w:  # the full rule: the first non-zero component positive
        flip = canonical_flip(q[0], q[1], q[2], q[3])
        np.copysign(sign, np.subtract(0.5, flip), out=sign)
    else:
        np.copysign(sign, q[0], out=sign)  # w != 0: the sign of w
    _mul(q, sign, out=q)
    product_into(q.T, _IDENTITY_4, out)
    # With w > 0 in every row, each entry of the product is a sum with the term
    # w * 0 = +0.0, so none is -0.0; only rows with w = 0 need the + 0.0.
    if zero_w:
        _add(out, 0.0, out=out)


def canonical_columns_into(out: np.ndarray, c: np.ndarray) -> None:
    """``out`` (m, 4) = the canonical unit quaternions of the finite columns ``c``
    (4, m, overwritten) whose squared norms lie in ``[_SAFE_MIN, _SAFE_MAX]``: the bits
    of :func:`single_canonical` for each column."""
    m = c.shape[1]
    t = scratch(6, m)
    norm, sign, tmp = t[0], t[1], t[2:6]
    _sum_of_squares(c, norm, tmp)
    np.sqrt(norm, out=norm)
    _canonical_into(out, c, norm, sign)


def _select_markley_row(K: np.ndarray, q: np.ndarray, tmp: np.ndarray, h: np.ndarray
                        ) -> None:
    """Row ``argmax(diag K)`` of Markley's ``K`` (its ten distinct entries in the rows
    ``K``) into the ``(4, m)`` rows ``q``, without a branch per element (``tmp`` is
    ``(2, m)``, ``h`` ``(4, m)`` scratch)."""
    # Row j of K replaces the choice so far where its diagonal entry is strictly
    # larger: the row of the first largest diagonal entry, as argmax.
    best = tmp[0]
    np.copyto(best, K[0])
    larger: list[Any] = [None]  # row 0 is the choice to begin with
    for j in (1, 2, 3):
        larger.append(np.greater(K[j], best))
        np.maximum(best, K[j], out=best)
    # One-hot weights (the last j that was larger), and the chosen row as the sum of
    # the rows times their weights: exact (x * 1 + 0 + ...), and unlike np.where,
    # masked copies or a gather it does not branch per element.
    weights = h[0:4]
    taken = larger[3]
    np.copyto(weights[3], taken)
    for j in (2, 1):
        np.greater(larger[j], taken, out=larger[j])
        np.copyto(weights[j], larger[j])
        np.logical_or(taken, larger[j], out=taken)
    np.logical_not(taken, out=taken)
    np.copyto(weights[0], taken)
    with np.errstate(invalid="ignore"):  # inf * 0 for non-finite R: detected below
        for i in range(4):
            entries = _MARKLEY_ROWS[:, i]
            _mul(K[entries[0]], weights[0], out=q[i])
            for k in (1, 2, 3):
                _mul(K[entries[k]], weights[k], out=tmp[1])
                _add(q[i], tmp[1], out=q[i])


#: Column indices for the gathers of the small-block paths.
_COLUMN = np.arange(SMALL_BLOCK)


def from_matrix_kernel(whole: np.ndarray, atol: float, validate: bool) -> Callable[..., None]:
    check = (lambda: _checks.as_rotation_matrices(whole, "R", atol=atol)) if validate else (
        lambda: _checks.as_float_array(whole, "R"))

    def kernel(out: np.ndarray, Rb: np.ndarray) -> None:
        m = out.shape[0]
        w = scratch(30, m)
        K, q, tmp, c, h = w[0:10], w[10:14], w[14:17], w[17:26], w[26:30]
        # Contiguous rows: the check, the element-wise diagonal and the product read
        # them several times faster than the strided columns of the (m, 9) block.
        np.copyto(c, Rb.T)
        if validate:
            _check_rotation_columns(c, atol, validate, check, tmp)
        markley_entries(c, K)
        if m <= SMALL_BLOCK:
            # the row of the first largest diagonal entry, gathered
            np.copyto(q, K[_MARKLEY_ROWS[np.argmax(K[0:4], axis=0)].T, _COLUMN[:m]])
        else:
            _select_markley_row(K, q, tmp, h)
        sq = tmp[1]
        _sum_of_squares(q, sq, h)
        # A NaN or infinity anywhere in R reaches every row of K, so also this sum.
        if not (sq.min() >= _SAFE_MIN and sq.max() <= _SAFE_MAX):
            if not finite(Rb):
                _fail(check)
            # Only for garbage accepted with validate=False: the general code.
            np.copyto(out, _from_matrix(Rb.reshape(-1, 3, 3)))
            return
        np.sqrt(sq, out=sq)
        _canonical_into(out, q, sq, tmp[0])

    return kernel


def single_from_matrix(R: Any, atol: float, validate: bool) -> np.ndarray | None:
    r = single_rotation(R, atol, validate)
    if r is None:
        return None
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = r
    tr = r00 + r11 + r22
    s0, s1, s2 = r21 - r12, r02 - r20, r10 - r01
    a01, a02, a12 = r01 + r10, r02 + r20, r12 + r21
    one_minus = 1.0 - tr
    d = (1.0 + tr, (r00 + r00) + one_minus, (r11 + r11) + one_minus, (r22 + r22) + one_minus)
    rows = ((d[0], s0, s1, s2), (s0, d[1], a01, a02), (s1, a01, d[2], a12),
            (s2, a02, a12, d[3]))
    k = max(range(4), key=lambda i: (d[i], -i))  # the first largest, as argmax
    w, x, y, z = rows[k]
    sq = w * w + x * x + y * y + z * z
    if not _SAFE_MIN <= sq <= _SAFE_MAX:
        return None
    inv = 1.0 / math.sqrt(sq)  # a product with the reciprocal, as _canonical_into
    return np.array(_single_canonical(w * inv, x * inv, y * inv, z * inv))


def _norm4(v: list[float]) -> float | None:
    sq = v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]
    if sq == 0.0 and not any(v):
        return 0.0
    if not _SAFE_MIN <= sq <= _SAFE_MAX:
        return None
    return math.sqrt(sq)


def single_slerp(p: Any, q: Any, t: Any) -> np.ndarray | None:
    """rot3d.quaternion.slerp for one pair and one float ``t``, on Python floats."""
    if type(t) is np.ndarray and t.shape == () and t.dtype == np.float64:
        t = float(t)  # a batch of one (see small_batches)
    if type(t) is not float and type(t) is not int and type(t) is not np.float64:
        return None
    tt = float(t)
    if tt - tt != 0.0 or abs(tt) > _SLERP_T_MAX:
        return None
    a = single_unit_quaternion(p)
    b = single_unit_quaternion(q) if a is not None else None
    if a is None or b is None:
        return None
    dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
    if abs(dot) < 1e-12:
        return None  # the sign of a cancelling dot product may depend on its order
    if dot < 0:
        b = (-b[0], -b[1], -b[2], -b[3])
    n_minus = _norm4([y - x for x, y in zip(a, b, strict=True)])
    n_plus = _norm4([y + x for x, y in zip(a, b, strict=True)])
    if n_minus is None or n_plus is None:
        return None
    omega = 2.0 * float(np.arctan2(n_minus, n_plus))
    s_omega = _single_sinc(omega)
    wa = (1.0 - tt) * _single_sinc((1.0 - tt) * omega) / s_omega
    wb = tt * _single_sinc(tt * omega) / s_omega
    out = [wa * x + wb * y for x, y in zip(a, b, strict=True)]
    n = _norm4(out)
    if not n:
        return None
    # + 0.0: the kernel's product with the identity sums from +0 (no negative zeros)
    return np.array([x / n + 0.0 for x in out])
