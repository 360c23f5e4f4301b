#!/usr/bin/env bash
# Issue 20, deliverable 3: a landing that ends crouched, ready to jump. The released landing
# fine-tuned with settle.min_knee (settled only with the knee bent >= KNEE rad) and a posture kernel
# wide enough to pull (omega.p OMEGA_P); the chain's 3 -> 1 guard needs the same knee
# (transitions.settle_min_knee). Then the push-off's repeat leg from that chain's hand-overs, and the
# chain judged over five jumps (hard switching) against the release, on probe seeds 201 / 202.
set -euo pipefail
R=${R:-/work/main}; OUT=${OUT:-/tmp/knee}; KNEE=${KNEE:-0.3}; OMEGA_P=${OMEGA_P:-1.0}
LAND_STEPS=${LAND_STEPS:-3000000}; REPEAT_STEPS=${REPEAT_STEPS:-1500000}
cd "$R"
export PATH=$R/.venv/bin:$PATH HF_HUB_OFFLINE=1 HF_DATASETS_OFFLINE=1 MUJOCO_GL=egl
mkdir -p "$OUT/chain"
python - "$R" "$OUT" "$KNEE" "$OMEGA_P" <<'PY'
import sys, yaml
r, out, knee, wp = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
p = yaml.safe_load(open(f"{r}/params.yaml"))
p["train"]["warm_start"] = f"{r}/models/release"
land = p["phases"]["landing"]
land["init"]["from_expert"] = f"{r}/models/release/flight"
land["settle"]["min_knee"] = knee
land["omega"]["p"] = wp
p["transitions"]["settle_min_knee"] = knee
yaml.safe_dump(p, open(f"{out}/params.yaml", "w"), sort_keys=False)
PY
P=$OUT/params.yaml
t0=$(date +%s)
[ -f "$OUT/chain/landing/model.zip" ] || jump train-expert landing --out "$OUT/chain/landing" \
  --timesteps "$LAND_STEPS" --seed 0 --resume --params "$P" > "$OUT/landing.log" 2>&1
echo "landing wall $(( $(date +%s) - t0 )) s"
t0=$(date +%s)
[ -f "$OUT/chain/pushoff/model.zip" ] || jump train-pushoff-repeat --crouch models/release/pushoff_crouch \
  --flight models/release/flight --landing "$OUT/chain/landing" --out "$OUT/chain/pushoff" \
  --timesteps "$REPEAT_STEPS" --seed 0 --resume --params "$P" > "$OUT/pushoff.log" 2>&1
echo "repeat leg wall $(( $(date +%s) - t0 )) s"
ln -sfn "$R/models/release/flight" "$OUT/chain/flight"
for s in 201 202; do
  for c in release new; do
    if [ $c = release ]; then ctl=models/release; pp=params.yaml; else ctl=$OUT/chain; pp=$P; fi
    jump evaluate --controller $ctl --variant hard --cycles 5 --episodes 100 --seed $s \
      --params $pp --out "$OUT/eval_${c}_k5_$s.json" > /dev/null
    jump evaluate --controller $ctl --variant hard --disturb table2 --episodes 100 --seed $s \
      --params $pp --out "$OUT/eval_${c}_t2_$s.json" > /dev/null
  done
done
python - "$OUT" <<'PY'
import json, sys
from pathlib import Path
import numpy as np
o = Path(sys.argv[1])
for f in sorted(o.glob("eval_*.json")):
    d = json.loads(f.read_text())
    r = lambda x: [round(v, 3) if v is not None else None for v in x]  # noqa: E731
    print(f.stem, d["success_rate"], "survival", r(d["survival_per_cycle"]),
          "apex", r(d["apex_m_mean_per_cycle"]), "landing-vs-start x", round(d["landing_vs_start_x_m_mean"], 3))
for name, bank in (("release", "models/release/pushoff"), ("new", f"{o}/chain/pushoff")):
    s = np.load(f"{bank}/start_bank.npz")["states"]
    print(name, "3 -> 1 hand-overs", len(s), "knee q5 mean/min", s[:, 14].mean().round(3), s[:, 14].min().round(3),
          "top", s[:, 0].mean().round(3), "joints", s[:, 10:16].mean(0).round(2))
PY
