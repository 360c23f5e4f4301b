"""Session 57 probe, the next point of bc against its data: 8000 searched starts, the 4000 of
``2026-12-24_s57_bc_starts.py`` (OUT_DIR/search4000) plus 4000 more (seeds 50040-50079 x 100), judged like it
on fresh seeds 2601-2603 x 100 against OUT_DIR/bc4000.

Usage: python docs/probes/2026-12-24_s57_bc_starts_8000.py OUT_DIR PARAMS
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


def main(out: Path, params_path: Path) -> None:
    params = load_params(params_path)
    experts = load_experts(Path(CHAIN_DIR))
    more = out / "search_more4000"
    if not (more / "start").is_dir():
        t = time.time()
        eps, rep = search_labels(
            experts, params, starts=4000, seed=params.corrector.search.seed + 40, num_envs=100,
            progress=lambda b, n: print(f"search batch {b}/{n}", flush=True),
        )
        write_search_dataset(more, eps, rep)
        print(f"search 4000 more: {time.time() - t:.0f} s", {k: v for k, v in rep.items() if k != "grid"})
    roots = dataset_roots(Path("data/transitions"), out / "search4000") + [more / "start"]
    if not (out / "bc8000" / "model.zip").exists():
        m = train_bc(roots, experts, params, out / "bc8000", epochs=params.corrector.bc.epochs_full, seed=params.seed)
        meta = {k: m[k] for k in ("val_loss_per_transition", "val_loss_zero_per_transition", "train_loss", "train_frames")}
        (out / "bc8000_meta.json").write_text(json.dumps(meta, indent=2))
        print("bc8000", meta, flush=True)
    res = {}
    for cond in CONDITIONS:
        for label in ("bc4000", "bc8000"):
            e = Entry(label, Path(CHAIN_DIR), "bc", out / label)
            w = np.stack([outcomes(e, params, condition=cond, seed=s, episodes=100) for s in SEEDS])
            res[f"{label}/{cond}"] = w
            print(f"{label:8s} {cond:17s} {' / '.join(f'{x:.2f}' for x in w.mean(1))} ({w.mean():.3f})", flush=True)
        d = res[f"bc8000/{cond}"].astype(int).ravel() - res[f"bc4000/{cond}"].astype(int).ravel()
        print(f"  {cond}: bc8000 vs bc4000 {d.mean():+.3f} ± {d.std(ddof=1) / np.sqrt(d.size):.3f}", flush=True)
    np.savez(out / "outcomes_8000.npz", **res)


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]))
