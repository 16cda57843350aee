"""Five-bar model against finite differences, the paper's closed forms and geometry."""

from __future__ import annotations

import numpy as np
import pytest

from sccli.core import sc
from sccli.core.paths import line_from_angle
from sccli.mechanisms import Unreachable
from tests.conftest import A, L, M, five_bar


def draws(test: str, k: int = 0) -> np.random.Generator:
    """Random draws of one test case, seeded by the test's name and index, so that a case
    draws the same numbers whichever tests run before it."""
    return np.random.default_rng([20261213, sum(map(ord, test)), k])


def central(f, x, h=1e-6):
    """Central-difference Jacobian of f at x, shape f(x).shape + x.shape."""
    x = np.asarray(x, float)
    cols = []
    for k in range(x.size):
        dx = np.zeros_like(x)
        dx[k] = h
        cols.append((f(x + dx) - f(x - dx)) / (2 * h))
    return np.stack(cols, axis=-1)


def rel_err(a, b):
    return np.linalg.norm(a - b) / max(np.linalg.norm(a), 1e-300)


@pytest.mark.parametrize("k", range(100))
def test_derivatives_match_central_differences(paper_five_bar, k):
    mech = paper_five_bar
    rng = draws("derivatives", k)
    p = rng.uniform(-2.5, 2.5, 2)
    theta = rng.uniform(-np.pi, np.pi, 2)
    angle = rng.uniform(0, 2 * np.pi)
    path = line_from_angle(p, angle)
    s = rng.uniform(-1, 1)
    q = np.concatenate([[s], theta])
    lin = sc.linearize(mech, path, q)
    eta_q = lambda qq: mech.eta(path.gamma(qq[0]), qq[1:])  # noqa: E731
    fd = central(eta_q, q)
    assert rel_err(lin.j_s, fd[:, 0]) < 1e-7
    assert rel_err(lin.j_theta(), fd[:, 1:]) < 1e-7
    pose = path.gamma(s)
    assert rel_err(lin.d_pose, central(lambda pp: mech.eta(pp, theta), pose)) < 1e-7


def closed_forms(q, path_angle, p_init, a=A, arm=L):
    """The paper's eq. 13, 15 and 16 for the five-bar on the line of eq. 10."""
    s, th = q[0], q[1:]
    g = path_angle
    k = np.array([a - p_init[0], -a - p_init[0]])  # k_i = (-1)^(i-1) a_i - p1_init
    d_s = k * np.cos(g) + arm * np.cos(g - th) - s - p_init[1] * np.sin(g)  # eq. 13
    d_th = arm * (k * np.sin(th) + s * np.sin(g - th) + p_init[1] * np.cos(th))  # eq. 15
    nu = np.array([d_th[0] * d_th[1], -d_s[0] * d_th[1], -d_s[1] * d_th[0]])  # eq. 16
    return d_s, d_th, nu


@pytest.mark.parametrize("k", range(20))
def test_paper_closed_forms_up_to_sign(k):
    """eq. 11-12 sign here; eq. 13 and 15 are the negatives; eq. 16 is identical."""
    mech = five_bar()
    rng = draws("closed forms", k)
    p_init = rng.uniform(-1, 1, 2) + [0, -1.5]
    g = rng.uniform(0, 2 * np.pi)
    q = np.concatenate([rng.uniform(-1, 1, 1), rng.uniform(-np.pi, np.pi, 2)])
    lin = sc.linearize(mech, line_from_angle(p_init, g), q)
    d_s, d_th, nu = closed_forms(q, g, p_init)
    np.testing.assert_allclose(lin.j_s, -d_s, atol=1e-12)
    np.testing.assert_allclose(lin.d_theta, -d_th, atol=1e-12)
    np.testing.assert_allclose(lin.nu(), nu, atol=1e-12)


def test_paper_start_error(paper_five_bar, paper_line):
    """Section 6.1: theta_i = -pi/2 at p_init = (0, -1.5) gives eta_i = -0.0022 (eq. 11)."""
    eta = paper_five_bar.eta(paper_line.gamma(0.0), np.array([-np.pi / 2, -np.pi / 2]))
    np.testing.assert_allclose(eta, [-0.0022, -0.0022], atol=1e-15)


def test_inverse_kinematics_round_trip_every_mode(paper_five_bar):
    mech = paper_five_bar
    rng = draws("inverse kinematics")
    for _ in range(200):
        p = rng.uniform(-2, 2, 2)
        for modes in ([1, 1], [1, -1], [-1, 1], [-1, -1]):
            try:
                theta = mech.inverse(p, modes)
            except Unreachable:
                d = np.abs(np.linalg.norm(p - mech.legs.base, axis=1))
                assert np.any((d > L + M) | (d < M - L))
                continue
            assert np.max(np.abs(mech.eta(p, theta))) < 1e-12
            np.testing.assert_array_equal(mech.modes(p, theta), modes)


def test_unreachable_names_chain_and_gap(paper_five_bar):
    p = np.array([3.5, 0.0])  # 2.5 from chain 1's base, 4.5 from chain 2's; reach is 2.12
    with pytest.raises(Unreachable) as info:
        paper_five_bar.inverse(p, [1, 1])
    assert info.value.chain == 0
    assert info.value.gap == pytest.approx(2.5 - (L + M))


def test_passive_angle_zero_exactly_at_full_extension(paper_five_bar):
    """Known geometry: a chain is fully extended where |p - base| = l + m."""
    mech = paper_five_bar
    th1 = -2.3  # p = (-0.41, -1.58): 1.69 m from chain 2's base, inside its reach
    p = mech.legs.base[0] + (L + M) * np.array([np.cos(th1), np.sin(th1)])
    theta = np.array([th1, mech.inverse(p, [1, 1])[1]])
    psi = mech.passive(p, theta)
    assert abs(psi[0]) < 1e-12 and abs(psi[1]) > 0.1
    _, _, d_theta = mech.linearize(p, theta)
    assert abs(d_theta[0]) < 1e-12 and abs(d_theta[1]) > 0.1
