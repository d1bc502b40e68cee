"""Axis-angle pairs and rotation vectors, the hat/vee maps and right-handed basis completion.

A rotation by ``angle`` (radians, counter-clockwise by the right-hand rule) about the
unit axis ``u`` has the rotation vector ``angle * u``. Shapes broadcast over leading
axes: axes and rotation vectors ``(..., 3)``, angles ``(...)``, matrices ``(..., 3, 3)``.

Conventions of the inverse maps (angles are returned in ``[0, pi]``):

- the identity returns the axis ``[0, 0, 1]`` with angle 0;
- a half turn (angle exactly ``pi``) is the same rotation about ``u`` and ``-u``; the
  axis returned has its first non-zero component positive.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from rot3d import _checks, _kernels
from rot3d._blocks import blockwise, map_rows, scratch, small_batches
from rot3d._checks import (
    ANTISYMMETRY_ATOL,
    ORTHOGONALITY_ATOL,
    angles_in_radians,
    as_angles,
    as_antisymmetric_matrices,
    as_float_array,
    as_real_array,
    as_rotation_matrices,
    as_vectors,
    check_flag,
    check_tolerance,
    check_trailing_shape,
    normalize_rows,
    safe_norm,
    unit_rows,
)
from rot3d._dtypes import keeps_float32
from rot3d._kernels import (
    _SAFE_MAX,
    _SAFE_MIN,
    _add,
    _div,
    _fail,
    _mul,
    _sum_of_squares,
    finite,
    product_into,
)
from rot3d._numerics import (
    _canonical_axes,
    _one_minus_cos_over_square,
    _sinc,
    _single_canonical_axis,
    _unit_axes,
)
from rot3d.matrix import rotation_matrix_x, single_rotation
from rot3d.quaternion import (
    _MATRIX_OF_QUATERNION_TERMS,
    from_matrix_kernel,
    single_from_matrix,
    single_unit_canonical_to_rotvec,
    to_rotvec_kernel,
)

__all__ = [
    "axis_angle_to_matrix",
    "matrix_to_axis_angle",
    "rotvec_to_matrix",
    "matrix_to_rotvec",
    "hat",
    "vee",
    "orthonormal_complement",
    "axis_angle_to_matrix_by_basis",
]

#: Above this angle (2**500) squares of rotation vectors overflow: the extreme branch of
#: :func:`rotvec_to_matrix` takes over (ordinary arguments never reach it).
_HUGE = 2.0**500
def _rotation_from_unit_axis(u: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Rodrigues' formula ``R = cos(t) I + sin(t) [u]x + (1 - cos t) u u^T``."""
    shape = np.broadcast_shapes(u.shape[:-1], theta.shape)
    c = np.cos(theta)
    s = np.sin(theta)
    half = np.sin(0.5 * theta)
    t = 2.0 * half * half  # 1 - cos(theta) without cancellation
    x, y, z = u[..., 0], u[..., 1], u[..., 2]
    R = np.empty(shape + (3, 3))
    txy, txz, tyz = t * x * y, t * x * z, t * y * z
    sx, sy, sz = s * x, s * y, s * z
    R[..., 0, 0] = c + t * x * x
    R[..., 0, 1] = txy - sz
    R[..., 0, 2] = txz + sy
    R[..., 1, 0] = txy + sz
    R[..., 1, 1] = c + t * y * y
    R[..., 1, 2] = tyz - sx
    R[..., 2, 0] = txz - sy
    R[..., 2, 1] = tyz + sx
    R[..., 2, 2] = c + t * z * z
    return R


@keeps_float32("axis")
def axis_angle_to_matrix(axis: Any, angle: Any, *, degrees: bool = False) -> np.ndarray:
    """Rotation matrices from axes and angles (Rodrigues' formula).

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Rotation axes; they need not be unit (they are normalised without underflow, so
        ``1e-300 * [1, 2, 3]`` is fine). A zero axis is accepted only with angle 0.
    angle : array_like, shape (...)
        Counter-clockwise angles in radians; broadcasts against ``axis[..., 0]``.
    degrees : bool, optional
        Keyword only. Angles in degrees instead of radians (default ``False``).

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        For a zero axis with a non-zero angle, a wrong shape, NaN or infinity.
    """
    theta = angles_in_radians(angle, "angle", degrees)
    th = as_real_array(theta, "angle")
    try:
        ax = _kernels.prepare(axis, "axis", (3,))
    except (TypeError, ValueError):
        as_angles(th, "angle")  # the angle is checked first, as in _unit_axes
        raise
    try:
        np.broadcast_shapes(ax.shape[:-1], th.shape)
    except ValueError:
        return _rotation_from_unit_axis(*_unit_axes(ax, th))  # NumPy's broadcast error
    # Block by block: Rodrigues' intermediates are a dozen arrays of the batch size.
    return blockwise(lambda a, t: _rotation_from_unit_axis(*_unit_axes(a, t)), [ax, th],
                     [(3,), ()], [(3, 3)])


