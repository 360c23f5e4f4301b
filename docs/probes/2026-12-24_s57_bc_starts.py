"""Session 57 probe: does bc get closer to its teacher with more search-labelled starts?

The t12-0 repro (docs/experiments.md, 2026-12-24, session 57) left the teacher at Table 2 0.957 and bc at 0.713:
bc's start-window validation loss is 0.0124 against the zero predictor's 0.0284 and its training loss 0.0015,
an overfit on 1000 searched starts. This searches ``STARTS`` starts (seeds 50000, 50001, ... one per 100 envs,
so the first 1000 are the pipeline's), trains bc on the workspace's ``data/transitions`` plus 1000 or ``STARTS``
of them, and judges both on fresh seeds 2601-2603 x 100 (nominal, Table 2, five jumps).

Usage: python docs/probes/2026-12-24_s57_bc_starts.py OUT_DIR PARAMS STARTS
(PARAMS: the params the workspace's data/transitions were harvested with, e.g. t12 0)
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

from pipeline.config import CHAIN_DIR, load_params
from pipeline.corrector.bc import dataset_roots, train_bc
from pipeline.corrector.search import search_labels, write_search_dataset
from pipeline.evaluation.compare import Entry, outcomes
from pipeline.experts.policy import load_experts

SEEDS = (2601, 2602, 2603)
CONDITIONS = ("nominal", "disturbed", "nominal_5_cycles")


def paired(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    d = a.astype(int).ravel() - b.astype(int).ravel()
    return float(d.mean()), float(d.std(ddof=1) / np.sqrt(d.size))


def main(out: Path, params_path: Path, starts: int) -> None:
    out.mkdir(parents=True, exist_ok=True)
    params = load_params(params_path)
    experts = load_experts(Path(CHAIN_DIR))
    sc = params.corrector.search
    big = out / f"search{starts}"
    if not (big / "start").is_dir():
        t = time.time()
        eps, rep = search_labels(
            experts, params, starts=starts, seed=sc.seed, num_envs=100,
            progress=lambda b, n: print(f"search batch {b}/{n}", flush=True),
        )
        write_search_dataset(big, eps, rep)
        print(f"search {starts}: {time.time() - t:.0f} s", {k: v for k, v in rep.items() if k != "grid"})
    metas = {}
    for label, search in (("bc1000", Path("data/search")), (f"bc{starts}", big)):
        if not (out / label / "model.zip").exists():
            m = train_bc(dataset_roots(Path("data/transitions"), search), experts, params, out / label,
                         epochs=params.corrector.bc.epochs_full, seed=params.seed)
            metas[label] = {k: m[k] for k in ("val_loss_per_transition", "val_loss_zero_per_transition",
                                              "train_loss", "train_frames")}
            print(label, metas[label], flush=True)
    (out / "bc_meta.json").write_text(json.dumps(metas, indent=2))
    res = {}
    for cond in CONDITIONS:
        for label in ("bc1000", f"bc{starts}"):
            e = Entry(label, Path(CHAIN_DIR), "bc", out / label)
            w = np.stack([outcomes(e, params, condition=cond, seed=s, episodes=100) for s in SEEDS])
            res[f"{label}/{cond}"] = w
            print(f"{label:8s} {cond:17s} {' / '.join(f'{x:.2f}' for x in w.mean(1))} ({w.mean():.3f})", flush=True)
        g, s = paired(res[f"bc{starts}/{cond}"], res[f"bc1000/{cond}"])
        print(f"  {cond}: bc{starts} vs bc1000 {g:+.3f} ± {s:.3f}", flush=True)
    np.savez(out / "outcomes.npz", **res)


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]), int(sys.argv[3]))
