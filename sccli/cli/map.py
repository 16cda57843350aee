"""``scp map``: reachable regions and singularity loci of a planar mechanism."""

import time
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated

import typer

from sccli.cli.common import (
    SetOption,
    default_folder,
    err,
    out_path,
    output_file,
    quiet_option,
    user_errors,
    verbose_option,
)
from sccli.cli.progress import LazyProgress
from sccli.spec import SpecError, build_mechanism, load_scenario
from sccli.spec.fields import Field
from sccli.spec.overrides import quoted
from sccli.spec.scenario import _argument, build_path, scenario_file
from sccli.spec.yamlio import read_yaml


def map_command(
    mechanism: Annotated[
        str,
        typer.Argument(
            metavar="SCENARIO_OR_MECHANISM",
            help="A scenario (file or built-in name: its mechanism, path, start and events are"
            " mapped), or, with --path or --scenario, a mechanism: a library name (see `scp"
            " mechanisms`) or a YAML file defining one.",
            show_default=False,
        ),
    ],
    scenario: Annotated[
        str,
        typer.Option(
            "--scenario",
            "-s",
            help="Overlay this scenario's path, start and events on MECHANISM (which must be the"
            " scenario's own).",
        ),
    ] = "",
    path_fields: Annotated[
        list[str],
        typer.Option(
            "--path",
            metavar="KEY=VALUE",
            help="Overlay a path given field by field, e.g. --path start=[0,-1.5] "
            "--path angle=135deg (type line by default). With --scenario, overrides its path.",
        ),
    ] = None,
    orientation: Annotated[
        str,
        typer.Option(
            "--orientation",
            help="Platform orientation held fixed on the map (planar pose platforms), e.g. 10deg."
            " Default: the scenario's start orientation, else 0.",
        ),
    ] = "",
    sets: SetOption = None,
    out_file: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
            metavar="FILE",
            parser=out_path,
            help="Output image file [default: ./scp-out/<name>/map.png, or map.FORMAT with"
            " --plot-format]; missing folders are created.",
            show_default=False,
        ),
    ] = None,
    fmt: Annotated[
        str,
        typer.Option(
            "--plot-format",
            help="png, svg or pdf (default: from the --out suffix); must agree with that suffix.",
        ),
    ] = "",
    old_fmt: Annotated[str, typer.Option("--format", hidden=True)] = "",
    events: Annotated[
        bool,
        typer.Option("--events/--no-events", help="With --scenario, classify it and mark events."),
    ] = True,
    branches: Annotated[
        bool,
        typer.Option(
            "--branches",
            help="With --scenario: continue past its Type B points (as classify --branches) and"
            " draw each branch in the panel of its working modes.",
        ),
    ] = False,
    resolution: Annotated[
        int, typer.Option("--resolution", "-r", min=20, max=2000, help="Grid nodes along x.")
    ] = 300,
    quiet: Annotated[bool, quiet_option("Print nothing but errors.")] = False,
    verbose: Annotated[
        bool, verbose_option("Also say how long the grid and the drawing took.")
    ] = False,
) -> None:
    """Map where a planar mechanism can reach and where it is singular.

    One panel per working-mode combination: the reachable region, the locus
    det J_theta = 0 (S1, S3, S4 happen here), the locus det D_p phi = 0 (platform
    singularities P happen where the path meets it, S2 where the path is normal to the
    rods there), and an optional path with its events.
    """
    from sccli.core import workspace
    from sccli.report.map_plot import plot_map

    with user_errors():
        fmt = fmt or old_fmt
        named = scenario or path_fields or not _is_scenario(mechanism)
        if not named:  # scp map SCENARIO: the mechanism is the scenario's
            scenario = mechanism
        mech, label, source = _mechanism(mechanism) if named else (None, mechanism, None)
        path, start, marks, pieces = None, None, [], []
        for a in path_fields or []:
            key, sep, _ = a.partition("=")
            if not sep or not all(k.strip() for k in key.split(".")):
                raise SpecError(f"--path {a!r}: expected key=value, e.g. --path angle=120deg")
        if scenario:
            extra = [f"path.{a}" for a in path_fields or []]
            with _path_option(path_fields, "path."):
                sc_ = load_scenario(scenario, list(sets or []) + extra)
            if named:
                _same_mechanism(scenario, label, source)
            elif sc_.mechanism.name != "inline":
                label = sc_.mechanism.name
            mech, path = sc_.mechanism, sc_.path
            start = (path.gamma(sc_.q0[0]), sc_.q0[1:])
        elif path_fields:
            with _path_option(path_fields, ""):
                path = build_path(_path_doc(path_fields), mech)
        elif branches:
            raise SpecError(
                f"--branches draws a scenario's branches; {mechanism} is a mechanism: give a"
                " scenario (scp map SCENARIO --branches) or --scenario"
            )
        elif sets:
            raise SpecError(
                f"--set changes a scenario; {mechanism} is a mechanism: give a scenario"
                f" (scp map SCENARIO --set ...) or --scenario"
            )
        if not workspace.supports(mech):
            raise SpecError(
                f"MECHANISM: scp map supports {workspace.SUPPORTED}; {label!r} has "
                + _LEG_WORDS.get(mech.kind, "{kind} legs on {platform}").format(
                    kind=mech.kind, platform=mech.platform.name
                )
            )
        fixed = _fixed(mech, orientation, start)
        out_file = _out_file(out_file, fmt, sc_.name if scenario else Path(label).stem)
        output_file(out_file)
        if scenario and (events or branches):
            marks, pieces = _events(sc_, branches)
            marks = marks if events else []
        with LazyProgress(f"mapping {label} on a {resolution}-node grid") as progress:
            began = time.perf_counter()
            wmap = workspace.workspace_map(mech, resolution=resolution, fixed=fixed)
            gridded = time.perf_counter()
            progress.stage(f"drawing {out_file}")
            fig = plot_map(wmap, mech, out_file, path=path, events=marks, start=start,
                           fmt=fmt or None, branches=pieces)  # fmt: skip
            drawn = time.perf_counter()
    if not quiet:
        err.print(
            f"wrote {fig.path} ({len(wmap.modes)} working-mode panels, grid {len(wmap.x)} x "
            f"{len(wmap.y)}, cell {wmap.cell:.3g} m, {len(marks)} events marked)",
            soft_wrap=True, markup=False,
        )  # fmt: skip
    if verbose:
        err.print(f"grid {gridded - began:.2f} s, drawing {drawn - gridded:.2f} s")


