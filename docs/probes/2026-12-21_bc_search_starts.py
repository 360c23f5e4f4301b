"""Probe (session 38): BC of the start window on more search-labelled starts.

BC distils the search teacher (success labels: Table 2 0.803 on the matrix) to 0.603: it learns ~60 %
of the label variance from 1000 searched starts (corrector.search.starts_full). Here the same search
(params.yaml's score; seeds 50000, 50001, ... one per 100 starts; the first 1000 starts are the
released ones) is run for N starts and BC is retrained on the release harvest + those labels,
everything else params.yaml (20 epochs, seed 0). Judged on probe seeds 201 / 202 / 203 x 100: two
nominal cycles and Table 2, one cycle, beside the pipeline's BC (models/corrector/bc, 1000 starts).

Usage (repo root): python docs/probes/2026-12-21_bc_search_starts.py OUT [N]
"""
import sys
import time
from pathlib import Path

import numpy as np

from pipeline.config import CHAIN_DIR, load_params
from pipeline.corrector.bc import dataset_roots, train_bc
from pipeline.corrector.search import search_labels, write_search_dataset
from pipeline.evaluation.matrix import evaluate
from pipeline.experts.policy import load_experts
from pipeline.task.disturbance import Disturbance

out = Path(sys.argv[1])
n = int(sys.argv[2]) if len(sys.argv) > 2 else 5000
params = load_params(Path("params.yaml"))
experts = load_experts(Path(CHAIN_DIR))
search_root = out / f"search{n}"
if not (search_root / "start" / "meta").exists():
    t0 = time.time()
    eps, rep = search_labels(experts, params, starts=n, seed=params.corrector.search.seed, num_envs=100,
                             progress=lambda b, t: print(f"search batch {b}/{t}", flush=True) if b % 10 == 0 else None)
    write_search_dataset(search_root, eps, rep)
    print({k: v for k, v in rep.items() if k != "grid"}, f"{time.time() - t0:.0f} s", flush=True)
bc_dir = out / f"bc{n}"
if not (bc_dir / "model.zip").exists():
    meta = train_bc(dataset_roots(Path("data/transitions"), search_root), experts, params, bc_dir,
                    epochs=params.corrector.bc.epochs_full, seed=params.seed)
    print("bc val loss", meta["val_loss"], meta["val_loss_per_transition"], "zero", meta["val_loss_zero_per_transition"],
          f"{meta['wall_s']:.0f} s", flush=True)
for label, corr in (("pipeline bc (1000)", Path("models/corrector/bc")), (f"bc ({n})", bc_dir)):
    for name, kw in (("nominal, 2 cycles", {"cycles": 2}), ("Table 2", {"disturbance": Disturbance.table2()})):
        rows = np.array([evaluate(Path("models/chain"), params, variant="bc", episodes=100, seed=s, max_time=6.0,
                                  corrector_dir=corr, **kw)["survival_per_cycle"] for s in (201, 202, 203)])
        print(label, name, "per seed", rows.T.tolist(), "mean", rows.mean(0).round(3).tolist(), flush=True)
