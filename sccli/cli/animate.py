"""``scp animate``: the mechanism moving along its path, as a GIF."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from sccli.cli.common import (
    EXIT_COMPUTE,
    EXIT_USAGE,
    ScenarioArg,
    SetOption,
    err,
    fail,
    out,
    out_path,
    output_file,
    user_errors,
)
from sccli.report.style import drawable
from sccli.spec import SpecError, load_scenario

#: Most frames a GIF may have (a 15 fps GIF of this length runs over 11 minutes).
MAX_FRAMES = 10_000


def animate(
    scenario: ScenarioArg,
    out_file: Annotated[
        Path, typer.Option("--out", "-o", parser=out_path, help="The GIF to write.")
    ] = Path("run.gif"),
    fps: Annotated[float, typer.Option("--fps", min=1, max=60, help="Frames per second.")] = 15.0,
    duration: Annotated[
        float,
        typer.Option("--duration", help="Length of the GIF in seconds [default: the run's]."),
    ] = None,
    frames: Annotated[
        int,
        typer.Option(
            "--frames", min=2, max=MAX_FRAMES, help="Number of frames (overrides --duration)."
        ),
    ] = None,
    sets: SetOption = None,
) -> None:
    """Simulate the scenario's run (as `scp track`) and animate it.

    The singular chain is highlighted while it passes a singularity and the event's
    kind is written on the frame; planar mechanisms are drawn in the plane, spatial
    ones in a 3-D view.
    """
    from rich.progress import Progress

    from sccli.motion.track import track
    from sccli.report.animate import animate as render

    with user_errors():
        if out_file.suffix.lower() != ".gif":
            raise SpecError(f"--out: {out_file}: expected a .gif file")
        output_file(out_file)
        if duration is not None and not 0 < duration * fps <= MAX_FRAMES:
            raise SpecError(
                f"--duration: expected a positive number of seconds giving at most"
                f" {MAX_FRAMES} frames at {fps:g} fps, got {duration:g}"
            )
        sc_ = load_scenario(scenario, sets or [])
        if not drawable(sc_.mechanism):
            raise SpecError(
                f"{sc_.source}: mechanism: animate draws the legs, and a {sc_.mechanism.kind!r}"
                " mechanism has no leg geometry to draw (use scp track --plot for its histories)"
            )
        run = sc_.track_settings
        tol, near = sc_.tolerances
    result = track(sc_.mechanism, sc_.path, sc_.q0, run, tol, near)
    if result.status == "failed" or len(result.t) < 2:
        fail(EXIT_COMPUTE, f"tracking {result.status}: {result.message}")
    if result.status != "completed":
        err.print(f"warning: tracking {result.status}: {result.message}", soft_wrap=True)
    with Progress(console=err, transient=True, disable=not err.is_terminal) as bar:
        task = bar.add_task(f"rendering {out_file.name}", total=None)

        def progress(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        try:
            anim = render(sc_.mechanism, sc_.path, result.t, result.q, out_file,
                          events=[e.to_dict() for e in result.events], fps=fps, frames=frames,
                          duration=duration, progress=progress, near_tol=near)  # fmt: skip
        except OSError as e:
            fail(EXIT_USAGE, f"--out: cannot write {out_file}: {e.strerror or e}")
    shown = sorted({label for label in anim.labels if label})
    out.print(
        f"wrote {escape(str(anim.path))} ({anim.frames} frames at {fps:g} fps, {anim.size[0]} x "
        f"{anim.size[1]} px; events shown: {', '.join(shown) or 'none'})",
        soft_wrap=True,
    )
