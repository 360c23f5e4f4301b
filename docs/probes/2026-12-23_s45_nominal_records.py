"""Session 45: rebuild the parts of the nominal experts' DVC outputs that `models/release/nominal` lacks,
so that a fresh machine can restore all four nominal stages (`train_pushoff_crouch`, `train_flight`,
`train_landing`, `train_pushoff`) from git instead of retraining them (~41 min here, sessions 36 and 40).

`models/release/nominal/{flight,pushoff}` already hash to the lock's outputs (restored that way in
sessions 36 / 40 with `docs/probes/2026-12-21_cache_dir.py`). `landing` lacks its race's runs
(`race/seed_{0,1000,2000}`, 2M steps each) and `pushoff_crouch` its base leg (`base/`, 3M steps): this
trains exactly those legs as `stages.train_expert` does (same params, seeds, banks, relative paths), in
WORK, next to copies of the released nominal folders, and prints each folder's DVC hash to compare with
dvc.lock (`train_landing` 10a877f7..., `train_pushoff_crouch` c93afebd...).

Usage (repo root): python docs/probes/2026-12-23_s45_nominal_records.py WORK [landing|crouch]...
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

root = Path.cwd()
work = Path(sys.argv[1]).resolve()
which = sys.argv[2:] or ["landing", "crouch"]
exp = work / "models" / "experts"
exp.mkdir(parents=True, exist_ok=True)
for ph in ("pushoff_crouch", "flight", "landing", "pushoff"):
    if not (exp / ph).exists():
        shutil.copytree(
            root / "models/release/nominal" / ph, exp / ph, ignore=shutil.ignore_patterns("timing.json")
        )
os.chdir(work)  # the stage's relative paths (banks name models/experts/flight)

from pipeline.config import load_params  # noqa: E402
from pipeline.experts.banks import make_bank  # noqa: E402
from pipeline.experts.train import _complete, _train_leg, race_seeds  # noqa: E402

params = load_params(root / "params.yaml").without_robust()
assert params.profile == "full"
if "landing" in which:
    made = make_bank("landing", params, None)
    val = made.chain_states if made.chain_states is not None else made.states
    steps = min(params.train.race.timesteps_full, params.budget("landing"))
    for s in race_seeds(params, params.seed):
        d = exp / "landing" / "race" / f"seed_{s}"
        if not _complete(d, params, "landing", steps):
            m = _train_leg("landing", params, d, steps, s, True, None, None, made.states, None, val_bank=val)
            print(
                "landing race seed",
                s,
                m["selected"]["validation_success"],
                m["selected"]["timesteps"],
                flush=True,
            )
if "crouch" in which:
    base = params.base_leg("pushoff")
    d = exp / "pushoff_crouch" / "base"
    total = params.budget("pushoff")
    if not _complete(d, base, "pushoff", total):
        m = _train_leg("pushoff", base, d, total, params.seed, True, None, None, None, None, val_bank=None)
        print("crouch base", m["timesteps"], flush=True)
for ph in ("pushoff_crouch", "landing"):
    for junk in (exp / ph).rglob("sb3_log"):
        shutil.rmtree(junk)
    out = subprocess.run(
        [sys.executable, str(root / "docs/probes/2026-12-21_cache_dir.py"), f"models/experts/{ph}"],
        capture_output=True,
        text=True,
        check=True,
    )
    print(out.stdout.strip(), flush=True)
