"""DVC stage `evaluate`: every variant x condition on the evaluation seeds -> reports/metrics.json."""

from __future__ import annotations

import sys
from pathlib import Path

from pipeline.cli import write_json
from pipeline.config import load_params
from pipeline.evaluate import evaluate_matrix


def main(
    controller: str = "models/experts",
    correctors: str = "models/corrector",
    out: str = "reports/metrics.json",
    params_path: str = "params.yaml",
) -> None:
    params = load_params(params_path)

    def progress(variant: str, cond: str, c: dict) -> None:
        print(
            f"{variant:>7}/{cond:<12}: success {c['success_rate']:.3f} {c['success_rate_per_seed']}, "
            f"apex {c['apex_m_mean']:.3f} m, "
            f"landing x {c['landing_x_m_mean']:+.3f} y {c['landing_y_m_mean']:+.3f} m",
            flush=True,
        )

    dirs = {v: Path(correctors) / v for v in ("bc", "rl")}
    write_json(Path(out), evaluate_matrix(Path(controller), params, corrector_dirs=dirs, progress=progress))


if __name__ == "__main__":
    main(*sys.argv[1:])
