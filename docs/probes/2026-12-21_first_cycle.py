"""Probe (session 36): the robust chain's rl corrector acting in the first jump cycle only (before the
first 3 -> 1 hand-over, ~settled), hard switching after; five jumps, nominal; seeds from argv.

Usage (repo root, models/chain and models/corrector present):
    python docs/probes/2026-12-21_first_cycle.py first|all hard|bc|rl SEED...
"""
import json, sys
from pathlib import Path
import numpy as np
from pipeline.config import load_params
from pipeline.control import composed
from pipeline.evaluation.matrix import evaluate

orig = composed.ComposedController.corrects
def first_cycle_only(self, active):
    return orig(self, active) & ~self.settled
mode = sys.argv[1]
if mode == "first":
    composed.ComposedController.corrects = first_cycle_only
params = load_params(Path("params.yaml"))
for s in map(int, sys.argv[3:]):
    r = evaluate(Path("models/chain"), params, variant=sys.argv[2], episodes=100, seed=s, cycles=5,
                 max_time=6.0, corrector_dir=Path(f"models/corrector/{sys.argv[2]}") if sys.argv[2] in ("bc", "rl") else None)
    print(mode, sys.argv[2], s, r["success_rate"], r["survival_per_cycle"], np.round(r["apex_m_mean_per_cycle"], 3).tolist(), flush=True)
