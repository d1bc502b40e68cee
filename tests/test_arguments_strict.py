"""Issue 18, items 6-8: loose arguments are rejected, messages name the defect, and
q / -q give the same Euler angles at w == 0.

Every public function that takes arrays is listed in ``CASES`` with valid arguments;
each array argument in turn is replaced by a bool array, a ``numpy.matrix``, a masked
array and (for quaternion arguments) a :class:`rot3d.Quaternion`.
"""

from __future__ import annotations

import inspect
from typing import Any

import numpy as np
import pytest

import rot3d
from rot3d import Quaternion

Q = np.array([0.5, 0.5, 0.5, 0.5])
Q2 = np.array([0.8, 0.0, 0.6, 0.0])
V = np.array([0.1, -0.2, 0.3])
R = rot3d.quaternion_to_matrix(Q)
T = rot3d.rigid_to_matrix(Q, V)
U = rot3d.quaternion_to_su2(Q)

# name -> (positional arguments by name, keyword arguments); the arguments named in
# ``ARRAYS`` are the array arguments that are replaced.
CASES: dict[str, tuple[dict[str, Any], dict[str, Any]]] = {
    "align_points": ({"a": np.eye(3), "b": np.eye(3) @ R.T}, {}),
    "align_vectors": ({"a": np.eye(3), "b": np.eye(3) @ R.T}, {}),
    "angular_velocity": ({"q": np.stack([Q, Q2, Q]), "t": np.array([0.0, 1.0, 2.0])}, {}),
    "axis_angle_to_matrix": ({"axis": V, "angle": np.array(0.5)}, {}),
    "axis_angle_to_matrix_by_basis": ({"axis": V, "angle": np.array(0.5)}, {}),
    "axis_angle_to_quaternion": ({"axis": V, "angle": np.array(0.5)}, {}),
    "bivector_to_rotation": ({"B": rot3d.hat(V)}, {}),
    "euler_to_matrix": ({"angles": V, "seq": "xyz"}, {"extrinsic": True}),
    "euler_to_quaternion": ({"angles": V, "seq": "xyz"}, {"extrinsic": True}),
    "hat": ({"v": V}, {}),
    "integrate_angular_velocity": ({"omega": np.stack([V, V]), "dt": np.array(0.1)}, {}),
    "is_rotation_matrix": ({"R": R}, {}),
    "matrix_to_axis_angle": ({"R": R}, {}),
    "matrix_to_axis_angle_eigen": ({"R": R}, {}),
    "matrix_to_euler": ({"R": R, "seq": "xyz"}, {"extrinsic": True}),
    "matrix_to_quaternion": ({"R": R}, {}),
    "matrix_to_rigid": ({"T": T}, {}),
    "matrix_to_rotvec": ({"R": R}, {}),
    "nearest_rotation_matrix": ({"M": R}, {}),
    "orthonormal_complement": ({"axis": V}, {}),
    "plane_rotation": ({"n": 4, "i": 0, "j": 1, "angle": np.array(0.5)}, {}),
    "quaternion_canonical": ({"q": Q}, {}),
    "quaternion_conjugate": ({"q": Q}, {}),
    "quaternion_derivative": ({"q": Q, "omega": V}, {}),
    "quaternion_distance": ({"p": Q, "q": Q2}, {}),
    "quaternion_exp": ({"v": V}, {}),
    "quaternion_from_scalar_last": ({"q": Q}, {}),
    "quaternion_log": ({"q": Q}, {}),
    "quaternion_minus": ({"p": Q, "q": Q2}, {}),
    "quaternion_multiply": ({"p": Q, "q": Q2}, {}),
    "quaternion_norm": ({"q": Q}, {}),
    "quaternion_normalize": ({"q": Q}, {}),
    "quaternion_plus": ({"q": Q, "v": V}, {}),
    "quaternion_rotate": ({"q": Q, "v": V}, {}),
    "quaternion_to_axis_angle": ({"q": Q}, {}),
    "quaternion_to_euler": ({"q": Q, "seq": "xyz"}, {"extrinsic": True}),
    "quaternion_to_exp_form": ({"q": Q}, {}),
    "quaternion_to_matrix": ({"q": Q}, {}),
    "quaternion_to_rotvec": ({"q": Q}, {}),
    "quaternion_to_scalar_last": ({"q": Q}, {}),
    "quaternion_to_su2": ({"q": Q}, {}),
    "quaternion_unflip": ({"q": np.stack([Q, -Q2])}, {}),
    "random_small_quaternions": ({"max_angle": np.array(0.5), "size": 2, "rng": 1}, {}),
    "rigid_apply": ({"q": Q, "t": V, "points": V}, {}),
    "rigid_compose": ({"q1": Q, "t1": V, "q2": Q2, "t2": V}, {}),
    "rigid_inverse": ({"q": Q, "t": V}, {}),
    "rigid_to_matrix": ({"q": Q, "t": V}, {}),
    "rotation_matrix_x": ({"angle": np.array(0.5)}, {}),
    "rotation_matrix_y": ({"angle": np.array(0.5)}, {}),
    "rotation_matrix_z": ({"angle": np.array(0.5)}, {}),
    "rotation_mean": ({"q": np.stack([Q, Q2])}, {}),
    "rotation_to_bivector": ({"R": R}, {}),
    "rotvec_to_matrix": ({"v": V}, {}),
    "rotvec_to_quaternion": ({"v": V}, {}),
    "se3_exp": ({"xi": np.concatenate([V, V])}, {}),
    "se3_log": ({"T": T}, {}),
    "slerp": ({"p": Q, "q": Q2, "t": np.array(0.5)}, {}),
    "so3_left_jacobian": ({"v": V}, {}),
    "so3_left_jacobian_inverse": ({"v": V}, {}),
    "so3_right_jacobian": ({"v": V}, {}),
    "so3_right_jacobian_inverse": ({"v": V}, {}),
    "su2_to_matrix": ({"U": U}, {}),
    "su2_to_quaternion": ({"U": U}, {}),
    "vee": ({"S": rot3d.hat(V)}, {}),
    "wedge": ({"a": V, "b": np.array([0.3, 0.1, -0.4])}, {}),
}

