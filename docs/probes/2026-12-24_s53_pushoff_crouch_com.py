"""Session 53 probe: the nominal push-off (``train_pushoff_crouch``'s recipe, seed 1, its full budget and
fine-tune) trained from scratch with r_v on the CoM velocity (``phases.pushoff.velocity_com``; apply
docs/probes/2026-12-24_s53_velocity_com.patch first). Does the backward CoM velocity at takeoff go?

Usage: python docs/probes/2026-12-24_s53_pushoff_crouch_com.py OUT_DIR
Writes OUT_DIR/chain/{pushoff,flight,landing} (flight, landing: models/release/nominal's) and prints
the drift split (docs/probes/2026-12-24_s53_landing_drift.py) of it and of models/release/nominal with
its own pushoff_crouch as the push-off.
"""

from __future__ import annotations

import dataclasses
import shutil
import subprocess
import sys
from pathlib import Path

from pipeline.config import load_params
from pipeline.experts.train import train_expert

NOMINAL = Path("models/release/nominal")


def main(out: Path) -> None:
    params = load_params(Path("params.yaml")).without_robust()
    po = dataclasses.replace(params.phase("pushoff"), velocity_com=True)
    params = params._with_phase("pushoff", po)
    for name, src in (("com", None), ("base", NOMINAL / "pushoff_crouch")):
        chain = out / name
        chain.mkdir(parents=True, exist_ok=True)
        for ph in ("flight", "landing"):
            if not (chain / ph).exists():
                shutil.copytree(NOMINAL / ph, chain / ph)
        if src is not None and not (chain / "pushoff").exists():
            shutil.copytree(src, chain / "pushoff")
    budget = {
        "total_timesteps": params.budget("pushoff"),
        "finetune_timesteps": params.finetune_budget("pushoff"),
    }
    meta = train_expert("pushoff", params, out / "com" / "pushoff", **budget, seed=params.seed, resume=True)
    print("trained", meta["timesteps"], "wall", meta["wall_s"], flush=True)
    probe = Path(__file__).with_name("2026-12-24_s53_landing_drift.py")
    subprocess.run([sys.executable, str(probe), str(out / "base"), str(out / "com")], check=True)


if __name__ == "__main__":
    main(Path(sys.argv[1]))
