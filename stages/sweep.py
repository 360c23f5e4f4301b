"""DVC stage `sweep`: each variant at 0, 0.5, 1, 2, 3 x Table 2 (``params.sweep``) -> reports/sweep.json."""

from __future__ import annotations

import sys
from pathlib import Path

from pipeline.cli import write_json
from pipeline.config import load_params
from pipeline.evaluate import VARIANTS, cell_line, evaluate_sweep


def main(
    controller: str = "models/experts",
    correctors: str = "models/corrector",
    out: str = "reports/sweep.json",
    params_path: str = "params.yaml",
) -> None:
    dirs = {v: Path(correctors) / v for v in VARIANTS}
    sweep = evaluate_sweep(
        Path(controller),
        load_params(params_path),
        corrector_dirs=dirs,
        progress=lambda v, c, cell: print(cell_line(v, c, cell), flush=True),
    )
    write_json(Path(out), sweep)


if __name__ == "__main__":
    main(*sys.argv[1:])
