"""Platform (direct-kinematic, Type II) singularities, kind ``P``, against independent truth.

Truth is computed here, not by the tool:

* five-bar geometry: the rod vectors ``r_i = p - b_i`` from the elbows ``b_i = B_i + l e_i``;
  ``D_p phi`` is singular exactly where they are parallel (``r_1 x r_2 = 0``). For the paper's
  five-bar (``a = l``) the elbow circles ``|b - B_i| = l`` touch only at the origin, so both
  elbows meet there, the rods coincide and ``|p| = m``: on a line the roots of ``|gamma(s)| = m``;
* spatial mechanisms: a finite-difference ``D_pose eta`` (central differences of
  ``Mechanism.eta`` in the pose coordinates, whose rank equals that of ``D_p phi`` on the twist)
  and its singular values and determinant by numpy;
* invariance: reparametrised actuators (``u = A theta``) leave ``D_p phi`` and so the P events
  unchanged.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import M, five_bar
from hypothesis import given, settings
from hypothesis import strategies as st

from sccli.core import locate, platform, sc
from sccli.core.paths import line_from_angle
from sccli.curve.classify import Settings, classify
from sccli.motion.track import track
from sccli.spec import load_scenario

ROOT = __import__("pathlib").Path(__file__).resolve().parent.parent


def cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def rods(mech, p, theta):
    """The test's own rod vectors ``r_i = p - B_i - l (cos theta_i, sin theta_i)``."""
    base, arm = mech.legs.base, mech.legs.arm
    elbow = base + arm[:, None] * np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    return np.asarray(p)[..., None, :] - elbow, elbow


def line_circle(start, d, radius):
    """Real ``s`` with ``|start + s d| = radius``."""
    return np.sort(np.roots([d @ d, 2 * start @ d, start @ start - radius**2]).real)


def run(name):
    sc_ = load_scenario(name)
    return sc_, classify(sc_.mechanism, sc_.path, sc_.q0, Settings(**sc_.classify_options))


@pytest.fixture(scope="module")
def paper():
    return run("five_bar_paper")


def p_events(result):
    return [e for e in result.events if e.kind == "P"]


# --- the measure ---------------------------------------------------------------------------


@settings(max_examples=60, deadline=None)
@given(
    st.floats(-1.5, 1.5), st.floats(-2.0, 0.5), st.floats(-np.pi, np.pi), st.floats(-np.pi, np.pi)
)
def test_five_bar_p_measure_is_the_rod_angle(x, y, t1, t2):
    """Unit rows r_1, r_2: singular values sqrt(1 +- |cos alpha|), det = sin alpha."""
    mech, path = five_bar(), line_from_angle([x, y], 0.3)
    r, _ = rods(mech, [x, y], np.array([t1, t2]))
    norms = np.linalg.norm(r, axis=-1)
    if norms.min() < 1e-3:
        return
    cos = float(r[0] @ r[1] / (norms[0] * norms[1]))
    m = sc.measures(sc.linearize(mech, path, np.array([0.0, t1, t2])))
    assert float(m.p) == pytest.approx(np.sqrt(max(1 - abs(cos), 0.0)), abs=1e-7)
    assert float(m.p_det) == pytest.approx(cross(r[0], r[1]) / (norms[0] * norms[1]), abs=1e-12)


# --- the paper's five-bar: closed form ------------------------------------------------------


