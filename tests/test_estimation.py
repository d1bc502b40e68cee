"""Tests of rot3d.estimation: rotation means and the alignment of vectors and points.

Oracles: SciPy 1.17 (``Rotation.mean``, ``Rotation.align_vectors``), the defining
minimisation problems, Davenport's q-method, and closed forms for rotations about one
axis."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import make_adversarial_quaternions, unit_quaternions
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from rot3d import (
    align_points,
    align_vectors,
    axis_angle_to_quaternion,
    matrix_to_quaternion,
    nearest_rotation_matrix,
    orthonormal_complement,
    quaternion_canonical,
    quaternion_conjugate,
    quaternion_distance,
    quaternion_multiply,
    quaternion_rotate,
    quaternion_to_matrix,
    quaternion_to_rotvec,
    random_quaternions,
    random_small_quaternions,
    rotation_mean,
    slerp,
)

TOL = 1e-12


def to_scipy(q):
    q = np.asarray(q)
    return Rotation.from_quat(np.concatenate([q[..., 1:], q[..., :1]], axis=-1))


def from_scipy(rot):
    xyzw = rot.as_quat()
    return quaternion_canonical(np.concatenate([xyzw[..., 3:], xyzw[..., :3]], axis=-1))


def up_to_sign_error(p, q):
    p, q = np.asarray(p), np.asarray(q)
    return float(np.max(np.minimum(np.abs(p - q).max(-1), np.abs(p + q).max(-1))))


def cluster(rng, n, spread, center=None):
    """n quaternions within ``spread`` radians of ``center``, with random signs and
    norms (the mean must not care)."""
    center = random_quaternions(rng=rng) if center is None else center
    small = random_small_quaternions(spread, n, rng=rng)
    q = quaternion_multiply(center, small)
    return q * rng.choice([-1.0, 1.0], (n, 1)) * rng.uniform(0.5, 3.0, (n, 1))


def loss(a, b, q, w=None):
    d = a - quaternion_rotate(q, b)
    sq = np.sum(d * d, axis=-1)
    return float(np.sum(sq if w is None else w * sq))


# ------------------------------------------------------------------ chordal mean


@pytest.mark.parametrize("n", [1, 2, 3, 10, 1000])
@pytest.mark.parametrize("spread", [1e-6, 0.3, 1.5, np.pi])
def test_chordal_mean_matches_scipy(n, spread):
    rng = np.random.default_rng(n + int(10 * spread))
    q = cluster(rng, n, spread)
    w = rng.uniform(0.0, 2.0, n)
    w[0] += 0.1  # a positive total
    for weights in (None, w):
        mine = rotation_mean(q, weights)
        theirs = from_scipy(to_scipy(q).mean(weights))
        assert np.abs(mine - theirs).max() < TOL
        assert mine[0] >= 0 and abs(np.linalg.norm(mine) - 1) < 1e-15


def test_chordal_mean_is_projection_of_mean_matrix(rng):
    q = cluster(rng, 50, 1.0)
    w = rng.random(50)
    R = quaternion_to_matrix(q)
    projected = nearest_rotation_matrix(np.einsum("n,nij->ij", w, R) / w.sum())
    assert np.abs(quaternion_to_matrix(rotation_mean(q, w)) - projected).max() < TOL
    # Matrix input gives the same mean, as a matrix.
    assert np.abs(rotation_mean(R, w) - projected).max() < TOL


def test_chordal_mean_minimises_the_chordal_loss(rng):
    q = cluster(rng, 30, 1.2)
    m = rotation_mean(q)
    R = quaternion_to_matrix(q)

    def chordal(M):
        return np.sum((R - M) ** 2, axis=(-2, -1)).sum(-1)

    trial = quaternion_to_matrix(quaternion_multiply(m, random_small_quaternions(
        0.05, 200, rng=rng)))
    assert np.all(chordal(quaternion_to_matrix(m)) <= np.array([chordal(t) for t in trial]))


def test_mean_of_one_rotation_is_that_rotation(adversarial_quaternions):
    for q in adversarial_quaternions:
        for method in ("chordal", "geodesic"):
            m = rotation_mean(-3.0 * q[None], method=method)
            assert up_to_sign_error(m, q) < 1e-15
            assert m[0] >= 0


def test_mean_of_identical_rotations(adversarial_quaternions):
    q = np.repeat(adversarial_quaternions[:, None, :], 5, axis=1)
    q[:, ::2] *= -1  # sign flips
    for method in ("chordal", "geodesic"):
        m = rotation_mean(q, method=method)
        assert m.shape == (len(q), 4)
        assert up_to_sign_error(m, adversarial_quaternions) < 1e-15


def test_zero_weights_drop_members(rng):
    q = cluster(rng, 8, 1.0)
    w = np.array([1.0, 0.0, 2.0, 0.0, 0.0, 1.0, 3.0, 0.0])
    keep = w > 0
    for method in ("chordal", "geodesic"):
        assert np.abs(rotation_mean(q, w, method) - rotation_mean(q[keep], w[keep],
                                                                  method)).max() < TOL


def test_integer_weights_equal_repeated_members(rng):
    q = cluster(rng, 4, 1.0)
    w = np.array([1, 3, 2, 1])
    repeated = np.repeat(q, w, axis=0)
    for method in ("chordal", "geodesic"):
        assert np.abs(rotation_mean(q, w, method) - rotation_mean(repeated,
                                                                  method=method)).max() < TOL


def test_mean_batches_and_weight_broadcasting(rng):
    q = np.stack([cluster(rng, 6, 0.8) for _ in range(6)]).reshape(2, 3, 6, 4)
    w = rng.random(6) + 0.1
    for method in ("chordal", "geodesic"):
        batch = rotation_mean(q, w, method)  # one weight vector for every set
        assert batch.shape == (2, 3, 4)
        loop = np.array([[rotation_mean(q[i, j], w, method) for j in range(3)]
                         for i in range(2)])
        assert np.abs(batch - loop).max() < TOL
    R = quaternion_to_matrix(q)
    assert rotation_mean(R).shape == (2, 3, 3, 3)
    assert rotation_mean(np.zeros((0, 3, 4))).shape == (0, 4)


def test_large_set_blocks_match_whole(rng):
    # A single set above two blocks is accumulated block by block.
    q = cluster(rng, 40_000, 0.5)
    w = rng.random(40_000)
    whole = rotation_mean(q[None], w[None])[0]  # a batch of one: one block
    assert np.abs(rotation_mean(q, w) - whole).max() < TOL
    assert np.abs(rotation_mean(q, w) - from_scipy(to_scipy(q).mean(w))).max() < TOL


def test_naive_component_average_fails_on_sign_flips(rng):
    q = cluster(rng, 100, 0.1)
    naive = q.mean(axis=0)
    good = rotation_mean(q)
    assert np.degrees(quaternion_distance(naive, good)) > 1.0  # the motivation
    assert quaternion_distance(good, quaternion_canonical(q[0])) < 0.25


# ----------------------------------------------------------------- geodesic mean


def geodesic_gradient(q, m, w=None):
    r = quaternion_to_rotvec(quaternion_multiply(quaternion_conjugate(m), q))
    return np.average(r, axis=0, weights=w)


@pytest.mark.parametrize("spread", [1e-8, 0.2, 1.0, 1.5])
def test_geodesic_mean_is_a_critical_point(rng, spread):
    q = cluster(rng, 40, spread)
    w = rng.random(40) + 0.01
    m = rotation_mean(q, w, "geodesic")
    assert np.linalg.norm(geodesic_gradient(q, m, w)) < 1e-12


def test_geodesic_mean_about_one_axis_is_the_mean_angle(rng):
    axis = np.array([1.0, -2.0, 0.5])
    angles = rng.uniform(-1.4, 1.4, 25)
    w = rng.random(25)
    q = axis_angle_to_quaternion(axis, angles)
    geodesic = rotation_mean(q, w, "geodesic")
    chordal = rotation_mean(q, w)
    arithmetic = np.average(angles, weights=w)
    circular = np.arctan2(np.sum(w * np.sin(angles)), np.sum(w * np.cos(angles)))
    assert up_to_sign_error(geodesic, axis_angle_to_quaternion(axis, arithmetic)) < TOL
    assert up_to_sign_error(chordal, axis_angle_to_quaternion(axis, circular)) < TOL


def test_two_rotations_means_are_the_slerp_midpoint(rng):
    for _ in range(20):
        p, q = random_quaternions(2, rng)
        if quaternion_distance(p, q) > np.pi - 1e-3:
            continue
        mid = slerp(p, q, 0.5)
        for method in ("chordal", "geodesic"):
            assert up_to_sign_error(rotation_mean(np.stack([p, -q]), method=method),
                                    mid) < TOL


def test_geodesic_and_chordal_differ_for_skewed_data():
    q = axis_angle_to_quaternion([0.0, 0.0, 1.0], np.array([0.0, 0.0, 2.0]))
    geodesic = quaternion_to_rotvec(rotation_mean(q, method="geodesic"))[2]
    chordal = quaternion_to_rotvec(rotation_mean(q))[2]
    assert abs(geodesic - 2.0 / 3.0) < TOL
    assert abs(chordal - np.arctan2(np.sin(2.0), 2.0 + np.cos(2.0))) < TOL


def test_geodesic_mean_that_does_not_converge_raises(rng):
    q = cluster(rng, 50, 1.5)
    with pytest.raises(ValueError, match="did not converge: after 1 iterations"):
        rotation_mean(q, method="geodesic", max_iter=1)
    assert rotation_mean(q, method="geodesic", tol=1e-3).shape == (4,)


# ------------------------------------------------------------- mean: properties


sets = st.tuples(st.integers(0, 2**32 - 1), st.integers(1, 12), st.sampled_from(
    [1e-9, 0.1, 0.7, 1.4]))


@given(sets, unit_quaternions(), unit_quaternions(), st.sampled_from(["chordal",
                                                                     "geodesic"]))
@settings(max_examples=60, deadline=None)
def test_mean_is_bi_equivariant(data, g, h, method):
    seed, n, spread = data
    rng = np.random.default_rng(seed)
    q = cluster(rng, n, spread)
    w = rng.random(n) + 0.05
    moved = quaternion_multiply(quaternion_multiply(g, q), h)
    expected = quaternion_multiply(quaternion_multiply(g, rotation_mean(q, w, method)), h)
    assert up_to_sign_error(rotation_mean(moved, w, method), expected) < 1e-11


@given(sets, st.sampled_from(["chordal", "geodesic"]))
@settings(max_examples=40, deadline=None)
def test_mean_ignores_signs_and_norms(data, method):
    seed, n, spread = data
    rng = np.random.default_rng(seed)
    q = cluster(rng, n, spread)
    flipped = q * rng.choice([-1.0, 1.0], (n, 1)) * rng.uniform(0.1, 10.0, (n, 1))
    assert np.abs(rotation_mean(q, method=method)
                  - rotation_mean(flipped, method=method)).max() < 1e-12


# ------------------------------------------------------------------ mean: errors


@pytest.mark.parametrize(
    ("q", "kwargs", "message"),
    [
        (np.ones(4), {}, r"q must have shape \(\.\.\., n, 4\)"),
        (np.ones((3, 3)), {}, r"q must have shape \(\.\.\., n, 4\)"),
        (np.ones((5, 3)), {}, r"q must have shape"),
        (np.zeros((0, 4)), {}, "empty sets"),
        ([[1.0, 0, 0, 0], [np.nan, 0, 0, 0]], {}, "q contains NaN"),
        ([[1.0, 0, 0, 0], [0, 0, 0, 0]], {}, "q contains a zero quaternion"),
        ([[1.0, 0, 0, 0], [0, 1, 0, 0]], {}, "the mean is not unique"),
        ([[1.0, 0, 0, 0]] * 2, {"weights": [1.0, -1.0]}, "weights must be non-negative"),
        ([[1.0, 0, 0, 0]] * 2, {"weights": [0.0, 0.0]}, "weights are all zero"),
        ([[1.0, 0, 0, 0]] * 2, {"weights": [1.0, 2.0, 3.0]}, "weights must have shape"),
        ([[1.0, 0, 0, 0]] * 2, {"weights": [1.0, np.inf]}, "weights contains NaN"),
        ([[1.0, 0, 0, 0]] * 2, {"method": "karcher"}, "method must be 'chordal' or"),
        ([[1.0, 0, 0, 0]] * 2, {"tol": -1.0}, "tol must be finite"),
        ([[1.0, 0, 0, 0]] * 2, {"max_iter": 0}, "max_iter must be at least 1"),
        (np.diag([1.0, 1.0, -1.0])[None], {}, "q has determinant -1"),
        (2 * np.eye(3)[None], {}, "q is not orthogonal"),
    ],
)
def test_mean_bad_input(q, kwargs, message):
    with pytest.raises(ValueError, match=message):
        rotation_mean(q, **kwargs)


def test_mean_wrong_types():
    with pytest.raises(TypeError):
        rotation_mean([["a", "b", "c", "d"]])
    with pytest.raises(TypeError, match="max_iter must be an integer"):
        rotation_mean(np.eye(4)[:1], max_iter=2.5)


def test_mean_emits_no_warnings_on_hard_quaternions():
    q = make_adversarial_quaternions()
    subnormal = q[:5] * 1e-300
    huge = q[:5] * 1e300
    for data in (np.concatenate([q[:5], subnormal]), np.concatenate([q[:5], huge])):
        assert np.abs(rotation_mean(data) - rotation_mean(np.concatenate([q[:5]] * 2))
                      ).max() < TOL


# --------------------------------------------------------------- align_vectors


def davenport(a, b, w):
    """The q-method: the top eigenvector of K(B), B = sum w a b^T (an independent
    oracle for the SVD solution)."""
    B = np.einsum("n,ni,nj->ij", w, a, b)
    z = np.array([B[2, 1] - B[1, 2], B[0, 2] - B[2, 0], B[1, 0] - B[0, 1]])
    K = np.zeros((4, 4))
    K[0, 0] = np.trace(B)
    K[0, 1:] = K[1:, 0] = z
    K[1:, 1:] = B + B.T - np.trace(B) * np.eye(3)
    return quaternion_canonical(np.linalg.eigh(K)[1][:, -1])


@pytest.mark.parametrize("n", [2, 3, 10, 500])
def test_align_vectors_matches_scipy_and_davenport(n):
    rng = np.random.default_rng(n)
    a = rng.standard_normal((n, 3))
    b = rng.standard_normal((n, 3))
    w = rng.uniform(0.1, 2.0, n)
    for weights in (None, w):
        q, rssd = align_vectors(a, b, weights)
        rot, their_rssd = Rotation.align_vectors(a, b, weights)
        assert np.abs(q - from_scipy(rot)).max() < TOL
        assert np.abs(q - davenport(a, b, np.ones(n) if weights is None else w)).max() < 1e-10
        scale = np.sum((np.ones(n) if weights is None else w) * np.sum(a * a + b * b, -1))
        assert abs(rssd**2 - their_rssd**2) < TOL * scale
        assert abs(rssd**2 - loss(a, b, q, weights)) < TOL * scale


def test_align_vectors_is_exact_on_noise_free_data(rng):
    truth = random_quaternions(20, rng)
    b = rng.standard_normal((20, 7, 3))
    a = quaternion_rotate(truth[:, None, :], b)
    q, rssd = align_vectors(a, b)
    assert up_to_sign_error(q, truth) < 1e-14
    assert rssd.max() < 1e-14
    # SciPy's residual, from the expansion sum w (|a|^2 + |b|^2) - 2 sum s, loses half the
    # digits here (it is 0 where rounding makes the expansion negative, ~1e-8 elsewhere);
    # rot3d's, from the residuals, does not.
    theirs = [Rotation.align_vectors(a[k], b[k])[1] for k in range(20)]
    assert max(theirs) > 1e5 * rssd.max()


@given(st.integers(0, 2**32 - 1), unit_quaternions(), st.integers(2, 30))
@settings(max_examples=60, deadline=None)
def test_align_vectors_recovers_any_rotation(seed, truth, n):
    rng = np.random.default_rng(seed)
    b = rng.standard_normal((n, 3)) * rng.uniform(0.1, 10.0, (n, 1))
    a = quaternion_rotate(truth, b)
    q, rssd = align_vectors(a, b, rng.uniform(0.1, 1.0, n))
    assert up_to_sign_error(q, truth) < 1e-12
    assert rssd < 1e-12 * np.abs(b).max()


def test_align_vectors_single_pair_is_the_shortest_arc(rng):
    for _ in range(20):
        a, b = rng.standard_normal((2, 3))
        q, rssd = align_vectors(3.0 * a, b)
        rot, _ = Rotation.align_vectors(3.0 * a, b)
        assert np.abs(q - from_scipy(rot)).max() < TOL
        moved = quaternion_rotate(q, b)
        assert np.abs(moved / np.linalg.norm(moved) - a / np.linalg.norm(a)).max() < 1e-14
        # Shortest: the angle of the rotation is the angle between the vectors.
        between = np.arctan2(np.linalg.norm(np.cross(a, b)), a @ b)
        assert abs(2 * np.arctan2(np.linalg.norm(q[1:]), q[0]) - between) < 1e-14
        assert abs(rssd - abs(3.0 * np.linalg.norm(a) - np.linalg.norm(b))) < 1e-14


@pytest.mark.parametrize("b", [[1.0, 0, 0], [0, 0, -2.0], [1.0, 2.0, -3.0]])
def test_align_vectors_opposite_pair_is_a_half_turn(b):
    b = np.array(b)
    q, rssd = align_vectors(-b, b)
    assert q[0] == 0.0 and abs(q[1:] @ b) < 1e-15  # a half turn about a normal of b
    # the documented normal (before, a single pair took the SVD's singular vectors,
    # which are opposite only to rounding, and the axis was any normal of b)
    normal = orthonormal_complement(b / np.linalg.norm(b))[1]
    assert np.allclose(q[1:], normal * np.sign(normal[np.nonzero(normal)[0][0]]),
                       rtol=0, atol=1e-15)
    # a few roundings of each component of b (one rotation of a vector of length |b|)
    assert np.abs(quaternion_rotate(q, b) + b).max() < 4 * np.finfo(float).eps * np.linalg.norm(b)
    assert rssd < 1e-15


def test_align_vectors_nearly_opposite_pairs_map_exactly(rng):
    # The naive cross product of nearly opposite vectors points anywhere; the axis must
    # be perpendicular to both, so that b still lands on a.
    for eps in (1e-6, 1e-10, 1e-14):
        b = rng.standard_normal(3)
        a = -b + eps * rng.standard_normal(3)
        q, _ = align_vectors(a, b)
        moved = quaternion_rotate(q, b)
        assert np.abs(moved / np.linalg.norm(moved) - a / np.linalg.norm(a)).max() < 1e-15 * 4


def test_align_vectors_collinear_sets_give_the_shortest_arc(rng):
    u = rng.standard_normal(3)
    v = rng.standard_normal(3)
    a = np.outer([1.0, 2.0, -0.5, 3.0], u)  # all a on one line, some reversed
    b = np.outer([2.0, 1.0, -1.0, 0.5], v)
    q, rssd = align_vectors(a, b)
    q_one, _ = align_vectors(u, v)
    assert np.abs(q - q_one).max() < 1e-14
    # The loss is flat along the turns about the line: q is one of the minimisers.
    turns = axis_angle_to_quaternion(u, np.linspace(0, 2 * np.pi, 9))
    others = quaternion_multiply(turns, q)
    assert all(abs(loss(a, b, o) - rssd**2) < 1e-12 * np.sum(a * a + b * b) for o in others)


def test_align_vectors_reflection_gives_the_best_rotation(rng):
    b = rng.standard_normal((30, 3))
    mirror = np.diag([1.0, -1.0, 1.0])
    a = b @ mirror.T
    q, rssd = align_vectors(a, b)
    rot, their = Rotation.align_vectors(a, b)
    assert np.abs(q - from_scipy(rot)).max() < TOL
    assert np.linalg.det(quaternion_to_matrix(q)) > 0
    assert rssd > 1.0  # the mismatch shows in the residual
    trial = quaternion_multiply(q, random_small_quaternions(0.1, 100, rng=rng))
    assert all(loss(a, b, t) >= rssd**2 - 1e-12 for t in trial)


def test_align_vectors_coplanar_sets_are_unique(rng):
    b = rng.standard_normal((10, 3)) * [1.0, 1.0, 0.0]  # all in the xy plane
    truth = random_quaternions(rng=rng)
    q, rssd = align_vectors(quaternion_rotate(truth, b), b)
    assert up_to_sign_error(q, truth) < 1e-14 and rssd < 1e-13


def test_align_vectors_weights(rng):
    a = rng.standard_normal((12, 3))
    b = rng.standard_normal((12, 3))
    w = rng.random(12)
    w[[2, 5]] = 0.0
    keep = w > 0
    q, rssd = align_vectors(a, b, w)
    q_kept, rssd_kept = align_vectors(a[keep], b[keep], w[keep])
    assert np.abs(q - q_kept).max() < TOL and abs(rssd - rssd_kept) < TOL
    q_scaled, rssd_scaled = align_vectors(a, b, 4.0 * w)
    assert np.abs(q - q_scaled).max() < TOL and abs(rssd_scaled - 2.0 * rssd) < TOL


def test_align_vectors_batches_broadcast(rng):
    b = rng.standard_normal((8, 3))  # one catalogue ...
    truth = random_quaternions((2, 3), rng)
    a = quaternion_rotate(truth[..., None, :], b) + 0.01 * rng.standard_normal((2, 3, 8, 3))
    q, rssd = align_vectors(a, b)  # ... against a (2, 3) batch of observations
    assert q.shape == (2, 3, 4) and rssd.shape == (2, 3)
    for i in range(2):
        for j in range(3):
            qi, ri = align_vectors(a[i, j], b)
            assert np.abs(q[i, j] - qi).max() < TOL and abs(rssd[i, j] - ri) < TOL
    empty = align_vectors(np.zeros((0, 4, 3)), np.zeros((0, 4, 3)))
    assert empty[0].shape == (0, 4) and empty[1].shape == (0,)


def test_align_vectors_large_set_blocks(rng):
    n = 40_000
    a = rng.standard_normal((n, 3))
    b = rng.standard_normal((n, 3))
    w = rng.random(n)
    q, rssd = align_vectors(a, b, w)
    q1, rssd1 = align_vectors(a[None], b[None], w[None])  # one block
    assert np.abs(q - q1[0]).max() < TOL and abs(rssd - rssd1[0]) < 1e-10 * rssd
    rot, _ = Rotation.align_vectors(a, b, w)
    assert np.abs(q - from_scipy(rot)).max() < 1e-11


@pytest.mark.parametrize(
    ("a", "b", "kwargs", "message"),
    [
        (np.ones((3, 3)), np.ones((4, 3)), {}, "the same number of vectors"),
        (np.ones((3, 2)), np.ones((3, 2)), {}, r"a must have shape \(\.\.\., n, 3\)"),
        (np.ones((3, 3)), np.ones((3, 4)), {}, r"b must have shape"),
        (np.zeros((0, 3)), np.zeros((0, 3)), {}, "empty sets"),
        (np.ones((2, 3, 3)), np.ones((3, 3, 3)), {}, "do not broadcast"),
        ([[1.0, np.nan, 0]], [[1.0, 0, 0]], {}, "a contains NaN"),
        ([[1.0, 0, 0]], [[np.inf, 0, 0]], {}, "b contains NaN"),
        (np.zeros((3, 3)), np.ones((3, 3)), {}, "B = sum w a b\\^T = 0"),
        (np.eye(3), np.eye(3), {"weights": [0.0, 0.0, 0.0]}, "weights are all zero"),
        (np.eye(3), np.eye(3), {"weights": [1.0, -1.0, 1.0]}, "non-negative"),
        (np.eye(3), np.eye(3), {"weights": [1.0, 1.0]}, "weights must have shape"),
        (np.eye(3), np.eye(3), {"weights": [1.0, np.nan, 1.0]}, "weights contains NaN"),
        (1e200 * np.eye(3), 1e200 * np.eye(3), {}, "overflow float64"),
    ],
)
def test_align_vectors_bad_input(a, b, kwargs, message):
    with pytest.raises(ValueError, match=message):
        align_vectors(a, b, **kwargs)


# ---------------------------------------------------------------- align_points


def test_align_points_recovers_motion_and_scale(rng):
    truth = random_quaternions(rng=rng)
    t = rng.standard_normal(3) * 100
    b = rng.standard_normal((25, 3)) + 1000.0  # far from the origin: centring matters
    a = quaternion_rotate(truth, b) + t
    q, t_est, rssd = align_points(a, b)
    assert up_to_sign_error(q, truth) < 1e-13
    assert np.abs(t_est - t).max() < 1e-9 and rssd < 1e-10
    q, t_est, s, rssd = align_points(2.5 * a, b, scale=True)
    assert up_to_sign_error(q, truth) < 1e-13
    assert abs(s - 2.5) < 1e-13 and np.abs(t_est - 2.5 * t).max() < 1e-9 and rssd < 1e-10


def test_align_points_matches_scipy_on_centred_points(rng):
    a = rng.standard_normal((40, 3))
    b = rng.standard_normal((40, 3)) + 3.0
    w = rng.random(40)
    q, t, rssd = align_points(a, b, w)
    a_c = np.average(a, axis=0, weights=w)
    b_c = np.average(b, axis=0, weights=w)
    rot, their = Rotation.align_vectors(a - a_c, b - b_c, w)
    assert np.abs(q - from_scipy(rot)).max() < TOL
    assert np.abs(t - (a_c - rot.apply(b_c))).max() < TOL
    assert abs(rssd**2 - their**2) < TOL * np.sum(w * np.sum((a - a_c) ** 2 + (b - b_c) ** 2,
                                                               -1))
    # The residual is that of the fitted points.
    fitted = quaternion_rotate(q, b) + t
    assert abs(rssd**2 - np.sum(w * np.sum((a - fitted) ** 2, -1))) < TOL


def test_align_points_umeyama_scale_is_optimal(rng):
    a = rng.standard_normal((30, 3))
    b = rng.standard_normal((30, 3))
    q, t, s, rssd = align_points(a, b, scale=True)

    def ssd(s_):
        return np.sum((a - (s_ * quaternion_rotate(q, b) + t)) ** 2)

    # At the optimum the loss (with the best t for each s) does not decrease either way.
    for ds in (-1e-3, 1e-3):
        shifted = s + ds
        t_best = a.mean(0) - shifted * quaternion_rotate(q, b.mean(0))
        assert np.sum((a - (shifted * quaternion_rotate(q, b) + t_best)) ** 2) >= rssd**2
    assert abs(ssd(s) - rssd**2) < 1e-12


def test_align_points_mirror_image_gives_a_rotation(rng):
    b = rng.standard_normal((20, 3))
    a = -b + 1.0  # a point reflection and a shift
    q, t, rssd = align_points(a, b)
    assert np.linalg.det(quaternion_to_matrix(q)) > 0 and rssd > 1.0


def test_align_points_two_points_give_the_shortest_arc(rng):
    b = rng.standard_normal((2, 3))
    truth = random_quaternions(rng=rng)
    a = quaternion_rotate(truth, b) + [1.0, 2.0, 3.0]
    q, t, rssd = align_points(a, b)
    assert rssd < 1e-14
    q_arc, _ = align_vectors(a[1] - a[0], b[1] - b[0])
    assert np.abs(q - q_arc).max() < 1e-14


def test_align_points_batches(rng):
    b = rng.standard_normal((3, 10, 3))
    a = rng.standard_normal((2, 1, 10, 3))
    q, t, s, rssd = align_points(a, b, scale=True)
    assert q.shape == (2, 3, 4) and t.shape == (2, 3, 3) and s.shape == (2, 3)
    qi, ti, si, ri = align_points(a[1, 0], b[2], scale=True)
    assert np.abs(q[1, 2] - qi).max() < TOL and np.abs(t[1, 2] - ti).max() < TOL
    assert abs(s[1, 2] - si) < TOL and abs(rssd[1, 2] - ri) < TOL


def test_align_points_large_set(rng):
    n = 40_000
    b = rng.standard_normal((n, 3))
    truth = random_quaternions(rng=rng)
    a = quaternion_rotate(truth, b) + [5.0, -1.0, 2.0] + 1e-3 * rng.standard_normal((n, 3))
    q, t, rssd = align_points(a, b)
    q1, t1, rssd1 = align_points(a[None], b[None])
    assert np.abs(q - q1[0]).max() < TOL and np.abs(t - t1[0]).max() < TOL
    assert abs(rssd - rssd1[0]) < 1e-10 * rssd


@pytest.mark.parametrize(
    ("a", "b", "message"),
    [
        ([[1.0, 2.0, 3.0]], [[0.0, 1.0, 0.0]], "fewer than two distinct points"),
        (np.ones((4, 3)), np.ones((4, 3)), "fewer than two distinct points"),
        (np.ones((4, 3)), np.ones((5, 3)), "the same number of vectors"),
        ([[1.0, 2.0, np.nan]] * 2, np.eye(3)[:2], "a contains NaN"),
    ],
)
def test_align_points_bad_input(a, b, message):
    with pytest.raises(ValueError, match=message):
        align_points(a, b)


def test_align_points_scale_must_be_bool():
    with pytest.raises(TypeError, match="scale must be True or False"):
        align_points(np.eye(3), np.eye(3), scale="yes")


def test_matrix_input_of_mean_is_checked_with_the_package_tolerance(rng):
    R = quaternion_to_matrix(cluster(rng, 5, 0.5))
    noisy = R + 1e-9
    assert np.abs(rotation_mean(noisy) - rotation_mean(R)).max() < 1e-8
    assert np.abs(matrix_to_quaternion(rotation_mean(R))
                  - rotation_mean(matrix_to_quaternion(R))).max() < TOL


def test_mean_of_a_set_of_one_is_its_canonical_rotation():
    q = np.array([[[-0.5, 0.5, -0.5, 0.5]], [[0.0, -3.0, 4.0, 0.0]], [[2e-300, 0, 0, 0]]])
    assert rotation_mean(q).tobytes() == quaternion_canonical(q[:, 0]).tobytes()
    np.testing.assert_allclose(rotation_mean(q, method="geodesic"),
                               quaternion_canonical(q[:, 0]), rtol=0, atol=1e-15)
    R = quaternion_to_matrix(q[1, 0])
    np.testing.assert_allclose(rotation_mean(R[None]), R, rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match="zero quaternion"):
        rotation_mean([[0.0, 0.0, 0.0, 0.0]])
