"""Outputs are safe whatever happens to the process: killed, terminated, or unable to write.

- SIGKILL at random moments never leaves a file that parses as complete but is truncated;
- SIGTERM unwinds: exit 143, no temporary file left, no output written;
- a write that fails exits 3 with the folder named;
- the same command twice writes byte-identical files (tables, JSON, CSV and figures).
"""

from __future__ import annotations

import csv
import errno
import json
import os
import random
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from sccli.cli import app

runner = CliRunner()
SCP = [sys.executable, "-m", "sccli"]


def start(args, cwd):
    return subprocess.Popen([*SCP, *args], cwd=cwd, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)  # fmt: skip


def complete_track_set(folder: Path) -> bool:
    """Both files present and consistent: the summary's sample count is the CSV's row count,
    and every CSV row has every column. Raises if a present file is truncated."""
    csv_path, summary_path = folder / "trajectory.csv", folder / "summary.json"
    if not csv_path.exists() and not summary_path.exists():
        return False
    summary = json.loads(summary_path.read_text())  # a truncated JSON raises here
    rows = list(csv.reader(csv_path.open()))
    width = len(rows[0])
    assert all(len(r) == width for r in rows[1:])
    assert len(rows) - 1 == summary["samples"]
    assert float(rows[-1][0]) == pytest.approx(summary["t_end"])
    return True


def test_sigkill_at_random_moments_never_leaves_a_truncated_file(tmp_path):
    rng = random.Random(20261216)
    outcomes = []
    for i in range(6):
        folder = tmp_path / f"run{i}"
        args = ["track", "five_bar_paper", "--duration", "40", "--out", str(folder)]
        p = start(args, tmp_path)
        time.sleep(rng.uniform(0.2, 3.0))
        p.send_signal(signal.SIGKILL)
        p.wait()
        complete = folder.exists() and complete_track_set(folder)
        outcomes.append(complete)
        if folder.exists():  # only hidden temporary files may be left by a SIGKILL
            for f in folder.iterdir():
                assert f.name in ("trajectory.csv", "summary.json") or (
                    f.name.startswith(".") and f.name.endswith(".tmp")
                )
    # the last kill lands after the end of a run only if a 40 s run finished: mostly not
    assert not all(outcomes)


def test_the_next_run_removes_what_a_killed_run_left(tmp_path):
    """A run killed by SIGKILL leaves its hidden temporary trajectory behind (nothing can
    remove it then); the next run into that folder removes it, and leaves alone a temporary
    file of a live process (its own name carries the live pid) and one of another host."""
    folder = tmp_path / "out"
    p = start(["track", "five_bar_paper", "--duration", "40", "--out", str(folder)], tmp_path)
    deadline = time.time() + 30
    while time.time() < deadline and not list(folder.glob(".trajectory.csv.*.tmp")):
        time.sleep(0.05)
    p.send_signal(signal.SIGKILL)
    p.wait()
    left = list(folder.glob(".trajectory.csv.*.tmp"))
    assert len(left) == 1 and f".{p.pid}." in left[0].name
    from sccli.report.files import machine

    live = folder / f".trajectory.csv.{machine()}.{os.getpid()}.abcd1234.tmp"
    other = folder / f".trajectory.csv.another-host-0123abcd.{p.pid}.abcd1234.tmp"
    # a temporary file of another target, whose name starts like this one's: left alone
    named = folder / f".trajectory.csv.{machine()}.{p.pid}.{machine()}.{p.pid}.abcd1234.tmp"
    for f in (live, other, named):
        f.write_text("x")
    done = subprocess.run([*SCP, "track", "five_bar_paper", "--duration", "0.5", "--out",
                           str(folder)], cwd=tmp_path, capture_output=True)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert not left[0].exists() and live.exists() and other.exists() and named.exists()
    assert complete_track_set(folder)


def test_sigterm_unwinds_and_removes_temporary_files(tmp_path):
    folder = tmp_path / "out"
    p = start(["track", "five_bar_paper", "--duration", "3000", "--out", str(folder)], tmp_path)
    time.sleep(2.0)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=30)
    assert p.returncode == 128 + signal.SIGTERM
    assert "Traceback" not in err
    left = list(folder.iterdir()) if folder.exists() else []
    assert left == []


def test_a_failing_write_exits_3_and_names_the_folder(tmp_path, monkeypatch):
    def full_disk(files):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr("sccli.report.trajectory.write_set", full_disk)
    out = runner.invoke(app, ["track", "five_bar_paper", "--duration", "1", "--out",
                              str(tmp_path)])  # fmt: skip
    assert out.exit_code == 3
    assert f"cannot write to {tmp_path}: No space left on device" in out.stderr
    assert list(tmp_path.iterdir()) == []


def test_files_get_the_mode_a_plain_open_would_give(tmp_path):
    from sccli.report.files import write_atomic

    mask = os.umask(0o022)
    try:
        target = tmp_path / "a.csv"
        write_atomic(target, "t\n0\n")
        assert stat.S_IMODE(target.stat().st_mode) == 0o644
        os.umask(0o077)
        write_atomic(target, "t\n1\n")
        assert stat.S_IMODE(target.stat().st_mode) == 0o600
    finally:
        os.umask(mask)


def tree(folder: Path) -> dict:
    return {p.relative_to(folder).as_posix(): p.read_bytes()
            for p in sorted(folder.rglob("*")) if p.is_file()}  # fmt: skip


@pytest.mark.parametrize(
    "args",
    [
        ["classify", "five_bar_paper", "--plot", "--plot-format", "svg"],
        ["track", "five_bar_paper", "--duration", "3", "--plot", "--plot-format", "pdf"],
        ["track", "five_bar_paper", "--duration", "3", "--plot"],
    ],
    ids=["classify-svg", "track-pdf", "track-png"],
)
def test_the_same_command_twice_writes_identical_files(tmp_path, args):
    outs = []
    for k in (1, 2):
        folder = tmp_path / str(k)
        r = subprocess.run([*SCP, *args, "--out", str(folder), "-f", "json"], cwd=tmp_path,
                           capture_output=True, text=True, timeout=300)  # fmt: skip
        assert r.returncode == 0, r.stderr
        outs.append((tree(folder), r.stdout.replace(str(folder), "DIR")))
    (files1, stdout1), (files2, stdout2) = outs
    assert sorted(files1) == sorted(files2) and len(files1) >= 2
    for name in files1:
        assert files1[name] == files2[name], name
    assert stdout1 == stdout2
