"""Outputs of ``scp track`` and ``scp compare``: ``trajectory.csv``, ``summary.json``, tables.

``trajectory.csv`` (docs/outputs.md): a header row, then one row per sample with the
columns ``t, s, theta_1..theta_n, sdot, thetadot_1..thetadot_n, eta_1..eta_n,
nu_0..nu_n, b``, written chunk by chunk as the run goes (never the whole text in memory);
or ``trajectory.npz`` with the arrays ``t, q, qdot, eta, nu, b``. ``summary.json`` has
``"schema": "sccli.track/1"``. Both are written atomically as one set (temporary files
renamed at the end), the trajectory first.
"""

from __future__ import annotations

import shutil
import tempfile
from functools import partial
from pathlib import Path

import numpy as np
from rich.console import Group
from rich.text import Text

from sccli.core.text import vector
from sccli.motion.samples import ARRAYS
from sccli.report import fifteen
from sccli.report.files import Background, Staged, to_json, write_set
from sccli.report.tables import Column, Sheet, display_name, num


def csv_columns(n: int) -> list[str]:
    """Column names of ``trajectory.csv`` for ``n`` chains."""
    chain = range(1, n + 1)
    return (
        ["t", "s"]
        + [f"theta_{i}" for i in chain]
        + ["sdot"]
        + [f"thetadot_{i}" for i in chain]
        + [f"eta_{i}" for i in chain]
        + [f"nu_{k}" for k in range(n + 1)]
        + ["b"]
    )


#: Seconds of the numpy formatter (:mod:`sccli.report.fifteen`) per value (0.13 us on the
#: 2-core machine, 13 columns; Python's own ``"%.15g" % x`` takes 0.33-0.4 us).
NUMPY_FORMAT = 0.13e-6
#: Seconds the compiled formatter (:mod:`sccli.kernels.compiled.text`) costs before its
#: first row, from numba's cache: 0.02-0.03 s in a process whose compiled kernels have run
#: (numba and LLVM started), 0.6-0.8 s in one that has not loaded numba (its import and
#: LLVM's start). Measured as whole processes formatting 13 columns (18:22 UTC, load 3):
#: Python's ``%`` against compiled, 50,000 rows 0.36 / 1.00 s, 100,000 rows 0.75 / 0.82 s,
#: 150,000 rows 1.15 / 0.94 s: a fresh process broke even near 1.5 million values; against
#: the numpy formatter, three times faster than Python's, near 5 million.
TEXT_LOADED, TEXT_LOAD = 0.03, 0.7
#: The same when the formatter is not cached yet (compiled once per install: 2-3 s).
TEXT_COMPILE = 3.0


def compiled_text(values: int) -> bool:
    """Whether formatting ``values`` numbers pays for the compiled formatter in this
    process (:mod:`sccli.kernels.policy`: ``SCCLI_KERNELS=numpy`` never loads numba,
    ``numba`` always does)."""
    from sccli.kernels import policy

    mode = policy.choice()
    if mode == "numpy" or not policy.available():
        return False
    if mode == "numba":
        return True
    text = values * NUMPY_FORMAT
    if text <= TEXT_LOADED:  # below the least it costs: no need to look at the cache
        return False
    cost = TEXT_LOADED if policy.loaded() else TEXT_LOAD
    if not policy.cached(("text",)):
        cost += TEXT_COMPILE
    return text > cost


