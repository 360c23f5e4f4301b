"""Probe (session 39): how sharp is a disturbed start's outcome? The same Table 2 draws (seeds, envs)
scaled by 1 + eps: each start moves by eps of its own error. For hard switching (the zero candidate of
the search) it reports, against eps = 0, the mean change of the touchdown CoM-foot offset and the
share of starts whose cycle's outcome flips. If tiny eps flip many outcomes, no controller that sees
the start state to finite precision (a network distilled from the search) can know which candidate
completes the cycle; the search on an exact copy does.

Usage (repo root): python docs/probes/2026-12-22_start_sensitivity.py [SEED ...]
"""
import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.corrector.search import _run_candidate
from pipeline.experts.policy import load_experts
from pipeline.task.disturbance import Disturbance

params = load_params(Path("params.yaml"))
experts = load_experts(Path("models/chain"))
seeds = [int(s) for s in sys.argv[1:]] or [70000, 70001, 70002]
zero = np.zeros((100, 6))
for s in seeds:
    base = _run_candidate(experts, params, s, 100, zero, Disturbance.table2(1.0), True)
    print(f"seed {s}: eps 0: cycles completed {base.success.mean():.2f}, offset median "
          f"{np.median(base.offset):.3f} m", flush=True)
    for eps in (1e-4, 1e-3, 1e-2, 3e-2, 1e-1):
        p = _run_candidate(experts, params, s, 100, zero, Disturbance.table2(1.0 + eps), True)
        ok = np.isfinite(p.offset) & np.isfinite(base.offset)
        print(f"  eps {eps:g}: |d offset| mean {np.abs(p.offset - base.offset)[ok].mean():.4f} m, "
              f"median {np.median(np.abs(p.offset - base.offset)[ok]):.4f} m; outcome flipped "
              f"{(p.success != base.success).mean():.2f}; completed {p.success.mean():.2f}", flush=True)
