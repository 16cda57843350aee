"""The compiled kernels (sccli.kernels) give the numpy path's numbers.

Truth is the reference implementation: :func:`sccli.core.sc.linearize` (numpy, every leg model
and platform) and the plain-float / numpy integrators and tracer, which the accuracy tests
hold to closed forms. Compiled and fallback must agree to 1e-12 on every built-in scenario.
"""

from __future__ import annotations

import os
import subprocess
import sys
from contextlib import contextmanager

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sccli.core import locate, platform, sc
from sccli.curve.classify import Settings, classify
from sccli.kernels.model import model
from sccli.motion.track import track
from sccli.spec import known_scenarios, load_scenario

pytest.importorskip("numba")
from sccli.curve.trace import Curve  # noqa: E402
from sccli.kernels import compiled  # noqa: E402
from sccli.kernels.trace import CompiledCurve  # noqa: E402

AGREE = 1e-12
#: Built-in mechanisms on translating variants of the built-in paths: every leg model on
#: point and pose platforms (the built-in prismatic and pose scenarios turn or curve).
TRANSLATING = {
    "five_bar_paper": [],
    "delta_line": [],
    "hexa_paper": [],
    "stewart_line": ["path={type: line, start: [0.1, 0, 0.6, 0, 0, 0], direction: [0, 1, 0],"
                     " s_range: [-0.1, 0.1]}", "run.duration=2"],
    "rpr3_line": ["path={type: line, start: [0, 0, 0], direction: [1, 0],"
                  " s_range: [-0.05, 0.15]}", "run.duration=2"],
    "rrr3_line": ["path={type: line, start: [0, 0, 0], direction: [0.6, 0.8],"
                  " s_range: [-0.02, 0.02]}", "run.duration=2"],
}  # fmt: skip
SOURCE = {"stewart_line": "stewart_arc", "rpr3_line": "rpr3_turn", "rrr3_line": "rrr3_spline"}


@contextmanager
def numpy_only():
    """The reference: no compiled kernel anywhere (``SCCLI_KERNELS=numpy``)."""
    old = os.environ.get("SCCLI_KERNELS")
    os.environ["SCCLI_KERNELS"] = "numpy"
    try:
        yield
    finally:
        os.environ.pop("SCCLI_KERNELS")
        if old is not None:
            os.environ["SCCLI_KERNELS"] = old


def scenario(name):
    return load_scenario(SOURCE.get(name, name), TRANSLATING[name])


def test_the_kernels_cover_every_leg_model_and_platform_on_translating_paths():
    covered = {(s.mechanism.kind, s.mechanism.platform.name) for s in map(scenario, TRANSLATING)}
    assert {k for k, _ in covered} == {"planar_rotary_rod", "spatial_rotary_rod", "prismatic"}
    assert {p for _, p in covered} == {"point2", "point3", "planar_pose", "spatial_pose"}
    for name in TRANSLATING:
        s = scenario(name)
        assert model(s.mechanism, s.path) is not None, name


def test_turning_and_curved_paths_are_left_to_numpy():
    for name in ("rpr3_turn", "rrr3_spline", "stewart_arc"):
        s = load_scenario(name)
        assert model(s.mechanism, s.path) is None


@settings(max_examples=25, deadline=None)
@given(st.sampled_from(sorted(TRANSLATING)), st.floats(-0.05, 0.05), st.integers(0, 2**31))
def test_compiled_point_equals_linearize(name, s_value, seed):
    s = scenario(name)
    m = model(s.mechanism, s.path)
    theta = s.q0[1:] + np.random.default_rng(seed).uniform(-0.3, 0.3, m.n)
    q = np.concatenate([[s_value], theta])
    with numpy_only():
        ref = sc.linearize(s.mechanism, s.path, q)
        theirs = sc.measures(ref)
    eta, js, d = np.empty(m.n), np.empty(m.n), np.empty(m.n)
    compiled.point(m.chains, m.u, q, eta, js, d)
    np.testing.assert_allclose(eta, ref.eta, rtol=0, atol=AGREE)
    np.testing.assert_allclose(js, ref.j_s, rtol=0, atol=AGREE)
    np.testing.assert_allclose(d, ref.d_theta, rtol=0, atol=AGREE)
    curve = Curve(s.mechanism, s.path, q)
    lin = CompiledCurve(curve, m).lin(curve.to_u(q))
    np.testing.assert_allclose(lin.d_pose, ref.d_pose, rtol=0, atol=AGREE)
    mine = sc.measures(lin)  # computed with the linearization, in the same compiled call
    assert lin.known_measures is mine and lin.known_nu is not None
    for field in ("theta", "s_chain", "nu", "p", "p_det"):
        np.testing.assert_allclose(getattr(mine, field), getattr(theirs, field), atol=AGREE)
    np.testing.assert_allclose(lin.nu(), ref.nu(), rtol=0, atol=AGREE)
    assert platform.platform_measures(lin) == (mine.p, mine.p_det)
    eta_u, jac = CompiledCurve(curve, m).residual(curve.to_u(q))
    np.testing.assert_allclose(jac, ref.jacobian() / curve.scale, rtol=0, atol=AGREE)


