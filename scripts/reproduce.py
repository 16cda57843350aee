"""Reproduce the paper's simulations and write ``docs/reproduction.md`` with its figures.

Runs the two built-in paper scenarios (``five_bar_paper``, ``hexa_paper``) through the
library calls behind ``scp classify`` and ``scp track``, measures what the paper states
about each simulation (:mod:`paper_claims`), and writes the report with
``docs/figures/*.png`` beside it, including the README picture
``docs/figures/five_bar_overview.png``.

Usage::

    python scripts/reproduce.py            # docs/reproduction.md, docs/figures/
    python scripts/reproduce.py --out DIR  # elsewhere
    python scripts/reproduce.py --no-gif   # skip the animation

Every number in the report comes from the runs this script makes.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE), str(HERE.parent)]

import paper_claims  # noqa: E402

from sccli import __version__  # noqa: E402
from sccli.core import workspace  # noqa: E402
from sccli.report import figures_track as ft  # noqa: E402
from sccli.report.animate import animate  # noqa: E402
from sccli.report.figures_classify import (  # noqa: E402
    events_for_map,
    plot_classify_measures,
    plot_classify_path,
)
from sccli.report.figures_overview import plot_overview  # noqa: E402
from sccli.report.files import write_atomic  # noqa: E402
from sccli.report.map_plot import plot_map  # noqa: E402

#: Figures of each example: file stem -> (function, paper figure, caption).
FIVE_BAR = {
    "five_bar_fig3_joint_curves": (ft.plot_joint_curves, "Fig. 3",
        "The closed curve the 135 deg line induces, mapped onto active-joint space "
        "(theta_1, theta_2) and passive-joint space (psi_1, psi_2); S1 points sit where a "
        "passive angle is 0 (chain extended)."),
    "five_bar_fig4_frames": (ft.plot_frames, "Fig. 4",
        "Stroboscopic frames along the line; at each event the singular chain in the kind's "
        "colour (S1 vermillion: extended chain; near-S2 blue: rods nearly aligned; P sky blue: "
        "both rods collinear through the origin, a platform singularity)."),
    "five_bar_fig5_errors": (ft.plot_errors, "Fig. 5",
        "System errors |eta_i(t)| on a log scale, from the off-manifold start."),
    "five_bar_fig7_histories": (ft.plot_histories, "(as Fig. 7, for the five-bar)",
        "s, d_ii, joint angles and speeds against time, every event marked."),
}  # fmt: skip
HEXA = {
    "hexa_fig7_histories": (ft.plot_histories, "Fig. 7",
        "s, the diagonal elements d_ii, joint angles and joint speeds; each S1 passage marked."),
    "hexa_fig4_frames": (ft.plot_frames, "(as Fig. 4, 3-D)",
        "Stroboscopic frames of the HEXA-type robot; the singular chains at the events."),
    "hexa_fig5_errors": (ft.plot_errors, "(as Fig. 5)", "System errors |eta_i(t)|."),
}  # fmt: skip


class Steps:
    """Progress on stderr: one line per step with its number and the time so far."""

    def __init__(self, total: int):
        self.total, self.done, self.start = total, 0, time.perf_counter()

    def __call__(self, what: str) -> None:
        self.done += 1
        elapsed = time.perf_counter() - self.start
        print(f"[{self.done:>2}/{self.total}] {elapsed:6.1f} s  {what}", file=sys.stderr,
              flush=True)  # fmt: skip


def track_figures(ex, table: dict, figdir: Path, step=None) -> list[tuple[str, str, str]]:
    made = []
    for stem, (func, fig_no, caption) in table.items():
        if step:
            step(f"drawing {stem}.png")
        func(ex.mechanism, ex.path, ex.track, figdir / f"{stem}.png")
        made.append((stem, fig_no, caption))
    return made


def extra_figures(five, hexa, figdir: Path, gif: bool, step=None) -> list[tuple[str, str, str]]:
    step = step or (lambda what: None)
    m, p = five.mechanism, five.path
    step("mapping the five-bar's workspace (400-node grid) and the other pictures")
    wmap = workspace.workspace_map(m, resolution=400)
    start = (p.gamma(five.scenario.q0[0]), five.scenario.q0[1:])
    plot_map(wmap, m, figdir / "five_bar_map.png", path=p,
             events=events_for_map(m, p, five.classify), start=start)  # fmt: skip
    plot_classify_path(m, p, five.classify, figdir / "five_bar_classify_path.png")
    plot_classify_measures(m, p, five.classify, figdir / "five_bar_classify_measures.png")
    plot_classify_measures(hexa.mechanism, hexa.path, hexa.classify,
                           figdir / "hexa_classify_measures.png")  # fmt: skip
    plot_overview(m, p, five.track, figdir / "five_bar_overview.png")
    made = [
        ("five_bar_overview", "README picture", "The five-bar run in one picture."),
        ("five_bar_map", "(scp map)", "Reachable region per working mode, det J_theta = 0 and "
         "det D_p phi = 0 loci, the paper's line and classify's events."),
        ("five_bar_classify_path", "(scp classify --plot)", "Events along the path."),
        ("five_bar_classify_measures", "(scp classify --plot)",
         "Scale-free measures along the traced curve with the tolerances."),
        ("hexa_classify_measures", "(scp classify --plot)", "The same for the HEXA-type run."),
    ]  # fmt: skip
    if gif:
        step("animating the five-bar run (70 frames)")
        animate(m, p, five.track.t, five.track.q, figdir / "five_bar_run.gif",
                events=paper_claims.events(five), fps=10, frames=70)  # fmt: skip
        made.append(("five_bar_run", "(scp animate)", "The run as an animation."))
    return made


def table(rows) -> list[str]:
    lines = ["| the paper says | the tool measures | verdict |", "|---|---|---|"]
    for said, measured, verdict in rows:
        lines.append(f"| {_cell(said)} | {_cell(measured)} | {_cell(verdict)} |")
    return lines


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def figures_md(made, ext=".png") -> list[str]:
    lines = []
    for stem, fig_no, caption in made:
        suffix = ".gif" if stem.endswith("_run") else ext
        lines += [f"**{fig_no}** - {caption}", "", f"![{fig_no}](figures/{stem}{suffix})", ""]
    return lines


def report(five, hexa, five_figs, hexa_figs, extra) -> str:
    lines = [
        "# Reproduction of the paper's simulations",
        "",
        "Generated by `python scripts/reproduce.py` (sccli "
        f"{__version__}) from real runs of the built-in scenarios `five_bar_paper` and "
        "`hexa_paper`: each statement the paper makes about its simulations (section 6) "
        "with the value the tool measures beside it, and the figures next to the paper's "
        "figure numbers. Do not edit by hand; re-run the script.",
        "",
        "## Five-bar (section 6.1)",
        "",
        f"Scenario `five_bar_paper`: {five.path.describe()}; {five.run.duration:g} s at "
        f"{five.run.rate:g} Hz; trace: {five.classify.message}.",
        "",
        *table(paper_claims.five_bar_rows(five)),
        "",
        *figures_md(five_figs),
        "## HEXA (section 6.2)",
        "",
        f"Scenario `hexa_paper`: {hexa.path.describe()}; {hexa.run.duration:g} s at "
        f"{hexa.run.rate:g} Hz. The geometry is the HEXA-type 6-RUS of docs/mechanisms.md, not "
        "the paper's (its dimensions are in references we do not have).",
        "",
        *table(paper_claims.hexa_rows(hexa)),
        "",
        *figures_md(hexa_figs),
        "## Other pictures of the same runs",
        "",
        *figures_md(extra),
    ]
    return "\n".join(lines).rstrip() + "\n"


def main(out: Path, gif: bool = True) -> Path:
    figdir = out / "figures"
    step = Steps(2 + len(FIVE_BAR) + len(HEXA) + 1 + gif + 1)
    step("classifying and tracking five_bar_paper")
    five = paper_claims.run_example("five_bar_paper")
    step("classifying and tracking hexa_paper")
    hexa = paper_claims.run_example("hexa_paper")
    five_figs = track_figures(five, FIVE_BAR, figdir, step)
    hexa_figs = track_figures(hexa, HEXA, figdir, step)
    extra = extra_figures(five, hexa, figdir, gif, step)
    target = out / "reproduction.md"
    step(f"writing {target}")
    write_atomic(target, report(five, hexa, five_figs, hexa_figs, extra))
    return target


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=HERE.parent / "docs")
    parser.add_argument("--no-gif", action="store_true", help="Skip the animation.")
    args = parser.parse_args()
    print(f"wrote {main(args.out, gif=not args.no_gif)}")
