"""``jump restore-nominal``: on a fresh clone (no DVC cache) it puts the released nominal experts
back where their four DVC stages write them, so that ``dvc status`` calls those stages up to date
and ``dvc repro`` starts at ``train_robust``; when the lock does not record them (a param changed),
it says so and leaves the workspace as it was."""

from __future__ import annotations

import filecmp
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from pipeline.evaluation.release import NOMINAL_STAGES
from tests.conftest import copy_as_clone

pytestmark = pytest.mark.e2e

BIN = Path(sys.executable).parent


def run(copy: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PATH": f"{BIN}:{os.environ['PATH']}", "HF_HUB_OFFLINE": "1"}
    env["DVC_NO_ANALYTICS"] = "1"
    env["PYTHONPATH"] = str(copy)  # the copy's own code
    return subprocess.run(list(args), cwd=copy, env=env, capture_output=True, text=True)


@pytest.fixture
def clone(tmp_path: Path) -> Path:
    copy = copy_as_clone(tmp_path / "clone")
    subprocess.run(["git", "init", "-q"], cwd=copy, check=True)
    return copy


def status(copy: Path) -> dict:
    r = run(copy, str(BIN / "dvc"), "status", "--json", *NOMINAL_STAGES)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout or "{}")


def tree(copy: Path) -> list[Path]:
    """The workspace's files, without git's, DVC's own (``.dvc/``) and bytecode."""
    skip = {".git", ".dvc", "__pycache__"}
    return sorted(p.relative_to(copy) for p in copy.rglob("*") if not skip & set(p.relative_to(copy).parts))


def test_a_fresh_clone_gets_its_nominal_stages_up_to_date(clone: Path):
    assert status(clone), "a fresh clone lacks the nominal stages' outputs"
    lock = (clone / "dvc.lock").read_bytes()
    r = run(clone, str(BIN / "jump"), "restore-nominal")
    assert r.returncode == 0, r.stdout + r.stderr
    assert status(clone) == {}
    for name in NOMINAL_STAGES.values():
        got, want = clone / "models/experts" / name, clone / "models/release/nominal" / name
        assert filecmp.cmp(got / "model.zip", want / "model.zip", shallow=False)
        assert filecmp.cmp(clone / "reports/curves" / f"{name}.csv", want / "curve.csv", shallow=False)
    assert (clone / "dvc.lock").read_bytes() == lock  # dvc commit rewrote the same entries
    assert not list(clone.glob(".restore-nominal-*"))


def test_a_changed_param_restores_nothing(clone: Path):
    raw = yaml.safe_load((clone / "params.yaml").read_text())
    raw["phases"]["landing"]["max_steps"] += 1
    (clone / "params.yaml").write_text(yaml.safe_dump(raw, sort_keys=False))
    before = tree(clone)
    r = run(clone, str(BIN / "jump"), "restore-nominal")
    assert r.returncode != 0
    assert "train_landing" in r.stderr and "phases.landing" in r.stderr
    assert len(r.stderr.strip().splitlines()) <= 3  # one error, no traceback
    assert tree(clone) == before  # nothing restored, nothing left behind
