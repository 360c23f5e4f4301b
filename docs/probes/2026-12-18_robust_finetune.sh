#!/usr/bin/env bash
# Probe (session 31, issue 20 deliverable 1/4): the robust chain as a curriculum, not from scratch.
# The released experts go on (train.warm_start) along the chain with robust.scale_max 1.5: the push-off
# 1.5M steps from crouches with Table 2 x U(0, 1.5); the flight 2M steps from that push-off's takeoffs;
# the landing 4M steps from those flights' touchdowns. Then hard switching and the released rl
# corrector on probe seeds 201, 202 (not the matrix's 1-3 nor the sweep's 4-5), beside the release.
# Usage: bash docs/probes/2026-12-18_robust_finetune.sh   (about 15 min on 2 cores)
set -euo pipefail
OUT=${OUT:-/tmp/robust_ft}
K=${K:-1.5}
export HF_HUB_OFFLINE=1 MUJOCO_GL=egl
mkdir -p "$OUT"
python - "$OUT" "$K" <<'PY'
import sys, yaml
out, k = sys.argv[1], float(sys.argv[2])
p = yaml.safe_load(open("params.yaml"))
p["robust"]["scale_max"] = k
p["train"]["warm_start"] = "models/release"
p["phases"]["flight"]["init"]["from_expert"] = f"{out}/pushoff"
p["phases"]["landing"]["init"]["from_expert"] = f"{out}/flight"
yaml.safe_dump(p, open(f"{out}/params.yaml", "w"), sort_keys=False)
PY
P="$OUT/params.yaml"
jump train-expert pushoff --out "$OUT/pushoff" --timesteps 1500000 --finetune-timesteps 0 --params "$P" --resume
jump train-expert flight --out "$OUT/flight" --timesteps 2000000 --params "$P" --resume
jump train-expert landing --out "$OUT/landing" --timesteps 4000000 --params "$P" --resume
for S in 201 202; do
  for C in models/release "$OUT"; do
    tag=$(basename "$C")
    jump evaluate --controller "$C" --variant hard --disturb table2 --episodes 100 --seed $S --out "$OUT/ev_${tag}_hard_t2_$S.json" >/dev/null
    jump evaluate --controller "$C" --variant rl --corrector models/release/corrector/rl --disturb table2 --episodes 100 --seed $S --out "$OUT/ev_${tag}_rl_t2_$S.json" >/dev/null
    jump evaluate --controller "$C" --variant hard --episodes 100 --seed $S --out "$OUT/ev_${tag}_hard_nom_$S.json" >/dev/null
  done
done
python - "$OUT" <<'PY'
import json, sys
from pathlib import Path
d = Path(sys.argv[1])
for f in sorted(d.glob("ev_*.json")):
    r = json.loads(f.read_text())
    print(f.stem, r["success_rate"], "landing vs start x std", round(r.get("landing_vs_start_x_m_std", float("nan")), 3))
PY
