"""Euler angles: all 12 axis sequences, intrinsic and extrinsic, and gimbal lock.

Conventions
-----------
``seq`` is a string of three lower-case letters of ``"xyz"`` with no two neighbours
equal: the six Tait-Bryan sequences (three distinct axes, such as ``"xyz"``) and the six
proper Euler sequences (first axis == last axis, such as ``"zxz"``), listed in
:data:`rot3d.EULER_SEQUENCES`. ``angles[..., k]`` is always the angle about the axis
``seq[k]``, in radians.

``extrinsic`` is a required keyword, because both readings of a sequence are common:

- ``extrinsic=True``: the rotations are about the **fixed** axes, applied in the order
  of ``seq``. Angles ``(a, b, c)`` with ``seq="xyz"`` mean ``R = Rz(c) @ Ry(b) @ Rx(a)``
  (the roll-pitch-yaw matrix ``R = Rz(yaw) Ry(pitch) Rx(roll)``; scipy's ``"xyz"``).
- ``extrinsic=False``: the rotations are about the **moving** (body) axes. Angles
  ``(a, b, c)`` with ``seq="xyz"`` mean ``R = Rx(a) @ Ry(b) @ Rz(c)`` (scipy's ``"XYZ"``).

Angles returned by :func:`rot3d.matrix_to_euler` and :func:`rot3d.quaternion_to_euler`
lie in ``(-pi, pi]`` for the first and third angle; the middle angle lies in
``[-pi/2, pi/2]`` for Tait-Bryan sequences and in ``[0, pi]`` for proper Euler
sequences. At gimbal lock (middle angle at ``+-pi/2``, respectively ``0`` or ``pi``) the
first and third axes coincide and only the sum or difference of their angles is
determined: the third angle is set to 0, the first one carries the whole rotation about
that axis, and a :class:`rot3d.GimbalLockWarning` is issued.
"""

from __future__ import annotations

import functools
import operator
import warnings
from collections.abc import Callable, Sequence
from typing import Any, ParamSpec, TypeVar

import numpy as np

from rot3d import _kernels
from rot3d._blocks import blockwise, columns, map_rows, small_batches
from rot3d._checks import (
    angles_in_radians,
    as_float_array,
    as_quaternions,
    check_flag,
    check_trailing_shape,
)
from rot3d._dtypes import keeps_float32
from rot3d.quaternion import (
    canonical_columns_into,
    matrix_to_quaternion,
    single_canonical,
    single_unit_quaternion,
)

__all__ = [
    "EULER_SEQUENCES",
    "GIMBAL_LOCK_TOLERANCE",
    "GimbalLockWarning",
    "euler_to_matrix",
    "euler_to_quaternion",
    "matrix_to_euler",
    "quaternion_to_euler",
]

#: The 12 valid axis sequences: six Tait-Bryan, then six proper Euler.
EULER_SEQUENCES: tuple[str, ...] = (
    "xyz", "xzy", "yxz", "yzx", "zxy", "zyx",
    "xyx", "xzx", "yxy", "yzy", "zxz", "zyz",
)  # fmt: skip

#: A rotation counts as gimbal locked when its middle angle is within this many
#: radians of a lock value (+-pi/2, or 0 and pi). Forcing the third angle to 0 there
#: moves the rotation by about this much, so the tolerance is kept small; it is still
#: more than a hundred times the rounding noise of the middle angle at an exact lock.
GIMBAL_LOCK_TOLERANCE = 1e-13

# Index of each axis in a scalar-first quaternion [w, x, y, z].
_COMPONENT = {"x": 1, "y": 2, "z": 3}

_P = ParamSpec("_P")
_T = TypeVar("_T")


class GimbalLockWarning(UserWarning):
    """Issued when Euler angles are extracted from a rotation at gimbal lock.

    At gimbal lock the first and third rotation axes coincide, so infinitely many
    angle triples describe the same rotation. rot3d then sets the third angle to 0 and
    lets the first angle carry the whole rotation about the common axis; the returned
    angles still reproduce the rotation.
    """


def _requires_extrinsic(func: Callable[_P, _T]) -> Callable[_P, _T]:
    """Make a missing ``extrinsic`` keyword a TypeError that explains the choice."""

    @functools.wraps(func)
    def wrapper(*args: _P.args, **kwargs: _P.kwargs) -> _T:
        if "extrinsic" not in kwargs:
            raise TypeError(
                f"{func.__name__}() needs the keyword argument extrinsic=True (rotations "
                "about the fixed axes, in the order of seq) or extrinsic=False (about the "
                "moving axes); there is no default because both conventions are common"
            )
        return func(*args, **kwargs)

    return wrapper