def _events(sc_, branches: bool = False) -> tuple[list[dict], list[dict]]:
    """The scenario's events (as `scp classify` finds them) as map markers and, with
    ``branches``, the branch graph's edges as pieces per working-mode combination."""
    from sccli.api import classify
    from sccli.report.figures_classify import events_for_map

    found = classify(sc_)
    marks = events_for_map(sc_.mechanism, sc_.path, found.result)
    if not branches:
        return marks, []
    from sccli.branches.graph import branch_graph
    from sccli.report.figures_branches import map_pieces

    graph = branch_graph(sc_.mechanism, sc_.path, found.result, found.result.settings)
    for e in graph.edges:
        marks += events_for_map(sc_.mechanism, sc_.path, e)
    return marks, map_pieces(sc_.mechanism, sc_.path, graph)


def _fixed(mech, orientation: str, start) -> list[float]:
    """Pose coordinates after (x, y) held fixed on the map."""
    extra = mech.platform.pose_size - 2
    if orientation:
        if extra != 1:
            raise SpecError(f"--orientation: {mech.name!r} has no planar platform orientation")
        return [Field(orientation, "--orientation", "command line").angle()]
    if start is not None and extra:
        return [float(v) for v in start[0][2:]]
    return [0.0] * extra


#: How an unsupported mechanism type is described in messages.
_LEG_WORDS = {
    "prismatic": "prismatic legs (on {platform})",
    "spatial_rotary_rod": "spatial rotary-arm legs (on {platform})",
    "equations": "constraint equations instead of leg models",
}


