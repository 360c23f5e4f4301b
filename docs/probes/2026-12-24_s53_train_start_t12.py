"""Session 53's second rule (docs/experiments.md, written before its figures): a corrector trained in
the windows it is deployed in, ``corrector.windows: [start, t12]`` (BC on those windows' frames, PPO
acting in them), against the release's (trained in start, t12, t23; deployed in start, t12).

Usage: python docs/probes/2026-12-24_s53_train_start_t12.py CAND_RL_DIR OUT_DIR

Fresh seeds 1401-1403 and 1501-1503 x 100 (no session drew them). Both under params.yaml (the
release's chain, hard switching beside them). Adopted only if all three hold:
1. its Table 2 beats the released rl's by more than one paired standard error (a retrained corrector
   must gain, not tie);
2. its five jumps are not below hard switching's by more than one paired standard error;
3. its nominal one-cycle success is >= 0.97.
Writes OUT_DIR/outcomes.npz and prints the criteria.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.evaluation.compare import Entry, outcomes

SEEDS = (1401, 1402, 1403, 1501, 1502, 1503)
CONDITIONS = ("disturbed", "nominal_5_cycles", "nominal", "disturbed_2x")
RELEASE = Path("models/release")


def paired(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    d = a.astype(int).ravel() - b.astype(int).ravel()
    return float(d.mean()), float(d.std(ddof=1) / np.sqrt(d.size))


def main(cand: Path, out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    params = load_params(Path("params.yaml"))
    entries = [
        Entry("hard", RELEASE, "hard"),
        Entry("released_rl", RELEASE, "rl", RELEASE / "corrector" / "rl"),
        Entry("cand_rl", RELEASE, "rl", cand),
    ]
    res: dict[str, np.ndarray] = {}
    for cond in CONDITIONS:
        for e in entries:
            w = np.stack([outcomes(e, params, condition=cond, seed=s, episodes=100) for s in SEEDS])
            res[f"{e.label}/{cond}"] = w
            per_seed = " / ".join(f"{x:.2f}" for x in w.mean(1))
            print(f"{e.label:12s} {cond:17s} {per_seed} ({w.mean():.3f})", flush=True)
        np.savez(out / "outcomes.npz", **res)
    g1, s1 = paired(res["cand_rl/disturbed"], res["released_rl/disturbed"])
    g2, s2 = paired(res["cand_rl/nominal_5_cycles"], res["hard/nominal_5_cycles"])
    nom = res["cand_rl/nominal"].mean()
    print(f"1. Table 2 vs released rl {g1:+.3f} ± {s1:.3f}: {'pass' if g1 > s1 else 'FAIL'}")
    print(f"2. five jumps vs hard {g2:+.3f} ± {s2:.3f}: {'pass' if g2 >= -s2 else 'FAIL'}")
    print(f"3. nominal {nom:.3f}: {'pass' if nom >= 0.97 else 'FAIL'}")


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]))
