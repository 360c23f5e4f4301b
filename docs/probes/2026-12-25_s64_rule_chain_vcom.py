"""Session 64's chain gate (docs/experiments.md, written and committed before the candidate's figures):
the nominal push-off's r_v scoring the CoM's horizontal velocity beside the base's
(``phases.pushoff.velocity_com: 1.0``, session 55's candidate), now with ``robust.draws: 3`` /
``draw_stop_cycles: 0.95`` (session 63), through ``dvc repro train_robust`` in a worktree (seed 1: every
nominal expert and the robust chain retrain).

Session 55 ran this change with one draw: the first-cycle drift fell from -0.22 to -0.07 m (hard) and the
later jumps were lost (five jumps 0.07), in the landing of a weak draw. Session 62 found one draw of the
robust chain a lottery on the later jumps, and the draw rule keeps a good one. Does the drift cut survive
a good draw?

Usage: python docs/probes/2026-12-25_s64_rule_chain_vcom.py OUT_DIR CANDIDATE_CHAIN

Hard switching only (the corrector is not retrained at this gate), fresh seeds 4001-4003 and 4101-4103 x 100
(no earlier session drew them). The candidate goes on to the full ``dvc repro`` (harvest, search, correctors,
matrix) only if all four hold:

1. drift (what the change is for): its nominal landing vs start |x| mean <= 0.15 m on seeds 4001-4003
   (the release's hard: -0.259 m on the matrix seeds);
2. five jumps: >= 0.90, and not below the release's hard switching by more than two paired standard errors;
3. Table 2: not below the release's hard switching by more than two paired standard errors;
4. nominal one cycle: >= 0.98.

2x Table 2 is measured beside them and reported, not decided on.
Writes OUT_DIR/outcomes.npz ((6, 100) bool per entry / condition) and OUT_DIR/drift.json.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.evaluation.compare import Entry, outcomes
from pipeline.evaluation.matrix import evaluate

SEEDS = (4001, 4002, 4003, 4101, 4102, 4103)
CONDITIONS = ("nominal_5_cycles", "disturbed", "nominal", "disturbed_2x")
RELEASE = Path("models/release")


def paired(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    d = a.astype(int).ravel() - b.astype(int).ravel()
    return float(d.mean()), float(d.std(ddof=1) / np.sqrt(d.size))


def main(out: Path, chain: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    params = load_params(Path("params.yaml"))
    entries = [Entry("release_hard", RELEASE, "hard"), Entry("cand_hard", chain, "hard")]
    drift: dict[str, list[float]] = {}
    for e in entries:
        xs = []
        for s in SEEDS[:3]:
            cell = evaluate(e.controller, params, variant=e.variant, episodes=100, seed=s)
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
    x = abs(drift["cand_hard"][0])
    g2, s2 = paired(res["cand_hard/nominal_5_cycles"], res["release_hard/nominal_5_cycles"])
    f2 = res["cand_hard/nominal_5_cycles"].mean()
    g3, s3 = paired(res["cand_hard/disturbed"], res["release_hard/disturbed"])
    nom = res["cand_hard/nominal"].mean()
    g4, s4 = paired(res["cand_hard/disturbed_2x"], res["release_hard/disturbed_2x"])
    ok = [x <= 0.15, f2 >= 0.90 and g2 >= -2 * s2, g3 >= -2 * s3, nom >= 0.98]
    print(f"1. drift |x| {x:.3f} m: {'pass' if ok[0] else 'FAIL'}")
    print(f"2. five jumps {f2:.3f}, vs release hard {g2:+.3f} ± {s2:.3f}: {'pass' if ok[1] else 'FAIL'}")
    print(f"3. Table 2 vs release hard {g3:+.3f} ± {s3:.3f}: {'pass' if ok[2] else 'FAIL'}")
    print(f"4. nominal {nom:.3f}: {'pass' if ok[3] else 'FAIL'}")
    print(f"  (2x Table 2 vs release hard {g4:+.3f} ± {s4:.3f}; reported, not decided on)")
    print("GO ON" if all(ok) else "STOP")


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]))
