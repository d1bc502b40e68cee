r"""Bivectors: the Lie algebra so(n) of antisymmetric matrices, its exponential and
logarithm, and plane rotations in any dimension.

A bivector of :math:`\mathbb{R}^n` is stored as an ``(n, n)`` antisymmetric matrix ``B``;
the rotation it generates is the matrix exponential ``R = exp(B)`` (acting on column
vectors, ``v' = R @ v``).

Sign convention. The bivector of the oriented plane "from ``a`` towards ``b``" is
:func:`rot3d.wedge`, ``wedge(a, b) = b a^T - a b^T``, chosen so that

- for orthonormal ``a, b``: ``exp(t * wedge(a, b))`` turns ``a`` towards ``b`` by the
  angle ``t`` (``a -> cos(t) a + sin(t) b``), as the rotor of geometric algebra does;
- ``bivector_to_rotation(t * wedge(e_i, e_j)) == plane_rotation(n, i, j, t)``;
- in 3D, ``wedge(a, b) == hat(cross(a, b))``, i.e. ``vee(wedge(a, b)) == cross(a, b)``.

The array of tensor components :math:`(a \wedge b)_{ij} = a_i b_j - a_j b_i` (the
convention of, e.g., the angular momentum tensor :math:`L_{ij} = x_i p_j - x_j p_i`) is
the *negative* of this matrix: :func:`rot3d.hat` puts :math:`+\omega_3` in entry
``(1, 0)``, while the Hodge dual puts :math:`(a \times b)_3` in entry ``(0, 1)``. Used as
a generator, the tensor-component matrix turns ``b`` towards ``a``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rot3d._blocks import blockwise
from rot3d._checks import (
    ANTISYMMETRY_ATOL,
    ORTHOGONALITY_ATOL,
    angles_in_radians,
    as_angles,
    as_antisymmetric_matrices,
    as_float_array,
    as_real_array,
    as_rotation_matrices,
    as_square_matrices,
    check_dimension,
    holds_bool,
    reject_array_subclass,
    safe_norm,
)

__all__ = ["wedge", "bivector_to_rotation", "rotation_to_bivector", "plane_rotation"]

# Below this angle the two-term Taylor polynomials of sin(t)/t and (1 - cos t)/t**2 are
# exact in float64 (the first neglected terms are below 1e-18 relative).
_TAYLOR_MAX = 1e-4

# Eigenvalue windows of the symmetric part C = (R + R^T)/2 (cosines of the plane angles)
# within which the logarithm switches from the "theta/sin(theta)" formula to the polar
# factor of the antisymmetric part (angles near pi); see _log_general.
_SPLIT_WINDOW = (-0.8, -0.2)

# Planes whose sin(angle) is below the window are exact half turns, above it not; inside
# it the cut is placed in the widest gap between the planes' sines.
_HALF_TURN_WINDOW = (3e-16, 3e-14)


#: Above this angle (2**500) the square of a bivector overflows (as axis_angle._HUGE).
_HUGE = 2.0**500


def wedge(a: Any, b: Any) -> np.ndarray:
    """The bivector ``a ^ b`` as an antisymmetric matrix, ``b a^T - a b^T``.

    Parameters
    ----------
    a, b : array_like, shape (..., n)
        Vectors of the same dimension ``n``; leading axes broadcast.

    Returns
    -------
    numpy.ndarray, shape (..., n, n)
        ``B[..., i, j] = b_i a_j - a_i b_j``. Its size (Frobenius norm divided by
        ``sqrt(2)``) is the area ``|a| |b| sin(angle(a, b))`` of the parallelogram on
        ``a`` and ``b``; for orthonormal ``a, b``, ``exp(t B)`` rotates by ``t`` in
        their plane, turning ``a`` towards ``b``. In 3D, ``B == hat(cross(a, b))``.
        See the module docstring for the opposite, tensor-component, sign convention.

    Raises
    ------
    ValueError
        If ``a`` and ``b`` are not vectors of the same dimension, or contain NaN/inf.
    """
    va = as_float_array(a, "a")
    vb = as_float_array(b, "b")
    if va.ndim == 0 or vb.ndim == 0 or va.shape[-1] != vb.shape[-1]:
        raise ValueError(
            "a and b must be vectors of the same dimension, shapes (..., n); got shapes "
            f"{va.shape} and {vb.shape}"
        )
    try:
        np.broadcast_shapes(va.shape, vb.shape)
    except ValueError:
        raise ValueError(
            f"the leading axes of a {va.shape} and b {vb.shape} do not broadcast"
        ) from None
    with np.errstate(over="ignore", invalid="ignore"):
        B = vb[..., :, None] * va[..., None, :] - va[..., :, None] * vb[..., None, :]
    if np.all(np.isfinite(B)):
        return B
    # A product overflowed: evaluate on a and b scaled by powers of two, then scale back.
    ea = np.frexp(np.max(np.abs(va), axis=-1))[1][..., None]
    eb = np.frexp(np.max(np.abs(vb), axis=-1))[1][..., None]
    sa, sb = np.ldexp(va, -ea), np.ldexp(vb, -eb)
    W = sb[..., :, None] * sa[..., None, :] - sa[..., :, None] * sb[..., None, :]
    with np.errstate(over="ignore"):
        B = np.ldexp(W, (ea + eb)[..., None])
    if not np.all(np.isfinite(B)):
        raise ValueError(
            "a ^ b overflows: the products of the components of a and b exceed the "
            "float64 range (about 1.8e308)"
        )
    return B


def plane_rotation(
    n: int, i: int, j: int, angle: Any, *, degrees: bool = False
) -> np.ndarray:
    """Rotation by ``angle`` in the coordinate plane of ``e_i`` and ``e_j`` of R^n.

    The rotation turns ``e_i`` towards ``e_j``: ``R e_i = cos(angle) e_i +
    sin(angle) e_j`` and ``R e_j = -sin(angle) e_i + cos(angle) e_j``; every other basis
    vector is fixed. It equals ``bivector_to_rotation(angle * wedge(e_i, e_j))``, and
    ``plane_rotation(3, 0, 1, t)`` is :func:`rot3d.rotation_matrix_z` of ``t`` (likewise
    ``(1, 2)`` is about x and ``(2, 0)`` about y).

    Parameters
    ----------
    n : int
        Dimension, at least 2.
    i, j : int
        Distinct indices in ``range(n)``.
    angle : array_like
        Angles in radians, any shape.
    degrees : bool, optional
        Keyword only. Angles in degrees instead of radians (default ``False``).

    Returns
    -------
    numpy.ndarray, shape angle.shape + (n, n)

    Raises
    ------
    ValueError
        If ``n < 2``, an index is out of range, ``i == j``, or an angle is not finite.
    TypeError
        If ``n``, ``i`` or ``j`` is not an integer.
    """
    n = check_dimension(n, "n", minimum=2)
    i = check_dimension(i, "i", minimum=0)
    j = check_dimension(j, "j", minimum=0)
    if i >= n or j >= n:
        raise ValueError(f"plane indices must satisfy 0 <= i, j < n = {n}, got i={i}, j={j}")
    if i == j:
        raise ValueError(f"plane indices must differ, got i = j = {i}")
    theta = as_angles(angles_in_radians(angle, "angle", degrees), "angle")
    c, s = np.cos(theta), np.sin(theta)
    R = np.broadcast_to(np.eye(n), theta.shape + (n, n)).copy()
    R[..., i, i] = c
    R[..., j, j] = c
    R[..., j, i] = s
    R[..., i, j] = -s
    return R


def _exp_so3(B: np.ndarray) -> np.ndarray:
    """Rodrigues' formula ``I + a B + b B^2`` for exactly antisymmetric 3x3 ``B``."""
    w = np.stack([B[..., 2, 1], B[..., 0, 2], B[..., 1, 0]], axis=-1)
    t = safe_norm(w)
    huge = t > _HUGE
    if np.any(huge):
        # B^2 overflows: exp(B) = I + sin(t) N + (1 - cos t) N^2 with N = B / t.
        ordinary = _exp_so3(np.where(huge[..., None, None], 0.0, B))
        N = B / np.where(huge, t, 1.0)[..., None, None]
        half = np.sin(0.5 * t)
        R = (np.eye(3) + np.sin(t)[..., None, None] * N
             + (2.0 * half * half)[..., None, None] * np.matmul(N, N))
        return np.where(huge[..., None, None], R, ordinary)
    small = t < _TAYLOR_MAX
    t2 = t * t
    safe = np.where(small, 1.0, t)
    half = np.sin(0.5 * safe) / safe
    a = np.where(small, 1.0 - t2 / 6.0, np.sin(safe) / safe)  # sin(t) / t
    b = np.where(small, 0.5 - t2 / 24.0, 2.0 * half * half)  # (1 - cos t) / t^2
    B2 = np.matmul(B, B)
    return np.eye(3) + a[..., None, None] * B + b[..., None, None] * B2


