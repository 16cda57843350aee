"""Torques along tracked runs, held to independent truth.

* accelerations: the exact derivative of the flow against central differences of the field;
* energy: the actuators' work equals the change of kinetic plus potential energy minus the
  external work (plus the chain forces' work on the constraint error) on every built-in run;
* statics: against a finite-difference virtual-work computation with forward kinematics by
  Newton's method on ``phi`` alone (five-bar points including next to S1, every built-in
  mechanism at its start);
* invariances: zero model -> zero torque, doubled masses -> doubled torques, a mirror-
  symmetric five-bar pose under gravity -> mirrored torques;
* continuity through every S1 of the five-bar and HEXA runs; the consistency condition at a
  platform singularity.
"""

from __future__ import annotations

import dataclasses
from functools import cache

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sccli.core import paths, sc
from sccli.dynamics import model as lm
from sccli.dynamics import torques as tq
from sccli.dynamics import verdict as vd
from sccli.dynamics.rates import PROFILE_RATES, flow_acceleration, tangent_rate
from sccli.motion import profiles
from sccli.motion.controller import sc_rate
from sccli.motion.track import track
from sccli.report.torques import energy_balance
from sccli.spec import load_scenario
from sccli.spec.scenario import known_scenarios

BUILT_IN = known_scenarios()


@cache
def tracked(name: str):
    sc_ = load_scenario(name)
    return sc_, track(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings)


@cache
def efforts(name: str, wrench: bool = True):
    sc_, result = tracked(name)
    model = sc_.dynamics
    if wrench:  # a constant force and moment on the platform, every component nonzero
        dof = sc_.mechanism.platform.dof
        model = dataclasses.replace(
            model, wrench=lm.ExternalWrench(np.zeros(1), np.full((1, dof), 0.7))
        )
    return tq.along(sc_.mechanism, sc_.path, model, sc_.track_settings, result)


# -- accelerations ---------------------------------------------------------------------------


@pytest.mark.parametrize("name", BUILT_IN)
def test_flow_acceleration_is_the_derivative_of_the_field(name):
    sc_, result = tracked(name)
    run, mech, path = sc_.track_settings, sc_.mechanism, sc_.path

    def f(t, q):
        return sc_rate(sc.linearize(mech, path, q), run.b(t), run.gain, run.normalize)

    picks = np.linspace(5, len(result.t) - 5, 7).astype(int)
    t, q, qdot = result.t[picks], result.q[picks], result.qdot[picks]
    exact = flow_acceleration(mech, path, run, t, q, qdot)
    h = 1e-4  # in time: small against every run's time scale, large against rounding
    for k in range(len(t)):
        fd = (f(t[k] + h, q[k] + h * qdot[k]) - f(t[k] - h, q[k] - h * qdot[k])) / (2 * h)
        scale = np.abs(exact).max() + 1e-12
        assert np.allclose(exact[k], fd, atol=1e-6 * scale, rtol=1e-6), (name, t[k])


def test_quintic_profile_rate_against_central_differences():
    b = profiles.Quintic(3.0, 2.0, 1.5, 10.0, -1)
    h = 1e-6
    for t in (0.3, 1.0, 1.99, 5.0, 8.7, 9.9):
        fd = (b(t + h) - b(t - h)) / (2 * h)
        assert PROFILE_RATES[type(b)](b, t) == pytest.approx(fd, rel=1e-6, abs=1e-8)  # rounding


ROT = np.array([0.3, -0.2, 0.5])
TURN_Z = paths.AxisTurn(ROT, np.array([0, 0, 1.0]))
KNOTS = np.array([0.0, 0.1, 0.25, 0.4])
WAY = np.array([[0, 0, 0], [0.1, 0, 0.02], [0.2, 0.1, 0], [0.3, 0.1, 0.1]], float)
TURNS = np.array([[0, 0, 0], [0.1, 0, 0.2], [0.2, 0.3, 0.1], [0, 0.2, 0.4]], float)
CURVES = {
    "arc planar": paths.arc(
        np.zeros(2), np.array([0.3, 0.1]), paths.AxisTurn(np.array([0.2]), np.array([0.7]))
    ),
    "arc spatial": paths.arc(
        np.zeros(3), np.array([0.2, 0.1, 0.3]), TURN_Z, axis=np.array([0.0, 0.6, 0.8])
    ),
    "spline spatial": paths.spline(KNOTS, WAY, TURNS),
    "spline planar": paths.spline(KNOTS, WAY[:, :2], TURNS[:, :1]),
    "rotvec linear": paths.pose_line(
        np.zeros(3), np.array([1.0, 0, 0]), paths.RotvecLinear(ROT, np.array([0.4, 0.9, -0.3]))
    ),
}


