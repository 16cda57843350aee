"""Finite-difference checks of every leg gradient and of j_s for every path type, on every
library mechanism, at random reachable configurations; inverse kinematics round trips."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from family_support import (
    HOMES,
    library_mechanism,
    make_path,
    names,
    path_specs,
    perturb,
    random_modes,
    random_poses,
)

from sccli.core import sc

REL = 1e-7


def test_every_library_mechanism_has_a_home_here():
    assert set(HOMES) == set(names())


@pytest.mark.parametrize("name", names())
def test_pose_and_actuator_gradients_match_central_differences(name):
    mech = library_mechanism(name)
    rng = np.random.default_rng(1)
    size = HOMES[name][1]
    for pose in random_poses(mech, rng, 8):
        theta = mech.inverse(pose, random_modes(mech, rng))
        theta = theta + 0.01 * rng.normal(size=mech.n)  # off the manifold too
        _, d_pose, d_theta = mech.linearize(pose, theta)
        h = 1e-6 * size
        fd = np.empty_like(d_pose)
        for j in range(mech.platform.dof):
            e = np.zeros(mech.platform.dof)
            e[j] = 1.0
            plus = mech.eta(perturb(mech.platform, pose, e, h), theta)
            minus = mech.eta(perturb(mech.platform, pose, e, -h), theta)
            fd[:, j] = (plus - minus) / (2 * h)
        err = np.linalg.norm(fd - d_pose, axis=1) / np.linalg.norm(d_pose, axis=1)
        assert err.max() < REL, (name, err)
        ht = 1e-6 * (np.abs(theta) if mech.kind == "prismatic" else np.ones(mech.n))
        fd_t = np.array(
            [
                (
                    mech.eta(pose, theta + ht[i] * np.eye(mech.n)[i])[i]
                    - mech.eta(pose, theta - ht[i] * np.eye(mech.n)[i])[i]
                )
                / (2 * ht[i])
                for i in range(mech.n)
            ]
        )
        assert np.all(np.abs(fd_t - d_theta) <= REL * np.abs(d_theta)), (name, fd_t, d_theta)
        # the mechanism's J_theta is diagonal: other actuators do not move eta_i
        off = mech.eta(pose, theta + 0.3 * (1 - np.eye(mech.n))[0]) - mech.eta(pose, theta)
        assert abs(off[0]) < 1e-15


@pytest.mark.parametrize("name", names())
def test_j_s_matches_central_differences_for_every_path_type(name):
    mech = library_mechanism(name)
    rng = np.random.default_rng(2)
    size = HOMES[name][1]
    checked = set()
    for pose in random_poses(mech, rng, 3):
        for kind, spec in path_specs(mech, pose, rng).items():
            path = make_path(spec, mech)
            lo, hi = path.s_range
            s = float(np.clip(0.02 * size * rng.uniform(-1, 1), lo + 1e-3, hi - 1e-3))
            if not np.all(mech.reach_gap(path.gamma(s)) < 0):
                continue
            theta = mech.inverse(path.gamma(s), random_modes(mech, rng))
            j_s = sc.linearize(mech, path, np.concatenate([[s], theta])).j_s
            h = 1e-6 * size
            fd = (mech.eta(path.gamma(s + h), theta) - mech.eta(path.gamma(s - h), theta)) / (2 * h)
            scale = np.linalg.norm(mech.linearize(path.gamma(s), theta)[1], axis=1)
            speed = np.linalg.norm(path.tangent(s) * mech.twist_weights)
            assert np.all(np.abs(fd - j_s) <= REL * scale * speed), (name, kind, fd, j_s)
            checked.add(kind)
    expected = {"line", "arc", "spline"}
    if mech.platform.orientation_size:
        expected |= {"line+axis", "line+rotvec", "line+rate", "arc+axis"}
    assert checked == expected


@pytest.mark.parametrize("name", names())
def test_inverse_kinematics_round_trip_in_every_working_mode(name):
    mech = library_mechanism(name)
    rng = np.random.default_rng(3)
    poses = random_poses(mech, rng, 20)
    modes = np.array(list(itertools.product((1, -1), repeat=mech.n)))  # (2^n, n)
    theta = mech.inverse(poses[:, None, :], modes[None])  # (20, 2^n, n)
    eta = mech.eta(poses[:, None, :], theta)
    assert np.abs(eta).max() < 1e-12
    assert np.array_equal(mech.modes(poses[:, None, :], theta), np.broadcast_to(modes, theta.shape))


@pytest.mark.parametrize("name", names())
def test_segments_join_base_elbow_and_attachment_point(name):
    mech = library_mechanism(name)
    rng = np.random.default_rng(4)
    pose = random_poses(mech, rng, 1)[0]
    theta = mech.inverse(pose, np.ones(mech.n))
    seg = mech.segments(pose, theta)
    assert np.allclose(seg[:, -1], mech.points(pose))
    last = np.linalg.norm(seg[:, -1] - seg[:, -2], axis=1)
    if mech.kind == "prismatic":
        assert np.allclose(last, theta)  # leg length = actuator coordinate
    else:
        assert np.allclose(last, mech.legs.rod)
        assert np.allclose(np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1), mech.legs.arm)