def _tracks(s, monkeypatch):
    tol, near = s.tolerances
    out = {}
    for mode in ("numpy", "numba"):
        monkeypatch.setenv("SCCLI_KERNELS", mode)
        out[mode] = track(s.mechanism, s.path, s.q0, s.track_settings, tol, near)
    return out["numpy"], out["numba"]


@pytest.mark.parametrize("name", sorted(TRANSLATING))
def test_compiled_track_agrees_with_the_float_loop(name, monkeypatch):
    ref, fast = _tracks(scenario(name), monkeypatch)
    assert (fast.status, fast.message) == (ref.status, ref.message)
    assert fast.q.shape == ref.q.shape
    np.testing.assert_allclose(fast.q, ref.q, rtol=0, atol=AGREE)
    assert [e.point.label for e in fast.events] == [e.point.label for e in ref.events]
    np.testing.assert_allclose([e.t for e in fast.events], [e.t for e in ref.events], atol=1e-9)


@pytest.mark.parametrize("name", known_scenarios())
def test_compiled_classify_agrees_on_every_built_in_scenario(name, monkeypatch):
    s = load_scenario(name)
    st_ = Settings(**s.classify_options)
    monkeypatch.setenv("SCCLI_KERNELS", "numpy")
    ref = classify(s.mechanism, s.path, s.q0, st_, compiled=False)
    monkeypatch.setenv("SCCLI_KERNELS", "numba")
    fast = classify(s.mechanism, s.path, s.q0, st_, compiled=True)
    assert (fast.status, fast.message) == (ref.status, ref.message)
    assert [(e.kind, e.near, e.chains) for e in fast.events] == [
        (e.kind, e.near, e.chains) for e in ref.events
    ]
    # Two implementations agree to the tolerances of what they compute, not to the last bit:
    # a root (sign change) is located to XTOL of its piece of curve (shorter than the length
    # scale); a minimum's place is fixed by its function values only to ~sqrt(eps) (the
    # measure's value there agrees to 1e-12); samples are corrector results (Curve.xtol).
    curve = Curve(s.mechanism, s.path, s.q0)
    for a, b in zip(fast.events, ref.events, strict=True):
        assert a.test == b.test
        if a.test.startswith("local minimum"):
            assert abs(a.measure - b.measure) <= AGREE
            np.testing.assert_allclose(a.q, b.q, rtol=0, atol=1e-7 * curve.length)
        else:
            np.testing.assert_allclose(a.q, b.q, rtol=0, atol=locate.XTOL * curve.length)
    np.testing.assert_allclose(fast.curve.q, ref.curve.q, rtol=0, atol=10 * curve.xtol)


def test_policy_keeps_numba_off_short_runs(monkeypatch):
    from sccli.kernels import policy

    monkeypatch.setenv("SCCLI_KERNELS", "auto")
    monkeypatch.setattr(policy, "loaded", lambda: False)
    assert not policy.use_compiled(0.01)
    assert policy.use_compiled(100.0)
    monkeypatch.setattr(policy, "loaded", lambda: True)  # numba already paid for
    assert policy.use_compiled(0.01)
    monkeypatch.setenv("SCCLI_KERNELS", "numpy")
    assert not policy.use_compiled(100.0)


