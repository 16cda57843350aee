"""`scp sweep --scheduler` on a real cluster: a `dask scheduler` and two `dask worker`
processes on 127.0.0.1; one worker is killed in the middle of the sweep, and the results are
still complete and identical, bit for bit, to a run in one process."""

from __future__ import annotations

import json
import signal
import socket
import subprocess
import sys
import time

import pytest
from sweep_support import angles, write_sweep
from typer.testing import CliRunner

from sccli.cli import app
from sccli.sweep.checkpoint import NAME

HOST = "127.0.0.1"  # loopback only


def free_port() -> int:
    with socket.socket() as s:
        s.bind((HOST, 0))
        return s.getsockname()[1]


def wait_until(check, what: str, timeout: float = 60.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = check()
        if value:
            return value
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {what}")


def listening(port: int) -> bool:
    with socket.socket() as s:
        return s.connect_ex((HOST, port)) == 0


@pytest.fixture
def cluster(tmp_path):
    """``(address, [worker processes])`` of a scheduler and two single-threaded workers."""
    from distributed import Client

    port = free_port()
    address = f"tcp://{HOST}:{port}"
    dask = [sys.executable, "-m", "dask"]
    logs = open(tmp_path / "dask.log", "wb")  # noqa: SIM115 (closed below)
    procs = [subprocess.Popen([*dask, "scheduler", "--host", HOST, "--port", str(port),
                               "--no-dashboard"], stdout=logs, stderr=logs)]  # fmt: skip
    try:
        wait_until(lambda: listening(port), "the scheduler")
        for _ in range(2):
            procs.append(subprocess.Popen(
                [*dask, "worker", address, "--host", HOST, "--nthreads", "1", "--no-nanny",
                 "--no-dashboard"], stdout=logs, stderr=logs))  # fmt: skip
        with Client(address, timeout="30s") as client:
            wait_until(lambda: len(client.nthreads()) == 2, "two workers")
        yield address, procs[1:]
    finally:
        for p in procs[::-1]:  # the processes this fixture started, by handle
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(timeout=5)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=10)
        logs.close()


def test_a_killed_worker_loses_nothing_and_changes_no_bit(tmp_path, cluster):
    address, workers = cluster
    path = write_sweep(tmp_path, angles(10, 25.0, 155.0))
    reference = tmp_path / "reference"
    r = CliRunner().invoke(app, ["sweep", str(path), "--out", str(reference), "--engine", "sync",
                                 "--no-plot"])  # fmt: skip
    assert r.exit_code == 0, r.output
    out = tmp_path / "cluster"
    cmd = [sys.executable, "-m", "sccli", "sweep", str(path), "--out", str(out),
           "--scheduler", address, "--chunk", "1", "--no-plot", "-f", "json"]  # fmt: skip
    sweep = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:

        def rows():
            assert sweep.poll() is None, "the sweep ended before a worker could be killed"
            text = (out / NAME).read_bytes() if (out / NAME).is_file() else b""
            return max(0, text.count(b"\n") - 1)

        done_at_kill = wait_until(lambda: rows() >= 2 and rows(), "the first results", 120)
        workers[0].send_signal(signal.SIGKILL)
        workers[0].wait(timeout=20)
        stdout, stderr = sweep.communicate(timeout=300)
    finally:
        if sweep.poll() is None:
            sweep.kill()
    assert sweep.returncode == 0, stderr.decode()
    assert done_at_kill < 10  # the worker died in the middle of the sweep
    doc = json.loads(stdout)
    assert doc["done"] == doc["cases"] == 10 and doc["timing"]["engine"] == address
    assert (out / "sweep.csv").read_bytes() == (reference / "sweep.csv").read_bytes()
    assert (out / "events.csv").read_bytes() == (reference / "events.csv").read_bytes()
