"""Session 60 probe: which robust leg of the seed-0 draw loses the later jumps? Chains mixed from the release's
(models/chain, training seed 1) and seed 0's (OUT of 2026-12-25_s60_robust_seeds.py, /tmp/s60/chain_seed0) legs, hard
switching, Table 2 and five nominal jumps, fresh seeds 3801-3803 x 100. (The push-off is the hand-over leg's.)

Usage: python docs/probes/2026-12-25_s60_swap_legs.py  (paths as in the session: /tmp/s60)
"""
import sys, shutil
from pathlib import Path
import numpy as np
from pipeline.config import load_params
from pipeline.evaluation.matrix import CONDITIONS, evaluate
from pipeline.experts.train import copy_expert
params = load_params(Path("params.yaml"))
R, S0 = Path("models/chain"), Path("/tmp/s60/chain_seed0")
mix = {"A": {"pushoff": S0, "flight": S0, "landing": R}, "B": {"pushoff": R, "flight": R, "landing": S0},
       "C": {"pushoff": R, "flight": S0, "landing": S0}}
for name, legs in mix.items():
    out = Path(f"/tmp/s60/swap{name}")
    for ph, src in legs.items():
        if not (out / ph / "model.zip").exists():
            copy_expert(src / ph, out / ph)
    for cond in ("disturbed", "nominal_5_cycles"):
        dist, cycles = CONDITIONS[cond]
        r = [evaluate(out, params, variant="hard", disturbance=dist, episodes=100, seed=s, max_time=6.0, cycles=cycles)["success_rate"] for s in (3801, 3802, 3803)]
        print(name, {k: str(v) for k, v in legs.items()}, cond, r, round(float(np.mean(r)), 3), flush=True)
