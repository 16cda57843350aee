"""The generic path (any mechanism via Mechanism.linearize, full D_theta) gives the same run."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from sccli.mechanisms import Mechanism
from sccli.motion.track import track
from sccli.spec import load_scenario


@dataclass(frozen=True)
class FullFiveBar(Mechanism):
    """The same five-bar reporting D_theta phi as a full matrix (as a non-diagonal model does)."""

    diagonal = False

    def linearize(self, pose, theta):
        phi, d_pose, d = super().linearize(pose, theta)
        return phi, d_pose, d[..., :, None] * np.eye(d.shape[-1])


def test_fast_generic_and_full_paths_agree():
    s = load_scenario("five_bar_paper", ["run.duration=4"])
    run = s.track_settings
    fast = track(s.mechanism, s.path, s.q0, run)
    generic = track(s.mechanism, s.path, s.q0, run, fast=False)
    full_mech = FullFiveBar(**{k: getattr(s.mechanism, k) for k in Mechanism.__dataclass_fields__})
    full = track(full_mech, s.path, s.q0, run)
    assert np.abs(generic.q - fast.q).max() < 1e-12
    assert np.abs(full.q - fast.q).max() < 1e-10
    assert [e.point.kind for e in full.events] == [e.point.kind for e in fast.events]
    for a, b in zip(full.events, fast.events, strict=True):
        assert abs(a.t - b.t) < 1e-8 and a.point.chains == b.point.chains


def test_normalized_b_is_the_speed_along_the_curve():
    s = load_scenario("five_bar_paper", ["run.duration=4", "run.normalize=true", "run.b=0.7"])
    r = track(s.mechanism, s.path, s.q0, s.track_settings)
    on = r.t > 3.0  # once on the curve the feedback term vanishes: |qdot| = |b|
    np.testing.assert_allclose(np.linalg.norm(r.qdot[on], axis=1), 0.7, rtol=1e-8)


def test_gain_per_chain_sets_each_chains_decay():
    s = load_scenario("five_bar_paper", ["run.duration=0.5", "run.gain=[4, 16]"])
    run = s.track_settings
    r = track(s.mechanism, s.path, s.q0, replace(run, transient=0.0))
    # on a nonsingular J, eq. 19 gives edot = J qdot = -Lambda e: eta_i = eta_i(0) exp(-g_i t)
    k = int(np.searchsorted(r.t, 0.2))
    np.testing.assert_allclose(r.eta[k], -0.0022 * np.exp(-np.array([4.0, 16.0]) * r.t[k]),
                               rtol=1e-6)  # fmt: skip
