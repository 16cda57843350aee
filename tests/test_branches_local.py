"""`sccli.branches.local`: branch tangents at Type B points of a five-bar against the geometry
of the reach circles, derived here independently.

Near a chain limit ``|p - B| = rho*`` (``rho* = l + m`` extended, ``m - l`` folded) the elbow
angle ``delta`` (``theta = atan2(p - B) - mode delta``, ``cos delta = (rho^2 + l^2 - m^2) /
(2 l rho)``) obeys ``1 -+ cos delta ~ m |rho - rho*| / (l rho*)``, so ``delta`` (or
``pi - delta``) grows like ``sqrt(2 m |rho - rho*| / (l rho*))``:

* a line crossing both chains' limits at one point (S4): ``rho_i - rho_i* ~ rho_i' sigma``, the
  branches have no ``s`` part and ``theta_i`` components ``+- sqrt(2 m_i |rho_i'| / (l_i rho_i*))``;
  they are real exactly when both chains can reach on the same side of the point;
* a line tangent to the folded circle (S3): ``rho - rho* ~ sigma^2 / (2 rho*)``, so
  ``theta_1' = alpha' +- sqrt(m / l) / rho*`` with ``alpha' = (u x d) / rho*``, and chain 2
  follows its own closed-form inverse kinematics.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sccli.branches.local import bifurcation_roots, branch_point
from sccli.core.paths import Line
from sccli.curve.trace import Curve
from sccli.mechanisms import Mechanism, PlanarRotaryRod, PointPlatform

BASES = np.array([[1.0, 0.0], [-1.0, 0.0]])
TANGENT_TOL = 1e-8


def five_bar(rod: float, arm: float = 1.0) -> Mechanism:
    legs = PlanarRotaryRod(BASES.copy(), np.full(2, arm), np.full(2, rod))
    return Mechanism("test", "", PointPlatform(2), legs, np.zeros((2, 2)))


def circles_meet(r1: float, r2: float) -> np.ndarray:
    """The point below the x axis at distance r1 from B_1 = (1, 0) and r2 from B_2 = (-1, 0)."""
    x = (r2**2 - r1**2) / 4.0
    return np.array([x, -np.sqrt(r2**2 - (x + 1.0) ** 2)])


def ik(p, mode, base, arm, rod):
    w = p - base
    rho = np.hypot(*w)
    c = np.clip((rho**2 + arm**2 - rod**2) / (2 * arm * rho), -1.0, 1.0)
    return np.arctan2(w[1], w[0]) - mode * np.arccos(c)


def limit_angle(p, base, folded):
    """Arm angle of a chain at its limit: along ``p - B`` (extended) or opposite (folded)."""
    w = p - base
    return np.arctan2(w[1], w[0]) + (np.pi if folded else 0.0)


def at_point(mech, line, s, theta):
    curve = Curve(mech, line, np.concatenate([[s], theta]))
    return curve, branch_point(curve, curve.to_u(np.concatenate([[s], theta])))


def same_lines(found, truth):
    """Each found unit tangent equals one truth line up to sign, one to one."""
    assert len(found) == len(truth)
    for t in truth:
        err = min(min(np.abs(f - t).max(), np.abs(f + t).max()) for f in found)
        assert err < TANGENT_TOL, (found, truth)


def s4_case(rod, arm, r1, r2, direction_deg):
    mech = five_bar(rod, arm)
    x = circles_meet(r1, r2)
    d = np.array([np.sin(np.radians(direction_deg)), np.cos(np.radians(direction_deg))])
    line = Line(x - 0.5 * d, d)
    theta = np.array([limit_angle(x, b, not np.isclose(r, arm + rod))
                      for b, r in zip(BASES, (r1, r2), strict=True)])  # fmt: skip
    rates, reach = [], []
    for b, r_star in zip(BASES, (r1, r2), strict=True):
        rho_dot = (x - b) @ d / r_star
        rates.append(np.sqrt(2 * rod * abs(rho_dot) / (arm * r_star)))
        extended = np.isclose(r_star, arm + rod)
        reach.append(-np.sign(rho_dot) if extended else np.sign(rho_dot))  # side of s reachable
    return mech, line, 0.5, theta, np.array(rates), reach


CASES = {
    "both extended, into the lens": (1.12, 1.0, 2.12, 2.12, 20.0),
    "both extended, steep": (1.12, 1.0, 2.12, 2.12, -45.0),
    "1 folded, 2 extended, isolated": (1.5, 0.8, 0.7, 2.3, 100.0),
    "1 folded, 2 extended, crossing": (1.5, 0.8, 0.7, 2.3, 45.0),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_s4_branch_tangents_match_the_circle_geometry(name):
    mech, line, s, theta, k, reach = s4_case(*CASES[name])
    curve, bp = at_point(mech, line, s, theta)
    assert bp.point_class.kind == "S4" and bp.null_dim == 2
    if reach[0] != reach[1]:
        assert bp.kind == "isolated" and bp.branches == 0
        return
    assert bp.kind == "crossing"
    truth = [np.array([0.0, k[0], k[1]]), np.array([0.0, k[0], -k[1]])]
    same_lines(bp.tangents, [t / np.linalg.norm(t) for t in truth])
    for h in bp.half:
        assert h.ok and h.s_direction == reach[0]  # every half-branch leaves to the reachable side
    assert bp.changes == [(1, 2), (1, 2)]  # along either branch both chains pass their limit


@pytest.mark.parametrize("name", sorted(CASES))
def test_s4_half_branch_modes_follow_the_elbow_sign(name):
    mech, line, s, theta, k, reach = s4_case(*CASES[name])
    _, bp = at_point(mech, line, s, theta)
    rod, arm = CASES[name][0], CASES[name][1]
    extended = [np.isclose(r, arm + rod) for r in CASES[name][2:4]]
    for h in bp.half:
        # theta_i = alpha_i - mode_i delta_i: delta grows (extended) or pi - delta grows (folded)
        expect = [int(np.sign(h.tangent[1 + i])) * (-1 if extended[i] else 1) for i in range(2)]
        assert list(h.modes) == expect


def test_double_extension_is_isolated_on_a_line_beside_the_lens():
    """The paper's claim (an isolated point) holds only for a line outside the lens: horizontal
    through the point, each side is inside one chain's reach and outside the other's."""
    mech, line, s, theta, k, reach = s4_case(1.12, 1.0, 2.12, 2.12, 90.0)
    assert reach[0] != reach[1]
    _, bp = at_point(mech, line, s, theta)
    assert bp.kind == "isolated" and bp.branches == 0 and "isolated" in bp.message


def tangent_case(mode2):
    rod, arm = 1.5, 1.0
    mech = five_bar(rod, arm)
    phi = np.radians(-60)
    touch = BASES[0] + 0.5 * np.array([np.cos(phi), np.sin(phi)])
    d = np.array([-np.sin(phi), np.cos(phi)])
    line = Line(touch - 0.6 * d, d)
    theta = np.array([limit_angle(touch, BASES[0], True), ik(touch, mode2, BASES[1], arm, rod)])
    return mech, line, 0.6, theta, touch, d


@pytest.mark.parametrize("mode2", [1, -1])
def test_s3_branch_tangents_match_the_circle_geometry(mode2):
    mech, line, s, theta, touch, d = tangent_case(mode2)
    rod, arm, rho = 1.5, 1.0, 0.5
    u = (touch - BASES[0]) / rho
    alpha = (u[0] * d[1] - u[1] * d[0]) / rho
    k = np.sqrt(rod / arm) / rho
    # chain 2 regular: derivative of its closed-form inverse kinematics along the line
    w = touch - BASES[1]
    rho2 = np.hypot(*w)
    c = (rho2**2 + arm**2 - rod**2) / (2 * arm * rho2)
    dc = (rho2**2 - arm**2 + rod**2) / (2 * arm * rho2**2)
    theta2 = (w[0] * d[1] - w[1] * d[0]) / rho2**2 + mode2 * dc * (w @ d / rho2) / np.sqrt(
        1 - c * c
    )
    truth = [np.array([1.0, alpha + mu * k, theta2]) for mu in (1, -1)]
    _, bp = at_point(mech, line, s, theta)
    assert bp.point_class.kind == "S3" and bp.kind == "crossing"
    same_lines(bp.tangents, [t / np.linalg.norm(t) for t in truth])
    # along each smooth branch chain 1 passes the folded pose: its mode changes, chain 2's not
    assert bp.changes == [(1,), (1,)]
    for h in bp.half:
        assert h.modes[1] == mode2
        assert h.s_direction == int(np.sign(h.tangent[0]))


def test_bifurcation_roots_of_known_forms():
    roots, status = bifurcation_roots(np.array([[[1.0, 0.0], [0.0, -4.0]]]))
    assert status == "crossing"
    same_lines(roots, [np.array([2.0, 1.0]) / np.sqrt(5), np.array([2.0, -1.0]) / np.sqrt(5)])
    assert bifurcation_roots(np.array([[[1.0, 0.2], [0.2, 3.0]]]))[1] == "isolated"
    assert bifurcation_roots(np.array([[[1.0, 0.0], [0.0, 0.0]]]))[1] == "higher_order"
    assert bifurcation_roots(np.zeros((1, 2, 2)))[1] == "higher_order"
    # three unknowns, two cones: x^2 - y^2 = 0 and x^2 - z^2 = 0 meet on four lines (+-1, +-1, 1)
    forms = np.array([np.diag([1.0, -1.0, 0.0]), np.diag([1.0, 0.0, -1.0])])
    roots, status = bifurcation_roots(forms)
    assert status == "crossing"
    truth = [np.array([1.0, a, b]) / np.sqrt(3) for a in (1, -1) for b in (1, -1)]
    same_lines(roots, truth)


def test_regular_point_has_no_branches():
    mech, line, s, theta, touch, d = tangent_case(1)
    q = np.concatenate([[0.0], [ik(line.gamma(0.0), 1, BASES[0], 1.0, 1.5),
                                ik(line.gamma(0.0), 1, BASES[1], 1.0, 1.5)]])  # fmt: skip
    curve = Curve(mech, line, q)
    bp = branch_point(curve, curve.to_u(q))
    assert bp.kind == "not_type_b" and bp.branches == 0


def test_the_lens_edge_decides_crossing_against_isolated():
    """Lines through the double extension X: the lens where both chains reach has its corner
    at X, bounded by the circles' tangents there. For the paper's geometry the tangent of
    chain 2's circle is at atan(|X_y| / 1) from the vertical: inside the wedge two branches
    cross, outside the point is isolated, on the tangent the second order is degenerate."""
    x = circles_meet(2.12, 2.12)
    edge = np.degrees(np.arctan2(-x[1], 1.0))  # d = (sin a, cos a) normal to X - B_2
    kinds = {}
    for ang in (edge - 1e-3, edge, edge + 1e-3):
        mech, line, s, theta, _, _ = s4_case(1.12, 1.0, 2.12, 2.12, ang)
        kinds[ang] = at_point(mech, line, s, theta)[1].kind
    assert list(kinds.values()) == ["crossing", "higher_order", "isolated"]


@settings(max_examples=25, deadline=None)
@given(st.floats(-60.0, 60.0), st.floats(63.0, 117.0))
def test_double_extension_inside_and_outside_the_lens(inside, outside):
    """Any line through X inside the lens wedge: two branches with the closed-form tangents;
    any line outside it: an isolated point."""
    mech, line, s, theta, k, reach = s4_case(1.12, 1.0, 2.12, 2.12, inside)
    _, bp = at_point(mech, line, s, theta)
    assert reach[0] == reach[1] and bp.kind == "crossing"
    truth = [np.array([0.0, k[0], k[1]]), np.array([0.0, k[0], -k[1]])]
    same_lines(bp.tangents, [t / np.linalg.norm(t) for t in truth])
    mech, line, s, theta, k, reach = s4_case(1.12, 1.0, 2.12, 2.12, outside)
    assert reach[0] != reach[1] and at_point(mech, line, s, theta)[1].kind == "isolated"
