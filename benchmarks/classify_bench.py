"""Speed of ``scp classify`` (issue 4 targets, development machine).

* compute time of :func:`sccli.curve.classify.classify` on ``five_bar_paper`` (median of 5 after one
  warm-up run; target <= 0.1 s) and on ``hexa_paper`` when that scenario is built in
  (target <= 0.5 s);
* end-to-end wall time of ``scp classify five_bar_paper`` in a fresh process (median of 5;
  target <= 1.5 s);
* speed ratio against ``classify_baseline.py`` (solve_ivp on ``qdot = nu`` at rtol=1e-10 with
  nu_0 = 0 bracketed; target >= 5x) and the S1 location errors of both against the
  independent ``|p(s) - B_i| = l + m`` values.

    python benchmarks/classify_bench.py
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from classify_baseline import baseline, extension_s  # noqa: E402
from timing import median_seconds as median_time  # noqa: E402

from sccli.curve.classify import classify  # noqa: E402
from sccli.spec import known_scenarios, load_scenario  # noqa: E402


def main() -> None:
    scen = load_scenario("five_bar_paper")
    truth = extension_s(scen)

    def ours():
        return classify(scen.mechanism, scen.path, scen.q0)

    t_ours = median_time(ours)
    r = ours()
    s1 = [e for e in r.events if e.kind == "S1"]
    err_ours = max(abs(e.s - truth[e.chains[0]]) for e in s1)
    print(
        f"classify five_bar_paper: median {t_ours * 1e3:.1f} ms (target <= 100 ms); "
        f"{len(r.events)} events, status {r.status}, max S1 |s - s_true| = {err_ours:.1e}"
    )

    t_base = median_time(lambda: baseline(scen))
    ev = baseline(scen)
    err_base = max(min(abs(y[0] - s) for s in truth.values()) for y in ev)
    print(
        f"baseline solve_ivp rtol=1e-10: median {t_base * 1e3:.1f} ms; {len(ev)} S1 found "
        f"(no S2, no classification), max |s - s_true| = {err_base:.1e}"
    )
    print(
        f"speed ratio baseline / classify: {t_base / t_ours:.1f}x (target >= 5x); "
        f"accuracy {'equal or better' if err_ours <= err_base else 'WORSE'}"
    )

    if "hexa_paper" in known_scenarios():
        hexa = load_scenario("hexa_paper")
        t_hexa = median_time(lambda: classify(hexa.mechanism, hexa.path, hexa.q0))
        rh = classify(hexa.mechanism, hexa.path, hexa.q0)
        kinds = [e.label for e in rh.events]
        print(f"classify hexa_paper: median {t_hexa * 1e3:.1f} ms (target <= 500 ms); {kinds}")
    else:
        print("classify hexa_paper: scenario not built in yet (issue 3), skipped")

    scp = Path(sys.executable).with_name("scp")
    cmd = [str(scp)] if scp.exists() else [sys.executable, "-m", "sccli"]
    env = dict(os.environ, COLUMNS="120")
    walls = []
    for _ in range(5):
        t0 = time.perf_counter()
        subprocess.run([*cmd, "classify", "five_bar_paper"], check=True, env=env,
                       stdout=subprocess.DEVNULL)  # fmt: skip
        walls.append(time.perf_counter() - t0)
    print(
        f"scp classify five_bar_paper end-to-end: median {statistics.median(walls):.2f} s "
        f"(target <= 1.5 s)"
    )


if __name__ == "__main__":
    main()
