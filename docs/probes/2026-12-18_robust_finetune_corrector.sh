#!/usr/bin/env bash
# Probe (session 31, issue 20): the corrector retrained on the robust fine-tuned chain of
# 2026-12-18_robust_finetune.sh (run that first; OUT the same), full budgets of params.yaml:
# harvest, search teacher, BC, RL (two cycles); then rl on probe seeds 201, 202 (Table 2, nominal)
# and five jumps on 201, beside hard switching on the same chain. About 35 min on 2 cores.
set -euo pipefail
OUT=${OUT:-/tmp/robust_ft}
export HF_HUB_OFFLINE=1 MUJOCO_GL=egl
jump harvest --controller "$OUT" --out "$OUT/data/transitions" --replace
jump search-teacher --controller "$OUT" --out "$OUT/data/search"
jump train-corrector bc --data "$OUT/data/transitions" --search "$OUT/data/search" --controller "$OUT" --out "$OUT/corrector/bc"
jump train-corrector rl --bc "$OUT/corrector/bc" --controller "$OUT" --out "$OUT/corrector/rl" --resume
for S in 201 202; do
  jump evaluate --controller "$OUT" --variant rl --corrector "$OUT/corrector/rl" --disturb table2 --episodes 100 --seed $S --out "$OUT/ev2_rl_t2_$S.json" >/dev/null
  jump evaluate --controller "$OUT" --variant rl --corrector "$OUT/corrector/rl" --episodes 100 --seed $S --out "$OUT/ev2_rl_nom_$S.json" >/dev/null
done
for V in hard rl; do
  jump evaluate --controller "$OUT" --variant $V --corrector "$OUT/corrector/rl" --cycles 5 --episodes 100 --seed 201 --out "$OUT/ev2_${V}_5c_201.json" >/dev/null
done
python - "$OUT" <<'PY'
import json, sys
from pathlib import Path
for f in sorted(Path(sys.argv[1]).glob("ev2_*.json")):
    r = json.loads(f.read_text())
    print(f.stem, r["success_rate"], "apex", round(r["apex_m_mean"], 3), "per cycle", r.get("survival_per_cycle"))
PY
