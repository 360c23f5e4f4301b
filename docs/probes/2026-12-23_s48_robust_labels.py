"""Probe (session 48): search labels that hold on a neighbourhood of the start, then BC.

Sessions 38-39: BC distils the start-window search teacher (Table 2 0.80 on exact starts) to ~0.61-0.66,
and the teacher's label, applied to the same starts x (1 + eps), still completes 0.73 at eps 1e-2. A
move of 1e-4 of a start's error already flips 6-10 % of outcomes (discrete guards, contacts), so each
exact-start label is partly "the lucky side of a discontinuity", which no network can read off a state.
Here every candidate is scored on C copies of each start, the Table 2 draws x (1 + eps_c) (the same
draws: ``Disturbance.table2((0, 1.5 (1 + eps)))`` scales each start's own factor), and the label is the
candidate completing the cycle on the most copies (then the smallest mean touchdown offset). The top_k
candidates whose cycles run are those of the smallest mean offset. BC is then trained exactly as the
pipeline's (release harvest + these labels, 20 epochs, seed 0) and judged on probe seeds 201 / 202 /
203 x 100 (never the matrix's 1-3, the sweep's 4-5, training or the search's 50000+) beside the
pipeline's BC: nominal two cycles and Table 2 one cycle.

Usage (repo root): python docs/probes/2026-12-23_s48_robust_labels.py OUT [STARTS] [EPS ...]
"""
import json
import sys
import time
from pathlib import Path

import numpy as np

from pipeline.config import CHAIN_DIR, load_params
from pipeline.corrector.bc import dataset_roots, train_bc
from pipeline.corrector.search import FAIL_PENALTY, _frames, _run_candidate, candidates, write_search_dataset
from pipeline.evaluation.matrix import evaluate
from pipeline.experts.policy import load_experts
from pipeline.task.disturbance import Disturbance

out = Path(sys.argv[1])
n_starts = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
eps_list = [float(e) for e in sys.argv[3:]] or [0.0, -0.01, 0.01, 0.02]
params = load_params(Path("params.yaml"))
experts = load_experts(Path(CHAIN_DIR))
sc = params.corrector.search
lo, hi = params.corrector.rl.disturb_scale
cand = candidates(params)
N = 100
OFF_CAP = 1.0  # a fall before touchdown counts as 1 m off in the mean offset


def robust_batch(seed: int) -> dict[str, np.ndarray]:
    dists = [Disturbance.table2((lo * (1 + e), hi * (1 + e))) for e in eps_list]
    off = np.stack([
        np.stack([_run_candidate(experts, params, seed, N, np.repeat(c[None], N, 0), d, False).offset for c in cand])
        for d in dists
    ])  # (C, K, n)
    mean_off = np.minimum(off, OFF_CAP).mean(axis=0)  # (K, n)
    win = np.zeros(off.shape, bool)
    ar = np.arange(N)
    for k in (np.zeros(N, np.int64), *np.argsort(mean_off, axis=0, kind="stable")[: sc.top_k]):
        for ci, d in enumerate(dists):
            win[ci, k, ar] = _run_candidate(experts, params, seed, N, cand[k], d, True).success
    rate = win.mean(axis=0)  # (K, n) share of copies completed
    score = FAIL_PENALTY * (1 - rate) + mean_off
    exact = eps_list.index(0.0) if 0.0 in eps_list else None
    best = np.argmin(score, axis=0)
    out = {"best": best, "rate_best": rate[best, ar], "rate_zero": rate[0]}
    if exact is not None:  # the exact-start search label (params.yaml's rule), for comparison
        s_exact = off[exact] + FAIL_PENALTY * ~win[exact]
        ex = np.argmin(s_exact, axis=0)
        out.update(exact_label=ex, rate_exact_label=rate[ex, ar], win_exact_label_exact=win[exact, ex, ar],
                   win_best_exact=win[exact, best, ar])
    return out


search_root = out / "search"
if not (search_root / "start" / "meta").exists():
    t0 = time.time()
    episodes, stats = [], []
    for b in range(-(-n_starts // N)):
        s = sc.seed + b
        r = robust_batch(s)
        stats.append(r)
        episodes += _frames(experts, params, s, N, cand[r["best"]], Disturbance.table2((lo, hi)))
        cat = {k: np.concatenate([x[k] for x in stats]) for k in r}
        print(f"batch {b + 1} ({time.time() - t0:.0f} s): copies completed, zero {cat['rate_zero'].mean():.3f}, "
              f"robust label {cat['rate_best'].mean():.3f}"
              + (f", exact label {cat['rate_exact_label'].mean():.3f}; on the exact start: exact label "
                 f"{cat['win_exact_label_exact'].mean():.3f}, robust label {cat['win_best_exact'].mean():.3f}; "
                 f"same label {(cat['best'] == cat['exact_label']).mean():.2f}" if "exact_label" in cat else ""),
              flush=True)
    cat = {k: np.concatenate([x[k] for x in stats])[:n_starts] for k in stats[0]}
    rep = {"starts": n_starts, "seed": sc.seed, "candidates": int(len(cand)), "grid": list(sc.grid),
           "eps": eps_list, "wall_s": time.time() - t0,
           **{f"mean_{k}": float(np.mean(v)) for k, v in cat.items() if k not in ("best", "exact_label")},
           "share_zero_label": float((cat["best"] == 0).mean()),
           "touchdown_offset_median_zero": float("nan"), "touchdown_offset_median_best": float("nan")}
    write_search_dataset(search_root, episodes[:n_starts], rep)
    (out / "robust_search.json").write_text(json.dumps(rep, indent=2))
    print(rep, flush=True)
bc_dir = out / "bc"
if not (bc_dir / "model.zip").exists():
    meta = train_bc(dataset_roots(Path("data/transitions"), search_root), experts, params, bc_dir,
                    epochs=params.corrector.bc.epochs_full, seed=params.seed)
    print("bc val loss", meta["val_loss"], meta["val_loss_per_transition"], "zero",
          meta["val_loss_zero_per_transition"], flush=True)
for label, corr in (("bc (robust labels)", bc_dir), ("pipeline bc", Path("models/corrector/bc"))):
    for name, kw in (("Table 2", {"disturbance": Disturbance.table2()}), ("nominal, 2 cycles", {"cycles": 2})):
        rows = np.array([evaluate(Path("models/chain"), params, variant="bc", episodes=100, seed=s, max_time=6.0,
                                  corrector_dir=corr, **kw)["survival_per_cycle"] for s in (201, 202, 203)])
        print(label, name, "per seed", rows.T.round(2).tolist(), "mean", rows.mean(0).round(3).tolist(), flush=True)
