"""Pose paths: the tangent is the twist per unit s (world-frame omega), checked against
finite differences of gamma; interpolation and parameter identities."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from sccli.core import paths, rotations


def _vee(W):
    return np.array([W[2, 1], W[0, 2], W[1, 0]])


def fd_twist(path, s, k, orient, h=1e-6):
    """Central-difference twist of a path at s: position rate and world angular rate."""
    a, b = path.gamma(s - h), path.gamma(s + h)
    v = (b[:k] - a[:k]) / (2 * h)
    if orient == 0:
        return v
    if orient == 1:
        return np.concatenate([v, [(b[k] - a[k]) / (2 * h)]])
    Ra = Rotation.from_rotvec(a[k:]).as_matrix()
    Rb = Rotation.from_rotvec(b[k:]).as_matrix()
    R = Rotation.from_rotvec(path.gamma(s)[k:]).as_matrix()
    return np.concatenate([v, _vee((Rb - Ra) / (2 * h) @ R.T)])


def _paths(rng):
    """(path, position size, orientation size) for every path type on every layout."""
    out = []
    for k, o in ((2, 0), (3, 0), (2, 1), (3, 3)):
        start = rng.normal(size=k)
        r0 = 0.7 * rng.normal(size=o)
        d = rng.normal(size=k)
        d /= np.linalg.norm(d)
        orients = [paths.ConstantOrientation(r0)]
        if o:
            orients.append(paths.AxisTurn(r0, rng.normal(size=o)))
        if o == 3:
            orients.append(paths.RotvecLinear(r0, rng.normal(size=3)))
        axis = None if k == 2 else rng.normal(size=3) / np.sqrt(3)
        if axis is not None:
            axis /= np.linalg.norm(axis)
        for orient in orients:
            out.append((paths.pose_line(start, d, orient), k, o))
            out.append((paths.arc(start + rng.normal(size=k), start, orient, axis), k, o))
        knots = np.cumsum(rng.uniform(0.2, 1.0, 5)) - 0.2
        pts = rng.normal(size=(5, k))
        values = 0.8 * rng.normal(size=(5, o))
        out.append((paths.spline(knots, pts, values), k, o))
    return out


def test_every_path_tangent_is_its_twist_per_unit_s():
    rng = np.random.default_rng(5)
    for path, k, o in _paths(rng):
        lo, hi = path.s_range
        for s in rng.uniform(max(lo, -2), min(hi, 2), 5):
            fd = fd_twist(path, s, k, o)
            assert np.allclose(path.tangent(s), fd, rtol=1e-7, atol=1e-7), path.describe()


def test_paths_accept_a_batch_of_s():
    rng = np.random.default_rng(6)
    for path, _, _ in _paths(rng):
        lo, hi = path.s_range
        s = np.linspace(max(lo, -1), min(hi, 1), 7).reshape(7, 1)
        g, t = path.gamma(s), path.tangent(s)
        assert g.shape[:2] == (7, 1) and t.shape[:2] == (7, 1)
        for i in range(7):
            assert np.allclose(g[i, 0], path.gamma(s[i, 0]))
            assert np.allclose(t[i, 0], path.tangent(s[i, 0]))


def test_line_and_arc_parameter_is_arc_length():
    rng = np.random.default_rng(7)
    for path, k, _ in _paths(rng):
        if path.kind == "spline":
            continue
        s = rng.uniform(-3, 3, 20)
        assert np.allclose(np.linalg.norm(path.tangent(s)[:, :k], axis=1), 1.0)
        if path.kind == "arc":
            rho = path.position.radius
            assert np.allclose(path.gamma(2 * np.pi * rho)[:k], path.gamma(0.0)[:k])
            center = path.position.center
            d = path.gamma(s)[:, :k] - center
            if k == 3:
                d = d - np.outer(d @ path.position.axis, path.position.axis)
            assert np.allclose(np.linalg.norm(d, axis=1), rho)


def test_spline_passes_through_its_waypoints():
    rng = np.random.default_rng(8)
    for k, o in ((2, 0), (3, 0), (2, 1), (3, 3)):
        knots = np.array([0.0, 0.4, 1.1, 1.5])
        pts, values = rng.normal(size=(4, k)), 0.8 * rng.normal(size=(4, o))
        path = paths.spline(knots, pts, values)
        g = path.gamma(knots)
        assert np.allclose(g[:, :k], pts)
        if o == 1:
            assert np.allclose(g[:, k], values[:, 0])
        if o == 3:
            same = Rotation.from_rotvec(g[:, k:]).inv() * Rotation.from_rotvec(values)
            assert np.allclose(same.magnitude(), 0.0, atol=1e-12)
        assert path.s_range == (0.0, 1.5)


@pytest.mark.parametrize("how", ["axis", "rotvec"])
def test_orientation_reaches_its_target(how):
    r0, r1, at = np.array([0.2, -0.4, 0.9]), np.array([-0.5, 0.3, 0.1]), 0.7
    if how == "axis":
        turn = rotations.rotvec(rotations.matrix(r1) @ rotations.matrix(r0).T)
        orient = paths.AxisTurn(r0, turn / at)
    else:
        orient = paths.RotvecLinear(r0, (r1 - r0) / at)
    path = paths.pose_line(np.zeros(3), np.array([1.0, 0, 0]), orient)
    end = Rotation.from_rotvec(path.gamma(at)[3:])
    assert (end.inv() * Rotation.from_rotvec(r1)).magnitude() < 1e-12
    if how == "axis":  # a fixed axis: omega is constant along the path
        assert np.allclose(path.tangent(0.0), path.tangent(at))


vec = st.lists(st.floats(-3, 3), min_size=3, max_size=3).map(np.array)


@settings(max_examples=60, deadline=None)
@given(vec, vec)
def test_left_jacobian_maps_rotation_vector_rates_to_world_omega(r, rdot):
    h = 1e-6
    Ra, Rb = rotations.matrix(r - h * rdot), rotations.matrix(r + h * rdot)
    omega = _vee((Rb - Ra) / (2 * h) @ rotations.matrix(r).T)
    assert np.allclose(rotations.left_jacobian(r) @ rdot, omega, atol=1e-6)


@settings(max_examples=60, deadline=None)
@given(vec)
def test_rotation_vector_round_trip_and_hat(r):
    R = rotations.matrix(r)
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.allclose(rotations.matrix(rotations.rotvec(R)), R, atol=1e-12)
    v = np.array([0.3, -1.2, 0.5])
    assert np.allclose(rotations.hat(r) @ v, np.cross(r, v))
