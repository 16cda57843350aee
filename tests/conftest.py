"""Shared fixtures: the paper's five-bar and helpers to build mechanisms and paths."""

from __future__ import annotations

import numpy as np
import pytest

from sccli.core.paths import line_from_angle
from sccli.mechanisms import Mechanism, PlanarRotaryRod, PointPlatform

A, L, M = 1.0, 1.0, 1.12  # paper section 6.1: a_i = l_i = 1 m, m_i = 1.12 m


def five_bar(a=A, arm=L, rod=M) -> Mechanism:
    legs = PlanarRotaryRod(np.array([[a, 0.0], [-a, 0.0]]), np.full(2, arm), np.full(2, rod))
    return Mechanism("five_bar", "", PointPlatform(2), legs, np.zeros((2, 2)))


@pytest.fixture
def paper_five_bar() -> Mechanism:
    return five_bar()


@pytest.fixture
def paper_line():
    return line_from_angle([0.0, -1.5], 3 * np.pi / 4)
