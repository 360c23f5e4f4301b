#!/usr/bin/env bash
# Probe (session 30, issue 20 deliverable 4): the landing of params.yaml, race included
# (train.race: seeds S, S+1000, S+2000 for 2M steps, the best on validation goes on to 12M),
# trained with training seed S from the repro's flight (models/experts/flight), then judged
# like eval_experts: 100 episodes on each of seeds 1000, 2000, 3000 (chain and training starts).
# Usage: bash docs/probes/2026-12-18_landing_race_seeds.sh 1   (about 25 min on 2 cores)
set -euo pipefail
S=${1:?training seed}
OUT=${OUT:-/tmp/landing_race_seed$S}
export HF_HUB_OFFLINE=1 MUJOCO_GL=egl
jump train-expert landing --seed "$S" --out "$OUT" --resume
for E in 1000 2000 3000; do
  jump eval-expert landing --model "$OUT" --episodes 100 --seed "$E" --out "$OUT/eval_$E.json"
done
python - "$OUT" <<'PY'
import json, sys
from pathlib import Path
d = Path(sys.argv[1])
m = json.loads((d / "meta.json").read_text())
print("race:", [(r["seed"], r["validation_success"]) for r in m["race"]["runs"]], "winner", m["race"]["winner"])
print("kept at", m["selected"]["timesteps"], "validation", m["selected"]["validation_success"])
for e in (1000, 2000, 3000):
    r = json.loads((d / f"eval_{e}.json").read_text())
    print(e, "chain", r["chain"]["settled_rate"], "training starts", r["settled_rate"])
PY