class CsvTrajectory:
    """``trajectory.csv`` written as the run goes (a sink of
    :func:`sccli.motion.track.track_stream`): the header, then each chunk's rows as
    ``%.15g``, into a :class:`~sccli.report.files.Staged` file that :func:`write_track`
    renames with ``summary.json``.

    The rows are Python's ``"%.15g" % x`` from the numpy formatter
    (:func:`sccli.report.fifteen.csv_pieces`), or the same bytes from the compiled formatter
    (:func:`sccli.kernels.compiled.text.csv_pieces`) once the values expected (``rows``,
    the run's samples if known, or those written so far) pay for it (:func:`compiled_text`);
    that formatter runs in a :class:`~sccli.report.files.Background` thread, beside the run.
    """

    name = "trajectory.csv"

    def __init__(self, folder: Path, n: int, extra=(), rows: int = 0):
        self.columns = csv_columns(n) + list(extra)
        self.file = Staged(Path(folder) / self.name, binary=True)
        self.rows, self.written = rows, 0
        self.pieces = self.background = None  # the compiled formatter, once it pays
        try:
            self.file.write((",".join(self.columns) + "\n").encode())
        except BaseException:
            self.file.discard()
            raise

    def write(self, samples, more=None) -> None:
        """Append the rows of ``samples``; ``more``: the extra columns' data, ``(N, k)``."""
        data = np.column_stack([getattr(samples, name) for name in ARRAYS])
        if more is not None:
            data = np.column_stack([data, more])
        self.written += len(data)
        values = max(self.rows, self.written) * data.shape[1]
        if self.background is None and compiled_text(values):
            from sccli.kernels.compiled.text import csv_pieces

            self.pieces, self.background = csv_pieces, Background(self.file, depth=1)
        if self.background is None:
            for piece in fifteen.csv_pieces(data):
                self.file.write(piece)
        else:
            self.background.submit(partial(self.pieces, data))

    def finish(self):
        """The :class:`~sccli.report.files.Staged` file, complete."""
        if self.background is not None:
            self.background.close()
        return self.file

    def discard(self) -> None:
        try:
            if self.background is not None:
                self.background.cancel()
        finally:
            self.file.discard()


class NpzTrajectory:
    """``trajectory.npz`` written as the run goes: each array (``t, q, qdot, eta, nu, b``,
    shapes as :class:`~sccli.motion.track.TrackResult`) goes to an anonymous temporary file
    chunk by chunk; :meth:`finish` copies them into the (uncompressed) ``.npz`` archive that
    ``numpy.load`` reads. Memory stays one chunk, whatever the run's length."""

    name = "trajectory.npz"

    def __init__(self, folder: Path, n: int, extra=(), rows: int = 0):
        self.folder, self.rows, self.widths = Path(folder), 0, {}  # (rows: as CsvTrajectory)
        # extra columns ``tau_1..tau_n, power_1..`` become arrays ``tau``, ``power`` (N, n)
        self.extra = list(dict.fromkeys(name.rsplit("_", 1)[0] for name in extra))
        names = [*ARRAYS, *self.extra]
        self.parts = {name: tempfile.TemporaryFile(dir=self.folder) for name in names}  # noqa: SIM115 (closed by finish or discard)
        self.file = None

    def write(self, samples, more=None) -> None:
        """Append ``samples``; ``more``: the extra columns' data, ``(N, k)``, in groups."""
        blocks = {name: getattr(samples, name) for name in ARRAYS}
        if self.extra:
            blocks.update(zip(self.extra, np.split(np.asarray(more), len(self.extra), axis=1),
                              strict=True))  # fmt: skip
        for name, part in self.parts.items():
            values = np.ascontiguousarray(blocks[name], dtype="<f8")
            self.widths[name] = values.shape[1:]
            part.write(values.tobytes())
        self.rows += len(blocks["t"])

    def finish(self):
        import zipfile

        self.file = Staged(self.folder / self.name, binary=True)
        with zipfile.ZipFile(self.file.handle, "w", zipfile.ZIP_STORED, allowZip64=True) as z:
            for name, part in self.parts.items():
                header = {"descr": "<f8", "fortran_order": False,
                          "shape": (self.rows, *self.widths.get(name, ()))}  # fmt: skip
                with z.open(f"{name}.npy", "w", force_zip64=True) as entry:
                    np.lib.format.write_array_header_2_0(entry, header)
                    part.seek(0)
                    shutil.copyfileobj(part, entry, 1 << 20)
                part.close()
        return self.file

    def discard(self) -> None:
        for part in self.parts.values():
            part.close()
        if self.file is not None:
            self.file.discard()


