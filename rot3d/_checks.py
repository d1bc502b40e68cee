"""Input coercion and validation shared by every module of :mod:`rot3d`.

Every public function funnels its arguments through these helpers, so that bad input
gets the same clear wording everywhere: a :class:`TypeError` for something that is not
a real number array, a :class:`ValueError` that names the defect otherwise. Nothing here
uses ``assert`` (which ``python -O`` strips).
"""

from __future__ import annotations

import math
from itertools import chain
from typing import Any

import numpy as np

#: Default absolute tolerance for ``R.T @ R == I`` and ``det R == 1`` checks.
ORTHOGONALITY_ATOL = 1e-6

#: Default absolute tolerance for unitarity of SU(2) input.
UNITARITY_ATOL = 1e-6

#: Default absolute tolerance for antisymmetry of bivectors.
ANTISYMMETRY_ATOL = 1e-9

# Squared norms inside this range can be normalised directly; outside it the squares
# under- or overflow, and the vector is rescaled by its largest component first.
_SAFE_SQUARED_MIN = 1e-280
_SAFE_SQUARED_MAX = 1e280


def as_float_array(x: Any, name: str) -> np.ndarray:
    """Return ``x`` as a finite float64 array.

    Raises
    ------
    TypeError
        If ``x`` is not real numeric data (strings, objects, complex numbers, None).
    ValueError
        If ``x`` contains NaN or infinity.
    """
    arr = as_real_array(x, name)
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} contains NaN or infinite values")
    return arr


def as_complex_array(x: Any, name: str) -> np.ndarray:
    """Return ``x`` as a finite complex128 array (real input is accepted)."""
    reject_array_subclass(x, name)
    arr = np.asarray(x)
    if arr.dtype.kind == "b" or holds_bool(x, arr):
        raise TypeError(f"{name} must be an array of numbers, got a bool array (dtype bool)")
    if arr.dtype.kind not in "iufc":
        raise TypeError(f"{name} must be an array of numbers, got dtype {arr.dtype}")
    arr = arr.astype(np.complex128, copy=False)
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} contains NaN or infinite values")
    return arr


def broadcast_batch(shapes: Any, names: Any) -> tuple[int, ...]:
    """``np.broadcast_shapes(*shapes)`` for the batch shapes of the arguments ``names``;
    if they do not broadcast, a ValueError that names every argument with its batch
    shape (NumPy's own message numbers them ``arg 0``, ``arg 1``)."""
    shapes = [tuple(s) for s in shapes]
    distinct = {s for s in shapes if s}
    if len(distinct) <= 1:  # equal shapes and unbatched ones, without NumPy's 4 us
        return distinct.pop() if distinct else ()
    try:
        return np.broadcast_shapes(*shapes)
    except ValueError:
        listed = ", ".join(f"{n} has batch shape {s}" for n, s in zip(names, shapes,
                                                                         strict=True))
        raise ValueError(f"the batch shapes of {', '.join(names)} do not broadcast "
                         f"(the trailing component axes excluded): {listed}") from None


def check_trailing_shape(arr: np.ndarray, trailing: tuple[int, ...], name: str) -> np.ndarray:
    """Require ``arr.shape[-len(trailing):] == trailing``; return ``arr`` unchanged."""
    k = len(trailing)
    if arr.ndim < k or arr.shape[arr.ndim - k :] != trailing:
        want = "(..., " + ", ".join(str(t) for t in trailing) + ")"
        raise ValueError(f"{name} must have shape {want}, got shape {arr.shape}")
    return arr


def as_vectors(v: Any, name: str = "v", dim: int = 3) -> np.ndarray:
    """Finite float64 array of shape ``(..., dim)``."""
    return check_trailing_shape(as_float_array(v, name), (dim,), name)


def as_angles(angle: Any, name: str = "angle") -> np.ndarray:
    """Finite float64 array of any shape (angles in radians)."""
    return as_float_array(angle, name)


