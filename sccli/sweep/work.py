"""What one task of a sweep does: build a chunk of cases and run the batch core on them.

:func:`run_chunk` is the function shipped to Dask workers (by reference: the workers need
the same ``sccli`` installed). It builds every case of the chunk from the scenario with
:func:`sccli.spec.variants.load_variants` (the YAML parsed once per chunk), runs
:func:`sccli.batch.classify_many` or :func:`sccli.batch.track_many` on the valid ones and
returns one row per case (:mod:`sccli.sweep.rows`), in the chunk's order. A case is computed
the same way wherever it runs and whatever cases share its chunk, so the rows do not depend
on the engine, the chunking or the number of workers.

One thing would otherwise depend on the chunk: whether the batch core runs the compiled
kernels (:mod:`sccli.kernels`, the same results to about 1e-12, not bit for bit) is decided
per batch from its amount of work. A sweep decides once for all its cases
(:func:`kernel_mode`, from the whole sweep's work) and every chunk runs with that choice
(``SCCLI_KERNELS``), here and on every worker.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from sccli.sweep import rows

#: Batch functions by the sweep's ``run``.
BATCH = {"classify": "classify_many", "track": "track_many"}


@dataclass(frozen=True)
class ScenarioSource:
    """The scenario of a sweep as a worker can open it.

    Attributes
    ----------
    name : str
        A built-in scenario name, or the scenario file's path on the machine that started
        the sweep.
    text : str or None
        The file's text (None for a built-in scenario). A worker on another machine, where
        the path does not hold this text, reads a private copy with the same file name.
    """

    name: str
    text: str | None = None

    @classmethod
    def of(cls, name: str) -> ScenarioSource:
        path = Path(name)
        if path.is_file():
            return cls(str(path), path.read_text(encoding="utf-8"))
        return cls(name)

    def local(self) -> str:
        """A name or path that :func:`sccli.spec.variants.load_variants` can read here."""
        if self.text is None:
            return self.name
        path = Path(self.name)
        try:
            if path.read_text(encoding="utf-8") == self.text:
                return self.name
        except (OSError, UnicodeDecodeError):
            pass
        digest = hashlib.sha256(self.text.encode()).hexdigest()[:16]
        copy = Path(tempfile.gettempdir()) / f"sccli-sweep-{digest}" / path.name
        if not copy.is_file():
            copy.parent.mkdir(parents=True, exist_ok=True)
            tmp = copy.with_suffix(".part")
            tmp.write_text(self.text, encoding="utf-8")
            tmp.replace(copy)
        return str(copy)


@dataclass(frozen=True)
class Job:
    """What every chunk of one sweep shares.

    Attributes
    ----------
    source : ScenarioSource
    sets : tuple of str
        ``--set`` assignments applied to every case before its own.
    run : str
        ``classify`` or ``track``.
    names : tuple of str
        The row columns of the varied values.
    """

    source: ScenarioSource
    sets: tuple
    run: str
    names: tuple
    kernels: str = "numpy"


def kernel_mode(run: str, scenario, cases: int) -> str:
    """``numba`` when the whole sweep's work pays for the compiled kernels (or
    ``SCCLI_KERNELS=numba`` asks for them), else ``numpy``; ``scenario`` is one valid case."""
    from sccli.kernels.policy import pays

    if scenario is None:
        return "numpy"
    if run == "classify":
        from sccli.curve.classify import CLASSIFY_COST

        work = CLASSIFY_COST * scenario.mechanism.n
    else:
        from sccli.kernels.integrate import numpy_seconds

        work = numpy_seconds(scenario.mechanism, scenario.path, scenario.track_settings)
    return "numba" if pays(work * cases) else "numpy"


@contextmanager
def kernels(mode: str):
    """Run the block with ``SCCLI_KERNELS=mode`` (the batch core's choice pinned)."""
    from sccli.kernels.policy import ENV

    before = os.environ.get(ENV)
    os.environ[ENV] = mode
    try:
        yield
    finally:
        if before is None:
            os.environ.pop(ENV, None)
        else:
            os.environ[ENV] = before


def run_chunk(job: Job, cases: list, tick=None) -> list[dict]:
    """The rows of ``cases`` (a list of :class:`sccli.sweep.cases.Case`), in order;
    ``tick()`` (if given) is called after each case computed."""
    from sccli import batch
    from sccli.spec import SpecError
    from sccli.spec.variants import load_variants

    names = list(job.names)
    try:
        built = load_variants(job.source.local(), [c.sets for c in cases], job.sets)
    except SpecError as e:  # the scenario itself could not be read
        return [rows.invalid_row(c, str(e), job.run, names) for c in cases]
    pairs = list(zip(cases, built, strict=True))
    valid = [(c, b) for c, b in pairs if not isinstance(b, SpecError)]
    progress = None if tick is None else (lambda _done: tick())
    with kernels(job.kernels):
        outcomes = getattr(batch, BATCH[job.run])([b for _, b in valid], progress=progress)
    done = {c.index: rows.outcome_row(c, o, job.run, names)
            for (c, _), o in zip(valid, outcomes, strict=True)}  # fmt: skip
    return [
        done[c.index] if c.index in done else rows.invalid_row(c, str(b), job.run, names)
        for c, b in pairs
    ]
