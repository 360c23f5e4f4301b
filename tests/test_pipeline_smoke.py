"""`dvc repro` as the product: the whole pipeline, every stage, on a copy of the tree as a fresh
clone has it, with tiny budgets (``profile: smoke`` and the overrides in :data:`SMOKE`).

The experts go on from the released ones for their smoke budgets (``train.warm_start``): experts
trained for 12,800 steps from scratch never fly, and the harvest needs flights. Each stage's output
contract is checked; then a report-only param change leaves only the report out of date.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from tests.conftest import copy_as_clone

pytestmark = pytest.mark.e2e


SMOKE = {
    "profile": "smoke",
    "train": {"warm_start": "models/release"},
    "bench": {"env_steps": 20, "raw_steps": 2000, "dummyvec_steps": 10},
    "corrector": {"search": {"starts_smoke": 4, "grid": [-0.6, 0.6]}},
    "eval_experts": {"episodes": 10, "seeds": [1000, 2000]},
    "evaluate": {"episodes": 4, "seeds": [1], "max_time": 1.6, "record_envs": 2},  # a cycle: ~1.4 s
    "sweep": {"scales": [0.0, 1.0], "seeds": [4], "episodes": 4, "variants": ["hard", "rl"]},
    "report": {"render": {"width": 64, "height": 48, "filmstrip_times": [0.0, 0.5]}},
}
STAGES = [
    "bench_env",
    "bench_ppo",
    "train_pushoff_crouch",
    "train_flight",
    "train_landing",
    "train_pushoff",
    "train_robust",
    "eval_experts",
    "harvest",
    "search_teacher",
    "train_corrector_bc",
    "train_corrector_rl",
    "evaluate",
    "evaluate_ablation",
    "sweep",
    "report",
]
CELL_KEYS = [
    "success_rate",
    "apex_m_mean",
    "apex_m_std",
    "landing_x_m_mean",
    "landing_x_m_std",
    "landing_y_m_mean",
    "landing_y_m_std",
    "landing_vs_start_x_m_mean",
    "landing_vs_start_y_m_mean",
    "switch_action_jump_max",
    "switch_roll_rate_jump_max",
    "switch_pitch_rate_jump_max",
    "correction_abs_mean_per_joint",
    "correction_t23_j3",
    "survival_per_cycle",
    "apex_m_mean_per_cycle",
    "success_rate_per_seed",
]


def merge(base: dict, over: dict) -> dict:
    for k, v in over.items():
        base[k] = merge(base.get(k, {}), v) if isinstance(v, dict) else v
    return base


def dvc(copy: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    bin_dir = str(Path(sys.executable).parent)
    env = {**os.environ, "PATH": f"{bin_dir}:{os.environ['PATH']}", "HF_HUB_OFFLINE": "1", "MUJOCO_GL": "egl"}
    env.pop("PYTHONPATH", None)
    r = subprocess.run([f"{bin_dir}/dvc", *args], cwd=copy, env=env, capture_output=True, text=True)
    if check:
        assert r.returncode == 0, (
            f"dvc {' '.join(args)} exited {r.returncode}\n{r.stdout[-6000:]}\n{r.stderr[-3000:]}"
        )
    return r


@pytest.fixture(scope="module")
def repro(tmp_path_factory):
    copy = copy_as_clone(tmp_path_factory.mktemp("pipeline"))
    raw = yaml.safe_load((copy / "params.yaml").read_text())
    (copy / "params.yaml").write_text(yaml.safe_dump(merge(raw, SMOKE), sort_keys=False))
    for cmd in (
        ["git", "init", "-q"],
        ["git", "add", "-A"],
        ["git", "commit", "-qm", "smoke", "--no-gpg-sign"],
    ):
        subprocess.run(cmd, cwd=copy, check=True, capture_output=True, env={**os.environ, **_GIT_ID})
    t0 = time.perf_counter()
    r = dvc(copy, "repro", "--force")  # every stage, whatever the committed dvc.lock holds
    print(f"\nsmoke dvc repro: {time.perf_counter() - t0:.0f} s")
    return copy, r.stdout


_GIT_ID = {
    "GIT_AUTHOR_NAME": "t",
    "GIT_AUTHOR_EMAIL": "t@t",
    "GIT_COMMITTER_NAME": "t",
    "GIT_COMMITTER_EMAIL": "t@t",
}


def test_every_stage_ran(repro):
    _, out = repro
    ran = [s for s in STAGES if f"Running stage '{s}'" in out]
    assert ran == STAGES, f"stages not run: {sorted(set(STAGES) - set(ran))}"


def test_stage_outputs(repro):
    copy, _ = repro
    for ph in ("pushoff", "flight", "landing"):
        d = copy / "models/experts" / ph
        assert (d / "model.zip").is_file() and (d / "curve.csv").is_file()
        meta = json.loads((d / "meta.json").read_text())
        assert meta["finetune_from_timesteps"] > 0  # warm start: went on from the released expert
    assert (copy / "models/experts/landing/start_bank.npz").is_file()
    # the push-off that jumps again went on from the crouch-trained one, from the chain's 3 -> 1 bank
    crouch = json.loads((copy / "models/experts/pushoff_crouch/meta.json").read_text())
    final = json.loads((copy / "models/experts/pushoff/meta.json").read_text())
    assert final["finetune_from_timesteps"] == crouch["timesteps"] < final["timesteps"]
    assert len(np.load(copy / "models/experts/pushoff/start_bank.npz")["states"]) >= 10
    robust = yaml.safe_load((copy / "params.yaml").read_text())["robust"]
    for ph in ("pushoff", "flight", "landing"):  # the chain: a robust leg on each nominal expert
        nominal = json.loads((copy / "models/experts" / ph / "meta.json").read_text())
        chain = json.loads((copy / "models/chain" / ph / "meta.json").read_text())
        assert chain["robust_from"] == f"models/experts/{ph}"
        assert chain["timesteps"] == nominal["timesteps"] + robust["timesteps_smoke"][ph]
    experts = json.loads((copy / "reports/experts.json").read_text())
    assert set(experts) == {"pushoff", "flight", "landing"}
    for r in experts.values():  # each bar on every seed set of params eval_experts
        assert r["seeds"] == [1000, 2000] and len(r["success_rate_per_seed"]) == 2
    # the robust push-off trained from disturbed crouches only: no 3 -> 1 bank; it carries its figures there
    assert len(experts["pushoff"]["robust_success_rate_per_seed"]) == 2
    for t in ("t31", "t12", "t23"):
        info = json.loads((copy / "data/transitions" / t / "meta/info.json").read_text())
        assert info["total_episodes"] > 0
    assert (copy / "data/search/start/meta/info.json").is_file()
    for v in ("bc", "rl"):
        assert (copy / "models/corrector" / v / "model.zip").is_file()


def test_metrics_schema(repro):
    copy, _ = repro
    m = json.loads((copy / "reports/metrics.json").read_text())
    assert set(m) == {"hard", "teacher", "bc", "rl"}
    for v, conds in m.items():
        assert set(conds) == {"nominal", "disturbed", "disturbed_2x", "nominal_5_cycles"}, v
        for c, cell in conds.items():
            missing = [k for k in CELL_KEYS if k not in cell]
            assert not missing, f"{v}/{c} lacks {missing}"
            assert 0.0 <= cell["success_rate"] <= 1.0
            assert set(cell["switch_roll_rate_jump_max"]) == {"t31", "t12", "t23"}
        assert len(conds["nominal_5_cycles"]["survival_per_cycle"]) == 5
        assert np.all(np.diff(conds["nominal_5_cycles"]["survival_per_cycle"]) <= 1e-9)  # survival only falls
    shown = dvc(copy, "metrics", "show").stdout
    assert "reports/metrics.json" in shown and "success_rate" in shown
    assert "correction_t31_j3" in shown  # per-joint corrections reach DVC as scalars


def test_sweep_schema(repro):
    copy, _ = repro
    s = json.loads((copy / "reports/sweep.json").read_text())
    assert set(s) == {"hard", "rl"}
    for cells in s.values():
        assert list(cells) == ["0", "1"]
        assert all("success_rate" in c and "landing_vs_start_x_m_mean" in c for c in cells.values())


def test_report(repro):
    from pipeline.reporting.render import is_blank

    copy, _ = repro
    md = (copy / "reports/report.md").read_text()
    for section in (
        "Beside the paper",
        "The experts, each on its own phase",
        "Posture discontinuity",
        "Landing point",
        "Disturbance sweep",
    ):
        assert f"## {section}" in md
    figs = copy / "reports/figures"
    import matplotlib.image as mpimg

    for name in (
        "training_curves",
        "height",
        "trajectories_3d",
        "corrections",
        "cycles",
        "sweep",
        "filmstrip",
    ):
        img = mpimg.imread(figs / f"{name}.png")
        assert not is_blank((img[..., :3] * 255).astype(np.uint8)), name
        assert f"figures/{name}.png" in md
    assert (figs / "jump.mp4").stat().st_size > 1000
    assert not list(figs.glob(".*tmp*")), "temp files left"
    # the nominal chain beside this one, on the same starts (evaluate_ablation)
    ab = json.loads((copy / "reports/ablation.json").read_text())
    assert list(ab) == ["hard", "rl"] and ab["hard"]["disturbed"]["episodes"] == 4
    assert "### The chains side by side" in md and "| `models/release/nominal` | rl |" in md


def test_report_param_reruns_only_the_report(repro):
    copy, _ = repro
    assert "data and pipelines are up to date" in dvc(copy, "status").stdout.lower()
    p = yaml.safe_load((copy / "params.yaml").read_text())
    p["report"]["render"]["width"] = 80
    (copy / "params.yaml").write_text(yaml.safe_dump(p, sort_keys=False))
    st = json.loads(dvc(copy, "status", "--json").stdout)
    assert set(st) == {"report"}, st
