"""Probe (session 39): the released rl corrector trained on for more PPO steps (6M -> TOTAL), as a
resumed run of its own folder (the folder is a checkpoint: model, VecNormalize, curve, meta), on a
fresh stream of training starts (corrector.rl.seed + 1, so the first 6M steps' starts are not
replayed). Session 21's figure: Table 2 climbs 0.51 -> 0.64 from 1M to 6M steps.

Usage (repo root): python docs/probes/2026-12-22_rl_longer.py OUT_DIR TOTAL
then: python docs/probes/2026-12-21_judge_corrector.py rl OUT_DIR
"""
import shutil
import sys
import tempfile
from pathlib import Path

import yaml

from pipeline.config import load_params
from pipeline.corrector.rl import train_rl
from pipeline.experts.policy import load_experts

out, total = Path(sys.argv[1]), int(sys.argv[2])
raw = yaml.safe_load(Path("params.yaml").read_text())
raw["corrector"]["rl"]["seed"] += 1
with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
    yaml.safe_dump(raw, f, sort_keys=False)
params = load_params(Path(f.name))
if not (out / "checkpoint").exists():
    out.mkdir(parents=True, exist_ok=True)
    shutil.copytree("models/corrector/rl", out / "checkpoint")
r = train_rl(Path("models/corrector/bc"), load_experts(Path("models/chain")), params, out,
             total_timesteps=total, resume=True)
print({k: r[k] for k in ("timesteps", "wall_s", "steps_per_s")})
