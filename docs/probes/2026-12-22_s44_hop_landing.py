"""The released (robust) landing trained on for STEPS more PPO steps with hops allowed: its episodes no
longer end at a foot lift over 0.03 m (settle.max_foot_lift LIFT) and last SECONDS; success is still
"settled at the end of the window". Starts: the released landing's own bank (the robust chain's
touchdowns), validation on its chain hand-overs, as the robust landing leg trains.
usage: hop_landing.py OUT STEPS [LIFT 0.5] [SECONDS 2.0]"""
import dataclasses
import json
import sys
from pathlib import Path
from pipeline.config import load_params
from pipeline.envs.bank import load_bank
from pipeline.experts.train import ROBUST_SEED_OFFSET, _train_leg
from stages.train_expert import progress_printer
out, steps = Path(sys.argv[1]), int(sys.argv[2])
lift = float(sys.argv[3]) if len(sys.argv) > 3 else 0.5
seconds = float(sys.argv[4]) if len(sys.argv) > 4 else 2.0
params = load_params("params.yaml")
cfg = params.phase("landing")
cfg = dataclasses.replace(cfg, max_steps=int(round(seconds / params.env.control_dt)),
                          settle=dataclasses.replace(cfg.settle, max_foot_lift=lift))
leg = params._with_phase("landing", cfg)
src = Path("models/release/landing")
bank = load_bank(src)
done = int(json.loads((src / "meta.json").read_text())["timesteps"])
meta = _train_leg("landing", leg, out, done + steps, params.seed + ROBUST_SEED_OFFSET["landing"], True, None,
                  progress_printer("hop landing"), bank.states, src, robust_leg=True,
                  val_bank=bank.chain_states if bank.chain_states is not None else bank.states,
                  extra_meta={"probe": "s44 hop landing", "max_foot_lift": lift, "seconds": seconds})
print(json.dumps({k: meta[k] for k in ("timesteps", "selected") if k in meta}))
