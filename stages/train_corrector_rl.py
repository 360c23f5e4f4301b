"""DVC stage `train_corrector_rl`: PPO fine-tuning of models/corrector/bc -> models/corrector/rl/."""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

from pipeline.config import CHAIN_DIR, load_params
from pipeline.corrector.rl import selection_line, train_rl
from pipeline.experts.policy import load_experts


def main(params_path: str = "params.yaml") -> None:
    params = load_params(params_path)
    rl = params.corrector.rl
    out = Path("models/corrector/rl")
    last = {"t": 0}

    def progress(steps: int, row: dict) -> None:
        if steps - last["t"] >= 500_000:
            last["t"] = steps
            print(
                f"rl {steps:>9,} steps  R {row['reward_mean']:.3f}  cycle succ {row['success_rate']:.2f}",
                flush=True,
            )

    # resumes a killed `dvc repro` from its last checkpoint (the checkpoint's params are the stage's)
    meta = train_rl(
        Path("models/corrector/bc"),
        load_experts(Path(CHAIN_DIR)),
        params,
        out,
        total_timesteps=params.profile_value(rl.timesteps_smoke, rl.timesteps_full),
        resume=True,
        progress=progress,
    )
    Path("reports/curves").mkdir(parents=True, exist_ok=True)
    shutil.copy(out / "curve.csv", "reports/curves/corrector_rl.csv")
    print(f"rl: {meta['timesteps']:,} steps in {meta['wall_s']:.0f} s ({meta['steps_per_s']:,.0f} steps/s)")
    if line := selection_line(meta):
        print(line)


if __name__ == "__main__":
    main(*sys.argv[1:])