def test_paper_run_meets_exactly_two_platform_singularities_where_p_is_m(paper):
    sc_, r = paper
    start, d = np.asarray(sc_.path.gamma(0.0)), np.asarray(sc_.path.tangent(0.0))
    truth = line_circle(start, d, M)
    found = sorted(e.s for e in p_events(r))
    assert len(found) == 2
    assert np.max(np.abs(np.array(found) - truth)) < 1e-10  # as precisely as S1
    for e in p_events(r):
        p = sc_.path.gamma(e.s)
        r_, elbow = rods(sc_.mechanism, p, e.theta)
        assert np.max(np.linalg.norm(elbow, axis=-1)) < 1e-6  # both elbows at the origin
        assert abs(cross(r_[0], r_[1])) < 1e-9  # the rods are collinear
        assert not e.near and e.relation == "A" and e.chains == (1, 2)
        assert e.measures["nu"] > sc.NEAR_TOL  # nu regular: not S1-S4
        # the singular direction: normal to the rods, and D_p phi kills it
        twist = np.asarray(e.direction)
        assert abs(twist @ p) < 1e-6 * np.linalg.norm(p)
        lin = sc.linearize(sc_.mechanism, sc_.path, e.q)
        assert np.linalg.norm(lin.d_pose @ twist) < 1e-8
        assert e.measures["along_path"] == pytest.approx(abs(twist @ d) / np.linalg.norm(twist))


def test_no_other_place_of_the_paper_curve_has_collinear_rods(paper):
    """Along every traced sample the rods' angle (own geometry) is bounded away from zero
    except beside the two P events."""
    sc_, r = paper
    q = r.curve.q
    rv, _ = rods(sc_.mechanism, sc_.path.gamma(q[:, 0]), q[:, 1:])
    sin = np.abs(cross(rv[:, 0], rv[:, 1])) / np.prod(np.linalg.norm(rv, axis=-1), axis=-1)
    arcs = np.array([e.arc for e in p_events(r)])
    far = np.min(np.abs(r.curve.arc[:, None] - arcs[None, :]), axis=1) > 0.8
    assert np.all(sin[far] > 1e-2)


def test_track_passes_both_platform_singularities():
    sc_ = load_scenario("five_bar_paper")
    tr = track(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings, *sc_.tolerances)
    start, d = np.asarray(sc_.path.gamma(0.0)), np.asarray(sc_.path.tangent(0.0))
    truth = line_circle(start, d, M)
    ps = [e for e in tr.events if e.point.kind == "P"]
    assert len(ps) == 2 and tr.status == "completed"
    assert np.max(np.abs(np.sort([e.q[0] for e in ps]) - truth)) < 1e-8  # |eta| ~ 1e-14 there
    doc = ps[0].to_dict()
    assert doc["kind"] == "P" and len(doc["direction"]) == 2 and 0 <= doc["along_path"] <= 1


def test_reparametrised_actuators_give_the_same_platform_singularities(paper):
    _, r = paper
    for name in ("five_bar_coupled.yaml", "five_bar_equations.yaml"):
        _, other = run(str(ROOT / "examples" / name))
        a, b = p_events(r), p_events(other)
        assert len(a) == len(b) == 2
        for x, y in zip(sorted(a, key=lambda e: e.s), sorted(b, key=lambda e: e.s), strict=True):
            assert abs(x.s - y.s) < 1e-10
            assert np.allclose(x.direction, y.direction, atol=1e-8)
            assert x.chains == y.chains


# --- a crossing, not a touch; S2 explains a P -------------------------------------------------


