"""The package's own YAML files (the mechanism library, the built-in scenarios) are parsed
once per version of the file and read back from a marshal cache beside them: the same
documents as PyYAML's, re-parsed when the file changes, not used when torn or unwritable,
and a one-shot built-in run then imports no PyYAML."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from sccli.spec import yamlio
from sccli.spec.library import library_path
from sccli.spec.scenario import SCENARIO_DIR


def cache_of(path: Path) -> Path:
    return path.parent / "__pycache__" / f"{path.name}.{sys.implementation.cache_tag}.yc"


def test_every_built_in_document_is_the_parsed_one():
    files = [library_path(), *sorted(SCENARIO_DIR.glob("*.yaml"))]
    assert len(files) > 3
    for path in files:
        first, again = yamlio.read_builtin(path), yamlio.read_builtin(path)  # parse, cache
        assert first == again == yamlio.read_yaml(path), path.name


def test_a_changed_file_is_parsed_again(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("a: 1\nb: [1, 2]\n")
    assert yamlio.read_builtin(path) == {"a": 1, "b": [1, 2]}
    assert cache_of(path).is_file()
    path.write_text("a: 2\nb: [1, 2, 3]\n")  # another size (and time)
    assert yamlio.read_builtin(path) == {"a": 2, "b": [1, 2, 3]}
    path.write_text("a: 3\nb: [1, 2, 3]\n")  # the same size, another time
    os.utime(path, ns=(2, 2))
    assert yamlio.read_builtin(path) == {"a": 3, "b": [1, 2, 3]}


def test_a_torn_or_foreign_cache_is_not_used(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("x: [1.5, null, true]\n")
    yamlio.read_builtin(path)
    cache_of(path).write_bytes(cache_of(path).read_bytes()[:7])  # torn
    assert yamlio.read_builtin(path) == {"x": [1.5, None, True]}
    cache_of(path).write_bytes(b"not marshal at all")
    assert yamlio.read_builtin(path) == {"x": [1.5, None, True]}
    assert yamlio.read_builtin(path) == {"x": [1.5, None, True]}  # rewritten, read back


def test_an_unwritable_folder_or_an_unmarshallable_document_parses_every_time(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("when: 2026-12-16\n")  # a YAML timestamp: a datetime.date
    first = yamlio.read_builtin(path)
    assert first == yamlio.read_yaml(path)
    assert not cache_of(path).exists()
    (tmp_path / "__pycache__").write_text("a file where the cache folder would be")
    other = tmp_path / "t.yaml"
    other.write_text("k: v\n")
    assert yamlio.read_builtin(other) == {"k": "v"}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["__pycache__", "s.yaml", "t.yaml"]


PROBE = """
import json, sys
sys.argv = ["scp", "track", "five_bar_paper", "-q", "--out", sys.argv[1]]
from sccli.cli import main
code = 0
try:
    main()
except SystemExit as e:
    code = e.code
print(json.dumps([code, sorted(m for m in sys.modules if m == "yaml" or m.startswith("yaml."))]))
"""


def test_a_built_in_run_imports_no_yaml_once_cached(tmp_path):
    for path in (library_path(), SCENARIO_DIR / "five_bar_paper.yaml"):
        yamlio.read_builtin(path)
    run = subprocess.run([sys.executable, "-c", PROBE, str(tmp_path / "out")],
                         capture_output=True, text=True, check=True)  # fmt: skip
    code, loaded = json.loads(run.stdout.strip().splitlines()[-1])
    assert code in (0, None) and (tmp_path / "out" / "trajectory.csv").is_file()
    assert loaded == []
