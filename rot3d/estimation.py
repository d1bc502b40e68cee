"""Rotations estimated from data: the mean of a set of rotations and the rotation (and
translation) that best aligns two sets of vectors or points.

Conventions (those of the whole package): quaternions are scalar-first ``[w, x, y, z]``
and rotations are active, ``v' = R v``. A *set* lies along the second-last axis of its
array: ``n`` quaternions ``(..., n, 4)``, ``n`` rotation matrices ``(..., n, 3, 3)``,
``n`` vectors or points ``(..., n, 3)``, their weights ``(...,  n)``. The leading axes
``...`` are a batch of independent sets, and every function returns one result per set.
Quaternions returned are canonical (``w >= 0``).

- :func:`rotation_mean` averages rotations: the chordal L2 mean (Markley's quaternion
  average, the top eigenvector of ``sum w q q^T``) or the geodesic (Karcher) mean. Both
  are invariant under ``q -> -q`` of any member.
- :func:`rot3d.align_vectors` solves Wahba's problem: the rotation ``R`` minimising
  ``sum w |a - R b|^2``, which maps ``b`` onto ``a``. This is SciPy's convention:
  ``rot3d.align_vectors(a, b)`` and ``scipy.spatial.transform.Rotation.align_vectors(a,
  b)`` return the same rotation (SciPy as a ``Rotation``, scalar-last when asked for a
  quaternion; rot3d as a scalar-first quaternion).
- :func:`rot3d.align_points` is the same problem for points, with a translation and an
  optional scale (Kabsch's algorithm and Umeyama's extension): ``a ~ s R b + t``.

Degenerate data are handled as follows (each function documents the details): an empty
set, negative, non-finite or all-zero weights, mismatched set lengths and NaN raise a
:class:`ValueError` naming the argument; data that determine a rotation only up to a
rotation about one line (one pair of vectors, collinear vectors, two points) give the
shortest-arc rotation, as SciPy does for one pair; data related by a reflection give the
best proper rotation (``det R = +1``), never a reflection.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from rot3d._blocks import BLOCK_ROWS
from rot3d._checks import (
    _SAFE_SQUARED_MAX,
    _SAFE_SQUARED_MIN,
    as_float_array,
    as_real_array,
    as_rotation_matrices,
    check_dimension,
    check_tolerance,
    normalize_rows,
    safe_norm,
    single_unit_vector,
    unit_rows,
)
from rot3d.axis_angle import orthonormal_complement
from rot3d.matrix import nearest_rotation_matrix
from rot3d.quaternion import (
    axis_angle_to_quaternion,
    matrix_to_quaternion,
    quaternion_canonical,
    quaternion_conjugate,
    quaternion_multiply,
    quaternion_to_matrix,
    quaternion_to_rotvec,
    rotvec_to_quaternion,
    single_canonical,
    single_to_matrix,
)

__all__ = ["rotation_mean", "align_vectors", "align_points"]

#: Default stopping tolerance (radians) of the geodesic mean: the iteration stops once
#: its step, the weighted mean of the residual rotation vectors, is at most this long.
GEODESIC_TOL = 1e-12

#: Default iteration cap of the geodesic mean.
GEODESIC_MAX_ITER = 100

# The two largest eigenvalues of sum w q q^T closer than this (relative to the largest)
# make the chordal mean not unique: the eigenvector is then undetermined.
_TIE_RTOL = 1e-12

# A second singular value of B = sum w a b^T below this fraction of the first makes B
# numerically rank one (collinear data): the rotation about the common line is free.
_RANK_RTOL = 1e-12


# ----------------------------------------------------------------------- validation


def _finite(x: Any, name: str) -> np.ndarray:
    """``x`` as a float64 array, rejecting NaN and infinity.

    One pass of NumPy's pairwise sum: it is NaN or infinite if an entry is (or if
    finite entries overflow, which the exact check then tells apart). No temporary
    array, and no BLAS call, whose threads stall on a busy machine."""
    arr = as_real_array(x, name)
    with np.errstate(over="ignore", invalid="ignore"):
        total = np.add.reduce(arr, axis=None)
    if not np.isfinite(total):
        as_float_array(arr, name)  # raises the package's message unless it overflowed
    return arr


def _blocks(n: int) -> list[slice]:
    """Slices of the set axis (-2) of ``(..., n, k)`` arrays, in blocks of at most
    ``BLOCK_ROWS`` rows: the intermediates of a block stay in cache, and each block's
    BLAS product (``(k, m) @ (m, k)`` with ``k <= 4``) is small enough for OpenBLAS to
    run it on one thread (several threads stall on a busy machine)."""
    return [slice(start, min(start + BLOCK_ROWS, n)) for start in range(0, n, BLOCK_ROWS)]


def _set_weights(weights: Any, shape: tuple[int, ...]) -> np.ndarray | None:
    """Weights of sets of shape ``shape = (..., n)``: finite, non-negative, broadcast to
    ``shape``, with a positive sum in every set; ``None`` stays ``None`` (equal
    weights)."""
    if weights is None:
        return None
    w = _finite(weights, "weights")
    try:
        fits = np.broadcast_shapes(w.shape, shape) == shape
    except ValueError:
        fits = False
    if not fits:
        raise ValueError(
            f"weights must have shape (..., n) broadcastable to {shape} (one weight per "
            f"member of each set), got shape {w.shape}"
        )
    if w.size and w.min() < 0:
        raise ValueError(f"weights must be non-negative, got a minimum of {w.min():.3g}")
    w = np.broadcast_to(w, shape)
    if w.size and np.any(np.sum(w, axis=-1) <= 0):
        raise ValueError(
            "weights are all zero in some set: at least one member of every set needs a "
            "positive weight"
        )
    return w


# -------------------------------------------------------------------------- the mean


def rotation_mean(
    q: Any,
    weights: Any = None,
    method: str = "chordal",
    *,
    tol: float = GEODESIC_TOL,
    max_iter: int = GEODESIC_MAX_ITER,
) -> np.ndarray:
    """Weighted mean of a set of rotations, given as quaternions or as matrices.

    ``method="chordal"`` (the default) returns the chordal L2 mean, the rotation ``M``
    minimising ``sum_i w_i ||R_i - M||_F^2``. It is the rotation nearest to the weighted
    mean matrix ``sum w_i R_i / sum w_i`` (its projection onto SO(3)), and, as a
    quaternion, Markley's average: the unit eigenvector of the largest eigenvalue of
    ``sum_i w_i q_i q_i^T / |q_i|^2`` (Markley, Cheng, Crassidis and Oshman 2007), which is
    what is computed. The two agree because ``tr(R(p)^T R(q)) = 4 (p . q)^2 - 1`` for
    unit ``p``, ``q``. This is SciPy's ``Rotation.mean``.

    ``method="geodesic"`` returns the geodesic (Karcher) mean, the rotation ``M``
    minimising ``sum_i w_i angle(M^T R_i)^2``, by the fixed-point iteration
    ``m <- m exp(delta)``, ``delta = sum_i w_i log(m* q_i) / sum_i w_i``, with ``log``
    the rotation vector in ``[0, pi]`` (:func:`rot3d.quaternion_to_rotvec`), started at
    the chordal mean. It stops when ``|delta| <= tol`` in every set. The minimiser is
    unique, and the iteration converges to it, when the rotations lie within a ball of
    radius less than ``pi/2`` (Hartley, Trumpf, Dai and Li 2013). For data spread more
    widely the iteration may stop at one of several local minimisers, or not converge:
    then a ValueError says so.

    Both means are invariant under ``q_i -> -q_i`` and equivariant:
    ``mean(g q_i h) = g mean(q_i) h`` for fixed rotations ``g`` and ``h``. The two differ
    by terms of third order in the spread of the data (for a tight cluster they agree
    closely); for rotations about one axis by angles ``theta_i`` the geodesic mean is the
    arithmetic mean of the angles and the chordal mean the circular mean
    ``atan2(sum w sin(theta), sum w cos(theta))``.

    Parameters
    ----------
    q : array_like, shape (..., n, 4) or (..., n, 3, 3)
        Sets of ``n`` rotations along the second-last axis (the third-last for
        matrices): quaternions ``[w, x, y, z]`` (any non-zero norm; normalised, and
        either sign) or rotation matrices (checked as by
        :func:`rot3d.matrix_to_quaternion`). An array whose last axis has length 4 is
        read as quaternions, one whose last two axes are ``(3, 3)`` as matrices. A
        single set of ``n`` quaternions has shape ``(n, 4)``.
    weights : array_like, shape (..., n), optional
        Non-negative weights, broadcastable to the shape ``(..., n)`` of the sets; each
        set needs a positive total weight. Zero weights drop members. Default: equal
        weights.
    method : {"chordal", "geodesic"}, optional
        The mean to compute.
    tol : float, optional
        Keyword only; geodesic mean only. Stopping tolerance, in radians, on the length
        of the last step (default 1e-12, ``rot3d.estimation.GEODESIC_TOL``).
    max_iter : int, optional
        Keyword only; geodesic mean only. Largest number of iterations (default 100,
        ``rot3d.estimation.GEODESIC_MAX_ITER``).

    Returns
    -------
    numpy.ndarray, shape (..., 4) or (..., 3, 3)
        The mean of every set: a canonical unit quaternion (``w >= 0``) for quaternion
        input, a rotation matrix for matrix input.

    Raises
    ------
    ValueError
        For a wrong shape, an empty set, NaN or infinity, a zero quaternion, a matrix
        that is not a rotation, weights that are negative, non-finite, of a shape that
        does not fit or all zero in a set, an unknown ``method``; if the chordal mean is
        not unique (the two largest eigenvalues of ``sum w q q^T`` are equal to
        rounding: for example two rotations half a turn apart with equal weights); and if
        the geodesic iteration has not converged after ``max_iter`` iterations.
    """
    if method not in ("chordal", "geodesic"):
        raise ValueError(f"method must be 'chordal' or 'geodesic', got {method!r}")
    step_tol = check_tolerance(tol, "tol")
    iterations = check_dimension(max_iter, "max_iter", minimum=1)
    arr = _finite(q, "q")
    matrices = arr.ndim >= 3 and arr.shape[-2:] == (3, 3)
    if not matrices and (arr.ndim < 2 or arr.shape[-1] != 4):
        raise ValueError(
            "q must have shape (..., n, 4) (sets of n quaternions) or (..., n, 3, 3) "
            f"(sets of n rotation matrices), got shape {arr.shape}"
        )
    if matrices:
        quats = matrix_to_quaternion(as_rotation_matrices(arr, "q"), validate=False)
    else:
        quats = arr
    if quats.shape[-2] == 0:
        raise ValueError("q holds empty sets (n = 0): the mean of no rotations is undefined")
    w = _set_weights(weights, quats.shape[:-1])
    mean = _chordal_mean(quats, w)
    if method == "geodesic":
        mean = _geodesic_mean(quats, w, mean, step_tol, iterations)
    return quaternion_to_matrix(mean) if matrices else mean


def _chordal_mean(q: np.ndarray, w: np.ndarray | None) -> np.ndarray:
    """Top eigenvector of ``M = sum w q q^T / |q|^2`` for every set of ``(..., n, 4)``
    (finite ``q``). ``M`` is accumulated block by block: one BLAS product
    ``(4, m) @ (m, 4)`` per block of rows."""
    if q.size == 0:  # an empty batch of sets
        return np.empty(q.shape[:-2] + (4,))
    if q.shape[-2] == 1:  # M = q q^T / |q|^2: its top eigenvector is q / |q| exactly
        return quaternion_canonical(q[..., 0, :])
    M: Any = 0.0
    for rows in _blocks(q.shape[-2]):
        block = q[..., rows, :]
        sq = np.einsum("...i,...i->...", block, block)
        if sq.min() >= _SAFE_SQUARED_MIN and sq.max() <= _SAFE_SQUARED_MAX:
            scale = 1.0 / sq
        else:  # zero (the error), subnormal or huge quaternions: normalise those first
            # (only those, so that the other rows do not depend on the rest of the batch)
            safe = (sq >= _SAFE_SQUARED_MIN) & (sq <= _SAFE_SQUARED_MAX)
            unit = normalize_rows(block, "q", what="quaternion")
            block = np.where(safe[..., None], block, unit)
            scale = np.where(safe, 1.0 / np.where(safe, sq, 1.0), 1.0)
        if w is not None:
            scale *= w[..., rows]
        M = M + np.matmul(block.swapaxes(-1, -2), block * scale[..., None])
    values, vectors = np.linalg.eigh(M)
    top = values[..., -1]
    if (top - values[..., -2] <= _TIE_RTOL * top).any():
        raise ValueError(
            "q: the mean is not unique: the two largest eigenvalues of sum w q q^T are "
            "equal to rounding (the rotations are spread symmetrically, for example two "
            "of equal weight half a turn apart); change the weights or the data"
        )
    return quaternion_canonical(vectors[..., :, -1])


def _geodesic_mean(q: np.ndarray, w: np.ndarray | None, start: np.ndarray, tol: float,
                   max_iter: int) -> np.ndarray:
    """Karcher mean of every set of ``(..., n, 4)``, iterated from ``start``."""
    n = q.shape[-2]
    if w is None:
        share = np.full(q.shape[:-1], 1.0 / n)
    else:
        share = w / np.sum(w, axis=-1, keepdims=True)
    mean = start
    step = np.inf
    # Each set stops at its own first step below tol, so that a set's mean does not
    # depend on the other sets of the batch (one set, one answer).
    active = np.ones(mean.shape[:-1], dtype=bool)
    for _ in range(max_iter):
        residual = quaternion_multiply(quaternion_conjugate(mean)[..., None, :], q)
        rotvecs = quaternion_to_rotvec(residual)  # canonical: the same for q and -q
        # summed in order along the set (a batched matmul may group the sums by batch)
        delta = np.add.reduce(share[..., None] * rotvecs, axis=-2)
        moved = quaternion_multiply(mean, rotvec_to_quaternion(delta))
        mean = np.where(active[..., None], moved, mean)
        lengths = safe_norm(delta)
        step = float(np.max(lengths, where=active, initial=0.0))
        active &= ~(lengths <= tol)
        if not active.any():
            return quaternion_canonical(mean)
    raise ValueError(
        f"q: the geodesic mean did not converge: after {max_iter} iterations the last "
        f"step is {step:.3g} rad > tol={tol:g}. The rotations may be spread too widely for "
        "a unique Karcher mean (it is unique within a ball of radius pi/2); use the "
        "chordal mean, or raise max_iter"
    )


# ------------------------------------------------------------------------ alignment


def _pairs(a: Any, b: Any, weights: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Validated sets ``(..., n, 3)`` of ``a`` and ``b`` (a single vector ``(3,)`` is a
    set of one), broadcast to a common shape, and their weights."""
    arrays = []
    for x, name in ((a, "a"), (b, "b")):
        arr = _finite(x, name)
        if arr.ndim == 1:
            arr = arr[None, :]
        if arr.shape[-1] != 3:
            raise ValueError(
                f"{name} must have shape (..., n, 3) (sets of n vectors), got shape "
                f"{np.shape(x)}"
            )
        arrays.append(arr)
    A, B = arrays
    if A.shape[-2] != B.shape[-2]:
        raise ValueError(
            f"a and b must hold the same number of vectors in each set, got "
            f"{A.shape[-2]} and {B.shape[-2]} (shapes {A.shape} and {B.shape})"
        )
    try:
        shape = np.broadcast_shapes(A.shape, B.shape)
    except ValueError:
        raise ValueError(
            f"the batch shapes of a and b do not broadcast: {A.shape} and {B.shape}"
        ) from None
    if shape[-2] == 0:
        raise ValueError("a and b hold empty sets (n = 0): no rotation can be estimated")
    A = np.broadcast_to(A, shape)
    B = np.broadcast_to(B, shape)
    return A, B, _set_weights(weights, shape[:-1])


