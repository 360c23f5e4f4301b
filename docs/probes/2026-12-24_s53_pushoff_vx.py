"""Session 53 probe: does a tighter horizontal-velocity kernel in the push-off take out the landing's
backward drift? (docs/probes/2026-12-24_s53_landing_drift.py: ~2/3 of the -0.22 m is the takeoff CoM
velocity, -0.23 m/s; r_v pays exp(-2 v^2) x 0.1, so 0.23 m/s costs 1 % of the step reward.)

Usage: python docs/probes/2026-12-24_s53_pushoff_vx.py OMEGA_V STEPS OUT_DIR [com] [log_std=X]
(``log_std=X``: PPO's exploration log std reset to X when the leg starts, as robust.flight.log_std does.)
(``com``: r_v on the CoM's velocity, ``phases.pushoff.velocity_com``; without it, the base's. That option
is not in the pipeline: apply docs/probes/2026-12-24_s53_velocity_com.patch first.)
The released push-off (models/release/pushoff, the hand-over leg's winner) goes on for STEPS more PPO
steps as its hand-over leg does (its fine-tune settings, Table 2 x U(0, 1.5) crouches plus this
chain's 3 -> 1 hand-overs, train.select) with r_v's kernel omega_v = OMEGA_V (the fine-tune's and the
phase's), env seed 90001 (no stage draws it). Writes OUT_DIR/chain/{pushoff,flight,landing} (flight
and landing: the release's, copied) and prints the drift split of the new chain.
"""

from __future__ import annotations

import dataclasses
import json
import shutil
import sys
from pathlib import Path

from pipeline.config import load_params
from pipeline.experts.banks import make_chain_bank
from pipeline.experts.train import _train_leg

RELEASE = Path("models/release")


def main(
    omega_v: float, steps: int, out: Path, velocity_com: bool = False, log_std: float | None = None
) -> None:
    params = load_params(Path("params.yaml"))
    po = params.phase("pushoff")
    ft = dataclasses.replace(po.finetune, omega={**po.finetune.omega, "v": omega_v})
    po = dataclasses.replace(po, omega={**po.omega, "v": omega_v}, finetune=ft, velocity_com=velocity_com)
    params = params._with_phase("pushoff", po)
    leg = params.robust_leg("pushoff")
    print(
        "push-off leg omega",
        leg.phase("pushoff").omega,
        "velocity_com",
        leg.phase("pushoff").velocity_com,
        flush=True,
    )
    chain = out / "chain"
    chain.mkdir(parents=True, exist_ok=True)
    for ph in ("flight", "landing"):
        if not (chain / ph).exists():
            shutil.copytree(RELEASE / ph, chain / ph)
    bank = make_chain_bank(params, RELEASE / "pushoff", RELEASE / "flight", RELEASE / "landing")
    done = int(json.loads((RELEASE / "pushoff" / "meta.json").read_text())["timesteps"])
    d = chain / "pushoff"
    flags = {"repeat": True, "robust_leg": True, "handover": True}
    meta = _train_leg("pushoff", leg, d, done + steps, 90001, False, None, None, bank.states,
                      RELEASE / "pushoff", **flags, log_std=log_std)  # fmt: skip
    print("trained", meta.get("timesteps"), "wall", meta.get("wall_s"), flush=True)
    print("selected", meta.get("selected"), flush=True)


if __name__ == "__main__":
    opts = sys.argv[4:]
    ls = next((float(o.split("=")[1]) for o in opts if o.startswith("log_std=")), None)
    main(float(sys.argv[1]), int(sys.argv[2]), Path(sys.argv[3]), velocity_com="com" in opts, log_std=ls)