@pytest.mark.parametrize("name", CURVES)
def test_tangent_rate_against_central_differences(name):
    path = CURVES[name]
    h = 1e-6
    for s in (0.05, 0.13, 0.3):
        fd = (path.tangent(s + h) - path.tangent(s - h)) / (2 * h)
        assert np.allclose(tangent_rate(path, s), fd, atol=1e-6)


# -- energy ----------------------------------------------------------------------------------


@pytest.mark.parametrize("name", BUILT_IN)
def test_energy_balance_along_every_built_in_run(name):
    balance = energy_balance(efforts(name))
    assert balance["relative_residual"] < 1e-6, balance


def test_constraint_error_work_is_what_separates_the_paper_start_from_the_curve():
    # the paper's start lies off eta = 0: the chain forces work on the decaying error, and
    # without that term the balance would miss by far more than 1e-6
    b = energy_balance(efforts("five_bar_paper"))
    miss = abs(b["actuator_work"] - (b["energy_change"] - b["external_work"]))
    assert miss > 1e-4 * abs(b["actuator_work"])
    assert b["relative_residual"] < 1e-6


# -- statics: finite-difference virtual work -------------------------------------------------


def forward(mech, pose, theta, iters=60):
    """Forward kinematics by Newton's method on phi(pose, theta) = 0 in pose coordinates."""
    pose = np.array(pose, dtype=float)
    for _ in range(iters):
        phi = mech.eta(pose, theta)
        if np.max(np.abs(phi)) < 1e-15:
            break
        jac = np.empty((len(phi), len(pose)))
        for j in range(len(pose)):
            e = np.zeros(len(pose))
            e[j] = 1e-7
            jac[:, j] = (mech.eta(pose + e, theta) - mech.eta(pose - e, theta)) / 2e-7
        pose = pose - np.linalg.solve(jac, phi)
    return pose


def potential(mech, model, pose, theta, force):
    """Gravity potential of the lumped model minus the work of a constant force at the origin."""
    f = lm.frame(mech.platform, pose, np.zeros(mech.platform.dof), np.zeros(mech.platform.dof))
    state = lm.platform_state(mech.platform, model.platform, model.gravity, f)
    dim = mech.legs.base.shape[1]
    return state.potential + lm.arm_potential(mech, model, theta) - force @ f.p[:dim]


def fd_holding(mech, model, pose, theta, force, h=1e-6):
    out = []
    for i in range(mech.n):
        e = np.zeros(mech.n)
        e[i] = h
        up = potential(mech, model, forward(mech, pose, theta + e), theta + e, force)
        down = potential(mech, model, forward(mech, pose, theta - e), theta - e, force)
        out.append((up - down) / (2 * h))
    return np.array(out)


def with_force(mech, model, force):
    values = np.zeros((1, mech.platform.dof))
    values[0, : len(force)] = force
    return dataclasses.replace(model, wrench=lm.ExternalWrench(np.zeros(1), values))


def holding_at(mech, model, pose, theta):
    path = paths.Line(np.asarray(pose, float), np.eye(len(pose))[0])
    return tq.holding(mech, model, path, np.concatenate([[0.0], theta]))


#: chain 1 within 1e-4 m of full extension (S1: d_11 -> 0), 130 deg below its base
_S1 = np.array([1.0, 0.0]) + (2.12 - 1e-4) * np.array(
    [np.cos(-130 * np.pi / 180), np.sin(-130 * np.pi / 180)]
)
FIVE_BAR_POINTS = {
    "start": ([0.0, -1.5], [1, -1]),
    "left": ([-0.6, -1.2], [1, -1]),
    "right, other modes": ([0.3, -1.4], [-1, 1]),
    "next to S1": (_S1.tolist(), [1, -1]),
}


@pytest.mark.parametrize("where", FIVE_BAR_POINTS)
def test_five_bar_statics_against_finite_difference_virtual_work(where):
    sc_ = load_scenario("five_bar_paper")
    mech = sc_.mechanism
    pose, modes = (np.array(x) for x in FIVE_BAR_POINTS[where])
    theta = mech.inverse(pose, modes)
    force = np.array([3.0, -7.0])
    model = with_force(mech, sc_.dynamics, force)
    fd = fd_holding(mech, model, pose, theta, force)
    assert np.allclose(holding_at(mech, model, pose, theta), fd, rtol=1e-6, atol=1e-6)


