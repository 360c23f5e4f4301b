"""Probe (session 39): the search teacher's labels, found on exact copies of the starts (Table 2 x 1),
applied to the same starts moved by eps of their own error (Table 2 x (1 + eps)). What survives a
tiny eps is what a controller that knows the start to finite precision could have; what is lost is
the oracle's pick of the lucky side of a sharp outcome. Probe seeds 201 / 202 / 203 x 100 (the
session-38 oracle figures: success 0.793, nominal 1.000), ramps after the real switches.

Usage (repo root): python docs/probes/2026-12-22_oracle_perturbed.py [SEED ...] [--eps EPS ...]
(defaults: seeds 201 202 203, eps 0 1e-4 1e-3 1e-2, session 39's run; session 59 ran it on the current
chain with seeds 3501 3502 3503 --eps 0 1e-4 1e-3 1e-2 3e-2 1e-1)
"""
import sys
from pathlib import Path

import numpy as np

import pipeline.evaluation.matrix as matrix
from pipeline.config import load_params
from pipeline.corrector.search import _start_only, oracle_offsets
from pipeline.experts.policy import load_experts
from pipeline.task.disturbance import Disturbance

args = sys.argv[1:]
cut = args.index("--eps") if "--eps" in args else len(args)
SEEDS = tuple(int(a) for a in args[:cut]) or (201, 202, 203)
EPS = tuple(float(a) for a in args[cut + 1 :]) or (0.0, 1e-4, 1e-3, 1e-2)
params = load_params(Path("params.yaml"))
experts = load_experts(Path("models/chain"))
labels = {s: oracle_offsets(experts, params, seed=s, num_envs=100, disturbance=Disturbance.table2(1.0))
          for s in SEEDS}
for eps in EPS:
    res = {}
    for lab_name in ("search label", "zero (hard)"):
        r = []
        for s in SEEDS:
            off = labels[s] if lab_name == "search label" else np.zeros_like(labels[s])
            start = _start_only(off)
            matrix.make_corrector = lambda v, c, d, start=start: (lambda inp: inp.teacher + start(inp))
            r.append(matrix.evaluate(Path("models/chain"), params, variant="bc", episodes=100, seed=s,
                                     max_time=6.0, disturbance=Disturbance.table2(1.0 + eps))["success_rate"])
        res[lab_name] = r
    print(f"eps {eps:g}: " + "; ".join(f"{k} {v} mean {np.mean(v):.3f}" for k, v in res.items()), flush=True)
