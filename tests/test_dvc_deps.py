"""Every project module a DVC stage's command imports (directly or through other project modules,
imports inside functions included) is among that stage's ``deps`` (a file or a folder above it), so
`dvc repro` reruns a stage whenever code it runs changes."""

import ast
import re
from pathlib import Path

import pytest
import yaml

from tests.conftest import ROOT

pytestmark = pytest.mark.unit


STAGES = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]


def module_file(name: str) -> Path | None:
    """The file of a project module ``pipeline.x.y`` / ``stages.x`` (a package: its __init__)."""
    base = ROOT / Path(*name.split("."))
    for f in (base.with_suffix(".py"), base / "__init__.py"):
        if f.is_file():
            return f
    return None


def imports_of(f: Path) -> set[str]:
    """Project modules imported anywhere in ``f`` (``from pipeline.cli import x`` also names
    ``pipeline.cli.x`` when that is a module)."""
    out: set[str] = set()
    pkg = ".".join(f.relative_to(ROOT).with_suffix("").parts[:-1])
    for node in ast.walk(ast.parse(f.read_text())):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            mod = node.module or ""
            if node.level:  # relative import
                mod = ".".join([*pkg.split(".")[: len(pkg.split(".")) - node.level + 1], mod]).strip(".")
            names = [mod, *(f"{mod}.{a.name}" for a in node.names)]
        else:
            continue
        for n in names:
            if n.split(".")[0] in ("pipeline", "stages"):
                parts = n.split(".")
                for k in range(1, len(parts) + 1):  # a module imports its packages' __init__ too
                    if module_file(".".join(parts[:k])):
                        out.add(".".join(parts[:k]))
    return out


def closure(module: str) -> set[Path]:
    seen: set[str] = set()
    todo = [module]
    while todo:
        m = todo.pop()
        if m in seen or module_file(m) is None:
            continue
        seen.add(m)
        todo += sorted(imports_of(module_file(m)))
    return {module_file(m).relative_to(ROOT) for m in seen}


def covered(f: Path, deps: list[str]) -> bool:
    return any(str(f) == d or str(f).startswith(d.rstrip("/") + "/") for d in deps)


@pytest.mark.parametrize("stage", sorted(STAGES))
def test_stage_deps_cover_its_imports(stage):
    spec = STAGES[stage]
    m = re.search(r"python -m (stages\.\w+)", spec["cmd"])
    assert m, f"{stage}: cmd is not `python -m stages.<module>`"
    deps = [d for d in spec.get("deps", []) if isinstance(d, str)]
    missing = sorted(str(f) for f in closure(m.group(1)) if not covered(f, deps))
    assert not missing, f"{stage}: dvc.yaml deps miss modules its command imports: {missing}"


def test_the_robot_is_a_dep_of_every_stage_that_loads_it():
    for stage, spec in STAGES.items():
        files = closure(re.search(r"python -m (stages\.\w+)", spec["cmd"]).group(1))
        if Path("pipeline/robot/model.py") in files:
            assert "pipeline/assets/onelegjump.xml" in spec["deps"] or "pipeline/assets" in spec["deps"], (
                stage
            )


def test_the_check_sees_a_dropped_dep():
    """The check can fail: without the folder pipeline/sim, train_flight's deps miss a module it imports."""
    spec = STAGES["train_flight"]
    assert covered(Path("pipeline/sim/batch.py"), spec["deps"])
    deps = [d for d in spec["deps"] if d != "pipeline/sim"]
    files = closure(re.search(r"python -m (stages\.\w+)", spec["cmd"]).group(1))
    assert Path("pipeline/sim/batch.py") in files and not covered(Path("pipeline/sim/batch.py"), deps)
