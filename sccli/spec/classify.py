"""The scenario's ``classify:`` block: settings of ``scp classify``.

::

    classify:
      tol: 1.0e-6        # singular below (scale-free measures, see sccli.core.sc)
      near_tol: 0.1      # near-singular between tol and near_tol
      direction: +1      # +1 (towards increasing s), -1, or both
      max_arc: 100       # largest arc length traced per direction
      step: 0.1          # largest continuation step (arc length); default: automatic
"""

from __future__ import annotations

from sccli.core import sc
from sccli.spec.fields import Field
from sccli.spec.registry import keys

FIELDS = keys("classify")
#: Accepted spellings of ``direction`` -> +1, -1 or 0 (both).
DIRECTION_VALUES = {"+1": 1, "1": 1, "+": 1, "-1": -1, "-": -1, "both": 0}


def direction(f: Field) -> int:
    """``+1``, ``-1`` or ``both`` -> ``1``, ``-1`` or ``0``."""
    key = str(f.value).strip().lower()
    if isinstance(f.value, bool) or key not in DIRECTION_VALUES:
        raise f.error(f"expected +1, -1 or both, got {f.value!r}")
    return DIRECTION_VALUES[key]


def classify_settings(f: Field) -> dict:
    """Validated ``classify:`` settings: ``tol``, ``near_tol``, and those given of the rest."""
    f.mapping(FIELDS)
    tol, near = tolerances(f)
    out = {"tol": tol, "near_tol": near}
    if f.has("direction"):
        out["direction"] = direction(f["direction"])
    for key in ("max_arc", "step"):
        if f.has(key):
            out[key] = f[key].positive()
    return out


def tolerances(f: Field) -> tuple[float, float]:
    """``tol`` and ``near_tol`` from a ``classify`` block (defaults from :mod:`sccli.core.sc`)."""
    tol = f.get("tol", sc.TOL).positive()
    near = f.get("near_tol", sc.NEAR_TOL).positive()
    if near < tol:
        raise f["near_tol"].error(f"near_tol ({near:g}) must not be below tol ({tol:g})")
    return tol, near
