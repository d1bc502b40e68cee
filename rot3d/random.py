r"""Random rotations: uniform (Haar) rotations, points on spheres and small rotations.

Every sampler takes ``size`` (``None`` for a single draw, an int or a tuple, as in
NumPy) and ``rng`` (``None``, an int seed or a :class:`numpy.random.Generator`, SPEC 7);
results have shape ``size + (...)``.

The rotation angle ``t`` of a Haar-random rotation of SO(3) has density
:math:`(1 - \cos t)/\pi` on :math:`[0, \pi]`, with CDF :math:`(t - \sin t)/\pi`: small
angles are rare, because the rotations by angle ``t`` form a sphere of radius ``t`` in
the ball of rotation vectors but the Haar volume element there is
:math:`2 (1 - \cos t)/t^2` times the Euclidean one.
"""

from __future__ import annotations

import math
from math import prod
from typing import Any

import numpy as np

from rot3d import _kernels
from rot3d._blocks import BLOCK_ROWS, map_rows, scratch
from rot3d._checks import (
    as_generator,
    as_size,
    check_dimension,
    check_flag,
    reject_array_subclass,
    safe_norm,
)
from rot3d.quaternion import quaternion_canonical, quaternion_to_matrix, single_to_matrix

__all__ = [
    "random_unit_vectors",
    "random_quaternions",
    "random_rotation_matrices",
    "random_rotations_nd",
    "random_small_quaternions",
]

_SMALL_QUATERNION_METHODS = ("haar", "ball")

# Below this angle t - sin t is summed as its Taylor series (no cancellation).
_SERIES_MAX = 1.0
_FACTORIALS = np.cumprod(np.concatenate([[1.0], np.arange(1.0, 22.0)]))  # 0! .. 21!


def _nonzero_gaussian_rows(shape: tuple[int, ...], rng: np.random.Generator
                           ) -> tuple[np.ndarray, np.ndarray]:
    """Standard normal vectors of shape ``shape`` (last axis the dimension), none of them
    zero, and their norms."""
    x = rng.standard_normal(shape)
    norm = safe_norm(x)
    zero = norm == 0
    while np.any(zero):  # a measure-zero event: redraw the zero vectors
        x[zero] = rng.standard_normal((int(np.count_nonzero(zero)), shape[-1]))
        norm = safe_norm(x)
        zero = norm == 0
    return x, norm


def _unit_gaussian_rows(shape: tuple[int, ...], rng: np.random.Generator) -> np.ndarray:
    """Normalised standard normal vectors of shape ``shape`` (last axis the dimension)."""
    x, norm = _nonzero_gaussian_rows(shape, rng)
    return x / norm[..., None]


def random_unit_vectors(dim: int, size: Any = None, rng: Any = None) -> np.ndarray:
    """Points drawn uniformly from the unit sphere :math:`S^{dim-1}` of R^dim.

    Normalised vectors of independent standard normal coordinates: their density depends
    only on the length, so their directions are uniform (Muller 1959, Marsaglia 1972).

    Parameters
    ----------
    dim : int
        Dimension of the ambient space (at least 1; ``dim == 1`` gives random signs).
    size : None, int or tuple of ints, optional
        Batch shape.
    rng : None, int or numpy.random.Generator, optional
        Source of randomness.

    Returns
    -------
    numpy.ndarray, shape size + (dim,)
        Unit vectors.

    Raises
    ------
    ValueError
        If ``dim < 1`` or ``size`` has a negative entry.
    TypeError
        For a non-integer ``dim`` or ``size`` or an unusable ``rng``.
    """
    dim = check_dimension(dim, "dim", minimum=1)
    shape = as_size(size)
    gen = as_generator(rng)
    return _unit_gaussian_rows(shape + (dim,), gen)


def _canonical_sign(q: np.ndarray) -> np.ndarray:
    """``w >= 0``; for ``w == 0`` the first non-zero of ``x, y, z`` positive."""
    return quaternion_canonical(q)


#: Up to this many quaternions are drawn one by one (cheaper than the block code:
#: measured 2 draws in 8 us against 28 us).
_LOOP_ROWS = 4

_HALF_PI = 0.5 * np.pi
_QUARTER_PI = 0.25 * np.pi


