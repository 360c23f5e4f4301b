"""DVC stage `bench_ppo`: end-to-end PPO throughput -> reports/bench_ppo.json (dvc metrics)."""

from __future__ import annotations

import sys
from pathlib import Path

from pipeline.bench import ppo_summary, run_ppo_bench
from pipeline.config import load_params
from pipeline.io import write_json


def main(params_path: str = "params.yaml", out: str = "reports/bench_ppo.json") -> None:
    params = load_params(params_path)
    res = run_ppo_bench(params, seed=params.seed)
    write_json(Path(out), res)
    print(ppo_summary(res))


if __name__ == "__main__":
    main(*sys.argv[1:])