NOT_ARRAYS = {"seq", "n", "i", "j", "size", "rng"}

ARRAY_ARGS = [(name, arg) for name, (args, _) in CASES.items() for arg in args
              if arg not in NOT_ARRAYS]


def _call(name: str, replace: dict[str, Any] | None = None) -> Any:
    args, kwargs = CASES[name]
    values = dict(args, **(replace or {}))
    return getattr(rot3d, name)(*values.values(), **kwargs)


def test_every_public_array_function_is_listed():
    functions = {n for n in rot3d.__all__ if inspect.isfunction(getattr(rot3d, n))}
    no_arrays = {"pauli_matrices", "random_quaternions", "random_rotation_matrices",
                 "random_rotations_nd", "random_unit_vectors"}
    assert functions - no_arrays == set(CASES)


@pytest.mark.parametrize("name", sorted(CASES))
def test_the_valid_arguments_work(name):
    _call(name)


def _assert_type_error_naming(name: str, arg: str, bad: Any, *words: str) -> None:
    with pytest.raises(TypeError) as info:
        _call(name, {arg: bad})
    message = str(info.value)
    assert message.startswith(arg + " ") or f" {arg} " in message or f"{arg}." in message, (
        message)
    for word in words:
        assert word in message, message


@pytest.mark.parametrize(("name", "arg"), ARRAY_ARGS)
def test_bool_arrays_are_rejected(name, arg):
    good = np.asarray(CASES[name][0][arg])
    _assert_type_error_naming(name, arg, good != 0, "bool")


@pytest.mark.parametrize(("name", "arg"), ARRAY_ARGS)
def test_bool_array_as_list_is_rejected(name, arg):
    good = np.asarray(CASES[name][0][arg])
    _assert_type_error_naming(name, arg, (good != 0).tolist(), "bool")


@pytest.mark.parametrize(("name", "arg"), ARRAY_ARGS)
def test_masked_arrays_are_rejected(name, arg):
    good = np.asarray(CASES[name][0][arg])
    bad = np.ma.masked_array(good, mask=np.zeros(good.shape, dtype=bool))
    _assert_type_error_naming(name, arg, bad, "masked", ".filled(")


@pytest.mark.filterwarnings("ignore::PendingDeprecationWarning")
@pytest.mark.parametrize(("name", "arg"),
                         [(n, a) for n, a in ARRAY_ARGS if np.ndim(CASES[n][0][a]) <= 2])
def test_np_matrix_is_rejected(name, arg):
    good = np.asarray(CASES[name][0][arg])
    _assert_type_error_naming(name, arg, np.asmatrix(good), "numpy.matrix", "np.asarray")


QUATERNION_ARGS = [(n, a) for n, a in ARRAY_ARGS
                   if np.shape(CASES[n][0][a]) in ((4,), (2, 4), (3, 4))]


