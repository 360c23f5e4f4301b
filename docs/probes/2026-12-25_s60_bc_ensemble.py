"""Session 60 probe: does an average of bc correctors (bagging: each its own seed, so its own split and init)
gain over one?

Session 58 measured that the draw of 4000 searched starts alone moves bc's Table 2 by ~0.06 and that twice the
`success_zero` starts left it where it was: bc's output carries variance from its data and its fit. An average of
M bc networks (the pipeline's data: data/search/start + data/transitions, the pipeline's params; seeds 1..M, seed 0
being the pipeline's own bc, models/corrector/bc) removes the fit's share of it. Judged in simulation (Table 2 x 1,
nominal, five jumps) on fresh seeds, paired against hard switching and the pipeline's rl (= its bc) on the same starts.

Usage: python docs/probes/2026-12-25_s60_bc_ensemble.py OUT M SEED ... (session 60: /tmp/s60 5 3601 3602 3603)
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import pipeline.evaluation.matrix as matrix
from pipeline.config import load_params
from pipeline.corrector.bc import dataset_roots, train_bc
from pipeline.corrector.net import load_corrector
from pipeline.experts.policy import load_experts
from pipeline.task.disturbance import NOMINAL, Disturbance

params = load_params(Path("params.yaml"))
CONDITIONS = {"table2": (Disturbance.table2(1.0), 1), "nominal": (NOMINAL, 1), "five": (NOMINAL, 5)}


def members(out: Path, m: int) -> list[Path]:
    experts = load_experts(Path("models/chain"))
    roots = dataset_roots(Path("data/transitions"), Path("data/search"))
    dirs = [Path("models/corrector/bc")]
    for s in range(1, m):
        d = out / f"bc_seed{s}"
        if not (d / "model.zip").exists():
            train_bc(roots, experts, params, d, epochs=params.corrector.bc.epochs_full, seed=s)
            print(f"trained {d}", flush=True)
        dirs.append(d)
    return dirs


def ensemble(dirs: list[Path]):
    nets = [load_corrector(d) for d in dirs]

    def corr(inp):
        return np.mean([n(inp) for n in nets], axis=0)

    corr.windows = getattr(nets[0], "windows", None)
    return corr


def main(out: Path, m: int, seeds: list[int]) -> None:
    dirs = members(out, m)
    real = matrix.make_corrector
    ens = ensemble(dirs)
    for cond, (dist, cycles) in CONDITIONS.items():
        res: dict[str, list[np.ndarray]] = {"hard": [], "bc": [], "ensemble": []}
        for s in seeds:
            kw = dict(episodes=100, seed=s, max_time=6.0, disturbance=dist, outcomes=True, cycles=cycles)
            matrix.make_corrector = real
            res["hard"].append(matrix.evaluate(Path("models/chain"), params, variant="hard", **kw)["success"])
            res["bc"].append(
                matrix.evaluate(
                    Path("models/chain"),
                    params,
                    variant="bc",
                    corrector_dir=Path("models/corrector/bc"),
                    **kw,
                )["success"]
            )
            matrix.make_corrector = lambda v, c, d: ens
            res["ensemble"].append(
                matrix.evaluate(Path("models/chain"), params, variant="bc", **kw)["success"]
            )
        matrix.make_corrector = real
        a = {k: np.concatenate(v).astype(int) for k, v in res.items()}
        per = "; ".join(
            f"{k} {' / '.join(f'{x.mean():.2f}' for x in v)} ({a[k].mean():.3f})" for k, v in res.items()
        )
        pair = "; ".join(
            f"ensemble vs {k} {(a['ensemble'] - a[k]).mean():+.3f} +- "
            f"{(a['ensemble'] - a[k]).std(ddof=1) / np.sqrt(a[k].size):.3f}"
            for k in ("hard", "bc")
        )
        print(f"{cond} (M {m}): {per}; {pair}", flush=True)


if __name__ == "__main__":
    main(Path(sys.argv[1]), int(sys.argv[2]), [int(a) for a in sys.argv[3:]])