#: Writers of the trajectory file by format (``scp track --trajectory``).
TRAJECTORY_FORMATS = {"csv": CsvTrajectory, "npz": NpzTrajectory}


def write_track(out: Path, trajectory, summary: dict) -> list[Path]:
    """Finish the ``trajectory`` file (a :data:`TRAJECTORY_FORMATS` writer that has had every
    chunk) and write ``summary.json`` beside it, as one set; returns the two paths."""
    staged = trajectory.finish()
    path = Path(out) / "summary.json"
    write_set({staged.path: staged, path: to_json(summary)})
    return [staged.path, path]


def track_sheets(summary: dict, verbose: bool = False) -> tuple[Sheet, Sheet]:
    """The run's figures (``quantity``, ``value``) and the singular points passed."""
    eta, st = summary["eta"], summary["settings"]
    head = Sheet(f"{display_name(summary['scenario'], summary['mechanism'])}: SC tracking",
                 [Column("quantity", justify="left"), Column("value", justify="left", prose=True)],
                 caption=summary["path"])  # fmt: skip
    status = summary["status"]
    style = {"completed": "green", "path_end": "green", "stalled": "yellow"}.get(status, "red")
    head.add("status", status, style=style)
    if status != "completed":
        head.add("message", summary["message"])
    head.add("simulated", f"{summary['t_end']:g} s, {summary['samples']} samples")
    head.add("integrator", f"{st['integrator']} at {st['rate']:g} Hz")
    head.add("b(t)", st["b"])
    if verbose:
        head.add("gain", vector(st["gain"]))
        head.add("normalize", str(st["normalize"]).lower())
        head.add("start", summary["start"])
    head.add("|eta| initial / max", f"{_g(eta['initial'], 3)} / {_g(eta['max'], 3)}")
    after = eta["max_after_transient"]
    head.add(
        f"max |eta| after {eta['transient']:g} s",
        f"{after:.3g}" if after is not None else f"none: {eta['max_after_transient_reason']}",
    )
    head.add("final |eta|", _g(eta["final"], 3))
    head.add("max |thetadot|", _g(summary["max_joint_speed"], 4))
    head.add("max |sdot|", _g(summary["max_sdot"], 4))
    back = summary["closest_return_to_start"]
    if back["t"] is None:
        head.add("closest return to start", back["reason"])
    else:
        head.add("closest return to start", f"t = {back['t']:.4g} s, |dq| = {back['distance']:.3g}")
    for p in summary.get("branch_passages", []):
        head.add(
            f"branch passage at t = {p['t']:.4g} s",
            f"{p['kind']} {p['choice']}: branch {p['taken']['branch']} ({p['taken']['sign']:+d}),"
            f" modes {p['modes_before']} -> {p['modes_after']}, step {p['step']:.3g},"
            f" max |eta| through {p['max_eta_through']:.3g}"
            + (f"; {p['note']}" if p["note"] else ""),
        )
    return head, passages_sheet(summary["events"], verbose)  # fmt: skip


def _g(x, digits: int) -> str:
    """``x`` to ``digits`` significant digits; a null (a non-finite value: a run that broke
    down, its reason is in the JSON) shows as ``-``."""
    return "-" if x is None else f"{x:.{digits}g}"


def passages_sheet(events: list, notes: bool = False) -> Sheet:
    """The singular points passed (``summary.json`` events): one row each."""
    columns = [
        Column("t (s)", lambda x: f"{x:.6f}"),
        Column("kind", justify="left"),
        Column("s", lambda x: num(x, 7)),
        Column("chains", justify="left"),
        Column("sdot", lambda x: num(x, 3)),
        Column("max |thetadot|"),
        Column("measure", lambda x: num(x, 3)),
    ]
    if notes:
        columns.append(Column("note", justify="left", prose=True))
    sheet = Sheet("singular points passed", columns)
    for e in events:
        cells = [e["t"], e["label"], e["s"], ", ".join(map(str, e["chains"])), e["sdot"],
                 max(abs(x) for x in e["thetadot"]), e["measure"]]  # fmt: skip
        sheet.add(*cells, *([passage_note(e)] if notes else []))
    return sheet


