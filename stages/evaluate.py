"""DVC stages `evaluate` and `sweep`: every variant x condition on the evaluation seeds ->
reports/metrics.json and the trajectories the report shows -> reports/trajectories.npz
(``python -m stages.evaluate``), and every variant x Table 2 factor of
``params.sweep`` -> reports/sweep.json (``python -m stages.evaluate sweep``)."""

from __future__ import annotations

import sys
from pathlib import Path

from pipeline.config import load_params
from pipeline.evaluation.matrix import VARIANTS, cell_line, evaluate_matrix, evaluate_sweep, save_trajectories
from pipeline.io import write_json

RUNS = {"matrix": (evaluate_matrix, "reports/metrics.json"), "sweep": (evaluate_sweep, "reports/sweep.json")}
#: the matrix's recorded trajectories, which the report shows
TRAJECTORIES = "reports/trajectories.npz"


def main(
    kind: str = "matrix",
    controller: str = "models/experts",
    correctors: str = "models/corrector",
    params_path: str = "params.yaml",
) -> None:
    run, out = RUNS[kind]
    recorded: dict = {}
    result = run(
        Path(controller),
        load_params(params_path),
        corrector_dirs={v: Path(correctors) / v for v in VARIANTS},
        progress=lambda v, c, cell: print(cell_line(v, c, cell), flush=True),
        **({"recorded": recorded} if kind == "matrix" else {}),
    )
    if kind == "matrix":
        save_trajectories(Path(TRAJECTORIES), recorded)
    write_json(Path(out), result)


if __name__ == "__main__":
    main(*sys.argv[1:])
