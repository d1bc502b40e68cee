"""Tests of rot3d.random: uniform points on spheres, Haar rotations, small rotations.

The distribution tests are Kolmogorov-Smirnov tests with fixed seeds, so they are
deterministic; the significance threshold ``P_MIN`` is only a guard against a wrong law,
and each law is also shown to *fail* the test of a different law (the tests have power).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

import rot3d
from rot3d import (
    _blocks,
    quaternion_to_matrix,
    random_quaternions,
    random_rotation_matrices,
    random_rotations_nd,
    random_small_quaternions,
    random_unit_vectors,
)

P_MIN = 1e-3  # a correct sampler passes with these seeds; a wrong law gives p < 1e-6
N = 20_000


def quaternion_angles(q):
    """Rotation angles in [0, pi] of unit quaternions, by atan2 (accurate at 0 and pi)."""
    return 2.0 * np.arctan2(np.linalg.norm(q[..., 1:], axis=-1), np.abs(q[..., 0]))


def matrix_angles(R):
    """Rotation angles in [0, pi] of 3x3 rotation matrices."""
    s = 0.5 * np.linalg.norm(
        np.stack(
            [R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]],
            axis=-1,
        ),
        axis=-1,
    )
    c = 0.5 * (np.trace(R, axis1=-2, axis2=-1) - 1.0)
    return np.arctan2(s, c)


def haar_angle_cdf(max_angle):
    """CDF of the angle of a Haar rotation conditioned on angle <= max_angle."""

    def cdf(t):
        t = np.clip(t, 0.0, max_angle)
        return (t - np.sin(t)) / (max_angle - np.sin(max_angle))

    return cdf


def ball_angle_cdf(max_angle):
    def cdf(t):
        return np.clip(t / max_angle, 0.0, 1.0) ** 3

    return cdf


def sphere_coordinate_cdf(dim):
    """CDF of one coordinate of a uniform point of S^(dim-1): (x+1)/2 ~ Beta(a, a)."""
    a = 0.5 * (dim - 1)
    return lambda x: stats.beta.cdf(0.5 * (x + 1.0), a, a)


def pvalue(sample, cdf):
    return stats.kstest(np.ravel(sample), cdf).pvalue


# ------------------------------------------------------------------------ unit vectors


@pytest.mark.parametrize("dim", [2, 3, 4, 7])
def test_unit_vectors_are_uniform(dim):
    x = random_unit_vectors(dim, size=N, rng=11)
    np.testing.assert_allclose(np.linalg.norm(x, axis=-1), 1.0, atol=1e-15)
    for k in {0, dim - 1}:
        assert pvalue(x[:, k], sphere_coordinate_cdf(dim)) > P_MIN


def test_archimedes_z_is_uniform_on_the_2_sphere():
    z = random_unit_vectors(3, size=N, rng=12)[:, 2]
    assert pvalue(z, stats.uniform(-1, 2).cdf) > P_MIN
    # power: the normalised uniform cube is not uniform on the sphere
    cube = np.random.default_rng(12).uniform(-1, 1, size=(N, 3))
    cube /= np.linalg.norm(cube, axis=-1, keepdims=True)
    assert pvalue(cube[:, 2], stats.uniform(-1, 2).cdf) < 1e-6


def test_unit_vectors_in_the_plane_have_uniform_angles():
    x = random_unit_vectors(2, size=N, rng=13)
    angle = np.arctan2(x[:, 1], x[:, 0])
    assert pvalue(angle, stats.uniform(-np.pi, 2 * np.pi).cdf) > P_MIN


def test_unit_vectors_in_one_dimension_are_random_signs():
    x = random_unit_vectors(1, size=1000, rng=14)
    assert set(np.unique(x)) == {-1.0, 1.0}
    assert 400 < np.count_nonzero(x > 0) < 600


def test_zero_gaussian_draws_are_redrawn():
    class ZeroFirst(np.random.Generator):
        """A generator whose first normal draw is all zeros (a measure-zero event)."""

        def __init__(self):
            super().__init__(np.random.PCG64(0))
            self.calls = 0

        def standard_normal(self, *args, **kwargs):
            out = super().standard_normal(*args, **kwargs)
            self.calls += 1
            if self.calls == 1:
                out[..., 0, :] = 0.0
            return out

    gen = ZeroFirst()
    x = random_unit_vectors(3, size=(4,), rng=gen)
    assert gen.calls == 2
    assert np.all(np.isfinite(x))
    np.testing.assert_allclose(np.linalg.norm(x, axis=-1), 1.0, atol=1e-15)


# ------------------------------------------------------------------- Haar quaternions


def test_random_quaternions_are_haar():
    q = random_quaternions(size=N, rng=21)
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-15)
    assert np.all(q[:, 0] >= 0)
    t = quaternion_angles(q)
    assert pvalue(t, haar_angle_cdf(np.pi)) > P_MIN
    # the axes are uniform too (Archimedes again)
    axes = q[:, 1:] / np.linalg.norm(q[:, 1:], axis=-1, keepdims=True)
    assert pvalue(axes[:, 2], stats.uniform(-1, 2).cdf) > P_MIN
    # power: a uniform angle on [0, pi] fails
    uniform_angles = np.random.default_rng(21).uniform(0, np.pi, N)
    assert pvalue(uniform_angles, haar_angle_cdf(np.pi)) < 1e-6


def test_one_random_quaternion_is_the_batch_of_one():
    # The single draw runs the operations of the block kernel on Python floats.
    for seed in range(100):
        np.testing.assert_array_equal(random_quaternions(rng=seed),
                                      random_quaternions(size=1, rng=seed)[0])
        # (batches of matrices are assembled by a BLAS product: equal to rounding)
        np.testing.assert_allclose(random_rotation_matrices(rng=seed),
                                   random_rotation_matrices(size=1, rng=seed)[0],
                                   rtol=0, atol=2e-15)


def test_the_first_haar_quaternions_do_not_depend_on_the_batch_size():
    large = random_quaternions(size=3 * _blocks.BLOCK_ROWS, rng=31)
    for size in (1, 10, 1000):
        np.testing.assert_array_equal(random_quaternions(size=size, rng=31), large[:size])


class _FixedFirstDraws(np.random.Generator):
    """A generator whose first ``random`` call returns the given draws as the three draws
    of the first quaternion (probability-zero events, but floating point is finite)."""

    def __init__(self, first):
        super().__init__(np.random.PCG64(0))
        self.first = first

    def random(self, *args, **kwargs):
        out = super().random(*args, **kwargs)
        if self.first is not None:
            out.reshape(-1, 3)[0], self.first = self.first, None
        return out


@pytest.mark.parametrize("size", [None, 3, 2 * _blocks.BLOCK_ROWS + 1])
@pytest.mark.parametrize(("draws", "expected"), [
    # u1 = 0: the (w, z) circle has radius 0, and x = cos(-pi) = -1 must flip to +1
    ((0.0, 0.0, 0.3), [0.0, 1.0, 0.0, 0.0]),
    # u1 = 1 - 2**-53, u3 = 0: b = -pi/2, w = r cos(b) is tiny but positive, z ~ -1
    ((1.0 - 2.0**-53, 0.5, 0.0), None),
])
def test_haar_quaternions_at_the_edges_of_the_draws(size, draws, expected):
    q = random_quaternions(size=size, rng=_FixedFirstDraws(np.array(draws)))
    first = q if size is None else q[0]
    assert first[0] >= 0
    np.testing.assert_allclose(np.linalg.norm(first), 1.0, rtol=0, atol=1e-15)
    if expected is not None:
        np.testing.assert_allclose(first, expected, rtol=0, atol=1e-15)
        assert first[1] > 0  # the canonical sign: the first non-zero component positive
    else:
        assert first[3] < -0.999


def test_haar_quaternions_are_invariant_under_rotation():
    # The uniform law on the 3-sphere is rotation invariant: the component of q along
    # any fixed unit p has the law of its component along [1, 0, 0, 0].
    q = random_quaternions(size=N, rng=22)
    p = np.array([0.5, 0.5, -0.5, 0.5])
    w_rotated = np.abs(q @ p)
    assert stats.ks_2samp(w_rotated, q[:, 0]).pvalue > P_MIN


def test_random_rotation_matrices_are_haar():
    R = random_rotation_matrices(size=N, rng=23)
    np.testing.assert_allclose(
        np.swapaxes(R, -1, -2) @ R, np.broadcast_to(np.eye(3), R.shape), atol=1e-15
    )
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-14)
    assert pvalue(matrix_angles(R), haar_angle_cdf(np.pi)) > P_MIN
    # the same draws as the quaternions (normalised once, not twice: equal to rounding)
    np.testing.assert_allclose(R, quaternion_to_matrix(random_quaternions(size=N, rng=23)),
                               rtol=0, atol=2e-15)
    # E[R] = 0 (5 standard errors: sqrt(1/3 / N) ~ 0.004)
    assert np.abs(R.mean(axis=0)).max() < 0.02


# ------------------------------------------------------------------------------- SO(n)


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5, 7])
def test_random_rotations_nd_are_rotations(n):
    R = random_rotations_nd(n, size=500, rng=30 + n)
    assert R.shape == (500, n, n)
    np.testing.assert_allclose(
        np.swapaxes(R, -1, -2) @ R, np.broadcast_to(np.eye(n), R.shape), atol=2e-15
    )
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-14)


def test_random_rotations_in_3d_have_the_haar_angle_law():
    R = random_rotations_nd(3, size=N, rng=33)
    assert pvalue(matrix_angles(R), haar_angle_cdf(np.pi)) > P_MIN
    # and the same law of the trace as the quaternion sampler
    other = random_rotation_matrices(size=N, rng=34)
    traces = np.trace(R, axis1=-2, axis2=-1)
    assert stats.ks_2samp(traces, np.trace(other, axis1=-2, axis2=-1)).pvalue > P_MIN


def test_the_sign_correction_matters():
    # power: the raw Q of numpy's QR (no Mezzadri sign fix, det made +1) is not Haar.
    Z = np.random.default_rng(35).standard_normal((N, 3, 3))
    Q = np.linalg.qr(Z)[0]
    Q[:, :, 0] *= np.sign(np.linalg.det(Q))[:, None]
    assert pvalue(matrix_angles(Q), haar_angle_cdf(np.pi)) < 1e-6


def test_random_rotations_in_2d_have_uniform_angles():
    R = random_rotations_nd(2, size=N, rng=36)
    angle = np.arctan2(R[:, 1, 0], R[:, 0, 0])
    assert pvalue(angle, stats.uniform(-np.pi, 2 * np.pi).cdf) > P_MIN


@pytest.mark.parametrize("n", [4, 5])
def test_random_rotations_nd_moments_and_columns(n):
    R = random_rotations_nd(n, size=N, rng=40 + n)
    # E[R_ij] = 0, E[R_ij^2] = 1/n (5 standard errors)
    assert np.abs(R.mean(axis=0)).max() < 5 * np.sqrt(1 / n / N)
    assert np.abs((R**2).mean(axis=0) - 1 / n).max() < 5 * np.sqrt(2 / n**2 / N)
    # every column, including the one whose sign fixes det = +1, is uniform on S^(n-1)
    for column in (0, n - 1):
        assert pvalue(R[:, 0, column], sphere_coordinate_cdf(n)) > P_MIN
        assert pvalue(R[:, n - 1, column], sphere_coordinate_cdf(n)) > P_MIN


def test_random_rotations_nd_are_conjugation_invariant():
    # Haar is invariant under R -> g R g^T; compare the laws of one entry.
    n = 4
    R = random_rotations_nd(n, size=N, rng=47)
    g = random_rotations_nd(n, rng=48)
    conjugated = g @ R @ g.T
    assert stats.ks_2samp(conjugated[:, 0, 1], R[:, 0, 1]).pvalue > P_MIN


# ----------------------------------------------------------------- small rotations


@pytest.mark.parametrize("max_angle", [1e-10, 0.1, 1.0, np.pi])
def test_small_haar_rotations_have_the_conditioned_haar_law(max_angle):
    q = random_small_quaternions(max_angle, size=N, rng=51)
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-15)
    assert np.all(q[:, 0] >= 0)
    t = quaternion_angles(q)
    assert t.max() <= max_angle * (1 + 1e-15)
    if max_angle > 1e-6:
        assert pvalue(t, haar_angle_cdf(max_angle)) > P_MIN
    else:  # (t - sin t) underflows the direct formula; the limit law is (t/e)^3
        assert pvalue(t / max_angle, ball_angle_cdf(1.0)) > P_MIN
    axes = q[:, 1:] / np.linalg.norm(q[:, 1:], axis=-1, keepdims=True)
    assert pvalue(axes[:, 0], stats.uniform(-1, 2).cdf) > P_MIN


@pytest.mark.parametrize("max_angle", [0.1, 1.0, np.pi])
def test_small_ball_rotations_have_the_ball_law(max_angle):
    q = random_small_quaternions(max_angle, size=N, rng=52, method="ball")
    t = quaternion_angles(q)
    assert t.max() <= max_angle * (1 + 1e-15)
    assert pvalue(t, ball_angle_cdf(max_angle)) > P_MIN
    # rotation vectors uniform in the ball: each coordinate of v / e has density
    # (3/4)(1 - x^2) on [-1, 1]
    v = q[:, 1:] / np.linalg.norm(q[:, 1:], axis=-1, keepdims=True) * t[:, None]
    x = v[:, 1] / max_angle
    assert pvalue(x, lambda x: 0.25 * (2 + 3 * x - x**3)) > P_MIN


def test_the_two_small_rotation_laws_are_told_apart():
    # power: the ball recipe is not the Haar law at max_angle = pi (nor at 2; at 1 the
    # laws differ by ~t^2/12 relative and 20 000 draws no longer tell them apart)...
    for max_angle in (np.pi, 2.0):
        ball = quaternion_angles(random_small_quaternions(max_angle, size=N, rng=53, method="ball"))
        assert pvalue(ball, haar_angle_cdf(max_angle)) < 1e-6
    # ...and the Haar sampler fails the ball law at pi
    haar = quaternion_angles(random_small_quaternions(np.pi, size=N, rng=54))
    assert pvalue(haar, ball_angle_cdf(np.pi)) < 1e-6
    # and the uniform-angle shortcut fails both
    t = np.random.default_rng(55).uniform(0, 0.1, N)
    assert pvalue(t, haar_angle_cdf(0.1)) < 1e-6


def test_small_haar_rotations_at_pi_match_random_quaternions():
    a = quaternion_angles(random_small_quaternions(np.pi, size=N, rng=56))
    b = quaternion_angles(random_quaternions(size=N, rng=57))
    assert stats.ks_2samp(a, b).pvalue > P_MIN


def test_max_angle_accepts_numpy_scalars():
    for e in (np.float32(0.5), np.array(0.5), np.int64(1), 1):
        q = random_small_quaternions(e, size=50, rng=3)
        assert quaternion_angles(q).max() <= float(e) * (1 + 1e-7)
    with pytest.raises(TypeError, match="real number"):
        random_small_quaternions(np.array([0.5]))


def test_zero_max_angle_gives_identities():
    for method in ("haar", "ball"):
        q = random_small_quaternions(0.0, size=(2, 3), rng=1, method=method)
        np.testing.assert_array_equal(q, np.broadcast_to([1.0, 0, 0, 0], (2, 3, 4)))
        assert not np.any(np.signbit(q))  # no -0.0


def test_small_rotations_are_tiny_for_tiny_max_angle():
    q = random_small_quaternions(1e-300, size=100, rng=2)
    assert np.all(np.isfinite(q))
    assert np.all(quaternion_angles(q) <= 1e-300)
    assert np.any(q[:, 1:] != 0)


# -------------------------------------------------------------- shapes, seeds, errors

SAMPLERS = {
    "unit_vectors": (lambda size, rng: random_unit_vectors(5, size=size, rng=rng), (5,)),
    "quaternions": (lambda size, rng: random_quaternions(size=size, rng=rng), (4,)),
    "matrices": (lambda size, rng: random_rotation_matrices(size=size, rng=rng), (3, 3)),
    "so_n": (lambda size, rng: random_rotations_nd(4, size=size, rng=rng), (4, 4)),
    "small_haar": (lambda size, rng: random_small_quaternions(0.3, size, rng), (4,)),
    "small_ball": (
        lambda size, rng: random_small_quaternions(0.3, size, rng, method="ball"),
        (4,),
    ),
}


@pytest.mark.parametrize("name", list(SAMPLERS))
@pytest.mark.parametrize(
    ("size", "shape"), [(None, ()), (5, (5,)), ((2, 3), (2, 3)), (0, (0,)), (np.int64(2), (2,))]
)
def test_sizes(name, size, shape):
    sampler, trailing = SAMPLERS[name]
    assert sampler(size, 0).shape == shape + trailing


@pytest.mark.parametrize("name", list(SAMPLERS))
def test_reproducibility(name):
    sampler, _ = SAMPLERS[name]
    np.testing.assert_array_equal(sampler(7, 123), sampler(7, 123))
    np.testing.assert_array_equal(sampler(7, np.random.default_rng(123)), sampler(7, 123))
    assert not np.array_equal(sampler(7, 123), sampler(7, 124))
    # a Generator is advanced, not reset
    gen = np.random.default_rng(5)
    first, second = sampler(3, gen), sampler(3, gen)
    assert not np.array_equal(first, second)
    # SeedSequence is accepted too
    np.testing.assert_array_equal(
        sampler(2, np.random.SeedSequence(9)), sampler(2, np.random.SeedSequence(9))
    )
    assert np.all(np.isfinite(sampler(2, None)))


@pytest.mark.parametrize("name", list(SAMPLERS))
@pytest.mark.parametrize(
    ("size", "rng", "error", "match"),
    [
        (3, "abc", TypeError, "rng must be"),
        (3, 1.5, TypeError, "rng must be"),
        (3, np.random.RandomState(0), TypeError, "RandomState"),
        (-1, 0, ValueError, "non-negative"),
        ((2, -1), 0, ValueError, "non-negative"),
        (2.5, 0, TypeError, "size must be"),
        ([2, 3], 0, TypeError, "size must be"),
    ],
)
def test_bad_size_and_rng(name, size, rng, error, match):
    sampler, _ = SAMPLERS[name]
    with pytest.raises(error, match=match):
        sampler(size, rng)


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (lambda: random_unit_vectors(0), ValueError, "at least 1"),
        (lambda: random_unit_vectors(3.0), TypeError, "integer"),
        (lambda: random_unit_vectors(True), TypeError, "integer"),
        (lambda: random_rotations_nd(0), ValueError, "at least 1"),
        (lambda: random_rotations_nd("3"), TypeError, "integer"),
        (lambda: random_small_quaternions(-0.1), ValueError, r"\[0, pi\]"),
        (lambda: random_small_quaternions(4.0), ValueError, r"\[0, pi\]"),
        (lambda: random_small_quaternions(np.nan), ValueError, r"\[0, pi\]"),
        (lambda: random_small_quaternions(np.inf), ValueError, r"\[0, pi\]"),
        (lambda: random_small_quaternions("0.1"), TypeError, "real number"),
        (lambda: random_small_quaternions(None), TypeError, "real number"),
        (lambda: random_small_quaternions(True), TypeError, "bool"),
        (lambda: random_small_quaternions(0.1, method="uniform"), ValueError, "method"),
        (lambda: random_small_quaternions(0.1, method=None), ValueError, "method"),
    ],
)
def test_bad_parameters(call, error, match):
    with pytest.raises(error, match=match):
        call()


def test_method_is_keyword_only():
    with pytest.raises(TypeError):
        random_small_quaternions(0.1, 3, 0, "ball")


def test_exports():
    for name in (
        "random_unit_vectors",
        "random_quaternions",
        "random_rotation_matrices",
        "random_rotations_nd",
        "random_small_quaternions",
    ):
        assert getattr(rot3d, name) is getattr(rot3d.random, name)


@pytest.mark.parametrize("size", [2, 3, 4, 5, (2, 2), (1, 3)])
def test_a_few_random_rotations_are_the_first_rows_of_a_batch(size):
    # up to four are drawn one by one: the same draws, in the same order, and the bits
    many_q = rot3d.random_quaternions(40, rng=11)
    many_R = rot3d.random_rotation_matrices(40, rng=11)
    q = rot3d.random_quaternions(size, rng=11)
    R = rot3d.random_rotation_matrices(size, rng=11)
    k = int(np.prod(size))
    assert q.shape == np.shape(np.empty(size)) + (4,) and R.shape == q.shape[:-1] + (3, 3)
    assert q.reshape(-1, 4).tobytes() == many_q[:k].tobytes()
    assert R.reshape(-1, 3, 3).tobytes() == many_R[:k].tobytes()