def safe_norm(v: np.ndarray) -> np.ndarray:
    """Euclidean norm of ``(..., n)`` vectors along the last axis that neither
    underflows nor overflows.

    Squares of components below about 1e-154 underflow to 0 in float64, so a naive
    ``sqrt(sum(v**2))`` calls a tiny but non-zero vector zero. The slow rescaled path
    runs only for the rows that need it (zero vectors are common, and the whole array
    would cost several passes), with the same operations on each row.
    """
    sq = squared_norm(v)
    norm = np.sqrt(sq)
    bad = (sq < _SAFE_SQUARED_MIN) | (sq > _SAFE_SQUARED_MAX)
    if bad.any():
        rows = v[bad]  # (k, n), also for one vector (a 0-d mask)
        scale = np.max(np.abs(rows), axis=-1)
        with np.errstate(invalid="ignore", divide="ignore"):
            scaled = rows / np.where(scale > 0, scale, 1.0)[:, None]
        with np.errstate(over="ignore"):  # a norm above the largest float is inf
            rescaled = scale * np.sqrt(np.sum(scaled * scaled, axis=-1))
        if norm.ndim == 0:
            return rescaled[0]
        norm[bad] = rescaled
    return norm


def normalize_rows(v: np.ndarray, name: str, what: str = "vector") -> np.ndarray:
    """Divide ``(..., n)`` vectors by their norms; a zero vector is an error."""
    unit, norm = unit_rows(v)
    if np.any(norm == 0):
        raise ValueError(f"{name} contains a zero {what}, which has no direction")
    return unit


def as_quaternions(q: Any, name: str = "q") -> np.ndarray:
    """Finite, non-zero quaternions of shape ``(..., 4)``, normalised to unit norm."""
    arr = check_trailing_shape(as_float_array(q, name), (4,), name)
    return normalize_rows(arr, name, what="quaternion")


def orthogonality_error(R: np.ndarray) -> np.ndarray:
    """Largest entry of ``|R^T R - I|`` for each matrix of a ``(..., n, n)`` stack."""
    n = R.shape[-1]
    if n == 3:
        return _orthogonality_error_3(R)
    gram = np.matmul(np.swapaxes(R, -1, -2), R)
    gram -= np.eye(n)
    return np.max(np.abs(gram), axis=(-2, -1))


def _orthogonality_error_3(R: np.ndarray) -> np.ndarray:
    # R^T R is symmetric: its six distinct entries are the dot products of the columns,
    # written out (a batched matmul of 3x3 matrices is slow and makes big temporaries).
    c = [(R[..., 0, j], R[..., 1, j], R[..., 2, j]) for j in range(3)]
    entries = []
    for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)):
        (a0, a1, a2), (b0, b1, b2) = c[i], c[j]
        entry = a0 * b0 + a1 * b1 + a2 * b2
        if i == j:
            entry -= 1.0
        entries.append(np.abs(entry))
    err = entries[0]
    for entry in entries[1:]:
        err = np.maximum(err, entry)
    return err


def determinant_3(R: np.ndarray) -> np.ndarray:
    """``det R`` of ``(..., 3, 3)`` matrices by cofactor expansion along the first row."""
    r00, r01, r02 = R[..., 0, 0], R[..., 0, 1], R[..., 0, 2]
    r10, r11, r12 = R[..., 1, 0], R[..., 1, 1], R[..., 1, 2]
    r20, r21, r22 = R[..., 2, 0], R[..., 2, 1], R[..., 2, 2]
    return (r00 * (r11 * r22 - r12 * r21) - r01 * (r10 * r22 - r12 * r20)
            + r02 * (r10 * r21 - r11 * r20))


def as_rotation_matrices(
    R: Any, name: str = "R", atol: float = ORTHOGONALITY_ATOL, dim: int = 3
) -> np.ndarray:
    """Finite ``(..., dim, dim)`` float64 rotation matrices, checked for ``R^T R = I`` and
    ``det R = +1`` within ``atol``.

    Raises
    ------
    ValueError
        For a wrong shape, a matrix that is not orthogonal within ``atol`` or a
        reflection (determinant -1). The message points to
        :func:`rot3d.nearest_rotation_matrix`.
    """
    arr = check_trailing_shape(as_float_array(R, name), (dim, dim), name)
    check_tolerance(atol, "atol")
    err = orthogonality_error(arr)
    if np.any(err > atol):
        worst = float(np.max(err))
        raise ValueError(
            f"{name} is not orthogonal: max |R^T R - I| = {worst:.3g} exceeds atol={atol:g}; "
            "use rot3d.nearest_rotation_matrix to project a noisy matrix onto SO(n)"
        )
    if dim == 3:
        det = determinant_3(arr)
    else:
        det = np.linalg.det(arr) if arr.size else np.ones(arr.shape[:-2])
    if np.any(det < 0):
        raise ValueError(
            f"{name} has determinant -1: it is a reflection (in O(n) but not SO(n)), "
            "not a rotation; rot3d.nearest_rotation_matrix returns the closest rotation"
        )
    return arr


