"""The compiled measures' arithmetic shortcuts keep their results: the 2 x 2 determinant
written out gives the elimination's bits, the Jacobi rotation annihilates the pair in every
form, its convergence test of squares answers as the square roots', and the secular solve
stops at its converged root (against 50-digit arithmetic, hexa-like clustered poles
included)."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("numba")
from sccli.kernels.compiled.jacobi import (  # noqa: E402
    HIGH_SQUARE,
    LOW_SQUARE,
    ORTHOGONAL,
    orthogonal,
    rotation,
)
from sccli.kernels.compiled.linalg import determinant_2, determinant_in_place  # noqa: E402
from sccli.kernels.compiled.measure import sigma_min_diagonal  # noqa: E402


def test_the_written_out_2x2_determinant_is_the_eliminations_bit_for_bit():
    """Random, pivoting (|a10| > |a00|), exactly singular, zero pivots, signed zeros and
    spread scales: the same float as the loop of :func:`determinant_in_place`."""
    rng = np.random.default_rng(12)
    cases = list(rng.normal(size=(3000, 2, 2)) * 10.0 ** rng.uniform(-150, 150, (3000, 1, 1)))
    row = rng.normal(size=2)
    cases += [
        np.array([row, 3.0 * row]),  # exactly singular
        np.array([[0.0, 1.0], [0.0, 2.0]]),  # no pivot in the first column
        np.array([[0.0, 1.0], [2.0, 3.0]]),  # a swap forced by a zero
        np.array([[1.0, 2.0], [0.5, 1.0]]),  # the second pivot vanishes exactly
        np.array([[-0.0, 1.0], [0.0, -1.0]]),
        np.zeros((2, 2)),
    ]
    for a in cases:
        expect = determinant_in_place(a.copy())
        got = determinant_2(a[0, 0], a[0, 1], a[1, 0], a[1, 1])
        assert got == expect or (math.isnan(got) and math.isnan(expect)), a
        assert math.copysign(1.0, got) == math.copysign(1.0, expect) or got != 0.0


def _annihilated(alpha, beta, gamma, c, s):
    """The dot product of the two columns after the rotation ``(c, s)``, relative to the
    columns' norms (from the Gram entries: ``(c^2 - s^2) gamma + c s (alpha - beta)``)."""
    return abs((c * c - s * s) * gamma + c * s * (alpha - beta)) / math.sqrt(alpha * beta)


def _reference(d, g):
    """The textbook rotation through ``zeta = d / g`` (Golub and Van Loan, 8.5)."""
    zeta = d / g
    t = (1.0 if zeta >= 0 else -1.0) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
    c = 1.0 / math.sqrt(1.0 + t * t)
    return c, c * t


def test_the_rotation_is_orthogonal_and_annihilates_the_pair_in_every_form():
    """The two-square-root form, the small-angle form (``c = 1``) and the scale-free form
    (squares that would overflow or underflow) agree with the textbook rotation to a few
    ulps, are orthogonal to rounding and make the pair orthogonal; at equal norms the angle
    is 45 degrees."""
    rng = np.random.default_rng(4)
    small = 0
    for _ in range(6000):
        alpha, beta = rng.uniform(0.01, 2.0, 2)
        gamma = rng.uniform(-1, 1) * math.sqrt(alpha * beta) * 10.0 ** rng.uniform(-15, 0)
        d, g = beta - alpha, 2.0 * gamma
        small += d * d + g * g == d * d
        expect = _reference(d, g)
        for scale in (1.0, 1e-200, 1e200):  # the last two: the scale-free branch
            c, s = rotation(d * scale, g * scale)
            if scale != 1.0:
                assert not (LOW_SQUARE < abs(g * scale) < HIGH_SQUARE)
            assert abs(c - expect[0]) <= 4 * np.spacing(1.0)
            assert abs(s - expect[1]) <= 4 * np.spacing(abs(expect[1]))
            assert abs(c * c + s * s - 1.0) <= 4 * np.spacing(1.0)
            assert _annihilated(alpha, beta, gamma, c, s) <= 1e-15
    assert small > 100  # the small-angle form was exercised
    for g in (0.5, -0.5):
        c, s = rotation(0.0, g)
        assert abs(c - math.sqrt(0.5)) <= np.spacing(1.0) and abs(abs(s) - c) <= np.spacing(1.0)


