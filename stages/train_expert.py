"""DVC stage `train_<phase>`: train one expert -> models/experts/<name>/, curve -> reports/curves/<name>.csv.

``python -m stages.train_expert PHASE [NAME]``: NAME is the folder under models/experts/ (default
PHASE; the push-off trained from crouches is ``pushoff_crouch``, see stages/train_pushoff.py).
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path
from typing import Any

from pipeline.config import load_params
from pipeline.experts.train import stale_checkpoint, train_expert


def progress_printer(name: str) -> Any:
    """A progress callback printing a line every 25 updates or 500k steps."""
    last = {"t": 0}

    def progress(steps: int, row: dict) -> None:
        if row["update"] % 25 == 0 or steps - last["t"] >= 500_000:
            last["t"] = steps
            print(
                f"{name} {steps:>9,} steps  R {row['reward_mean']:.3f}  succ {row['success_rate']:.2f}  "
                f"{row['sps']:,.0f} sps",
                flush=True,
            )

    return progress


def copy_curve(out: Path, name: str) -> None:
    curves = Path("reports/curves")
    curves.mkdir(parents=True, exist_ok=True)
    shutil.copy(out / "curve.csv", curves / f"{name}.csv")


def main(phase: str, name: str | None = None, params_path: str = "params.yaml") -> None:
    params = load_params(params_path).without_robust()  # the nominal chain (robust: stage train_robust)
    name = name or phase
    out = Path("models/experts") / name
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
        progress=progress_printer(name),
    )
    copy_curve(out, name)
    if "race" in meta:
        runs = ", ".join(f"seed {r['seed']} {r['validation_success']:.2f}" for r in meta["race"]["runs"])
        print(f"{name}: race at {meta['race']['timesteps']:,} steps (validation success): {runs}")
    print(f"{name}: {meta['timesteps']:,} steps in {meta['wall_s']:.0f} s")


if __name__ == "__main__":
    main(*sys.argv[1:])
