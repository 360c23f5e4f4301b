"""DVC stages `evaluate`, `evaluate_ablation` and `sweep`: every variant x condition on the evaluation
seeds -> reports/metrics.json and the trajectories the report shows -> reports/trajectories.npz
(``python -m stages.evaluate``); the same matrix of ``params.ablation``'s chain (the nominal-trained
release) -> reports/ablation.json (``python -m stages.evaluate ablation``); and every variant x Table 2
factor of ``params.sweep`` -> reports/sweep.json (``python -m stages.evaluate sweep``)."""

from __future__ import annotations

import sys
from pathlib import Path

from pipeline.config import CHAIN_DIR, VARIANTS, load_params
from pipeline.errors import ConfigError
from pipeline.evaluation.matrix import cell_line, evaluate_matrix, evaluate_sweep, save_trajectories
from pipeline.io import write_json

RUNS = {"matrix": (evaluate_matrix, "reports/metrics.json"), "sweep": (evaluate_sweep, "reports/sweep.json")}
#: the ablation's matrix (``params.ablation``)
ABLATION = "reports/ablation.json"
#: the matrix's recorded trajectories, which the report shows
TRAJECTORIES = "reports/trajectories.npz"


def main(
    kind: str = "matrix",
    controller: str = CHAIN_DIR,
    correctors: str = "models/corrector",
    params_path: str = "params.yaml",
) -> None:
    params = load_params(params_path)
    if kind == "ablation":
        ab = params.ablation
        if ab is None:
            raise ConfigError(f"{params_path}: no 'ablation' block (the chain to set beside this one)")
        chain = Path(ab.controller)
        result = evaluate_matrix(
            chain,
            params.ablation_params(),
            variants=ab.variants,
            corrector_dirs={v: chain / "corrector" / v for v in ab.variants},
            progress=lambda v, c, cell: print(f"{chain}: " + cell_line(v, c, cell), flush=True),
        )
        write_json(Path(ABLATION), result)
        return
    if kind not in RUNS:
        raise ConfigError(f"unknown evaluation {kind!r}; expected matrix, ablation or sweep")
    run, out = RUNS[kind]
    recorded: dict = {}
    result = run(
        Path(controller),
        params,
        corrector_dirs={v: Path(correctors) / v for v in VARIANTS},
        progress=lambda v, c, cell: print(cell_line(v, c, cell), flush=True),
        **({"recorded": recorded} if kind == "matrix" else {}),
    )
    if kind == "matrix":
        save_trajectories(Path(TRAJECTORIES), recorded)
    write_json(Path(out), result)


if __name__ == "__main__":
    main(*sys.argv[1:])
