"""What the compiled RK4 loop records at each sample (its first stage: rod vectors, ``eta``,
``j_s``, ``d``) is what the samples' pass would compute there: evaluating a run's chunks
with the records gives the same bits as without, on every leg model and platform."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("numba")
from test_kernels import TRANSLATING, scenario  # noqa: E402

from sccli.kernels import batched  # noqa: E402
from sccli.kernels.integrate import compiled_rk4_chunks  # noqa: E402
from sccli.motion.track import _range_stop, _records  # noqa: E402

FIELDS = ("eta", "j_s", "d_theta", "d_pose", "known_nu")
MEASURES = ("theta", "s_chain", "s", "nu", "p", "p_det")


@pytest.mark.parametrize("name", sorted(TRANSLATING))
def test_a_run_evaluated_with_the_loops_records_is_the_same_bits(name, monkeypatch):
    monkeypatch.setenv("SCCLI_KERNELS", "numba")
    monkeypatch.setattr(batched, "loaded", lambda: True)
    s = scenario(name)
    chunks = compiled_rk4_chunks(
        s.mechanism, s.path, s.q0, s.track_settings, _range_stop(s.path), chunk=700
    )
    assert chunks is not None
    tail, used, total, count = None, 0, 0, 0
    for _, q in chunks:
        total, count = total + len(q), count + 1
        records = _records(chunks, 0 if tail is None else len(tail))
        rec, first, last = records
        if tail is not None:  # as track_stream joins them
            q = np.concatenate([tail, q])
        got = batched.evaluate(s.mechanism, s.path, q, records)
        ref = batched.evaluate(s.mechanism, s.path, q)
        for field in FIELDS:
            np.testing.assert_array_equal(getattr(got, field), getattr(ref, field), field)
        for field in MEASURES:
            np.testing.assert_array_equal(
                getattr(got.known_measures, field), getattr(ref.known_measures, field), field
            )
        if last > first:  # the records themselves: the linearization's numbers
            lin = batched.linearize(s.mechanism, s.path, q[first:last])
            np.testing.assert_array_equal(rec[: last - first, :, 3], lin.eta)
            np.testing.assert_array_equal(rec[: last - first, :, 4], lin.j_s)
        used += last - first
        tail = q[-2:]
    assert count > 1 and used >= total - count - 1  # recorded: all but each chunk's last


def test_the_float_loops_chunks_have_no_records():
    class Plain:
        pass

    assert _records(Plain(), 2) is None
