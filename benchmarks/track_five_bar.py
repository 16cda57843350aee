"""``scp track five_bar_paper``'s computation: 14 s at 1 kHz RK4; target <= 0.5 s (issue 5).

Usage: ``python benchmarks/track_five_bar.py [SCENARIO]``; prints the median of 5 runs of
:func:`sccli.motion.track.track` and of its integration alone.
"""

from __future__ import annotations

import sys

from timing import median_seconds  # noqa: E402

from sccli.motion.fused import UnpackedField, closed_loop
from sccli.motion.integrate import rk4
from sccli.motion.kernels import point_kernel
from sccli.motion.track import track
from sccli.spec import load_scenario


def main(name="five_bar_paper"):
    s = load_scenario(name)
    m, run = s.mechanism, s.track_settings
    field = closed_loop(m, s.path, run.b, run.gain, run.normalize)
    whole = median_seconds(lambda: track(m, s.path, s.q0, run))
    loop = median_seconds(lambda: rk4(field, s.q0, run.duration, run.rate))
    evals = 4 * round(run.duration * run.rate)
    fused = isinstance(field, UnpackedField)
    kind = "fused field" if fused else point_kernel(m, s.path).__qualname__.split(".")[0]
    print(f"{name}: {run.duration:g} s at {run.rate:g} Hz RK4 ({kind})")
    print(f"  track(): {whole:.3f} s (median of 5);  RK4 loop alone: {loop:.3f} s")
    print(f"  {1e6 * loop / evals:.2f} us per evaluation of eq. 19 ({evals} evaluations)")


if __name__ == "__main__":
    main(*sys.argv[1:])