def _matrix_check(atol: float, validate: bool) -> Any:
    """The per-block input check of the matrix conversions."""
    if validate:
        return lambda R: as_rotation_matrices(R, "R", atol=atol)
    return lambda R: as_float_array(R, "R")


def _prepare_matrices(R: Any, atol: Any) -> tuple[np.ndarray, float]:
    arr = _kernels.prepare(R, "R", (3, 3))
    try:
        tol = check_tolerance(atol, "atol")
    except (TypeError, ValueError):
        as_float_array(arr, "R")  # a non-finite R is reported first, as before
        raise
    return arr, tol


@keeps_float32("R")
@small_batches((3, 3), rows=8)
def matrix_to_axis_angle(
    R: Any,
    atol: float = ORTHOGONALITY_ATOL,
    *,
    validate: bool = True,
    degrees: bool = False,
) -> tuple:
    """Axis and angle of rotation matrices, stable at every angle.

    The angle is ``atan2(|vee(R - R^T)| / 2, (tr R - 1) / 2)``. Away from a half turn the
    axis is the direction of ``vee(R - R^T) = 2 sin(angle) u``; near a half turn, where
    that vector vanishes, the axis is the largest column of the symmetric part
    ``(R + R^T) / 2 - cos(angle) I = (1 - cos(angle)) u u^T`` and the skew part only
    fixes its sign.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.
    atol : float, optional
        Tolerance of the rotation-matrix check.
    validate : bool, optional
        Keyword only. ``False`` skips the orthogonality and determinant checks (the
        fast path for matrices known to be rotations; NaN and infinity are still
        rejected, and the result for a non-rotation is unspecified).
    degrees : bool, optional
        Keyword only. Angles in degrees instead of radians (default ``False``).

    Returns
    -------
    axis : numpy.ndarray, shape (..., 3)
        Unit axes; ``[0, 0, 1]`` for the identity; first non-zero component positive
        when the angle is exactly ``pi``.
    angle : numpy.ndarray, shape (...)
        Angles in ``[0, pi]`` (``[0, 180]`` with ``degrees=True``).

    Raises
    ------
    ValueError
        If ``R`` is not a stack of rotation matrices within ``atol`` (a reflection or a
        non-orthogonal matrix; see :func:`rot3d.nearest_rotation_matrix`).
    """
    degrees = check_flag(degrees, "degrees")
    validate = check_flag(validate, "validate")
    single = _single_axis_angle(R, atol, validate)
    if single is not None:
        axis, angle = np.array(single[0]), np.float64(single[1])
    else:
        arr, tol = _prepare_matrices(R, atol)
        check = _matrix_check(tol, validate)
        axis, angle = blockwise(
            lambda m: _axis_angle_from_matrix(check(m)), [arr], [(3, 3)], [(3,), ()]
        )
    return axis, (np.rad2deg(angle) if degrees else angle)


def _single_axis_angle(R: Any, atol: Any, validate: bool) -> tuple | None:
    try:
        tol = check_tolerance(atol, "atol")
    except (TypeError, ValueError):
        return None
    return single_axis_angle(R, tol, validate)


def _axis_angle_from_matrix(R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    skew = np.stack(
        [R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]],
        axis=-1,
    )  # 2 sin(angle) u
    axis, skew_norm = unit_rows(skew)
    cos_angle = 0.5 * (R[..., 0, 0] + R[..., 1, 1] + R[..., 2, 2] - 1.0)
    angle = np.arctan2(0.5 * skew_norm, cos_angle)

    identity = skew_norm == 0
    axis = np.where(identity[..., None], np.array([0.0, 0.0, 1.0]), axis)
    near_pi = cos_angle < 0
    if np.any(near_pi):
        axis[near_pi] = _axis_near_half_turn(R[near_pi], cos_angle[near_pi], skew[near_pi])
    at_pi = angle == np.pi
    if np.any(at_pi):
        axis = np.where(at_pi[..., None], _canonical_axes(axis), axis)
    return axis, angle


