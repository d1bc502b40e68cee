"""Rotations in motion: angular velocity, quaternion rates, integration, SO(3) Jacobians.

Conventions (those of the package): scalar-first unit quaternions ``[w, x, y, z]``, the
Hamilton product, active rotations ``v' = q v q*``; a quaternion ``q`` is the
orientation of a body, taking body coordinates to space (world) coordinates.

Angular velocity comes in two frames. With ``R(t)`` the rotation matrix of ``q(t)``:

- **space** frame: ``[omega_s]x = R' R^T``, and ``q' = 1/2 omega_s q``;
- **body** frame: ``[omega_b]x = R^T R'``, and ``q' = 1/2 q omega_b``;

(``omega`` read as the pure quaternion ``[0, omega]``); they are related by
``omega_s = R omega_b``. A gyroscope strapped to the body measures ``omega_b``.

The Jacobians of the exponential map ``exp(v)`` (the rotation by ``|v|`` about ``v``)
follow Sola, Deray and Atchuthan, *A micro Lie theory for state estimation in robotics*
(2018): for a small ``dv``,

- right Jacobian ``J_r(v)``: ``exp(v + dv) = exp(v) exp(J_r(v) dv) + O(|dv|^2)``,
- left Jacobian ``J_l(v)``: ``exp(v + dv) = exp(J_l(v) dv) exp(v) + O(|dv|^2)``,

with ``J_l(v) = J_r(-v) = J_r(v)^T`` and ``J_l(v) = R(v) J_r(v)``.

Shapes broadcast over leading axes: quaternions ``(..., 4)``, vectors ``(..., 3)``,
Jacobians ``(..., 3, 3)``. Sequences in time (sampled orientations, rate samples) have
time along their first axis, ``(N, ..., 4)`` or ``(N, ..., 3)``.
"""

from __future__ import annotations

from fractions import Fraction
from math import factorial
from typing import Any

import numpy as np

from rot3d import _kernels
from rot3d._blocks import BLOCK_ROWS, blockwise
from rot3d._checks import (
    as_float_array,
    as_quaternions,
    as_vectors,
    broadcast_batch,
    unit_rows,
)
from rot3d._numerics import _one_minus_cos_over_square, _sinc
from rot3d.axis_angle import identity_plus_hat_terms
from rot3d.quaternion import (
    multiply_into,
    quaternion_conjugate,
    quaternion_exp,
    quaternion_multiply,
    quaternion_rotate,
    quaternion_to_rotvec,
)
from rot3d.random import _t_minus_sin_over_cube

__all__ = [
    "angular_velocity",
    "quaternion_derivative",
    "integrate_angular_velocity",
    "so3_left_jacobian",
    "so3_right_jacobian",
    "so3_left_jacobian_inverse",
    "so3_right_jacobian_inverse",
    "quaternion_unflip",
    "quaternion_plus",
    "quaternion_minus",
]

FRAMES = ("body", "space")
METHODS = ("exact", "euler", "midpoint", "rk4")

# Below this angle the coefficients of the Jacobians are evaluated by their Taylor
# series (the closed forms cancel there); above it the closed forms lose at most a few
# ulp.
_SERIES_MAX = 1.0

# 1 - (t/2) cot(t/2) = sum_{n >= 1} c_n t^(2n) with c_n = (-1)^(n+1) B_2n / (2n)!
# (B_2n the Bernoulli numbers); the series converges for |t| < 2 pi, at t = 1 the
# terms fall by (1 / 2 pi)^2 each and the first neglected one (n = 12) is below 1e-20.
_BERNOULLI = (Fraction(1, 6), Fraction(-1, 30), Fraction(1, 42), Fraction(-1, 30),
              Fraction(5, 66), Fraction(-691, 2730), Fraction(7, 6), Fraction(-3617, 510),
              Fraction(43867, 798), Fraction(-174611, 330), Fraction(854513, 138))
_COT_SERIES = tuple(float((-1) ** (n + 1) * b / factorial(2 * n))
                    for n, b in enumerate(_BERNOULLI, start=1))


# ------------------------------------------------------------------------ checks


def _check_choice(value: Any, name: str, choices: tuple[str, ...]) -> str:
    if not isinstance(value, str) or value not in choices:
        allowed = ", ".join(repr(c) for c in choices)
        raise ValueError(f"{name} must be one of {allowed}, got {value!r}")
    return value


def _as_times(t: Any, name: str = "t", minimum: int = 2) -> np.ndarray:
    """Finite, strictly increasing 1-D times with at least ``minimum`` entries."""
    times = as_float_array(t, name)
    if times.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {times.shape}")
    if len(times) < minimum:
        raise ValueError(f"{name} must have at least {minimum} entries, got {len(times)}")
    steps = np.diff(times)
    if np.any(steps <= 0):
        k = int(np.argmax(steps <= 0))
        raise ValueError(
            f"{name} must be strictly increasing: {name}[{k + 1}] = {times[k + 1]!r} "
            f"does not exceed {name}[{k}] = {times[k]!r}"
        )
    return times


