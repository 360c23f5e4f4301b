#!/usr/bin/env bash
# Issue 20, deliverable 4 (session 29): is the weak landing of the heading-frame `dvc repro` (validation
# 0.77, chain 0.78 / 0.74 / 0.74) its flight's touchdowns or its training seed? The landing of
# params.yaml trained again from that repro's flight (models/experts/flight) for the first 4M steps
# only, --seed S for S in SEEDS; its curve (training success, r_k) and validation scores beside the
# repro's own seed-0 run at the same steps. (In the good seed-0 run of session 28 validation was 0.96
# at 3.7M and r_k 0.64 at 1M; in this repro's 0.54 and 0.38.) Run from the repo root after `dvc repro`.
set -euo pipefail
R=${R:-$PWD}; W=${W:-/tmp/early}; SEEDS=${SEEDS:-"1 2"}; T=${T:-4000000}
export PATH=$R/.venv/bin:$PATH PYTHONPATH=$R HF_HUB_OFFLINE=1 HF_DATASETS_OFFLINE=1 MUJOCO_GL=egl
mkdir -p "$W"
for s in $SEEDS; do
  t0=$(date +%s)
  [ -f "$W/landing_s$s/model.zip" ] || jump train-expert landing --out "$W/landing_s$s" --seed "$s" \
    --timesteps "$T" --resume --params "$R/params.yaml" > "$W/landing_s$s.log" 2>&1
  echo "seed $s: landing wall $(( $(date +%s) - t0 )) s"
done
python - "$R" "$W" "$T" $SEEDS <<'PY'
import csv, json, sys
from pathlib import Path
r, w, t, seeds = Path(sys.argv[1]), Path(sys.argv[2]), int(sys.argv[3]), sys.argv[4:]
dirs = {"0 (dvc repro)": r / "models/experts/landing", **{s: w / f"landing_s{s}" for s in seeds}}
for s, d in dirs.items():
    rows = [x for x in csv.DictReader(open(d / "curve.csv")) if int(x["timesteps"]) <= t]
    at = lambda m: min(rows, key=lambda x: abs(int(x["timesteps"]) - m))  # noqa: E731
    curve = {f"{m / 1e6:g}M": (round(float(at(m)["success_rate"]), 2), round(float(at(m)["reward/k"]), 2))
             for m in (1e6, 2e6, 3e6, 4e6)}
    val = [v for v in json.loads((d / "meta.json").read_text())["selected"]["validation"] if v[0] <= t]
    print(json.dumps({"seed": s, "success, r_k at": curve, "validation_last3": val[-3:]}), flush=True)
PY
