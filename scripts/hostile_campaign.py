"""Run thousands of hostile cases against ``scp`` and print the tallies.

The cases come from the generator of the test suite (``tests/hostile_cases.py``), drawn
from :class:`random.Random` with a seed. Each case runs in a process of its own, in a
fresh sandbox folder, and is killed after ``--timeout`` seconds (a hang):

* by default a fork of this process, with the package already imported (fast, and the
  child runs exactly ``scp``'s entry point: typer, the SIGTERM handler, tracebacks printed
  as the installed command prints them);
* with ``--exec``, the installed ``scp`` command itself (slower: start-up each time).

Usage::

    python scripts/hostile_campaign.py --cases 2000 --seed 1       # tallies on stdout
    python scripts/hostile_campaign.py --cases 200 --exec --show 5  # and 5 problems each

Tallies: cases, exit codes, tracebacks, hangs, escapes (files outside the output folder or
temporary files left), wrong exit codes, exit-2 messages naming nothing, slowest cases.
The exit status is 1 when any case had a problem.
"""

from __future__ import annotations

import argparse
import collections
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # forked children: no BLAS thread pools
os.environ.setdefault("OMP_NUM_THREADS", "1")
HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE.parent / "tests"), str(HERE.parent)]

import hostile_cases as hc  # noqa: E402


class RandomDraw:
    def __init__(self, rng: random.Random):
        self.rng = rng

    def choice(self, options):
        return self.rng.choice(list(options))

    def integer(self, lo, hi):
        return self.rng.randint(lo, hi)


def run_forked(case: hc.Case, cwd: Path, timeout: float) -> hc.Outcome:
    """Run ``scp`` in a forked child in ``cwd``; kill it after ``timeout`` seconds."""
    out_path, err_path = cwd.parent / "stdout.txt", cwd.parent / "stderr.txt"
    start = time.perf_counter()
    pid = os.fork()
    if pid == 0:  # the child: scp's own entry point, its output to files
        code = 1
        try:
            os.chdir(cwd)
            for fd, path in ((1, out_path), (2, err_path)):
                handle = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
                os.dup2(handle, fd)
            sys.argv = ["scp", *case.args]
            from sccli.cli import main

            main()
            code = 0
        except SystemExit as e:
            code = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
        except BaseException:
            import traceback

            traceback.print_exc()
            code = 1
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(code)
    code = None
    try:
        while time.perf_counter() - start < timeout:
            done, status = os.waitpid(pid, os.WNOHANG)
            if done:
                code = os.waitstatus_to_exitcode(status)
                break
            time.sleep(0.01)
    finally:
        if code is None:  # a hang, or this campaign interrupted: the child goes too
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
    read = lambda p: p.read_text(errors="replace") if p.exists() else ""  # noqa: E731
    return hc.Outcome(code, read(out_path), read(err_path), time.perf_counter() - start)


def run_exec(case: hc.Case, cwd: Path, timeout: float) -> hc.Outcome:
    """Run the installed ``scp`` command in ``cwd``; kill it after ``timeout`` seconds."""
    scp = shutil.which("scp") or "scp"
    args = [os.fsencode(a.encode("utf-8", "surrogatepass").decode("utf-8", "surrogateescape"))
            if "\0" not in a else a.replace("\0", "") for a in case.args]  # fmt: skip
    start = time.perf_counter()
    try:
        r = subprocess.run([scp, *args], cwd=cwd, capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return hc.Outcome(None, "", "", time.perf_counter() - start)
    decode = lambda b: b.decode("utf-8", "replace")  # noqa: E731
    return hc.Outcome(r.returncode, decode(r.stdout), decode(r.stderr), time.perf_counter() - start)


def campaign(cases: int, seed: int, timeout: float, runner, show: int) -> int:
    rng = random.Random(seed)
    tallies = collections.Counter()
    codes = collections.Counter()
    per_class = collections.defaultdict(collections.Counter)
    examples = collections.defaultdict(list)
    slowest = []
    root = Path(tempfile.mkdtemp(prefix="hostile-"))
    started = time.perf_counter()
    done = 0
    try:
        for i in range(cases):
            case = hc.make_case(RandomDraw(rng), hc.CLASSES[i % len(hc.CLASSES)])
            sandbox = root / f"case{i}"
            cwd = hc.prepare(case, sandbox)
            before = hc.snapshot(sandbox)
            outcome = runner(case, cwd, timeout)
            for name in ("stdout.txt", "stderr.txt"):
                (sandbox / name).unlink(missing_ok=True)
            problems = hc.judge(case, outcome, before, hc.snapshot(sandbox))
            codes["killed" if outcome.code is None else outcome.code] += 1
            per_class[case.kind]["killed" if outcome.code is None else outcome.code] += 1
            slowest = sorted(slowest + [(outcome.seconds, case.describe())], reverse=True)[:5]
            for p in problems:
                key = p.split(":")[0].split(" (")[0]
                key = {"hang": "hangs", "traceback": "tracebacks", "escape": "escapes"}.get(
                    key, "wrong exit codes" if key.startswith("wrong exit") else key
                )
                tallies[key] += 1
                examples[key].append(f"{case.describe()}\n      -> {p}")
            shutil.rmtree(sandbox, ignore_errors=True)
            done += 1
    except KeyboardInterrupt:  # Ctrl-C or SIGTERM: the tallies of the cases run so far
        print(f"interrupted after {done} of {cases} cases")
    finally:
        shutil.rmtree(root, ignore_errors=True)
    elapsed = time.perf_counter() - started
    print(f"cases: {done} (seed {seed}, timeout {timeout:g} s, {elapsed:.0f} s in all)")
    print("exit codes: " + ", ".join(f"{k}: {v}" for k, v in sorted(codes.items(), key=str)))
    for kind in hc.CLASSES:
        row = per_class.get(kind, {})
        print(f"  {kind:<11} " + ", ".join(f"{k}: {v}" for k, v in sorted(row.items(), key=str)))
    for key in ("tracebacks", "hangs", "escapes", "wrong exit codes"):
        print(f"{key}: {tallies.get(key, 0)}")
    others = {k: v for k, v in tallies.items()
              if k not in ("tracebacks", "hangs", "escapes", "wrong exit codes")}  # fmt: skip
    for key, count in sorted(others.items()):
        print(f"{key}: {count}")
    print("slowest: " + "; ".join(f"{s:.1f} s {d[:90]}" for s, d in slowest[:3]))
    for key, items in examples.items():
        for text in items[:show]:
            print(f"  {key}: {text}")
    return 1 if tallies else 0


def warm_up() -> None:
    """Import what the commands import and compile the examples' equations once, before
    the forks: every child starts with them (a case then costs its own work only)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot  # noqa: F401

    import sccli.cli  # noqa: F401
    from sccli.report import figures_classify, figures_track, map_plot  # noqa: F401
    from sccli.spec import load_scenario

    for path in hc.EXAMPLES:
        load_scenario(str(path))


def _interrupt(signum, frame):
    signal.signal(signal.SIGTERM, signal.SIG_IGN)  # once: the tallies still get printed
    raise KeyboardInterrupt


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--timeout", type=float, default=30.0, help="seconds before a kill")
    parser.add_argument("--exec", action="store_true", help="run the installed scp command")
    parser.add_argument("--show", type=int, default=3, help="problems shown per kind")
    a = parser.parse_args()
    if not a.exec:
        warm_up()
    signal.signal(signal.SIGTERM, _interrupt)
    runner = run_exec if a.exec else run_forked
    sys.exit(campaign(a.cases, a.seed, a.timeout, runner, a.show))


if __name__ == "__main__":
    main()