def _out_file(out_file: Path | None, fmt: str, name: str) -> Path:
    """The output file (default ``scp-out/<name>/map.<format>``); --plot-format and a known
    --out suffix must agree."""
    from sccli.report.style import FORMATS, plot_format

    if out_file is None:
        suffix = fmt.lower() if fmt.lower() in FORMATS else "png"
        out_file = default_folder(name) / f"map.{suffix}"
    try:
        chosen = plot_format(out_file, fmt or None)
    except ValueError as e:
        raise SpecError(f"{'--plot-format' if fmt else '--out'}: {e}") from None
    suffix = out_file.suffix.lower().lstrip(".")
    if fmt and suffix in FORMATS and suffix != chosen:
        raise SpecError(
            f"--plot-format {fmt}: --out {out_file} has suffix .{suffix}; make them agree"
            f" (e.g. --out {out_file.with_suffix('.' + chosen)})"
        )
    return out_file


def _is_scenario(text: str) -> bool:
    """Whether SCENARIO_OR_MECHANISM names a scenario: a YAML file with a ``path``, or a
    built-in scenario (which wins over a library mechanism of the same name)."""
    from sccli.spec import known_scenarios

    path = Path(text)
    try:
        as_file, is_file = path.suffix in (".yaml", ".yml") or path.is_file(), path.is_file()
    except (OSError, ValueError):  # a name too long, a NUL byte: not a scenario file
        return False
    if as_file:
        if not is_file:
            return False
        try:
            doc = read_yaml(path)
        except SpecError:
            return False
        return isinstance(doc, dict) and "path" in doc
    return text in known_scenarios()


def _mechanism(text: str):
    """``(mechanism, label, source)`` for MECHANISM: ``label`` names it in messages (the
    library name or the file as given), ``source`` is the resolved file when the mechanism
    is defined inline in a file, else None."""
    path = Path(text)
    try:
        as_file, is_file = path.suffix in (".yaml", ".yml") or path.is_file(), path.is_file()
    except (OSError, ValueError) as e:  # a name too long, a NUL byte
        reason = getattr(e, "strerror", None) or str(e)
        raise SpecError(f"MECHANISM {_argument(text)}: not a usable file name ({reason})") from None
    if as_file:
        if not is_file:
            raise SpecError(f"MECHANISM {_argument(text)}: no such mechanism file")
        doc = read_yaml(path)
        root = Field(doc, "", str(path))
        node = root["mechanism"] if isinstance(doc, dict) and "mechanism" in doc else root
        inline = not isinstance(node.value, str)
        mech = build_mechanism(node, path.stem)
        return mech, (text if inline else mech.name), (path.resolve() if inline else None)
    mech = build_mechanism(Field(text, "MECHANISM", "command line"))
    return mech, mech.name, None


def _same_mechanism(scenario: str, label: str, source: Path | None) -> None:
    """Refuse a scenario whose mechanism is not MECHANISM (exit 2).

    A scenario naming a library mechanism must name MECHANISM's; one defining its
    mechanism inline is accepted only when MECHANISM is that same scenario file.
    """
    sc_path = scenario_file(scenario)
    doc = read_yaml(sc_path)
    named = doc.get("mechanism") if isinstance(doc, dict) else None
    if isinstance(named, str):
        if source is None and named == label:
            return
        raise SpecError(
            f"--scenario {scenario}: it uses mechanism {named!r}, not MECHANISM {label!r}"
        )
    if source is not None and source == sc_path.resolve():
        return
    raise SpecError(
        f"--scenario {scenario}: it defines its mechanism inline, so MECHANISM must be that"
        f" file: scp map {sc_path} --scenario {scenario}"
    )


@contextmanager
def _path_option(fields, prefix: str):
    """Report --path assignments as ``--path``, not as the ``--set`` they become."""
    try:
        yield
    except SpecError as e:
        message = str(e)
        for a in fields or []:
            head = f"--set {quoted(prefix + a)}"
            if message.startswith(head):
                raise SpecError(f"--path {quoted(a)}" + message[len(head) :]) from None
        raise


def _path_doc(assignments: list[str]) -> Field:
    from sccli.spec.overrides import apply_overrides

    doc = apply_overrides({"type": "line"}, assignments)
    return Field(doc, "path", "--path")
