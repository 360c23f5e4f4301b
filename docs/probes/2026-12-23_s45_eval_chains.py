"""Session 45: hard switching on the matrix's conditions and seeds for chains mixed from expert folders.

Usage: python docs/probes/2026-12-23_s45_eval_chains.py NAME=PUSHOFF,FLIGHT,LANDING ... [--seeds 1,2,3]
       [--conditions nominal,disturbed,disturbed_2x,nominal_5_cycles]
Prints one line per chain and condition: success per seed and the mean (100 episodes each), and for
five jumps the survival per cycle and the later takeoffs' |L_xy| (seed 1).
"""

import argparse
import json
import tempfile
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.evaluation.matrix import CONDITIONS, evaluate

ap = argparse.ArgumentParser()
ap.add_argument("chains", nargs="+")
ap.add_argument("--seeds", default="1,2,3")
ap.add_argument("--conditions", default="nominal,disturbed,disturbed_2x,nominal_5_cycles")
a = ap.parse_args()
params = load_params("params.yaml")
seeds = [int(s) for s in a.seeds.split(",")]
tmp = Path(tempfile.mkdtemp())
out = {}
for spec in a.chains:
    name, dirs = spec.split("=")
    d = tmp / name
    d.mkdir()
    for ph, src in zip(("pushoff", "flight", "landing"), dirs.split(","), strict=True):
        (d / ph).symlink_to(Path(src).resolve())
    for cond in a.conditions.split(","):
        dist, cycles = CONDITIONS[cond]
        cells = [evaluate(d, params, disturbance=dist, cycles=cycles, episodes=100, seed=s) for s in seeds]
        succ = [c["success_rate"] for c in cells]
        line = (
            f"{name:14s} {cond:17s} " + " / ".join(f"{x:.2f}" for x in succ) + f"  mean {np.mean(succ):.3f}"
        )
        if cycles > 1:
            line += "  survival " + " ".join(f"{x:.2f}" for x in cells[0]["survival_per_cycle"])
        line += f"  apex {cells[0]['apex_m_mean']:.3f}"
        print(line, flush=True)
        out[f"{name}/{cond}"] = succ
print(json.dumps(out))
