"""The released robust push-off trained on for STEPS more PPO steps (its fine-tune settings, Table 2 x
U(0, robust.scale_max) crouches) with a repeat.chain_fraction share of its starts the 3 -> 1 hand-overs
of the chain it will jump in (CHAIN's pushoff / flight / landing folders): does a push-off that knows its
own chain's hand-overs keep five jumps when the landing changes? usage: pushoff_own_handovers.py CHAIN OUT STEPS"""
import json
import sys
from pathlib import Path
from pipeline.config import load_params
from pipeline.experts.banks import make_chain_bank
from pipeline.experts.train import ROBUST_SEED_OFFSET, _train_leg
from stages.train_expert import progress_printer
chain, out, steps = Path(sys.argv[1]), Path(sys.argv[2]), int(sys.argv[3])
params = load_params("params.yaml")
bank = make_chain_bank(params, chain / "pushoff", chain / "flight", chain / "landing")
bank.save(out)
print("hand-overs in the bank:", len(bank.states), flush=True)
src = chain / "pushoff"
done = int(json.loads((src / "meta.json").read_text())["timesteps"])
meta = _train_leg("pushoff", params.finetune_leg("pushoff"), out, done + steps, params.seed + ROBUST_SEED_OFFSET["pushoff"],
                  True, None, progress_printer("push-off, own hand-overs"), bank.states, src, repeat=True, robust_leg=True,
                  extra_meta={"probe": "s44 push-off on its chain's own hand-overs", "chain": str(chain)})
print(json.dumps({"timesteps": meta["timesteps"]}))
