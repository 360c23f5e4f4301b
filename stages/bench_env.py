"""DVC stage `bench_env`: the env throughput benchmark -> reports/bench_env.json (dvc metrics)."""

from __future__ import annotations

import sys
from pathlib import Path

from pipeline.bench import run_env_bench
from pipeline.config import load_params
from pipeline.io import write_json


def main(params_path: str = "params.yaml", out: str = "reports/bench_env.json") -> None:
    params = load_params(params_path)
    res = run_env_bench(params, seed=params.seed, progress=lambda m: print(m, flush=True))
    write_json(Path(out), res)
    print(
        f"batched env {res['batched_env_steps_per_s']:,.0f} env steps/s = "
        f"{res['ratio_vs_raw_2threads']:.0%} of the raw 2-thread ceiling, "
        f"{res['ratio_vs_dummyvec']:.1f}x DummyVecEnv"
    )


if __name__ == "__main__":
    main(*sys.argv[1:])
