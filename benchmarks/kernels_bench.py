"""Issue 12, compiled kernels and batch core: the compute rows of the targets table.

Every figure is a median of several warm runs; "before" is the numpy / plain-float path
(``SCCLI_KERNELS=numpy``, what every run used before the kernels), "after" the compiled path,
both measured in this run, so their ratio is the honest comparison on a noisy shared machine.

    python benchmarks/kernels_bench.py            # the table (batch row on 1,000 lines)
    python benchmarks/kernels_bench.py --full     # batch row on all 10,000 lines (minutes)
    python benchmarks/kernels_bench.py --break-even   # one-shot processes, cold compile

``rows()`` returns the rows as dicts ``what, now, target, measured`` for the benchmark runner.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sccli.cli import process_defaults  # noqa: E402

process_defaults()  # one OpenBLAS thread, as a `scp` process runs (before numpy loads)

from timing import median_time  # noqa: E402

from sccli.batch import classify_many  # noqa: E402
from sccli.curve.classify import Settings, classify  # noqa: E402
from sccli.motion.track import track  # noqa: E402
from sccli.spec import load_scenario  # noqa: E402
from sccli.spec.variants import load_variants  # noqa: E402

#: The batch: path angles x start points of the paper's five-bar line.
ANGLES = [f"path.angle={100 + 0.7 * i:.2f}deg" for i in range(100)]
STARTS = [f"path.start=[{-0.2 + 0.004 * j:.3f}, -1.5]" for j in range(100)]


@contextmanager
def kernels(mode: str):
    old = os.environ.get("SCCLI_KERNELS")
    os.environ["SCCLI_KERNELS"] = mode
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("SCCLI_KERNELS")
        else:
            os.environ["SCCLI_KERNELS"] = old


def _ms(x: float) -> str:
    return f"{x * 1e3:.1f} ms" if x < 1 else f"{x:.2f} s"


def _text(before, after):
    return f"{_ms(after)} (numpy path {_ms(before)} in this run: {before / after:.0f}x)"


def track_row(name, sets, what, now, target, runs=(3, 5)):
    s = load_scenario(name, sets)

    def run():
        return track(s.mechanism, s.path, s.q0, s.track_settings, *s.tolerances)

    with kernels("numpy"):
        before = median_time(run, runs[0])[0] if runs[0] else _once(run)
    with kernels("numba"):
        after = median_time(run, runs[1])[0]
    return {"what": what, "now": now, "target": target, "measured": _text(before, after)}


def _once(fn) -> float:
    """Seconds of one call (for the long numpy runs: no warm-up, one run)."""
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def classify_row(runs=(3, 5)):
    out = []
    for name in ("five_bar_paper", "hexa_paper"):
        s = load_scenario(name)
        st = Settings(**s.classify_options)
        with kernels("numpy"):
            before = median_time(
                lambda s=s, st=st: classify(s.mechanism, s.path, s.q0, st, compiled=False), runs[0]
            )[0]
        with kernels("numba"):
            after = median_time(
                lambda s=s, st=st: classify(s.mechanism, s.path, s.q0, st, compiled=True), runs[1]
            )[0]
        out.append(_text(before, after))
    return {
        "what": "classify compute, five_bar_paper / hexa_paper (warm)",
        "now": "20 / 215 ms",
        "target": "<= 3 / 20 ms",
        "measured": " / ".join(out),
    }


def batch_row(lines: int = 1000, numpy_lines: int = 100):
    """Batch classify of ``lines`` five-bar lines (angles x starts), one process, one core."""
    variations = [[a, s] for a in ANGLES for s in STARTS]
    step = max(1, len(variations) // lines)
    chosen = variations[::step][:lines]
    t0 = time.perf_counter()
    cases = load_variants("five_bar_paper", chosen)
    t_load = time.perf_counter() - t0
    good = [c for c in cases if not isinstance(c, Exception)]
    with kernels("numba"):
        classify_many(good[:10])  # numba loaded and warm, as in any long batch
        t0 = time.perf_counter()
        outcomes = classify_many(good)
        t_fast = time.perf_counter() - t0
    with kernels("numpy"):
        t0 = time.perf_counter()
        classify_many(good[:numpy_lines])
        t_slow = (time.perf_counter() - t0) / numpy_lines * len(good)
    scale = 10000 / len(chosen)
    failed = sum(o.exit_code != 0 for o in outcomes)
    note = "" if len(chosen) == 10000 else f", x{scale:g} from {len(chosen)} lines"
    return {
        "what": "batch classify, 10,000 five-bar lines (angles x starts), one process, one core",
        "now": "~276 s (API loop)",
        "target": "<= 20 s",
        "measured": (
            f"{(t_fast + t_load) * scale:.0f} s{note} (classify_many {t_fast * scale:.0f} s +"
            f" load_variants {t_load * scale:.0f} s; numpy path {t_slow * scale:.0f} s from"
            f" {numpy_lines} lines; {len(cases) - len(good)} invalid, {failed} exit 3)"
        ),
    }


def rows(full: bool = False, quick: bool = False) -> list[dict]:
    """The compute rows of issue 12's table (before/after in this run).

    ``full``: the batch row on all 10,000 lines (else 1,000, scaled); ``quick`` (a smoke test of
    the runner): fewer runs, the long runs ten times shorter, the batch on 100 lines.
    """
    runs = (1, 1) if quick else (3, 5)
    short = 10 if quick else 1
    lines = 100 if quick else 10000 if full else 1000
    return [
        track_row("five_bar_paper", [], "track compute, five-bar 14 s at 1 kHz (warm)",
                  "0.38 s", "<= 10 ms", runs),
        track_row("hexa_paper", [], "track compute, hexa_paper 10 s (warm)", "0.9 s", "<= 30 ms",
                  runs),
        classify_row(runs),
        batch_row(lines, 10 if quick else 100),
        track_row("five_bar_paper", [f"run.duration={1400 / short:g}"],
                  f"track compute, five-bar {1400 / short:g} s (scp track row: compute part)",
                  "56 s", "<= 4 s whole process", (0, 1 if quick else 3)),
        track_row("hexa_paper", [f"run.duration={100 / short:g}"],
                  f"track compute, hexa_paper {100 / short:g} s (scp track row: compute part)",
                  "11.5 s", "<= 2 s whole process", (0, 1 if quick else 3)),
    ]  # fmt: skip


def _process(code: str, env: dict) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True, env=env)
    return time.perf_counter() - t0


def break_even(runs: int = 3) -> None:
    """One-shot processes (track of the five-bar for several durations), numpy vs compiled
    with a warm cache, and the first-ever compile (an empty cache folder)."""
    code = (
        "import sys\nfrom sccli.spec import load_scenario\nfrom sccli.motion.track import track\n"
        "s = load_scenario('five_bar_paper', ['run.duration=' + sys.argv[1]])\n"
        "track(s.mechanism, s.path, s.q0, s.track_settings, *s.tolerances)\n"
    )
    for duration in ("2", "14", "50", "140"):
        times = {}
        for mode in ("numpy", "numba"):
            env = dict(os.environ, SCCLI_KERNELS=mode)
            arg = code.replace("sys.argv[1]", repr(duration))
            times[mode] = statistics.median(_process(arg, env) for _ in range(runs))
        print(f"five-bar track {duration:>4s} s, whole process: numpy {times['numpy']:.2f} s,"
              f" compiled (warm cache) {times['numba']:.2f} s")  # fmt: skip
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, SCCLI_KERNELS="numba", NUMBA_CACHE_DIR=cache)
        cold = _process(code.replace("sys.argv[1]", "'2'"), env)
        warm = _process(code.replace("sys.argv[1]", "'2'"), env)
    print(f"first-ever compile (empty cache): {cold:.2f} s (2 s run); next process {warm:.2f} s")
    load = (
        "import time\nt = time.perf_counter()\nimport numba\nt1 = time.perf_counter()\n"
        "import numpy as np\nfrom sccli.kernels import compiled\n"
        "compiled.smoothstep5(0.5)\nt2 = time.perf_counter()\n"
        "print(f'import numba {t1 - t:.2f} s, first cached call {t2 - t1:.2f} s')\n"
    )
    subprocess.run([sys.executable, "-c", load], check=True)


def main(argv: list[str]) -> None:
    if "--break-even" in argv:
        break_even()
        return
    for row in rows(full="--full" in argv):
        print(f"| {row['what']} | {row['now']} | {row['target']} | {row['measured']} |")


if __name__ == "__main__":
    main(sys.argv[1:])
