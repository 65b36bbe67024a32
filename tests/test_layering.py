"""The layers of the README's layout section, held by reading every import (ast).

A module may import from its own layer or a lower one, never from a higher one; the library
(solver/) never imports the workflow, and the report formats without any physics.
"""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# Lowest first, as in the README: the first prefix that matches a module names its layer.
LAYERS = [
    ("base", ["solver.errors", "solver.io", "solver.provenance", "solver.manoeuvre_metrics",
              "solver.constants", "solver.variables"]),
    ("physics", ["solver.ice", "solver.dem", "solver.ship", "solver.flow"]),
    ("configuration", ["solver.config", "solver.schedule"]),
    ("coupling", ["solver.simulate"]),
    ("post-processing", ["solver.post"]),
    ("report", ["solver.report"]),
    ("interfaces", ["solver.cli", "solver.__main__", "workflow", "benchmarks"]),
]
PACKAGE_ROOT = "solver"   # its __init__ only sets BLAS threads: importable from any layer
PHYSICS = ("solver.ice", "solver.dem", "solver.ship", "solver.flow", "solver.simulate")


def layer_of(module: str) -> int:
    if module == PACKAGE_ROOT:
        return 0
    for rank, (_, prefixes) in enumerate(LAYERS):
        if any(module == p or module.startswith(p + ".") for p in prefixes):
            return rank
    raise KeyError(module)


def module_name(path: Path, root: Path = ROOT) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def imports_of(path: Path, root: Path = ROOT) -> set[str]:
    """The project modules `path` imports (absolute or relative, at any depth in the file)."""
    name = module_name(path, root)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            found.add(target)
            # `from solver import dem` imports the sub-package solver.dem
            found.update(f"{target}.{alias.name}" for alias in node.names
                         if (root / Path(*target.split("."), alias.name)).is_dir())
    return {m for m in found if m.split(".")[0] in ("solver", "workflow", "benchmarks")}


def sources() -> list[Path]:
    files = [*ROOT.glob("solver/**/*.py"), *ROOT.glob("workflow/**/*.py"), *ROOT.glob("benchmarks/*.py")]
    return sorted(files)


@pytest.mark.parametrize("path", sources(), ids=lambda p: str(p.relative_to(ROOT)))
def test_no_module_imports_from_a_higher_layer(path):
    own = layer_of(module_name(path))
    above = {m: LAYERS[layer_of(m)][0] for m in imports_of(path) if layer_of(m) > own}
    assert not above, f"{module_name(path)} ({LAYERS[own][0]}) imports from above: {above}"


def test_the_library_never_imports_the_workflow():
    offenders = {module_name(p): sorted(m for m in imports_of(p) if m.startswith("workflow"))
                 for p in ROOT.glob("solver/**/*.py")}
    assert not {k: v for k, v in offenders.items() if v}


def test_the_report_computes_no_physics():
    report = list(ROOT.glob("solver/report/**/*.py"))
    assert report, "solver/report/ holds the report"
    used = {module_name(p): sorted(m for m in imports_of(p) if m.startswith(PHYSICS)
                                   or m.startswith("solver.config"))
            for p in report}
    assert not {k: v for k, v in used.items() if v}


def test_every_project_module_has_a_layer():
    for path in sources():
        layer_of(module_name(path))
        for m in imports_of(path):
            layer_of(m)


def test_the_check_finds_an_upward_import(tmp_path):
    """The reader is not blind: relative and package imports of higher layers are seen."""
    (tmp_path / "solver" / "dem").mkdir(parents=True)
    (tmp_path / "solver" / "report").mkdir()
    probe = tmp_path / "solver" / "dem" / "probe.py"
    probe.write_text("def f():\n    from ..simulate import simulate_case\n\nfrom solver import report\n")
    found = imports_of(probe, tmp_path)
    assert {"solver.simulate", "solver.report"} <= found
    own = layer_of(module_name(probe, tmp_path))
    assert layer_of("solver.simulate") > own and layer_of("solver.report") > own


def test_the_workflows_parse_imports_no_warp():
    """What the Snakefile imports to plan a study (every Snakemake run parses it again, and
    on a cluster every job, twice) loads neither Warp nor the DEM's kernels: job
    priorities need only solver.dem.calibration's formulas, and Warp's import is a second."""
    rules = "\n".join(p.read_text() for p in [ROOT / "Snakefile",
                                               *(ROOT / "workflow" / "rules").glob("*.smk")])
    planned = sorted(set(re.findall(r"^\s*from (solver[\w.]*) import", rules, re.M)))
    assert "solver.schedule" in planned and "solver.config" in planned, planned
    code = (f"import sys\nfor m in {planned!r}: __import__(m)\n"
            "print(sorted(m for m in sys.modules if m == 'warp' or m.startswith('solver.dem.')))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                         text=True, check=True).stdout.strip()
    assert out == "['solver.dem.calibration']", out
