"""Probe (session 48): the robust landing leg's second pass. Sessions 40 and 44 found that +2M more landing
steps on its starts gained ~+0.06 under Table 2 (hard switching), and that one longer leg (+8M) lost the
crouched hand-over and the later jumps; the release's leg (session 46) settles only with the knee bent
(robust.landing_min_knee 0.3), which keeps the hand-over crouched. Here the released landing
(models/chain/landing, 16M) goes on STEPS more under the same rules (params.robust_leg("landing")), from its
own bank (the robust chain's touchdowns), validation on its chain hand-overs, env seed SEED (the leg's was
6); the push-off and flight of models/chain are copied in.

Usage (repo root): python docs/probes/2026-12-23_s48_landing_second_pass.py OUT [STEPS] [SEED]
"""
import json
import shutil
import sys
from pathlib import Path

from pipeline.config import load_params
from pipeline.envs.bank import load_bank
from pipeline.experts.train import _train_leg
from stages.train_expert import progress_printer

out = Path(sys.argv[1])
steps = int(sys.argv[2]) if len(sys.argv) > 2 else 2_000_000
seed = int(sys.argv[3]) if len(sys.argv) > 3 else 16
params = load_params("params.yaml")
src = Path("models/chain/landing")
bank = load_bank(src)
done = int(json.loads((src / "meta.json").read_text())["timesteps"])
meta = _train_leg("landing", params.robust_leg("landing"), out / "landing", done + steps, seed, True, None,
                  progress_printer("landing pass 2"), bank.states, src, robust_leg=True,
                  val_bank=bank.chain_states if bank.chain_states is not None else bank.states,
                  extra_meta={"probe": "s48 landing second pass"})
for ph in ("pushoff", "flight"):
    if not (out / ph).exists():
        shutil.copytree(Path("models/chain") / ph, out / ph)
sel = meta.get("selected", {})
print("landing selected", sel.get("validation_success"), sel.get("timesteps"), "last", meta["timesteps"])
print(json.dumps(sel.get("validation", [])))