def test_the_convergence_test_of_squares_is_the_square_roots():
    """``orthogonal`` compares squares inside its range and square roots outside: the
    answer of ``|gamma| <= ORTHOGONAL sqrt(alpha beta)`` except within rounding of the
    threshold, also for tiny and huge columns and ``gamma = 0``."""
    rng = np.random.default_rng(6)
    for _ in range(20000):
        scale = 10.0 ** rng.uniform(-160, 160)
        alpha, beta = rng.uniform(0.1, 2.0, 2) * scale
        ratio = 10.0 ** rng.uniform(-18, -12)
        gamma = rng.choice([-1, 1]) * ratio * math.sqrt(alpha) * math.sqrt(beta)
        if abs(math.log10(ratio / ORTHOGONAL)) < 1e-9:
            continue  # at the threshold: either answer is right
        assert orthogonal(alpha, beta, gamma) == (ratio <= ORTHOGONAL)
    assert orthogonal(1e-200, 1e-200, 0.0) and not orthogonal(1e-200, 1e-200, 1e-210)
    assert orthogonal(1.0, 1.0, 0.0) and not orthogonal(1.0, 1.0, 1e-14)


def _secular_cases(rng, count):
    """``(a, b)`` of ``[b | diag(a)]`` for n = 3..6: generic, clustered ``a`` (the hexa's
    pairs of chains: poles ~1e-6 apart) and tiny ``b`` entries (the root next to a pole)."""
    for trial in range(count):
        n = 3 + trial % 4
        a = rng.uniform(0.2, 0.6, n)
        b = rng.normal(size=n) * 10.0 ** rng.uniform(-3, 0, n)
        if trial % 2:
            a[1::2] = a[0::2][: len(a[1::2])] * (1 + 1e-6 * rng.uniform(-1, 1))
        if trial % 3 == 0:
            b[int(rng.integers(n))] *= 1e-5
        yield a, b


def test_the_secular_solve_stops_at_its_root_to_50_digits():
    """``sigma_min([b | diag(a)])`` against the smallest eigenvalue of ``diag(a^2) + b b^T``
    in 50-digit arithmetic (mpmath), to 1e-14 relative: the converged Newton iterate, also
    where the correction falls below half an ulp before the bracket closes."""
    import mpmath

    mpmath.mp.dps = 50
    rng = np.random.default_rng(8)
    for a, b in _secular_cases(rng, 300):
        n = len(a)
        m = mpmath.matrix(n, n)
        for i in range(n):
            for j in range(n):
                m[i, j] = mpmath.mpf(float(b[i])) * mpmath.mpf(float(b[j]))
            m[i, i] += mpmath.mpf(float(a[i])) ** 2
        expect = float(mpmath.sqrt(min(mpmath.eigsy(m, eigvals_only=True))))
        got = sigma_min_diagonal(a, b)
        assert abs(got - expect) <= 1e-14 * expect, (a, b, got, expect)


def _smooth_matrices(rng, count, k, low):
    """``count`` nearby ``k x k`` matrices along a smooth path: ``U(t) diag(sigma(t)) V(t)^T``
    with rotating ``U, V`` and the smallest singular value passing ``low`` times the largest
    (a near-singular stretch), then a repeated column (exactly singular)."""
    gen_u, gen_v = rng.normal(size=(2, k, k))
    gen_u, gen_v = gen_u - gen_u.T, gen_v - gen_v.T  # skew: expm of t * gen is orthogonal
    from scipy.linalg import expm

    base_u, base_v = (np.linalg.qr(rng.normal(size=(k, k)))[0] for _ in range(2))
    out = []
    for t in np.linspace(0.0, 1.0, count):
        sigma = np.linspace(2.0, 0.5, k)
        sigma[-1] = max(low, abs(t - 0.5)) * 2.0
        u, v = base_u @ expm(1e-2 * t * gen_u), base_v @ expm(1e-2 * t * gen_v)
        out.append((u * sigma) @ v.T)
    singular = out[-1].copy()
    singular[:, -1] = singular[:, 0]
    return out + [singular, out[0]]


