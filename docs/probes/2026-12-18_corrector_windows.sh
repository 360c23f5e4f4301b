#!/usr/bin/env bash
# Probe (session 32, issue 20): the corrector kept out of the landing -> push-off hand-over's window.
# On the robust fine-tuned chain of 2026-12-18_robust_finetune.sh (run that first; OUT the same) the
# corrector's corrections in the real t31 windows broke the later jumps (five jumps 0.24 with the
# released rl, 0.18 with those alone, 0.63 without them; hard 0.84). Here a corrector is trained on that
# chain with corrector.windows [start, t12, t23] (BC without the t31 frames, PPO acting there only),
# full budgets of params.yaml, then judged on probe seeds 201, 202 (one cycle: nominal, Table 2; five
# jumps), beside hard switching. About 25 min on 2 cores.
set -euo pipefail
OUT=${OUT:-/tmp/robust_ft}
W=${W:-start,t12,t23}
export HF_HUB_OFFLINE=1 MUJOCO_GL=egl
python - "$OUT" "$W" <<'PY'
import sys, yaml
out, w = sys.argv[1], sys.argv[2].split(",")
p = yaml.safe_load(open("params.yaml"))
p["corrector"]["windows"] = w
yaml.safe_dump(p, open(f"{out}/params_windows.yaml", "w"), sort_keys=False)
PY
P="$OUT/params_windows.yaml"
[ -d "$OUT/data/transitions" ] || jump harvest --controller "$OUT" --out "$OUT/data/transitions" --replace
[ -d "$OUT/data/search" ] || jump search-teacher --controller "$OUT" --out "$OUT/data/search"
jump train-corrector bc --data "$OUT/data/transitions" --search "$OUT/data/search" --controller "$OUT" --out "$OUT/corrector_w/bc" --params "$P"
jump train-corrector rl --bc "$OUT/corrector_w/bc" --controller "$OUT" --out "$OUT/corrector_w/rl" --params "$P" --resume
for S in 201 202; do
  jump evaluate --controller "$OUT" --variant rl --corrector "$OUT/corrector_w/rl" --disturb table2 --episodes 100 --seed $S --out "$OUT/ev3_rl_t2_$S.json" >/dev/null
  jump evaluate --controller "$OUT" --variant rl --corrector "$OUT/corrector_w/rl" --episodes 100 --seed $S --out "$OUT/ev3_rl_nom_$S.json" >/dev/null
  for V in hard rl; do
    jump evaluate --controller "$OUT" --variant $V --corrector "$OUT/corrector_w/rl" --cycles 5 --episodes 100 --seed $S --out "$OUT/ev3_${V}_5c_$S.json" >/dev/null
  done
done
python - "$OUT" <<'PY'
import json, sys
from pathlib import Path
for f in sorted(Path(sys.argv[1]).glob("ev3_*.json")):
    r = json.loads(f.read_text())
    print(f.stem, r["success_rate"], "apex", round(r["apex_m_mean"], 3), "per cycle", r.get("survival_per_cycle"))
PY
