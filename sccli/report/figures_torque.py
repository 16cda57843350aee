"""The torque figure of ``scp track --dynamics --plot``: ``s(t)`` above the actuator efforts.

When the peak exceeds :data:`SPREAD` times the median ``|tau|`` the efforts are drawn on a
symmetric-log axis (linear within the median), so that the bounded efforts through S1 and
the growth near a platform singularity show on one figure (the curves bend where they cross
into the linear band: a property of the axis, not of the torques); every event is marked.
"""

from __future__ import annotations

import numpy as np

from sccli.report import style
from sccli.report.figures_track import _kind_lines, _mark_times, _save, event_dicts, title_pad
from sccli.report.torques import unit

#: Peak over median ``|tau|`` above which the effort axis is symmetric-log.
SPREAD = 100.0


def plot_torques(mechanism, path, run, torques, verdicts, out, fmt=None, title=None):
    """``s(t)`` and ``tau_i(t)`` with the run's events marked; returns a figure record.

    ``verdicts`` (one per event, :func:`sccli.dynamics.verdict.verdicts`) are kept in the
    record's ``events`` with their feasibility.
    """
    t, s, tau = np.asarray(run.t), np.asarray(run.q)[:, 0], torques.tau
    fig, axes = style.new_figure(2, 1, size=(8.0, 6.0), sharex=True)
    axes = axes[:, 0]
    axes[0].plot(t, s, color=style.OKABE_ITO["black"])
    axes[0].set_ylabel("s (m)")
    for i in range(tau.shape[1]):
        axes[1].plot(t, tau[:, i], label=f"tau_{i + 1}", lw=1.0)
    finite = np.abs(tau[np.isfinite(tau)])
    linear = float(np.median(finite)) if finite.size and np.median(finite) > 0 else 1.0
    wide = finite.size and finite.max() > SPREAD * linear
    if wide:
        axes[1].set_yscale("symlog", linthresh=linear)
    axes[1].set_ylabel(f"tau_i ({unit(mechanism)})" + (", symlog" if wide else ""))
    axes[1].axhline(0.0, color=style.GREY, lw=0.8)
    axes[1].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7)
    events = event_dicts(run.events)
    marked = _mark_times(list(axes), events)
    axes[0].legend(handles=_kind_lines(events), loc="upper left", bbox_to_anchor=(1.01, 1.0),
                   fontsize=7)  # fmt: skip
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(title or style.title(mechanism, path, "actuator efforts"), fontsize=9,
                      pad=title_pad(axes[0]))  # fmt: skip
    for mark, v in zip(marked, verdicts, strict=False):
        mark["feasible"] = v.feasible
    fig.tight_layout()
    return _save(fig, out, fmt, marked)
