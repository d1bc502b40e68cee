"""The :class:`rot3d.Quaternion` class: an immutable (batch of) quaternion(s).

It sits above the array functions of :mod:`rot3d.quaternion`, :mod:`rot3d.euler` and
:mod:`rot3d.random`, which do all the arithmetic; the class adds operators, named
constructors and conversions. Conventions are the package's: scalar-first
``[w, x, y, z]``, the Hamilton product, ``v' = q v q*``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rot3d._checks import (
    ORTHOGONALITY_ATOL,
    as_float_array,
    as_quaternions,
    as_size,
    check_flag,
    check_inverse_finite,
    check_tolerance,
    safe_norm,
)
from rot3d.euler import euler_to_quaternion, quaternion_to_euler
from rot3d.quaternion import (
    _as_any_quaternions,
    _multiply,
    axis_angle_to_quaternion,
    finite_norm,
    matrix_to_quaternion,
    quaternion_canonical,
    quaternion_rotate,
    quaternion_to_axis_angle,
    quaternion_to_matrix,
    quaternion_to_rotvec,
    rotvec_to_quaternion,
)
from rot3d.random import random_quaternions

__all__ = ["Quaternion"]


class Quaternion:
    """Quaternions ``w + x i + y j + z k`` (a single one or a batch), immutable.

    Wraps a read-only float64 array :attr:`rot3d.Quaternion.wxyz` of shape ``(..., 4)``.
    Construct from one array, ``Quaternion([w, x, y, z])``, or from four components,
    ``Quaternion(w, x, y, z)`` (arrays broadcast). Any finite quaternion is allowed
    (including non-unit and zero ones); the rotation methods normalise and reject zero.

    Operations: ``p * q`` (Hamilton product; also with a real scalar or an array of
    scalars of the batch shape), ``p + q``, ``p - q``, ``-p``, ``p.conjugate()``,
    ``p.inverse()``, ``abs(p)`` (the Euclidean norm, not its square), ``p.rotate(v)``,
    ``p.to_matrix()``, ``p.isclose(q)``, indexing and ``len`` for batches.

    ``p == q`` compares the four components exactly (a bool, or a bool array for a
    batch), so ``q == -q`` is ``False`` although both are the same rotation; compare
    rotations with :meth:`rot3d.Quaternion.isclose` (``up_to_sign=True``). ``q * v``
    with a vector ``v`` is a ``TypeError`` (it is not the rotation of ``v``): rotate with
    :meth:`rot3d.Quaternion.rotate`. ``np.asarray(q)`` is the ``(..., 4)`` array
    ``[w, x, y, z]``.
    """

    __slots__ = ("_wxyz",)
    __array_ufunc__ = None  # make ``numpy_scalar * q`` use __rmul__ instead of NumPy

    def __init__(self, w: Any, x: Any = None, y: Any = None, z: Any = None) -> None:
        parts = (x, y, z)
        if isinstance(w, Quaternion) and all(c is None for c in parts):
            arr = w.wxyz
        elif all(c is None for c in parts):
            arr = _as_any_quaternions(w, "quaternion")
        elif any(c is None for c in parts):
            raise TypeError("give either one (..., 4) array or all four components w, x, y, z")
        else:
            comps = np.broadcast_arrays(
                *(as_float_array(c, n) for c, n in zip((w, x, y, z), "wxyz", strict=True))
            )
            arr = np.stack(comps, axis=-1)
        arr = np.array(arr, dtype=np.float64, copy=True)
        arr.setflags(write=False)
        self._wxyz = arr

    # -- data
    @property
    def wxyz(self) -> np.ndarray:
        """The components, a read-only array of shape ``(..., 4)``."""
        return self._wxyz

    def _component(self, k: int) -> Any:
        return self._wxyz[..., k][()]

    @property
    def w(self) -> Any:
        """Real (scalar) part: a float, or an array of shape :attr:`rot3d.Quaternion.shape`."""
        return self._component(0)

    @property
    def x(self) -> Any:
        """Coefficient of ``i``."""
        return self._component(1)

    @property
    def y(self) -> Any:
        """Coefficient of ``j``."""
        return self._component(2)

    @property
    def z(self) -> Any:
        """Coefficient of ``k``."""
        return self._component(3)

    @property
    def vector(self) -> np.ndarray:
        """The vector (imaginary) part ``[x, y, z]``, shape ``(..., 3)``."""
        return self._wxyz[..., 1:]

    @property
    def shape(self) -> tuple[int, ...]:
        """Batch shape (``()`` for a single quaternion)."""
        return self._wxyz.shape[:-1]

    def __bool__(self) -> bool:
        raise TypeError(
            "a Quaternion has no truth value (the zero quaternion is not a rotation, and "
            "a batch would be ambiguous); test its components, e.g. np.any(q.wxyz != 0), "
            "or use q.isclose(other)"
        )

    def __len__(self) -> int:
        if not self.shape:
            raise TypeError("a single Quaternion has no len()")
        return self.shape[0]

    def __getitem__(self, index: Any) -> Quaternion:
        if not self.shape:
            raise TypeError("a single Quaternion cannot be indexed; use .w, .x, .y, .z")
        # Index each component, so that the index can only select batch entries.
        return Quaternion(np.stack([self._wxyz[..., k][index] for k in range(4)], axis=-1))

    def __iter__(self) -> Any:
        for i in range(len(self)):
            yield self[i]

    # -- algebra
    def __mul__(self, other: Any) -> Quaternion:
        if isinstance(other, Quaternion):
            return Quaternion(_multiply(self._wxyz, other._wxyz))
        try:
            scale = as_float_array(other, "scalar")
        except TypeError:
            return NotImplemented
        try:
            fits = np.broadcast_shapes(scale.shape, self.shape) == self.shape
        except ValueError:
            fits = False
        if not fits and scale.shape[-1:] == (3,):
            raise TypeError(
                "Quaternion * vector is not defined: the rotation of a vector v is "
                "q v q*, not the product q v; use q.rotate(v)"
            )
        if not fits:
            raise ValueError(
                f"a Quaternion of batch shape {self.shape} can be scaled by scalars of a "
                f"shape that broadcasts to it, not {scale.shape}"
            )
        return Quaternion(self._wxyz * scale[..., None])

    def __rmul__(self, other: Any) -> Quaternion:
        # Only scalars reach here (Quaternion * Quaternion is handled by __mul__), and
        # real scalars commute with quaternions.
        return self.__mul__(other)

    def __add__(self, other: Any) -> Quaternion:
        if not isinstance(other, Quaternion):
            return NotImplemented
        return Quaternion(self._wxyz + other._wxyz)

    def __sub__(self, other: Any) -> Quaternion:
        if not isinstance(other, Quaternion):
            return NotImplemented
        return Quaternion(self._wxyz - other._wxyz)

    def __eq__(self, other: object) -> Any:
        if not isinstance(other, Quaternion):
            return NotImplemented
        return np.all(self._wxyz == other._wxyz, axis=-1)[()]

    def __ne__(self, other: object) -> Any:
        if not isinstance(other, Quaternion):
            return NotImplemented
        return np.any(self._wxyz != other._wxyz, axis=-1)[()]

    __hash__ = None  # type: ignore[assignment]  # == is element-wise, as for arrays

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        if copy is False and dtype not in (None, np.float64):
            raise ValueError("a copy is needed to convert a Quaternion to another dtype")
        arr = self._wxyz if dtype is None else self._wxyz.astype(dtype, copy=False)
        return arr.copy() if copy else arr

    def __neg__(self) -> Quaternion:
        return Quaternion(-self._wxyz)

    def __abs__(self) -> Any:
        return finite_norm(self._wxyz, "quaternion")[()]

    def conjugate(self) -> Quaternion:
        """``w - x i - y j - z k``."""
        return Quaternion(self._wxyz * np.array([1.0, -1.0, -1.0, -1.0]))

    def inverse(self) -> Quaternion:
        """``q* / |q|^2``, computed as ``(q / |q|)* / |q|`` (so that ``|q|^2`` is never
        formed and cannot under- or overflow); raises ValueError for a zero quaternion
        and for one whose inverse is not representable (``|q|`` below about 5.6e-309,
        where ``1 / |q|`` exceeds the largest float64)."""
        unit = as_quaternions(self._wxyz, "quaternion")
        norm = safe_norm(self._wxyz)[..., None]
        with np.errstate(over="ignore"):
            inv = unit * np.array([1.0, -1.0, -1.0, -1.0]) / norm
        check_inverse_finite(inv, norm, "quaternion")
        return Quaternion(inv)

    def normalized(self) -> Quaternion:
        """``q / |q|``; raises ValueError for a zero quaternion."""
        return Quaternion(as_quaternions(self._wxyz, "quaternion"))

    def canonical(self) -> Quaternion:
        """Normalised, with ``w >= 0`` (see :func:`rot3d.quaternion_canonical`)."""
        return Quaternion(quaternion_canonical(self._wxyz))

    def isclose(self, other: Any, atol: float = 1e-12, *, up_to_sign: bool = False) -> Any:
        """Component-wise closeness within ``atol``; with ``up_to_sign``, ``q`` and ``-q``
        count as equal (the same rotation). Returns a bool or an array of shape
        :attr:`rot3d.Quaternion.shape`."""
        tol = check_tolerance(atol, "atol")
        up_to_sign = check_flag(up_to_sign, "up_to_sign")
        theirs = other.wxyz if isinstance(other, Quaternion) else _as_any_quaternions(
            other, "other"
        )
        close = np.all(np.abs(self._wxyz - theirs) <= tol, axis=-1)
        if up_to_sign:
            close |= np.all(np.abs(self._wxyz + theirs) <= tol, axis=-1)
        return close[()]

    # -- rotations
    def rotate(self, v: Any) -> np.ndarray:
        """Rotate vectors ``(..., 3)`` by the normalised quaternion: ``q v q*``."""
        return quaternion_rotate(self._wxyz, v)

    def to_matrix(self) -> np.ndarray:
        """Rotation matrices ``(..., 3, 3)`` (see :func:`rot3d.quaternion_to_matrix`)."""
        return quaternion_to_matrix(self._wxyz)

    def to_axis_angle(self) -> tuple:
        """``(axis, angle)``, angle in ``[0, pi]`` (see :func:`rot3d.quaternion_to_axis_angle`)."""
        return quaternion_to_axis_angle(self._wxyz)

    def to_rotvec(self) -> np.ndarray:
        """Rotation vectors ``(..., 3)`` (see :func:`rot3d.quaternion_to_rotvec`)."""
        return quaternion_to_rotvec(self._wxyz)

    @classmethod
    def from_matrix(cls, R: Any, atol: float = ORTHOGONALITY_ATOL) -> Quaternion:
        """Canonical quaternions of rotation matrices (see :func:`rot3d.matrix_to_quaternion`)."""
        return cls(matrix_to_quaternion(R, atol=atol))

    @classmethod
    def from_axis_angle(cls, axis: Any, angle: Any) -> Quaternion:
        """``exp(angle/2 u)`` (see :func:`rot3d.axis_angle_to_quaternion`)."""
        return cls(axis_angle_to_quaternion(axis, angle))

    @classmethod
    def from_rotvec(cls, v: Any) -> Quaternion:
        """Canonical quaternions of rotation vectors (see :func:`rot3d.rotvec_to_quaternion`)."""
        return cls(rotvec_to_quaternion(v))

    @classmethod
    def from_euler(cls, angles: Any, seq: str, *, extrinsic: bool,
                   degrees: bool = False) -> Quaternion:
        """Canonical quaternions of Euler angles (see :func:`rot3d.euler_to_quaternion`)."""
        return cls(euler_to_quaternion(angles, seq, extrinsic=extrinsic, degrees=degrees))

    def as_euler(self, seq: str, *, extrinsic: bool, degrees: bool = False) -> np.ndarray:
        """Euler angles ``(..., 3)`` (see :func:`rot3d.quaternion_to_euler`)."""
        return quaternion_to_euler(self._wxyz, seq, extrinsic=extrinsic, degrees=degrees)

    @classmethod
    def identity(cls, shape: Any = ()) -> Quaternion:
        """The identity rotation ``1 + 0i + 0j + 0k``, one or a batch of ``shape``."""
        q = np.zeros(as_size(shape) + (4,))
        q[..., 0] = 1.0
        return cls(q)

    @classmethod
    def random(cls, size: Any = None, rng: Any = None) -> Quaternion:
        """Uniformly (Haar) random rotations (see :func:`rot3d.random_quaternions`)."""
        return cls(random_quaternions(size, rng=rng))

    # -- display
    def __repr__(self) -> str:
        if self.shape:
            return f"Quaternion({np.array_repr(self._wxyz)})"
        w, x, y, z = (float(c) + 0.0 for c in self._wxyz)  # + 0.0 turns -0.0 into 0.0
        terms = [f"{w:.4g}"]
        for value, unit in ((x, "i"), (y, "j"), (z, "k")):
            sign = "-" if value < 0 else "+"
            terms.append(f"{sign} {abs(value):.4g}{unit}")
        return f"Quaternion({' '.join(terms)})"

    __str__ = __repr__
