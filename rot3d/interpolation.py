"""Interpolation of key orientations: slerp over key times, squad and a C^2 spline.

:class:`rot3d.QuaternionInterpolator` takes key times ``t_0 < ... < t_(N-1)`` and key
orientations (unit quaternions, scalar first), and evaluates at any array of query times
in ``[t_0, t_(N-1)]`` the orientation and the angular velocity of one of three curves
through the keys:

- ``"slerp"``: the geodesic between consecutive keys at constant angular velocity
  (continuous, the angular velocity jumps at the keys);
- ``"squad"``: Shoemake's spherical quadrangle (1987), a cubic-like Bezier curve built
  from slerps, whose angular velocity is continuous at the keys for equally spaced
  key times (it jumps for unequal spacing);
- ``"spline"``: SciPy's ``RotationSpline`` construction, a C^2 curve: on each interval
  the rotation vector relative to the left key is a cubic polynomial of time, and the
  angular velocities at the keys solve the equations that make the angular
  acceleration continuous.

Consecutive keys are joined the short way round: the keys are first made
sign-continuous (:func:`rot3d.quaternion_unflip`), which changes no key's rotation.
"""

from __future__ import annotations

from math import factorial
from typing import Any

import numpy as np

from rot3d._blocks import blockwise
from rot3d._checks import as_float_array, as_quaternions
from rot3d.motion import (
    FRAMES,
    _as_times,
    _check_choice,
    quaternion_unflip,
    so3_right_jacobian,
    so3_right_jacobian_inverse,
)
from rot3d.quaternion import (
    multiply_into,
    quaternion_conjugate,
    quaternion_exp,
    quaternion_multiply,
    quaternion_rotate,
    quaternion_to_matrix,
    quaternion_to_rotvec,
    slerp,
)

__all__ = ["QuaternionInterpolator"]

METHODS = ("slerp", "squad", "spline")

#: Iterations of the spline's angular-rate equations (each one a linear solve); they
#: stop earlier once the rates change by less than a few ulp.
SPLINE_MAX_ITER = 100

_SERIES_MAX = 1.0
# Taylor coefficients (of t^(2n - 4), n >= 2) of the two coefficients of the angular
# acceleration's quadratic term (see _rate_derivative_term).
_K1_SERIES = tuple((-1) ** n * (2 * n - 2) / factorial(2 * n) for n in range(2, 13))
_K2_SERIES = tuple((-1) ** n * (2 - 2 * n) / factorial(2 * n + 1) for n in range(2, 13))


def _horner(coefficients: tuple[float, ...], t2: np.ndarray) -> np.ndarray:
    out = np.zeros_like(t2)
    for c in reversed(coefficients):
        out = out * t2 + c
    return out


def _rate_derivative_term(phi: np.ndarray, dphi: np.ndarray) -> np.ndarray:
    """``(d/dt J_r(phi)) phi'``: the part of the angular acceleration
    ``d/dt (J_r(phi) phi')`` that is quadratic in ``phi'``.

    With ``J_r = I - A [phi]x + B [phi]x^2``, ``t = |phi|``, it is
    ``(phi . phi') (k1 phi x phi' + k2 phi x (phi x phi')) + B phi' x (phi x phi')``
    with ``k1 = (2 (1 - cos t) - t sin t) / t^4 = -A'(t) / t`` and
    ``k2 = (3 sin t - t cos t - 2 t) / t^5 = B'(t) / t`` (series below ``t = 1``).
    """
    theta = np.sqrt(np.einsum("...i,...i->...", phi, phi))
    small = theta < _SERIES_MAX
    ts = np.where(small, theta, 0.0)
    tb = np.where(small, 1.0, theta)
    t2 = ts * ts
    k1 = np.where(small, _horner(_K1_SERIES, t2),
                  (2.0 * (1.0 - np.cos(tb)) - tb * np.sin(tb)) / tb**4)
    k2 = np.where(small, _horner(_K2_SERIES, t2),
                  (3.0 * np.sin(tb) - tb * np.cos(tb) - 2.0 * tb) / tb**5)
    k3 = np.where(small, _horner(tuple((-1) ** n / factorial(2 * n + 3) for n in range(9)),
                                 t2), (tb - np.sin(tb)) / tb**3)
    dp = np.einsum("...i,...i->...", phi, dphi)[..., None]
    cp = np.cross(phi, dphi)
    return dp * (k1[..., None] * cp + k2[..., None] * np.cross(phi, cp)) + (
        k3[..., None] * np.cross(dphi, cp))


