"""Numerical helpers shared by the representation modules: ``sin(x) / x`` at every
argument (arrays, scratch rows and Python floats, with the same operations), unit axes and
the sign convention of axes at a half turn. They know no representation."""

from __future__ import annotations

from typing import Any

import numpy as np

from rot3d._checks import as_angles, as_vectors, broadcast_batch, unit_rows

_mul, _add, _sub, _div = np.multiply, np.add, np.subtract, np.divide

# Below this argument the Taylor polynomials are exact to float64 precision
# (the first neglected term of sin(x)/x is x**6/5040 < 1e-28).
_TAYLOR_MAX = 1e-4

#: Above this argument (2**200) the series terms of :func:`_sinc` (x**4 / 120) overflow:
#: ``sin(x) / x`` directly.
_SINC_HUGE = 2.0**200


def _sinc(x: np.ndarray) -> np.ndarray:
    """``sin(x) / x`` (unnormalised sinc), accurate for every ``x`` including 0.

    ``sin(x)`` is evaluated as ``2 t / (1 + t^2)`` with ``t = tan(x / 2)``: NumPy's
    float64 ``tan`` is vectorised and its ``sin`` is not (a fifth of the time here). The
    fraction is accurate to a few ulp for every ``x``: at a pole of ``t`` (``x`` an odd
    multiple of pi) the double nearest ``x / 2`` keeps ``t`` finite (1.6e16 near pi), and
    ``2 / t`` is then the sine of that double.
    """
    small = np.abs(x) < _TAYLOR_MAX
    huge = np.abs(x) > _SINC_HUGE
    if np.any(huge):  # x**4 / 120 (unused) and (1 + t^2) x overflow: sin(x) / x
        ordinary = np.where(huge, 1.0, x)
        return np.where(huge, np.sin(x) / np.where(huge, x, 1.0), _sinc(ordinary))
    x2 = x * x
    safe = np.where(small, 1.0, x)
    t = np.tan(0.5 * safe)
    return np.where(small, 1.0 - x2 / 6.0 * (1.0 - x2 / 20.0), (t + t) / ((1.0 + t * t) * safe))


def _one_minus_cos_over_square(x: np.ndarray) -> np.ndarray:
    """``(1 - cos x) / x**2`` without cancellation: ``0.5 * sinc(x/2)**2``."""
    s = _sinc(0.5 * x)
    return 0.5 * s * s


def _canonical_axes(u: np.ndarray) -> np.ndarray:
    """Flip ``(..., 3)`` vectors so that their first non-zero component is positive."""
    nonzero = u != 0
    first = np.argmax(nonzero, axis=-1)[..., None]
    lead = np.take_along_axis(u, first, axis=-1)
    return np.where(lead < 0, -u, u)


def _unit_axes(axis: Any, angle: Any) -> tuple[np.ndarray, np.ndarray]:
    """Validate and normalise axes; a zero axis is allowed only with a zero angle (it then
    stands for the identity and is replaced by ``[0, 0, 1]``)."""
    theta = as_angles(angle, "angle")
    unit, norm = unit_rows(as_vectors(axis, "axis"))
    broadcast_batch([unit.shape[:-1], theta.shape], ["axis", "angle"])
    zero = norm == 0
    if np.any(zero):
        zero, theta_b = np.broadcast_arrays(zero, theta)
        if np.any(zero & (theta_b != 0)):
            raise ValueError(
                "axis contains a zero vector paired with a non-zero angle: a rotation axis "
                "needs a direction"
            )
        unit = np.where(norm[..., None] == 0, np.array([0.0, 0.0, 1.0]), unit)
    return unit, theta


def sinc_into(x: np.ndarray, out: np.ndarray, tmp: np.ndarray) -> None:
    """``_sinc(x)`` into ``out`` with the same operations (``tmp`` is ``(2, m)``
    scratch; ``out`` may be ``x``; ``x`` finite). The rows below :data:`_TAYLOR_MAX`
    (zero and small angles, common in real data) are replaced by their series after the
    vectorised formula, so that they cost a gather and a scatter, not the whole-array
    code for the block."""
    np.abs(x, out=tmp[0])
    largest = tmp[0].max()
    if largest > _SINC_HUGE:
        np.copyto(out, _sinc(x))
        return
    if largest < _TAYLOR_MAX:  # all small (gyroscope increments): the series alone
        x2, u = tmp[1], tmp[0]
        _mul(x, x, out=x2)
        _div(x2, 20.0, out=u)
        _sub(1.0, u, out=u)
        _div(x2, 6.0, out=x2)
        _mul(x2, u, out=x2)
        _sub(1.0, x2, out=out)  # 1 - x2 / 6 (1 - x2 / 20), as _sinc
        return
    small = np.less(tmp[0], _TAYLOR_MAX) if tmp[0].min() < _TAYLOR_MAX else None
    x_small = x[small] if small is not None else None  # before out (maybe x) is written
    t, den = tmp
    _mul(x, 0.5, out=t)
    np.tan(t, out=t)
    _mul(t, t, out=den)
    _add(1.0, den, out=den)
    _mul(den, x, out=den)
    _add(t, t, out=t)
    if x_small is None:
        _div(t, den, out=out)
        return
    with np.errstate(invalid="ignore"):  # 0 / 0 at x = 0: replaced by the series
        _div(t, den, out=out)
    x2 = x_small * x_small
    out[small] = 1.0 - x2 / 6.0 * (1.0 - x2 / 20.0)


def _single_sinc(x: float) -> float:
    """:func:`_sinc` for one float."""
    if abs(x) < _TAYLOR_MAX:
        x2 = x * x
        return 1.0 - x2 / 6.0 * (1.0 - x2 / 20.0)
    if abs(x) > _SINC_HUGE:  # as the array code
        return float(np.sin(x)) / x
    t = float(np.tan(0.5 * x))
    return (t + t) / ((1.0 + t * t) * x)


def _single_canonical_axis(a: list[float]) -> list[float]:
    """:func:`_canonical_axes` for one vector of Python floats."""
    for value in a:
        if value != 0:
            return [-x for x in a] if value < 0 else a
    return a
