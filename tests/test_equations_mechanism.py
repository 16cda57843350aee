"""Equation mechanisms against independent truth: the built-in five-bar, finite differences,
the change of actuator coordinates u = A theta, and the closed-form singular points."""

import numpy as np
import pytest
from scipy.optimize import brentq

from sccli.core import sc
from sccli.core.paths import line_from_angle
from sccli.mechanisms.equations import newton_theta
from sccli.spec import Field, build_mechanism

A = np.array([[2.0, 1.0], [1.0, 1.0]])  # u = A theta, det A = 1
A_INV = np.linalg.inv(A)  # theta_1 = u1 - u2, theta_2 = 2 u2 - u1
L, M, BASE = 1.0, 1.12, np.array([[1.0, 0.0], [-1.0, 0.0]])

FIVE_BAR = {
    "type": "equations",
    "outputs": ["x", "y"],
    "actuators": ["t1", "t2"],
    "params": {"a": 1.0, "l": L, "m": M},
    "constraints": [
        "0.5*((x - a - l*cos(t1))**2 + (y - l*sin(t1))**2 - m**2)",
        "0.5*((x + a - l*cos(t2))**2 + (y - l*sin(t2))**2 - m**2)",
    ],
}
COUPLED = {
    **FIVE_BAR,
    "actuators": ["u1", "u2"],
    "constraints": [
        "0.5*((x - a - l*cos(u1 - u2))**2 + (y - l*sin(u1 - u2))**2 - m**2)",
        "0.5*((x + a - l*cos(2*u2 - u1))**2 + (y - l*sin(2*u2 - u1))**2 - m**2)",
    ],
}
PAPER_PATH = line_from_angle([0.0, -1.5], 3 * np.pi / 4)


def build(entry):
    return build_mechanism(Field(entry, "mechanism", "test.yaml"))


@pytest.fixture(scope="module")
def models():
    return build("five_bar_paper"), build(FIVE_BAR), build(COUPLED)


def random_q(rng, size):
    return np.column_stack([rng.uniform(-2, 2, size), rng.uniform(-np.pi, np.pi, (size, 2))])


def test_five_bar_as_equations_gives_the_builtin_nu_eta_and_jacobian(models):
    builtin, equations, _ = models
    rng = np.random.default_rng(7)
    for angle, start in ((3 * np.pi / 4, [0.0, -1.5]), (0.3, [0.2, -1.2]), (-2.0, [-0.4, 1.0])):
        path = line_from_angle(start, angle)
        q = random_q(rng, 300)
        a, b = sc.linearize(builtin, path, q), sc.linearize(equations, path, q)
        assert equations.diagonal and b.d_theta.shape == (300, 2)
        np.testing.assert_allclose(b.nu(), a.nu(), rtol=0, atol=1e-12)
        np.testing.assert_allclose(b.eta, a.eta, rtol=0, atol=1e-12)
        np.testing.assert_allclose(b.jacobian(), a.jacobian(), rtol=0, atol=1e-12)
        pose = path.gamma(q[:, 0])
        np.testing.assert_array_equal(
            equations.modes(pose, q[:, 1:]), builtin.modes(pose, q[:, 1:])
        )


def test_batch_and_single_point_evaluation_agree(models):
    _, equations, coupled = models
    q = random_q(np.random.default_rng(1), 5)
    for mech in (equations, coupled):
        batch = sc.linearize(mech, PAPER_PATH, q).nu()
        single = np.array([sc.linearize(mech, PAPER_PATH, qi).nu() for qi in q])
        np.testing.assert_allclose(batch, single, rtol=1e-14, atol=1e-14)


def test_coupled_actuators_are_the_five_bar_in_changed_coordinates(models):
    _, equations, coupled = models
    assert not coupled.diagonal
    rng = np.random.default_rng(3)
    pose = rng.uniform(-1.5, 1.5, (50, 2))
    theta = rng.uniform(-np.pi, np.pi, (50, 2))
    u = theta @ A.T
    phi_u, dp_u, dt_u = coupled.linearize(pose, u)
    phi, dp, _ = equations.linearize(pose, theta)
    np.testing.assert_allclose(phi_u, phi, atol=1e-12)
    np.testing.assert_allclose(dp_u, dp, atol=1e-12)
    # Chain rule: D_u phi = D_theta phi . A^-1, a full matrix.
    np.testing.assert_allclose(dt_u, equations.j_theta(pose, theta) @ A_INV, atol=1e-12)
    assert np.all(np.abs(dt_u[:, 0, 1]) > 0)


SPATIAL = {
    "type": "equations",
    "outputs": ["x", "y", "z"],
    "actuators": ["q1", "q2", "q3"],
    "params": {"k": 0.7, "c": 2.5},
    "constraints": [
        "x**2 + y*sin(q1) - k*cos(q2 + z) + atan2(q3, c + cos(x))",
        "exp(0.3*y) * tan(0.4*q2) - log(c + sin(z*q1)) + sqrt(1 + x**2 + q3**2)",
        "abs(1.5 + x*q3)**1.5 - z/(c + q1**2) + pi*y*q2 - 2**-3*z**3",
    ],
    "scale": [0.5, 1.0, 2.0],
}


def test_derivatives_match_central_differences():
    mech = build(SPATIAL)
    assert not mech.diagonal and mech.n == 3
    np.testing.assert_array_equal(mech.actuator_scale, [0.5, 1.0, 2.0])
    rng = np.random.default_rng(11)
    h = 1e-6
    for _ in range(20):
        p, t = rng.uniform(-0.8, 0.8, 3), rng.uniform(-0.8, 0.8, 3)
        _, dp, dt = mech.linearize(p, t)
        fd_p = np.column_stack(
            [(mech.eta(p + h * e, t) - mech.eta(p - h * e, t)) / (2 * h) for e in np.eye(3)]
        )
        fd_t = np.column_stack(
            [(mech.eta(p, t + h * e) - mech.eta(p, t - h * e)) / (2 * h) for e in np.eye(3)]
        )
        np.testing.assert_allclose(dp, fd_p, rtol=1e-7, atol=1e-7)
        np.testing.assert_allclose(dt, fd_t, rtol=1e-7, atol=1e-7)