@pytest.mark.parametrize("k", [2, 3, 4, 6])
def test_the_warm_started_svd_is_lapacks_along_a_run(k):
    """:func:`sigma_min_warm` along runs of nearby matrices (a near-singular stretch, an
    exactly singular one, a zero matrix, a jump back to the start) against LAPACK to a few
    ``eps`` of the largest singular value, as the cold :func:`sigma_min` is held, and to the
    cold one to ``1e-14`` relative (the convergence test's class; plus rounding at an exactly
    singular matrix); and started warm after its first matrix (2 x 2: always cold, the
    cold bits)."""
    from sccli.kernels.compiled.jacobi import (
        LEFT,
        RIGHT,
        WARM_MIN,
        sigma_min,
        sigma_min_warm,
        warm_scratch,
    )

    rng = np.random.default_rng(k)
    eps = np.finfo(float).eps
    for low in (0.3, 1e-6, 1e-13):
        run = _smooth_matrices(rng, 200, k, low)
        run.insert(100, np.zeros((k, k)))  # no directions: the next starts cold
        basis, state = warm_scratch(k, True)
        b = np.empty((k, k))
        warm_seen = 0
        for a in run:
            warm_seen += state[0] in (RIGHT, LEFT)
            got = sigma_min_warm(a, basis, b, state)
            expect = np.linalg.svd(a, compute_uv=False)
            cold = sigma_min(a.copy())
            assert abs(got - expect[-1]) <= 8 * eps * max(expect[0], 1e-300), (a, got, expect)
            assert abs(got - cold) <= 1e-14 * cold + 2 * eps * expect[0], (a, got, cold)
            assert got == cold or k >= WARM_MIN
        assert warm_seen >= len(run) - 3 if k >= WARM_MIN else warm_seen == 0
    # unrelated matrices, every third rank deficient (a repeated column: found by the test
    # of the batch, a noise column of norm 1e-157 gave the next start a non-orthogonal basis)
    basis, state = warm_scratch(k, True)
    b = np.empty((k, k))
    for j in range(300):
        a = rng.normal(size=(k, k)) * 10.0 ** rng.uniform(-3, 3)
        if j % 3 == 1:
            a[:, -1] = a[:, 0]
        got = sigma_min_warm(a, basis, b, state)
        expect = np.linalg.svd(a, compute_uv=False)
        assert abs(got - expect[-1]) <= 8 * eps * expect[0], (j, a, got, expect)


def test_a_noise_column_near_underflow_starts_the_next_matrix_cold():
    """The case the batch test found: Jacobi leaves a repeated column's remainder at norm
    ~1e-157 (its square subnormal), which never passes the convergence test (60 sweeps) and
    whose normalised direction is not orthogonal to the others; the next matrix must not
    start from it (it gave 6.6e-17 for 0.22)."""
    from sccli.kernels.compiled.jacobi import COLD, sigma_min_warm, warm_scratch

    rng = np.random.default_rng(5)
    rng.normal(size=(50, 2, 2)), rng.normal(size=(50, 3, 3))  # the batch test's draws
    a = rng.normal(size=(50, 6, 6))
    a[1, :, -1] = a[1, :, 0]
    basis, state = warm_scratch(6, True)
    b = np.empty((6, 6))
    for j in (0, 1, 3):
        got = sigma_min_warm(a[j], basis, b, state)
        expect = np.linalg.svd(a[j], compute_uv=False)
        assert abs(got - expect[-1]) <= 8 * np.finfo(float).eps * expect[0], j
        if j == 1:
            assert state[0] == COLD


def test_the_warm_started_svd_against_50_digits():
    """Near-singular 6 x 6 matrices along a run (sigma_min down to 1e-14 of the largest):
    against 50-digit arithmetic (mpmath), to a few eps absolutely, as the cold one."""
    import mpmath

    from sccli.kernels.compiled.jacobi import sigma_min_warm, warm_scratch

    mpmath.mp.dps = 50
    rng = np.random.default_rng(31)
    eps = np.finfo(float).eps
    run = _smooth_matrices(rng, 41, 6, 1e-14)
    basis, state = warm_scratch(6, True)
    b = np.empty((6, 6))
    for j, a in enumerate(run):
        got = sigma_min_warm(a, basis, b, state)
        if j % 4 == 0 or j in (20, 21):
            exact = min(mpmath.svd_r(mpmath.matrix(a.tolist()), compute_uv=False))
            assert abs(got - float(exact)) <= 8 * eps * 2.0, (j, got, float(exact))


def test_the_scalar_2x2_svd_is_the_array_ones_bit_for_bit():
    """``sigma_min_2`` (scalars) against :func:`sigma_min` on the same 2 x 2 matrices:
    random, spread scales, a repeated column, orthogonal columns, zeros."""
    from sccli.kernels.compiled.jacobi import sigma_min, sigma_min_2

    rng = np.random.default_rng(22)
    cases = list(rng.normal(size=(3000, 2, 2)) * 10.0 ** rng.uniform(-160, 160, (3000, 1, 1)))
    col = rng.normal(size=2)
    cases += [np.stack([col, col], axis=1), np.array([[1.0, 0.0], [0.0, 2.0]]), np.zeros((2, 2))]
    for a in cases:
        expect = sigma_min(a.copy())
        assert sigma_min_2(a[0, 0], a[1, 0], a[0, 1], a[1, 1]) == expect, a
