"""The JUnit XML report of ``scp check``: one test case per scenario and gate.

The layout CI servers read (Jenkins, GitLab, GitHub test reporters): ``<testsuites>`` with
one ``<testsuite name="scp check">``, a ``<testcase classname=SCENARIO name=GATE time=...>``
per outcome, holding ``<failure>`` for a failed gate, ``<error>`` for one that could not be
decided (bad input, a run that did not complete) and ``<system-out>`` with the reason.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from sccli.check.gates import ERROR, FAIL


def junit_xml(checks, suite: str = "scp check") -> str:
    """The XML text of the report of ``checks`` (a list of ScenarioCheck)."""
    cases = [(c, o) for c in checks for o in c.outcomes]
    counts = {
        "tests": str(len(cases)),
        "failures": str(sum(o.status == FAIL for _, o in cases)),
        "errors": str(sum(o.status == ERROR for _, o in cases)),
        "skipped": "0",
        "time": f"{sum(c.seconds for c in checks):.3f}",
    }
    root = ET.Element("testsuites", {"name": suite, **counts})
    node = ET.SubElement(root, "testsuite", {"name": suite, **counts})
    for check, outcome in cases:
        share = check.seconds / len(check.outcomes)
        case = ET.SubElement(node, "testcase", {
            "classname": check.name, "name": outcome.gate, "file": check.source,
            "time": f"{share:.3f}",
        })  # fmt: skip
        if outcome.status in (FAIL, ERROR):
            kind = "failure" if outcome.status == FAIL else "error"
            ET.SubElement(
                case, kind, {"message": outcome.message, "type": outcome.gate}
            ).text = outcome.message
        else:
            ET.SubElement(case, "system-out").text = outcome.message
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, "unicode") + "\n"
