"""The batch core gives what one-by-one runs give, case by case, and survives broken cases."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from sccli.batch import Outcome, classify_many, track_many
from sccli.curve.classify import Settings, classify
from sccli.motion.track import track
from sccli.spec.fields import SpecError
from sccli.spec.scenario import load_scenario
from sccli.spec.variants import load_variants

VARIATIONS = [
    ["path.angle=135deg"],
    ["path.angle=100deg", "path.start=[0.1, -1.4]"],
    ["path.angle=60deg"],
    ["path.angle=170deg", "start.theta=[-80deg, -100deg]"],
]


def _same_events(a, b):
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        assert (x.kind, x.relation, x.near, x.chains) == (y.kind, y.relation, y.near, y.chains)
        np.testing.assert_array_equal(x.q, y.q)
        assert x.arc == y.arc


def test_variants_equal_scenarios_loaded_one_by_one():
    variants = load_variants("five_bar_paper", VARIATIONS)
    for sets, v in zip(VARIATIONS, variants, strict=True):
        one = load_scenario("five_bar_paper", sets)
        np.testing.assert_array_equal(v.q0, one.q0)
        assert v.classify_options == one.classify_options
        assert v.path.describe() == one.path.describe()


def test_variants_share_a_mechanism_only_where_its_block_is_equal():
    """Variants of the path or start share one (immutable) mechanism and dynamics model; a
    variant of the mechanism gets its own, equal to the one a one-by-one load builds."""
    sets = [*VARIATIONS[:2], ["mechanism.legs.0.rod=1.2"], ["payload.mass=2"]]
    variants = load_variants("five_bar_paper", sets)
    assert variants[0].mechanism is variants[1].mechanism
    assert variants[0].dynamics is variants[1].dynamics
    assert variants[2].mechanism is not variants[0].mechanism
    assert variants[3].mechanism is variants[0].mechanism
    assert variants[3].dynamics is not variants[0].dynamics
    for sets_, v in zip(sets, variants, strict=True):
        one = load_scenario("five_bar_paper", sets_)
        assert repr(v.mechanism) == repr(one.mechanism)
        assert repr(v.dynamics) == repr(one.dynamics)
        np.testing.assert_array_equal(v.q0, one.q0)


def test_variants_share_run_settings_only_where_the_run_block_is_equal():
    sets = [*VARIATIONS[:2], ["run.duration=3"], ["run.b=2"]]
    variants = load_variants("five_bar_paper", sets)
    assert variants[0].track_settings is variants[1].track_settings
    assert variants[2].track_settings is not variants[0].track_settings
    for sets_, v in zip(sets, variants, strict=True):
        assert repr(v.track_settings) == repr(load_scenario("five_bar_paper", sets_).track_settings)
    assert variants[2].track_settings.duration == 3.0


def test_a_bad_run_variant_fails_on_its_own_every_time():
    variants = load_variants("five_bar_paper", [["run.rate=-1"], [], ["run.rate=-1"]])
    assert isinstance(variants[0], SpecError) and isinstance(variants[2], SpecError)
    assert str(variants[0]) == str(variants[2]) and "rate" in str(variants[0])
    assert not isinstance(variants[1], SpecError)


def test_a_bad_variant_yields_its_error_and_the_others_still_load():
    variants = load_variants("five_bar_paper", [["path.angle=banana"], []], sets=["run.b=1"])
    assert isinstance(variants[0], SpecError) and "path.angle" in str(variants[0])
    assert not isinstance(variants[1], SpecError)


def test_classify_many_equals_classify_event_by_event():
    variants = load_variants("five_bar_paper", VARIATIONS)
    done = []
    outcomes = classify_many(variants, progress=done.append)
    assert done == list(range(1, len(variants) + 1))
    for v, o in zip(variants, outcomes, strict=True):
        ref = classify(v.mechanism, v.path, v.q0, Settings(**v.classify_options))
        assert (o.status, o.message) == (ref.status, ref.message)
        assert o.exit_code == (0 if ref.success else 3)
        _same_events(o.result.events, ref.events)
        np.testing.assert_array_equal(o.result.curve.q, ref.curve.q)


def test_track_many_equals_track():
    variants = load_variants("five_bar_paper", VARIATIONS[:2], sets=["run.duration=2"])
    for v, o in zip(variants, track_many(variants), strict=True):
        tol, near = v.tolerances
        ref = track(v.mechanism, v.path, v.q0, v.track_settings, tol, near)
        assert (o.status, o.exit_code) == (ref.status, 0 if ref.success else 3)
        np.testing.assert_array_equal(o.result.q, ref.q)
        assert [e.to_dict() for e in o.result.events] == [e.to_dict() for e in ref.events]


def test_a_case_that_raises_becomes_exit_3_and_the_batch_goes_on():
    good = load_scenario("five_bar_paper")
    broken = SimpleNamespace(
        name="broken", mechanism=None, path=None, q0=None, classify_options={},
        track_settings=None, tolerances=(1e-6, 0.1),
    )  # fmt: skip
    outcomes = classify_many([broken, good])
    assert outcomes[0].exit_code == 3 and outcomes[0].result is None
    assert "broken" in outcomes[0].message
    assert isinstance(outcomes[1], Outcome) and outcomes[1].status == "closed"
