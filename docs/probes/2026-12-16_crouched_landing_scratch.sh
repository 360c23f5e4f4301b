#!/usr/bin/env bash
# Issue 20, deliverable 3, second try: a landing trained from scratch (not fine-tuned) with the
# crouch in its objective: settle.min_knee KNEE (success bonus graded by the knee), the chain's
# 3 -> 1 guard needing the same knee; from the released flight's touchdowns, STEPS steps, seed 0.
# Compared at the same step count with the released landing's own curve; then judged on the chain's
# touchdowns (eval-expert) and in the chain (hard switching, the released push-off and flight),
# with the knee of its 3 -> 1 hand-overs.
set -euo pipefail
R=${R:-/work/main}; OUT=${OUT:-/tmp/knee2}; KNEE=${KNEE:-0.3}; STEPS=${STEPS:-6000000}
cd "$R"
export PATH=$R/.venv/bin:$PATH HF_HUB_OFFLINE=1 HF_DATASETS_OFFLINE=1 MUJOCO_GL=egl
mkdir -p "$OUT/chain"
python - "$R" "$OUT" "$KNEE" <<'PY'
import sys, yaml
r, out, knee = sys.argv[1], sys.argv[2], float(sys.argv[3])
p = yaml.safe_load(open(f"{r}/params.yaml"))
p["phases"]["landing"]["init"]["from_expert"] = f"{r}/models/release/flight"
p["phases"]["landing"]["settle"]["min_knee"] = knee
p["transitions"]["settle_min_knee"] = knee
yaml.safe_dump(p, open(f"{out}/params.yaml", "w"), sort_keys=False)
PY
P=$OUT/params.yaml
t0=$(date +%s)
[ -f "$OUT/chain/landing/model.zip" ] || jump train-expert landing --out "$OUT/chain/landing" \
  --timesteps "$STEPS" --seed 0 --resume --params "$P" > "$OUT/landing.log" 2>&1
echo "landing wall $(( $(date +%s) - t0 )) s"
ln -sfn "$R/models/release/flight" "$OUT/chain/flight"; ln -sfn "$R/models/release/pushoff" "$OUT/chain/pushoff"
for s in 201 202; do
  jump evaluate --controller "$OUT/chain" --variant hard --episodes 100 --seed $s --params "$P" \
    --out "$OUT/eval_nominal_$s.json" > /dev/null
done
python - "$R" "$OUT" "$STEPS" <<'PY'
import csv, json, sys
from pathlib import Path
import numpy as np
from pipeline.config import load_params
from pipeline.experts.banks import chain_handover_states
from pipeline.experts.evaluate import evaluate_expert_seeds
from pipeline.experts.policy import load_expert
r, o, steps = Path(sys.argv[1]), Path(sys.argv[2]), int(sys.argv[3])
p = load_params(o / "params.yaml")
def at(curve, n):
    rows = [x for x in csv.DictReader(open(curve)) if int(x["timesteps"]) <= n]
    return np.mean([float(x["success_rate"]) for x in rows[-10:]])
print("training success, last 10 updates to", steps, ": release", round(at(r / "models/release/landing/curve.csv", steps), 3),
      "new", round(at(o / "chain/landing/curve.csv", steps), 3))
ev = evaluate_expert_seeds("landing", o / "chain/landing", p, episodes=100, seeds=[1000, 2000])
print("new landing, chain touchdowns, settled (knee rule):", [x["chain"]["success_rate"] for x in ev["per_seed"]])
for s in (201, 202):
    d = json.loads((o / f"eval_nominal_{s}.json").read_text())
    print("chain nominal hard, seed", s, d["success_rate"], "apex", round(d["apex_m_mean"], 3))
ex = {k: load_expert(o / "chain" / n) for k, n in ((1, "pushoff"), (2, "flight"), (3, "landing"))}
h = chain_handover_states(ex, p, cycles=1, n=200)
print("3 -> 1 hand-overs", len(h), "knee mean / min", h[:, 14].mean().round(3), h[:, 14].min().round(3),
      "top", h[:, 0].mean().round(3), "joints", h[:, 10:16].mean(0).round(2))
PY
