"""The float kernel for spatial rotary legs against the numpy model (sc.linearize)."""

from __future__ import annotations

import numpy as np
import pytest

from sccli.core import sc
from sccli.motion.kernels import point_kernel
from sccli.spec import load_scenario


@pytest.mark.parametrize("name", ["hexa_paper", "delta_line"])
def test_spatial_kernel_matches_linearize(name):
    scen = load_scenario(name)
    kernel = point_kernel(scen.mechanism, scen.path)
    assert kernel.__qualname__.startswith("spatial_rotary_rod_translating")
    rng = np.random.default_rng(7)
    for _ in range(50):
        q = scen.q0 + rng.normal(scale=[0.05] + [0.3] * scen.mechanism.n)
        lin = sc.linearize(scen.mechanism, scen.path, q)
        eta, js, d = kernel(q[0], q[1:].tolist())
        np.testing.assert_allclose(eta, lin.eta, rtol=0, atol=1e-12)
        np.testing.assert_allclose(js, lin.j_s, rtol=0, atol=1e-12)
        np.testing.assert_allclose(d, lin.d_theta, rtol=0, atol=1e-12)


def test_turning_platform_falls_back_to_the_generic_kernel():
    scen = load_scenario("hexa_paper", ["path.orientation={axis: [0, 0, 1], rate: 0.5}"])
    kernel = point_kernel(scen.mechanism, scen.path)
    assert kernel.__qualname__.startswith("generic_kernel")