def _exp_general(B: np.ndarray) -> np.ndarray:
    """``exp(B)`` from the eigendecomposition of the Hermitian matrix ``iB``.

    ``iB = V diag(lam) V^H`` with real ``lam`` and unitary ``V`` (LAPACK ``heevd``, which
    is backward stable), so ``exp(B) = exp(-i iB) = V diag(exp(-i lam)) V^H``: a unitary
    similarity of unit-modulus numbers, orthogonal to rounding whatever the
    eigenvalue multiplicities. It is assembled as ``I + V diag(exp(-i lam) - 1) V^H``
    with ``exp(-i lam) - 1 = -2 sin^2(lam/2) - i sin(lam)``, so that ``exp(B) - I`` is
    accurate relative to ``B`` for tiny bivectors.
    """
    lam, V = np.linalg.eigh(1j * B)
    half = np.sin(0.5 * lam)
    phases_minus_one = -2.0 * half * half - 1j * np.sin(lam)
    E = np.matmul(V * phases_minus_one[..., None, :], np.conj(np.swapaxes(V, -1, -2)))
    return np.eye(B.shape[-1]) + E.real


def bivector_to_rotation(B: Any, atol: float = ANTISYMMETRY_ATOL) -> np.ndarray:
    """The exponential map so(n) -> SO(n): the rotation ``exp(B)`` generated by bivectors.

    For ``n == 3`` Rodrigues' formula ``exp(B) = I + (sin t / t) B + ((1 - cos t) / t^2)
    B^2`` (``t`` the rotation angle, Taylor polynomials for tiny ``t``); for other ``n``
    the eigendecomposition of the Hermitian matrix ``iB``. Both are accurate to a few
    units of rounding and return matrices orthogonal to rounding.

    Parameters
    ----------
    B : array_like, shape (..., n, n)
        Antisymmetric matrices (``n >= 1``), for example ``t * wedge(a, b)``.
    atol : float, optional
        Antisymmetry tolerance, relative to the size of ``B``: each matrix must satisfy
        ``max |B + B^T| <= atol * max(1, max |B|)``. The antisymmetric part
        ``(B - B^T) / 2`` is exponentiated.

    Returns
    -------
    numpy.ndarray, shape (..., n, n)
        Rotation matrices.

    Raises
    ------
    ValueError
        For a non-square or empty shape, NaN/inf, or a matrix that is not antisymmetric.
    """
    reject_array_subclass(B, "B")
    arr = np.asarray(B)
    if arr.dtype.kind == "b" or holds_bool(B, arr):
        as_real_array(B, "B")  # raises the TypeError for bool arrays and lists of bools
    if arr.ndim < 2 or arr.shape[-1] != arr.shape[-2] or arr.dtype.kind not in "biuf":
        return _bivector_exp(arr, atol)  # raises the error of the simple path
    n = arr.shape[-1]
    # Block by block: B^2 (or the eigendecomposition) is a few times the output.
    return blockwise(lambda b: _bivector_exp(b, atol), [arr], [(n, n)], [(n, n)])