def _profile(a: np.ndarray, b: np.ndarray, w: np.ndarray | None,
             a_c: np.ndarray | None = None, b_c: np.ndarray | None = None) -> np.ndarray:
    """``B = sum_i w_i (a_i - a_c)(b_i - b_c)^T`` of every set, shape ``(..., 3, 3)``
    (no centring when ``a_c`` and ``b_c`` are None), block by block."""
    B = np.zeros(a.shape[:-2] + (3, 3))
    for rows in _blocks(a.shape[-2]):
        ab, bb = a[..., rows, :], b[..., rows, :]
        if a_c is not None:
            ab, bb = ab - a_c, bb - b_c
        with np.errstate(over="ignore", invalid="ignore"):  # _best_rotation reports it
            if w is not None:
                bb = bb * w[..., rows, None]
            B += np.matmul(np.swapaxes(ab, -1, -2), bb)
    return B


def _check_finite_profile(B: np.ndarray) -> None:
    if not np.isfinite(B).all():
        raise ValueError(
            "a, b and weights give B = sum w a b^T with entries that overflow float64: "
            "rescale the vectors (their lengths act as weights) or the weights"
        )


def _best_rotation(B: np.ndarray, zero_message: str) -> tuple[np.ndarray, np.ndarray]:
    """The rotation ``R`` maximising ``tr(R^T B)``, as a matrix and a canonical
    quaternion, for every ``(..., 3, 3)`` matrix ``B``: the nearest rotation to ``B``
    (Kabsch's SVD with the determinant correction), or, where ``B`` has rank one, the
    shortest arc from its right to its left singular vector. ``zero_message`` is the
    error for a zero ``B``."""
    _check_finite_profile(B)
    s = np.linalg.svd(B, compute_uv=False)
    if np.any(s[..., 0] == 0):
        raise ValueError(zero_message)
    R = nearest_rotation_matrix(B)
    q = matrix_to_quaternion(R, validate=False)
    rank_one = s[..., 1] <= _RANK_RTOL * s[..., 0]
    if np.any(rank_one):
        U, _, Vt = np.linalg.svd(B[rank_one])
        arc = _shortest_arc(U[..., :, 0], Vt[..., 0, :])
        q[rank_one] = arc
        R[rank_one] = quaternion_to_matrix(arc)
    return R, q


