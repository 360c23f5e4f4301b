"""Session 53 (reported, not decided on): the release's rl corrector with evaluate.corrector_windows
(params.yaml: start, t12) and hard switching on the held-out seed sets earlier sessions judged on, so
the README's pooled figures are of the corrector as deployed.

Usage: python docs/probes/2026-12-24_s53_heldout_masked.py OUT_DIR
Writes OUT_DIR/outcomes.npz ((3, 100) bool per set / variant / condition) and prints per-set and
pooled success rates.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.evaluation.compare import Entry, outcomes

SETS = {
    "probe": (201, 202, 203),
    "validation": (301, 302, 303),
    "rule52": (401, 402, 403),
    "s52a": (601, 602, 603),
    "s52b": (701, 702, 703),
    "s52c": (801, 802, 803),
    "s52d": (901, 902, 903),
    "rule53": (1101, 1102, 1103),
    "rule53b": (1201, 1202, 1203),
}
CONDITIONS = ("nominal_5_cycles", "disturbed")
RELEASE = Path("models/release")


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    params = load_params(Path("params.yaml"))
    print("rl acts in", params.evaluate.corrector_windows, flush=True)
    res: dict[str, np.ndarray] = {}
    for variant in ("hard", "rl"):
        entry = Entry(variant, RELEASE, variant, RELEASE / "corrector" / "rl" if variant == "rl" else None)
        for cond in CONDITIONS:
            for name, seeds in SETS.items():
                w = np.stack([outcomes(entry, params, condition=cond, seed=s, episodes=100) for s in seeds])
                res[f"{name}/{variant}/{cond}"] = w
                per_seed = " / ".join(f"{x:.2f}" for x in w.mean(1))
                print(f"{name:10s} {variant:4s} {cond:17s} {per_seed} ({w.mean():.3f})", flush=True)
            np.savez(out / "outcomes.npz", **res)
            pooled = np.concatenate([res[f"{n}/{variant}/{cond}"].ravel() for n in SETS])
            print(f"pooled     {variant:4s} {cond:17s} {pooled.mean():.3f} over {pooled.size}", flush=True)


if __name__ == "__main__":
    main(Path(sys.argv[1]))