def _bivector_exp(B: Any, atol: Any) -> np.ndarray:
    A = as_antisymmetric_matrices(B, "B", atol)
    n = A.shape[-1]
    if n == 1:
        return np.ones_like(A)
    if n == 3:
        return _exp_so3(A)
    return _exp_general(A)


def _theta_over_sin(c: np.ndarray) -> np.ndarray:
    """``arccos(c) / sqrt(1 - c^2)`` for cosines ``c`` in (-1, 1], continuous at c = 1."""
    d = 1.0 - c  # exact near c = 1 (Sterbenz)
    small = d < 1e-8
    safe = np.where(small, 0.5, c)
    direct = np.arccos(safe) / np.sqrt((1.0 - safe) * (1.0 + safe))
    return np.where(small, 1.0 + d / 3.0, direct)


def _split_index(c: np.ndarray) -> np.ndarray:
    """Number ``k`` (even) of ascending cosines ``c`` to treat as near half turns.

    The cosines of the plane angles appear in equal pairs (plus +1 for fixed axes); the
    split falls between two pairs, in the widest gap inside ``_SPLIT_WINDOW``, so that
    no cluster of nearly equal angles is cut in two.
    """
    n = c.shape[-1]
    ks = np.arange(0, n + 1, 2)
    below = np.take(c, np.clip(ks - 1, 0, n - 1), axis=-1)  # c[k - 1]
    above = np.take(c, np.clip(ks, 0, n - 1), axis=-1)  # c[k]
    below = np.where(ks == 0, -1.6, below)
    above = np.where(ks == n, 1.6, above)
    lo, hi = _SPLIT_WINDOW
    valid = ((ks == 0) | (below <= hi)) & ((ks == n) | (above >= lo))
    gap = np.where(valid, above - below, -np.inf)
    k = ks[np.argmax(gap, axis=-1)]
    # Fallback (not reached in exact arithmetic): split by the pair means.
    pair_means = 0.5 * (c[..., 0 : n - 1 : 2] + c[..., 1:n:2])
    k_means = 2 * np.sum(pair_means < 0.5 * (lo + hi), axis=-1)
    return np.where(np.any(valid, axis=-1), k, k_means)


