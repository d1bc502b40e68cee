r"""SU(2): Pauli matrices, unit quaternions as 2 x 2 unitaries, and the adjoint map to SO(3).

The unit quaternion ``q = w + x i + y j + z k`` is identified with the matrix

.. math::

    U(q) = w\,I + x\,s_i + y\,s_j + z\,s_k,
    \qquad s_i = -i\sigma_x,\; s_j = -i\sigma_y,\; s_k = -i\sigma_z,

where :math:`\sigma_x, \sigma_y, \sigma_z` are the Pauli matrices. The three matrices
:math:`s_i, s_j, s_k` satisfy Hamilton's relations :math:`s_i^2 = s_j^2 = s_k^2 =
s_i s_j s_k = -I`, so :math:`q \mapsto U(q)` is an isomorphism of groups from the
unit quaternions onto SU(2). For the axis-angle quaternion it is the familiar spin-1/2
rotation operator :math:`U = \exp(-i\,\theta\,\hat n\cdot\vec\sigma / 2)`.

The adjoint action of :math:`U` on the traceless Hermitian matrices
:math:`v\cdot\vec\sigma` is the rotation ``R`` of the quaternion:

.. math::

    U\,(v\cdot\vec\sigma)\,U^\dagger = (R v)\cdot\vec\sigma,
    \qquad R_{ab} = \tfrac12 \operatorname{tr}(\sigma_a U \sigma_b U^\dagger),

with exactly the ``R`` of ``v' = q v q*`` (Hamilton product, active rotation). Two
tempting variants give the *transpose* (the inverse rotation) instead: the basis
:math:`s_k = +i\sigma_k`, whose products obey :math:`s_i s_j = -s_k` (the reversed,
"JPL" multiplication rule), and the conjugation :math:`U^\dagger \sigma_b U` (the
Heisenberg, or passive, picture).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rot3d._blocks import blockwise
from rot3d._checks import (
    UNITARITY_ATOL,
    as_complex_array,
    as_quaternions,
    check_tolerance,
    check_trailing_shape,
    holds_bool,
    reject_array_subclass,
)

__all__ = ["pauli_matrices", "quaternion_to_su2", "su2_to_quaternion", "su2_to_matrix"]

_PAULI = np.array(
    [
        [[0, 1], [1, 0]],
        [[0, -1j], [1j, 0]],
        [[1, 0], [0, -1]],
    ],
    dtype=np.complex128,
)
_PAULI.setflags(write=False)


def pauli_matrices() -> np.ndarray:
    """Return the Pauli matrices.

    Returns
    -------
    numpy.ndarray
        Complex array of shape ``(3, 2, 2)``: ``[sigma_x, sigma_y, sigma_z]``, a fresh
        copy that the caller may modify.
    """
    return _PAULI.copy()


def quaternion_to_su2(q: Any) -> np.ndarray:
    """Map unit quaternions to SU(2) matrices.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions ``[w, x, y, z]`` (scalar first); non-unit input is normalised.

    Returns
    -------
    numpy.ndarray, shape (..., 2, 2), complex128
        complex128 for every input dtype (also float32: the float32-in, float32-out
        rule of rot3d is for real results).
        ``U = w 1 + x s_i + y s_j + z s_k`` with ``s_k = -i sigma_k``, that is
        ``[[w - i z, -y - i x], [y - i x, w + i z]]``. The map is a group homomorphism,
        ``U(p q) = U(p) U(q)``, and ``U(-q) = -U(q)``.

    Raises
    ------
    ValueError
        For a wrong shape, a zero quaternion or non-finite values.
    """
    q = as_quaternions(q, "q")
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    U = np.empty(q.shape[:-1] + (2, 2), dtype=np.complex128)
    U[..., 0, 0] = w - 1j * z
    U[..., 0, 1] = -y - 1j * x
    U[..., 1, 0] = y - 1j * x
    U[..., 1, 1] = w + 1j * z
    return U


def _as_su2(U: Any, atol: Any) -> np.ndarray:
    """Validate ``(..., 2, 2)`` SU(2) input and project it onto SU(2) exactly."""
    arr = check_trailing_shape(as_complex_array(U, "U"), (2, 2), "U")
    tol = check_tolerance(atol, "atol")
    gram = np.matmul(np.conj(np.swapaxes(arr, -1, -2)), arr) - np.eye(2)
    unitarity = np.max(np.abs(gram), axis=(-2, -1)) if arr.size else np.zeros(arr.shape[:-2])
    if np.any(unitarity > tol):
        raise ValueError(
            f"U is not unitary: max |U^dagger U - 1| = {float(np.max(unitarity)):.3g} "
            f"exceeds atol={tol:g}"
        )
    det = arr[..., 0, 0] * arr[..., 1, 1] - arr[..., 0, 1] * arr[..., 1, 0]
    det_error = np.abs(det - 1)
    if np.any(det_error > tol):
        worst = det.reshape(-1)[np.argmax(det_error.reshape(-1))]
        raise ValueError(
            f"U has determinant {complex(worst):.6g}, not 1 within atol={tol:g}: it is in "
            "U(2) but not SU(2) (divide by a square root of the determinant to fix it)"
        )
    return arr


def _quaternion_from_su2(U: np.ndarray) -> np.ndarray:
    # Orthogonal (Frobenius) projection onto the real span of 1, s_i, s_j, s_k, then
    # normalisation: the nearest SU(2) matrix, and exact for exact SU(2) input.
    a, b, c, d = U[..., 0, 0], U[..., 0, 1], U[..., 1, 0], U[..., 1, 1]
    q = np.stack(
        [
            0.5 * (a.real + d.real),
            -0.5 * (b.imag + c.imag),
            0.5 * (c.real - b.real),
            0.5 * (d.imag - a.imag),
        ],
        axis=-1,
    )
    norm = np.linalg.norm(q, axis=-1, keepdims=True)
    if np.any(norm == 0):
        raise ValueError("U has no component along SU(2) (it is orthogonal to every unit "
                         "quaternion matrix); atol is far too large")
    q /= norm
    q += 0.0  # -0.0 + 0.0 is +0.0: no negative zeros (as the rest of rot3d)
    return q


def su2_to_quaternion(U: Any, atol: float = UNITARITY_ATOL) -> np.ndarray:
    """Map SU(2) matrices back to unit quaternions (the inverse of
    :func:`rot3d.quaternion_to_su2`).

    The result is **not** canonicalised: SU(2) and the unit quaternions are isomorphic
    groups, so ``U`` and ``-U`` are different elements and give ``q`` and ``-q``. (Both
    rotate vectors the same way; only the rotation, :func:`rot3d.su2_to_matrix`, forgets
    the sign.)

    Parameters
    ----------
    U : array_like, shape (..., 2, 2)
        Complex (or real) matrices with ``U^dagger U = 1`` and ``det U = 1`` within
        ``atol``.
    atol : float, optional
        Absolute tolerance of both checks.

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        Unit quaternions ``[w, x, y, z]``, float64 (also for complex64 input; the
        float32-in, float32-out rule is for real arrays), without negative zeros. Input
        within ``atol`` of SU(2) is first projected onto the nearest SU(2) matrix
        (Frobenius norm).

    Raises
    ------
    ValueError
        For a wrong shape, non-finite values, a non-unitary matrix or a unitary one
        whose determinant is not 1 (the message says which).
    TypeError
        For non-numeric input.
    """
    arr = _su2_input(U, atol)
    return blockwise(lambda b: _quaternion_from_su2(_as_su2(b, atol)), [arr], [(2, 2)], [(4,)])


def _su2_input(U: Any, atol: Any) -> np.ndarray:
    """``U`` as a complex array of shape ``(..., 2, 2)`` (checked up front, so that the
    block-wise evaluation can split it; finiteness and unitarity are checked per
    block, with the whole array's message on failure)."""
    check_tolerance(atol, "atol")
    reject_array_subclass(U, "U")
    arr = np.asarray(U)
    if arr.dtype.kind == "b" or holds_bool(U, arr):
        as_complex_array(U, "U")  # raises the TypeError for bool arrays and lists of bools
    if arr.dtype.kind not in "biufc":
        as_complex_array(arr, "U")  # raises the TypeError
    return check_trailing_shape(arr, (2, 2), "U")


def su2_to_matrix(U: Any, atol: float = UNITARITY_ATOL) -> np.ndarray:
    """The adjoint map SU(2) -> SO(3): the rotation that ``U`` induces on vectors.

    Computed as the adjoint action itself, ``R_ab = (1/2) tr(sigma_a U sigma_b U^dagger)``:
    column ``b`` of ``R`` holds the Pauli components of ``U sigma_b U^dagger``. It equals
    ``quaternion_to_matrix(su2_to_quaternion(U))`` for the conventions of this package;
    ``U`` and ``-U`` give the same ``R`` (the kernel of the double cover is ``{1, -1}``).

    Parameters
    ----------
    U : array_like, shape (..., 2, 2)
        SU(2) matrices, validated as in :func:`rot3d.su2_to_quaternion` and projected onto
        SU(2) before the adjoint action is applied, so that ``R`` is orthogonal to
        rounding even for input that is only within ``atol`` of SU(2).
    atol : float, optional
        Absolute tolerance of the unitarity and determinant checks.

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        Rotation matrices acting on column vectors, ``v' = R @ v``; float64 (also for
        complex64 input).

    Raises
    ------
    ValueError
        As :func:`rot3d.su2_to_quaternion`.
    """
    arr = _su2_input(U, atol)
    # Block by block: the einsum intermediates are 3 x 3 x 2 x 2 complex per matrix.
    return blockwise(lambda b: _su2_to_matrix(_as_su2(b, atol)), [arr], [(2, 2)], [(3, 3)])


def _su2_to_matrix(arr: np.ndarray) -> np.ndarray:
    # Rebuilding U from its projected quaternion removes the (at most atol) departure
    # from SU(2); for exact input it changes U only by rounding.
    U = quaternion_to_su2(_quaternion_from_su2(arr))
    U_dagger = np.conj(np.swapaxes(U, -1, -2))
    sigma_U = np.einsum("aij,...jk->...aik", _PAULI, U)  # sigma_a U
    sigma_U_dagger = np.einsum("bkl,...li->...bki", _PAULI, U_dagger)  # sigma_b U^dagger
    traces = np.einsum("...aik,...bki->...ab", sigma_U, sigma_U_dagger)
    return 0.5 * traces.real