@pytest.mark.parametrize(("name", "arg"), QUATERNION_ARGS)
def test_a_quaternion_object_is_taken_as_its_array(name, arg):
    good = CASES[name][0][arg]
    expected = _call(name)
    got = _call(name, {arg: Quaternion(good)})
    for e, g in zip(np.atleast_1d(expected) if not isinstance(expected, tuple) else expected,
                    np.atleast_1d(got) if not isinstance(got, tuple) else got, strict=True):
        np.testing.assert_array_equal(g, e)


# ------------------------------------------------------------------ flags and tolerances

MATRIX_FLAG_FUNCTIONS = [
    lambda R, **kw: rot3d.matrix_to_quaternion(R, **kw),
    lambda R, **kw: rot3d.matrix_to_rotvec(R, **kw),
    lambda R, **kw: rot3d.matrix_to_axis_angle(R, **kw),
    lambda R, **kw: rot3d.matrix_to_euler(R, "xyz", extrinsic=True, **kw),
]


@pytest.mark.parametrize("fn", MATRIX_FLAG_FUNCTIONS)
@pytest.mark.parametrize("value", [None, 0, 1, "no", "", np.array(True)])
@pytest.mark.parametrize("batch", [(), (2,), (40000,)])
def test_validate_accepts_only_bools(fn, value, batch):
    Rs = np.broadcast_to(R, batch + (3, 3)).copy()
    with pytest.raises(TypeError, match="validate must be True or False"):
        fn(Rs, validate=value)


@pytest.mark.parametrize("fn", MATRIX_FLAG_FUNCTIONS)
def test_validate_false_and_numpy_bool_still_work(fn):
    np.testing.assert_array_equal(np.asarray(fn(R, validate=np.True_)[0]),
                                  np.asarray(fn(R, validate=True)[0]))
    fn(R, validate=False)


TOLERANCE_FUNCTIONS = [
    ("matrix_to_quaternion", R), ("matrix_to_rotvec", R), ("matrix_to_axis_angle", R),
    ("matrix_to_axis_angle_eigen", R), ("is_rotation_matrix", R), ("matrix_to_rigid", T),
    ("rotation_to_bivector", R), ("se3_log", T), ("su2_to_matrix", U),
    ("su2_to_quaternion", U), ("bivector_to_rotation", rot3d.hat(V)),
    ("vee", rot3d.hat(V)),
]


@pytest.mark.parametrize(("name", "x"), TOLERANCE_FUNCTIONS)
@pytest.mark.parametrize("atol", ["1e-3", b"1e-3", True, False, np.True_, np.array(True)])
def test_tolerances_reject_strings_and_bools(name, x, atol):
    with pytest.raises(TypeError, match="atol must be a real number"):
        getattr(rot3d, name)(x, atol)
    with pytest.raises(TypeError, match="atol must be a real number"):
        getattr(rot3d, name)(np.stack([x, x]), atol)


def test_quaternion_isclose_tolerance_rejects_strings():
    with pytest.raises(TypeError, match="atol must be a real number"):
        Quaternion(Q).isclose(Q, atol="1e-3")
    with pytest.raises(TypeError, match="up_to_sign must be True or False"):
        Quaternion(Q).isclose(-Q, up_to_sign="no")
    assert Quaternion(Q).isclose(-Q, up_to_sign=True)


@pytest.mark.parametrize(("name", "x"), TOLERANCE_FUNCTIONS)
def test_numeric_tolerances_still_work(name, x):
    getattr(rot3d, name)(x, 1e-3)
    getattr(rot3d, name)(x, np.float64(1e-3))
    getattr(rot3d, name)(x, 1)


def _with_one_bool(good: Any) -> Any:
    """``good`` as nested lists with its first entry replaced by a bool."""
    nested = np.asarray(good).tolist()
    if not isinstance(nested, list):
        return True  # a scalar argument: a bool
    row = nested
    while isinstance(row[0], list):
        row = row[0]
    row[0] = bool(row[0])
    return nested


@pytest.mark.parametrize(("name", "arg"), ARRAY_ARGS)
def test_lists_holding_a_bool_are_rejected(name, arg):
    # NumPy reads [True, 0.0, ...] as floats; rot3d treats it as the bool array it
    # partly is (issue 18, item 6)
    _assert_type_error_naming(name, arg, _with_one_bool(CASES[name][0][arg]), "bool")


@pytest.mark.parametrize("bad", [[True, 0.0, 0.0, 1.0], (0.5, 0.5, np.True_, 0.5),
                                 [[1.0, 0.0, 0.0, 0.0], [0.0, False, 0.0, 1.0]],
                                 [[[1.0, 0.0, 0.0, 0.0]], [[0.0, 0.0, 0.0, True]]],
                                 [1, 0, 0, True]])
