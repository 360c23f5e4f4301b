"""Session 58 probe: search labels that keep the zero correction wherever it already completes the cycle.

Session 57 left bc at Table 2 0.777 on the matrix, *below* hard switching (0.807), while its teacher reaches
0.957. The search label (``corrector.search.score: success``) is the completed candidate of the smallest
touchdown offset: on 4000 searched starts the zero candidate completes 0.867 of them, yet only 0.20 of the
labels are zero. So bc learns a correction nearly everywhere, and where its guess is off it breaks starts
that hard switching lands. The "zero first" label is the zero correction where the zero candidate completes
the cycle, else the search label. On the searched starts its teacher completes exactly the same cycles.

Steps (each resumes from OUT_DIR):

1. ``candidate_outcomes`` on the first 4000 searched starts (seeds 50000-50039 x 100, the pipeline's); the
   (off, win) arrays of each batch go to OUT_DIR/outcomes/<seed>.npz. The present label is recomputed
   from them and checked against session 57's dataset of the same starts (S57/search4000).
2. The zero-first labels, their frames (``_frames``) -> OUT_DIR/search_zf4000/start; bc on them
   (+ the workspace's data/transitions) -> OUT_DIR/bc_zf4000.
3. The 8000 present-label starts of session 57 (S57/search4000 + S57/search_more4000) merged into one
   dataset -> OUT_DIR/search8000/start; bc -> OUT_DIR/bc8000 (the 8000 point session 57 meant to measure).
4. hard, bc4000 (S57), bc_zf4000 and bc8000 on fresh seeds 2901-2903 x 100: nominal, Table 2, five jumps.

5. (``outcomes_more``, ``bc_zf8000``) the same for 8000 starts: seeds 50000-50079 x 100 -> OUT_DIR/bc_zf8000.
6. (``bc_cover``) "cover" labels (:func:`cover_labels`) of the first 4000 -> OUT_DIR/bc_cover4000.

Usage: python docs/probes/2026-12-24_s58_zero_first.py OUT_DIR PARAMS S57
       [outcomes|bc_zf|bc8000|outcomes_more|bc_zf8000|bc_cover|judge]...
(PARAMS: the params the workspace's data/transitions were harvested with: t12 0; S57: /tmp/s57)
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

from pipeline.config import CHAIN_DIR, load_params
from pipeline.corrector.bc import dataset_roots, train_bc
from pipeline.corrector.search import (
    _frames,
    candidate_outcomes,
    candidate_scores,
    candidates,
    write_search_dataset,
)
from pipeline.data import keys as K
from pipeline.data.datasets import read_table
from pipeline.evaluation.compare import Entry, outcomes
from pipeline.experts.policy import load_experts
from pipeline.task.disturbance import Disturbance

SEEDS = (2901, 2902, 2903)
CONDITIONS = ("nominal", "disturbed", "nominal_5_cycles")
BATCHES = 40


def paired(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    d = a.astype(int).ravel() - b.astype(int).ravel()
    return float(d.mean()), float(d.std(ddof=1) / np.sqrt(d.size))


def episodes_of(root: Path) -> list[dict[str, np.ndarray]]:
    """A dataset's episodes as write_dataset takes them (feature key -> (T, ...) array)."""
    tab = read_table(root)
    ep = np.asarray(tab.column("episode_index").to_pylist())
    cols = {k: np.asarray(tab.column(k).to_pylist()) for k in K.FEATURES}
    return [{k: v[ep == e] for k, v in cols.items()} for e in np.unique(ep)]


def step_outcomes(out: Path, params, experts, batches: range = range(BATCHES)) -> None:
    sc = params.corrector.search
    dist = Disturbance.table2(tuple(params.corrector.rl.disturb_scale))
    (out / "outcomes").mkdir(parents=True, exist_ok=True)
    for b in batches:
        f = out / "outcomes" / f"{sc.seed + b}.npz"
        if f.exists():
            continue
        t = time.time()
        off, win = candidate_outcomes(experts, params, seed=sc.seed + b, num_envs=100, disturbance=dist,
                                      top_k=sc.top_k)
        np.savez(f, off=off, win=win)
        print(f"outcomes batch {b + 1}/{batches.stop}: {time.time() - t:.0f} s, zero wins {win[0].mean():.2f}", flush=True)