def _matvec(M: np.ndarray, v: np.ndarray) -> np.ndarray:
    return np.einsum("...ij,...j->...i", M, v)


def _relative_rotvecs(keys: np.ndarray) -> np.ndarray:
    """``log(q_i^-1 q_(i+1))`` for consecutive keys, ``|v| <= pi``."""
    return quaternion_to_rotvec(quaternion_multiply(quaternion_conjugate(keys[:-1]), keys[1:]))


class QuaternionInterpolator:
    """Orientation curve through key orientations at key times (immutable).

    Parameters
    ----------
    times : array_like, shape (N,)
        Strictly increasing key times, ``N >= 2``.
    q : array_like, shape (N, 4)
        Key orientations, unit quaternions ``[w, x, y, z]`` (normalised here; their
        signs do not matter).
    method : {"slerp", "squad", "spline"}, optional
        ``"slerp"`` (default): geodesic arcs at constant angular velocity between
        keys, ``q(t) = q_i exp(u log(q_i^-1 q_(i+1)))``, ``u = (t - t_i) / (t_(i+1) -
        t_i)``; the result equals SciPy's ``Slerp``.
        ``"squad"``: Shoemake's spherical quadrangle
        ``squad(u) = slerp(slerp(q_i, q_(i+1), u), slerp(s_i, s_(i+1), u), 2u(1 - u))``
        with the inner control points
        ``s_i = q_i exp(-(log(q_i^-1 q_(i+1)) + log(q_i^-1 q_(i-1))) / 4)`` (quaternion
        logarithms, half the rotation vectors) and ``s_0 = q_0``,
        ``s_(N-1) = q_(N-1)``; C^1 for equally spaced key times.
        ``"spline"``: SciPy's ``RotationSpline`` construction (C^2). On
        ``[t_i, t_(i+1)]``, ``q(t) = q_i exp(phi_i(t - t_i))`` with a cubic rotation
        vector ``phi_i(0) = 0``, ``phi_i(dt_i) = log(q_i^-1 q_(i+1))``,
        ``phi_i'(0) = omega_i`` and ``J_r(phi_i(dt_i)) phi_i'(dt_i) = omega_(i+1)``, the
        body angular velocities ``omega_i`` at the keys. The first and last are the
        rates of the first and last chord (SciPy's end conditions); the others make
        the angular acceleration continuous, a block-tridiagonal linear system plus a
        term quadratic in the rates, solved by the fixed-point iteration of SciPy but
        to convergence (SciPy stops at a relative change of 1e-9 or after 10
        iterations).

    Raises
    ------
    ValueError
        For key times that are not strictly increasing, fewer than two keys, a number
        of keys that differs from the number of times, NaN or infinity, a zero
        quaternion, or an unknown method.

    Examples
    --------
    >>> import rot3d
    >>> z = [0.0, 0.0, 1.0]
    >>> keys = rot3d.axis_angle_to_quaternion(z, [0.0, 1.0, 3.0])
    >>> times = [0.0, 1.0, 2.0]
    >>> path = rot3d.QuaternionInterpolator(times, keys, "spline")
    >>> path([0.5, 1.5]).shape
    (2, 4)
    """

    __slots__ = ("_times", "_keys", "_method", "_steps", "_rotvecs", "_data")

    def __init__(self, times: Any, q: Any, method: str = "slerp") -> None:
        _check_choice(method, "method", METHODS)
        key_times = _as_times(times, "times")
        unit = as_quaternions(q, "q")
        if unit.shape != (len(key_times), 4):
            raise ValueError(
                f"q must have shape (N, 4) with N = len(times) = {len(key_times)}, got "
                f"shape {unit.shape}"
            )
        keys = quaternion_unflip(unit)
        steps = np.diff(key_times)
        rotvecs = _relative_rotvecs(keys)
        self._times = _frozen(key_times)
        self._keys = _frozen(keys)
        self._method = method
        self._steps = _frozen(steps)
        self._rotvecs = _frozen(rotvecs)
        # squad's control points or the spline's coefficients (empty for slerp)
        if method == "squad":
            self._data = _frozen(_squad_controls(keys, rotvecs))
        elif method == "spline":
            self._data = _frozen(_spline_coefficients(steps, rotvecs))
        else:
            self._data = _frozen(np.empty((0,)))

    def __setattr__(self, name: str, value: Any) -> None:
        if hasattr(self, "_data"):
            raise AttributeError("QuaternionInterpolator is immutable")
        object.__setattr__(self, name, value)

    # -- data
    @property
    def times(self) -> np.ndarray:
        """The key times, a read-only array of shape ``(N,)``."""
        return self._times

    @property
    def keys(self) -> np.ndarray:
        """The key orientations as used: unit and sign-continuous, read-only ``(N, 4)``."""
        return self._keys

    @property
    def method(self) -> str:
        """``"slerp"``, ``"squad"`` or ``"spline"``."""
        return self._method

    def __repr__(self) -> str:
        return (f"QuaternionInterpolator({len(self._times)} keys on "
                f"[{self._times[0]:g}, {self._times[-1]:g}], method={self._method!r})")

    # -- evaluation
    def _locate(self, t: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Interval index and local time ``t - t_i`` of each query (checked)."""
        query = as_float_array(t, "t")
        if query.size:
            lo, hi = float(query.min()), float(query.max())
            if lo < self._times[0] or hi > self._times[-1]:
                raise ValueError(
                    f"t must lie within the key times [{self._times[0]!r}, "
                    f"{self._times[-1]!r}]; got values from {lo!r} to {hi!r} "
                    "(the curve is not extrapolated)"
                )
        index = np.searchsorted(self._times, query, side="right") - 1
        index = np.clip(index, 0, len(self._times) - 2)
        return query, index, query - self._times[index]

    def __call__(self, t: Any) -> np.ndarray:
        """Orientations at the query times.

        Parameters
        ----------
        t : array_like, any shape
            Times in ``[times[0], times[-1]]``.

        Returns
        -------
        numpy.ndarray, shape ``t.shape + (4,)``
            Unit quaternions, sign-continuous along the curve (not canonicalised).

        Raises
        ------
        ValueError
            For a time outside the key times, NaN or infinity.
        """
        query, index, local = self._locate(t)
        return blockwise(self._orientations, [index, local], [(), ()], [(4,)])

    def _orientations(self, index: np.ndarray, local: np.ndarray) -> np.ndarray:
        keys, steps = self._keys, self._steps
        if self._method == "slerp":
            return slerp(keys[index], keys[index + 1], local / steps[index])
        if self._method == "squad":
            u = local / steps[index]
            s = self._data
            outer = slerp(keys[index], keys[index + 1], u)
            inner = slerp(s[index], s[index + 1], u)
            return slerp(outer, inner, 2.0 * u * (1.0 - u))
        phi = self._spline_rotvec(index, local)
        step = quaternion_exp(0.5 * phi)
        if step.ndim != 2:  # a single query or an unblocked batch of any shape
            return quaternion_multiply(keys[index], step)
        # blocks of unit quaternions: the product kernel without its finiteness check
        # (one BLAS call per block, slow on a busy machine); both factors are finite
        out = np.empty_like(step)
        multiply_into(out, np.ascontiguousarray(keys[index]), step)
        return out

    def _spline_rotvec(self, index: np.ndarray, local: np.ndarray, order: int = 0
                       ) -> np.ndarray:
        c = self._data[index]  # (..., 3, 3): rows are the coefficients of tau, tau^2, tau^3
        tau = local[..., None]
        if order == 0:
            return ((c[..., 2, :] * tau + c[..., 1, :]) * tau + c[..., 0, :]) * tau
        return (3.0 * c[..., 2, :] * tau + 2.0 * c[..., 1, :]) * tau + c[..., 0, :]

    def angular_velocity(self, t: Any, frame: str = "body") -> np.ndarray:
        """Angular velocity of the curve at the query times (exact derivatives).

        At a key time inside the range, the value on the interval to its right is
        returned (for ``"slerp"``, and ``"squad"`` with unequal spacing, the two
        one-sided values differ).

        Parameters
        ----------
        t : array_like, any shape
            Times in ``[times[0], times[-1]]``.
        frame : {"body", "space"}, optional
            ``"body"``: ``omega_b`` with ``q' = 1/2 q omega_b``; ``"space"``:
            ``omega_s = R(q) omega_b``.

        Returns
        -------
        numpy.ndarray, shape ``t.shape + (3,)``
            Radians per unit of time.
        """
        _check_choice(frame, "frame", FRAMES)
        query, index, local = self._locate(t)
        steps, rotvecs = self._steps, self._rotvecs
        if self._method == "slerp":
            omega = rotvecs[index] / steps[index][..., None]
        elif self._method == "squad":
            omega = self._squad_rate(index, local)
        else:
            phi = self._spline_rotvec(index, local)
            omega = _matvec(so3_right_jacobian(phi), self._spline_rotvec(index, local, 1))
        if frame == "space":
            omega = quaternion_rotate(self(query), omega)
        return omega

    def _squad_rate(self, index: np.ndarray, local: np.ndarray) -> np.ndarray:
        # squad(u) = A(u) exp(g(u) rho(u)) with A = q_i exp(u alpha), B = s_i exp(u beta),
        # rho = log(A^-1 B), g = 2u(1 - u). Body rates (per unit u): A has alpha,
        # D = A^-1 B has beta - R(D)^T alpha, so rho' = J_r(rho)^-1 (beta - R(D)^T alpha)
        # and the curve has R(exp(g rho))^T alpha + J_r(g rho) (g' rho + g rho').
        keys, s, h = self._keys, self._data, self._steps[index][..., None]
        u = local[..., None] / h
        alpha = self._rotvecs[index]
        beta = _relative_rotvecs_pairs(s[index], s[index + 1])
        A = slerp(keys[index], keys[index + 1], u[..., 0])
        B = slerp(s[index], s[index + 1], u[..., 0])
        D = quaternion_multiply(quaternion_conjugate(A), B)
        rho = quaternion_to_rotvec(D)
        rate_d = beta - _matvec(np.swapaxes(quaternion_to_matrix(D), -1, -2), alpha)
        drho = _matvec(so3_right_jacobian_inverse(rho), rate_d)
        g, dg = 2.0 * u * (1.0 - u), 2.0 - 4.0 * u
        turn = quaternion_exp(0.5 * g * rho)
        omega = quaternion_rotate(quaternion_conjugate(turn), alpha)
        omega += _matvec(so3_right_jacobian(g * rho), dg * rho + g * drho)
        return omega / h


def _relative_rotvecs_pairs(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return quaternion_to_rotvec(quaternion_multiply(quaternion_conjugate(a), b))


def _frozen(a: np.ndarray) -> np.ndarray:
    out = np.array(a, dtype=np.float64, copy=True)
    out.setflags(write=False)
    return out


def _squad_controls(keys: np.ndarray, rotvecs: np.ndarray) -> np.ndarray:
    """Shoemake's inner control points ``s_i`` (``s_0 = q_0``, ``s_(N-1) = q_(N-1)``)."""
    controls = keys.copy()
    if len(keys) > 2:
        # log(q_i^-1 q_(i+1)) + log(q_i^-1 q_(i-1)) as rotation vectors (twice the
        # quaternion logarithms): s_i = q_i exp(-(v_next + v_prev) / 8) in quaternion_exp.
        ahead, behind = rotvecs[1:], -rotvecs[:-1]
        step = quaternion_exp(-(ahead + behind) / 8.0)
        controls[1:-1] = quaternion_multiply(keys[1:-1], step)
    return controls


def _spline_coefficients(steps: np.ndarray, rotvecs: np.ndarray) -> np.ndarray:
    """Cubic coefficients ``(N - 1, 3, 3)`` of ``phi_i(tau)`` (rows: tau, tau^2, tau^3)."""
    n = len(steps) + 1
    rates = np.empty((n, 3))
    rates[0] = rotvecs[0] / steps[0]
    rates[-1] = rotvecs[-1] / steps[-1]
    if n > 2:
        rates[1:-1] = rotvecs[:-1] / steps[:-1, None]  # SciPy's starting guess
        rates = _solve_key_rates(steps, rotvecs, rates)
    # derivative of each cubic at its right end, in rotation-vector terms
    end = _matvec(so3_right_jacobian_inverse(rotvecs), rates[1:])
    h = steps[:, None]
    coeff = np.empty((n - 1, 3, 3))
    coeff[:, 0] = rates[:-1]
    coeff[:, 1] = (3.0 * rotvecs - 2.0 * h * rates[:-1] - h * end) / h**2
    coeff[:, 2] = (-2.0 * rotvecs + h * rates[:-1] + h * end) / h**3
    return coeff


def _solve_key_rates(steps: np.ndarray, rotvecs: np.ndarray, rates: np.ndarray
                     ) -> np.ndarray:
    """The inner key rates that make the angular acceleration continuous.

    At key ``k`` (``1 <= k <= N - 2``), with ``h`` the steps and ``v`` the chords:
    ``2/h_(k-1) J_r(v_(k-1)) w_(k-1) + 4 (1/h_(k-1) + 1/h_k) w_k
    + 2/h_k J_r(v_k)^-1 w_(k+1) = 6 (v_(k-1)/h_(k-1)^2 + v_k/h_k^2) - c_k(w_k)``, where
    ``c_k`` is the quadratic term of the acceleration at the end of interval ``k-1``.
    The block-tridiagonal matrix is factored once (block Thomas algorithm); each
    fixed-point iteration re-solves with the new ``c_k``.
    """
    n = len(rates)
    jr = so3_right_jacobian(rotvecs)
    jr_inv = so3_right_jacobian_inverse(rotvecs)
    m = n - 2  # unknowns w_1 .. w_(N-2)
    lower = 2.0 * jr[1:-1] / steps[1:-1, None, None]  # couples w_k to w_(k-1), k >= 2
    upper = 2.0 * jr_inv[1:-1] / steps[1:-1, None, None]  # couples w_k to w_(k+1)
    diag = 4.0 * (1.0 / steps[:-1] + 1.0 / steps[1:])
    base = 6.0 * (rotvecs[:-1] / steps[:-1, None] ** 2 + rotvecs[1:] / steps[1:, None] ** 2)
    base[0] -= 2.0 / steps[0] * jr[0] @ rates[0]
    base[-1] -= 2.0 / steps[-1] * jr_inv[-1] @ rates[-1]
    # factor: pivot blocks P_k = D_k - L_k P_(k-1)^-1 U_(k-1)
    pivots_inv = np.empty((m, 3, 3))
    pivots_inv[0] = np.eye(3) / diag[0]
    gains = np.empty((max(m - 1, 0), 3, 3))  # L_k P_(k-1)^-1
    for k in range(1, m):
        gains[k - 1] = lower[k - 1] @ pivots_inv[k - 1]
        pivots_inv[k] = np.linalg.inv(diag[k] * np.eye(3) - gains[k - 1] @ upper[k - 1])
    inner = rates[1:-1].copy()
    for _ in range(SPLINE_MAX_ITER):
        ends = _matvec(jr_inv[:-1], inner)  # phi' at the end of intervals 0 .. N-3
        rhs = base - _rate_derivative_term(rotvecs[:-1], ends)
        y = np.empty((m, 3))
        y[0] = rhs[0]
        for k in range(1, m):
            y[k] = rhs[k] - gains[k - 1] @ y[k - 1]
        new = np.empty((m, 3))
        new[-1] = pivots_inv[-1] @ y[-1]
        for k in range(m - 2, -1, -1):
            new[k] = pivots_inv[k] @ (y[k] - upper[k] @ new[k + 1])
        change = np.max(np.abs(new - inner) / (1.0 + np.abs(new)))
        inner = new
        if change <= 4e-16:
            break
    else:
        if change > 1e-10:
            raise ValueError(
                "the spline's key angular velocities did not converge (relative change "
                f"{change:.2g} after {SPLINE_MAX_ITER} iterations): consecutive keys are "
                "too far apart for the construction; add keys in between"
            )
    out = rates.copy()
    out[1:-1] = inner
    return out
