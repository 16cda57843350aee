"""A run's samples evaluated in one compiled pass (:func:`sccli.kernels.batched.evaluate`) give
the numbers of numpy's :func:`sccli.core.sc.linearize`, ``nu`` and :func:`sccli.core.sc.measures`
(to 1e-12), and the bits of the separate compiled batch calls they replace; a ``track`` run is
the same with and without the pass."""

from __future__ import annotations

import numpy as np
import pytest

from sccli.core import sc

pytest.importorskip("numba")
from test_kernels import AGREE, TRANSLATING, numpy_only, scenario  # noqa: E402

from sccli.kernels import batched  # noqa: E402
from sccli.motion import track as track_module  # noqa: E402

MEASURES = ("theta", "s_chain", "s", "nu", "p", "p_det")


def _points(s, count, seed):
    """``count`` points around the start, one with an infinite and one with a NaN angle."""
    rng = np.random.default_rng(seed)
    q = np.tile(np.asarray(s.q0, dtype=float), (count, 1))
    q[:, 0] += np.linspace(-0.05, 0.05, count)
    q[:, 1:] += rng.uniform(-0.4, 0.4, (count, s.mechanism.n))
    q[3, 1] = np.inf
    q[5, -1] = np.nan
    return q


@pytest.mark.parametrize("name", sorted(TRANSLATING))
def test_one_pass_equals_numpy_and_the_separate_compiled_calls(name, monkeypatch):
    s = scenario(name)
    q = _points(s, 300, 13)
    with numpy_only():
        ref = sc.linearize(s.mechanism, s.path, q)
        monkeypatch.setattr(batched, "loaded", lambda: False)
        ref_m, ref_nu = sc.measures(ref), ref.nu()
    monkeypatch.setattr(batched, "loaded", lambda: True)
    got = batched.evaluate(s.mechanism, s.path, q)
    assert got is not None and got.known_nu is not None and got.known_measures is not None
    separate = batched.linearize(s.mechanism, s.path, q)
    separate_m = batched.measures(separate)
    finite = np.isfinite(q).all(axis=1)
    for field in ("eta", "j_s", "d_theta", "d_pose", "tangent"):
        np.testing.assert_array_equal(getattr(got, field), getattr(separate, field))
        np.testing.assert_allclose(
            getattr(got, field)[finite], getattr(ref, field)[finite], rtol=0, atol=AGREE
        )
    np.testing.assert_allclose(got.nu()[finite], ref_nu[finite], rtol=0, atol=AGREE)
    np.testing.assert_array_equal(got.nu(), sc.null_space_diagonal(got.j_s, got.d_theta))
    for field in MEASURES:  # NaN where numpy's is NaN (the non-finite points), nowhere else
        value = getattr(got.known_measures, field)
        np.testing.assert_array_equal(value, getattr(separate_m, field))
        np.testing.assert_allclose(value, getattr(ref_m, field), rtol=0, atol=AGREE)
    assert sc.measures(got) is got.known_measures


def test_one_pass_is_left_to_numpy_where_the_kernels_do_not_reach(monkeypatch):
    """Not loaded, one point, or a mechanism/path the models do not cover: None."""
    s = scenario("five_bar_paper")
    q = _points(s, 10, 1)
    monkeypatch.setattr(batched, "loaded", lambda: False)
    assert batched.evaluate(s.mechanism, s.path, q) is None
    monkeypatch.setattr(batched, "loaded", lambda: True)
    assert batched.evaluate(s.mechanism, s.path, q[0]) is None
    from sccli.spec import load_scenario

    curved = load_scenario("rrr3_spline")
    lead = np.tile(curved.q0, (4, 1))
    assert batched.evaluate(curved.mechanism, curved.path, lead) is None


@pytest.mark.parametrize("name", ["five_bar_paper", "hexa_paper", "delta_line"])
def test_a_run_is_the_same_with_and_without_the_pass(name, monkeypatch):
    monkeypatch.setenv("SCCLI_KERNELS", "numba")
    s = scenario(name)
    settings = s.track_settings

    def run():
        return track_module.track(s.mechanism, s.path, s.q0, settings, *s.tolerances)

    fused = run()
    monkeypatch.setattr(track_module, "evaluate", lambda *args: None)
    apart = run()
    for field in ("t", "q", "qdot", "eta", "nu", "b"):
        np.testing.assert_array_equal(getattr(fused, field), getattr(apart, field))
    assert fused.status == apart.status and fused.message == apart.message
    assert [e.to_dict() for e in fused.events] == [e.to_dict() for e in apart.events]