def load_outcomes(out: Path, params, batches: range = range(BATCHES)) -> tuple[np.ndarray, np.ndarray]:
    sc = params.corrector.search
    z = [np.load(out / "outcomes" / f"{sc.seed + b}.npz") for b in batches]
    return np.concatenate([a["off"] for a in z], 1), np.concatenate([a["win"] for a in z], 1)


def labels_of(off: np.ndarray, win: np.ndarray, score: str) -> np.ndarray:
    """(n,) each start's label (candidate index) under a ``corrector.search.score``, as the pipeline picks it."""
    return np.argmin(candidate_scores(off, win, score), axis=0)


def write_and_train(out: Path, name: str, labels: np.ndarray, off: np.ndarray, batches: range, params,
                    experts) -> None:
    """The frames of ``labels`` (n,) on the starts of ``batches`` -> OUT/search_<name>/start; bc -> OUT/bc_<name>."""
    sc = params.corrector.search
    cand = candidates(params)
    root = out / f"search_{name}"
    if not (root / "start").is_dir():
        dist = Disturbance.table2(tuple(params.corrector.rl.disturb_scale))
        eps = []
        for i, b in enumerate(batches):
            eps += _frames(experts, params, sc.seed + b, 100, cand[labels[i * 100:(i + 1) * 100]], dist)
        rep = {"starts": len(eps), "seed": sc.seed, "candidates": len(cand), "grid": list(sc.grid),
               "touchdown_offset_median_zero": float(np.median(off[0])),
               "touchdown_offset_median_best": float(np.median(off[labels, np.arange(off.shape[1])])),
               "share_zero_label": float((labels == 0).mean())}
        write_search_dataset(root, eps, rep)
    train(out, f"bc_{name}", root, params, experts)


def step_bc_zf(out: Path, params, experts, s57: Path) -> None:
    off, win = load_outcomes(out, params)
    present, zf = labels_of(off, win, "success"), labels_of(off, win, "success_zero")
    # check: the present labels are session 57's dataset labels (its first frame of each start)
    tab = read_table(s57 / "search4000" / "start")
    ep = np.asarray(tab.column("episode_index").to_pylist())
    lab = np.asarray(tab.column(K.TEACHER).to_pylist())
    first = np.stack([lab[np.flatnonzero(ep == e)[0]] for e in np.unique(ep)])
    ok = np.allclose(first, candidates(params)[present][: len(first)])
    print(f"present labels reproduce session 57's: {ok} ({len(first)} episodes)", flush=True)
    stats = {
        "starts": int(off.shape[1]),
        "zero_wins": float(win[0].mean()),
        "any_run_wins": float(win.any(0).mean()),
        "present_zero_label": float((present == 0).mean()),
        "zf_zero_label": float((zf == 0).mean()),
        "present_reproduced": bool(ok),
    }
    print(stats, flush=True)
    (out / "zf_stats.json").write_text(json.dumps(stats, indent=2))
    write_and_train(out, "zf4000", zf, off, range(BATCHES), params, experts)


def train(out: Path, label: str, search: Path, params, experts) -> None:
    if (out / label / "model.zip").exists():
        return
    m = train_bc(dataset_roots(Path("data/transitions"), search), experts, params, out / label,
                 epochs=params.corrector.bc.epochs_full, seed=params.seed)
    meta = {k: m[k] for k in ("val_loss_per_transition", "val_loss_zero_per_transition", "train_loss",
                              "train_frames")}
    (out / f"{label}_meta.json").write_text(json.dumps(meta, indent=2))
    print(label, meta, flush=True)


def step_bc8000(out: Path, params, experts, s57: Path) -> None:
    root = out / "search8000"
    if not (root / "start").is_dir():
        eps = episodes_of(s57 / "search4000" / "start") + episodes_of(s57 / "search_more4000" / "start")
        rep = json.loads((s57 / "search4000" / "start" / "search.json").read_text())
        rep["starts"] = len(eps)
        write_search_dataset(root, eps, rep)
        print(f"merged {len(eps)} starts", flush=True)
    train(out, "bc8000", root, params, experts)


