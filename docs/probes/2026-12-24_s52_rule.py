"""Session 52's rule (docs/experiments.md): run 5 against the release on seeds 401-403.

Each chain runs under its own params.

Usage: python docs/probes/2026-12-24_s52_rule.py CAND_DIR OUT_DIR
CAND_DIR is models/candidates/2026-12-24_seed1/outs.tar.gz extracted (its params.yaml and models/).
Writes OUT_DIR/outcomes.npz ((3, 100) bool per chain / variant / condition) and prints the three criteria.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.evaluation.compare import Entry, outcomes

SEEDS = (401, 402, 403)
CONDITIONS = ("disturbed", "nominal_5_cycles", "nominal")


def main(cand: Path, out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    chains = {
        "release": (load_params(Path("params.yaml")), Path("models/release"), None),
        "run5": (load_params(cand / "params.yaml"), cand / "models/chain", cand / "models/corrector/rl"),
    }
    res: dict[str, np.ndarray] = {}
    for name, (params, ctrl, rl_dir) in chains.items():
        for variant in ("hard", "rl"):
            entry = Entry(name, ctrl, variant, rl_dir if variant == "rl" else None)
            for cond in CONDITIONS:
                w = np.stack([outcomes(entry, params, condition=cond, seed=s, episodes=100) for s in SEEDS])
                res[f"{name}/{variant}/{cond}"] = w
                per_seed = " / ".join(f"{x:.2f}" for x in w.mean(1))
                print(f"{name:8s} {variant:4s} {cond:17s} {per_seed} ({w.mean():.3f})", flush=True)
    np.savez(out / "outcomes.npz", **res)
    d = (res["run5/hard/disturbed"].astype(int) + res["run5/rl/disturbed"]) - (
        res["release/hard/disturbed"].astype(int) + res["release/rl/disturbed"]
    )
    gain, se = d.mean(), d.std(ddof=1) / np.sqrt(d.size)
    print(f"1. score gain {gain:+.3f} ± {se:.3f} (paired): {'pass' if gain > 2 * se else 'FAIL'}")
    for v in ("hard", "rl"):
        p = res[f"run5/{v}/nominal_5_cycles"].mean()
        print(f"2. five jumps {v} on 401-403: {p:.3f} (>= 0.866; pool with 900 more by hand)")
        print(f"3. nominal {v}: {res[f'run5/{v}/nominal'].mean():.3f} (>= 0.97 needed)")


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]))
