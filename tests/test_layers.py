"""The layering of the package (see sccli/__init__.py): math modules never import the CLI,
reports or specs, and importing the command line loads none of the heavy libraries."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "sccli"
UPPER = ("sccli.cli", "sccli.report", "sccli.spec")
MATH_LAYERS = ("core", "mechanisms", "curve", "motion", "batch", "kernels", "branches", "dynamics")
MATH = sorted(
    p for layer in MATH_LAYERS for p in (PACKAGE / layer).glob("*.py") if p.name != "__init__.py"
)


def imported(path: Path) -> set[str]:
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


def test_package_root_holds_only_the_entry_points():
    assert sorted(p.name for p in PACKAGE.glob("*.py")) == ["__init__.py", "__main__.py"]


@pytest.mark.parametrize("path", MATH, ids=lambda p: p.relative_to(PACKAGE).as_posix())
def test_math_modules_do_not_import_upper_layers(path):
    bad = sorted(n for n in imported(path) if n.startswith(UPPER))
    assert not bad, f"{path.name} imports {bad}"
    source = path.read_text()
    assert "print(" not in source and "open(" not in source


def test_cli_import_stays_light():
    code = (
        "import sys, sccli.cli; "
        "print(sorted(m for m in ('matplotlib', 'scipy', 'sympy') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