def _check_sequence(seq: Any) -> str:
    """Return ``seq`` if it is one of :data:`rot3d.EULER_SEQUENCES`, else raise."""
    if not isinstance(seq, str):
        raise TypeError(
            f"seq must be a string of three axis letters such as 'xyz', got {type(seq).__name__}"
        )
    if seq in EULER_SEQUENCES:
        return seq
    valid = ", ".join(EULER_SEQUENCES)
    if seq.lower() in EULER_SEQUENCES:
        raise ValueError(
            f"Euler sequence {seq!r} has upper-case letters; rot3d takes lower-case axes "
            "only and sets the convention with the extrinsic keyword (scipy's upper-case "
            f"intrinsic {seq.upper()!r} is seq={seq.lower()!r}, extrinsic=False)"
        )
    if len(seq) != 3:
        defect = f"it has {len(seq)} letters, not 3"
    elif any(letter not in "xyz" for letter in seq):
        defect = "its letters must be axes 'x', 'y' or 'z'"
    else:
        defect = "two neighbouring axes are equal (a rotation about the same axis twice)"
    raise ValueError(f"unknown Euler sequence {seq!r}: {defect}; valid sequences are {valid}")


def _check_extrinsic(extrinsic: Any) -> bool:
    if not isinstance(extrinsic, (bool, np.bool_)):
        raise TypeError(
            f"extrinsic must be True (fixed axes) or False (moving axes), "
            f"got {type(extrinsic).__name__} {extrinsic!r}"
        )
    return bool(extrinsic)


def _as_euler_angles(angles: Any) -> np.ndarray:
    return check_trailing_shape(as_float_array(angles, "angles"), (3,), "angles")


@_requires_extrinsic
@keeps_float32("angles")
@small_batches((3,), rows=2)
def euler_to_matrix(
    angles: Any, seq: str, *, extrinsic: bool, degrees: bool = False
) -> np.ndarray:
    """Rotation matrices from Euler angles.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Angles in radians; ``angles[..., k]`` is about the axis ``seq[k]``.
    seq : str
        One of :data:`rot3d.EULER_SEQUENCES`, lower case, such as ``"xyz"`` or ``"zxz"``.
    extrinsic : bool
        Required. ``True``: rotations about the fixed axes, applied in the order of
        ``seq`` (``"xyz"`` gives ``R = Rz(c) @ Ry(b) @ Rx(a)``). ``False``: about the
        moving axes (``"xyz"`` gives ``R = Rx(a) @ Ry(b) @ Rz(c)``).

    degrees : bool, optional
        Keyword only. Angles in degrees instead of radians (default ``False``).

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        Rotation matrices acting on column vectors, ``v_rotated = R @ v``.

    Raises
    ------
    TypeError
        If ``extrinsic`` is missing or not a bool, or ``seq`` is not a string.
    ValueError
        For an unknown sequence, angles of the wrong shape, NaN or infinite angles.

    Examples
    --------
    >>> import numpy as np
    >>> from rot3d import euler_to_matrix
    >>> R = euler_to_matrix([np.pi / 2, 0.0, 0.0], "xyz", extrinsic=True)
    >>> # a quarter turn about x takes y to z
    >>> np.round(R @ [0.0, 1.0, 0.0], 12) + 0.0
    array([0., 0., 1.])
    """
    seq = _check_sequence(seq)
    extrinsic = _check_extrinsic(extrinsic)
    angles = angles_in_radians(angles, "angles", degrees)
    single = _kernels.single_floats_finite(angles, 3)
    if single is not None:
        cos_sin = [(float(np.cos(a)), float(np.sin(a))) for a in single]
        return np.array(_euler_entries("matrix", seq, extrinsic, cos_sin)).reshape(3, 3)
    arr = _kernels.prepare(angles, "angles", (3,))

    def kernel(out: np.ndarray, block: np.ndarray) -> None:
        if not _kernels.finite(block):
            _as_euler_angles(arr)  # raises the simple path's error
        cols = columns(block)
        cos_sin = [(np.cos(a), np.sin(a)) for a in cols]
        entries = _euler_entries("matrix", seq, extrinsic, cos_sin)
        o = np.empty((9, out.shape[0]))
        for row, entry in zip(o, entries, strict=True):
            row[...] = entry
        np.copyto(out, o.T)

    return map_rows(kernel, [arr], [(3,)], (3, 3))


