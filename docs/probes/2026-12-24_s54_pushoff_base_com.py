"""Session 54 probe: the nominal push-off (``train_pushoff_crouch``'s recipe, seed 1, its full budget and
fine-tune) trained from scratch with r_v scoring the base's AND the CoM's horizontal velocity
(``phases.pushoff.velocity_com`` = K: error |v_base,xy|^2 + K |v_CoM,xy|^2), optionally with r_v's kernel
OMEGA_V in both legs. Session 53: the CoM alone was exploited (torso flung forward at 3.5 m/s).
Does the backward CoM velocity at takeoff (-0.23 m/s) go, with the base still?

Usage: python docs/probes/2026-12-24_s54_pushoff_base_com.py OUT_DIR K [OMEGA_V]
Writes OUT_DIR/com/{pushoff,flight,landing} (flight, landing: models/release/nominal's) and prints the
drift split (docs/probes/2026-12-24_s53_landing_drift.py) of it and of the nominal release's own chain.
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


def main(out: Path, k: float, omega_v: float | None) -> None:
    params = load_params(Path("params.yaml")).without_robust()
    po = params.phase("pushoff")
    po = dataclasses.replace(po, velocity_com=k)
    if omega_v is not None:
        po = dataclasses.replace(po, omega={**po.omega, "v": omega_v})
        ft = dataclasses.replace(po.finetune, omega={**po.finetune.omega, "v": omega_v})
        po = dataclasses.replace(po, finetune=ft)
    params = params._with_phase("pushoff", po)
    chain = out / "com"
    chain.mkdir(parents=True, exist_ok=True)
    for ph in ("flight", "landing"):
        if not (chain / ph).exists():
            shutil.copytree(NOMINAL / ph, chain / ph)
    budget = {
        "total_timesteps": params.budget("pushoff"),
        "finetune_timesteps": params.finetune_budget("pushoff"),
    }
    meta = train_expert("pushoff", params, chain / "pushoff", **budget, seed=params.seed, resume=True)
    print("trained", meta["timesteps"], "wall", meta.get("wall_s"), flush=True)
    probe = Path(__file__).with_name("2026-12-24_s53_landing_drift.py")
    subprocess.run([sys.executable, str(probe), str(chain)], check=True)


if __name__ == "__main__":
    main(Path(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]) if len(sys.argv) > 3 else None)