def _half_turn_pairs(sigma: np.ndarray) -> np.ndarray:
    """Which pairs of descending singular values ``(m, k)`` (sines of angles near pi) to
    treat as exact half turns, shape ``(m, k // 2)``.

    The threshold sits in the widest gap (on a log scale) between the pair means inside
    ``_HALF_TURN_WINDOW``, so that planes with equal angles are never split between
    the two treatments.
    """
    means = 0.5 * (sigma[..., 0::2] + sigma[..., 1::2])
    lo, hi = np.log10(_HALF_TURN_WINDOW)
    with np.errstate(divide="ignore"):
        x = np.clip(np.log10(means), lo, hi)
    m = x.shape[0]
    points = np.sort(np.concatenate([np.full((m, 1), lo), x, np.full((m, 1), hi)], axis=-1))
    gaps = np.diff(points, axis=-1)
    j = np.argmax(gaps, axis=-1)[:, None]
    cut = 0.5 * (np.take_along_axis(points, j, -1) + np.take_along_axis(points, j + 1, -1))
    return x < cut


def _complex_structure(X: np.ndarray) -> np.ndarray:
    """Polar factor of nonsingular antisymmetric ``(m, k, k)`` matrices: the complex
    structure ``J`` (``J^T = -J``, ``J^2 = -I``) with ``X = J |X|``.

    Scaled Newton iteration ``X <- (mu X - (mu X)^{-1}) / 2`` (the polar Newton step,
    since ``X^{-T} = -X^{-1}``), kept exactly antisymmetric. Every iterate is a rational
    function of the starting matrix, so the limit commutes with it to rounding.
    """
    for _ in range(40):
        X_inv = np.linalg.inv(X)
        mu = np.sqrt(
            np.linalg.norm(X_inv, axis=(-2, -1)) / np.linalg.norm(X, axis=(-2, -1))
        )[:, None, None]
        X_new = 0.5 * (mu * X - X_inv / mu)
        X_new = 0.5 * (X_new - np.swapaxes(X_new, -1, -2))
        change = np.max(np.abs(X_new - X))
        X = X_new
        if change <= 1e-8:  # quadratic convergence: one more step reaches rounding
            X_inv = np.linalg.inv(X)
            X = 0.5 * (X - X_inv)
            return 0.5 * (X - np.swapaxes(X, -1, -2))
    return X