_ZERO, _ONE = "0", "1"  # structural entries of the elementary matrices


def _elementary_entries(axis: str, c: Any, s: Any) -> list[list[Any]]:
    """The elementary rotation as a 3x3 nested list with structural zeros and ones (the
    layout of rot3d.matrix.rotation_matrix_x/y/z)."""
    a = "xyz".index(axis)
    i, j = [(1, 2), (2, 0), (0, 1)][a]
    M: list[list[Any]] = [[_ZERO] * 3 for _ in range(3)]
    M[a][a] = _ONE
    M[i][i] = c
    M[j][j] = c
    M[i][j] = -s
    M[j][i] = s
    return M


def _sparse_matmul(A: list[list[Any]], B: list[list[Any]]) -> list[list[Any]]:
    """``A @ B`` skipping the structural zeros and ones (works on floats and arrays)."""
    C: list[list[Any]] = [[_ZERO] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(3):
            terms = []
            for k in range(3):
                a, b = A[i][k], B[k][j]
                if a is _ZERO or b is _ZERO:
                    continue
                terms.append(b if a is _ONE else a if b is _ONE else a * b)
            if not terms:
                continue
            total = terms[0]
            for term in terms[1:]:
                total = (1.0 if total is _ONE else total) + (1.0 if term is _ONE else term)
            C[i][j] = total
    return C


def _euler_matrix_structure(seq: str, extrinsic: bool, cos_sin: list[tuple[Any, Any]]
                            ) -> list[Any]:
    """The nine entries (row-major) of the Euler rotation from the cosines and sines of
    the three angles, by the sparse products."""
    first, second, third = (_elementary_entries(seq[k], *cos_sin[k]) for k in range(3))
    # Fixed axes: each later rotation acts on the result, so it multiplies from the left.
    if extrinsic:
        M = _sparse_matmul(third, _sparse_matmul(second, first))
    else:
        M = _sparse_matmul(first, _sparse_matmul(second, third))
    return [0.0 if e is _ZERO else 1.0 if e is _ONE else e for row in M for e in row]


def _elementary_quaternion_entries(axis: str, c: Any, s: Any) -> list[Any]:
    """``cos(t/2) + sin(t/2) e_axis`` as a list ``[w, x, y, z]`` with structural
    zeros, from ``c = cos(t/2)`` and ``s = sin(t/2)``."""
    q: list[Any] = [c, _ZERO, _ZERO, _ZERO]
    q[_COMPONENT[axis]] = s
    return q


# The Hamilton product p q as, for each component of the result, the signed products
# p[i] q[j] summed in this order: a sparse statement of quaternion_multiply's formula,
# which skips the structural zeros of the elementary quaternions (the traced program
# makes one Euler rotation 44 -> 14 us; the complex-arithmetic product cannot skip them).
_HAMILTON = (
    ((1, 0, 0), (-1, 1, 1), (-1, 2, 2), (-1, 3, 3)),
    ((1, 0, 1), (1, 1, 0), (1, 2, 3), (-1, 3, 2)),
    ((1, 0, 2), (-1, 1, 3), (1, 2, 0), (1, 3, 1)),
    ((1, 0, 3), (1, 1, 2), (-1, 2, 1), (1, 3, 0)),
)


def _sparse_hamilton(p: list[Any], q: list[Any]) -> list[Any]:
    """The Hamilton product ``p q`` skipping the structural zeros (floats or arrays)."""
    out: list[Any] = []
    for terms in _HAMILTON:
        total: Any = _ZERO
        for sign, i, j in terms:
            if p[i] is _ZERO or q[j] is _ZERO:
                continue
            term = p[i] * q[j]
            if total is _ZERO:
                total = term if sign > 0 else -term
            else:
                total = total + term if sign > 0 else total - term
        out.append(total)
    return out


def _euler_quaternion_structure(seq: str, extrinsic: bool, cos_sin: list[tuple[Any, Any]]
                                ) -> list[Any]:
    """``[w, x, y, z]`` of the Euler rotation from the cosines and sines of the three
    half angles, by the sparse products of the elementary quaternions (in the order of
    the matrices of :func:`_euler_matrix_structure`)."""
    first, second, third = (_elementary_quaternion_entries(seq[k], *cos_sin[k])
                            for k in range(3))
    if extrinsic:
        q = _sparse_hamilton(third, _sparse_hamilton(second, first))
    else:
        q = _sparse_hamilton(first, _sparse_hamilton(second, third))
    return [0.0 if e is _ZERO else e for e in q]


_STRUCTURES = {"matrix": _euler_matrix_structure, "quaternion": _euler_quaternion_structure}


class _Traced:
    """A value that records the arithmetic done with it, as binary operations on slots
    of a value list (slots 0-5: the inputs; constants get slots of their own)."""

    __slots__ = ("program", "index")

    def __init__(self, program: dict, index: int) -> None:
        self.program, self.index = program, index

    def _slot(self, value: Any) -> int:
        if isinstance(value, _Traced):
            return value.index
        constants = self.program["constants"]
        constants.append(float(value))
        return -len(constants)  # constants are appended to the inputs at replay

    def _record(self, op: Callable[..., Any], a: Any, b: Any) -> _Traced:
        steps = self.program["steps"]
        steps.append((op, self._slot(a), self._slot(b)))
        return _Traced(self.program, 6 + len(steps) - 1)

    def __mul__(self, other: Any) -> _Traced:
        return self._record(operator.mul, self, other)

    def __add__(self, other: Any) -> _Traced:
        return self._record(operator.add, self, other)

    def __sub__(self, other: Any) -> _Traced:
        return self._record(operator.sub, self, other)

    def __radd__(self, other: Any) -> _Traced:
        return self._record(operator.add, other, self)

    def __neg__(self) -> _Traced:
        return self._record(operator.mul, self, -1.0)  # x * -1.0 == -x exactly


@functools.cache
def _euler_program(kind: str, seq: str, extrinsic: bool) -> tuple[tuple, tuple, tuple]:
    """The operations of the ``kind`` (``"matrix"`` or ``"quaternion"``) structure
    function for one sequence, recorded once: ``(steps, constants, outputs)``; inputs
    ``c0, s0, c1, s1, c2, s2``."""
    program: dict = {"steps": [], "constants": []}
    inputs = [_Traced(program, k) for k in range(6)]
    entries = _STRUCTURES[kind](seq, extrinsic, [(inputs[0], inputs[1]),
                                                 (inputs[2], inputs[3]),
                                                 (inputs[4], inputs[5])])
    outputs = [e.index if isinstance(e, _Traced) else inputs[0]._slot(e) for e in entries]
    n_steps, n_const = len(program["steps"]), len(program["constants"])

    def place(slot: int) -> int:  # value list: inputs, steps' results, then constants
        return 6 + n_steps + n_const + slot if slot < 0 else slot

    steps = tuple((op, place(a), place(b)) for op, a, b in program["steps"])
    constants = tuple(reversed(program["constants"]))  # slot -1 is the last one
    return steps, constants, tuple(place(s) for s in outputs)


def _euler_entries(kind: str, seq: str, extrinsic: bool, cos_sin: list[tuple[Any, Any]]
                   ) -> list[Any]:
    """The ``kind`` structure replayed from its recorded operations (the same operations
    in the same order, without re-deriving the sparse products)."""
    steps, constants, outputs = _euler_program(kind, seq, extrinsic)
    values = [v for pair in cos_sin for v in pair]
    values.extend([None] * len(steps))
    values.extend(constants)
    for k, (op, a, b) in enumerate(steps, start=6):
        values[k] = op(values[a], values[b])
    return [values[s] for s in outputs]


@_requires_extrinsic
@keeps_float32("angles")
@small_batches((3,), rows=2)
def euler_to_quaternion(
    angles: Any, seq: str, *, extrinsic: bool, degrees: bool = False
) -> np.ndarray:
    """Unit quaternions from Euler angles.

    The product of the three elementary quaternions
    ``cos(t/2) + sin(t/2) e_axis``, in the order of composition that ``extrinsic``
    selects (see :func:`rot3d.euler_to_matrix`).

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Angles in radians; ``angles[..., k]`` is about the axis ``seq[k]``.
    seq : str
        One of :data:`rot3d.EULER_SEQUENCES`.
    extrinsic : bool
        Required. ``True``: fixed axes, ``False``: moving axes.

    degrees : bool, optional
        Keyword only. Angles in degrees instead of radians (default ``False``).

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        Canonical scalar-first unit quaternions ``[w, x, y, z]`` with ``w >= 0``.

    Raises
    ------
    TypeError
        If ``extrinsic`` is missing or not a bool, or ``seq`` is not a string.
    ValueError
        For an unknown sequence, angles of the wrong shape, NaN or infinite angles.

    Examples
    --------
    >>> import numpy as np
    >>> from rot3d import euler_to_quaternion
    >>> yaw = [0.0, 0.0, np.pi / 2]
    >>> q = euler_to_quaternion(yaw, "xyz", extrinsic=True)
    >>> np.allclose(q, [np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)])
    True
    """
    seq = _check_sequence(seq)
    extrinsic = _check_extrinsic(extrinsic)
    angles = angles_in_radians(angles, "angles", degrees)
    single = _kernels.single_floats_finite(angles, 3)
    if single is not None:
        cos_sin = [(float(np.cos(h)), float(np.sin(h))) for h in (0.5 * a for a in single)]
        unit = single_canonical(_euler_entries("quaternion", seq, extrinsic, cos_sin))
        if unit is not None:  # always: the product of unit quaternions has norm ~1
            return unit
    arr = _kernels.prepare(angles, "angles", (3,))

    def kernel(out: np.ndarray, block: np.ndarray) -> None:
        if not _kernels.finite(block):
            _as_euler_angles(arr)  # raises the simple path's error
        half = np.multiply(0.5, columns(block))
        cos, sin = np.cos(half), np.sin(half)
        entries = _euler_entries("quaternion", seq, extrinsic,
                                 [(cos[k], sin[k]) for k in range(3)])
        canonical_columns_into(out, np.array(entries))

    return map_rows(kernel, [arr], [(3,)], (4,))


def _wrap_to_pi(angle: Any) -> Any:
    """Shift angles in [-2 pi, 2 pi] into (-pi, pi] by one turn where needed.

    Only out-of-range values are touched, so tiny angles keep their relative accuracy.
    """
    turn = 2.0 * np.pi
    return angle - turn * (angle > np.pi) + turn * (angle <= -np.pi)


def _quaternion_to_euler_unchecked(
    q: np.ndarray, seq: str, extrinsic: bool, stacklevel: int
) -> np.ndarray:
    """Euler angles of unit quaternions, with the gimbal-lock warning."""
    angles, locked = _euler_angles_and_locks(q, seq, extrinsic)
    _warn_gimbal_lock(locked, seq, stacklevel + 1)
    return angles


def _warn_gimbal_lock(locked: np.ndarray, seq: str, stacklevel: int) -> None:
    n_locked = int(np.count_nonzero(locked))
    if n_locked:
        total = locked.size
        which = "the rotation is" if locked.ndim == 0 else f"{n_locked} of {total} rotations are"
        warnings.warn(
            f"gimbal lock: {which} within {GIMBAL_LOCK_TOLERANCE:g} rad of the lock of the "
            f"{seq!r} sequence, where the first and third axes coincide; the third angle "
            "was set to 0 and the first angle carries the whole rotation about that axis",
            GimbalLockWarning,
            stacklevel=stacklevel + 1,
        )


def _single_euler_angles_and_locks(
    q: np.ndarray, i: int, j: int, k: int, proper: bool, sign: int, extrinsic: bool
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_euler_angles_and_locks` for one quaternion: the same operations on Python
    floats, with the ``hypot`` and ``atan2`` of NumPy (called on small arrays, so that the
    bits are those of a batch)."""
    w, qi, qj, qk = float(q[0]), float(q[i]), float(q[j]), sign * float(q[k])
    if proper:
        a, b, c, d = w, qi, qj, qk
    else:
        a, b, c, d = w - qj, qi + qk, qj + w, qk - qi
    norm_ab, norm_cd = np.hypot((a, c), (b, d)).tolist()
    low, high = min(norm_ab, norm_cd), max(norm_ab, norm_cd)
    if proper:
        y, x = norm_cd, norm_ab
        lock_near_low, lock_near_high = 0.0, np.pi
    else:
        total = norm_ab + norm_cd
        y, x = 4.0 * (w * qj - qi * qk), total * total
        lock_near_low, lock_near_high = -0.5 * np.pi, 0.5 * np.pi
    half_sum, half_diff, half_middle, half_distance = np.arctan2(
        (b, d, y, low), (a, c, x, high)).tolist()
    middle = 2.0 * half_middle
    first = half_sum - half_diff
    third = half_sum + half_diff
    near_low = norm_cd <= norm_ab
    locked = 2.0 * half_distance <= GIMBAL_LOCK_TOLERANCE
    if locked:
        whole = 2.0 * half_sum if near_low else 2.0 * half_diff
        if extrinsic:
            first, third = (whole if near_low else -whole), 0.0
        else:
            first, third = 0.0, whole
        middle = lock_near_low if near_low else lock_near_high
    if not proper:
        third = sign * third
    first = _wrap_to_pi(first)  # also for Python floats, with the same operations
    third = _wrap_to_pi(third)
    ordered = [first, middle, third] if extrinsic else [third, middle, first]
    return np.array(ordered), np.array(locked)


def _euler_angles_and_locks(
    q: np.ndarray, seq: str, extrinsic: bool
) -> tuple[np.ndarray, np.ndarray]:
    """Euler angles of unit quaternions ``q`` (..., 4), after Bernardes & Viollet (2022).

    The intrinsic sequence ``s0 s1 s2`` with angles ``(a, b, c)`` is the extrinsic
    sequence ``s2 s1 s0`` with angles ``(c, b, a)``, so the extrinsic formulas serve both.
    """
    axes = seq if extrinsic else seq[::-1]
    i, j, k = (_COMPONENT[axis] for axis in axes)
    proper = i == k
    if proper:
        k = 6 - i - j  # the axis missing from the sequence
    sign = (i - j) * (j - k) * (k - i) // 2  # +1 for a cyclic order of (i, j, k), else -1

    if q.shape == (4,):
        return _single_euler_angles_and_locks(q, i, j, k, proper, sign, extrinsic)
    w, qi, qj, qk = q[..., 0], q[..., i], q[..., j], sign * q[..., k]
    if proper:
        a, b, c, d = w, qi, qj, qk
    else:
        # The components of (1 + e_j) q: composing with a fixed quarter turn about axis j
        # turns the Tait-Bryan case into the proper one (the factor sqrt(2) is harmless).
        a, b, c, d = w - qj, qi + qk, qj + w, qk - qi
    norm_ab = np.hypot(a, b)
    norm_cd = np.hypot(c, d)
    half_sum = np.arctan2(b, a)  # (first + third) / 2 for the proper form
    half_diff = np.arctan2(d, c)  # (third - first) / 2 for the proper form

    if proper:
        middle = 2.0 * np.arctan2(norm_cd, norm_ab)
        lock_near_low, lock_near_high = 0.0, np.pi
    else:
        # 2 atan2(|cd|, |ab|) - pi/2, written so that a tiny middle angle keeps its
        # relative accuracy: |cd|^2 - |ab|^2 = 4 (w qj - qi qk), with qk signed as above.
        sin_like = 4.0 * (w * qj - qi * qk)
        middle = 2.0 * np.arctan2(sin_like, (norm_ab + norm_cd) ** 2)
        lock_near_low, lock_near_high = -0.5 * np.pi, 0.5 * np.pi

    first = half_sum - half_diff
    third = half_sum + half_diff

    # Distance of the middle angle from the nearest lock, from the well-conditioned side.
    near_low = norm_cd <= norm_ab
    distance = 2.0 * np.arctan2(np.minimum(norm_ab, norm_cd), np.maximum(norm_ab, norm_cd))
    locked = distance <= GIMBAL_LOCK_TOLERANCE
    n_locked = int(np.count_nonzero(locked))
    if n_locked:
        # Only first + third (near_low) or third - first (else) is determined; the
        # returned third angle is set to 0, which is `third` here for extrinsic sequences
        # and `first` for intrinsic ones (their angle order is reversed below).
        whole = np.where(near_low, 2.0 * half_sum, 2.0 * half_diff)
        if extrinsic:
            first = np.where(locked, np.where(near_low, whole, -whole), first)
            third = np.where(locked, 0.0, third)
        else:
            first = np.where(locked, 0.0, first)
            third = np.where(locked, whole, third)
        middle = np.where(locked, np.where(near_low, lock_near_low, lock_near_high), middle)
    if not proper:
        third = sign * third  # before wrapping, so that the range stays (-pi, pi]
    first = _wrap_to_pi(first)
    third = _wrap_to_pi(third)
    ordered = [first, middle, third] if extrinsic else [third, middle, first]
    return np.stack(ordered, axis=-1), locked


def _flips_to_canonical(q: Sequence[float]) -> bool:
    """True if ``-q`` is the canonical one of ``+-q`` (rot3d's rule, as
    :func:`rot3d.quaternion_canonical`: ``w > 0``, or ``w == 0`` and the first non-zero
    of ``x, y, z`` positive). ``q`` and ``-q`` canonicalise to the same bits (a zero ``w``
    of either sign included: ``-(-0.0)`` is ``+0.0``), hence give the same angles."""
    if q[0] != 0.0:
        return q[0] < 0.0
    return next((c for c in q[1:] if c != 0.0), 0.0) < 0.0


def _canonical_sign(unit: np.ndarray) -> np.ndarray:
    """The canonical one of ``+-unit`` for ``(..., 4)`` quaternions, by the rule of
    :func:`_flips_to_canonical` (the first-non-zero test runs only if some ``w`` is 0)."""
    flip = unit[..., 0] < 0
    zero_w = unit[..., 0] == 0
    if np.any(zero_w):
        vec = unit[..., 1:]
        lead = np.take_along_axis(vec, np.argmax(vec != 0, axis=-1)[..., None], axis=-1)
        flip |= zero_w & (lead[..., 0] < 0)
    return np.where(flip[..., None], -unit, unit)


@_requires_extrinsic
@keeps_float32("q")
@small_batches((4,), rows=4, warns=True)
def quaternion_to_euler(
    q: Any, seq: str, *, extrinsic: bool, degrees: bool = False
) -> np.ndarray:
    """Euler angles of unit quaternions, for any of the 12 sequences.

    The direct method of Bernardes and Viollet (2022, see References): a signed permutation of the
    quaternion components turns every sequence into one set of formulas that use
    ``atan2`` only, so the angles stay accurate near gimbal lock.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Scalar-first quaternions ``[w, x, y, z]``; non-unit input is normalised, and
        ``q`` and ``-q`` give bit-identical angles (both are first replaced by the
        canonical one of the pair, as :func:`rot3d.quaternion_canonical` chooses it,
        ``w == 0`` included).
    seq : str
        One of :data:`rot3d.EULER_SEQUENCES`.
    extrinsic : bool
        Required. ``True``: fixed axes, ``False``: moving axes (see
        :func:`rot3d.euler_to_matrix`).

    degrees : bool, optional
        Keyword only. Angles in degrees instead of radians (default ``False``).

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        ``angles[..., k]`` about ``seq[k]``. First and third angle in ``(-pi, pi]``;
        middle angle in ``[-pi/2, pi/2]`` (Tait-Bryan) or ``[0, pi]`` (proper Euler).
        float64, or float32 if ``q`` is a float32 array (computed in float64, rounded
        once).

    Warns
    -----
    GimbalLockWarning
        Once per call if any rotation has its middle angle within
        ``rot3d.euler.GIMBAL_LOCK_TOLERANCE`` (1e-13 rad) of a lock value. For those,
        the middle angle is returned as the exact lock value, the third angle is 0 and
        the first angle carries the rotation about the common axis.

    Raises
    ------
    TypeError
        If ``extrinsic`` is missing or not a bool, or ``seq`` is not a string.
    ValueError
        For an unknown sequence, a wrong shape, a zero or non-finite quaternion.

    References
    ----------
    E. Bernardes and S. Viollet, "Quaternion to Euler angles conversion: A direct,
    general and computationally efficient method", *PLoS ONE* 17(11): e0276302 (2022),
    https://doi.org/10.1371/journal.pone.0276302

    Examples
    --------
    >>> import numpy as np
    >>> from rot3d import euler_to_quaternion, quaternion_to_euler
    >>> q = euler_to_quaternion([0.1, 0.2, 0.3], "zxz", extrinsic=False)
    >>> angles = quaternion_to_euler(q, "zxz", extrinsic=False)
    >>> np.allclose(angles, [0.1, 0.2, 0.3])
    True
    """
    seq = _check_sequence(seq)
    extrinsic = _check_extrinsic(extrinsic)
    degrees = check_flag(degrees, "degrees")
    single = single_unit_quaternion(q)
    if single is not None:
        unit = np.array(single)
        unit = -unit if _flips_to_canonical(single) else unit  # q and -q: same bits
        angles = _quaternion_to_euler_unchecked(unit, seq, extrinsic, stacklevel=5)
        return np.rad2deg(angles) if degrees else angles
    arr = _kernels.prepare(q, "q", (4,))

    def angles_and_locks(block: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        unit = as_quaternions(block, "q")
        unit = _canonical_sign(unit)  # q and -q: bit-identical angles
        return _euler_angles_and_locks(unit, seq, extrinsic)

    angles, locked = blockwise(angles_and_locks, [arr], [(4,)], [(3,), ()])
    _warn_gimbal_lock(locked != 0, seq, stacklevel=5)
    return np.rad2deg(angles) if degrees else angles


@_requires_extrinsic
@keeps_float32("R")
@small_batches((3, 3), rows=2, warns=True)
def matrix_to_euler(
    R: Any, seq: str, *, extrinsic: bool, validate: bool = True, degrees: bool = False
) -> np.ndarray:
    """Euler angles of rotation matrices, for any of the 12 sequences.

    The matrix is converted to a quaternion by the largest-pivot method
    (:func:`rot3d.matrix_to_quaternion`) and the angles are read off it with the
    method of Bernardes and Viollet (2022, see References and
    :func:`rot3d.quaternion_to_euler`), which uses
    ``atan2`` only and is accurate near gimbal lock.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices (orthogonal with determinant +1 within the default
        tolerance).
    seq : str
        One of :data:`rot3d.EULER_SEQUENCES`.
    extrinsic : bool
        Required. ``True``: fixed axes, ``False``: moving axes (see
        :func:`rot3d.euler_to_matrix`).
    validate : bool, optional
        Keyword only. ``False`` skips the orthogonality and determinant checks of ``R``
        (see :func:`rot3d.matrix_to_quaternion`).

    degrees : bool, optional
        Keyword only. Angles in degrees instead of radians (default ``False``).

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        ``angles[..., k]`` about ``seq[k]``, such that
        ``euler_to_matrix(angles, seq, extrinsic=extrinsic)`` reproduces ``R``. First and
        third angle in ``(-pi, pi]``; middle angle in ``[-pi/2, pi/2]`` (Tait-Bryan) or
        ``[0, pi]`` (proper Euler).

    Warns
    -----
    GimbalLockWarning
        Once per call if any matrix is at gimbal lock; see :func:`rot3d.quaternion_to_euler`.

    Raises
    ------
    TypeError
        If ``extrinsic`` is missing or not a bool, or ``seq`` is not a string.
    ValueError
        For an unknown sequence, a wrong shape, or a matrix that is not a rotation.

    References
    ----------
    E. Bernardes and S. Viollet, "Quaternion to Euler angles conversion: A direct,
    general and computationally efficient method", *PLoS ONE* 17(11): e0276302 (2022),
    https://doi.org/10.1371/journal.pone.0276302

    Examples
    --------
    >>> import numpy as np
    >>> from rot3d import euler_to_matrix, matrix_to_euler
    >>> R = euler_to_matrix([0.3, -0.2, 1.0], "xyz", extrinsic=True)
    >>> angles = matrix_to_euler(R, "xyz", extrinsic=True)
    >>> np.allclose(angles, [0.3, -0.2, 1.0])
    True
    """
    seq = _check_sequence(seq)
    extrinsic = _check_extrinsic(extrinsic)
    degrees = check_flag(degrees, "degrees")
    validate = check_flag(validate, "validate")
    single = matrix_to_quaternion(R, validate=validate) if _is_one_matrix(R) else None
    if single is not None:
        angles = _quaternion_to_euler_unchecked(single, seq, extrinsic, stacklevel=5)
        return np.rad2deg(angles) if degrees else angles
    arr = _kernels.prepare(R, "R", (3, 3))

    def angles_and_locks(block: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # matrix_to_quaternion checks that R is a stack of rotation matrices
        q = matrix_to_quaternion(block, validate=validate)
        return _euler_angles_and_locks(q, seq, extrinsic)

    angles, locked = blockwise(angles_and_locks, [arr], [(3, 3)], [(3,), ()])
    _warn_gimbal_lock(locked != 0, seq, stacklevel=5)
    return np.rad2deg(angles) if degrees else angles


def _is_one_matrix(R: Any) -> bool:
    return type(R) is np.ndarray and R.shape == (3, 3)
