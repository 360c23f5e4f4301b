"""The `jump` CLI end to end, as a user runs it."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import ROOT

pytestmark = pytest.mark.e2e


JUMP = [str(Path(sys.executable).with_name("jump"))]


def run(*args, check=True):
    return subprocess.run([*JUMP, *args], cwd=ROOT, capture_output=True, text=True, check=check)


def test_help_lists_commands():
    out = run("--help").stdout
    for cmd in ("env", "bench"):
        assert cmd in out
    assert "info" in run("env", "--help").stdout


def test_env_info_json():
    info = json.loads(run("env", "info", "--json").stdout)
    assert len(info["state_layout"]) == 22
    assert info["torque_limits_Nm"]["j5_knee"] > 0


def test_bench_env_writes_the_keys(tmp_path):
    out = tmp_path / "bench.json"
    r = run("bench", "env", "--num-envs", "10", "--steps", "20", "--out", str(out))
    assert "DummyVecEnv" in r.stdout
    res = json.loads(out.read_text())
    for k in (
        "raw_physics_sps_1thread",
        "raw_physics_sps_2threads",
        "batched_env_steps_per_s",
        "substeps",
        "dummyvec_env_steps_per_s",
        "ratio_vs_raw_2threads",
        "ratio_vs_dummyvec",
    ):
        assert k in res and res[k] > 0
    assert res["substeps"] == 5


def test_bad_input_is_one_line_and_nonzero(tmp_path):
    r = run("bench", "env", "--phase", "hop", check=False)
    assert r.returncode == 2
    assert r.stderr.strip().count("\n") == 0 and "unknown phase 'hop'" in r.stderr
    bad = tmp_path / "p.yaml"
    bad.write_text("seed: 0\n")
    r = run("bench", "env", "--params", str(bad), check=False)
    assert r.returncode == 2 and "missing key" in r.stderr and "Traceback" not in r.stderr