def test_next_to_s1_is_next_to_s1():
    sc_ = load_scenario("five_bar_paper")
    mech = sc_.mechanism
    pose, modes = (np.array(x) for x in FIVE_BAR_POINTS["next to S1"])
    lin = sc.linearize(
        mech, paths.Line(pose, np.array([1.0, 0])), np.r_[0, mech.inverse(pose, modes)]
    )
    assert sc.measures(lin).theta[0] < 0.02


@pytest.mark.parametrize("name", BUILT_IN)
def test_statics_of_every_built_in_mechanism_at_its_start(name):
    sc_ = load_scenario(name)
    mech = sc_.mechanism
    pose, theta = sc_.path.gamma(sc_.q0[0]), sc_.q0[1:]
    pose = forward(mech, pose, theta)  # the paper's five-bar starts off eta = 0
    force = np.linspace(1.0, 2.0, mech.legs.base.shape[1])
    model = with_force(mech, sc_.dynamics, force)
    fd = fd_holding(mech, model, pose, theta, force)
    got = holding_at(mech, model, pose, theta)
    assert np.allclose(got, fd, rtol=1e-5, atol=1e-6 * np.abs(fd).max()), (got, fd)


# -- invariances -----------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["five_bar_paper", "hexa_paper", "stewart_arc", "rrr3_spline"])
def test_zero_model_and_zero_load_give_zero_torque(name):
    sc_, result = tracked(name)
    empty = dataclasses.replace(sc_.dynamics.scaled(0.0), gravity=np.zeros(3))
    torques = tq.along(sc_.mechanism, sc_.path, empty, sc_.track_settings, result)
    assert np.all(torques.tau == 0.0) and np.all(torques.static == 0.0)


@pytest.mark.parametrize("name", ["five_bar_paper", "delta_line", "rpr3_turn"])
def test_doubling_all_masses_doubles_the_torques(name):
    sc_, result = tracked(name)
    one = tq.along(sc_.mechanism, sc_.path, sc_.dynamics, sc_.track_settings, result)
    two = tq.along(sc_.mechanism, sc_.path, sc_.dynamics.scaled(2.0), sc_.track_settings, result)
    assert np.allclose(two.tau, 2 * one.tau, rtol=1e-9, atol=1e-9 * np.abs(one.tau).max())
    assert not np.allclose(one.tau, 0.0)


@settings(max_examples=30, deadline=None)
@given(y=st.floats(-1.85, -0.4), up=st.booleans())  # reachable: y >= -sqrt(2.12^2 - 1)
def test_symmetric_pose_under_gravity_gives_mirrored_torques(y, up):
    sc_ = load_scenario("five_bar_paper")
    mech = sc_.mechanism
    pose = np.array([0.0, y])
    modes = np.array([1, -1]) if up else np.array([-1, 1])
    theta = mech.inverse(pose, modes)
    assert np.isclose(np.cos(theta[0]), -np.cos(theta[1])) and np.isclose(
        np.sin(theta[0]), np.sin(theta[1])
    )
    tau = holding_at(mech, sc_.dynamics, pose, theta)
    # the mirror x -> -x turns counter-clockwise torques into clockwise ones
    assert tau[0] == pytest.approx(-tau[1], rel=1e-9, abs=1e-9)
    assert abs(tau[0]) > 0


# -- singular passages -----------------------------------------------------------------------


@pytest.mark.parametrize("name", ["five_bar_paper", "hexa_paper"])
def test_torques_are_finite_and_continuous_through_every_s1(name):
    sc_, result = tracked(name)
    torques = efforts(name, wrench=False)
    s1 = [e for e in result.events if e.point.kind == "S1" and not e.point.near]
    assert s1
    for e in s1:
        k = int(np.searchsorted(result.t, e.t))
        window = torques.tau[k - 20 : k + 20]
        assert np.all(np.isfinite(window))
        steps = np.abs(np.diff(window, axis=0)).max(axis=0)
        typical = np.abs(np.diff(torques.tau[k - 200 : k + 200], axis=0)).max(axis=0)
        assert np.all(steps <= typical + 1e-12)
        # and the torque at the located S1 lies between its neighbouring samples' values
        at = vd.judge(sc_.mechanism, sc_.path, sc_.dynamics, sc_.track_settings, e.t, e.q, "S1")
        lo = np.minimum(torques.tau[k - 1], torques.tau[k]) - steps
        hi = np.maximum(torques.tau[k - 1], torques.tau[k]) + steps
        assert at.feasible and np.all((lo <= at.tau) & (at.tau <= hi))


