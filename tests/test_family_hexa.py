"""The hexa_paper geometry and path: provenance, the collinearity condition of S1, and the
singularities met along the path (paper section 6.2, Fig. 7)."""

from __future__ import annotations

import itertools

import numpy as np
from scipy.optimize import brentq
from scipy.spatial.transform import Rotation

from sccli.core import sc
from sccli.spec import load_scenario

# The HEXA-type geometry of docs/mechanisms.md, typed in here; chain numbering as in
# mechanisms.yaml.
BASE_R, PLAT_R, ARM, ROD = 0.364, 0.073, 0.24, 0.56
BASE_DEG = [322, 338, 82, 98, 202, 218]
PLAT_DEG = [308, 352, 68, 112, 188, 232]
START = np.array([0.0, 0.0, -0.704])
YAW = 0.128


def _geometry():
    b = np.radians(BASE_DEG)
    p = np.radians(PLAT_DEG)
    radial = np.stack([np.cos(b), np.sin(b), np.zeros(6)], axis=1)
    tangent = np.stack([-np.sin(b), np.cos(b), np.zeros(6)], axis=1)
    attach = PLAT_R * np.stack([np.cos(p), np.sin(p), np.zeros(6)], axis=1)
    return BASE_R * radial, radial, tangent, attach


def test_library_entry_matches_design_section_4():
    scen = load_scenario("hexa_paper")
    mech = scen.mechanism
    base, radial, tangent, attach = _geometry()
    assert np.allclose(mech.legs.base, base, atol=1e-12)
    assert np.allclose(mech.legs.axis, tangent, atol=1e-12)  # horizontal, tangent
    assert np.allclose(mech.legs.zero, radial, atol=1e-12)  # arm in the radial plane
    assert np.allclose(mech.attach, attach, atol=1e-12)
    assert np.allclose(mech.legs.arm, ARM) and np.allclose(mech.legs.rod, ROD)
    assert np.allclose(scen.path.gamma(0.3), [0.3, 0, -0.704, 0, 0, YAW])
    assert np.allclose(scen.path.tangent(0.3), [1, 0, 0, 0, 0, 0])


def _chain_loop(i, theta):
    """Independently: for actuator angles theta of chain i, the two path parameters s at
    which the rod closes (|P(s) - elbow| = m along x), the arm and the rod vectors."""
    base, radial, tangent, attach = _geometry()
    down = np.array([0.0, 0.0, -1.0])
    arm = ARM * (np.cos(theta)[:, None] * radial[i] + np.sin(theta)[:, None] * down)
    elbow = base[i] + arm
    d = START + Rotation.from_rotvec([0, 0, YAW]).apply(attach[i]) - elbow  # P(0) - elbow
    disc = d[:, 0] ** 2 - (np.sum(d**2, axis=1) - ROD**2)
    ok = disc >= 0
    out = []
    for sign in (1, -1):
        s = -d[:, 0] + sign * np.sqrt(np.where(ok, disc, 0.0))
        rod = d + s[:, None] * np.array([1.0, 0, 0])
        out.append((s, arm, rod, ok))
    return out


def _collinearity(i, arm, rod):
    """Sine of the angle between the arm and the rod seen along the actuator axis."""
    u = _geometry()[2][i]
    proj = rod - (rod @ u)[:, None] * u
    cross = np.cross(arm, proj) @ u
    return cross / (np.linalg.norm(arm, axis=1) * np.linalg.norm(proj, axis=1))


def _model_d_ii(mech, path, i, branch, theta):
    """The model's d_ii (normalised by l m) on the test's loop branch of chain i."""
    s, _, _, ok = _chain_loop(i, theta)[branch]
    q = np.full((len(theta), 7), 1.5)
    q[:, 0], q[:, i + 1] = s, theta
    lin = sc.linearize(mech, path, q)
    assert np.abs(lin.eta[ok, i]).max() < 1e-12  # the test's loop lies on eta_i = 0
    return np.where(ok, lin.d_theta[:, i] / (ARM * ROD), np.nan)


def test_d_ii_vanishes_exactly_where_arm_and_rod_are_collinear_along_the_axis():
    scen = load_scenario("hexa_paper")
    mech, path = scen.mechanism, scen.path
    grid = np.linspace(0, 2 * np.pi, 4001)
    roots = 0
    for i, branch in itertools.product(range(6), (0, 1)):
        _, arm, rod, ok = _chain_loop(i, grid)[branch]
        model = _model_d_ii(mech, path, i, branch, grid)
        geom = np.where(ok, _collinearity(i, arm, rod), np.nan)
        # the same zero set on the grid: d_ii and the collinearity change sign together
        valid = ok[:-1] & ok[1:]
        flips_model = valid & (np.sign(model[:-1]) != np.sign(model[1:]))
        flips_geom = valid & (np.sign(geom[:-1]) != np.sign(geom[1:]))
        assert np.array_equal(flips_model, flips_geom)
        for k in np.flatnonzero(flips_model):

            def f(t, i=i, branch=branch):
                return _model_d_ii(mech, path, i, branch, np.array([t]))[0]

            t0 = brentq(f, grid[k], grid[k + 1], xtol=1e-15)
            _, a, r, _ = _chain_loop(i, np.array([t0]))[branch]
            assert abs(_collinearity(i, a, r)[0]) < 1e-9
            roots += 1
    assert roots >= 12  # each chain's loop has (at least) one s-maximum and one s-minimum


def _fold(mech, path, i, lo, hi):
    return brentq(lambda s: mech.reach_gap(path.gamma(s))[i], lo, hi, xtol=1e-14)


def test_path_meets_only_s1_first_chain_6_at_max_s_then_chain_2():
    scen = load_scenario("hexa_paper")
    mech, path = scen.mechanism, scen.path
    modes = mech.modes(path.gamma(0.0), scen.q0[1:])
    assert np.all(modes == 1)
    lin0 = sc.linearize(mech, path, scen.q0)
    assert lin0.nu()[0] > 0  # b > 0 moves s up first
    upper = np.array([_fold(mech, path, i, 0.0, 1.0) for i in range(6)])
    lower = np.array([_fold(mech, path, i, -1.0, 0.0) for i in range(6)])
    k_max, k_min = int(np.argmin(upper)), int(np.argmax(lower))
    assert (k_max + 1, k_min + 1) == (6, 2)  # the paper's Fig. 7 order
    s_max, s_min = upper[k_max], lower[k_min]
    # the traced closed curve: four branches, chains 6 and 2 flip at the folds
    s = np.linspace(s_min, s_max, 4001)[1:-1]
    for f6, f2 in itertools.product((1, -1), repeat=2):
        m = modes.copy()
        m[k_max] *= f6
        m[k_min] *= f2
        q = np.concatenate([s[:, None], mech.inverse(path.gamma(s), m)], axis=1)
        meas = sc.measures(sc.linearize(mech, path, q))
        assert meas.s.min() > sc.NEAR_TOL  # no S2, not even near
        # away from the two folds no chain comes near a singular J_theta
        inner = (s > s_min + 0.01) & (s < s_max - 0.01)
        assert meas.theta[inner].min() > 0.05
    for k, s_fold in ((k_max, s_max), (k_min, s_min)):
        theta = mech.inverse(path.gamma(s_fold), modes)
        pc = sc.classify_point(sc.linearize(mech, path, np.concatenate([[s_fold], theta])))
        assert pc.kind == "S1" and pc.relation == "A" and pc.chains == (k + 1,)