def test_five_bar_with_crossing_elbow_circles():
    """``a = 0.8 < l = 1``: the elbow circles cross at ``c = (0, -+0.6)``, where both elbows
    can meet; then the rods coincide and ``|p - c| = m``. Every P has parallel rods (own
    geometry), the P points lie at the roots of ``|gamma(s) - c| = m``, and every sign change
    of the rods' cross product between traced samples holds a P event."""
    mech, path = five_bar(a=0.8), line_from_angle([0.0, -1.5], 3 * np.pi / 4)
    q0 = np.concatenate([[0.0], mech.inverse(path.gamma(0.0), np.array([1, -1]))])
    r = classify(mech, path, q0, Settings(direction=0, max_arc=30))
    ps = p_events(r)
    meet = np.array([0.0, -0.6])  # |c -+ (0.8, 0)| = 1 = l
    truth = line_circle(np.asarray(path.gamma(0.0)) - meet, np.asarray(path.tangent(0.0)), M)
    assert np.max(np.abs(np.sort([e.s for e in ps]) - truth)) < 1e-10
    for e in ps:
        rv, elbow = rods(mech, path.gamma(e.s), e.theta)
        assert np.linalg.norm(elbow - meet, axis=-1).max() < 1e-6
        assert abs(cross(rv[0], rv[1])) / np.prod(np.linalg.norm(rv, axis=-1)) < 1e-9
    q = r.curve.q
    rv, _ = rods(mech, path.gamma(q[:, 0]), q[:, 1:])
    c = cross(rv[:, 0], rv[:, 1])
    for k in np.flatnonzero(c[:-1] * c[1:] < 0):
        lo, hi = sorted(r.curve.arc[k : k + 2])
        assert any(lo - 1e-9 <= e.arc <= hi + 1e-9 for e in ps)


def test_exact_s2_stays_s2_and_carries_the_platform_singularity():
    """A line tangent to the circle |p| = m through the point where both elbows meet: the
    path tangent is the singular direction, so j_s = 0 (S2). One row: S2, with a note."""
    mech = five_bar()
    pstar, theta = np.array([0.0, -M]), np.array([np.pi, 0.0])
    path = line_from_angle([-0.3, -M], 0.0)
    q0 = np.concatenate([[0.0], mech.inverse(path.gamma(0.0), mech.modes(pstar, theta))])
    r = classify(mech, path, q0, Settings(direction=0, max_arc=20))
    s2 = [e for e in r.events if e.kind == "S2"]
    assert len(s2) == 1 and not s2[0].near and abs(s2[0].s - 0.3) < 1e-8
    assert "D_p phi singular along the path" in s2[0].note
    assert not [e for e in r.events if e.kind == "P" and abs(e.s - 0.3) < 1e-3]


class _Ev:
    def __init__(self, where, kind, near, s_measure, note=""):
        values = {"s": s_measure, "along_path": 0.99}
        self.where, self.note = where, note
        self.point = sc.PointClass(kind, sc.RELATION[kind], near, 1e-3 if near else 0.0, (1, 2),
                                   values)  # fmt: skip


def _fold(events):
    import dataclasses

    evs = [dataclasses.make_dataclass("E", ["where", "point", ("note", str, "")])(
        e.where, e.point, e.note) for e in events]  # fmt: skip
    return locate.fold_platform(evs, [e.where for e in evs], 0.01, 0.1)


@pytest.mark.parametrize(
    ("s2_near", "p_near", "rows"),
    [
        (False, False, ["S2"]),
        (False, True, ["S2"]),
        (True, True, ["S2"]),
        (True, False, ["S2", "P"]),
    ],
)
def test_fold_rules(s2_near, p_near, rows):
    out = _fold([_Ev(1.0, "S2", s2_near, 0.0), _Ev(1.001, "P", p_near, 1e-3)])
    assert [e.point.kind for e in out] == rows
    if rows == ["S2"]:
        assert "D_p phi singular along the path" in out[0].note
    else:  # an exact P is never hidden behind a near-S2
        assert "beside a near-S2" in out[1].note


def test_a_platform_singularity_across_the_path_is_never_folded():
    out = _fold([_Ev(1.0, "S2", False, 0.0), _Ev(1.001, "P", False, 0.5)])
    assert [e.point.kind for e in out] == ["S2", "P"] and not out[0].note


# --- spatial and other mechanisms: an independent rank test --------------------------------


def fd_jacobian(mech, pose, theta, h=1e-6):
    """Central-difference ``D_pose eta``, shape ``(n, pose_size)``."""
    pose = np.asarray(pose, float)
    cols = []
    for k in range(len(pose)):
        e = np.zeros_like(pose)
        e[k] = h
        cols.append((mech.eta(pose + e, theta) - mech.eta(pose - e, theta)) / (2 * h))
    return np.stack(cols, axis=-1)