def _hopf_block(out: np.ndarray, ub: np.ndarray) -> None:
    """Block kernel of :func:`_hopf_quaternions`: the ``(m, 3)`` draws ``ub`` to the
    ``(m, 4)`` ``out``."""
    m = out.shape[0]
    rows = scratch(13, m)
    q, f, t, t2, u = rows[0:4], rows[4:6], rows[6:8], rows[8:10], rows[10:13]
    np.copyto(u, ub.T)
    u1, u2, u3 = u
    # Row 0 of f, t and t2 is for the (w, z) circle, row 1 for the (x, y) circle.
    np.sqrt(u1, out=f[0])
    np.subtract(1.0, u1, out=f[1])  # exact: u1 is a multiple of 2**-53 in [0, 1)
    np.sqrt(f[1], out=f[1])  # the radii
    np.multiply(u3, _HALF_PI, out=t[0])
    np.subtract(t[0], _QUARTER_PI, out=t[0])  # b / 2, b in [-pi/2, pi/2)
    np.multiply(u2, np.pi, out=t[1])
    np.subtract(t[1], _HALF_PI, out=t[1])  # a / 2, a in [-pi, pi)
    np.tan(t, out=t)
    # r (cos, sin) = f (1 - t^2, 2 t) with f = r / (1 + t^2), for both circles at once
    np.multiply(t, t, out=t2)
    np.add(t2, 1.0, out=q[0:2])
    np.divide(f, q[0:2], out=f)
    np.subtract(1.0, t2, out=t2)
    np.add(t, t, out=t)
    np.multiply(f, t2, out=q[0:2])  # w, x
    np.multiply(f[1], t[1], out=q[2])  # y
    np.multiply(f[0], t[0], out=q[3])  # z
    _kernels.product_into(q.T, _kernels._IDENTITY_4, out)  # exact for finite rows


def _hopf_quaternions(size: tuple[int, ...], rng: np.random.Generator) -> np.ndarray:
    """Uniform unit quaternions on the hemisphere ``w >= 0`` (Shoemake 1992).

    With ``u1, u2, u3`` uniform on ``[0, 1)``,
    ``q = (sqrt(u1) cos b, sqrt(1 - u1) cos a, sqrt(1 - u1) sin a, sqrt(u1) sin b)``
    for ``a = 2 pi u2 - pi`` and ``b = pi u3 - pi / 2``: ``|z1|^2 = w^2 + z^2`` of a uniform
    point of the 3-sphere is uniform on ``[0, 1]`` and its two phases are uniform and
    independent (chapter 8 derives this). Restricting ``b`` to a half turn gives
    ``w >= 0`` directly. Sines and cosines come from the tangent of the half angle,
    because NumPy's ``tan`` is vectorised and its ``sin`` and ``cos`` are not; three
    uniform draws also cost less than four Gaussian ones."""
    n = prod(size)
    if n == 1:  # one quaternion: the same operations on Python floats
        return _hopf_quaternion(rng).reshape(size + (4,))
    if 1 < n <= _LOOP_ROWS:  # a few: the same, row by row (the draws in the same order)
        return np.array([_hopf_quaternion(rng) for _ in range(n)]).reshape(size + (4,))
    # Three draws per row, so that the first k quaternions of a batch do not depend on
    # its size (as for NumPy's own samplers).
    q = map_rows(_hopf_block, [rng.random((prod(size), 3))], [(3,)], (4,))
    # w is exactly 0 only if u1 or the cosine is (probability about 2**-53 per draw):
    # then the first non-zero of x, y, z decides the sign, as quaternion_canonical.
    at_zero = q[..., 0] == 0
    if at_zero.any():
        q[at_zero] = _canonical_sign(q[at_zero])
    return q.reshape(size + (4,))


def _hopf_quaternion(rng: np.random.Generator) -> np.ndarray:
    """:func:`_hopf_block` on Python floats for one quaternion (the draws and the bits
    of a batch of one)."""
    u1, u2, u3 = rng.random(3).tolist()  # the draws of a batch of one
    ta, tb = np.tan([u2 * np.pi - _HALF_PI, u3 * _HALF_PI - _QUARTER_PI]).tolist()
    pairs = []
    for radius, tangent in ((math.sqrt(u1), tb), (math.sqrt(1.0 - u1), ta)):
        sq = tangent * tangent
        f = radius / (1.0 + sq)
        pairs.append((f * (1.0 - sq), f * (tangent + tangent)))
    (w, z), (x, y) = pairs
    if w == 0:  # see _hopf_quaternions
        return _canonical_sign(np.array([w, x, y, z]))
    return np.array([w, x, y, z])