def _axis_near_half_turn(R: np.ndarray, cos_angle: np.ndarray, skew: np.ndarray) -> np.ndarray:
    """Axes of ``(n, 3, 3)`` rotations by more than pi/2, from the symmetric part."""
    # (R + R^T)/2 - cos I = (1 - cos) u u^T: the column of its largest diagonal entry is a
    # well-conditioned multiple of u (that entry is at least (1 - cos)/3 >= 1/3).
    sym = 0.5 * (R + np.swapaxes(R, -1, -2))
    rows = np.arange(len(R))
    k = np.argmax(np.diagonal(sym, axis1=-2, axis2=-1), axis=-1)
    col = sym[rows, :, k]
    col[rows, k] -= cos_angle
    col = unit_rows(col)[0]
    # The skew part 2 sin(angle) u fixes the sign (it is zero only at exactly pi).
    flip = np.einsum("ni,ni->n", col, skew) < 0
    col[flip] *= -1.0
    return col


@keeps_float32("v")
@small_batches((3,), rows=6)
def rotvec_to_matrix(v: Any) -> np.ndarray:
    """Rotation matrices from rotation vectors ``v = angle * axis``.

    ``R = I + a [v]x + b [v]x^2`` with ``a = sin(t)/t`` and ``b = (1 - cos t)/t**2``,
    ``t = |v|``, both evaluated without cancellation (Taylor polynomials for tiny ``t``).

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Rotation vectors (any length; radians).

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
    """
    single = single_rotvec_to_matrix(v)
    if single is not None:
        return single
    arr = _kernels.prepare(v, "v", (3,))
    return map_rows(rotvec_to_matrix_kernel(arr), [arr], [(3,)], (3, 3))


def _rotvec_to_matrix(v: np.ndarray) -> np.ndarray:
    vec = as_vectors(v, "v")
    theta = safe_norm(vec)
    huge = theta > _HUGE
    if np.any(huge):
        # |v|^2 overflows: Rodrigues' formula on the unit axis and the angle |v| (the
        # angle from which rotvec_to_quaternion takes its half angle).
        ordinary = np.where(huge[..., None], 0.0, vec)
        unit = vec / np.where(huge, theta, 1.0)[..., None]
        return np.where(huge[..., None, None], _rotation_from_unit_axis(unit, theta),
                        _rotvec_to_matrix(ordinary))
    # + 0.0: no negative zeros (the kernel's BLAS sums start from +0)
    return identity_plus_hat_terms(vec, _sinc(theta), _one_minus_cos_over_square(theta)) + 0.0


def identity_plus_hat_terms(vec: np.ndarray, a: Any, b: Any) -> np.ndarray:
    """``I + a [v]x + b [v]x^2`` for vectors ``(..., 3)`` and coefficients ``(...)``,
    entry by entry (Rodrigues' formula, and the Jacobians of :mod:`rot3d.motion`)."""
    x, y, z = vec[..., 0], vec[..., 1], vec[..., 2]
    R = np.empty(np.broadcast_shapes(vec.shape[:-1], np.shape(a), np.shape(b)) + (3, 3))
    bxy, bxz, byz = b * x * y, b * x * z, b * y * z
    ax, ay, az = a * x, a * y, a * z
    # [v]x^2 = v v^T - |v|^2 I, so the diagonal is 1 - b (|v|^2 - v_i^2).
    R[..., 0, 0] = 1.0 - b * (y * y + z * z)
    R[..., 0, 1] = bxy - az
    R[..., 0, 2] = bxz + ay
    R[..., 1, 0] = bxy + az
    R[..., 1, 1] = 1.0 - b * (x * x + z * z)
    R[..., 1, 2] = byz - ax
    R[..., 2, 0] = bxz - ay
    R[..., 2, 1] = byz + ax
    R[..., 2, 2] = 1.0 - b * (x * x + y * y)
    return R


