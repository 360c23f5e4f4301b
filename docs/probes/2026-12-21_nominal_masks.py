"""Probe (session 37): where the released first-cycle rl corrector loses nominal jumps.

Two nominal cycles (the corrector acts in the first only), the rl with some of its windows masked
(its meta's ``windows`` edited in a copy), hard switching beside it; probe seeds from argv.
Usage (repo root): python docs/probes/2026-12-21_nominal_masks.py OUT SEED...
With TABLE2=1 in the environment: one cycle under Table 2 instead.
"""
import os
import json
import shutil
import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.evaluation.matrix import evaluate
from pipeline.task.disturbance import Disturbance

out = Path(sys.argv[1])
seeds = [int(s) for s in sys.argv[2:]]
params = load_params(Path("params.yaml"))
table2 = os.environ.get("TABLE2") == "1"
kw = {"cycles": 1, "disturbance": Disturbance.table2()} if table2 else {"cycles": 2}
src = Path("models/release/corrector/rl")
masks = {"hard": None, "all": ["start", "t12", "t23"], "start": ["start"], "t12+t23": ["t12", "t23"],
         "start+t12": ["start", "t12"], "start+t23": ["start", "t23"]}
for name, windows in masks.items():
    corr = None
    if windows is not None:
        corr = out / f"rl_{name}"
        shutil.copytree(src, corr, dirs_exist_ok=True)
        meta = json.loads((corr / "meta.json").read_text())
        meta["windows"] = windows
        (corr / "meta.json").write_text(json.dumps(meta, indent=2))
    rows = []
    for s in seeds:
        r = evaluate(Path("models/release"), params, variant="hard" if corr is None else "rl", episodes=100,
                     seed=s, max_time=6.0, corrector_dir=corr, **kw)
        rows.append(r["survival_per_cycle"])
    rows = np.array(rows)
    if table2:
        print(f"{name:10s} Table 2 per seed {rows[:, 0].tolist()} mean {rows[:, 0].mean():.3f}", flush=True)
        continue
    print(f"{name:10s} survival after cycle 1 / 2 per seed {rows[:, 0].tolist()} / {rows[:, 1].tolist()}"
          f"  mean {rows[:, 0].mean():.3f} / {rows[:, 1].mean():.3f}", flush=True)