def test_the_paper_run_meets_two_platform_singularities_with_unbounded_torque():
    sc_, result = tracked("five_bar_paper")
    verdicts = vd.verdicts(sc_.mechanism, sc_.path, sc_.dynamics, sc_.track_settings, result)
    exact = [v for v in verdicts if v.label in ("P", "S2")]
    assert len(exact) == 2
    for v in exact:
        assert v.platform_measure < 1e-6 and v.consistency > 0.1 and not v.feasible
        assert np.abs(v.tau).max() > 1e6 * 50  # against ~50 N m elsewhere on the run
    assert all(v.feasible for v in verdicts if v.label == "S1")


def aligned_rods():
    """The five-bar with both rods horizontal on one line through P: D_p phi has rank 1.

    Elbows at (+-1.12, y0) (on the arms' circles when 0.12^2 + y0^2 = 1), P midway, m from
    both; the singular twist is vertical (along gravity).
    """
    sc_ = load_scenario("five_bar_paper")
    y0 = -np.sqrt(1 - 0.12**2)
    theta = np.array([np.arctan2(y0, 0.12), np.arctan2(y0, -0.12)])
    pose = np.array([0.0, y0])
    assert np.allclose(sc_.mechanism.eta(pose, theta), 0.0, atol=1e-12)
    return sc_, sc_.mechanism, pose, theta


def test_holding_at_aligned_rods_is_bounded_only_for_a_balanced_wrench():
    sc_, mech, pose, theta = aligned_rods()
    empty = dataclasses.replace(sc_.dynamics.scaled(0.0), gravity=np.zeros(3))
    balanced = holding_at(mech, with_force(mech, empty, np.array([5.0, 0.0])), pose, theta)
    assert np.all(np.isfinite(balanced))
    # any load with a vertical part is not balanced: no finite torque holds it
    unbalanced = holding_at(mech, sc_.dynamics, pose, theta)
    assert not np.any(np.isfinite(unbalanced))


def growth(offset):
    """``(max |tau| sigma_p, sigma_p)`` with P moved by ``offset`` up from the singular line."""
    sc_, mech, pose, theta = aligned_rods()
    near = pose + np.array([0.0, offset])
    theta_near = mech.inverse(near, mech.modes(pose, theta))
    lin = sc.linearize(mech, paths.Line(near, np.array([1.0, 0.0])), np.r_[0.0, theta_near])
    sigma = vd.platform_measure(lin)[0]
    return float(np.abs(holding_at(mech, sc_.dynamics, near, theta_near)).max()) * sigma, sigma


@pytest.mark.parametrize("offset", [1e-3, 1e-4, 1e-5])
def test_holding_torque_grows_like_one_over_the_platform_measure(offset):
    ref, ref_sigma = growth(1e-2)
    value, sigma = growth(offset)
    assert sigma < ref_sigma / 5
    assert value == pytest.approx(ref, rel=0.05)


#: Inclination (deg) of the line through the paper's start whose run passes S2 exactly, as
#: ``scripts/s2_torques.py`` locates it (an input here, not an expected output).
EXACT_S2 = 138.30243036


def s2_passage(offset: float):
    sets = [f"path.angle={EXACT_S2 + offset!r}deg", "run.duration=7"]
    sc_ = load_scenario("five_bar_paper", sets)
    result = track(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings)
    verdicts = vd.verdicts(sc_.mechanism, sc_.path, sc_.dynamics, sc_.track_settings, result)
    return [v for v in verdicts if v.label.removeprefix("near-") == "S2"][0]


def test_tracked_torques_near_s2_grow_like_one_over_the_platform_measure():
    far, near = s2_passage(1.0), s2_passage(0.1)
    assert near.platform_measure < far.platform_measure / 50
    ratio = np.abs(near.tau).max() / np.abs(far.tau).max()
    assert ratio == pytest.approx(far.platform_measure / near.platform_measure, rel=0.03)
    # the load is not balanced along the singular direction: an exact S2 pass is infeasible
    assert near.consistency > 0.1 and far.consistency > 0.1
