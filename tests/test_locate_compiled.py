"""The compiled location loops (:mod:`sccli.kernels.locate`) against the Python loops of
:class:`sccli.core.locate.Param` on the same parametrisations and the same point evaluations:
pieces of every translating built-in's traced curve, and ``track``'s samples in time.

Both run Brent's methods step for step on the same values, so every located ``tau`` and point
is the same to the last bit here; the tests allow a few units in the last place (another libm
may round a power differently), far below the location tolerance (1e-10).
"""

from __future__ import annotations

import numpy as np
import pytest

from sccli.core import locate
from sccli.core.locate import XTOL

pytest.importorskip("numba")
from test_kernels import TRANSLATING, scenario  # noqa: E402

from sccli.curve.events import python_param  # noqa: E402
from sccli.curve.trace import Curve, Piece, Stepper, start_sigma  # noqa: E402
from sccli.kernels.locate import hermite_param  # noqa: E402
from sccli.kernels.model import model  # noqa: E402
from sccli.kernels.trace import for_curve  # noqa: E402
from sccli.motion.passages import hermite_value  # noqa: E402
from sccli.motion.track import track  # noqa: E402

#: Agreement of located parameters and points: a few units in the last place.
ULPS = 1e-15


def traced(s, steps: int = 40):
    """Samples of the curve through the scenario's start, on the compiled evaluations."""
    curve = Curve(s.mechanism, s.path, s.q0, compiled=for_curve)
    u0, ok, _, _ = curve.newton(curve.to_u(s.q0))
    assert ok
    first = curve.sample(u0, 0.0, None, sign=start_sigma(curve, u0, 1))
    stepper = Stepper(curve, first, 0.5 * curve.length)
    out = [first]
    for _ in range(steps):
        b, _ = stepper.advance()
        if b is None:
            break
        out.append(b)
    return curve, out


def pair(curve, pieces):
    """The compiled and the Python parametrisation of the same pieces (fresh caches)."""
    fresh = [Piece(curve, p.a, p.b) for p in pieces]
    return curve.compiled.param(pieces), python_param(curve, fresh)


def agree(fast, slow, tau_fast, tau_slow):
    np.testing.assert_allclose(tau_fast, tau_slow, rtol=ULPS, atol=ULPS)
    np.testing.assert_allclose(fast.point(tau_fast), slow.point(tau_slow), rtol=ULPS, atol=ULPS)


@pytest.mark.parametrize("name", sorted(TRANSLATING))
def test_minima_on_two_pieces_agree(name):
    curve, samples = traced(scenario(name))
    checked = 0
    for a, mid, b in zip(samples, samples[1:], samples[2:], strict=False):
        fast, slow = pair(curve, [Piece(curve, a, mid), Piece(curve, mid, b)])
        for test in ("s", "nu", "p"):
            start = (0.0, float(getattr(mid.m, test)))
            if not np.isfinite(start[1]):
                continue  # p of a non-square D_p phi
            agree(fast, slow, fast.minimum(test, start, XTOL), slow.minimum(test, start, XTOL))
            checked += 1
    assert checked >= 20


@pytest.mark.parametrize("name", sorted(TRANSLATING))
def test_roots_on_a_piece_agree(name):
    """Every test function on every piece: a bracketed root, or the end nearer zero."""
    curve, samples = traced(scenario(name))
    for a, b in zip(samples, samples[1:], strict=False):
        for test in ("nu0", "nu_chord", "p_det"):
            fast, slow = pair(curve, [Piece(curve, a, b)])
            agree(fast, slow, fast.root(test, XTOL), slow.root(test, XTOL))


def test_a_located_root_is_a_zero_of_its_test_function():
    """On the paper's five-bar the tracer crosses S1 points: there nu_0 = 0 at the root."""
    curve, samples = traced(scenario("five_bar_paper"), steps=60)
    crossings = [(a, b) for a, b in zip(samples, samples[1:], strict=False) if a.nu0 * b.nu0 < 0]
    assert crossings
    for a, b in crossings:
        fast, _ = pair(curve, [Piece(curve, a, b)])
        tau = fast.root("nu0", 1e-13)
        assert 0 < tau < 1
        scale = max(abs(a.nu0), abs(b.nu0))
        assert abs(locate.nu0(fast.at(tau))) <= 1e-9 * scale


def test_touch_refines_the_paper_five_bars_platform_touches():
    """The five-bar's elbow circles touch (p_det has double zeros): both loops refine the
    minimum of p to the same root of p_det's slope."""
    curve, samples = traced(scenario("five_bar_paper"), steps=60)
    touched = 0
    for a, mid, b in zip(samples, samples[1:], samples[2:], strict=False):
        if not (mid.m.p < a.m.p and mid.m.p <= b.m.p):
            continue
        fast, slow = pair(curve, [Piece(curve, a, mid), Piece(curve, mid, b)])
        start = (0.0, float(mid.m.p))
        tau = fast.minimum("p", start, XTOL)
        agree(fast, slow, tau, slow.minimum("p", start, XTOL))
        agree(fast, slow, fast.touch(tau, XTOL), slow.touch(tau, XTOL))
        touched += fast.touch(tau, XTOL) != tau
    assert touched >= 1


@pytest.mark.parametrize("name", ["five_bar_paper", "hexa_paper", "delta_line"])
def test_hermite_location_in_time_agrees(name, monkeypatch):
    monkeypatch.setenv("SCCLI_KERNELS", "numba")
    s = scenario(name)
    r = track(s.mechanism, s.path, s.q0, s.track_settings, *s.tolerances)
    t, q, qdot = r.t, r.q, r.qdot
    m = model(s.mechanism, s.path)
    assert m is not None
    from sccli.core import sc

    def one(x):
        return sc.linearize(s.mechanism, s.path, x)

    def interval(tau):
        return min(max(int(np.searchsorted(t, tau, side="right")) - 1, 0), len(t) - 2)

    def point(tau):
        return hermite_value(t, q, qdot, interval(tau), tau)

    for k in np.linspace(1, len(t) - 2, 25).astype(int):
        fast = hermite_param(m, one, t, q, qdot, k - 1, k + 1)
        slow = locate.Param(point, one, t[k - 1], t[k + 1])
        for test in ("s", "nu", "p"):
            start = (float(t[k]), float(getattr(sc.measures(one(q[k])), test)))
            if np.isfinite(start[1]):
                tf, ts = fast.minimum(test, start, 1e-10), slow.minimum(test, start, 1e-10)
                agree(fast, slow, tf, ts)
        fast = hermite_param(m, one, t, q, qdot, k, k + 1)
        slow = locate.Param(point, one, t[k], t[k + 1])
        for test in ("nu0", "p_det"):
            agree(fast, slow, fast.root(test, 1e-13), slow.root(test, 1e-13))
