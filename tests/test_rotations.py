"""Rotation-vector helpers against scipy's Rotation and their own identities."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from sccli.core import rotations


def test_matrix_matches_scipy_including_tiny_angles():
    rng = np.random.default_rng(11)
    r = np.concatenate(
        [rng.normal(size=(50, 3)), 1e-6 * rng.normal(size=(10, 3)), np.zeros((1, 3))]
    )
    np.testing.assert_allclose(rotations.matrix(r), Rotation.from_rotvec(r).as_matrix(), atol=1e-14)
    np.testing.assert_allclose(rotations.rotvec(rotations.matrix(r[:50] / 2)), r[:50] / 2,
                               atol=1e-12)  # fmt: skip


def test_left_jacobian_maps_rotvec_rates_to_world_omega():
    rng = np.random.default_rng(12)
    h = 1e-6
    for _ in range(20):
        r, rdot = rng.normal(size=3), rng.normal(size=3)
        R = rotations.matrix(r)
        Rdot = (rotations.matrix(r + h * rdot) - rotations.matrix(r - h * rdot)) / (2 * h)
        W = Rdot @ R.T  # [omega]x in the world frame
        omega = np.array([W[2, 1], W[0, 2], W[1, 0]])
        np.testing.assert_allclose(rotations.left_jacobian(r) @ rdot, omega, atol=1e-8)