def check_tolerance(atol: Any, name: str = "atol") -> float:
    """A tolerance must be a finite, non-negative real number (not a bool or a string,
    which ``float()`` would accept)."""
    if isinstance(atol, (bool, np.bool_, str, bytes)) or (
            isinstance(atol, np.ndarray) and atol.dtype.kind not in "iuf"):
        raise TypeError(f"{name} must be a real number, got {type(atol).__name__} {atol!r}")
    try:
        value = float(atol)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a real number, got {type(atol).__name__}") from None
    if not np.isfinite(value) or value < 0:
        raise ValueError(f"{name} must be finite and non-negative, got {atol!r}")
    return value


def check_inverse_finite(inv: np.ndarray, norm: np.ndarray, name: str) -> None:
    """ValueError if the computed inverse ``inv`` of elements of norm ``norm`` has
    overflowed (the input itself was finite and non-zero)."""
    if not np.isfinite(inv).all():
        worst = float(np.min(norm))
        raise ValueError(
            f"{name} has norm {worst:.3g}: its inverse, of norm 1/{worst:.3g}, exceeds the "
            "largest float64 (about 1.8e308) and is not representable"
        )


def check_flag(value: Any, name: str) -> bool:
    """A keyword that must be ``True`` or ``False`` (not ``0``, ``None`` or a string)."""
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {type(value).__name__} {value!r}")
    return bool(value)


def angles_in_radians(angle: Any, name: str, degrees: Any) -> Any:
    """``angle`` as given, or converted from degrees to radians if ``degrees`` is True.

    ``degrees`` is checked with :func:`check_flag`; the conversion checks the type of
    ``angle`` (its finiteness is checked where the radians are used).
    """
    if check_flag(degrees, "degrees"):
        return np.deg2rad(as_float_array(angle, name))
    return angle


