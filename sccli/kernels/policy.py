"""When the compiled kernels pay for themselves (measured break-even, see the benchmarks)."""

from __future__ import annotations

import importlib.util
import os
import sys
from functools import cache
from pathlib import Path

#: Environment variable that forces the choice: ``numpy``, ``numba`` or ``auto``.
ENV = "SCCLI_KERNELS"
#: Seconds a process pays to import numba and load cached machine code (measured, warm).
LOAD_COST = 0.5
#: Seconds the first-ever compile of the track kernels costs (measured, cold cache).
COMPILE_COST = 8.0
#: Once numba is loaded in the process, work above this (s) runs compiled (call overhead).
LOADED_COST = 1e-3


@cache
def available() -> bool:
    """numba can be imported (without importing it)."""
    return importlib.util.find_spec("numba") is not None


def choice() -> str:
    value = os.environ.get(ENV, "auto").strip().lower()
    return value if value in ("numpy", "numba", "auto") else "auto"


def cached() -> bool:
    """The compiled functions are in numba's on-disk cache (no compile on first call): next to
    the source, or under ``NUMBA_CACHE_DIR`` when that is set. Unsure means no (the policy
    then assumes the compile cost, which only makes it keep numpy longer)."""
    custom = os.environ.get("NUMBA_CACHE_DIR")
    if custom:
        return any(Path(custom).glob("**/compiled.*.nbi"))
    folder = Path(__file__).resolve().parent / "__pycache__"
    return any(folder.glob("compiled.*.nbi"))


def use_compiled(numpy_seconds: float) -> bool:
    """Use the compiled path for work the numpy path would do in ``numpy_seconds``."""
    mode = choice()
    if mode == "numpy" or not available():
        return False
    if mode == "numba":
        return True
    if loaded():
        return numpy_seconds > LOADED_COST
    return numpy_seconds > (LOAD_COST if cached() else COMPILE_COST)


def loaded() -> bool:
    """The compiled kernels are already imported in this process (numba's cost is paid)."""
    return "sccli.kernels.compiled" in sys.modules


def warm(numpy_seconds: float) -> bool:
    """Load the compiled kernels now if work of ``numpy_seconds`` in all (a batch of cases
    each too short to pay for them alone) pays for them; True when they are loaded."""
    if use_compiled(numpy_seconds):
        import sccli.kernels.compiled  # noqa: F401

        return True
    return False