def test_newton_start_lands_on_the_closed_form_inverse_kinematics(models):
    builtin, equations, coupled = models
    pose = PAPER_PATH.gamma(0.4)
    for modes in ([1, 1], [1, -1], [-1, 1], [-1, -1]):
        exact = builtin.inverse(pose, np.array(modes))
        guess = exact + np.array([0.2, -0.15])
        r = newton_theta(equations, pose, guess)
        assert r.success and r.iterations <= 10
        np.testing.assert_allclose(r.theta, exact, atol=1e-10)
        r = coupled.refine_start(pose, A @ guess)
        assert r.success
        np.testing.assert_allclose(A_INV @ r.theta, exact, atol=1e-10)


def test_newton_start_reports_an_unreachable_pose(models):
    _, equations, _ = models
    r = newton_theta(equations, np.array([0.0, 5.0]), np.array([1.0, 2.0]))
    assert not r.success and r.eta_norm > 1.0
    assert "did not reach eta = 0" in r.message


# --- singular points along the path-induced curve (helper-independent tracing) -------------


def _correct(mech, q, normal, target):
    """Newton on [eta(q) = 0, normal . q = target]: the curve point on a hyperplane."""
    for _ in range(30):
        lin = sc.linearize(mech, PAPER_PATH, q)
        res = np.append(lin.eta, normal @ q - target)
        if np.linalg.norm(res) < 1e-14:
            break
        q = q - np.linalg.solve(np.vstack([lin.jacobian(), normal]), res)
    return q


def _nu0_hat(mech, q):
    nu = sc.linearize(mech, PAPER_PATH, q).nu()
    return nu[0] / np.linalg.norm(nu)


def singular_points(mech, q0, step=0.02):
    """Trace one cycle of the closed curve eta = 0 (tangent nu/|nu|, pseudo-arclength
    corrector) and locate every sign change of nu_0 with brentq; returns the points q."""
    q = _correct(mech, q0, np.eye(len(q0))[0], q0[0])
    tangent = sc.linearize(mech, PAPER_PATH, q).nu()
    tangent /= np.linalg.norm(tangent)
    start, points = q.copy(), []
    for k in range(5000):
        guess = q + step * tangent
        q_next = _correct(mech, guess, tangent, tangent @ guess)
        if _nu0_hat(mech, q) * _nu0_hat(mech, q_next) < 0:
            chord = q_next - q

            def f(lam, q=q, chord=chord):
                point = q + lam * chord
                return _nu0_hat(mech, _correct(mech, point, chord, chord @ point))

            lam = brentq(f, 0.0, 1.0, xtol=1e-14)
            points.append(_correct(mech, q + lam * chord, chord, chord @ (q + lam * chord)))
        new = sc.linearize(mech, PAPER_PATH, q_next).nu()
        new /= np.linalg.norm(new)
        tangent = new if new @ tangent > 0 else -new
        q = q_next
        gap = np.append(q[0] - start[0], np.angle(np.exp(1j * (q[1:] - start[1:]))))
        if k > 10 and np.linalg.norm(gap) < step / 2:
            return points
    raise AssertionError("the traced curve did not close")


def closed_form_s1():
    """s where chain i is fully extended, |gamma(s) - B_i| = l + m (the line never comes
    within m - l of a base, so no folded chain); the reachable interval's end points."""
    d, p0 = PAPER_PATH.direction, PAPER_PATH.start
    roots = []
    for b in BASE:
        w = p0 - b
        roots.append(np.roots([1.0, 2 * d @ w, w @ w - (L + M) ** 2]).real)
    lower = max(r.min() for r in roots)
    upper = min(r.max() for r in roots)
    return {
        "lower": (lower, 1 + int(np.argmax([r.min() for r in roots]))),
        "upper": (upper, 1 + int(np.argmin([r.max() for r in roots]))),
    }


def test_singular_points_and_kinds_agree_with_closed_form_in_all_three_models(models):
    builtin, equations, coupled = models
    q0 = np.array([0.0, -np.pi / 2, -np.pi / 2])
    truth = closed_form_s1()
    found = {}
    for name, mech, start in (
        ("builtin", builtin, q0),
        ("equations", equations, q0),
        ("coupled", coupled, np.concatenate([[0.0], A @ q0[1:]])),
    ):
        pts = singular_points(mech, start)
        found[name] = sorted(p[0] for p in pts)
        classes = [sc.classify_point(sc.linearize(mech, PAPER_PATH, p)) for p in pts]
        assert [c.kind for c in classes] == ["S1"] * 4, name
        assert all(c.relation == "A" for c in classes)
        for p, c in zip(pts, classes, strict=True):
            end = "upper" if abs(p[0] - truth["upper"][0]) < 1e-6 else "lower"
            chain = truth[end][1]
            # Diagonal models: the extended chain; coupled: both motors move (A e_i).
            assert c.chains == ((chain,) if name != "coupled" else (1, 2)), name
    expected = sorted([truth["lower"][0]] * 2 + [truth["upper"][0]] * 2)
    for name, s in found.items():
        np.testing.assert_allclose(s, expected, rtol=0, atol=1e-9, err_msg=name)
    np.testing.assert_allclose(found["equations"], found["builtin"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(found["coupled"], found["builtin"], rtol=0, atol=1e-9)
