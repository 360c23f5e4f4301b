"""Probe (session 37): the first-cycle RL corrector retrained with a share of nominal training starts.

The nominal mask probe (docs/probes/2026-12-21_nominal_masks.py) shows the released rl's start-window
correction costs nominal jumps (start window alone: 0.940 after one nominal cycle, hard 0.987) while
it carries most of the Table 2 gain (start alone 0.653, hard 0.507). PPO trains on Table 2 x U(0, 1.5)
starts, where a near-nominal start is rare; here a share P of the training starts is drawn at scale 0
(the exact nominal start), the rest as before (P chosen once, 0.25, not tuned). Everything else as
params.yaml (BC start: models/corrector/bc, the first-cycle BC; 6M steps; seed 7919). Then judged on
probe seeds 201 / 202 / 203: two nominal cycles and Table 2, one cycle (100 episodes each).

Usage (repo root): python docs/probes/2026-12-21_rl_nominal_share.py OUT [P]
"""
import sys
import time
from pathlib import Path

import numpy as np

import pipeline.task.disturbance as dist
from pipeline.config import CHAIN_DIR, load_params
from pipeline.corrector.rl import train_rl
from pipeline.evaluation.matrix import evaluate
from pipeline.experts.policy import load_experts

out = Path(sys.argv[1])
share = float(sys.argv[2]) if len(sys.argv) > 2 else 0.25
orig = dist.disturb_starts


def with_nominal_share(rngs, qpos, qvel, params, scale):
    if not isinstance(scale, tuple | list):
        return orig(rngs, qpos, qvel, params, scale)
    ks = [0.0 if r.random() < share else r.uniform(*scale) for r in rngs]
    parts = [dist.sample_disturbance(r, 1, params, k) for r, k in zip(rngs, ks, strict=True)]
    dq, drpy, dv = (np.concatenate([p[j] for p in parts]) for j in range(3))
    return dist.apply_disturbance(qpos, qvel, dq, drpy, dv)


params = load_params(Path("params.yaml"))
rl = params.corrector.rl
corr = out / f"rl_share{share:g}"
if not (corr / "model.zip").exists():
    dist.disturb_starts = with_nominal_share
    t0 = time.time()
    last = {"t": 0}

    def progress(steps, row):
        if steps - last["t"] >= 500_000:
            last["t"] = steps
            print(f"rl {steps:>9,} steps  R {row['reward_mean']:.3f}  cycle succ {row['success_rate']:.2f}", flush=True)

    train_rl(Path("models/corrector/bc"), load_experts(Path(CHAIN_DIR)), params, corr,
             total_timesteps=rl.timesteps_full, resume=True, progress=progress)
    print(f"trained in {time.time() - t0:.0f} s", flush=True)
    dist.disturb_starts = orig
for name, kw in (("nominal, 2 cycles", {"cycles": 2}), ("Table 2", {"disturbance": dist.Disturbance.table2()})):
    rows = np.array([evaluate(Path("models/chain"), params, variant="rl", episodes=100, seed=s, max_time=6.0,
                              corrector_dir=corr, **kw)["survival_per_cycle"] for s in (201, 202, 203)])
    print(name, "per seed", rows.T.tolist(), "mean", rows.mean(0).round(3).tolist(), flush=True)
