"""Probe (session 48): chains judged with hard switching on probe seeds 201 / 202 / 203 x 100 (never the
matrix's 1-3, the sweep's 4-5 or a training seed): nominal one cycle, Table 2 one cycle, five jumps
nominal (survival and apex per cycle, seed 201).

Usage (repo root): python docs/probes/2026-12-23_s48_eval_chain.py LABEL=CHAIN_DIR ...
"""
import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.evaluation.matrix import evaluate
from pipeline.task.disturbance import Disturbance

params = load_params("params.yaml")
for spec in sys.argv[1:]:
    label, chain = spec.split("=")
    for name, kw in (("nominal", {}), ("Table 2", {"disturbance": Disturbance.table2()}), ("five jumps", {"cycles": 5})):
        cells = [evaluate(Path(chain), params, variant="hard", episodes=100, seed=s, max_time=6.0, **kw) for s in (201, 202, 203)]
        sr = [c["success_rate"] for c in cells]
        extra = (f"; survival per cycle {np.round(cells[0]['survival_per_cycle'], 2).tolist()}, apex per cycle "
                 f"{np.round(cells[0]['apex_m_mean_per_cycle'], 3).tolist()}" if name == "five jumps" else "")
        print(f"{label} {name}: success {np.round(sr, 2).tolist()} ({np.mean(sr):.3f}); apex "
              f"{np.mean([c['apex_m_mean'] for c in cells]):.3f} m; landing x "
              f"{np.mean([c['landing_x_m_mean'] for c in cells]):+.3f} m{extra}", flush=True)
