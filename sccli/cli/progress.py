"""Progress on stderr for everything that can take over a second.

:class:`LazyProgress` is a ``progress(fraction)`` callback that shows nothing for runs under
a second (and nothing when stderr is not a terminal). Past that it shows a bar with a spinner
and the elapsed time; :meth:`LazyProgress.stage` names what happens after the computation
itself (post-processing, writing files, encoding), so the bar never sits silently at 100%.
"""

from __future__ import annotations

import time

from sccli.cli.common import err


class LazyProgress:
    """A progress bar on stderr that appears only once the work has taken ``delay`` seconds.

    Call it with the fraction done (``0..1``); :meth:`stage` switches to a named stage
    (``total`` steps, or ``None`` for a spinner only); :meth:`close` removes the bar. Usable
    as a context manager.
    """

    def __init__(self, label: str, delay: float = 1.0, after: str = "post-processing"):
        self.label, self.delay, self.after = label, delay, after
        self.start = time.perf_counter()
        self.bar = self.task = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _show(self) -> bool:
        if self.bar is None:
            if time.perf_counter() - self.start < self.delay or not err.is_terminal:
                return False
            from rich.progress import (
                BarColumn,
                Progress,
                SpinnerColumn,
                TaskProgressColumn,
                TextColumn,
                TimeElapsedColumn,
            )

            label = TextColumn("{task.description}", markup=False)  # a name may hold "[/]"
            self.bar = Progress(SpinnerColumn(), label, BarColumn(),
                                TaskProgressColumn(), TimeElapsedColumn(), console=err,
                                transient=True)  # fmt: skip
            self.bar.start()
            self.task = self.bar.add_task(self.label, total=1.0)
        return True

    def __call__(self, fraction: float) -> None:
        if self._show():
            label = f"{self.label}: {self.after}" if fraction >= 1.0 else self.label
            self.bar.update(self.task, completed=fraction, description=label)

    def stage(self, label: str, total: float | None = None) -> None:
        """Show that the work is now at ``label`` (a spinner; a bar of ``total`` steps)."""
        self.label = label
        if self._show():
            self.bar.update(self.task, description=label, total=total, completed=0)

    def steps(self, done: int, total: int) -> None:
        """A ``progress(done, total)`` callback for the current stage."""
        if self._show():
            self.bar.update(self.task, completed=done, total=total, description=self.label)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()
            self.bar = None
