"""Probe (session 48): the 3 -> 1 guard relaxed, evaluation only (models/chain, hard switching, probe seeds
201 / 202 / 203 x 100): does handing a still-moving landing over to the push-off (a hop instead of a settle)
keep more disturbed jumps over two cycles? Usage (repo root): python docs/probes/2026-12-23_s48_guard.py"""
import dataclasses, sys
from pathlib import Path
import numpy as np
from pipeline.config import load_params
from pipeline.evaluation.matrix import evaluate
from pipeline.task.disturbance import Disturbance
base = load_params("params.yaml")
ref = None
for speed, tmin, hmax in [(0.3, 0.5, 1.78), (0.6, 0.5, 1.78), (1.0, 0.5, 1.78), (0.6, 0.3, 1.78), (1.0, 0.3, 1.85)]:
    p = dataclasses.replace(base, transitions=dataclasses.replace(base.transitions, settle_speed=speed, settle_min_time=tmin, settle_max_height=hmax))
    for name, kw in (("Table 2, 2 cycles", {"disturbance": Disturbance.table2(), "cycles": 2}), ("nominal, 5 cycles", {"cycles": 5})):
        cells = [evaluate(Path("models/chain"), p, variant="hard", episodes=100, seed=s, max_time=6.0, **kw) for s in (201, 202, 203)]
        surv = np.array([c["survival_per_cycle"] for c in cells])
        print(f"settle_speed {speed} min_time {tmin} max_h {hmax} | {name}: survival per cycle (mean of 3) {surv.mean(0).round(3).tolist()}; last per seed {surv[:, -1].round(2).tolist()}; knee {np.round(cells[0]['handover_knee_rad_mean_per_cycle'], 3).tolist()}", flush=True)
