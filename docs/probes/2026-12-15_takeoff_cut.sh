#!/usr/bin/env bash
# Issue 20: is dvc repro's weak landing its touchdowns' angular momentum, i.e. the push-off's takeoff?
# The repro's crouch push-off fine-tuned 2M more steps with a stronger takeoff angular-momentum cut,
# then flight (4M) and landing (12M) from scratch along that chain; landing judged on 1000/2000/3000.
set -euo pipefail
cd /work/main
export PATH=/work/main/.venv/bin:$PATH HF_HUB_OFFLINE=1 HF_DATASETS_OFFLINE=1 MUJOCO_GL=egl
O=/tmp/am
python - <<'PY'
import yaml
p = yaml.safe_load(open("/tmp/repro/params.yaml"))
p["train"]["warm_start"] = "/tmp/am/ws"
p["phases"]["pushoff"]["finetune"]["end_bonus_angmom_cut"] = 0.8
p["phases"]["pushoff"]["finetune"]["end_bonus_angmom_full"] = 1.0
p["phases"]["flight"]["init"]["from_expert"] = "/tmp/am/pushoff"
p["phases"]["landing"]["init"]["from_expert"] = "/tmp/am/flight"
yaml.safe_dump(p, open("/tmp/am/params.yaml", "w"), sort_keys=False)
q = dict(p); q["train"] = dict(p["train"]); q["train"]["warm_start"] = None
yaml.safe_dump(q, open("/tmp/am/params_scratch.yaml", "w"), sort_keys=False)
PY
t0=$(date +%s)
jump train-expert pushoff --out $O/pushoff --timesteps 2000000 --finetune-timesteps 0 --params $O/params.yaml > $O/pushoff.log 2>&1
echo "pushoff $(( $(date +%s) - t0 )) s"
jump eval-expert pushoff --model $O/pushoff --episodes 100 --seed 1000 --out $O/pushoff_eval.json --params $O/params.yaml > /dev/null
jump train-expert flight --out $O/flight --seed 0 --params $O/params_scratch.yaml > $O/flight.log 2>&1
echo "flight $(( $(date +%s) - t0 )) s"
jump eval-expert flight --model $O/flight --episodes 100 --seed 1000 --out $O/flight_eval.json --params $O/params_scratch.yaml > /dev/null
python -c "
import json; r=json.load(open('$O/pushoff_eval.json')); f=json.load(open('$O/flight_eval.json'))
print('pushoff apex', round(r['apex_m_mean'],3), 'success', r['success_rate'], '| flight success', f['success_rate'], 'takeoff angmom mean/p90', round(f['start_angmom_xy_mean'],3), round(f['start_angmom_xy_p90'],3))"
jump train-expert landing --out $O/landing --seed 0 --params $O/params_scratch.yaml > $O/landing.log 2>&1
echo "landing $(( $(date +%s) - t0 )) s"
ln -sfn $O/pushoff $O/ctl_pushoff
python - <<'PY'
import json
from pathlib import Path
from pipeline.config import load_params
from pipeline.experts.evaluate import evaluate_expert_seeds
p = load_params("/tmp/am/params_scratch.yaml")
r = evaluate_expert_seeds("landing", Path("/tmp/am/landing"), p, episodes=100, seeds=[1000, 2000, 3000])
json.dump(r, open("/tmp/am/landing_eval.json", "w"), indent=1, default=float)
print("landing train-starts", [x["success_rate"] for x in r["per_seed"]], "chain", [x["chain"]["success_rate"] for x in r["per_seed"]],
      "touchdown angmom", [round(x["chain"]["start_angmom_xy_mean"], 2) for x in r["per_seed"]])
PY
