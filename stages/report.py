"""DVC stage `report`: the matrix, the sweep, plots, filmstrip and video -> reports/report.md."""

from __future__ import annotations

import sys
from pathlib import Path

from pipeline.config import CHAIN_DIR, load_params
from pipeline.reporting.report import build_report


def main(
    controller: str = CHAIN_DIR,
    correctors: str = "models/corrector",
    out: str = "reports",
    params_path: str = "params.yaml",
) -> None:
    path = build_report(
        controller=Path(controller),
        correctors={v: Path(correctors) / v for v in ("bc", "rl")},
        metrics_path=Path(out) / "metrics.json",
        sweep_path=Path(out) / "sweep.json",
        trajectories_path=Path(out) / "trajectories.npz",
        experts_path=Path(out) / "experts.json",
        ablation_path=Path(out) / "ablation.json",
        out=Path(out),
        params=load_params(params_path),
        progress=lambda s: print(s, flush=True),
    )
    print(f"report -> {path}")


if __name__ == "__main__":
    main(*sys.argv[1:])
