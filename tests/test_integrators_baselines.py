"""The integrators' every ending, and the full-Jacobian baselines, against closed forms.

- rk4 and adaptive on ``qdot = -q`` agree with ``exp(-t)``; a ``stop`` ends the run at the
  first sample where it says so; a non-finite state or a numeric exception ends it
  ``failed`` with the time; the adaptive budget gives up on exploding motion.
- resolved rate with a full ``J_theta`` is invariant under a change of actuator coordinates
  ``u = A theta`` (``thetadot = -J_theta^{-1} (...)`` maps to ``udot = A thetadot``): on the
  coupled five-bar it follows the same joint path as on the built-in five-bar.
- DLS with a full ``J_theta`` equals its SVD form ``-V diag(sigma / (sigma^2 + mu^2)) U^T r``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from sccli.motion.baselines import Limits, TimeLaw, baseline, damping, dls_full
from sccli.motion.baselines import resolved_rate_full as rr_full
from sccli.motion.integrate import INTEGRATORS, MAX_EVALS_PER_SAMPLE
from sccli.spec import load_scenario

COUPLED = str(Path(__file__).resolve().parent.parent / "examples" / "five_bar_coupled.yaml")
A = np.array([[2.0, 1.0], [1.0, 1.0]])  # the coupling of examples/five_bar_coupled.yaml


def decay(t, q):
    return [-x for x in q]


@pytest.mark.parametrize("name", ["rk4", "adaptive"])
def test_integrators_match_the_closed_form(name):
    sol = INTEGRATORS[name](decay, [1.0, 2.0], 2.0, 100.0)
    assert sol.status == "completed" and len(sol.t) == 201
    np.testing.assert_allclose(sol.q, np.exp(-sol.t)[:, None] * [1.0, 2.0], rtol=1e-8)


@pytest.mark.parametrize("name", ["rk4", "adaptive"])
def test_stop_ends_the_run_at_the_first_sample_it_names(name):
    def stop(t, q, qdot):
        return f"past 0.5 at t = {t:g}" if q[0] > 0.5 else None

    sol = INTEGRATORS[name](lambda t, q: [1.0], [0.0], 2.0, 10.0, stop)
    assert sol.status == "stopped" and sol.message.startswith("past 0.5")
    assert sol.q[-1, 0] == pytest.approx(0.6) and sol.t[-1] == pytest.approx(0.6)
    assert np.all(sol.q[:-1, 0] <= 0.5 + 1e-12)


@pytest.mark.parametrize("name", ["rk4", "adaptive"])
def test_a_non_finite_state_fails_with_its_time(name):
    def blow_up(t, q):
        return [math.inf if t > 0.3 else 1.0]

    sol = INTEGRATORS[name](blow_up, [0.0], 1.0, 10.0)
    # rk4 sees the non-finite state; solve_ivp cannot shrink its step past it
    reason = "non-finite state" if name == "rk4" else "solve_ivp: Required step size"
    assert sol.status == "failed" and reason in sol.message
    assert np.all(np.isfinite(sol.q)) and sol.t[-1] < 0.45


def test_rk4_turns_numeric_exceptions_into_a_failure():
    def divide(t, q):
        return [1.0 / (0.5 - t) if t < 0.5 else 1.0 / 0.0]

    sol = INTEGRATORS["rk4"](divide, [0.0], 1.0, 10.0)
    assert sol.status == "failed" and "integration failed at t = 0.4" in sol.message
    assert sol.t[-1] == pytest.approx(0.4)


def test_adaptive_budget_gives_up_on_exploding_motion():
    sol = INTEGRATORS["adaptive"](lambda t, q: [1e6 * q[0] ** 2 + 1e9], [1.0], 1.0, 10.0)
    assert sol.status == "failed" and "gave up" in sol.message
    assert f"{MAX_EVALS_PER_SAMPLE} evaluations per output sample" in sol.message


def test_resolved_rate_full_is_invariant_under_coupled_actuators():
    plain = load_scenario("five_bar_paper", ["run.duration=1.0"])
    coupled = load_scenario(COUPLED, ["run.duration=1.0"])
    assert not coupled.mechanism.diagonal
    q0 = np.concatenate([plain.q0[:1], A @ plain.q0[1:]])  # the same start, in u = A theta
    law = TimeLaw(0.0, 0.3, 0.5, 1)  # ends before the first S1 (about s = 0.32 later)
    limits = Limits()
    a = baseline("resolved-rate", plain.mechanism, plain.path, plain.q0, plain.track_settings,
                 law, limits)  # fmt: skip
    b = baseline("resolved-rate", coupled.mechanism, coupled.path, q0,
                 coupled.track_settings, law, limits)  # fmt: skip
    assert a.status == b.status == "completed"
    np.testing.assert_allclose(b.q[:, 0], a.q[:, 0], atol=1e-12)  # the same time law
    theta = np.linalg.solve(A, b.q[:, 1:].T).T
    np.testing.assert_allclose(theta, a.q[:, 1:], atol=1e-9)


def test_dls_full_equals_its_svd_form():
    rng = np.random.default_rng(41)
    limits = Limits(damping=0.1, damping_region=0.1)
    for _ in range(50):
        d = rng.normal(size=(3, 3))
        if rng.uniform() < 0.5:  # a nearly singular one, where the damping acts
            u, sv, vt = np.linalg.svd(d)
            sv[-1] = rng.uniform(0, 0.05)
            d = u @ np.diag(sv) @ vt
        eta, js = rng.normal(size=3), rng.normal(size=3)
        sdot, gain = rng.uniform(-1, 1), np.array([10.0, 5.0, 2.0])
        r = js * sdot + gain * eta
        u, sv, vt = np.linalg.svd(d)
        mu2 = damping(sv[-1], limits)
        expected = -vt.T @ ((sv / (sv**2 + mu2)) * (u.T @ r))
        np.testing.assert_allclose(dls_full(eta, js, d, sdot, gain, limits), expected,
                                   rtol=1e-9, atol=1e-12)  # fmt: skip
        if mu2 == 0.0:  # undamped: exactly resolved rate
            np.testing.assert_allclose(rr_full(eta, js, d, sdot, gain, limits), expected,
                                       rtol=1e-9, atol=1e-12)  # fmt: skip