def fd_ratio(mech, path, q):
    D = fd_jacobian(mech, path.gamma(q[0]), q[1:])
    D = D / np.linalg.norm(D, axis=1, keepdims=True)
    sv = np.linalg.svd(D, compute_uv=False)
    return sv[-1] / sv[0], np.linalg.det(D)


def test_delta_platform_singularities_pass_an_independent_rank_test():
    sc_, r = run("delta_line")
    ps = p_events(r)
    assert len(ps) == 4 and all(not e.near for e in ps)
    arc = r.curve.arc
    for e in ps:
        ratio, _ = fd_ratio(sc_.mechanism, sc_.path, e.q)
        assert ratio < 1e-7
        # the nearest traced samples on either side: regular, and det D changes sign across
        k = int(np.searchsorted(arc, e.arc))
        (ra, da), (rb, db) = (fd_ratio(sc_.mechanism, sc_.path, r.curve.q[j]) for j in (k - 1, k))
        assert min(ra, rb) > 1e3 * ratio and da * db < 0


@pytest.mark.parametrize("name", ["hexa_paper", "stewart_arc", "rrr3_spline", "rpr3_turn"])
def test_no_exact_platform_singularity_where_the_rank_test_finds_none(name):
    """Along every traced sample the finite-difference D_pose eta keeps full rank and its
    determinant one sign, and the tool reports no exact P (near-P only, if any)."""
    sc_, r = run(name)
    ratios, dets = zip(*(fd_ratio(sc_.mechanism, sc_.path, q) for q in r.curve.q), strict=True)
    assert min(ratios) > 1e-4
    assert np.all(np.sign(dets) == np.sign(dets[0]))
    assert not [e for e in r.events if e.kind == "P" and not e.near]
    for e in p_events(r):  # a near-P: a located local minimum of p, above tol
        assert sc.TOL <= e.measure < sc.NEAR_TOL
        k = int(np.argmin(np.abs(r.curve.arc - e.arc)))
        assert e.measure <= r.curve.p[max(k - 1, 0) : k + 2].min() + 1e-12


# --- figures: P markers where |p| = m, a legend entry ---------------------------------------


def test_figures_mark_platform_singularities_with_a_legend_entry(tmp_path, paper):
    from sccli.core import workspace
    from sccli.report import style
    from sccli.report.figures_classify import events_for_map, plot_classify_path
    from sccli.report.map_plot import plot_map

    sc_, r = paper
    fig = plot_classify_path(sc_.mechanism, sc_.path, r, tmp_path / "c.png")
    ps = [m for m in fig.events if m["kind"] == "P"]
    assert len(ps) == 2 and all(abs(np.linalg.norm(m["xy"]) - M) < 1e-9 for m in ps)
    wmap = workspace.workspace_map(sc_.mechanism, resolution=60)
    marks = events_for_map(sc_.mechanism, sc_.path, r)
    drawn = plot_map(wmap, sc_.mechanism, tmp_path / "m.png", path=sc_.path, events=marks)
    assert len([e for e in drawn.events if e["kind"] == "P"]) == 2  # in their modes' panel
    kinds = [{"kind": k, "near": False, "chains": [1]} for k in ("S1", "P", "S1")]
    labels = [h.get_label() for h in style.kind_markers(kinds)]
    assert labels == ["S1 (number beside it: chain)", "P (platform singularity)"]
    assert style.kind_markers(kinds[1:2])[0].get_marker() == style.KIND_STYLE["P"][1]


