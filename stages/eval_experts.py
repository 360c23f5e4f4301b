"""DVC stage `eval_experts`: judge each expert on its phase -> reports/experts.json (dvc metrics)."""

from __future__ import annotations

import sys
from pathlib import Path

from pipeline.cli import write_json
from pipeline.config import PHASES, load_params
from pipeline.eval_expert import evaluate_expert, summary


def main(
    models: str = "models/experts", out: str = "reports/experts.json", params_path: str = "params.yaml"
) -> None:
    params = load_params(params_path)
    res = {}
    for phase in PHASES:
        r = evaluate_expert(phase, Path(models) / phase, params, episodes=100, seed=params.seed)
        res[phase] = r
        print(summary(r), flush=True)
    write_json(Path(out), res)


if __name__ == "__main__":
    main(*sys.argv[1:])