def test_a_one_shot_classify_and_a_short_track_do_not_import_numba():
    code = (
        "import sys\n"
        "from sccli.spec import load_scenario\n"
        "from sccli.curve.classify import Settings, classify\n"
        "from sccli.motion.track import track\n"
        "s = load_scenario('five_bar_paper', ['run.duration=1'])\n"
        "classify(s.mechanism, s.path, s.q0, Settings(**s.classify_options))\n"
        "track(s.mechanism, s.path, s.q0, s.track_settings, *s.tolerances)\n"
        "print('numba' in sys.modules)\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "SCCLI_KERNELS"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize("name", sorted(TRANSLATING))
def test_compiled_batches_equal_numpy(name, monkeypatch):
    """Measures, recorded rates and b(t) of a batch: compiled == numpy (and the SVD by
    one-sided Jacobi gives numpy's smallest singular value), also near singular points."""
    from sccli.kernels import batched
    from sccli.motion.controller import sc_rate

    s = scenario(name)
    rng = np.random.default_rng(7)
    count = 400
    q = np.tile(s.q0, (count, 1))
    q[:, 0] += np.linspace(-0.05, 0.05, count)
    q[:, 1:] += rng.uniform(-0.4, 0.4, (count, s.mechanism.n))
    with numpy_only():
        lin = sc.linearize(s.mechanism, s.path, q)
    fast = batched.linearize(s.mechanism, s.path, q)
    for field in ("eta", "j_s", "d_theta", "d_pose", "tangent"):
        np.testing.assert_allclose(getattr(fast, field), getattr(lin, field), atol=AGREE)
    b = rng.uniform(0.5, 2.0, count)
    monkeypatch.setattr(batched, "loaded", lambda: False)
    ref_m, ref_r = sc.measures(lin), sc_rate(lin, b, s.track_settings.gain, False)
    monkeypatch.setattr(batched, "loaded", lambda: True)
    got_m, got_r = sc.measures(lin), sc_rate(lin, b, s.track_settings.gain, False)
    for field in ("theta", "s_chain", "s", "nu", "p", "p_det"):
        np.testing.assert_allclose(getattr(got_m, field), getattr(ref_m, field), atol=AGREE)
    scale = np.abs(ref_r).max()
    np.testing.assert_allclose(got_r, ref_r, rtol=0, atol=AGREE * max(1.0, scale))
    t = np.linspace(0, s.track_settings.duration, count)
    profile = s.track_settings.b
    np.testing.assert_array_equal(batched.profile_values(profile, t), [profile(x) for x in t])


@pytest.mark.parametrize("name", sorted(TRANSLATING))
def test_compiled_one_point_measures_equal_numpy(name, monkeypatch):
    """The one-point compiled paths of the location loops (every measure in one call, the
    platform measures, nu) equal numpy's, at 60 random points around each start."""
    from sccli.kernels import batched

    s = scenario(name)
    rng = np.random.default_rng(11)
    q = np.tile(s.q0, (60, 1))
    q[:, 0] += np.linspace(-0.05, 0.05, 60)
    q[:, 1:] += rng.uniform(-0.4, 0.4, (60, s.mechanism.n))
    with numpy_only():
        lins = [sc.linearize(s.mechanism, s.path, x) for x in q]
        checked = 0
        for lin in lins:
            monkeypatch.setattr(batched, "loaded", lambda: False)
            ref_m, ref_p, ref_nu = sc.measures(lin), platform.platform_measures(lin), lin.nu()
            monkeypatch.setattr(batched, "loaded", lambda: True)
            got_m, got_p, got_nu = sc.measures(lin), platform.platform_measures(lin), lin.nu()
            for field in ("theta", "s_chain", "s", "nu", "p", "p_det"):
                np.testing.assert_allclose(getattr(got_m, field), getattr(ref_m, field),
                                           rtol=0, atol=AGREE)  # fmt: skip
            np.testing.assert_allclose(got_p, ref_p, rtol=0, atol=AGREE)
            np.testing.assert_array_equal(got_nu, ref_nu)  # the same products in one order
            checked += np.ndim(got_m.s) == 0
    assert checked == len(lins)


def test_smallest_singular_value_of_the_scaled_jacobian_equals_lapacks():
    """``sigma_min([b | diag(a)])`` by the secular equation, against numpy's SVD, also at
    S3 (``a_k = b_k = 0``), S4 (two ``a_k = 0``), ties and widely spread scales."""
    rng = np.random.default_rng(3)
    for trial in range(3000):
        n = int(rng.integers(1, 7))
        a = rng.normal(size=n) * 10.0 ** rng.uniform(-9, 0, n)
        b = rng.normal(size=n) * 10.0 ** rng.uniform(-9, 0, n)
        k = int(rng.integers(n))
        if trial % 3 == 0:
            a[k] = b[k] = 0.0  # a vanishing row: rank deficient
        if trial % 5 == 0 and n > 1:
            a[(k + 1) % n] = a[k] = 0.0
        if trial % 7 == 0 and n > 1:
            a[(k + 1) % n] = a[k]
        m = np.concatenate([b[:, None], np.diag(a)], axis=1)
        expect = np.linalg.svd(m, compute_uv=False)[-1]
        got = compiled.sigma_min_diagonal(a, b)
        assert abs(got - expect) <= 1e-15 * max(1.0, np.abs(m).max())


@pytest.mark.parametrize("name", ["delta_line", "five_bar_paper", "hexa_paper"])
def test_compiled_measures_of_a_non_finite_point_are_nan_as_numpys(name, monkeypatch):
    """Found by review: numba's max skips a NaN and the secular iteration gave a finite value
    for a NaN entry, so a point numpy reports as NaN classified as regular."""
    from sccli.kernels import batched

    s = scenario(name)
    q = np.array(s.q0, dtype=float)
    q[2] = np.inf
    with numpy_only():
        lin = sc.linearize(s.mechanism, s.path, q)
        ref = sc.measures(lin)
        monkeypatch.setattr(batched, "loaded", lambda: True)
        got = sc.measures(lin)
    for field in ("s", "nu"):
        assert np.isnan(getattr(ref, field)) and np.isnan(getattr(got, field)), field
    assert np.isnan(compiled.sigma_min_diagonal(np.array([0.5, np.nan, 0.2]), np.ones(3)))


def test_the_closed_form_for_two_chains_has_high_relative_accuracy():
    """n = 2 (``_sigma_min_2``): against the smallest singular value computed in 50-digit
    arithmetic (mpmath, from the 2 x 2 eigenproblem), to 1e-14 relative, also where sigma is
    1e-12 of the matrix's size (near a singular point, where LAPACK's is only absolutely
    accurate)."""
    import mpmath

    mpmath.mp.dps = 80
    rng = np.random.default_rng(5)
    for trial in range(400):
        a = rng.normal(size=2) * 10.0 ** rng.uniform(-6, 0, 2)
        b = rng.normal(size=2) * 10.0 ** rng.uniform(-6, 0, 2)
        if trial % 4 == 0:
            a[0], b[0] = a[0] * 1e-6, b[0] * 1e-6  # a nearly vanishing row
        if trial % 5 == 0:
            a, b = a * 1e-170, b * 1e-170  # squares would underflow without the scaling
        a1, a2, b1, b2 = (mpmath.mpf(float(x)) for x in (*a, *b))
        m11, m22, m12 = a1**2 + b1**2, a2**2 + b2**2, b1 * b2
        low = (m11 + m22 - mpmath.sqrt((m11 - m22) ** 2 + 4 * m12**2)) / 2
        expect = float(mpmath.sqrt(low))
        got = compiled.sigma_min_diagonal(a, b)
        assert abs(got - expect) <= 1e-14 * expect


@pytest.mark.parametrize("chunk", [1, 2, 7, 4096])
def test_compiled_chunks_are_the_whole_run(chunk, monkeypatch):
    """Chunks are consecutive, do not overlap, start with q0, and join to the float loop's
    samples, also for a run that stops at the end of the path mid-chunk."""
    from sccli.kernels.integrate import compiled_rk4_chunks
    from sccli.motion.controller import sc_field
    from sccli.motion.integrate import rk4
    from sccli.motion.kernels import point_kernel
    from sccli.motion.track import _range_stop

    monkeypatch.setenv("SCCLI_KERNELS", "numba")
    s = scenario("rpr3_line")
    run = s.track_settings
    stop = _range_stop(s.path)
    chunks = compiled_rk4_chunks(s.mechanism, s.path, s.q0, run, stop, chunk=chunk)
    parts = list(chunks)
    assert all(len(t) <= chunk for t, _ in parts)
    t = np.concatenate([p[0] for p in parts])
    q = np.concatenate([p[1] for p in parts])
    field = sc_field(point_kernel(s.mechanism, s.path), run.b, run.gain, run.normalize, True)
    ref = rk4(field, s.q0, run.duration, run.rate, stop)
    assert (chunks.status, chunks.message) == (ref.status, ref.message) and ref.status == "stopped"
    np.testing.assert_array_equal(t, ref.t)
    np.testing.assert_allclose(q, ref.q, rtol=0, atol=AGREE)


def test_platform_measures_of_any_shape_equal_lapacks():
    """p (Jacobi) and p_det (LU) against numpy's SVD and det, square and not, rank deficient
    and with a non-finite entry (NaN, as platform.platform_measures gives)."""
    rng = np.random.default_rng(5)
    for n, dof in [(2, 2), (3, 3), (6, 6), (2, 3), (3, 6), (4, 3)]:
        a = rng.normal(size=(50, n, dof))
        a[1, :, -1] = a[1, :, 0]  # rank deficient
        a[2, 0, 0] = np.inf
        p, p_det = np.empty(50), np.empty(50)
        compiled.platform(a, p, p_det)
        good = np.isfinite(a).all(axis=(1, 2))
        np.testing.assert_allclose(
            p[good], np.linalg.svd(a[good], compute_uv=False)[:, -1], rtol=0, atol=1e-14
        )
        assert np.isnan(p[~good]).all() and np.isnan(p_det[~good]).all()
        if n == dof:
            np.testing.assert_allclose(p_det[good], np.linalg.det(a[good]), rtol=1e-12, atol=1e-14)
        else:
            assert np.isnan(p_det).all()
