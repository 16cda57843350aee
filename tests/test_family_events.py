"""classify, track and compare on every built-in scenario, checked against geometry.

Independent truth: for rod legs (planar and spatial rotary) a chain is at S1 exactly where the
platform point reaches the edge of that chain's workspace, ``reach_gap = 0`` (closed-form
distances, no Jacobian), so the S1 events along a path are the roots of the reach gaps in
``s`` within the traced stretch. Prismatic legs have ``d_ii = -rho_i``, which never vanishes
for a leg of positive length, so they meet no S1. Where a scenario reports no event at all,
the finite-difference augmented Jacobian along the closed-form inverse kinematics shows why:
``J_theta`` stays regular and ``j_s`` never vanishes.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq
from typer.testing import CliRunner

from sccli.cli import app
from sccli.curve.classify import Settings, classify
from sccli.motion.compare import compare
from sccli.motion.track import track
from sccli.spec import load_scenario

runner = CliRunner()
ROD_SCENARIOS = ["five_bar_paper", "delta_line", "hexa_paper"]
QUIET_SCENARIOS = ["rpr3_turn", "rrr3_spline", "stewart_arc"]


def classified(name):
    s = load_scenario(name)
    return s, classify(s.mechanism, s.path, s.q0, Settings(**s.classify_options))


def reach_roots(s, lo, hi, samples=4001):
    """``(s, chain)`` where a chain's reach gap crosses zero on ``[lo, hi]`` (brentq)."""
    grid = np.linspace(lo, hi, samples)
    gaps = np.array([s.mechanism.reach_gap(s.path.gamma(x)) for x in grid])
    roots = []
    for i in range(s.mechanism.n):
        g = gaps[:, i]
        for k in np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0):
            x = brentq(lambda y, i=i: s.mechanism.reach_gap(s.path.gamma(y))[i], grid[k],
                       grid[k + 1], xtol=1e-14)  # fmt: skip
            roots.append((x, i + 1))
    return sorted(roots)


@pytest.mark.parametrize("name", ROD_SCENARIOS)
def test_s1_events_are_the_reach_boundaries_along_the_path(name):
    s, c = classified(name)
    assert c.closed
    s1 = sorted((e.s, e.chains) for e in c.events if e.kind == "S1")
    lo, hi = c.curve.q[:, 0].min(), c.curve.q[:, 0].max()
    pad = 1e-2 * (hi - lo)  # the samples stop just short of the turning points
    roots = reach_roots(s, lo - pad, hi + pad)
    # each reach boundary is met twice along the closed curve (once per working mode), so
    # every S1 lies on a root, and every root hosts an S1 of that chain
    for x, chains in s1:
        assert len(chains) == 1
        assert min(abs(x - r) for r, i in roots if i == chains[0]) < 1e-8
    assert {(round(r, 7), i) for r, i in roots} == {(round(x, 7), ch[0]) for x, ch in s1}


def fd_jacobian(s, q, h=1e-6):
    """The augmented Jacobian by central differences of ``eta(gamma(s), theta)``."""

    def eta(x):
        return s.mechanism.eta(s.path.gamma(x[0]), x[1:])

    J = np.empty((s.mechanism.n, len(q)))
    for k in range(len(q)):
        e = np.zeros(len(q))
        e[k] = h
        J[:, k] = (eta(q + e) - eta(q - e)) / (2 * h)
    return J


