"""Eq. 19 building blocks against independent truth: pinv, sc.null_space, sc.linearize."""

from __future__ import annotations

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from sccli.core import sc
from sccli.core.paths import line_from_angle
from sccli.motion.controller import min_norm, min_norm_diagonal, sc_rate, sc_rate_diagonal
from sccli.motion.kernels import generic_kernel, point_kernel
from sccli.motion.profiles import Constant, Quintic, smoothstep5
from sccli.spec import build_mechanism
from sccli.spec.fields import Field

MECH = build_mechanism(Field("five_bar_paper", "mechanism"))

floats = st.floats(-3.0, 3.0, allow_nan=False)


def _close(x, ref, rel=1e-12):
    x, ref = np.asarray(x), np.asarray(ref)
    assert np.max(np.abs(x - ref)) <= rel * max(1.0, np.max(np.abs(ref)))


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 6), st.data())
def test_min_norm_diagonal_is_the_pseudoinverse(n, data):
    js = np.array(data.draw(st.lists(floats, min_size=n, max_size=n)))
    d = np.array(data.draw(st.lists(floats, min_size=n, max_size=n)))
    v = np.array(data.draw(st.lists(floats, min_size=n, max_size=n)))
    if data.draw(st.booleans()):
        d[data.draw(st.integers(0, n - 1))] = 0.0  # an S1 point: one d_ii = 0
    J = np.column_stack([js, np.diag(d)])
    nu_ref = sc.null_space(J)
    # Type B (nu = 0): J^+ exists but eq. 19's square system does not; not this test's case
    assume(np.linalg.norm(nu_ref) >= 1e-3 * max(1.0, np.abs(J).max()) ** n)
    x, nu = min_norm_diagonal(js.tolist(), d.tolist(), v.tolist())
    _close(nu, nu_ref)
    _close(x, np.linalg.pinv(J) @ v, 1e-10)
    _close(min_norm(J, np.array(nu), v), np.linalg.pinv(J) @ v, 1e-10)


def test_min_norm_general_matrix_identities():
    rng = np.random.default_rng(7)
    for n in (1, 2, 3, 6):
        J = rng.normal(size=(20, n, n + 1))
        v = rng.normal(size=(20, n))
        x = min_norm(J, sc.null_space(J), v)
        np.testing.assert_allclose(np.einsum("kij,kj->ki", J, x), v, atol=1e-10)
        np.testing.assert_allclose(np.einsum("kj,kj->k", x, sc.null_space(J)), 0, atol=1e-10)
        ref = np.einsum("kij,kj->ki", np.linalg.pinv(J), v)
        np.testing.assert_allclose(x, ref, atol=1e-10)


def test_exact_at_s1_where_d_vanishes():
    # J = [[j, 0], ...]: the singular chain's joint is fixed by x ⟂ nu, not by its row.
    js, d, v = [0.7, -0.4], [0.0, 1.3], [0.2, -0.5]
    x, nu = min_norm_diagonal(js, d, v)
    J = np.array([[0.7, 0.0, 0.0], [-0.4, 0.0, 1.3]])
    _close(x, np.linalg.pinv(J) @ v)
    assert nu[0] == 0.0 and nu[1] != 0.0


def test_batched_and_float_rates_agree(paper_five_bar, paper_line):
    rng = np.random.default_rng(3)
    q = np.column_stack([rng.uniform(-0.3, 1.5, 50), rng.uniform(-3, 0, (50, 2))])
    lin = sc.linearize(paper_five_bar, paper_line, q)
    gain = np.array([10.0, 4.0])
    for normalize in (False, True):
        batch = sc_rate(lin, np.full(50, 1.5), gain, normalize)
        for k in range(50):
            one = sc_rate_diagonal(lin.eta[k], lin.j_s[k], lin.d_theta[k], 1.5, gain, normalize)
            _close(one, batch[k], 1e-11)
    # eq. 19 without feedback on the manifold direction: qdot = b nu exactly
    zero = sc_rate_diagonal([0.0, 0.0], lin.j_s[0], lin.d_theta[0], 2.0, gain)
    _close(zero, 2.0 * lin.nu()[0])


@settings(max_examples=100, deadline=None)
@given(floats, floats, floats)
def test_float_kernel_matches_linearize(s, th1, th2):
    mech, path = MECH, line_from_angle([0.0, -1.5], 3 * np.pi / 4)
    fast = point_kernel(mech, path)
    assert fast.__qualname__.startswith("planar_rotary_rod_on_line")
    lin = sc.linearize(mech, path, np.array([s, th1, th2]))
    for kernel in (fast, generic_kernel(mech, path)):
        eta, js, d = kernel(s, [th1, th2])
        _close(eta, lin.eta)
        _close(js, lin.j_s)
        _close(d, lin.d_theta)


def test_profiles():
    assert Constant(2.0, -1)(5.0) == -2.0
    p = Quintic(3.0, 2.0, 1.0, 10.0)
    assert p(0.0) == 0.0 and p(10.0) == 0.0 and p(5.0) == 3.0
    assert abs(p(1.0) - 1.5) < 1e-15  # the quintic ramp is symmetric about its middle
    assert abs(p(9.5) - 1.5) < 1e-15
    # zero slope and curvature at the ends of the ramp (finite differences)
    h = 1e-4
    assert abs(smoothstep5(h) / h) < 1e-6 and abs((1 - smoothstep5(1 - h)) / h) < 1e-6
    x = np.linspace(0, 1, 101)
    np.testing.assert_allclose([smoothstep5(a) for a in x], 10 * x**3 - 15 * x**4 + 6 * x**5)
