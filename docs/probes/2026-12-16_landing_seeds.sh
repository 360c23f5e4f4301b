#!/usr/bin/env bash
# Issue 20: how much of `dvc repro`'s weak landing is the training seed? The landing trained with the
# default recipe (no train.select) from dvc repro's own flight (seed 0 chain), training seeds 1 and 2;
# seed 0 is dvc repro's landing itself. Judged on the chain's touchdowns and on its training starts,
# eval seeds 1000/2000/3000 (100 episodes each). Run in a workspace with dvc repro's full outputs.
set -euo pipefail
W=${W:-/tmp/repro}; OUT=${OUT:-/tmp/lseeds}
cd "$W"
export PATH=/work/main/.venv/bin:$PATH PYTHONPATH=$W HF_HUB_OFFLINE=1 HF_DATASETS_OFFLINE=1 MUJOCO_GL=egl
mkdir -p "$OUT"
for s in ${SEEDS:-1 2}; do
  o=$OUT/s$s; mkdir -p $o
  t0=$(date +%s)
  jump train-expert landing --out $o/landing --seed $s --resume > $o/train.log 2>&1
  echo "seed $s train wall $(( $(date +%s) - t0 )) s"
done
python - "$OUT" ${SEEDS:-1 2} <<'PY'
import json, sys
from pathlib import Path
from pipeline.config import load_params
from pipeline.experts.evaluate import evaluate_expert_seeds
out, seeds = Path(sys.argv[1]), sys.argv[2:]
p = load_params("params.yaml")
dirs = {"0 (dvc repro)": Path("models/experts/landing"), **{s: out / f"s{s}" / "landing" for s in seeds}}
for s, d in dirs.items():
    r = evaluate_expert_seeds("landing", d, p, episodes=100, seeds=[1000, 2000, 3000])
    json.dump(r, open(out / f"landing_eval_{s.split()[0]}.json", "w"), indent=1, default=float)
    print("seed", s, "train-starts", [x["success_rate"] for x in r["per_seed"]],
          "chain", [x["chain"]["success_rate"] for x in r["per_seed"]], flush=True)
PY
