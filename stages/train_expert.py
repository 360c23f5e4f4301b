"""DVC stage `train_<phase>`: train one expert -> models/experts/<phase>/, curve -> reports/curves/."""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

from pipeline.config import load_params
from pipeline.experts import stale_checkpoint, train_expert


def main(phase: str, params_path: str = "params.yaml") -> None:
    params = load_params(params_path)
    out = Path("models/experts") / phase
    last = {"t": 0}

    def progress(steps: int, row: dict) -> None:
        if row["update"] % 25 == 0 or steps - last["t"] >= 500_000:
            last["t"] = steps
            print(
                f"{phase} {steps:>9,} steps  R {row['reward_mean']:.3f}  succ {row['success_rate']:.2f}  "
                f"{row['sps']:,.0f} sps",
                flush=True,
            )

    # resume a killed `dvc repro` from its last checkpoint, unless the params changed since
    if stale_checkpoint(out, params, phase):
        shutil.rmtree(out / "checkpoint")
    if stale_checkpoint(out / "base", params.base_leg(phase), phase):
        shutil.rmtree(out / "base" / "checkpoint")
    meta = train_expert(
        phase,
        params,
        out,
        total_timesteps=params.budget(phase),
        finetune_timesteps=params.finetune_budget(phase),
        seed=params.seed,
        resume=True,
        progress=progress,
    )
    curves = Path("reports/curves")
    curves.mkdir(parents=True, exist_ok=True)
    shutil.copy(out / "curve.csv", curves / f"{phase}.csv")
    print(f"{phase}: {meta['timesteps']:,} steps in {meta['wall_s']:.0f} s")


if __name__ == "__main__":
    main(*sys.argv[1:])