def _as_steps(dt: Any, n_steps: int) -> np.ndarray:
    """Positive finite steps: a scalar (broadcast) or an array of ``n_steps`` entries."""
    steps = as_float_array(dt, "dt")
    if steps.ndim == 0:
        if steps <= 0:
            raise ValueError(f"dt must be positive, got {float(steps)!r}")
        steps = np.full(n_steps, float(steps))
    elif steps.shape != (n_steps,):
        raise ValueError(
            f"dt must be a scalar or have shape ({n_steps},) (one step between each pair "
            f"of the {n_steps + 1} samples), got shape {steps.shape}"
        )
    if np.any(steps <= 0):
        raise ValueError(f"dt must be positive, got a minimum of {float(np.min(steps))!r}")
    return steps


def _pure(v: np.ndarray) -> np.ndarray:
    """The pure quaternions ``[0, v]`` of ``(..., 3)`` vectors."""
    out = np.zeros(v.shape[:-1] + (4,))
    out[..., 1:] = v
    return out


# ---------------------------------------------------------------- angular velocity


def quaternion_derivative(q: Any, omega: Any, frame: str = "body") -> np.ndarray:
    """Time derivative of a unit quaternion moving with angular velocity ``omega``.

    ``q' = 1/2 q omega`` for a body-frame ``omega`` and ``q' = 1/2 omega q`` for a
    space-frame one (``omega`` read as the pure quaternion ``[0, omega]``). Both follow
    from ``R' = R [omega_b]x = [omega_s]x R`` for the rotation matrix ``R`` of ``q``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Orientations (normalised here).
    omega : array_like, shape (..., 3)
        Angular velocities (rad per unit time); broadcasts against ``q``.
    frame : {"body", "space"}, optional
        The frame ``omega`` is expressed in.

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        ``q'``, orthogonal to ``q`` (``q . q' = 0``: the norm stays 1).
    """
    _check_choice(frame, "frame", FRAMES)
    unit = as_quaternions(q, "q")
    rate = 0.5 * _pure(as_vectors(omega, "omega"))
    broadcast_batch([unit.shape[:-1], rate.shape[:-1]], ["q", "omega"])
    if frame == "body":
        return quaternion_multiply(unit, rate)
    return quaternion_multiply(rate, unit)


