#!/usr/bin/env bash
# Issue 20, deliverable 4: the landing's bar on training seeds other than the pipeline's. The landing
# of params.yaml (the knee term, train.select on validation hand-overs, the full 12M budget) trained
# again from `dvc repro`'s own flight (models/experts/flight) with --seed S for each S in SEEDS, then
# judged as the eval_experts stage judges it (seeds 1000 / 2000 / 3000 x 100, from its training
# starts and from the chain's touchdowns). Run from the repo root after `dvc repro`.
set -euo pipefail
R=${R:-$PWD}; W=${W:-/tmp/seeds}; SEEDS=${SEEDS:-"1 2"}
export PATH=$R/.venv/bin:$PATH PYTHONPATH=$R HF_HUB_OFFLINE=1 HF_DATASETS_OFFLINE=1 MUJOCO_GL=egl
mkdir -p "$W"
for s in $SEEDS; do
  t0=$(date +%s)
  [ -f "$W/landing_s$s/model.zip" ] || jump train-expert landing --out "$W/landing_s$s" --seed "$s" \
    --resume --params "$R/params.yaml" > "$W/landing_s$s.log" 2>&1
  echo "seed $s: landing wall $(( $(date +%s) - t0 )) s"
done
python - "$R" "$W" $SEEDS <<'PY'
import json, sys
from pathlib import Path
from pipeline.config import load_params
from pipeline.experts.evaluate import evaluate_expert_seeds
r, w, seeds = Path(sys.argv[1]), Path(sys.argv[2]), sys.argv[3:]
p = load_params(r / "params.yaml")
ev = p.eval_experts
dirs = {"0 (dvc repro)": r / "models/experts/landing", **{s: w / f"landing_s{s}" for s in seeds}}
for s, d in dirs.items():
    res = evaluate_expert_seeds("landing", d, p, episodes=ev.episodes, seeds=ev.seeds)
    sel = json.loads((d / "meta.json").read_text()).get("selected") or {}
    hist = sel.get("validation", [])
    print(json.dumps({"seed": s, "success": res["success_rate_per_seed"],
                      "chain": res.get("chain_success_rate_per_seed"),
                      "selected_at": sel.get("timesteps"), "validation_best": sel.get("validation_success"),
                      "validation_last": hist[-1] if hist else None}), flush=True)
PY