def test_3rpr_platform_singularity_where_the_legs_are_concurrent():
    """A 3-RPR turned to 90 deg: the platform singularity is where the three leg lines (through
    ``B_k`` and ``P_k``) meet in one point ``C``, and the free twist is a rotation about ``C``."""
    sc_ = load_scenario("rpr3_turn", ["path.orientation.to=90deg"])
    mech, path = sc_.mechanism, sc_.path
    r = classify(mech, path, sc_.q0, Settings(**sc_.classify_options))
    ps = p_events(r)
    assert len(ps) == 1 and not ps[0].near
    e = ps[0]
    pose = np.asarray(path.gamma(e.s))
    pts, base = mech.points(pose), mech.legs.base
    d = pts - base
    normal = np.stack([-d[:, 1], d[:, 0]], axis=-1) / np.linalg.norm(d, axis=-1)[:, None]
    c = np.linalg.solve(normal[:2], np.einsum("ij,ij->i", normal[:2], base[:2]))
    assert abs(normal[2] @ (c - base[2])) < 1e-9  # the third line passes through C too
    vx, vy, omega = e.direction  # v = omega x (origin - C)
    assert np.allclose([vx, vy], omega * np.array([-(pose[1] - c[1]), pose[0] - c[0]]), atol=1e-7)
    tr = track(mech, path, sc_.q0, sc_.track_settings, *sc_.tolerances)
    passed = [x for x in tr.events if x.point.kind == "P"]
    assert len(passed) == 1 and abs(passed[0].q[0] - e.s) < 1e-8


def test_meanings_say_what_the_locked_motors_do(paper):
    from sccli.report.events import event_meaning

    exact = p_events(paper[1])[0]
    text = event_meaning(exact)
    assert "with the motors locked the platform can move along twist (" in text
    assert "holding torque unbounded unless the load is balanced" in text
    near = [e for e in run("hexa_paper")[1].events if e.kind == "P"]
    assert near and all(e.near for e in near)
    text = event_meaning(near[0])
    assert text.startswith("close to platform singularity (measure ")
    assert "held only weakly" in text and "grows like 1/measure" in text


def test_non_finite_d_p_phi_gives_nan_measures_not_an_exception(paper):
    import dataclasses

    sc_, _ = paper
    lin = sc.linearize(sc_.mechanism, sc_.path, np.array([sc_.q0, sc_.q0]))
    bad = lin.d_pose.copy()
    bad[1, 0, 0] = np.inf
    p, p_det = platform.platform_measures(dataclasses.replace(lin, d_pose=bad))
    assert np.isfinite(p[0]) and np.isfinite(p_det[0]) and np.isnan(p[1]) and np.isnan(p_det[1])


def test_scp_show_reports_a_platform_singularity_where_the_rods_are_collinear(paper):
    """At each P point of the paper's run (rods collinear: the test's own rod vectors have a
    zero cross product) ``scp show``'s report names P with the singular direction; at the
    start, where the rods are not collinear, it says D_p phi keeps full rank."""
    from sccli.core.point import describe_point

    sc_, result = paper
    for e in p_events(result):
        p = sc_.path.gamma(e.s)
        r, _ = rods(sc_.mechanism, p, e.theta)
        assert abs(cross(r[0], r[1])) <= 1e-9 * np.linalg.norm(r[0]) * np.linalg.norm(r[1])
        report = describe_point(sc_.mechanism, sc_.path, e.q).to_dict()
        assert report["platform"]["kind"] == "P" and not report["platform"]["near"]
        assert report["platform"]["measure"] == pytest.approx(report["p"]) and report["p"] < 1e-6
        twist = np.array(report["platform"]["direction"])
        # the locked platform can move across both (collinear) rods: twist . r_i = 0
        assert abs(twist @ r[0]) <= 1e-6 * np.linalg.norm(r[0])
    start = describe_point(sc_.mechanism, sc_.path, sc_.q0).to_dict()
    assert start["platform"] is None and "keeps full rank" in start["platform_reason"]
    r, _ = rods(sc_.mechanism, sc_.path.gamma(sc_.q0[0]), sc_.q0[1:])
    assert abs(cross(r[0], r[1])) > 0.1 * np.linalg.norm(r[0]) * np.linalg.norm(r[1])