@keeps_float32("R")
@small_batches((3, 3), rows=8)
def matrix_to_rotvec(
    R: Any, atol: float = ORTHOGONALITY_ATOL, *, validate: bool = True
) -> np.ndarray:
    """Rotation vectors ``angle * axis`` of rotation matrices, with ``|v|`` in ``[0, pi]``.

    Batches go through the canonical quaternion (:func:`rot3d.matrix_to_quaternion`,
    Markley's method, accurate at every angle) and ``2 atan2(|u|, w) u / |u|``; a single
    matrix takes the algorithm of :func:`rot3d.matrix_to_axis_angle`. The two agree to
    rounding, and at an angle of ``pi`` both give the axis the canonical sign (first
    non-zero component positive).

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.
    atol : float, optional
        Tolerance of the rotation-matrix check.
    validate : bool, optional
        Keyword only. ``False`` skips the orthogonality and determinant checks (see
        :func:`rot3d.matrix_to_axis_angle`).

    Returns
    -------
    numpy.ndarray, shape (..., 3)
    """
    validate = check_flag(validate, "validate")
    single = _single_matrix_to_rotvec(R, atol, validate)
    if single is not None:
        return single
    arr, tol = _prepare_matrices(R, atol)
    # Two fast kernels (matrix -> canonical quaternion -> rotation vector) in place of
    # the axis-angle algorithm, which has no block kernel.
    q = map_rows(from_matrix_kernel(arr, tol, validate), [arr], [(3, 3)], (4,))
    return map_rows(to_rotvec_kernel(q, "q", unit_canonical=True), [q], [(4,)], (3,))


@keeps_float32("v")
def hat(v: Any) -> np.ndarray:
    """The cross-product matrix: ``hat(a) @ b == numpy.cross(a, b)``.

    Parameters
    ----------
    v : array_like, shape (..., 3)

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        ``[[0, -z, y], [z, 0, -x], [-y, x, 0]]``.
    """
    vec = as_vectors(v, "v")
    S = np.zeros(vec.shape[:-1] + (3, 3))
    x, y, z = vec[..., 0], vec[..., 1], vec[..., 2]
    S[..., 0, 1] = -z
    S[..., 0, 2] = y
    S[..., 1, 0] = z
    S[..., 1, 2] = -x
    S[..., 2, 0] = -y
    S[..., 2, 1] = x
    return S


@keeps_float32("S")
def vee(S: Any, atol: float = ANTISYMMETRY_ATOL) -> np.ndarray:
    """Inverse of :func:`rot3d.hat`: the vector of an antisymmetric 3x3 matrix.

    Parameters
    ----------
    S : array_like, shape (..., 3, 3)
        Antisymmetric matrices; the antisymmetric part ``(S - S^T) / 2`` is used.
    atol : float, optional
        Largest tolerated entry of ``|S + S^T|``, relative to ``max(1, max |S|)``.

    Returns
    -------
    numpy.ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        If some ``S`` is not antisymmetric within ``atol``, or has the wrong shape.
    """
    arr = _kernels.prepare(S, "S", (3, 3))
    # Block by block: the antisymmetry check makes several arrays of the input's size.
    return blockwise(lambda b: _vee(b, atol), [arr], [(3, 3)], [(3,)])


def _vee(S: np.ndarray, atol: Any) -> np.ndarray:
    check_trailing_shape(as_float_array(S, "S"), (3, 3), "S")
    mats = as_antisymmetric_matrices(S, "S", atol=atol)
    return np.stack([mats[..., 2, 1], mats[..., 0, 2], mats[..., 1, 0]], axis=-1)


