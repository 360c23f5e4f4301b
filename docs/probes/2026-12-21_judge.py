"""Judge a corrector on the robust chain: five jumps nominal and Table 2 one cycle, on probe seeds.
Usage (repo root): python docs/probes/2026-12-21_judge.py VARIANT CORRECTOR_DIR|- SEED...   (e.g. rl models/corrector/rl 201 202 203; hard - 201)"""
import sys
from pathlib import Path
import numpy as np
from pipeline.config import load_params
from pipeline.evaluation.matrix import evaluate
from pipeline.task.disturbance import Disturbance
params = load_params(Path("params.yaml"))
variant, corr = sys.argv[1], (Path(sys.argv[2]) if sys.argv[2] != "-" else None)
for s in map(int, sys.argv[3:]):
    r5 = evaluate(Path("models/chain"), params, variant=variant, episodes=100, seed=s, cycles=5, max_time=6.0, corrector_dir=corr)
    r2 = evaluate(Path("models/chain"), params, variant=variant, episodes=100, seed=s, max_time=6.0, corrector_dir=corr, disturbance=Disturbance.table2())
    print(variant, corr, s, "five", r5["success_rate"], r5["survival_per_cycle"], np.round(r5["apex_m_mean_per_cycle"], 3).tolist(), "table2", r2["success_rate"], flush=True)