def passage_note(e: dict) -> str:
    """A passage's note: for a platform singularity (``P``) the twist the platform can make
    with the motors locked, then the passage's own note."""
    parts = [e.get("note", "")]
    if "direction" in e:
        twist = ", ".join(f"{x:.3g}" for x in e["direction"])
        parts.insert(0, f"platform free along twist ({twist}), locked-motor torque unbounded")
    return "; ".join(p for p in parts if p)


def track_tables(summary: dict, width: int = 200, verbose: bool = False):
    """Rich renderable at ``width`` columns: the run's figures and the singular points."""
    head, events = track_sheets(summary, verbose)
    if not summary["events"]:
        return head.render(width)
    notes = Text()
    if not verbose:  # (with verbose they are the table's last column)
        for e in summary["events"]:
            if passage_note(e):
                notes.append(f"t = {e['t']:.6f} s, {e['label']}: {passage_note(e)}\n")
    return Group(head.render(width), Text(""), events.render(width), notes)


def track_line(summary: dict) -> str:
    """One line for ``scp track -q``: status, time, singular points passed, error."""
    counts: dict = {}
    for e in summary["events"]:
        counts[e["label"]] = counts.get(e["label"], 0) + 1
    passed = ", ".join(f"{k} x{v}" for k, v in counts.items()) or "none"
    after = summary["eta"]["max_after_transient"]
    error = "n/a" if after is None else f"{after:.3g}"
    return (
        f"{summary['status']}: {summary['t_end']:g} s, singular points passed: {passed};"
        f" max |eta| after {summary['eta']['transient']:g} s: {error}"
    )


SHORT = {"joint speed limit exceeded": "speed limit", "integration failure": "integration"}


def compare_sheet(data: dict) -> Sheet:
    """One row per method: speeds, errors, whether it passed the first S1, how it failed."""
    law, lim = data["time_law"], data["limits"]
    speed = "none" if law["speed"] is None else f"{law['speed']:.4g}"  # the SC run blew up
    caption = (
        f"baselines: constant path speed {speed} (SC mean |sdot|), quintic ramp"
        f" {law['ramp']:g} s; joint speed limit {lim['joint_speed']:g}, path left when"
        f" |eta| > {lim['path_tol']:g}; DLS damping {lim['damping']:g}"
        f" below {lim['damping_region']:g}"
    )
    for row in data["methods"]:
        for p in row.get("branch_passages", []):
            caption += (f"; {row['method']} at t = {p['t']:.4g} s: {p['kind']} {p['choice']},"
                        f" modes {p['modes_before']} -> {p['modes_after']}")  # fmt: skip
    first = data["first_singular_s"]
    passed = "passed S1" if first is None else f"passed S1 (s = {first:.4g})"
    sheet = Sheet(f"{data['scenario']}: SC against resolved rate and DLS", [
        Column("method", justify="left"),
        Column("max |thetadot|", lambda x: num(x, 4)),
        Column("max |eta|", lambda x: num(x, 3)),
        Column("after transient", lambda x: "-" if x is None else num(x, 3)),
        Column(passed, lambda x: "yes" if x else "no", justify="center"),
        Column("failure", justify="left", prose=True, min_width=12),
    ], caption=caption)  # fmt: skip
    for row in data["methods"]:
        f = row["failure"]
        how = "-" if f is None else f"{SHORT.get(f['kind'], f['kind'])} at {f['t']:.4g} s"
        style = None if row["passed_first_singular_point"] else "red"
        sheet.add(row["method"], row["max_joint_speed"], row["max_eta"],
                  row["max_eta_after_transient"], row["passed_first_singular_point"], how,
                  style=style)  # fmt: skip
    return sheet
