"""The progress bar of ``scp sweep``: cases done, failures and cases per second."""

from __future__ import annotations

import time


class SweepProgress:
    """Counts finished cases; draws a rich bar on a terminal (stderr) while the sweep runs.

    ``tick()`` is called after each case computed in this process, ``rows(rows)`` with the
    rows of each finished chunk (from here or from a worker).
    """

    def __init__(self, total: int, resumed: int, console):
        self.total, self.resumed = total, resumed
        self.done, self.failures, self.pending = resumed, 0, 0
        self.start = time.perf_counter()
        self.bar = self.task = None
        if console.is_terminal:
            from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

            self.bar = Progress(
                TextColumn("sweep"), BarColumn(),
                TextColumn("{task.completed}/{task.total} cases, {task.fields[failures]} failed,"
                           " {task.fields[rate]} cases/s"),
                TimeRemainingColumn(), console=console, transient=True,
            )  # fmt: skip
            self.bar.start()
            self.task = self.bar.add_task("sweep", total=total, completed=resumed, failures=0,
                                          rate="-")  # fmt: skip

    @property
    def rate(self) -> float:
        """Cases per second computed by this run (resumed cases not counted)."""
        elapsed = time.perf_counter() - self.start
        return (self.done + self.pending - self.resumed) / elapsed if elapsed > 0 else 0.0

    def tick(self) -> None:
        self.pending += 1
        self._draw()

    def rows(self, rows: list[dict]) -> None:
        self.done += len(rows)
        self.pending = 0
        self.failures += sum(r["status"] != "ok" for r in rows)
        self._draw()

    def _draw(self) -> None:
        if self.bar is not None:
            self.bar.update(self.task, completed=self.done + self.pending,
                            failures=self.failures, rate=f"{self.rate:.1f}")  # fmt: skip

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()
