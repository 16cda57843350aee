"""When the compiled kernels pay for themselves (measured break-even, see the benchmarks)."""

from __future__ import annotations

import importlib.util
import os
import sys
from functools import cache
from pathlib import Path

#: Environment variable that forces the choice: ``numpy``, ``numba`` or ``auto``.
ENV = "SCCLI_KERNELS"
#: The numpy seconds above which a process with a warm cache wins by loading numba. Loading
#: costs about 0.9 s (0.4 s import, 0.5 s first cached call, on a quiet 2-core machine).
#: Whole ``scp track five_bar_paper --duration D`` processes, numpy against numba, one run
#: each (15:22 UTC, 2 cores, load 3.4): D = 14 s: 2.5 / 4.0 s; 40 s: 5.0 / 4.2 s; 80 s:
#: 8.7 / 4.9 s. The break-even is a five-bar run of about 30 s (60,000 chain-steps), i.e.
#: 0.9 s of estimated numpy RK4 time; the paper's one-shot 14 s run stays on numpy.
LOAD_COST = 0.9
#: The same with an empty cache: compiling every kernel once (classify's stepper and location
#: loops 47 s, track's 8 s: a quiet 2-core machine, 19:48 UTC 2026-12-16); later processes
#: load the cache.
COMPILE_COST = 55.0
#: The modules of :mod:`sccli.kernels.compiled` whose functions numba caches for the
#: kernels' choice (the CSV formatter, ``text``, is judged on its own by
#: :mod:`sccli.report.trajectory`: a run that writes npz never compiles it).
COMPILED_MODULES = (
    "field", "correct", "linalg", "linear", "measure", "locate", "trace", "samples",
)  # fmt: skip
#: Once numba is loaded in the process, work above this (s) runs compiled (call overhead).
LOADED_COST = 1e-3


@cache
def available() -> bool:
    """numba can be imported (without importing it)."""
    return importlib.util.find_spec("numba") is not None


def choice() -> str:
    value = os.environ.get(ENV, "auto").strip().lower()
    return value if value in ("numpy", "numba", "auto") else "auto"


def cached(modules: tuple[str, ...] = COMPILED_MODULES) -> bool:
    """The compiled functions of ``modules`` are in numba's on-disk cache (no compile on
    first call): next to the source, or under ``NUMBA_CACHE_DIR`` when that is set. Unsure
    means no (the policy then assumes the compile cost, which only makes it keep numpy
    longer)."""
    version = f"py{sys.version_info.major}{sys.version_info.minor}"
    indexes = [f"{module}.*.{version}.nbi" for module in modules]
    custom = os.environ.get("NUMBA_CACHE_DIR")
    if custom:
        return all(any(Path(custom).glob(f"**/{index}")) for index in indexes)
    folder = Path(__file__).resolve().parent / "compiled" / "__pycache__"
    return all(any(folder.glob(index)) for index in indexes)


def use_compiled(numpy_seconds: float) -> bool:
    """Use the compiled path for work the numpy path would do in ``numpy_seconds``."""
    if choice() == "auto" and available() and loaded():
        return numpy_seconds > LOADED_COST
    return pays(numpy_seconds)


def pays(numpy_seconds: float) -> bool:
    """Whether loading numba pays for ``numpy_seconds`` of work in a fresh process: the
    choice of :func:`use_compiled` without regard to what this process has loaded, so that
    every process of one job (a sweep's workers, a resumed run) makes the same choice."""
    mode = choice()
    if mode == "numpy" or not available():
        return False
    if mode == "numba":
        return True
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
