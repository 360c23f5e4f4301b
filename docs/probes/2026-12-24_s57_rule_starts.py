"""Session 57's rule (docs/experiments.md, written and committed before its dvc repro): the teacher without the
takeoff ramp (``corrector.teacher.ramp_steps.t12: 0``) and four times the search-labelled starts
(``corrector.search.starts_full: 4000``); the released chain unchanged, so ``dvc repro`` starts at ``harvest`` /
``search_teacher``: bc and rl retrain on the new labels.

Usage: python docs/probes/2026-12-24_s57_rule_starts.py OUT_DIR [CANDIDATE_CHAIN CANDIDATE_RL]
(default: models/chain models/corrector/rl, the workspace after that dvc repro)

Fresh seeds 2701-2703 and 2801-2803 x 100 (no earlier session drew them); each controller as deployed
(the params' evaluate.corrector_windows). The candidate rl is released only if all three hold:

1. Table 2, rl: the candidate not below the release by more than two paired standard errors;
2. five jumps: its rl >= 0.90 and not below the release's rl by more than two paired standard errors;
3. nominal one cycle: its rl >= 0.97.

Hard switching is the same chain in both (a check that the chain is the release's: equal outcomes).
Writes OUT_DIR/outcomes.npz ((6, 100) bool per entry / condition) and OUT_DIR/drift.json."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.evaluation.compare import Entry, outcomes
from pipeline.evaluation.matrix import evaluate

SEEDS = (2701, 2702, 2703, 2801, 2802, 2803)
CONDITIONS = ("nominal_5_cycles", "disturbed", "nominal", "disturbed_2x")
RELEASE = Path("models/release")


def paired(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    d = a.astype(int).ravel() - b.astype(int).ravel()
    return float(d.mean()), float(d.std(ddof=1) / np.sqrt(d.size))


def main(out: Path, chain: Path, rl: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    params = load_params(Path("params.yaml"))
    entries = [
        Entry("release_hard", RELEASE, "hard"),
        Entry("release_rl", RELEASE, "rl", RELEASE / "corrector" / "rl"),
        Entry("cand_hard", chain, "hard"),
        Entry("cand_rl", chain, "rl", rl),
    ]
    drift: dict[str, list[float]] = {}
    for e in entries:
        xs = []
        for s in SEEDS[:3]:
            cell = evaluate(
                e.controller, params, variant=e.variant, episodes=100, seed=s, corrector_dir=e.corrector
            )
            xs.append([cell["landing_vs_start_x_m_mean"], cell["landing_vs_start_y_m_mean"]])
        drift[e.label] = np.mean(xs, axis=0).tolist()
        print(
            f"{e.label:13s} nominal landing vs start x {drift[e.label][0]:+.3f} y {drift[e.label][1]:+.3f}",
            flush=True,
        )
    (out / "drift.json").write_text(json.dumps(drift, indent=2))
    res: dict[str, np.ndarray] = {}
    for cond in CONDITIONS:
        for e in entries:
            w = np.stack([outcomes(e, params, condition=cond, seed=s, episodes=100) for s in SEEDS])
            res[f"{e.label}/{cond}"] = w
            per_seed = " / ".join(f"{x:.2f}" for x in w.mean(1))
            print(f"{e.label:13s} {cond:17s} {per_seed} ({w.mean():.3f})", flush=True)
        np.savez(out / "outcomes.npz", **res)
    g1, s1 = paired(res["cand_rl/disturbed"], res["release_rl/disturbed"])
    f_rl = res["cand_rl/nominal_5_cycles"].mean()
    g2, s2 = paired(res["cand_rl/nominal_5_cycles"], res["release_rl/nominal_5_cycles"])
    nom = res["cand_rl/nominal"].mean()
    ok = [g1 >= -2 * s1, f_rl >= 0.90 and g2 >= -2 * s2, nom >= 0.97]
    print(f"1. Table 2 rl vs release {g1:+.3f} ± {s1:.3f}: {'pass' if ok[0] else 'FAIL'}")
    print(f"2. five jumps rl {f_rl:.3f}, vs release {g2:+.3f} ± {s2:.3f}: {'pass' if ok[1] else 'FAIL'}")
    print(f"3. nominal {nom:.3f}: {'pass' if ok[2] else 'FAIL'}")
    for cond in CONDITIONS:
        g, s = paired(res[f"cand_hard/{cond}"], res[f"release_hard/{cond}"])
        print(f"  (hard {cond}: cand vs release {g:+.3f} ± {s:.3f})")
    print("ADOPT" if all(ok) else "REJECT")


if __name__ == "__main__":
    a = sys.argv[1:]
    main(
        Path(a[0]),
        Path(a[1]) if len(a) > 1 else Path("models/chain"),
        Path(a[2]) if len(a) > 2 else Path("models/corrector/rl"),
    )
