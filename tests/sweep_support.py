"""Small sweeps shared by the sweep tests (kept small: CI time and a 2-core machine)."""

from __future__ import annotations

import yaml

#: Six cases of the paper's five-bar: three line angles (a regular one, the S4 line at 90 deg
#: through both chains' full extension, the paper's 135 deg) x two start heights, the second
#: of which (y = -4 m, 4.1 m from each base) no chain reaches (an exit-2 case).
MIXED = {
    "scenario": "five_bar_paper",
    "vary": {"path.angle": ["30deg", "90deg", "135deg"], "path.start.1": [-1.5, -4.0]},
}


def angles(num: int, lo: float = 20.0, hi: float = 160.0) -> dict:
    """A one-parameter sweep of the paper's line angle (degrees)."""
    return {"scenario": "five_bar_paper",
            "vary": {"path.angle": {"from": f"{lo}deg", "to": f"{hi}deg", "num": num}}}  # fmt: skip


def write_sweep(folder, doc, name="sweep.yaml"):
    path = folder / name
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path
