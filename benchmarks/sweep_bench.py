"""Speed of ``scp sweep`` (issue 13 targets), through the command as a user runs it.

* ``10k``: 10,000 classifications of the paper's five-bar line, 100 angles (0..180 deg) x
  100 start heights (-1.8..-1.2 m), default engine, outputs written (target: <= 60 s wall);
* ``100``: a 100-case sweep of the same kind, the whole command (target: <= 3 s wall);
* ``loop``: the shell loop a sweep replaces, one ``scp classify`` process per case (the time
  per case, for the ratio).

Every figure is the median wall time of ``--runs`` fresh runs (each into a new folder, so
nothing is resumed), including the process start. The machine is shared: compare ratios
within one run of this script.

Usage: ``python benchmarks/sweep_bench.py [--runs 3] [--only 10k,100,loop] [--markdown]``
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml


def sweep_file(folder: Path, angles: int, heights: int) -> Path:
    doc = {"name": f"bench_{angles}x{heights}", "scenario": "five_bar_paper",
           "vary": {"path.angle": {"from": "0deg", "to": "180deg", "num": angles},
                    "path.start.1": {"from": -1.8, "to": -1.2, "num": heights}}}  # fmt: skip
    path = folder / f"{doc['name']}.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def wall(cmd: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def sweep_seconds(folder: Path, angles: int, heights: int, runs: int) -> list[float]:
    path = sweep_file(folder, angles, heights)
    times = []
    for k in range(runs):
        out = folder / f"out_{angles}x{heights}_{k}"
        times.append(wall([sys.executable, "-m", "sccli", "sweep", str(path), "--out", str(out)]))
    return times


def loop_seconds(cases: int) -> float:
    """Seconds per case of a shell loop of ``scp classify`` processes."""
    start = time.perf_counter()
    for a in range(cases):
        subprocess.run([sys.executable, "-m", "sccli", "classify", "five_bar_paper", "-q",
                        "--set", f"path.angle={a * 180 / cases}deg"], check=False,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
    return (time.perf_counter() - start) / cases


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description="scp sweep benchmarks")
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--only", default="10k,100,loop")
    parser.add_argument("--markdown", action="store_true", help="print a table for docs")
    args = parser.parse_args(argv)
    wanted = set(args.only.split(","))
    folder = Path(tempfile.mkdtemp(prefix="sccli-sweep-bench-"))
    lines = []
    if "100" in wanted:
        t = sweep_seconds(folder, 10, 10, args.runs)
        lines.append(("100-case sweep, whole command", statistics.median(t), t, "<= 3 s", 100))
    if "10k" in wanted:
        t = sweep_seconds(folder, 100, 100, args.runs)
        lines.append(("10,000-case sweep, default engine", statistics.median(t), t, "<= 60 s",
                      10_000))  # fmt: skip
    if "loop" in wanted:
        per = loop_seconds(5)
        lines.append(("shell loop of scp classify, per case", per, [per], "-", 1))
    if args.markdown:
        print("| what | median wall (s) | runs (s) | target | per case (ms) |")
        print("|---|---|---|---|---|")
    for name, med, t, target, n in lines:
        runs = ", ".join(f"{x:.2f}" for x in t)
        if args.markdown:
            print(f"| {name} | {med:.2f} | {runs} | {target} | {1000 * med / n:.1f} |")
        else:
            print(f"{name}: median {med:.2f} s ({runs}); target {target}; "
                  f"{1000 * med / n:.1f} ms per case")  # fmt: skip


if __name__ == "__main__":
    main()
