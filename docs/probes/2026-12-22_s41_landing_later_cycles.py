"""Probe: the landing goes on STEPS from a mix of its bank (the flight's touchdowns, first cycle) and a
FRACTION share of the chain's own touchdowns of cycles 2..CYCLES (chain = SRC pushoff/flight/landing,
hard switching, nominal starts); push-off and flight copied from SRC.
usage: landing_repeat.py SRC OUT STEPS FRACTION [CYCLES]"""
import shutil, sys, time, json
from pathlib import Path
import numpy as np
from pipeline.config import load_params, CYCLE_SECONDS
from pipeline.control.composed import ComposedController
from pipeline.control.rollout import rollout
from pipeline.envs.bank import StartBank, load_bank
from pipeline.experts.banks import BANK_SEED
from pipeline.experts.policy import load_experts
from pipeline.experts.train import _train_leg
src, out, steps, frac = Path(sys.argv[1]), Path(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
C = int(sys.argv[5]) if len(sys.argv) > 5 else 3
import os
params = load_params(os.environ.get("PARAMS", "params.yaml"))
for ph in ("pushoff", "flight"):
    if not (out / ph).exists():
        shutil.copytree(src / ph, out / ph)
n = 1000
ctl = ComposedController(load_experts(src), params, num_envs=n, seed=BANK_SEED)
got, cyc = [], np.zeros(n, np.int64)
class P:
    def update(self, c, r):
        m = (r.switched == 2) & c.alive & (cyc >= 1)
        if m.any(): got.append(r.next_state[m].copy())
        cyc[:] += (r.switched == 0) & c.alive
    def done(self): return None
rollout(ctl, [P()], max_steps=C * round(CYCLE_SECONDS / params.env.control_dt))
later = np.concatenate(got)
old = load_bank(src / "landing")
rng = np.random.default_rng(0)
k = int(round(frac / (1 - frac) * len(old.states)))
kv = len(old.chain_states) // 2 if frac > 0 else 0
states = np.concatenate([old.states, later[rng.integers(0, len(later), k)]])
val = np.concatenate([old.chain_states, later[rng.integers(0, len(later), kv)]])
print(f"bank: {len(old.states)} first-cycle + {k} of {len(later)} later touchdowns; val {len(val)}", flush=True)
dst = out / "landing"
dst.mkdir(parents=True, exist_ok=True)
StartBank(states, old.chain_states, {**old.meta, "later_cycles": C, "later_fraction": frac}).save(dst)
done = int(json.loads((src / "landing" / "meta.json").read_text())["timesteps"])
t0 = time.time()
m = _train_leg("landing", params.finetune_leg("landing"), dst, done + steps, 16, True, None, None, states,
               src / "landing", robust_leg=True, val_bank=val, extra_meta={"robust_from": str(src / "landing")})
print("landing repeat", m["timesteps"], m.get("selected", {}).get("timesteps"), f"{time.time() - t0:.0f} s", flush=True)
