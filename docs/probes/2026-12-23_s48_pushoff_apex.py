"""Probe (session 48): the first apex's 1-3 % gap, by the push-off robust leg's apex target.

The chain's nominal apex (highest top height of the first cycle, hard switching) is 2.344 m against the
issue's 2.5 m +- 5 % (>= 2.375). The push-off scores its apex on the ballistic estimate of the base,
h + max(vz_base, 0)^2 / 2g, which overshoots the CoM's by ~0.09 m (the leg lags at takeoff) and the
flight's posture takes ~0.035 m more (docs/experiments.md 2026-12-14); scoring the CoM's vz flung the
leg (|L_xy| 16). Here only the robust chain's push-off leg is retrained as ``train_robust_chain`` trains
it (its fine-tune settings, 1.5M steps from models/release/nominal/pushoff, env seed seed + 4, Table 2
crouches x U(0, 1.5)), with ``phases.pushoff.targets.top_height`` = TARGET; the chain's flight and landing
(models/chain) are copied in, not retrained. Hard switching on probe seeds 201 / 202 / 203 x 100 (never
the matrix's 1-3, the sweep's 4-5 or a training seed): nominal one cycle (success, apex), Table 2 one
cycle, five jumps nominal, beside models/chain.

Usage (repo root): python docs/probes/2026-12-23_s48_pushoff_apex.py OUT TARGET [CONTROL_TOO]
"""
import dataclasses
import json
import shutil
import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.evaluation.matrix import evaluate
from pipeline.experts.train import ROBUST_SEED_OFFSET, _train_leg
from pipeline.task.disturbance import Disturbance
from stages.train_expert import progress_printer

out, target = Path(sys.argv[1]), float(sys.argv[2])
params = load_params("params.yaml")
leg = params.robust_leg("pushoff")
cfg = leg.phase("pushoff")
leg = leg._with_phase("pushoff", dataclasses.replace(cfg, targets=dataclasses.replace(cfg.targets, top_height=target)))
src = Path("models/release/nominal/pushoff")
done = int(json.loads((src / "meta.json").read_text())["timesteps"])
if not (out / "pushoff" / "model.zip").exists():
    _train_leg("pushoff", leg, out / "pushoff", done + params.robust_budget("pushoff"),
               params.seed + ROBUST_SEED_OFFSET["pushoff"], True, None, progress_printer("pushoff"),
               None, src, robust_leg=True, extra_meta={"robust_from": str(src)})
for ph in ("flight", "landing"):
    if not (out / ph).exists():
        shutil.copytree(Path("models/chain") / ph, out / ph)
chains = [(f"push-off top {target}", out)] + ([("models/chain", Path("models/chain"))] if len(sys.argv) > 3 else [])
for label, chain in chains:
    for name, kw in (("nominal", {}), ("Table 2", {"disturbance": Disturbance.table2()}), ("five jumps", {"cycles": 5})):
        cells = [evaluate(chain, params, variant="hard", episodes=100, seed=s, max_time=6.0, **kw) for s in (201, 202, 203)]
        sr = [c["success_rate"] for c in cells]
        ap = [c["apex_m_mean"] for c in cells]
        lx = [c["landing_x_m_mean"] for c in cells]
        print(f"{label} {name}: success {np.round(sr, 2).tolist()} ({np.mean(sr):.3f}); apex {np.mean(ap):.3f} m; "
              f"landing x {np.mean(lx):+.3f} m" + (f"; apex per cycle {np.round(cells[0]['apex_m_mean_per_cycle'], 3).tolist()}"
                                                  if name == "five jumps" else ""), flush=True)