def random_quaternions(size: Any = None, rng: Any = None) -> np.ndarray:
    """Haar-uniform random rotations as unit quaternions.

    A uniform point of the 3-sphere is a Haar-random element of SU(2), and its image in
    SO(3) is Haar-random too. The points are drawn by Shoemake's method (three uniform
    draws each, in the Hopf coordinates of the sphere), directly on the hemisphere of the
    canonical sign ``w >= 0``, which does not change the rotation.

    Parameters
    ----------
    size : None, int or tuple of ints, optional
        Batch shape.
    rng : None, int or numpy.random.Generator, optional
        Source of randomness.

    Returns
    -------
    numpy.ndarray, shape size + (4,)
        Canonical unit quaternions ``[w, x, y, z]``.
    """
    return _hopf_quaternions(as_size(size), as_generator(rng))


def random_rotation_matrices(size: Any = None, rng: Any = None) -> np.ndarray:
    """Haar-uniform random 3D rotation matrices.

    The matrices of :func:`rot3d.random_quaternions`; the same draws for the same ``rng``.

    Returns
    -------
    numpy.ndarray, shape size + (3, 3)
    """
    shape, gen = as_size(size), as_generator(rng)
    n = prod(shape)
    if 1 <= n <= _LOOP_ROWS:  # one by one, the matrices of single quaternions
        return np.array([_single_matrix(_hopf_quaternion(gen)) for _ in range(n)]
                        ).reshape(shape + (3, 3))
    return quaternion_to_matrix(_hopf_quaternions(shape, gen))


def _single_matrix(q: np.ndarray) -> np.ndarray:
    """The matrix of one unit quaternion (the bits of a row of a batch)."""
    R = single_to_matrix(q)
    return quaternion_to_matrix(q) if R is None else R


