"""Speed of the pictures: singularity map, track figures and GIF frames (issue 6).

Usage: ``python benchmarks/pictures.py``; prints the median of 5 runs of each: the
five-bar's workspace fields at 300 nodes across, the map figure, the four track figures
of the paper's five-bar run, and a 20-frame GIF (time per frame).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from timing import median_seconds  # noqa: E402

from sccli.core import workspace
from sccli.motion.track import track
from sccli.report.animate import animate
from sccli.report.figures_track import plot_track
from sccli.report.map_plot import plot_map
from sccli.spec import load_scenario


def main(name="five_bar_paper"):
    sc_ = load_scenario(name)
    tol, near = sc_.tolerances
    result = track(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings,
                   tol, near)  # fmt: skip
    out = Path(tempfile.mkdtemp(prefix="sccli-bench-"))
    wmap = workspace.workspace_map(sc_.mechanism, resolution=300)
    fields = median_seconds(lambda: workspace.workspace_map(sc_.mechanism, resolution=300))
    figure = median_seconds(lambda: plot_map(wmap, sc_.mechanism, out / "map.png", path=sc_.path))
    figs = median_seconds(lambda: plot_track(sc_.mechanism, sc_.path, result, out))
    events = [e.to_dict() for e in result.events]
    gif = median_seconds(
        lambda: animate(sc_.mechanism, sc_.path, result.t, result.q, out / "a.gif", events=events,
                        frames=20)
    )  # fmt: skip
    print(
        f"{name}: workspace fields 300 x {len(wmap.y)} x {len(wmap.modes)} modes: "
        f"{fields * 1e3:.0f} ms (median of 5)"
    )
    print(f"{name}: map figure: {figure * 1e3:.0f} ms")
    print(f"{name}: 4 track figures: {figs * 1e3:.0f} ms")
    print(f"{name}: GIF, 20 frames: {gif * 1e3:.0f} ms ({gif / 20 * 1e3:.0f} ms per frame)")


if __name__ == "__main__":
    main(*sys.argv[1:])
