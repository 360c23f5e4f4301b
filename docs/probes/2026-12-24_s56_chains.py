"""Session 56: chains side by side under hard switching, each from its own folder (pushoff/ flight/
landing/), on the same starts: nominal landing vs start (x, y means, m; the drift), one nominal cycle,
five nominal jumps and one Table 2 cycle, success per seed set and the paired difference from the first.

    python docs/probes/2026-12-24_s56_chains.py SEEDS LABEL=CHAIN [LABEL=CHAIN ...]

SEEDS: comma-separated seed sets (100 episodes each); the drift is the mean over them.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.evaluation.compare import Entry, outcomes
from pipeline.evaluation.matrix import evaluate

CONDITIONS = ("nominal", "nominal_5_cycles", "disturbed")


def main(seeds: list[int], chains: dict[str, Path]) -> None:
    params = load_params(Path("params.yaml"))
    first: dict[str, np.ndarray] = {}
    for label, chain in chains.items():
        xy = [
            [c["landing_vs_start_x_m_mean"], c["landing_vs_start_y_m_mean"]]
            for c in (evaluate(chain, params, variant="hard", episodes=100, seed=s) for s in seeds)
        ]
        x, y = np.mean(xy, axis=0)
        line = [f"{label:10s} drift x {x:+.3f} y {y:+.3f}"]
        for cond in CONDITIONS:
            w = np.stack([outcomes(Entry(label, chain, "hard"), params, condition=cond, seed=s, episodes=100)
                          for s in seeds]).astype(int)  # fmt: skip
            per = "/".join(f"{v:.2f}" for v in w.mean(1))
            cell = f"{cond} {per} ({w.mean():.3f})"
            if cond in first:
                d = (w - first[cond]).ravel()
                cell += f" {d.mean():+.3f}±{d.std(ddof=1) / np.sqrt(d.size):.3f}"
            else:
                first[cond] = w
            line.append(cell)
        print(" | ".join(line), flush=True)


if __name__ == "__main__":
    seeds = [int(s) for s in sys.argv[1].split(",")]
    main(seeds, {a.split("=", 1)[0]: Path(a.split("=", 1)[1]) for a in sys.argv[2:]})