def test_mixed_bool_quaternion_lists_rejected(bad):
    with pytest.raises(TypeError, match="q must be an array of numbers, got a bool array"):
        rot3d.quaternion_to_matrix(bad)
    with pytest.raises(TypeError, match="bool"):
        Quaternion(bad)


def test_lists_without_bools_still_work():
    np.testing.assert_array_equal(rot3d.quaternion_to_matrix([1, 0, 0, 0]), np.eye(3))
    np.testing.assert_array_equal(rot3d.quaternion_to_matrix([[1.0, 0, 0, 0], (1, 0, 0, 0)]),
                                  np.stack([np.eye(3)] * 2))
    np.testing.assert_array_equal(rot3d.quaternion_to_matrix([np.array([1.0, 0, 0, 0])]),
                                  np.eye(3)[None])


@pytest.mark.parametrize("batch", [(), (2,), (40000,)])
def test_bool_quaternions_rejected_on_every_path(batch):
    q = np.broadcast_to(np.array([True, False, False, True]), batch + (4,))
    with pytest.raises(TypeError, match="q must be an array of numbers, got a bool array"):
        rot3d.quaternion_to_matrix(q)
    with pytest.raises(TypeError, match="q must be an array of numbers, got a bool array"):
        rot3d.quaternion_to_matrix(q.tolist())


# ------------------------------------------------------------------------------ messages


@pytest.mark.parametrize("n", [5, 40000])
def test_multiply_names_p_q_and_their_batch_shapes(n):
    with pytest.raises(ValueError) as info:
        rot3d.quaternion_multiply(np.ones((n, 4)), np.ones((3, 4)))
    message = str(info.value)
    assert f"p has batch shape ({n},)" in message and "q has batch shape (3,)" in message
    assert "arg 0" not in message


def test_rotate_and_slerp_name_their_arguments():
    with pytest.raises(ValueError, match=r"q has batch shape \(5,\), v has batch shape "
                                         r"\(3,\)"):
        rot3d.quaternion_rotate(np.ones((5, 4)), np.ones((3, 3)))
    with pytest.raises(ValueError, match=r"p has batch shape \(5,\), q has batch shape "
                                         r"\(5,\), t has batch shape \(3,\)"):
        rot3d.slerp(np.ones((5, 4)), np.ones((5, 4)), np.ones(3))
    with pytest.raises(ValueError, match=r"q has batch shape \(5,\), t has batch shape "
                                         r"\(3,\)"):
        rot3d.rigid_to_matrix(np.ones((5, 4)), np.ones((3, 3)))


@pytest.mark.parametrize("fn", [rot3d.axis_angle_to_matrix_by_basis,
                                rot3d.axis_angle_to_matrix, rot3d.axis_angle_to_quaternion])
def test_axis_angle_names_axis_and_angle(fn):
    with pytest.raises(ValueError) as info:
        fn(np.ones((5, 3)), np.zeros(3))
    message = str(info.value)
    assert "axis has batch shape (5,)" in message and "angle has batch shape (3,)" in message
    assert "remapped" not in message


@pytest.mark.parametrize("fn", [rot3d.random_quaternions, rot3d.random_rotation_matrices])
def test_negative_seed_names_rng(fn):
    with pytest.raises(ValueError, match="rng must be None, a non-negative int seed"):
        fn(2, rng=-1)


def test_inverse_of_a_tiny_quaternion_says_it_overflows():
    with pytest.raises(ValueError, match="inverse.*not representable"):
        Quaternion([1e-310, 0, 0, 0]).inverse()
    # where 1/|q| is representable, the inverse is exact (|q|^2 is never formed)
    assert Quaternion([1e-300, 0, 0, 0]).inverse().w == 1.0 / 1e-300
    np.testing.assert_array_equal(Quaternion([0, 0, 2e-200, 0]).inverse().wxyz,
                                  [0, 0, -5e199, 0])


@pytest.mark.parametrize("q", [Quaternion(Q), Quaternion(np.stack([Q, Q2])),
                               Quaternion([0.0, 0, 0, 0])])
def test_a_quaternion_has_no_truth_value(q):
    with pytest.raises(TypeError, match="no truth value"):
        bool(q)


# ------------------------------------------------------------------- small promises

SEQUENCES = sorted(rot3d.EULER_SEQUENCES)


