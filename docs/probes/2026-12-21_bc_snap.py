"""Probe (session 38): BC's start correction snapped to the nearest search candidate.

BC regresses the search label (a grid argmin, discontinuous in the start) with an MSE; where two
candidates both complete the cycle it may output a blend that completes neither. Here the corrector's
output in the start's window (the window the search labels) is replaced by the nearest of the 25
candidates (L2), the other windows untouched; nothing is retrained. Judged on probe seeds
201 / 202 / 203 x 100, Table 2 and nominal (one cycle), beside the unsnapped corrector.

Usage (repo root): python docs/probes/2026-12-21_bc_snap.py [VARIANT] [CORRECTOR_DIR]
"""
import sys
from pathlib import Path

import numpy as np

import pipeline.evaluation.matrix as matrix
from pipeline.config import load_params
from pipeline.corrector.search import candidates
from pipeline.task.disturbance import Disturbance

variant = sys.argv[1] if len(sys.argv) > 1 else "bc"
corr_dir = Path(sys.argv[2]) if len(sys.argv) > 2 else Path("models/corrector") / variant
params = load_params(Path("params.yaml"))
cand = candidates(params)  # (25, 6)
plain = matrix.make_corrector


def snapped(variant, controller_dir, corrector_dir):
    corr = plain(variant, controller_dir, corrector_dir)

    def f(inp):
        a = np.asarray(corr(inp), np.float64).copy()
        m = inp.start
        if m.any():
            d = ((a[m][:, None, :] - cand[None]) ** 2).sum(-1)
            a[m] = cand[d.argmin(1)]
        return a

    return f


for label, fn in (("plain", plain), ("snapped", snapped)):
    matrix.make_corrector = fn
    for name, kw in (("Table 2", {"disturbance": Disturbance.table2()}), ("nominal", {})):
        r = [matrix.evaluate(Path("models/chain"), params, variant=variant, episodes=100, seed=s, max_time=6.0,
                             corrector_dir=corr_dir, **kw)["success_rate"] for s in (201, 202, 203)]
        print(f"{variant} {label}: {name} per seed {r} mean {np.mean(r):.3f}", flush=True)