@pytest.mark.parametrize("name", QUIET_SCENARIOS)
def test_scenarios_without_events_have_a_regular_jacobian_all_along(name):
    s, c = classified(name)
    assert c.events == [] and c.success
    modes = s.mechanism.modes(s.path.gamma(s.q0[0]), s.q0[1:])
    lo, hi = c.curve.q[:, 0].min(), c.curve.q[:, 0].max()
    ratios, js = [], []
    for x in np.linspace(lo, hi, 60):
        pose = s.path.gamma(x)
        assert np.all(s.mechanism.reach_gap(pose) < 0)  # no reach boundary: no S1
        q = np.concatenate([[x], s.mechanism.inverse(pose, modes)])
        J = fd_jacobian(s, q)
        sv = np.linalg.svd(J[:, 1:], compute_uv=False)
        ratios.append(sv[-1] / sv[0])
        js.append(np.linalg.norm(J[:, 0]) / sv[0])
    assert min(ratios) > 1e-3  # J_theta regular: no S1, S3, S4
    assert min(js) > 1e-3  # j_s never vanishes: no S2


#: Run lengths (s) that keep the generic (non-kernel) runs short: Stewart's pose platform has
#: no float kernel, so each of its RK4 steps costs a full linearisation.
SHORT = {"delta_line": None, "rrr3_spline": 2.0, "rpr3_turn": None, "stewart_arc": 1.0}


@pytest.mark.parametrize("name", list(SHORT))
def test_track_passes_what_classify_finds(name):
    s, c = classified(name)
    if SHORT[name]:
        s = load_scenario(name, [f"run.duration={SHORT[name]}"])
    r = track(s.mechanism, s.path, s.q0, s.track_settings, *s.tolerances)
    assert r.success, r.message
    kinds = [e.point.kind for e in r.events]
    classified_kinds = {e.kind for e in c.events}
    assert set(kinds) <= classified_kinds
    for e in r.events:  # every passage is at a classified place
        assert min(abs(e.q[0] - x.s) for x in c.events if x.kind == e.point.kind) < 1e-6
    if r.t[-1] >= r.transient:
        assert r.max_eta_after_transient < 1e-9
    # the flow stays on the curve: eta along the run, independently from the mechanism
    eta = np.array([s.mechanism.eta(s.path.gamma(q[0]), q[1:]) for q in r.q[-50:]])
    assert np.abs(eta).max() < 1e-9


def test_delta_track_pauses_the_output_link_at_each_s1():
    s = load_scenario("delta_line")
    r = track(s.mechanism, s.path, s.q0, s.track_settings, *s.tolerances)
    s1 = [e for e in r.events if e.point.kind == "S1"]
    assert s1, "the Delta line passes S1"
    for e in s1:
        assert abs(e.qdot[0]) < 1e-8  # sdot = nu_0 b = 0
        others = [abs(v) for i, v in enumerate(e.qdot[1:], 1) if i not in e.point.chains]
        assert max(others) < 1e-6 * max(abs(e.qdot[1:]))  # only the singular chain moves


@pytest.mark.parametrize("name", ["delta_line", "rrr3_spline", "stewart_arc", "rpr3_turn"])
def test_compare_runs_every_method_on_the_family(name):
    s = load_scenario(name, ["run.duration=0.5" if name == "stewart_arc" else "run.duration=3"])
    cmp = compare(s.mechanism, s.path, s.q0, s.track_settings)
    methods = [row["method"] for row in cmp.rows]
    assert methods[0] == "SC" and len(methods) == 3
    sc_row = cmp.rows[0]
    assert sc_row["failure"] is None
    if cmp.first_s is not None:  # an S1 ahead: resolved rate cannot pass it, SC does
        assert sc_row["passed_first_singular_point"]
        assert not cmp.rows[1]["passed_first_singular_point"]


@pytest.mark.parametrize("name", ["delta_line", "rrr3_spline", "stewart_arc", "rpr3_turn"])
def test_cli_classify_and_track_on_the_family(name, tmp_path):
    out = runner.invoke(app, ["classify", name, "-f", "json"])
    assert out.exit_code == 0, out.output
    out = runner.invoke(app, ["track", name, "--duration", "0.5", "--out", str(tmp_path)])
    assert out.exit_code == 0, out.output
    assert (tmp_path / "trajectory.csv").is_file() and (tmp_path / "summary.json").is_file()
