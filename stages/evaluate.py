"""DVC stage `evaluate`: every variant x condition on the evaluation seeds -> reports/metrics.json."""

from __future__ import annotations

import sys
from pathlib import Path

from pipeline.cli import write_json
from pipeline.config import load_params
from pipeline.evaluate import VARIANTS, cell_line, evaluate_matrix


def main(
    controller: str = "models/experts",
    correctors: str = "models/corrector",
    out: str = "reports/metrics.json",
    params_path: str = "params.yaml",
) -> None:
    dirs = {v: Path(correctors) / v for v in VARIANTS}
    matrix = evaluate_matrix(
        Path(controller),
        load_params(params_path),
        corrector_dirs=dirs,
        progress=lambda v, c, cell: print(cell_line(v, c, cell), flush=True),
    )
    write_json(Path(out), matrix)


if __name__ == "__main__":
    main(*sys.argv[1:])
