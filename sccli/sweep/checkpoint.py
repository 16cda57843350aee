"""The sweep's checkpoint: finished rows, appended as they come, read back on a re-run.

``DIR/sweep.checkpoint.jsonl`` holds one JSON object per line: first a header naming the
sweep (a fingerprint of the sweep file, the scenario's text, the ``--set`` options and the
``sccli`` version), then one row per finished case. Each chunk's rows are written with one
``write`` and flushed to disk (``fsync``) before the next chunk is taken, so a Ctrl-C, a
killed process or a power cut loses at most the chunks in flight. A last line cut short by
such a stop is dropped (and cut from the file) when the checkpoint is opened again.

The file is locked while a sweep runs (``fcntl.flock`` where available), so two sweeps
never write into one folder at once.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from sccli.spec import SpecError

NAME = "sweep.checkpoint.jsonl"
SCHEMA = "sccli.sweep-checkpoint/1"


def fingerprint(*parts) -> str:
    """A sha256 hex digest of JSON-serialisable ``parts``."""
    text = json.dumps(parts, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


class Checkpoint:
    """Rows of one sweep in ``folder``, keyed by case index.

    Parameters
    ----------
    folder : Path
    key : str
        The sweep's fingerprint.
    cases : int
        Number of cases of the sweep.
    restart : bool
        Discard the rows of an earlier run (of this sweep or another).
    """

    def __init__(self, folder: Path, key: str, cases: int, restart: bool = False,
                 kernels: str = "numpy"):  # fmt: skip
        self.path = Path(folder) / NAME
        self.key, self.cases, self.restart = key, cases, restart
        #: The kernels the rows were computed with: this run's choice for a new checkpoint,
        #: the recorded one on resume (so that resumed rows keep the same bits wherever the
        #: choice would fall now: numba already loaded, a warmer cache, another load).
        self.kernels = kernels
        self.rows: dict[int, dict] = {}
        self.handle = None

    def __enter__(self) -> Checkpoint:
        self.handle = open(self.path, "a+b")  # noqa: SIM115 (kept open while the sweep runs)
        try:
            _lock(self.handle, self.path)
            self._load()
        except BaseException:
            self.handle.close()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self.handle.close()

    def _load(self) -> None:
        self.handle.seek(0)
        data = self.handle.read()
        lines = data.split(b"\n")
        good = len(data) - len(lines[-1])  # a last line without its newline is cut short
        records = []
        for line in lines[:-1]:
            try:
                records.append(json.loads(line))
            except ValueError:
                break
        header = records[0] if records else None
        if header is not None and not self.restart:
            if header.get("schema") != SCHEMA or header.get("fingerprint") != self.key:
                raise SpecError(
                    f"{self.path}: holds the results of a different sweep (another sweep file,"
                    " scenario, --set or sccli version); give another --out, or --restart to"
                    " discard them"
                )
            self.kernels = header.get("kernels", self.kernels)
            for row in records[1:]:
                index = row.get("case")
                if isinstance(index, int) and 0 <= index < self.cases:
                    self.rows.setdefault(index, row)
            if good != len(data) or len(records) < len(lines) - 1:
                self._truncate(sum(len(x) + 1 for x in lines[: len(records)]))
            return
        self._truncate(0)
        head = {"schema": SCHEMA, "fingerprint": self.key, "cases": self.cases,
                "kernels": self.kernels}  # fmt: skip
        self._write([head])

    def _truncate(self, size: int) -> None:
        self.handle.truncate(size)
        self.handle.seek(0, os.SEEK_END)

    def add(self, rows: list[dict]) -> None:
        """Append finished rows (durably) and keep them."""
        new = [r for r in rows if r["case"] not in self.rows]
        self._write(new)
        for r in new:
            self.rows[r["case"]] = json.loads(json.dumps(r))  # exactly what a re-run reads

    def _write(self, records: list[dict]) -> None:
        if not records:
            return
        text = "".join(json.dumps(r, separators=(",", ":")) + "\n" for r in records)
        self.handle.write(text.encode())
        self.handle.flush()
        os.fsync(self.handle.fileno())

    def ordered(self) -> list[dict]:
        """Rows in case order."""
        return [self.rows[k] for k in sorted(self.rows)]


def _lock(handle, path: Path) -> None:
    try:
        import fcntl
    except ImportError:  # no advisory locks on this platform
        return
    try:
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        raise SpecError(f"{path}: another scp sweep is writing into this folder") from None
