"""DVC stage `eval_experts`: judge each expert on its phase, on the seed sets of params
``eval_experts`` -> reports/experts.json (dvc metrics)."""

from __future__ import annotations

import sys
from pathlib import Path

from pipeline.config import CHAIN_DIR, PHASES, load_params
from pipeline.errors import ConfigError
from pipeline.experts.evaluate import evaluate_expert_seeds, summary
from pipeline.io import write_json


def main(
    models: str = CHAIN_DIR, out: str = "reports/experts.json", params_path: str = "params.yaml"
) -> None:
    params = load_params(params_path)
    ev = params.eval_experts
    if ev is None:
        raise ConfigError(f"{params_path}: missing key 'eval_experts' (episodes, seeds)")
    res = {}
    for phase in PHASES:
        r = evaluate_expert_seeds(phase, Path(models) / phase, params, episodes=ev.episodes, seeds=ev.seeds)
        res[phase] = r
        print(summary(r), flush=True)
    write_json(Path(out), res)


if __name__ == "__main__":
    main(*sys.argv[1:])