def angular_velocity(q: Any, t: Any, frame: str = "body") -> np.ndarray:
    """Angular velocity of sampled orientations, by second-order finite differences of
    the logarithm.

    At each sample ``k`` the curve ``phi(s) = log(q_k^-1 q(t_k + s))`` (a rotation
    vector, ``phi(0) = 0``) has ``phi'(0) = omega_b(t_k)``. It is known at the two
    nearest other samples, ``s1`` and ``s2``, and the parabola through the three points
    gives ``omega_b ~ (s2^2 phi(s1) - s1^2 phi(s2)) / (s1 s2 (s2 - s1))``: the centred
    difference inside (neighbours on both sides, any spacing), the one-sided
    three-point formula at the two ends. The error is ``O(h^2)``; a rotation at
    constant angular velocity gives its velocity exactly (to rounding). With two
    samples both get the chord's rate ``log(q_0^-1 q_1) / (t_1 - t_0)``.

    Parameters
    ----------
    q : array_like, shape (N, ..., 4)
        Orientations at the times ``t`` (normalised here; the sign of each quaternion
        does not matter). Neighbouring samples must be less than a half turn apart
        (and, at the ends, samples two apart too), or the logarithm picks the other
        way round.
    t : array_like, shape (N,)
        Strictly increasing sample times, ``N >= 2``.
    frame : {"body", "space"}, optional
        ``"body"``: ``omega_b`` with ``[omega_b]x = R^T R'``; ``"space"``:
        ``omega_s = R omega_b``.

    Returns
    -------
    numpy.ndarray, shape (N, ..., 3)

    Raises
    ------
    ValueError
        For ``t`` not strictly increasing or not 1-D, fewer than two samples, a length
        of ``q`` that differs from that of ``t``, NaN or infinity, or an unknown frame.
    """
    _check_choice(frame, "frame", FRAMES)
    times = _as_times(t, "t")
    try:
        raw = _kernels.prepare(q, "q", (4,))
    except (TypeError, ValueError):
        raw = None
    n = len(times)
    if raw is not None and raw.ndim >= 2 and raw.shape[0] == n > 2:
        per_sample = raw.size // (4 * n)
        if n * per_sample > 2 * BLOCK_ROWS:
            # Block by block along time (each row needs its two neighbours): the
            # normalised copy, the chords and the products stay a few thousand rows.
            return _velocity_by_blocks(q, raw, times, frame,
                                       max(3, BLOCK_ROWS // max(per_sample, 1)))
    return _velocity(as_quaternions(q, "q"), times, frame)


def _velocity(unit: np.ndarray, times: np.ndarray, frame: str) -> np.ndarray:
    """:func:`angular_velocity` of the normalised ``unit`` (the whole-array formula)."""
    if unit.ndim < 2 or unit.shape[0] != len(times):
        raise ValueError(
            f"q must have shape (N, ..., 4) with N = len(t) = {len(times)} samples along "
            f"its first axis, got shape {unit.shape}"
        )
    n = len(times)
    h = np.diff(times).reshape((n - 1,) + (1,) * (unit.ndim - 1))
    conj = quaternion_conjugate(unit)
    chord = quaternion_to_rotvec(quaternion_multiply(conj[:-1], unit[1:]))  # log(q_k^-1 q_k+1)
    if n == 2:
        omega = np.concatenate([chord / h, chord / h])
    else:
        omega = np.empty(unit.shape[:-1] + (3,))
        # inside: s1 = h_k (phi = chord_k), s2 = -h_(k-1) (phi = -chord_(k-1))
        hp, hm = h[1:], h[:-1]
        omega[1:-1] = (hm * hm * chord[1:] + hp * hp * chord[:-1]) / (hp * hm * (hp + hm))
        # ends: the sample after the next (before the previous) as the second point
        two_first = quaternion_to_rotvec(quaternion_multiply(conj[0], unit[2]))
        two_last = quaternion_to_rotvec(quaternion_multiply(conj[-1], unit[-3]))
        omega[0] = _one_sided(h[0], h[0] + h[1], chord[0], two_first)
        omega[-1] = _one_sided(-h[-1], -(h[-1] + h[-2]), -chord[-1], two_last)
    if frame == "space":
        omega = quaternion_rotate(unit, omega)
    return omega


def _velocity_by_blocks(q: Any, raw: np.ndarray, times: np.ndarray, frame: str,
                        rows: int) -> np.ndarray:
    """:func:`_velocity` of ``raw`` (``N > 2`` samples), ``rows`` samples at a time,
    with the same operations on each row (so the same bits). A ValueError in a block
    (a zero or non-finite quaternion) is replaced by the one of the whole array."""
    n = len(times)
    starts = [s for s in range(0, n, rows) if s <= n - 2 or s == 0]  # last block >= 2 rows
    omega = np.empty(raw.shape[:-1] + (3,))
    for i, lo in enumerate(starts):
        hi = starts[i + 1] if i + 1 < len(starts) else n
        try:
            omega[lo:hi] = _velocity_rows(raw, times, lo, hi, frame)
        except ValueError:
            _velocity(as_quaternions(q, "q"), times, frame)
            raise
    return omega


def _velocity_rows(raw: np.ndarray, times: np.ndarray, lo: int, hi: int, frame: str
                   ) -> np.ndarray:
    """Rows ``lo:hi`` of :func:`_velocity` from the samples ``lo - 1 .. hi`` (the
    samples ``0 .. 2`` and ``N - 3 .. N - 1`` for the end rows)."""
    n = len(times)
    a, b = max(lo - 1, 0), min(hi + 1, n)
    unit = as_quaternions(raw[a:b], "q")
    h = np.diff(times[a:b]).reshape((b - a - 1,) + (1,) * (unit.ndim - 1))
    conj = quaternion_conjugate(unit)
    chord = quaternion_to_rotvec(quaternion_multiply(conj[:-1], unit[1:]))  # chord_(a + j)
    omega = np.empty((hi - lo,) + unit.shape[1:-1] + (3,))
    i0, i1 = max(lo, 1) - a, min(hi, n - 1) - a  # the inside rows, indexed from a
    hp, hm = h[i0:i1], h[i0 - 1:i1 - 1]
    omega[i0 + a - lo:i1 + a - lo] = ((hm * hm * chord[i0:i1] + hp * hp * chord[i0 - 1:i1 - 1])
                                      / (hp * hm * (hp + hm)))
    if lo == 0:
        two_first = quaternion_to_rotvec(quaternion_multiply(conj[0], unit[2]))
        omega[0] = _one_sided(h[0], h[0] + h[1], chord[0], two_first)
    if hi == n:
        two_last = quaternion_to_rotvec(quaternion_multiply(conj[-1], unit[-3]))
        omega[-1] = _one_sided(-h[-1], -(h[-1] + h[-2]), -chord[-1], two_last)
    if frame == "space":
        omega = quaternion_rotate(unit[lo - a:hi - a], omega)
    return omega


def _one_sided(s1: np.ndarray, s2: np.ndarray, phi1: np.ndarray, phi2: np.ndarray
               ) -> np.ndarray:
    """``phi'(0)`` of the parabola through ``(0, 0)``, ``(s1, phi1)``, ``(s2, phi2)``."""
    return (s2 * s2 * phi1 - s1 * s1 * phi2) / (s1 * s2 * (s2 - s1))


# --------------------------------------------------------------------- integration


def integrate_angular_velocity(
    omega: Any,
    dt: Any,
    q0: Any = None,
    frame: str = "body",
    method: str = "exact",
) -> np.ndarray:
    """Orientations from angular-velocity samples (a gyroscope's output).

    ``omega[k]`` is the angular velocity at the time ``t_k``, with
    ``t_(k+1) - t_k = dt[k]``; the result holds the orientation at every ``t_k``,
    starting from ``q0``. Each step is one quaternion ``p_k`` applied on the right
    (body frame) or on the left (space frame): ``q_(k+1) = q_k p_k`` or ``p_k q_k``.

    Methods:

    - ``"exact"``: the exact solution for a rate held constant at ``omega[k]`` over
      each step (a zero-order hold, as for a gyroscope that reports the mean rate of
      each interval): ``p_k = exp(omega_k dt_k / 2)``. For samples of a smoothly
      varying rate, holding them is first-order accurate, like ``"euler"``.
    - ``"euler"``: ``p_k = 1 + dt_k/2 omega_k``, renormalised (forward Euler,
      first order).
    - ``"midpoint"``: the explicit midpoint rule, renormalised (second order).
    - ``"rk4"``: the classical Runge-Kutta method, renormalised (fourth order).

    The midpoint and RK4 stages need the rate in the middle of each step; it is
    interpolated by the cubic through the four nearest samples (the quadratic or the
    line for three or two samples), whose error ``O(h^4)`` keeps both methods at their
    order. The renormalisation of each step is exact for unit ``q_k``:
    ``(q_k p_k) / |q_k p_k| = q_k (p_k / |p_k|)``. Since every step is a product, all
    methods are vectorised: the step quaternions are computed for all samples at once
    and multiplied up by a chunked prefix product (no Python loop over the samples).
    The norm of the result drifts by about ``sqrt(N)`` ulp.

    Parameters
    ----------
    omega : array_like, shape (N, ..., 3)
        Angular-velocity samples (rad per unit time), time along the first axis.
    dt : float or array_like, shape (N - 1,)
        Positive time steps between consecutive samples.
    q0 : array_like, shape (..., 4), optional
        Initial orientation (normalised here; broadcasts against ``omega[0, ..., 0]``);
        the identity by default.
    frame : {"body", "space"}, optional
        The frame of ``omega``: ``"body"`` integrates ``q' = 1/2 q omega``,
        ``"space"`` integrates ``q' = 1/2 omega q``.
    method : {"exact", "euler", "midpoint", "rk4"}, optional

    Returns
    -------
    numpy.ndarray, shape (N, ..., 4)
        Unit quaternions, ``[0] == q0``; not canonicalised (the sequence is
        sign-continuous). ``"exact"`` and ``"euler"`` do not use ``omega[-1]``.

    Raises
    ------
    ValueError
        For NaN or infinite rates, ``dt <= 0``, ``dt`` of the wrong length, a wrong
        shape, an unknown frame or method.
    """
    _check_choice(frame, "frame", FRAMES)
    _check_choice(method, "method", METHODS)
    rates = as_vectors(omega, "omega")
    if rates.ndim < 2:
        raise ValueError(
            f"omega must have shape (N, ..., 3) with time along the first axis, got shape "
            f"{rates.shape}"
        )
    n = rates.shape[0]
    if n == 0:
        raise ValueError("omega must have at least one sample, got shape (0, ..., 3)")
    steps = _as_steps(dt, n - 1)
    batch = rates.shape[1:-1]
    start = np.array([1.0, 0.0, 0.0, 0.0]) if q0 is None else as_quaternions(q0, "q0")
    try:
        start = np.broadcast_to(start, batch + (4,))
    except ValueError:
        raise ValueError(
            f"q0 must broadcast to the batch shape {batch} of omega (shape "
            f"{rates.shape}), got shape {start.shape}"
        ) from None
    if frame == "space":
        # q' = 1/2 w q is the conjugate of the body-frame equation r' = 1/2 r (-w) for
        # r = q*, and every method commutes with conjugation: integrate that one.
        body = _integrate_body(rates, steps, quaternion_conjugate(start), method,
                               negate=True)
        # the conjugate in place: quaternion_conjugate negates x, y, z (w is -(-w))
        np.negative(body[..., 1:], out=body[..., 1:])
        return body
    return _integrate_body(rates, steps, start, method)


def _integrate_body(rates: np.ndarray, steps: np.ndarray, start: np.ndarray,
                    method: str, negate: bool = False) -> np.ndarray:
    """The body-frame integration of ``rates`` (of ``-rates`` if ``negate``)."""
    n = rates.shape[0]
    batch = rates.shape[1:-1]
    m = int(np.prod(batch, dtype=np.int64))
    seq = np.empty((n, m, 4))
    seq[0] = start.reshape(m, 4)
    if n > 1:
        h = steps.reshape((n - 1,) + (1,) * (rates.ndim - 1))
        if method in ("exact", "euler"):
            # Each step needs only its own rate: block by block along time, written
            # straight into seq (the same operations on each row, so the same bits).
            rows = max(1, BLOCK_ROWS // max(m, 1))
            for lo in range(0, n - 1, rows):
                hi = min(lo + rows, n - 1)
                part = rates[lo:hi + 1]
                seq[1 + lo:1 + hi] = _step_quaternions(
                    -part if negate else part, h[lo:hi], steps[lo:hi], method
                ).reshape(hi - lo, m, 4)
        else:  # the midpoint rates interpolate between neighbours: whole arrays
            seq[1:] = _step_quaternions(-rates if negate else rates, h, steps,
                                        method).reshape(n - 1, m, 4)
    return _prefix_products(seq, overwrite=True).reshape((n,) + batch + (4,))


def _step_quaternions(rates: np.ndarray, h: np.ndarray, steps: np.ndarray, method: str
                      ) -> np.ndarray:
    """``p_k`` of each step (body frame), shape ``(N - 1, ..., 4)``."""
    if method == "exact":
        return quaternion_exp(0.5 * h * rates[:-1])
    a1 = 0.5 * rates[:-1]  # the pure quaternion 1/2 omega at the start of the step
    if method == "euler":
        p = _pure(h * a1)
        p[..., 0] = 1.0
        return _normalized_steps(p, method)
    am = _pure(0.5 * _midpoint_rates(rates, steps))
    one = np.array([1.0, 0.0, 0.0, 0.0])
    k1 = _pure(a1)
    if method == "midpoint":
        # k1 = a1, k2 = (1 + h/2 k1) am, p = 1 + h k2
        k2 = quaternion_multiply(one + 0.5 * h * k1, am)
        return _normalized_steps(one + h * k2, method)
    ae = _pure(0.5 * rates[1:])
    k2 = quaternion_multiply(one + 0.5 * h * k1, am)
    k3 = quaternion_multiply(one + 0.5 * h * k2, am)
    k4 = quaternion_multiply(one + h * k3, ae)
    return _normalized_steps(one + h / 6.0 * (k1 + 2.0 * (k2 + k3) + k4), method)


def _normalized_steps(p: np.ndarray, method: str) -> np.ndarray:
    unit, norm = unit_rows(p)
    if np.any(norm == 0):  # a polynomial of a huge step can vanish
        raise ValueError(
            f"the {method!r} step quaternion vanished: dt is far too large for the rate "
            "(the method needs |omega| dt well below 1)"
        )
    return unit


def _midpoint_rates(rates: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """The rate at ``t_k + dt_k / 2`` for each step, by Lagrange interpolation through
    the (up to) four nearest samples."""
    n = rates.shape[0]
    width = min(4, n)
    times = np.concatenate([[0.0], np.cumsum(steps)])
    k = np.arange(n - 1)
    first = np.clip(k - 1, 0, n - width)
    nodes = first[:, None] + np.arange(width)  # (n - 1, width) sample indices
    # offsets of the nodes from the midpoint, computed from local differences
    mid = times[k] + 0.5 * steps
    x = times[nodes] - mid[:, None]
    weights = np.ones((n - 1, width))
    for i in range(width):
        for j in range(width):
            if i != j:
                weights[:, i] *= x[:, j] / (x[:, j] - x[:, i])
    shape = (n - 1,) + (1,) * (rates.ndim - 1)
    out = np.zeros((n - 1,) + rates.shape[1:])
    for i in range(width):
        out += weights[:, i].reshape(shape) * rates[nodes[:, i]]
    return out


# ------------------------------------------------------------- prefix products

#: Rows multiplied per NumPy call in the prefix product (cache-sized).
_SCAN_WIDTH = 8192


def _multiply_rows(out: np.ndarray, a: np.ndarray, b: np.ndarray) -> None:
    """``out = a b`` for ``(m, 4)`` rows of finite unit quaternions: the package's fast
    Hamilton product without its finiteness check (one BLAS call per product, which
    the scan's thousands of small products cannot afford: under load a threaded BLAS
    takes milliseconds per call)."""
    multiply_into(out, a, b)


def _prefix_products(seq: np.ndarray, overwrite: bool = False) -> np.ndarray:
    """Inclusive prefix products ``P[k] = seq[0] seq[1] ... seq[k]`` along axis 0 of a
    ``(n, m, 4)`` array (``m`` independent sequences).

    The ``n`` rows are cut into ``c`` chunks of ``L`` consecutive rows, laid out so
    that row ``j`` of every chunk is one contiguous ``(c m, 4)`` slab. A first pass
    multiplies up each chunk's total (``L`` NumPy calls of ``c m`` products), the
    totals' own prefix products come from a recursive call on ``(c, m, 4)``, and a
    second pass runs the prefix products inside each chunk, each chunk starting from
    the product of all chunks before it. About ``2 n m`` products in ``2 L`` calls,
    plus one transposing copy. With ``overwrite`` the result is written into ``seq``
    (so the peak is two arrays of its size), else into a new array.
    """
    n, m = seq.shape[:2]
    if n <= 1:
        return seq.copy()
    chunks = max(1, min(_SCAN_WIDTH // max(m, 1), n // 16))
    if chunks <= 1:
        out = np.empty_like(seq)
        out[0] = seq[0]
        for j in range(1, n):
            _multiply_rows(out[j], out[j - 1], seq[j])
        return out
    length = -(-n // chunks)
    # slabs[j] holds row j of every chunk (the rows past n are the identity), written
    # through a transposed view: no padded copy of seq.
    slabs = np.empty((length, chunks * m, 4))
    by_chunk = slabs.reshape(length, chunks, m, 4).transpose(1, 0, 2, 3)
    full, rest = divmod(n, length)
    by_chunk[:full] = seq[: full * length].reshape(full, length, m, 4)
    if rest:
        by_chunk[full, :rest] = seq[full * length :]
        by_chunk[full, rest:] = (1.0, 0.0, 0.0, 0.0)
        full += 1
    by_chunk[full:] = (1.0, 0.0, 0.0, 0.0)
    totals = slabs[0].copy()
    spare = np.empty_like(totals)
    for j in range(1, length):
        _multiply_rows(spare, totals, slabs[j])
        totals, spare = spare, totals
    before = _prefix_products(totals.reshape(chunks, m, 4))  # inclusive over chunks
    # chunk i > 0 starts from the product of the chunks before it; each result row j
    # goes back into seq (rows j, j + length, ...), which is no longer needed
    out = seq if overwrite else np.empty((n, m, 4))
    prev, cur = totals, spare
    prev[:m] = slabs[0, :m]
    _multiply_rows(prev[m:], before[:-1].reshape(-1, 4), slabs[0, m:])
    for j in range(length):
        if j:
            _multiply_rows(cur, prev, slabs[j])
            prev, cur = cur, prev
        count = len(range(j, n, length))
        out[j::length] = prev.reshape(chunks, m, 4)[:count]
    return out


# ------------------------------------------------------------------ Jacobians


def _jacobian_blocks(fn: Any, v: Any) -> np.ndarray:
    """``fn(v)`` (a ``(..., 3, 3)`` Jacobian of rotation vectors) block by block: the
    coefficients and the nine entries are arrays of the batch size. The errors are
    those of ``fn`` on the whole input."""
    try:
        vec = _kernels.prepare(v, "v", (3,))
    except (TypeError, ValueError):
        return fn(v)
    return blockwise(fn, [vec], [(3,)], [(3, 3)])


def _axis_and_angle(v: Any) -> tuple[np.ndarray, np.ndarray]:
    vec = as_vectors(v, "v")
    return unit_rows(vec)  # zero vectors give a zero axis (and every term below is 0)


def _jacobian_coefficients(theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(1 - cos t) / t`` and ``1 - sin(t) / t`` (series below 1, closed forms above)."""
    with np.errstate(over="ignore"):  # _sinc squares its argument for its series
        a1 = theta * _one_minus_cos_over_square(theta)
        small = theta < _SERIES_MAX
        tiny = np.where(small, theta, 0.0)
        series = tiny * tiny * _t_minus_sin_over_cube(tiny)
        a2 = np.where(small, series, 1.0 - _sinc(np.where(small, 1.0, theta)))
    return a1, a2


def _inverse_coefficient(theta: np.ndarray) -> np.ndarray:
    """``1 - (t/2) cot(t/2)`` for ``0 <= t < 2 pi``."""
    small = theta < _SERIES_MAX
    t2 = theta * theta
    series = np.zeros_like(theta)
    for c in reversed(_COT_SERIES):
        series = (series + c) * t2
    half = 0.5 * np.where(small, 1.0, theta)
    return np.where(small, series, 1.0 - half / np.tan(half))


def so3_left_jacobian(v: Any) -> np.ndarray:
    """Left Jacobian of the exponential map of SO(3).

    ``J_l(v) = I + (1 - cos t)/t^2 [v]x + (t - sin t)/t^3 [v]x^2`` with ``t = |v|``,
    the matrix with ``exp(v + dv) = exp(J_l(v) dv) exp(v) + O(|dv|^2)``: it takes a
    change of the rotation vector to the rotation it adds on the left (in the space
    frame). Also ``J_l(v) v = v``, ``J_l(v) = J_r(v)^T = J_r(-v)`` and
    ``J_l(v) = R(v) J_r(v)``, and ``d/dt exp(v(t)) = [J_l(v) v']x exp(v)``.
    Exactly ``I`` at ``v = 0``; Taylor series below ``|v| = 1``; every ``v`` is allowed.

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Rotation vectors (radians, any length).

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
    """
    return _jacobian_blocks(_left_jacobian, v)


def _left_jacobian(v: Any) -> np.ndarray:
    u, theta = _axis_and_angle(v)
    a1, a2 = _jacobian_coefficients(theta)
    return identity_plus_hat_terms(u, a1, a2)


def so3_right_jacobian(v: Any) -> np.ndarray:
    """Right Jacobian of the exponential map of SO(3).

    ``J_r(v) = I - (1 - cos t)/t^2 [v]x + (t - sin t)/t^3 [v]x^2`` with ``t = |v|``,
    the matrix with ``exp(v + dv) = exp(v) exp(J_r(v) dv) + O(|dv|^2)``: it takes a
    change of the rotation vector to the rotation it adds on the right (in the body
    frame); so the body angular velocity of ``exp(v(t))`` is ``J_r(v) v'``. Also
    ``J_r(v) = J_l(-v) = J_l(v)^T`` and ``J_r(v) v = v``. Exactly ``I`` at ``v = 0``.

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Rotation vectors (radians, any length).

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
    """
    return _jacobian_blocks(_right_jacobian, v)


def _right_jacobian(v: Any) -> np.ndarray:
    u, theta = _axis_and_angle(v)
    a1, a2 = _jacobian_coefficients(theta)
    return identity_plus_hat_terms(u, -a1, a2)


def _inverse_axis_angle(v: Any, name: str) -> tuple[np.ndarray, np.ndarray]:
    u, theta = _axis_and_angle(v)
    if np.any(theta >= 2.0 * np.pi):
        worst = float(np.max(theta))
        raise ValueError(
            f"{name} is defined for |v| < 2 pi (the Jacobian is singular at |v| = 2 pi), "
            f"got |v| = {worst!r}; the rotation vector of the same rotation with "
            "|v| <= pi is quaternion_to_rotvec(rotvec_to_quaternion(v))"
        )
    return u, theta


def so3_left_jacobian_inverse(v: Any) -> np.ndarray:
    """Inverse of :func:`rot3d.so3_left_jacobian`.

    ``J_l(v)^-1 = I - 1/2 [v]x + (1 - (t/2) cot(t/2))/t^2 [v]x^2`` with ``t = |v|``:
    ``log(exp(dw) exp(v)) = v + J_l(v)^-1 dw + O(|dw|^2)``. The coefficient of
    ``[v]x^2`` is ``1/12 + t^2/720 + ...`` near 0 (evaluated by its series below
    ``t = 1``) and ``1/pi^2`` at ``t = pi``; it diverges at ``t = 2 pi``, where
    ``J_l`` is singular.

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Rotation vectors with ``|v| < 2 pi``.

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        If some ``|v| >= 2 pi``.
    """
    return _jacobian_blocks(_left_jacobian_inverse, v)


def _left_jacobian_inverse(v: Any) -> np.ndarray:
    u, theta = _inverse_axis_angle(v, "so3_left_jacobian_inverse")
    return identity_plus_hat_terms(u, -0.5 * theta, _inverse_coefficient(theta))


def so3_right_jacobian_inverse(v: Any) -> np.ndarray:
    """Inverse of :func:`rot3d.so3_right_jacobian`.

    ``J_r(v)^-1 = I + 1/2 [v]x + (1 - (t/2) cot(t/2))/t^2 [v]x^2`` with ``t = |v|``:
    ``log(exp(v) exp(dw)) = v + J_r(v)^-1 dw + O(|dw|^2)``, so the rotation vector of
    a body moving with body angular velocity ``omega`` changes as
    ``v' = J_r(v)^-1 omega``. Equal to ``J_l(-v)^-1`` and to ``(J_l(v)^-1)^T``.

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Rotation vectors with ``|v| < 2 pi``.

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        If some ``|v| >= 2 pi``.
    """
    return _jacobian_blocks(_right_jacobian_inverse, v)


def _right_jacobian_inverse(v: Any) -> np.ndarray:
    u, theta = _inverse_axis_angle(v, "so3_right_jacobian_inverse")
    return identity_plus_hat_terms(u, 0.5 * theta, _inverse_coefficient(theta))


# ------------------------------------------------------------ signs, plus, minus


def quaternion_unflip(q: Any, axis: int = 0) -> np.ndarray:
    """The sign-continuous version of a sequence of quaternions.

    ``q`` and ``-q`` are the same rotation, so a sequence converted from matrices or
    Euler angles (canonical, ``w >= 0``) can jump to the antipode between neighbours,
    which breaks interpolation, averaging and differentiation of the components. This
    flips signs along ``axis`` so that consecutive quaternions have a non-negative dot
    product, keeping the sign of the first one: ``out[k] = s_k q[k]`` with
    ``s_0 = 1`` and ``s_k = s_(k-1) sign(q[k-1] . q[k])`` (a cumulative product of
    signs, no loop). Every rotation is unchanged.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions (normalised here).
    axis : int, optional
        The axis of ``q`` along which the sequence runs; any axis but the last
        (component) one. ``0`` by default; ``-2`` is the last batch axis.

    Returns
    -------
    numpy.ndarray, the shape of ``q``
        Unit quaternions with ``out[k] . out[k+1] >= 0`` along ``axis``.

    Raises
    ------
    ValueError
        For an axis out of range or the component axis, a zero, NaN or infinite
        quaternion, or a wrong shape.
    """
    unit = as_quaternions(q, "q")
    if isinstance(axis, bool) or not isinstance(axis, (int, np.integer)):
        raise TypeError(f"axis must be an integer, got {type(axis).__name__}")
    nd = unit.ndim
    if nd < 2:
        raise ValueError(
            f"q must be a sequence of quaternions, shape (N, ..., 4); got shape {unit.shape}"
        )
    ax = int(axis) + nd if axis < 0 else int(axis)
    if not 0 <= ax < nd - 1:
        raise ValueError(
            f"axis must index a batch axis of q (shape {unit.shape}): one of "
            f"{-nd}..{nd - 2}, not the last (component) axis; got {axis}"
        )
    seq = np.moveaxis(unit, ax, 0)
    if seq.shape[0] < 2:
        return unit.copy()
    dots = np.einsum("...i,...i->...", seq[:-1], seq[1:])
    signs = np.ones(seq.shape[:-1])
    signs[1:] = np.cumprod(np.where(dots < 0, -1.0, 1.0), axis=0)
    return np.moveaxis(seq * signs[..., None], 0, ax)


def quaternion_plus(q: Any, v: Any, frame: str = "body") -> np.ndarray:
    """The "plus" operator of SO(3): ``q (+) v = q exp(v)`` (body frame, the default)
    or ``exp(v) q`` (space frame), with ``exp(v)`` the rotation by ``|v|`` about ``v``.

    Defining identity (Sola, Deray and Atchuthan 2018): ``q (+) (p (-) q) = p``, see
    :func:`rot3d.quaternion_minus`. The product is taken with ``exp(v)`` itself, not
    its canonical sign, so ``q (+) v`` is continuous in ``v``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Orientations (normalised here).
    v : array_like, shape (..., 3)
        Rotation vectors (radians, in the body frame of ``q`` or the space frame);
        they broadcast against ``q``.
    frame : {"body", "space"}, optional

    Returns
    -------
    numpy.ndarray, shape (..., 4)
    """
    _check_choice(frame, "frame", FRAMES)
    return _pair_blocks(lambda a, b: _plus(a, b, frame), q, v, ["q", "v"], (4,), (3,), (4,))


def _plus(q: Any, v: Any, frame: str) -> np.ndarray:
    unit = as_quaternions(q, "q")
    vec = as_vectors(v, "v")
    broadcast_batch([unit.shape[:-1], vec.shape[:-1]], ["q", "v"])
    step = quaternion_exp(0.5 * vec)
    if frame == "body":
        return quaternion_multiply(unit, step)
    return quaternion_multiply(step, unit)


def _pair_blocks(fn: Any, x: Any, y: Any, names: list[str], core_x: tuple[int, ...],
                 core_y: tuple[int, ...], core_out: tuple[int, ...]) -> np.ndarray:
    """``fn(x, y)`` block by block (its normalised copies and products are arrays of
    the batch size); the errors, and small batches, are those of ``fn`` itself."""
    try:
        a = _kernels.prepare(x, names[0], core_x)
        b = _kernels.prepare(y, names[1], core_y)
        np.broadcast_shapes(a.shape[: a.ndim - len(core_x)], b.shape[: b.ndim - len(core_y)])
    except (TypeError, ValueError):
        return fn(x, y)
    return blockwise(fn, [a, b], [core_x, core_y], [core_out], names=names)


def quaternion_minus(p: Any, q: Any, frame: str = "body") -> np.ndarray:
    """The "minus" operator of SO(3): ``p (-) q = log(q^-1 p)`` (body frame, the
    default) or ``log(p q^-1)`` (space frame), a rotation vector with ``|v| <= pi``.

    Defining identity: ``q (+) (p (-) q) = p`` as rotations (``+-p``), see
    :func:`rot3d.quaternion_plus`; ``|p (-) q|`` is the geodesic distance
    :func:`rot3d.quaternion_distance`.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Orientations (normalised here); they broadcast.
    frame : {"body", "space"}, optional

    Returns
    -------
    numpy.ndarray, shape (..., 3)
    """
    _check_choice(frame, "frame", FRAMES)
    return _pair_blocks(lambda a, b: _minus(a, b, frame), p, q, ["p", "q"], (4,), (4,), (3,))


def _minus(p: Any, q: Any, frame: str) -> np.ndarray:
    a = as_quaternions(p, "p")
    b = quaternion_conjugate(as_quaternions(q, "q"))
    broadcast_batch([a.shape[:-1], b.shape[:-1]], ["p", "q"])
    relative = quaternion_multiply(b, a) if frame == "body" else quaternion_multiply(a, b)
    return quaternion_to_rotvec(relative)

