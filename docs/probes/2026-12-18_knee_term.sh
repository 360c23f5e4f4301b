#!/usr/bin/env bash
# Issue 20, deliverable 3, third try: a crouched landing from a dense knee term. The reward term
# r_k = exp(-omega_k (q5_target - q5)^2) (pipeline.task.rewards, "k"; q5_target the landing's posture
# target 0.5 rad) with omega_k 4 and weight 0.2 in the landing only, paid at every step (session 25:
# r_p's six-joint sum is too far off to pull, and 30 bonus steps at the window's end do not).
# The landing from scratch on the released flight's touchdowns, STEPS steps, seed 0; then the repeat
# leg (jump train-pushoff-repeat) from its 3 -> 1 hand-overs; each judged in the released chain,
# hard switching, probe seeds 201 / 202 x 100 (never trained on). Needs the term: in main as a knob,
# or git apply docs/probes/2026-12-18_knee_term.patch (run from the repo root; STEPS=8000000 was measured).
set -euo pipefail
R=${R:-$PWD}; W=${W:-/tmp/knee3}; STEPS=${STEPS:-12000000}
export PATH=$R/.venv/bin:$PATH PYTHONPATH=$R HF_HUB_OFFLINE=1 HF_DATASETS_OFFLINE=1 MUJOCO_GL=egl
mkdir -p "$W"
python - "$R" "$W" <<'PY'
import sys, yaml
r, w = sys.argv[1], sys.argv[2]
p = yaml.safe_load(open(f"{r}/params.yaml"))
p["phases"]["landing"]["init"]["from_expert"] = f"{r}/models/release/flight"
p["phases"]["landing"]["omega"]["k"] = 4.0
p["phases"]["landing"]["weights"]["k"] = 0.2
yaml.safe_dump(p, open(f"{w}/params.yaml", "w"), sort_keys=False)
PY
P=$W/params.yaml; t0=$(date +%s)
[ -f "$W/landing/model.zip" ] || jump train-expert landing --out "$W/landing" --timesteps "$STEPS" \
  --seed 0 --resume --params "$P" > "$W/landing.log" 2>&1
echo "landing wall $(( $(date +%s) - t0 )) s"
[ -f "$W/pushoff/model.zip" ] || jump train-pushoff-repeat --crouch "$R/models/release/pushoff_crouch" \
  --flight "$R/models/release/flight" --landing "$W/landing" --out "$W/pushoff" --profile full \
  --params "$P" > "$W/pushoff.log" 2>&1
echo "repeat leg wall $(( $(date +%s) - t0 )) s"
for c in A B; do  # A: the released push-off after the new landing; B: the repeat leg retrained
  mkdir -p "$W/chain_$c"
  for d in pushoff_crouch flight; do ln -sfn "$R/models/release/$d" "$W/chain_$c/$d"; done
  ln -sfn "$W/landing" "$W/chain_$c/landing"
done
ln -sfn "$R/models/release/pushoff" "$W/chain_A/pushoff"; ln -sfn "$W/pushoff" "$W/chain_B/pushoff"
python - "$R" "$W" "$STEPS" <<'PY'
import csv, json, sys
from pathlib import Path
import numpy as np
from pipeline.config import load_params
from pipeline.evaluation.matrix import evaluate
from pipeline.experts.banks import chain_handover_states
from pipeline.experts.policy import load_expert
from pipeline.task.disturbance import NOMINAL, Disturbance
r, w, steps = Path(sys.argv[1]), Path(sys.argv[2]), int(sys.argv[3])
p = load_params(w / "params.yaml")
def at(curve, n, col="success_rate"):
    rows = [x for x in csv.DictReader(open(curve)) if int(x["timesteps"]) <= n]
    return round(float(np.mean([float(x[col]) for x in rows[-10:]])), 3)
print("landing training success, last 10 updates to", steps, ": release", at(r / "models/release/landing/curve.csv", steps),
      "knee term", at(w / "landing/curve.csv", steps), flush=True)
ex = {k: load_expert(w / "chain_A" / n) for k, n in ((1, "pushoff"), (2, "flight"), (3, "landing"))}
h = chain_handover_states(ex, p, cycles=1, n=200)
print("3 -> 1 hand-overs", len(h), "knee mean / min / max", h[:, 14].mean().round(3), h[:, 14].min().round(3),
      h[:, 14].max().round(3), "joints", h[:, 10:16].mean(0).round(2), flush=True)
for c in ("A", "B"):
    for name, dist, cyc in [("nominal", NOMINAL, 1), ("5 jumps", NOMINAL, 5), ("T2", Disturbance.table2(1.0), 1)]:
        for seed in (201, 202):
            e = evaluate(w / f"chain_{c}", p, variant="hard", disturbance=dist, episodes=100, seed=seed, cycles=cyc)
            print(json.dumps({"chain": c, "cell": name, "seed": seed, "success": e["success_rate"],
                              "survival": [round(x, 2) for x in e["survival_per_cycle"]],
                              "apex": [None if x is None else round(x, 3) for x in e["apex_m_mean_per_cycle"]]}), flush=True)
PY