def _one_pair_rotation(B: np.ndarray, a: np.ndarray, b: np.ndarray, zero_message: str
                       ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_best_rotation` for sets of one pair ``a``, ``b`` (``(..., 3)`` each) with
    profiles ``B = w a b^T``: the rank is one, and the singular vectors are the
    directions of ``a`` and ``b``, so the shortest arc from ``b / |b|`` to ``a / |a|``
    is found without an SVD (and from the exact directions)."""
    _check_finite_profile(B)
    if (B == 0).all(axis=(-2, -1)).any():
        raise ValueError(zero_message)
    batch = a.shape[:-1]
    u = unit_rows(a.reshape(-1, 3))[0]
    v = unit_rows(b.reshape(-1, 3))[0]
    q = _shortest_arc(u, v)
    return quaternion_to_matrix(q).reshape(batch + (3, 3)), q.reshape(batch + (4,))


def _single_pair_rotation(a: Any, b: Any
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
    """``(R, q, A, B)`` for one pair of vectors ``a``, ``b`` of shape ``(3,)`` or
    ``(1, 3)``: :func:`_one_pair_rotation` with the operations of
    :func:`_shortest_arc` on Python floats (the bits of a set in a batch), and the pair
    as ``(1, 3)`` arrays; None outside the plain range, for parallel or opposite
    directions and for any other input (the array path then decides)."""
    a, b = (x[0] if type(x) is np.ndarray and x.shape == (1, 3) else x for x in (a, b))
    u, v = single_unit_vector(a), single_unit_vector(b)
    if u is None or v is None:
        return None
    diff = [u[0] - v[0], u[1] - v[1], u[2] - v[2]]
    total = [u[0] + v[0], u[1] + v[1], u[2] + v[2]]
    w = diff if u[0] * v[0] + u[1] * v[1] + u[2] * v[2] >= 0 else total
    # np.cross's operations
    axis = [v[1] * w[2] - v[2] * w[1], v[2] * w[0] - v[0] * w[2], v[0] * w[1] - v[1] * w[0]]
    sq_diff, sq_total = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2] for x in (diff, total))
    if min(sq_diff, sq_total) < _SAFE_SQUARED_MIN:
        return None  # safe_norm rescales there, or the directions are (nearly) parallel
    unit = single_unit_vector(axis)
    if unit is None:
        return None
    half = 0.5 * (2.0 * float(np.arctan2(math.sqrt(sq_diff), math.sqrt(sq_total))))
    c, s = float(np.cos(half)), float(np.sin(half))
    q = single_canonical([c, s * unit[0], s * unit[1], s * unit[2]])
    R = single_to_matrix(q) if q is not None else None
    if q is None or R is None:
        return None
    return R, q, np.array([a], dtype=float), np.array([b], dtype=float)


def _shortest_arc(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Canonical quaternions of the smallest rotations taking unit ``v`` to unit ``u``,
    ``(m, 3)`` each: about ``v x u`` by the angle between them; for ``v = -u`` the half
    turn about the unit vector perpendicular to ``v`` of
    :func:`rot3d.orthonormal_complement`.

    ``v x u`` is evaluated as ``v x (u - v)`` or ``v x (u + v)`` (the same vector), with
    the small difference or sum that is exact to rounding: the naive product of two
    nearly opposite vectors has a direction dominated by rounding, not perpendicular to
    ``v``. The angle is ``2 atan2(|u - v|, |u + v|)``, accurate at every angle."""
    diff = u - v
    total = u + v
    # the dot product summed left to right, as _single_pair_rotation does
    near = u[..., 0] * v[..., 0] + u[..., 1] * v[..., 1] + u[..., 2] * v[..., 2] >= 0
    axis = np.cross(v, np.where(near[..., None], diff, total))
    angle = 2.0 * np.arctan2(safe_norm(diff), safe_norm(total))
    opposite = safe_norm(axis) == 0
    if np.any(opposite):
        perpendicular = orthonormal_complement(v[opposite])[1]
        axis[opposite] = np.where((~near[opposite])[:, None], perpendicular, 0.0)
    q = axis_angle_to_quaternion(axis, angle)
    q[opposite & ~near, 0] = 0.0  # the exact half turn: cos(pi / 2) rounds to 6e-17
    return quaternion_canonical(q)


def _rssd(a: np.ndarray, b: np.ndarray, w: np.ndarray | None, R: np.ndarray,
          scale: np.ndarray | None = None, t: np.ndarray | None = None) -> np.ndarray:
    """``sqrt(sum_i w_i |a_i - (s R b_i + t)|^2)`` of every set, from the residuals
    themselves (the expansion ``sum w (|a|^2 + |b|^2) - 2 tr(R^T B)`` cancels for data
    that align well), block by block."""
    Rt = np.ascontiguousarray(np.swapaxes(R, -1, -2))
    total = np.zeros(a.shape[:-2])
    for rows in _blocks(a.shape[-2]):
        fitted = np.matmul(b[..., rows, :], Rt)
        if scale is not None:
            fitted *= scale[..., None, None]
        if t is not None:
            fitted += t[..., None, :]
        diff = a[..., rows, :] - fitted
        sq = np.einsum("...ni,...ni->...n", diff, diff)
        total += np.sum(sq, axis=-1) if w is None else np.einsum("...n,...n->...",
                                                                  w[..., rows], sq)
    return np.sqrt(total)


def align_vectors(a: Any, b: Any, weights: Any = None) -> tuple[np.ndarray, np.ndarray]:
    """The rotation that best maps the vectors ``b`` onto the vectors ``a`` (Wahba's
    problem), and the residual.

    Returns the rotation ``R`` minimising the weighted least-squares loss

    ``L(R) = sum_i w_i |a_i - R b_i|^2``,

    so that ``R b_i ~ a_i``: ``b`` holds directions known in a reference frame (a star
    catalogue, the field of a magnetic model) and ``a`` the same directions measured in
    a body frame, and ``R`` maps reference coordinates to body coordinates. With
    ``B = sum_i w_i a_i b_i^T = U S V^T``, the minimiser is
    ``R = U diag(1, 1, det(U V^T)) V^T`` (Kabsch 1976; the determinant correction keeps
    ``R`` a rotation), computed with :func:`rot3d.nearest_rotation_matrix`. It is also the
    top eigenvector of Davenport's matrix ``K(B)`` (the q-method). Vector lengths act as
    weights: normalise ``a`` and ``b`` first to weigh directions only.

    SciPy's ``Rotation.align_vectors(a, b, weights)`` minimises the same loss (with a
    factor 1/2) and returns the same rotation and the same residual ``rssd``. The
    differences: rot3d returns a scalar-first quaternion instead of a ``Rotation``;
    it works on batches of sets; it computes ``rssd`` from the residuals themselves (SciPy
    from ``sum w (|a|^2 + |b|^2) - 2 sum s``, which loses about half the digits for data
    that align well); it accepts no infinite weight (SciPy's constrained primary
    vector); and it raises a ValueError where SciPy returns the identity for an all-zero
    ``B``.

    Degenerate cases:

    - one pair, or all ``a_i`` (or all ``b_i``) on one line: ``B`` has rank one
      (numerically: its second singular value is at most 1e-12 times the first) and the
      loss does not depend on the angle about that line. The rotation returned is the
      shortest arc taking the direction of ``b`` to that of ``a`` (SciPy's choice for one
      pair); for opposite directions, the half turn about
      ``orthonormal_complement(b)[1]``;
    - ``a`` a mirror image of ``b``: the best proper rotation (``det R = +1``), with a
      residual that shows the mismatch. When the minimiser is not unique
      (``s_2 = s_3`` and ``det(U V^T) = -1``) one of them is returned;
    - ``B = 0`` (no pair with non-zero vectors and a positive weight): ValueError.

    Parameters
    ----------
    a, b : array_like, shape (..., n, 3)
        Sets of ``n`` vectors each along the second-last axis (a single vector of shape
        ``(3,)`` is a set of one); ``a[..., i, :]`` pairs with ``b[..., i, :]``. The
        batch shapes ``...`` broadcast.
    weights : array_like, shape (..., n), optional
        Non-negative weights (for example inverse measurement variances), broadcastable
        to the sets; each set needs a positive total. Default: all 1.

    Returns
    -------
    q : numpy.ndarray, shape (..., 4)
        Canonical unit quaternions of ``R``: ``quaternion_rotate(q, b) ~ a``.
    rssd : numpy.ndarray, shape (...)
        ``sqrt(sum_i w_i |a_i - R b_i|^2)``, the root of the weighted sum of squared
        distances after alignment (0 for noise-free data of equal lengths).

    Raises
    ------
    ValueError
        For wrong shapes, sets of different lengths ``n`` or of none, NaN or infinity,
        bad weights (negative, non-finite, of a shape that does not fit, all zero in a
        set), or ``B = 0``.
    """
    if weights is None:
        single = _single_pair_rotation(a, b)
        if single is not None:
            R, q, A1, B1 = single
            return q, _rssd(A1, B1, None, R)
    A, Bv, w = _pairs(a, b, weights)
    message = ("a, b and weights give B = sum w a b^T = 0 in some set (no pair of non-zero "
               "vectors with a positive weight): the rotation is undetermined")
    B = _profile(A, Bv, w)
    if A.shape[-2] == 1:
        R, q = _one_pair_rotation(B, A[..., 0, :], Bv[..., 0, :], message)
    else:
        R, q = _best_rotation(B, message)
    return q, _rssd(A, Bv, w, R)


def align_points(
    a: Any, b: Any, weights: Any = None, scale: bool = False
) -> tuple[np.ndarray, ...]:
    """The rigid motion (optionally with a scale) that best maps the points ``b`` onto
    the points ``a``: Kabsch's algorithm, and Umeyama's with ``scale=True``.

    Minimises ``sum_i w_i |a_i - (s R b_i + t)|^2`` over rotations ``R``, translations
    ``t`` and, with ``scale=True``, a scale ``s > 0`` (else ``s = 1``). With the weighted
    centroids ``a_c``, ``b_c`` and the centred points ``a' = a - a_c``, ``b' = b - b_c``,
    ``R`` is the solution of :func:`rot3d.align_vectors` for ``a'`` and ``b'`` (SVD with the
    determinant correction), ``s = tr(R^T B') / sum_i w_i |b'_i|^2`` with
    ``B' = sum_i w_i a'_i b'_i^T`` (Umeyama 1991), and ``t = a_c - s R b_c``.

    Degenerate cases: a single point, or all points ``b`` (or ``a``) at one place with
    positive weight, leave the rotation undetermined: ValueError. Collinear points (two
    points, say) determine the rotation only up to a turn about their line: the
    shortest arc is returned, as in :func:`rot3d.align_vectors`. Mirror-image point sets give
    the best proper rotation, never a reflection.

    Parameters
    ----------
    a, b : array_like, shape (..., n, 3)
        Sets of ``n`` corresponding points along the second-last axis; the batch shapes
        broadcast.
    weights : array_like, shape (..., n), optional
        Non-negative weights, broadcastable to the sets; each set needs a positive
        total. Default: all 1.
    scale : bool, optional
        Also estimate a uniform scale ``s`` (Umeyama). Default: False (``s = 1``).

    Returns
    -------
    q : numpy.ndarray, shape (..., 4)
        Canonical unit quaternions of ``R``.
    t : numpy.ndarray, shape (..., 3)
        Translations: ``s quaternion_rotate(q, b) + t ~ a``.
    s : numpy.ndarray, shape (...)
        The scales; returned only with ``scale=True``.
    rssd : numpy.ndarray, shape (...)
        ``sqrt(sum_i w_i |a_i - (s R b_i + t)|^2)`` (the weighted RMSD is
        ``rssd / sqrt(sum w)``).

    Raises
    ------
    ValueError
        As :func:`rot3d.align_vectors`, and for sets whose centred points give ``B' = 0``
        (fewer than two distinct points with positive weight).
    """
    if not isinstance(scale, (bool, np.bool_)):
        raise TypeError(f"scale must be True or False, got {type(scale).__name__}")
    A, Bp, w = _pairs(a, b, weights)
    n = A.shape[-2]
    share = np.full(A.shape[:-1], 1.0 / n) if w is None else w / np.sum(w, -1, keepdims=True)
    # the weighted centroids (..., 1, 3), summed in order along the set (a batched
    # matmul may round one set differently from a stack of sets)
    a_c = np.add.reduce(share[..., None] * A, axis=-2, keepdims=True)
    b_c = np.add.reduce(share[..., None] * Bp, axis=-2, keepdims=True)
    H = _profile(A, Bp, w, a_c, b_c)
    R, q = _best_rotation(H, (
        "a, b and weights give fewer than two distinct points with a positive weight in "
        "some set (the centred points have B' = sum w a' b'^T = 0): the rotation is "
        "undetermined"))
    if scale:
        # tr(R^T B') / sum w |b'|^2, the spread of b computed as B' of b with itself
        spread = np.trace(_profile(Bp, Bp, w, b_c, b_c), axis1=-2, axis2=-1)
        s = np.einsum("...ij,...ij->...", R, H) / spread
    else:
        s = np.ones(A.shape[:-2])
    t = a_c[..., 0, :] - s[..., None] * np.matmul(b_c, np.swapaxes(R, -1, -2))[..., 0, :]
    rssd = _rssd(A, Bp, w, R, s if scale else None, t)
    if scale:
        return q, t, s, rssd
    return q, t, rssd