def check_dimension(n: Any, name: str = "n", minimum: int = 1) -> int:
    """An integer dimension ``>= minimum`` (bools are rejected)."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {type(n).__name__}")
    if n < minimum:
        raise ValueError(f"{name} must be at least {minimum}, got {n}")
    return int(n)


def as_generator(rng: Any) -> np.random.Generator:
    """SPEC 7: ``None``, an integer seed, a SeedSequence/BitGenerator or a Generator."""
    if isinstance(rng, np.random.Generator):
        return rng
    if isinstance(rng, np.random.RandomState):
        raise TypeError("rng must be None, an int seed or a numpy.random.Generator, "
                        "not a legacy RandomState")
    if rng is None or isinstance(rng, (int, np.integer, np.random.SeedSequence,
                                       np.random.BitGenerator)):
        if isinstance(rng, bool):
            raise TypeError("rng must be None, an int seed or a numpy.random.Generator, "
                            "not a bool")
        if isinstance(rng, (int, np.integer)) and rng < 0:
            raise ValueError(
                f"rng must be None, a non-negative int seed, a SeedSequence, a BitGenerator "
                f"or a numpy.random.Generator; got the negative seed {rng}"
            )
        return np.random.default_rng(rng)
    raise TypeError(
        f"rng must be None, an int seed or a numpy.random.Generator, got {type(rng).__name__}"
    )


def as_size(size: Any) -> tuple[int, ...]:
    """Normalise a NumPy-style ``size`` (None, an int or a tuple of ints) to a tuple."""
    if size is None:
        return ()
    if isinstance(size, (int, np.integer)) and not isinstance(size, bool):
        sizes: tuple[Any, ...] = (size,)
    elif isinstance(size, tuple):
        sizes = size
    else:
        raise TypeError(f"size must be None, an int or a tuple of ints, got {type(size).__name__}")
    out = []
    for s in sizes:
        if isinstance(s, bool) or not isinstance(s, (int, np.integer)):
            raise TypeError(f"size entries must be integers, got {type(s).__name__}")
        if s < 0:
            raise ValueError(f"size entries must be non-negative, got {s}")
        out.append(int(s))
    return tuple(out)


def as_real_array(x: Any, name: str) -> np.ndarray:
    """Return ``x`` as a float64 array, like ``as_float_array`` but letting NaN and
    infinity through (for predicates such as ``is_rotation_matrix`` that answer False)."""
    if type(x) is np.ndarray and x.dtype == np.float64:
        return x
    reject_array_subclass(x, name)
    try:
        arr = np.asarray(x)
    except ValueError as exc:  # ragged nested sequences
        raise ValueError(f"{name} must be a rectangular array of numbers: {exc}") from None
    if arr.dtype.kind == "c":
        raise TypeError(f"{name} must be real, got a complex array (dtype {arr.dtype})")
    if arr.dtype.kind == "b" or holds_bool(x, arr):
        raise TypeError(f"{name} must be an array of numbers, got a bool array (dtype bool); "
                        f"convert it explicitly, e.g. {name}.astype(float), if that is meant")
    if arr.dtype.kind not in "iuf":
        raise TypeError(f"{name} must be an array of real numbers, got dtype {arr.dtype}")
    return arr.astype(np.float64, copy=False)


_BOOL_TYPES = frozenset((bool, np.bool_))


def holds_bool(x: Any, arr: np.ndarray) -> bool:
    """True if ``x``, a (nested) list or tuple that NumPy converted to the numeric array
    ``arr``, has a bool among its entries: ``np.asarray([True, 0.0])`` is silently
    ``[1.0, 0.0]``, which a bool array is not. Anything but a list or tuple is False at
    once (array input pays nothing); a list is scanned by C-level iteration over its
    ``arr.ndim`` levels, without a Python loop over its entries."""
    if type(x) is not list and type(x) is not tuple or arr.dtype.kind not in "iufc":
        return False
    level: Any = x
    try:
        for _ in range(arr.ndim - 1):
            level = chain.from_iterable(level)
        return not _BOOL_TYPES.isdisjoint(map(type, level))
    except TypeError:  # an entry that is not iterable at its level (an array-like)
        return False


def reject_array_subclass(x: Any, name: str) -> None:
    """TypeError for the ndarray subclasses whose meaning NumPy arithmetic would drop:
    a masked array (its mask would be ignored) and ``np.matrix`` (always 2-D, and
    ``*`` is a matrix product). Other subclasses are converted by ``np.asarray``."""
    if isinstance(x, np.ma.MaskedArray):
        raise TypeError(f"{name} is a masked array, whose mask rot3d would ignore; pass "
                        f"{name}.filled(value), a plain ndarray, with the value that the "
                        "masked entries stand for")
    if isinstance(x, np.matrix):
        raise TypeError(f"{name} is a numpy.matrix, which is always 2-D; pass "
                        f"np.asarray({name}) (a plain ndarray)")


def as_square_matrices(x: Any, name: str, minimum: int = 1) -> np.ndarray:
    """Finite float64 array of shape ``(..., n, n)`` with ``n >= minimum``."""
    arr = as_float_array(x, name)
    if arr.ndim < 2 or arr.shape[-1] != arr.shape[-2] or arr.shape[-1] < minimum:
        raise ValueError(
            f"{name} must have shape (..., n, n) with n >= {minimum}, got shape {arr.shape}"
        )
    return arr


def as_antisymmetric_matrices(
    B: Any, name: str = "B", atol: float = ANTISYMMETRY_ATOL
) -> np.ndarray:
    """Finite ``(..., n, n)`` matrices with ``max |B + B^T| <= atol * max(1, max |B|)``
    for each matrix (a tolerance relative to the matrix scale), returned exactly
    antisymmetrised as ``(B - B^T) / 2``."""
    arr = as_square_matrices(B, name)
    tol = check_tolerance(atol, "atol")
    arr_t = np.swapaxes(arr, -1, -2)
    if arr.size:
        err = np.max(np.abs(arr + arr_t), axis=(-2, -1))
        scale = np.maximum(1.0, np.max(np.abs(arr), axis=(-2, -1)))
        if np.any(err > tol * scale):
            worst = float(np.max(err / scale))
            raise ValueError(
                f"{name} is not antisymmetric: max |{name} + {name}^T| / max(1, max |{name}|) "
                f"= {worst:.3g} exceeds atol={tol:g}"
            )
    return 0.5 * (arr - arr_t)


# Below this norm, v / |v| is inexact: |v| or the components are subnormal.
_SUBNORMAL_RISK = 1e-290
# Above this norm, v / |v| loses bits or is 0 (|v| overflows to inf).
_OVERFLOW_RISK = 2.0**1000


def unit_rows(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(v / |v|, |v|)`` for ``(..., n)`` vectors, unit to rounding even for subnormal
    input (such rows are first divided by their largest component); zero rows stay zero
    (check ``norm == 0``). Never raises."""
    norm = safe_norm(v)
    tiny = norm < _SUBNORMAL_RISK
    safe = np.where(tiny, 1.0, norm)
    unit = v / safe[..., None]
    if np.any(tiny & (norm > 0)):
        scale = np.max(np.abs(v), axis=-1, keepdims=True)
        scaled = v / np.where(scale > 0, scale, 1.0)
        length = np.sqrt(np.einsum("...i,...i->...", scaled, scaled))  # 0 or in [1, sqrt(n)]
        rescaled = scaled / np.where(length > 0, length, 1.0)[..., None]
        unit = np.where(tiny[..., None], rescaled, unit)
    huge = norm > _OVERFLOW_RISK
    if np.any(huge):
        # |v| is near or above the largest float: divide by an exact power of two first
        # (as np.hypot scales), so that v / |v| is the one of any smaller multiple of v.
        exponent = np.frexp(np.max(np.abs(v), axis=-1, keepdims=True))[1]
        scaled = np.ldexp(v, np.where(huge[..., None], -exponent, 0))
        length = np.where(huge, np.sqrt(squared_norm(scaled)), 1.0)
        unit = np.where(huge[..., None], scaled / length[..., None], unit)
    return unit, norm


