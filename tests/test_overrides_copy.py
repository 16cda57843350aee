"""The fast document copy and the memo of assignments that ``load_variants`` uses give what
``copy.deepcopy`` and :func:`parse_assignment` give."""

import copy
import datetime

import pytest

from sccli.spec.fields import SpecError
from sccli.spec.overrides import Assignments, apply_overrides, copy_document, parse_assignment
from sccli.spec.yamlio import parse_yaml

DOC = """
name: demo
path: {kind: line, start: [0.1, -1.5], angle: 120deg}
start: {theta: [1.0, 2.0]}
legs: [{rod: 1.0, arm: [0.5, 0.25]}, {rod: 2.0, arm: [0.5, 0.25]}]
when: 2026-12-16
"""

ALIASED = """
arm: &arm [0.5, 0.25]
legs: [{arm: *arm}, {arm: *arm}]
"""


def test_copy_equals_deepcopy_and_is_independent():
    doc = parse_yaml(DOC, "doc")
    got = copy_document(doc)
    assert got == copy.deepcopy(doc)
    got["path"]["start"][0] = 9.0
    got["legs"][1]["arm"].append(1.0)
    assert doc["path"]["start"][0] == 0.1 and doc["legs"][1]["arm"] == [0.5, 0.25]
    assert isinstance(got["when"], datetime.date)


def test_aliased_nodes_stay_shared_as_deepcopy_keeps_them():
    doc = parse_yaml(ALIASED, "doc")
    assert doc["legs"][0]["arm"] is doc["legs"][1]["arm"]  # the loader shares aliased nodes
    fast, slow = copy_document(doc), copy.deepcopy(doc)
    for d in (fast, slow):
        d["arm"][0] = 7.0
    assert fast == slow and fast["legs"][1]["arm"][0] == 7.0
    assert doc["arm"][0] == 0.5


def test_overrides_on_an_aliased_document_as_before():
    doc = parse_yaml(ALIASED, "doc")
    got = apply_overrides(doc, ["arm.0=3.0"])
    want = copy.deepcopy(doc)
    want["arm"][0] = 3.0  # what assigning into the deep copy did before
    assert got == want and got["legs"][0]["arm"][0] == 3.0


@pytest.mark.parametrize("text", ["path.start=[0.2, -1.5]", "path.angle=101.4deg", "a.b=3",
                                  "a.b=", "a.b=: not yaml {", "a.0.b=null"])  # fmt: skip
def test_memo_gives_what_parse_gives_with_own_copies(text):
    parse = Assignments()
    first, second = parse(text), parse(text)
    assert first == parse_assignment(text) == second
    if isinstance(first[1], list):
        first[1].append("changed")
        assert parse(text) == parse_assignment(text)


def test_memo_raises_for_a_bad_assignment_every_time():
    parse = Assignments()
    for _ in range(2):
        with pytest.raises(SpecError, match="expected key=value"):
            parse("no equals sign")
