#!/bin/bash
# Issue 20, deliverable 3 (second half): does the push-off's early-takeoff bonus stop a
# countermovement? The repeat leg (jump train-pushoff-repeat: from the released crouch push-off, half
# its starts the released chain's 3 -> 1 hand-overs), 1.5M steps, seed 0, trained twice:
#   ctl  today's bonus, (max_steps - t) step rewards at takeoff (leaving early pays)
#   term phases.pushoff.end_bonus_terminal: the return is the takeoff's step reward x the horizon
# then each judged from the hand-overs (eval-expert, seed 1000) and as the released chain's push-off
# over five jumps and Table 2, hard switching, probe seeds 201 / 202 x 100 (never trained on).
# The knob is not in main (it changed nothing, docs/experiments.md 2026-12-17): first
#   git apply docs/probes/2026-12-17_pushoff_terminal_bonus.patch
set -e
cd "$(dirname "$0")/../.."
export PATH=$PWD/.venv/bin:$PATH HF_HUB_OFFLINE=1 MUJOCO_GL=egl
W=/tmp/p26; mkdir -p $W  # (the Python below reads /tmp/p26)
python - <<'PY'
import yaml
p = yaml.safe_load(open("params.yaml"))
yaml.safe_dump(p, open("/tmp/p26/ctl.yaml", "w"), sort_keys=False)
p["phases"]["pushoff"]["end_bonus_terminal"] = True
yaml.safe_dump(p, open("/tmp/p26/term.yaml", "w"), sort_keys=False)
PY
for v in ${VARIANTS:-ctl term}; do
  [ -f $W/$v/model.zip ] || jump train-pushoff-repeat --crouch models/release/pushoff_crouch \
      --flight models/release/flight --landing models/release/landing --out $W/$v --profile full \
      --params $W/$v.yaml > $W/$v.train.log 2>&1
  mkdir -p $W/chain_$v
  for d in pushoff_crouch flight landing corrector; do ln -sfn $PWD/models/release/$d $W/chain_$v/$d; done
  ln -sfn $W/$v $W/chain_$v/pushoff
  jump eval-expert pushoff --model $W/$v --episodes 100 --seed 1000 --params $W/$v.yaml --out $W/$v.eval.json > $W/$v.eval.log 2>&1 || true
  python - $v <<'PY'
import json, sys
from pathlib import Path
from pipeline.config import load_params
from pipeline.evaluation.matrix import evaluate
from pipeline.task.disturbance import NOMINAL, Disturbance
v = sys.argv[1]; W = Path("/tmp/p26"); p = load_params(W / f"{v}.yaml")
for name, dist, cyc in [("5 jumps", NOMINAL, 5), ("T2", Disturbance.table2(1.0), 1)]:
    for seed in (201, 202):
        r = evaluate(W / f"chain_{v}", p, variant="hard", disturbance=dist, episodes=100, seed=seed, cycles=cyc)
        print(json.dumps({"v": v, "cell": name, "seed": seed, "success": r["success_rate"],
                          "survival": [round(x, 2) for x in r["survival_per_cycle"]],
                          "apex": [None if x is None else round(x, 3) for x in r["apex_m_mean_per_cycle"]]}), flush=True)
PY
done
