"""DVC stage `train_pushoff`: the push-off that jumps again (params ``repeat``).

PPO goes on from models/experts/pushoff_crouch with starts mixed from its crouches and the chain's
3 -> 1 hand-overs (pushoff_crouch, flight, landing) -> models/experts/pushoff/ (with its
start_bank.npz), curve -> reports/curves/pushoff.csv (the crouch legs' rows, then this leg's).
"""

from __future__ import annotations

import shutil
from pathlib import Path

from pipeline.config import load_params
from pipeline.experts.train import stale_checkpoint, train_pushoff_repeat
from stages.train_expert import copy_curve, progress_printer

EXPERTS = Path("models/experts")


def main(params_path: str = "params.yaml") -> None:
    params = load_params(params_path).without_robust()  # the nominal chain (robust: stage train_robust)
    out = EXPERTS / "pushoff"
    if stale_checkpoint(out, params, "pushoff", repeat=True):
        shutil.rmtree(out / "checkpoint")  # made with other params: start the leg again
    m = train_pushoff_repeat(
        params,
        out,
        crouch=EXPERTS / "pushoff_crouch",
        flight=EXPERTS / "flight",
        landing=EXPERTS / "landing",
        timesteps=params.repeat_budget(),
        seed=params.seed,
        resume=True,
        progress=progress_printer("pushoff"),
    )
    copy_curve(out, "pushoff")
    print(f"pushoff (repeat): {m['timesteps']:,} steps in {m['wall_s']:.0f} s")


if __name__ == "__main__":
    main()
