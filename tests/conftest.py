"""Shared fixtures: the paper's five-bar and helpers to build mechanisms and paths.

Property tests (hypothesis) are derandomised, so a CI run passes or fails the same way every
time; ``HYPOTHESIS_PROFILE=explore pytest`` draws fresh examples (and reports any it finds
as a reproducible failing example to add as a plain test).
"""

# ruff: noqa: E402 (process_defaults runs before numpy is first imported)
from __future__ import annotations

import os

from sccli.cli import process_defaults

# One OpenBLAS thread, as a `scp` process runs: with its worker threads, OpenBLAS's small
# solves can round differently when the cores are busy (the last bits of a classify moved
# with another process running), and the tests compare compiled and numpy paths bit for bit.
# Set before numpy is first imported (the pool is made as numpy loads).
process_defaults()

import numpy as np
import pytest
from hypothesis import settings

from sccli.core.paths import line_from_angle
from sccli.mechanisms import Mechanism, PlanarRotaryRod, PointPlatform

settings.register_profile("ci", derandomize=True, database=None)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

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