def step_bc_zf8000(out: Path, params, experts) -> None:
    """The 8000-start point of ``success_zero``: seeds 50000-50079 x 100."""
    batches = range(2 * BATCHES)
    off, win = load_outcomes(out, params, batches)
    zf = labels_of(off, win, "success_zero")
    print(f"8000: zero wins {win[0].mean():.4f}, zero labels {(zf == 0).mean():.4f}", flush=True)
    write_and_train(out, "zf8000", zf, off, batches, params, experts)


def cover_labels(off: np.ndarray, win: np.ndarray) -> np.ndarray:
    """(n,) "cover" labels: zero where the zero candidate's cycle completes; else, among the candidates whose cycle
    completed, the one that completes on the most starts needing a correction (fewer distinct labels for bc to
    choose among); zero where none completed (no candidate is known to work there)."""
    need = ~win[0]
    count = win[:, need].sum(1)  # (K,) on how many starts needing a correction each candidate completes
    pick = np.argmax(np.where(win, count[:, None], -1), axis=0)
    return np.where(need & win.any(0), pick, 0)


def step_bc_cover(out: Path, params, experts) -> None:
    off, win = load_outcomes(out, params)
    lab = cover_labels(off, win)
    print(f"cover: zero labels {(lab == 0).mean():.4f}, distinct corrections {len(np.unique(lab[lab != 0]))}, "
          f"top counts {np.sort(np.bincount(lab[lab != 0]))[::-1][:6]}", flush=True)
    write_and_train(out, "cover4000", lab, off, range(BATCHES), params, experts)


def step_judge(out: Path, params, s57: Path) -> None:
    entries = [
        Entry("hard", Path(CHAIN_DIR), "hard"),
        Entry("bc4000", Path(CHAIN_DIR), "bc", s57 / "bc4000"),
        Entry("bc_zf4000", Path(CHAIN_DIR), "bc", out / "bc_zf4000"),
        Entry("bc8000", Path(CHAIN_DIR), "bc", out / "bc8000"),
        Entry("bc_zf8000", Path(CHAIN_DIR), "bc", out / "bc_zf8000"),
        Entry("bc_cover4000", Path(CHAIN_DIR), "bc", out / "bc_cover4000"),
    ]
    entries = [e for e in entries if e.corrector is None or (e.corrector / "model.zip").exists()]
    res = {}
    for cond in CONDITIONS:
        for e in entries:
            f = out / "judge" / f"{e.label}_{cond}.npy"  # each cell once: entries judged in separate runs
            if not f.exists():
                f.parent.mkdir(exist_ok=True)
                np.save(f, np.stack([outcomes(e, params, condition=cond, seed=s, episodes=100) for s in SEEDS]))
            w = res[f"{e.label}/{cond}"] = np.load(f)
            print(f"{e.label:10s} {cond:17s} {' / '.join(f'{x:.2f}' for x in w.mean(1))} ({w.mean():.3f})",
                  flush=True)
        for e in entries[1:]:
            for ref in ("hard", "bc4000"):
                if ref != e.label:
                    m, s = paired(res[f"{e.label}/{cond}"], res[f"{ref}/{cond}"])
                    print(f"  {cond}: {e.label} vs {ref} {m:+.3f} ± {s:.3f}", flush=True)
    np.savez(out / "outcomes_judge.npz", **res)


def main(out: Path, params_path: Path, s57: Path, steps: list[str]) -> None:
    out.mkdir(parents=True, exist_ok=True)
    params = load_params(params_path)
    experts = load_experts(Path(CHAIN_DIR))
    for step in steps:
        if step == "outcomes":
            step_outcomes(out, params, experts)
        elif step == "bc_zf":
            step_bc_zf(out, params, experts, s57)
        elif step == "outcomes_more":
            step_outcomes(out, params, experts, range(BATCHES, 2 * BATCHES))
        elif step == "bc_cover":
            step_bc_cover(out, params, experts)
        elif step == "bc_zf8000":
            step_bc_zf8000(out, params, experts)
        elif step == "bc8000":
            step_bc8000(out, params, experts, s57)
        elif step == "judge":
            step_judge(out, params, s57)
        else:
            raise SystemExit(f"unknown step {step}")


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3]), sys.argv[4:])
