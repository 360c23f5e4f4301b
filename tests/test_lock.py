"""The committed ``dvc.lock`` is the lock of the committed code: no stage's code or params differ
from what its lock entry recorded (outputs a fresh clone cannot have are not this test's business)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import ROOT

pytestmark = pytest.mark.e2e


DVC = str(Path(sys.executable).with_name("dvc"))


def tracked() -> set[str]:
    out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    return set(out.split())


def test_no_stage_has_changed_code_or_params():
    env = {**os.environ, "DVC_NO_ANALYTICS": "1"}
    r = subprocess.run([DVC, "status", "--json"], cwd=ROOT, capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    status = json.loads(r.stdout or "{}")
    files = tracked()
    stale = []
    for stage, changes in status.items():
        for change in changes:
            if not isinstance(change, dict):
                continue
            for path, what in change.get("changed deps", {}).items():
                if isinstance(what, dict):  # params.yaml: {"train.ppo": "modified", ...}
                    stale += [f"{stage}: {path}:{k} {v}" for k, v in what.items()]
                    continue
                # a modified file that git tracks is code (or a shipped model); a dependency that is
                # another stage's output is missing on a fresh clone, which is fine
                if what == "modified" and (path in files or any(f.startswith(path + "/") for f in files)):
                    stale.append(f"{stage}: {path}")
    assert not stale, "dvc.lock is not the lock of this code; rerun or `dvc commit` these:\n" + "\n".join(
        stale
    )