def orthonormal_complement(axis: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Complete an axis to a right-handed orthonormal basis ``(u, v, w)``, ``u = axis/|axis|``.

    Uses the branch-free construction of T. Duff, J. Burgess, P. Christensen, C. Hery,
    A. Kensler, M. Liani and R. Villemin, "Building an orthonormal basis, revisited",
    Journal of Computer Graphics Techniques 6(1), 2017: with ``s = copysign(1, u_z)``,
    ``a = -1 / (s + u_z)`` and ``b = u_x u_y a``,
    ``v = [1 + s u_x^2 a, s b, -s u_x]`` and ``w = [b, s + u_y^2 a, -u_y]``. The
    denominator is at least 1 in magnitude, so nothing underflows or divides by zero, and
    the basis is continuous except where ``u_z`` changes sign.

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Non-zero vectors (any length).

    Returns
    -------
    u, v, w : numpy.ndarray, each of shape (..., 3)
        Orthonormal, with ``u x v = w`` (so ``[u, v, w]`` as columns has determinant +1).

    Raises
    ------
    ValueError
        If an axis is the zero vector.
    """
    u = normalize_rows(as_vectors(axis, "axis"), "axis")
    return (u, *_complement_of_unit(u))


def _complement_of_unit(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    x, y, z = u[..., 0], u[..., 1], u[..., 2]
    s = np.copysign(1.0, z)
    a = -1.0 / (s + z)
    b = x * y * a
    v = np.stack([1.0 + s * x * x * a, s * b, -s * x], axis=-1)
    w = np.stack([b, s + y * y * a, -y], axis=-1)
    return v, w


def axis_angle_to_matrix_by_basis(axis: Any, angle: Any) -> np.ndarray:
    """Rotation matrices by a change of basis (the article's construction, corrected).

    With ``T = [u, v, w]`` the right-handed orthonormal basis of
    :func:`rot3d.orthonormal_complement` as **columns**, the rotation about ``u`` is
    ``R = T Rx(angle) T^T``: ``T^T`` takes coordinates into the basis where the axis is
    ``e_x``, :func:`rot3d.rotation_matrix_x` rotates there, and ``T`` takes them back.
    Equal to :func:`rot3d.axis_angle_to_matrix` up to rounding; kept for the book.

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Rotation axes (need not be unit; a zero axis only with angle 0).
    angle : array_like, shape (...)
        Counter-clockwise angles in radians.

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
    """
    try:
        th = as_real_array(angle, "angle")
        ax = _kernels.prepare(axis, "axis", (3,))
        np.broadcast_shapes(ax.shape[:-1], th.shape)
    except (TypeError, ValueError):
        return _matrix_by_basis(axis, angle)  # the errors of the simple path
    # Block by block: the bases and the two matrix products are arrays of the batch size.
    return blockwise(_matrix_by_basis, [ax, th], [(3,), ()], [(3, 3)])


def _matrix_by_basis(axis: Any, angle: Any) -> np.ndarray:
    u, theta = _unit_axes(axis, angle)
    v, w = _complement_of_unit(u)
    T = np.stack([u, v, w], axis=-1)
    return T @ rotation_matrix_x(theta) @ np.swapaxes(T, -1, -2)


# ------------------------------------------------ fast paths (see rot3d._kernels)


def rotvec_coefficients(theta: np.ndarray, a: np.ndarray, b: np.ndarray,
                        t: np.ndarray) -> None:
    """``a = sin(theta) / theta`` and ``b = (1 - cos(theta)) / theta**2`` for positive
    normal ``theta``, into ``a`` and ``b`` (``t`` is scratch).

    Both come from ``t = tan(theta / 2)``: ``sin(theta) = 2 t / (1 + t^2)`` and
    ``1 - cos(theta) = t sin(theta)``. NumPy evaluates ``tan`` with SIMD code where
    ``sin`` and ``cos`` of float64 are scalar (one ``tan`` costs a fifth of a ``sin``
    here), and both fractions stay accurate to a few ulp at every angle: no cancellation
    near 0, and near a half turn ``t`` is large but finite (``tan`` of the double
    nearest ``pi / 2`` is 1.6e16), with ``2 t / (1 + t^2)`` correct to the last bits.
    """
    _mul(theta, 0.5, out=t)
    np.tan(t, out=t)
    _mul(t, t, out=b)
    _add(b, 1.0, out=b)
    _mul(b, theta, out=b)
    _add(t, t, out=a)
    _div(a, b, out=a)  # sin(theta) / theta
    _mul(a, t, out=b)
    _div(b, theta, out=b)  # t sin(theta) / theta**2


def rotvec_to_matrix_kernel(whole: np.ndarray) -> Callable[..., None]:
    def kernel(out: np.ndarray, vb: np.ndarray) -> None:
        m = vb.shape[0]
        w = scratch(17, m)
        c, p, theta, a, b, t = w[0:3], w[3:13], w[13], w[14], w[15], w[16]
        np.copyto(c, vb.T)
        _sum_of_squares(c, theta, p[1:4])
        special = None
        if not (theta.min() >= _SAFE_MIN and theta.max() <= _SAFE_MAX):
            if not finite(vb):
                _fail(lambda: _checks.as_vectors(whole, "v"))
            # A zero vector gives the identity here (a and b of any angle times zero
            # components, summed from +0 by the BLAS product): it gets theta = 1. Other
            # extreme rows (tiny or huge) go to the general code, those rows only (the
            # others keep the kernel's bits); here they become such harmless numbers.
            outside = ~((theta >= _SAFE_MIN) & (theta <= _SAFE_MAX))
            special = outside & (c != 0).any(axis=0)
            c[:, special] = 0.0
            theta[outside] = 1.0
            if not special.any():
                special = None
        np.sqrt(theta, out=theta)
        rotvec_coefficients(theta, a, b, t)
        bc = p[7:10]  # b x, b y, b z for a moment
        _mul(c, b, out=bc)
        _mul(c, bc, out=p[1:4])
        _mul(c[0], bc[1:], out=p[4:6])
        _mul(c[1], bc[2], out=p[6])
        _mul(c, a, out=p[7:10])
        # the diagonal's two products summed here, so that every entry of the BLAS sum
        # has at most two non-zero terms (which round the same in any order; see
        # quaternion._MATRIX_OF_QUATERNION_TERMS): single_rotvec_to_matrix's bits
        _add(p[2], p[3], out=t)  # y y b + z z b
        _add(p[1], p[2], out=p[2])  # x x b + y y b
        _add(p[1], p[3], out=p[3])  # x x b + z z b
        np.copyto(p[1], t)
        p[0] = 1.0
        product_into(p.T, _MATRIX_OF_QUATERNION_TERMS, out)
        if special is not None:
            out[special] = _rotvec_to_matrix(vb[special]).reshape(-1, 9)

    return kernel


def _single_matrix_to_rotvec(R: Any, atol: Any, validate: bool) -> np.ndarray | None:
    """The two kernels of :func:`matrix_to_rotvec` on Python floats, or None."""
    if type(atol) is not float:
        return None  # the array path checks the tolerance
    q = single_from_matrix(R, atol, validate)
    return None if q is None else single_unit_canonical_to_rotvec(q)


def single_rotvec_to_matrix(v: Any) -> np.ndarray | None:
    single = _kernels.single_rotation_vector(v)
    if single is None:
        return None
    x, y, z, sq = single
    if sq == 0.0:
        return np.eye(3)  # the kernel's row for a zero vector
    # the kernel's operations in its order (rotvec_coefficients, then the products and
    # sums of rotvec_to_matrix_kernel), so that one vector gets the bits of a batch row
    theta = math.sqrt(sq)
    t = float(np.tan(theta * 0.5))
    den = (t * t + 1.0) * theta
    a = (t + t) / den
    b = (a * t) / theta
    xb, yb, zb = x * b, y * b, z * b
    xx, yy, zz = x * xb, y * yb, z * zb
    xy, xz, yz = x * yb, x * zb, y * zb
    ax, ay, az = x * a, y * a, z * a
    # + 0.0: no negative zeros (the BLAS sum of the kernel adds a +0 term)
    return np.array([
        [1.0 - (yy + zz), xy - az + 0.0, xz + ay + 0.0],
        [xy + az + 0.0, 1.0 - (xx + zz), yz - ax + 0.0],
        [xz - ay + 0.0, yz + ax + 0.0, 1.0 - (xx + yy)],
    ])


def _unit3(v0: float, v1: float, v2: float) -> tuple[float, float, float, float] | None:
    """``unit_rows`` of one 3-vector (unit vector and norm) in the plain range; a zero
    vector gives zeros and norm 0; None where the general code is needed."""
    sq = v0 * v0 + v1 * v1 + v2 * v2
    if sq == 0.0 and v0 == 0.0 and v1 == 0.0 and v2 == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    if not _SAFE_MIN <= sq <= _SAFE_MAX:
        return None
    n = math.sqrt(sq)
    return v0 / n, v1 / n, v2 / n, n




def single_axis_angle(R: Any, atol: float, validate: bool
                      ) -> tuple[list[float], float] | None:
    """rot3d.axis_angle._axis_angle_from_matrix for one matrix, on Python floats."""
    r = single_rotation(R, atol, validate)
    if r is None:
        return None
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = r
    skew = (r21 - r12, r02 - r20, r10 - r01)
    unit = _unit3(*skew)
    if unit is None:
        return None
    axis, skew_norm = list(unit[:3]), unit[3]
    cos_angle = 0.5 * (r00 + r11 + r22 - 1.0)
    angle = float(np.arctan2(0.5 * skew_norm, cos_angle))
    if skew_norm == 0:
        axis = [0.0, 0.0, 1.0]
    if cos_angle < 0:
        sym = [[0.5 * (r[3 * i + j] + r[3 * j + i]) for j in range(3)] for i in range(3)]
        diagonal = [sym[0][0], sym[1][1], sym[2][2]]
        k = max(range(3), key=lambda i: (diagonal[i], -i))  # the first largest
        col = [sym[0][k], sym[1][k], sym[2][k]]
        col[k] = col[k] - cos_angle
        unit = _unit3(*col)
        if unit is None:
            return None
        col = list(unit[:3])
        if col[0] * skew[0] + col[1] * skew[1] + col[2] * skew[2] < 0:
            col = [-c for c in col]
        axis = col
    if angle == math.pi:
        axis = _single_canonical_axis(axis)
    return axis, angle
