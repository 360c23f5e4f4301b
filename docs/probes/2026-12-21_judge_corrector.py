"""Probe (session 38): a corrector folder judged on probe seeds 201 / 202 / 203 x 100 (never the
matrix's 1-3, the sweep's 4-5 or any training seed): two nominal cycles and Table 2, one cycle.

Usage (repo root): python docs/probes/2026-12-21_judge_corrector.py VARIANT CORRECTOR_DIR [CONTROLLER]
"""
import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.evaluation.matrix import evaluate
from pipeline.task.disturbance import Disturbance

variant, corr = sys.argv[1], Path(sys.argv[2])
controller = Path(sys.argv[3]) if len(sys.argv) > 3 else Path("models/chain")
params = load_params(Path("params.yaml"))
for name, kw in (("nominal, 2 cycles", {"cycles": 2}), ("Table 2", {"disturbance": Disturbance.table2()})):
    rows = np.array([evaluate(controller, params, variant=variant, episodes=100, seed=s, max_time=6.0,
                              corrector_dir=corr, **kw)["survival_per_cycle"] for s in (201, 202, 203)])
    print(corr, variant, name, "per seed", rows.T.round(2).tolist(), "mean", rows.mean(0).round(3).tolist(), flush=True)
