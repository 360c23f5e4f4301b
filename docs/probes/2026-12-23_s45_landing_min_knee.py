"""Session 45: can a crouched hand-over be trained back into the +8M landing? PPO goes on STEPS more steps
from LANDING (the robust landing leg's settings, its own bank: the robust chain's touchdowns, validation on
the chain's hand-overs) with `phases.landing.settle.min_knee` MIN_KNEE (settled needs the knee bent; the
success bonus paid in the share q5 / min_knee), env seed 16.

Usage: python docs/probes/2026-12-23_s45_landing_min_knee.py LANDING OUT [MIN_KNEE] [STEPS]
"""

import dataclasses
import json
import sys
from pathlib import Path

from pipeline.config import load_params
from pipeline.envs.bank import load_bank
from pipeline.experts.train import _train_leg

src, out = Path(sys.argv[1]), Path(sys.argv[2])
min_knee = float(sys.argv[3]) if len(sys.argv) > 3 else 0.3
steps = int(sys.argv[4]) if len(sys.argv) > 4 else 2_000_000
p = load_params("params.yaml")
land = p.phases.landing
land = dataclasses.replace(land, settle=dataclasses.replace(land.settle, min_knee=min_knee))
p = dataclasses.replace(p, phases=dataclasses.replace(p.phases, landing=land))
bank = load_bank(src)
bank.save(out)
done = int(json.loads((src / "meta.json").read_text())["timesteps"])
val = bank.chain_states if bank.chain_states is not None else bank.states
m = _train_leg("landing", p.finetune_leg("landing"), out, done + steps, 16, True, None, None, bank.states, src,
               robust_leg=True, val_bank=val)
print(json.dumps(m.get("selected", {}).get("validation", [])[-5:]), m["timesteps"])