def _zero_w_quaternions(n: int) -> np.ndarray:
    rng = np.random.default_rng(18)
    q = rng.normal(size=(n, 4))
    q[:, 0] = 0.0
    q[: n // 4, 1] = 0.0  # the first non-zero component is y
    q[: n // 8, 2] = 0.0  # ... or z
    q[n // 2 :, 0] = -0.0
    return q


@pytest.mark.filterwarnings("ignore::rot3d.GimbalLockWarning")
@pytest.mark.parametrize("seq", SEQUENCES)
@pytest.mark.parametrize("extrinsic", [True, False])
def test_q_and_minus_q_same_angles_at_w_zero(seq, extrinsic):
    qs = _zero_w_quaternions(64)
    for q in qs:  # the single path
        a = rot3d.quaternion_to_euler(q, seq, extrinsic=extrinsic)
        b = rot3d.quaternion_to_euler(-q, seq, extrinsic=extrinsic)
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(
            a, rot3d.quaternion_to_euler(q.tolist(), seq, extrinsic=extrinsic))
    for batch in (qs[:2], qs):
        a = rot3d.quaternion_to_euler(batch, seq, extrinsic=extrinsic)
        b = rot3d.quaternion_to_euler(-batch, seq, extrinsic=extrinsic)
        np.testing.assert_array_equal(a, b)


@pytest.mark.filterwarnings("ignore::rot3d.GimbalLockWarning")
def test_q_and_minus_q_same_angles_on_the_block_path():
    qs = np.tile(_zero_w_quaternions(64), (40000 // 64 + 1, 1))[:40000]
    qs[::3] = rot3d.random_quaternions(len(qs[::3]), rng=5)
    for seq in ("xyz", "zxz"):
        a = rot3d.quaternion_to_euler(qs, seq, extrinsic=True)
        np.testing.assert_array_equal(a, rot3d.quaternion_to_euler(-qs, seq, extrinsic=True))
        np.testing.assert_array_equal(a[:64], rot3d.quaternion_to_euler(qs[:64], seq,
                                                                        extrinsic=True))


def test_the_issue_reproducer_at_the_pi_wrap():
    q = np.array([0.0, -0.3776, 2.0428, 0.0])
    np.testing.assert_array_equal(rot3d.quaternion_to_euler(q, "xyz", extrinsic=True),
                                  rot3d.quaternion_to_euler(-q, "xyz", extrinsic=True))


@pytest.mark.parametrize("batch", [(), (2,), (40000,)])
def test_su2_to_quaternion_has_no_negative_zero(batch):
    U = np.broadcast_to(np.eye(2), batch + (2, 2))
    q = rot3d.su2_to_quaternion(U)
    assert not np.any(np.signbit(q))
    assert q.dtype == np.float64
    np.testing.assert_array_equal(q, np.broadcast_to([1.0, 0, 0, 0], batch + (4,)))


_P5, _Q3, _V5, _V3 = np.ones((5, 4)), np.ones((3, 4)), np.ones((5, 3)), np.ones((3, 3))


@pytest.mark.parametrize(("call", "expected"), [
    (lambda: rot3d.quaternion_distance(_P5, _Q3), "p has batch shape (5,), q has batch shape (3,)"),
    (lambda: rot3d.quaternion_minus(_P5, _Q3), "p has batch shape (5,), q has batch shape (3,)"),
    (lambda: rot3d.quaternion_plus(_P5, _V3), "q has batch shape (5,), v has batch shape (3,)"),
    (lambda: rot3d.quaternion_derivative(_P5, _V3),
     "q has batch shape (5,), omega has batch shape (3,)"),
    (lambda: rot3d.rigid_apply(_P5, _V5, _V3),
     "q has batch shape (5,), t has batch shape (5,), points has batch shape (3,)"),
    (lambda: rot3d.rigid_compose(_P5, _V5, _Q3, _V3),
     "q1 has batch shape (5,), t1 has batch shape (5,), q2 has batch shape (3,), "
     "t2 has batch shape (3,)"),
    (lambda: rot3d.rigid_inverse(_P5, _V3), "q has batch shape (5,), t has batch shape (3,)"),
    (lambda: rot3d.slerp(np.ones((40000, 4)), _Q3, 0.5),
     "p has batch shape (40000,), q has batch shape (3,)"),
])
def test_composite_functions_name_their_own_arguments(call, expected):
    with pytest.raises(ValueError) as info:
        call()
    assert expected in str(info.value)


def test_su2_dtypes_are_as_documented():
    q32 = Q.astype(np.float32)
    U = rot3d.quaternion_to_su2(q32)
    assert U.dtype == np.complex128
    assert rot3d.su2_to_quaternion(U.astype(np.complex64)).dtype == np.float64
    assert rot3d.su2_to_matrix(U.astype(np.complex64)).dtype == np.float64
    assert rot3d.quaternion_to_euler(q32, "xyz", extrinsic=True).dtype == np.float32
    assert rot3d.quaternion_to_euler(Q, "xyz", extrinsic=True).dtype == np.float64