def _log_near_half_turn(M: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Logarithm on the span of the planes whose angles are near pi, in the basis where
    ``C`` is ``diag(c)``; ``M`` is the ``(m, k, k)`` antisymmetric block of ``S``.

    ``M = J |M|`` with ``J`` the orientation (a complex structure) and ``|M|`` the
    matrix of the sines; the logarithm is ``J Theta`` with ``Theta = atan2(|M|, C)``.
    """
    k = M.shape[-1]
    index = np.arange(k)
    _, sigma, Vt = np.linalg.svd(M)
    V = np.swapaxes(Vt, -1, -2)
    half = np.repeat(_half_turn_pairs(sigma), 2, axis=-1)
    X = M
    if np.any(half):
        # Exact half turns carry no orientation: on their span, replace M by the
        # complex structure that pairs the singular vectors (a, b) as J a = b, J b = -a.
        V_half = np.where(half[:, None, :], V, 0.0)
        keep = np.eye(k) - V_half @ np.swapaxes(V_half, -1, -2)
        J_half = V_half[..., index ^ 1] * np.where(index % 2 == 0, 1.0, -1.0)
        J_half = J_half @ np.swapaxes(V_half, -1, -2)
        X = keep @ M @ keep + J_half
        X = 0.5 * (X - np.swapaxes(X, -1, -2))
    J = _complex_structure(X)
    sines = np.swapaxes(J, -1, -2) @ M  # |M| = J^T M
    sines = 0.5 * (sines + np.swapaxes(sines, -1, -2))
    p, W = np.linalg.eigh(sines)
    cos_j = np.einsum("...ij,...i,...ij->...j", W, c, W)  # Rayleigh quotients of C
    theta = np.arctan2(np.maximum(p, 0.0), cos_j)
    return J @ np.einsum("...ij,...j,...kj->...ik", W, theta, W)


def _log_general(R: np.ndarray) -> np.ndarray:
    """Principal logarithm of ``(..., n, n)`` rotations, ``n >= 2`` (a real Schur method).

    ``C = (R + R^T)/2`` and ``S = (R - R^T)/2`` commute; in an eigenbasis ``Q`` of ``C``
    (eigenvalues ``cos(theta)``, each plane twice) the logarithm is found in two parts:

    - planes with angles up to about 2 pi / 3: ``log R = g(C) S`` with ``g(c) =
      arccos(c) / sqrt(1 - c^2)`` (that is, ``theta / sin(theta)``), a smooth bounded
      function of the symmetric matrix ``C``, so this part is accurate for any
      clustering of the angles, including the tiny angles where ``S`` carries all the
      information;
    - planes near a half turn, where ``sin(theta) -> 0`` makes ``g`` blow up: the SVD
      ``S_N = U diag(sin theta) V^T`` of ``S`` restricted to those planes gives the
      orientation ``U V^T`` (the polar factor, a complex structure) and the angles
      ``atan2(sin theta, cos theta)``, so ``log = U diag(theta) V^T``. Planes whose
      sine is at rounding level are exact half turns, whose orientation is arbitrary:
      they are paired up in the basis ``V``.
    """
    n = R.shape[-1]
    batch = R.shape[:-2]
    Rt = np.swapaxes(R, -1, -2)
    C = 0.5 * (R + Rt)
    S = 0.5 * (R - Rt)
    c, Q = np.linalg.eigh(C)  # ascending: the planes nearest a half turn come first
    c = np.clip(c, -1.0, 1.0)
    Qt = np.swapaxes(Q, -1, -2)
    S_q = Qt @ S @ Q  # S in the eigenbasis of C (block diagonal by angle clusters)
    S_q = 0.5 * (S_q - np.swapaxes(S_q, -1, -2))

    k = _split_index(c)
    far = np.arange(n) >= k[..., None]
    g = np.where(far, _theta_over_sin(np.where(far, c, 1.0)), 0.0)
    both_far = far[..., :, None] & far[..., None, :]
    L = np.where(both_far, 0.5 * (g[..., :, None] + g[..., None, :]) * S_q, 0.0)

    L = L.reshape((-1, n, n))
    S_flat = S_q.reshape((-1, n, n))
    c_flat = c.reshape((-1, n))
    k_flat = k.reshape(-1)
    for size in np.unique(k_flat[k_flat > 0]):
        rows = np.nonzero(k_flat == size)[0]
        block = S_flat[rows, :size, :size]
        L[rows, :size, :size] = _log_near_half_turn(block, c_flat[rows, :size])
    L = L.reshape(batch + (n, n))

    log = Q @ L @ Qt
    return 0.5 * (log - np.swapaxes(log, -1, -2))


def rotation_to_bivector(R: Any, atol: float = ORTHOGONALITY_ATOL) -> np.ndarray:
    """The principal logarithm SO(n) -> so(n): the bivector ``B`` with ``exp(B) = R``
    whose plane angles lie in ``[0, pi]``.

    For ``n == 3`` this is ``hat(matrix_to_rotvec(R))``; for other ``n`` a real Schur
    decomposition built from the symmetric and antisymmetric parts of ``R`` (accurate
    near the identity and near half turns, and for repeated angles such as isoclinic
    rotations in 4D).

    At an angle of exactly ``pi`` the logarithm is not unique: a half turn in a plane is
    generated by ``pi * J`` and by ``-pi * J``, and when several planes turn by ``pi``
    (for example ``R = -I`` in 4D) by ``pi`` times any complex structure of their span.
    One of them is returned; ``bivector_to_rotation`` of it is ``R`` in every case.

    Parameters
    ----------
    R : array_like, shape (..., n, n)
        Rotation matrices of SO(n) (``n >= 1``), checked for ``R^T R = I`` and
        ``det R = +1`` within ``atol``.
    atol : float, optional
        Tolerance of the rotation-matrix check.

    Returns
    -------
    numpy.ndarray, shape (..., n, n)
        Antisymmetric matrices ``B`` with ``bivector_to_rotation(B) == R``.

    Raises
    ------
    ValueError
        For a wrong shape, NaN/inf, a non-orthogonal matrix or a reflection.
    """
    shaped = as_square_matrices(R, "R")
    n = shaped.shape[-1]
    mats = as_rotation_matrices(shaped, "R", atol=atol, dim=n)
    if n == 1:
        return np.zeros_like(mats)
    if n == 3:
        from rot3d.axis_angle import hat, matrix_to_rotvec

        return hat(matrix_to_rotvec(mats, atol=atol))
    if mats.size == 0:
        return np.zeros_like(mats)
    return _log_general(mats)