@pytest.mark.parametrize("columns", range(1, 10))
def test_row_norms_are_numpys_bit_for_bit(columns):
    """The column sums of ``row_norms`` give ``np.linalg.norm(x, axis=-1)`` exactly (numpy's
    own order), also with NaN, inf, zeros and spread scales; one row and no rows too."""
    from sccli.motion.samples import row_norms

    rng = np.random.default_rng(columns)
    x = rng.normal(size=(5000, columns)) * 10.0 ** rng.uniform(-150, 150, (5000, 1))
    x[::7] *= 10.0 ** rng.uniform(-20, 20, (len(x[::7]), columns))
    x[3, 0], x[4, -1], x[5] = np.nan, np.inf, 0.0
    for rows in (x, x[:1], x[:0]):
        np.testing.assert_array_equal(row_norms(rows), np.linalg.norm(rows, axis=-1))


def test_wrapped_takes_each_periodic_column_modulo_its_period():
    """Against the definition ``d - P round(d / P)`` for the periodic columns only."""
    from sccli.motion.samples import wrapped

    rng = np.random.default_rng(2)
    dq = rng.uniform(-40, 40, (1000, 4))
    periods = np.array([np.inf, 2 * np.pi, 3.0, np.inf])
    got = wrapped(dq, periods)
    np.testing.assert_array_equal(got[:, [0, 3]], dq[:, [0, 3]])
    for j in (1, 2):
        np.testing.assert_array_equal(
            got[:, j], dq[:, j] - periods[j] * np.round(dq[:, j] / periods[j])
        )
    assert (np.abs(got[:, 1:3]) <= periods[1:3] / 2 + 1e-12).all()
    assert wrapped(dq, None) is dq


def _with_singular_values(rng, m, k, sigma):
    """An ``m x k`` matrix ``U diag(sigma) V^T`` with random orthogonal ``U, V``."""
    u = np.linalg.qr(rng.normal(size=(m, m)))[0][:, :k]
    v = np.linalg.qr(rng.normal(size=(k, k)))[0]
    return (u * sigma) @ v.T


@pytest.mark.parametrize("shape", [(2, 2), (3, 3), (6, 6), (5, 5), (6, 3), (7, 4), (3, 1)])
def test_jacobi_smallest_singular_value_against_lapack_near_and_at_singular(shape):
    """``sigma_min`` (one-sided Jacobi, round-robin sweeps) against LAPACK's SVD to a few
    ``eps`` of the largest singular value: well conditioned, near singular (sigma_min down to
    1e-16 of the largest), exactly singular (a repeated column), repeated singular values
    (an orthogonal matrix) and widely spread scales (not below ~1e-154, where the squared
    column norms underflow: the platform matrices it serves have unit rows)."""
    from sccli.kernels.compiled.measure import sigma_min

    m, k = shape
    rng = np.random.default_rng(m * 10 + k)
    eps = np.finfo(float).eps
    cases = []
    for low in (1.0, 0.3, 1e-3, 1e-8, 1e-12, 1e-16, 0.0):
        for _ in range(20):
            sigma = np.sort(rng.uniform(0.5, 2.0, k))[::-1] * 10.0 ** rng.uniform(-3, 3)
            sigma[-1] = low * sigma[0]
            cases.append(_with_singular_values(rng, m, k, sigma))
    orthogonal = np.linalg.qr(rng.normal(size=(m, m)))[0][:, :k]
    repeated = rng.normal(size=(m, k))
    repeated[:, -1] = repeated[:, 0]
    cases += [orthogonal, repeated, np.zeros((m, k)), rng.normal(size=(m, k)) * 1e-100]
    for a in cases:
        expect = np.linalg.svd(a, compute_uv=False)
        got = sigma_min(a.copy())
        assert abs(got - expect[-1]) <= 8 * eps * max(expect[0], 1e-300), (a, got, expect)


def test_jacobi_smallest_singular_value_against_50_digits():
    """Near-singular 6 x 6 matrices (sigma_min 1e-4 .. 1e-14 of the largest): against the
    singular values computed in 50-digit arithmetic (mpmath), to a few eps absolutely, as
    LAPACK's."""
    import mpmath

    from sccli.kernels.compiled.measure import sigma_min

    rng = np.random.default_rng(21)
    eps = np.finfo(float).eps
    mpmath.mp.dps = 50
    for low in (1e-4, 1e-8, 1e-11, 1e-14):
        sigma = np.array([3.0, 2.0, 1.5, 1.0, 0.5, low])
        a = _with_singular_values(rng, 6, 6, sigma)
        exact = min(mpmath.svd_r(mpmath.matrix(a.tolist()), compute_uv=False))
        got = sigma_min(a.copy())
        lapack = np.linalg.svd(a, compute_uv=False)[-1]
        assert abs(got - float(exact)) <= 8 * eps * 3.0
        assert abs(lapack - float(exact)) <= 8 * eps * 3.0  # the same class as LAPACK's