def squared_norm(v: np.ndarray) -> np.ndarray:
    """``v[..., 0]**2 + v[..., 1]**2 + ...`` summed left to right (the order the scalar
    fast paths use with Python floats, so that both give bit-identical results)."""
    with np.errstate(over="ignore"):  # an overflow to inf is detected by the callers
        sq = v[..., 0] * v[..., 0]
        for k in range(1, v.shape[-1]):
            sq = sq + v[..., k] * v[..., k]
    return sq


def single_floats(x: Any, n: int) -> list[float] | None:
    """The ``n`` components of a single vector as Python floats, or None unless ``x`` is
    a float64 array of shape ``(n,)`` or a list/tuple of ``n`` real Python numbers
    (the cheap case that the scalar fast paths handle; anything else takes the array
    path, which also produces every error message)."""
    if type(x) is np.ndarray:
        if x.shape != (n,) or x.dtype != np.float64:
            return None
        return x.tolist()
    if type(x) not in (list, tuple) or len(x) != n:
        return None
    for value in x:
        if type(value) is not float and type(value) is not int:
            return None
    try:
        return [float(value) for value in x]
    except OverflowError:
        return None


def single_matrix_floats(x: Any) -> list[float] | None:
    """The nine entries (row-major) of a single 3x3 matrix given as a float64 array of
    shape ``(3, 3)`` or as three lists/tuples of three real Python numbers, else None."""
    if type(x) is np.ndarray:
        if x.shape != (3, 3) or x.dtype != np.float64:
            return None
        return x.ravel().tolist()
    if type(x) not in (list, tuple) or len(x) != 3:
        return None
    entries: list[float] = []
    for row in x:
        values = single_floats(row, 3)
        if values is None:
            return None
        entries.extend(values)
    return entries


def single_unit_vector(x: Any) -> list[float] | None:
    """``x / |x|`` of a single 3-vector (see :func:`single_floats`) on Python floats, with
    the operations of :func:`unit_rows` in its plain range (the squared norm in
    ``[_SAFE_SQUARED_MIN, _SAFE_SQUARED_MAX]``), else None."""
    v = single_floats(x, 3)
    if v is None:
        return None
    sq = v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
    if not _SAFE_SQUARED_MIN <= sq <= _SAFE_SQUARED_MAX:  # also False for NaN
        return None
    norm = math.sqrt(sq)
    return [v[0] / norm, v[1] / norm, v[2] / norm]


def all_finite(values: list[float]) -> bool:
    """True if every Python float in ``values`` is finite."""
    return all(v - v == 0.0 for v in values)  # inf - inf and nan - nan are nan
