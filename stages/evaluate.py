"""DVC stage `evaluate`: the composed controller per variant x disturbance -> reports/metrics.json."""

from __future__ import annotations

import sys
from pathlib import Path

from pipeline.cli import write_json
from pipeline.config import load_params
from pipeline.evaluate import DISTURBANCES, VARIANTS, evaluate


def main(
    controller: str = "models/experts", out: str = "reports/metrics.json", params_path: str = "params.yaml"
) -> None:
    params = load_params(params_path)
    cells = {}
    for variant in VARIANTS:
        for disturb in DISTURBANCES:
            r = evaluate(
                Path(controller), params, variant=variant, disturb=disturb, episodes=100, seed=params.seed
            )
            cells[f"{variant}/{disturb}"] = r
            print(
                f"{variant}/{disturb}: success {r['success_rate']:.2f}, apex {r['apex_m_mean']:.3f} m, "
                f"landing x {r['landing_x_m_mean']:+.3f} y {r['landing_y_m_mean']:+.3f} m",
                flush=True,
            )
    write_json(Path(out), cells)


if __name__ == "__main__":
    main(*sys.argv[1:])
