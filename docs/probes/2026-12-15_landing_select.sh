#!/usr/bin/env bash
# Issue 20: is the landing's seed fragility fixed by keeping the best policy on validation starts?
# Landing trained from scratch (full 12M) from dvc repro's flight, train.select on landing, seeds 0 1 2.
set -euo pipefail
cd /tmp/repro
source .venv/bin/activate
export HF_HUB_OFFLINE=1 HF_DATASETS_OFFLINE=1 MUJOCO_GL=egl
python - <<'PY'
import yaml
p = yaml.safe_load(open("params.yaml"))
p["train"]["select"] = {"phases": ["landing"], "every": 20, "episodes": 100, "seed": 4000}
p["phases"]["landing"]["init"]["from_expert"] = "/tmp/repro/models/experts/flight"
yaml.safe_dump(p, open("/tmp/sel/params.yaml", "w"), sort_keys=False)
PY
for s in ${SEEDS:-0 1 2}; do
  o=/tmp/sel/s$s; mkdir -p $o
  t0=$(date +%s)
  jump train-expert landing --out $o/landing --seed $s --resume --params /tmp/sel/params.yaml > $o/train.log 2>&1
  echo "seed $s train wall $(( $(date +%s) - t0 )) s"
  ln -sfn /tmp/repro/models/experts/pushoff $o/pushoff; ln -sfn /tmp/repro/models/experts/flight $o/flight
  python - $o <<'PY'
import json, sys
from pathlib import Path
from pipeline.config import load_params
from pipeline.eval_expert import evaluate_expert_seeds
o = Path(sys.argv[1])
p = load_params("/tmp/sel/params.yaml")
r = evaluate_expert_seeds("landing", o / "landing", p, episodes=100, seeds=[1000, 2000, 3000])
json.dump(r, open(o / "landing_eval.json", "w"), indent=1, default=float)
sel = json.load(open(o / "landing/meta.json")).get("selected")
print(o.name, "selected", sel)
print(o.name, "train-starts", [x["success_rate"] for x in r["per_seed"]], "chain", [x["chain"]["success_rate"] for x in r["per_seed"]])
PY
done