def random_rotations_nd(n: int, size: Any = None, rng: Any = None) -> np.ndarray:
    """Haar-uniform random rotations of SO(n).

    The QR factorisation ``Z = Q R`` of a matrix of independent standard normals gives an
    orthogonal ``Q``, but not a Haar-distributed one unless the signs are fixed so that
    the diagonal of ``R`` is positive: ``Q <- Q diag(sign(diag R))`` (F. Mezzadri, "How to
    generate random matrices from the classical compact groups", Notices of the AMS
    54(5), 2007). That ``Q`` is Haar on O(n). Multiplying its first column by ``det Q``
    maps it to SO(n) and keeps the measure uniform: the map commutes with left
    multiplication by any rotation ``g`` (``det(gQ) = det Q``), so the image is a
    left-invariant probability measure on SO(n), which is unique: the Haar measure.

    Parameters
    ----------
    n : int
        Dimension, at least 1.
    size : None, int or tuple of ints, optional
        Batch shape.
    rng : None, int or numpy.random.Generator, optional
        Source of randomness.

    Returns
    -------
    numpy.ndarray, shape size + (n, n)
        Rotation matrices (orthogonal, determinant +1).
    """
    n = check_dimension(n, "n", minimum=1)
    shape = as_size(size)
    gen = as_generator(rng)
    count = prod(shape)
    rows = max(1, BLOCK_ROWS * 9 // (n * n))
    if count <= 2 * rows:
        return _haar_orthogonal(gen.standard_normal(shape + (n, n)), shape)
    # Block by block (the draws in the same order, so the same matrices): the QR
    # factors and the sign corrections are several arrays of the batch size.
    out = np.empty((count, n, n))
    for start in range(0, count, rows):
        stop = min(start + rows, count)
        out[start:stop] = _haar_orthogonal(gen.standard_normal((stop - start, n, n)),
                                           (stop - start,))
    return out.reshape(shape + (n, n))


def _haar_orthogonal(Z: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """The Haar rotations of :func:`random_rotations_nd` from the normal draws ``Z``."""
    Q, R = np.linalg.qr(Z)
    signs = np.sign(np.diagonal(R, axis1=-2, axis2=-1))
    signs = np.where(signs == 0, 1.0, signs)  # a zero pivot has probability zero
    Q = Q * signs[..., None, :]
    det = np.linalg.det(Q) if Q.size else np.ones(shape)
    Q[..., :, 0] *= np.sign(det)[..., None]
    return Q


def _check_max_angle(max_angle: Any, degrees: bool = False) -> float:
    """``max_angle`` in radians, checked to be a real number in [0, pi] ([0, 180] deg)."""
    if isinstance(max_angle, (bool, np.bool_)):
        raise TypeError("max_angle must be a real number, not a bool")
    reject_array_subclass(max_angle, "max_angle")
    if isinstance(max_angle, np.ndarray) and max_angle.ndim == 0:
        max_angle = max_angle[()]  # a 0-d array: its scalar
    if not isinstance(max_angle, (int, float, np.integer, np.floating)):
        raise TypeError(f"max_angle must be a real number, got {type(max_angle).__name__}")
    value = float(max_angle)
    if degrees:
        if not 0.0 <= value <= 180.0:  # also rejects NaN
            raise ValueError(f"max_angle must be in [0, 180] degrees, got {max_angle!r}")
        return min(float(np.deg2rad(value)), np.pi)
    if not 0.0 <= value <= np.pi:  # also rejects NaN
        raise ValueError(f"max_angle must be in [0, pi], got {max_angle!r}")
    return value


def _t_minus_sin_over_cube(t: np.ndarray) -> np.ndarray:
    """``(t - sin t) / t^3`` for ``t`` in ``[0, pi]``, without cancellation near 0."""
    small = t < _SERIES_MAX
    t2 = t * t
    # Taylor series sum_k (-1)^k t^(2k) / (2k + 3)!, Horner form; the first neglected
    # term at t = 1 is 1/21! < 2e-20 (relative 1e-19).
    series = np.zeros_like(t)
    for k in range(8, -1, -1):
        series = series * (-t2) + 1.0 / _FACTORIALS[2 * k + 3]
    safe = np.where(small, 1.0, t)
    return np.where(small, series, (safe - np.sin(safe)) / (safe * safe * safe))


def _haar_small_angles(max_angle: float, u: np.ndarray) -> np.ndarray:
    """Angles ``t`` in ``[0, max_angle]`` with ``(t - sin t) / (e - sin e) = u``.

    Solved for ``s = t / e`` in ``[0, 1]``: ``G(s) = s^3 psi(e s) / psi(e) - u`` with
    ``psi(t) = (t - sin t) / t^3``, so nothing underflows for tiny ``e``. Newton's
    method starts at ``s = u^(1/3)`` (exact as ``e -> 0``), which lies at or to the
    right of the root because ``psi`` decreases; ``G`` is increasing and convex there,
    so the iterates decrease monotonically to the root.
    """
    e = max_angle
    psi_e = float(_t_minus_sin_over_cube(np.array(e)))
    s = np.cbrt(u)
    if u.size > 2 * BLOCK_ROWS:
        return e * _newton_by_blocks(e, psi_e, u.reshape(-1), s.reshape(-1)).reshape(u.shape)
    for _ in range(60):
        t = e * s
        G = s * s * s * _t_minus_sin_over_cube(t) / psi_e - u
        half = np.sin(0.5 * t) / e
        dG = 2.0 * half * half / psi_e  # G'(s) = (1 - cos t) / (e^2 psi(e))
        step = np.where(dG > 0, G / np.where(dG > 0, dG, 1.0), 0.0)
        s_new = np.clip(s - step, 0.0, 1.0)
        converged = np.all(np.abs(s_new - s) <= 4e-16 * np.maximum(s_new, 1e-300))
        s = s_new
        if converged:
            break
    return e * s


def _newton_by_blocks(e: float, psi_e: float, u: np.ndarray, s: np.ndarray) -> np.ndarray:
    """The iteration of :func:`_haar_small_angles` on the flat ``s`` (updated in place),
    each step evaluated block by block; it stops when every row has converged, as the
    whole-array iteration does (so the same bits)."""
    n = s.size
    for _ in range(60):
        converged = True
        for lo in range(0, n, BLOCK_ROWS):
            sb, ub = s[lo:lo + BLOCK_ROWS], u[lo:lo + BLOCK_ROWS]
            t = e * sb
            G = sb * sb * sb * _t_minus_sin_over_cube(t) / psi_e - ub
            half = np.sin(0.5 * t) / e
            dG = 2.0 * half * half / psi_e
            step = np.where(dG > 0, G / np.where(dG > 0, dG, 1.0), 0.0)
            s_new = np.clip(sb - step, 0.0, 1.0)
            converged &= bool(np.all(np.abs(s_new - sb) <= 4e-16 * np.maximum(s_new, 1e-300)))
            sb[...] = s_new
        if converged:
            break
    return s


def random_small_quaternions(
    max_angle: float,
    size: Any = None,
    rng: Any = None,
    *,
    method: str = "haar",
    degrees: bool = False,
) -> np.ndarray:
    """Random rotations by at most ``max_angle``, as canonical unit quaternions.

    The axis is uniform on the sphere and the angle ``t`` in ``[0, max_angle]`` is drawn
    by one of two laws:

    - ``method="haar"`` (default): the Haar measure of SO(3) conditioned on
      ``t <= max_angle``, that is, angle density proportional to ``1 - cos t``, CDF
      ``(t - sin t) / (e - sin e)`` with ``e = max_angle``. These are "uniformly random
      small rotations" in the sense of the group: the law is invariant under
      conjugation, and for ``max_angle = pi`` it is :func:`rot3d.random_quaternions`.
    - ``method="ball"``: rotation vectors uniform in the ball of radius ``max_angle``
      (radius ``e U^(1/3)``), angle density proportional to ``t^2``, CDF ``(t/e)^3``.
      This is the recipe of uniform sampling in the ball of rotation vectors; it agrees
      with ``"haar"`` to leading order for small ``max_angle`` (``1 - cos t ~ t^2/2``),
      but over-weights large angles, and for ``max_angle = pi`` it is **not**
      the uniform distribution on SO(3).

    Parameters
    ----------
    max_angle : float
        Largest rotation angle, in ``[0, pi]`` radians; 0 gives identity rotations.
    size : None, int or tuple of ints, optional
        Batch shape.
    rng : None, int or numpy.random.Generator, optional
        Source of randomness.
    method : {"haar", "ball"}, optional
        Law of the angle (keyword only).

    degrees : bool, optional
        Keyword only. Angles in degrees instead of radians (default ``False``).

    Returns
    -------
    numpy.ndarray, shape size + (4,)
        Unit quaternions ``[cos(t/2), sin(t/2) axis]`` (so ``w >= 0``: canonical).

    Raises
    ------
    ValueError
        If ``max_angle`` is negative, above pi or NaN, or ``method`` is unknown.
    TypeError
        If ``max_angle`` is not a real number, or for bad ``size``/``rng``.
    """
    if not isinstance(method, str) or method not in _SMALL_QUATERNION_METHODS:
        raise ValueError(
            f"method must be one of {_SMALL_QUATERNION_METHODS}, got {method!r}"
        )
    e = _check_max_angle(max_angle, check_flag(degrees, "degrees"))
    shape = as_size(size)
    gen = as_generator(rng)
    count = prod(shape)
    if count > 2 * BLOCK_ROWS:
        # normalised in place, and the quaternions assembled block by block below
        axis, norm = _nonzero_gaussian_rows(shape + (3,), gen)
        np.divide(axis, norm[..., None], out=axis)
        del norm
    else:
        axis = _unit_gaussian_rows(shape + (3,), gen)
    u = gen.random(shape)
    if method == "ball":
        t = e * np.cbrt(u)
    elif e == 0.0:
        t = np.zeros(shape)
    else:
        t = _haar_small_angles(e, u)
    if count > 2 * BLOCK_ROWS:
        out = np.empty((count, 4))
        flat_t, flat_axis = t.reshape(-1), axis.reshape(-1, 3)
        for lo in range(0, count, BLOCK_ROWS):
            rows = slice(lo, lo + BLOCK_ROWS)
            half = 0.5 * flat_t[rows]
            out[rows, 0] = np.cos(half)
            out[rows, 1:] = np.sin(half)[:, None] * flat_axis[rows] + 0.0
        return out.reshape(shape + (4,))
    half = 0.5 * t
    vector = np.sin(half)[..., None] * axis + 0.0  # + 0.0 turns -0.0 into 0.0
    return np.concatenate([np.cos(half)[..., None], vector], axis=-1)
