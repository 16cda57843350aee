"""Every benchmark of issue 12 in one command: the targets table with the issue's "now"
figures, the targets and this run's measurements side by side.

Each benchmark script here that has a ``rows()`` function returning dicts ``what, now, target,
measured`` contributes its rows (``startup_io.py``: start-up and long whole-process runs;
``kernels_bench.py``: the compiled kernels' compute rows, when present). The rows are printed
in the order of the issue's table, then any others.

    python benchmarks/run_all.py [--quick] [--before DIR]

``--quick``: fewer runs and the long runs ten times shorter (a smoke test of the runner);
``--before DIR``: the whole-process rows also run the code in DIR (e.g. ``git archive main |
tar -x -C DIR``), side by side.
"""

from __future__ import annotations

import importlib
import inspect
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

#: Scripts with rows, in the order their rows come.
SCRIPTS = ("startup_io", "kernels_bench")
#: The issue's table, by the start of each row's "what".
ORDER = (
    "`scp --help`",
    "`scp classify five_bar_paper`",
    "`scp track five_bar_paper`,",
    "track compute, five-bar 14 s",
    "track compute, hexa_paper 10 s",
    "classify compute",
    "`scp track five_bar_paper --duration",
    "track compute, five-bar 1400 s",
    "`scp track hexa_paper --duration",
    "track compute, hexa_paper 100 s",
    "batch classify",
)


def collect(argv: list[str]) -> list[dict]:
    options = {"quick": "--quick" in argv}
    if "--before" in argv:
        options["before"] = argv[argv.index("--before") + 1]
    rows = []
    for name in SCRIPTS:
        if not (HERE / f"{name}.py").exists():
            print(f"({name}.py not here: its rows are missing)", file=sys.stderr)
            continue
        started = time.perf_counter()
        rows_of = importlib.import_module(name).rows
        accepted = inspect.signature(rows_of).parameters
        rows += rows_of(**{k: v for k, v in options.items() if k in accepted})
        print(f"({name}: {time.perf_counter() - started:.0f} s)", file=sys.stderr)
    return sorted(rows, key=rank)


def rank(row: dict) -> int:
    return next((i for i, start in enumerate(ORDER) if row["what"].startswith(start)), len(ORDER))


def main(argv: list[str]) -> None:
    rows = collect(argv)
    print("| what | now (issue) | target | measured (this run, medians) |")
    print("|---|---|---|---|")
    for row in rows:
        print(f"| {row['what']} | {row['now']} | {row['target']} | {row['measured']} |")


if __name__ == "__main__":
    main(sys.argv[1:])
