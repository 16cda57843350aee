"""Issue 12, start-up and long runs: the whole-process rows of the targets table.

Every figure is the median wall time of fresh ``python -m sccli ...`` processes on
byte-compiled sources (:func:`byte_compile`), with the peak resident memory of the long runs
(from ``wait4``); the track row also runs the installed ``scp`` console script (the command a
user types: :func:`console_script`), interleaved with ``python -m sccli``. ``--before DIR``
also runs each command with ``PYTHONPATH=DIR`` (a checkout of the code before the change,
e.g. ``git archive main | tar -x -C DIR``), so before and after are measured side by side in
one run on this shared, noisy machine (the two alternate).

    python benchmarks/startup_io.py [--quick] [--long] [--before DIR]

``--long``: only the long-run rows (five-bar 1400 s, hexa 100 s; the default CSV output,
and ``--trajectory npz`` beside it), three interleaved runs each (one with ``--quick``).

``rows()`` returns the rows as dicts ``what, now, target, measured`` for ``run_all.py``.
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent

#: The naive SC loop of ``track_baseline.py`` (numpy.linalg.pinv at every RK4 stage), as a
#: whole process: imports, scenario, the loop, and the trajectory written with numpy.savetxt.
NAIVE = f"""
import sys
sys.path.insert(0, {str(HERE)!r})
import numpy as np
from track_baseline import naive_track
from sccli.spec import load_scenario
s = load_scenario("five_bar_paper")
q = naive_track(s.mechanism, s.path, s.q0, s.track_settings)
np.savetxt(sys.argv[1], q, fmt="%.15g", delimiter=",")
"""


#: Stands for the ``scp`` console script as the first of a process's ``args``.
SCRIPT = "<scp>"


def console_script() -> Path | None:
    """The ``scp`` console script installed beside this interpreter (``pip install``), or
    None. It runs ``from sccli.cli import main; sys.exit(main())``; with ``PYTHONPATH`` set
    (:func:`process`) it imports the package measured, as ``python -m sccli`` does."""
    path = Path(sys.executable).parent / "scp"
    return path if path.is_file() else None


def process(args: list[str], before: str | None = None, clear=None) -> tuple[float, float]:
    """Wall seconds and peak resident MiB of one fresh process ``python ARGS`` (``scp
    ARGS[1:]``, the console script, when ``ARGS[0]`` is :data:`SCRIPT`); ``clear``: a
    folder removed first (a run's output folder: no run pays for deleting the last one's).

    The package comes from ``before`` or else from this checkout, through ``PYTHONPATH``; the
    process runs in a neutral folder, because ``python -m`` and ``-c`` put the working folder
    first on ``sys.path`` (run from a checkout, "before" would import the checkout's code)."""
    env = dict(os.environ, COLUMNS="120", PYTHONPATH=before or str(HERE.parent))
    if clear is not None:
        shutil.rmtree(clear, ignore_errors=True)
    command = [str(console_script()), *args[1:]] if args[0] == SCRIPT else [sys.executable, *args]
    t0 = time.perf_counter()
    child = subprocess.Popen(command, env=env, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, cwd=tempfile.gettempdir())  # fmt: skip
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.perf_counter() - t0
    child.returncode = os.waitstatus_to_exitcode(status)
    if child.returncode not in (0, 1):  # 1: a --max-error style check; anything else is a bug
        raise RuntimeError(f"python {' '.join(args)} exited {child.returncode}")
    return wall, usage.ru_maxrss / 1024


def median_process(args, runs: int, before=None, clear=None) -> tuple[float, float]:
    """Median wall seconds and the largest peak MiB of ``runs`` fresh processes."""
    got = [process(args, before, clear) for _ in range(runs)]
    return statistics.median(g[0] for g in got), max(g[1] for g in got)


def scp(*args: str) -> list[str]:
    return ["-m", "sccli", *args]


def _s(x: float) -> str:
    return f"{x:.3f} s" if x < 1 else f"{x:.2f} s"


def _side(after: float, before: float | None, mib=None, mib_before=None) -> str:
    """``after`` (and its peak MiB), with ``before`` beside it when measured."""
    text = _s(after) + ("" if mib is None else f", {mib:.0f} MiB peak")
    if before is not None:
        text += f" (before: {_s(before)}"
        text += "" if mib_before is None else f", {mib_before:.0f} MiB"
        text += f"; {before / after:.1f}x)"
    return text


def _pair(args, runs, before, clear=None):
    """``(after, before)`` medians of ``median_process``; the before and after processes
    alternate, so a change of the machine's load hits both alike."""
    if not before:
        return median_process(args, runs, clear=clear), (None, None)
    got = [(process(args, clear=clear), process(args, before, clear)) for _ in range(runs)]
    after = statistics.median(g[0][0] for g in got), max(g[0][1] for g in got)
    then = statistics.median(g[1][0] for g in got), max(g[1][1] for g in got)
    return after, then


def _alternate(commands: list[list[str]], runs: int, clear=None) -> list[float]:
    """Median wall seconds of each command's fresh processes, the commands taking turns in
    an order reversed every other round (no command always runs after the same one)."""
    got = []
    for turn in range(runs):
        order = list(range(len(commands)))[:: 1 if turn % 2 == 0 else -1]
        times = {k: process(commands[k], clear=clear)[0] for k in order}
        got.append([times[k] for k in range(len(commands))])
    return [statistics.median(g[k] for g in got) for k in range(len(commands))]


def byte_compile(folder: Path) -> None:
    """Write the ``.pyc`` files of the package in ``folder``, as ``pip install .`` does for a
    user's install. An editable install (``pip install -e``) under ``PYTHONDONTWRITEBYTECODE``
    (set on these machines) never writes them, and every process then compiles some 60
    modules from source: about 0.08 s that no installed ``scp`` pays."""
    import compileall

    compileall.compile_dir(str(folder), quiet=2)


def rows(quick: bool = False, before: str | None = None, long_only: bool = False) -> list[dict]:
    """The whole-process rows of issue 12's table (``quick``: fewer runs, shorter long runs;
    ``long_only``: the long-run rows alone)."""
    runs = 3 if quick else 7
    byte_compile(HERE.parent / "sccli")
    if before is not None:
        byte_compile(Path(before))
    out = Path(tempfile.mkdtemp(prefix="sccli-bench-"))
    try:
        result = [] if long_only else short_rows(runs, before, out)
        return result + long_rows(quick, before, out)
    finally:  # the long runs leave hundreds of MB of trajectories
        shutil.rmtree(out, ignore_errors=True)


def short_rows(runs: int, before: str | None, out: Path) -> list[dict]:
    """``scp --help``, ``classify`` and ``track`` of the five-bar, with the naive loop."""
    floor = median_process(["-c", "pass"], runs)[0]
    (help_, _), (help_before, _) = _pair(scp("--help"), runs, before)
    (cls, _), (cls_before, _) = _pair(scp("classify", "five_bar_paper"), runs, before)
    track = scp("track", "five_bar_paper", "--out", str(out / "t"))
    (trk, _), (trk_before, _) = _pair(track, runs, before)
    naive = median_process(["-c", NAIVE, str(out / "naive.csv")], max(1, runs // 2))[0]
    script = ""
    if console_script() is not None:  # the command a user types, beside python -m sccli
        module, typed = _alternate([track, [SCRIPT, *track[2:]]], runs)
        script = (f"; the `scp` script {_s(typed)} ({naive / typed:.1f}x) against"
                  f" `python -m sccli` {_s(module)} in turns")  # fmt: skip
    result = [
        {"what": "`scp --help`", "now": "0.27 s", "target": "<= 0.12 s",
         "measured": _side(help_, help_before) + f"; bare `python -c pass` {_s(floor)}"},
        {"what": "`scp classify five_bar_paper`, whole process", "now": "0.75 s",
         "target": "<= 0.30 s", "measured": _side(cls, cls_before)},
        {"what": "`scp track five_bar_paper`, whole process", "now": "1.16 s",
         "target": "<= 0.40 s, and >= 12x faster than the naive numpy-pinv RK4 loop",
         "measured": _side(trk, trk_before)
         + f"; naive loop as a process {_s(naive)}: {naive / trk:.1f}x" + script},
    ]  # fmt: skip
    return result


def long_rows(quick: bool, before: str | None, out: Path) -> list[dict]:
    """The long runs as whole processes writing the default ``trajectory.csv`` (the
    medians of three runs, alternating with ``before`` when given) and ``trajectory.npz``,
    each into an emptied folder."""
    result, runs = [], 1 if quick else 3
    long_runs = [
        ("five_bar_paper", "1400", "56 s, 956 MiB", "<= 4 s, <= 200 MiB peak"),
        ("hexa_paper", "100", "11.5 s", "<= 2 s"),
    ]
    for name, duration, now, target in long_runs:
        if quick:
            duration = str(float(duration) / 10)
        base = ["track", name, "--duration", duration, "--out", str(out / name)]
        (wall, mib), (wall_b, mib_b) = _pair(scp(*base), runs, before, clear=out / name)
        npz = median_process(scp(*base, "--trajectory", "npz"), runs, clear=out / name)
        text = _side(wall, wall_b, mib, mib_b)
        result.append({
            "what": f"`scp track {name} --duration {duration}`", "now": now, "target": target,
            "measured": f"{text}; --trajectory npz {_s(npz[0])}, {npz[1]:.0f} MiB peak",
        })  # fmt: skip
    return result


def main(argv: list[str]) -> None:
    before = argv[argv.index("--before") + 1] if "--before" in argv else None
    for row in rows("--quick" in argv, before, "--long" in argv):
        print(f"| {row['what']} | {row['now']} | {row['target']} | {row['measured']} |")


if __name__ == "__main__":
    main(sys.argv[1:])
