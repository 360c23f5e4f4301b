#!/usr/bin/env bash
# Issue 20, deliverable 5: the corrector trained over jump cycles, and BC's skill kept when PPO
# starts. From the released BC corrector on the released chain, STEPS of PPO each:
#   c1    corrector.rl.cycles 1 (the default recipe; the control)
#   c2    cycles 2 (episodes of two jumps: it cannot trade the next jump for this landing)
#   c2w   cycles 2 + critic warm-up (WARMUP updates, actor frozen) + lr ramp (RAMP updates from 0.1x)
# then each, and BC itself, judged on probe seeds 201 / 202 (never trained on; not the matrix's 1-3
# nor the sweep's 4-5): Table 2 one cycle, and five jumps nominal. 100 episodes each.
set -euo pipefail
R=${R:-/work/main}; OUT=${OUT:-/tmp/rlp}; STEPS=${STEPS:-1000000}; WARMUP=${WARMUP:-10}; RAMP=${RAMP:-20}
cd "$R"
export PATH=$R/.venv/bin:$PATH HF_HUB_OFFLINE=1 HF_DATASETS_OFFLINE=1 MUJOCO_GL=egl
mkdir -p "$OUT"
python - "$R" "$OUT" "$WARMUP" "$RAMP" <<'PY'
import sys, yaml
r, out, warm, ramp = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
for name, kw in {"c1": {}, "c2": {"cycles": 2},
                 "c2w": {"cycles": 2, "critic_warmup_updates": warm, "lr_ramp_updates": ramp}}.items():
    p = yaml.safe_load(open(f"{r}/params.yaml"))
    p["corrector"]["rl"].update(kw)
    yaml.safe_dump(p, open(f"{out}/params_{name}.yaml", "w"), sort_keys=False)
PY
for v in ${RUNS:-c1 c2 c2w}; do
  t0=$(date +%s)
  [ -f "$OUT/$v/model.zip" ] || jump train-corrector rl --bc models/release/corrector/bc --controller models/release \
    --out "$OUT/$v" --timesteps "$STEPS" --resume --params "$OUT/params_$v.yaml" > "$OUT/$v.log" 2>&1
  echo "$v train wall $(( $(date +%s) - t0 )) s"
done
for s in 201 202; do
  for v in bc ${RUNS:-c1 c2 c2w}; do
    if [ $v = bc ]; then c=models/release/corrector/bc; var=bc; else c=$OUT/$v; var=rl; fi
    [ -f "$OUT/eval_${v}_t2_$s.json" ] || jump evaluate --variant $var --corrector $c --disturb table2 \
      --episodes 100 --seed $s --out "$OUT/eval_${v}_t2_$s.json" > /dev/null
    [ -f "$OUT/eval_${v}_k5_$s.json" ] || jump evaluate --variant $var --corrector $c --cycles 5 \
      --episodes 100 --seed $s --out "$OUT/eval_${v}_k5_$s.json" > /dev/null
  done
done
python - "$OUT" <<'PY'
import json, sys
from pathlib import Path
o = Path(sys.argv[1])
for f in sorted(o.glob("eval_*.json")):
    d = json.loads(f.read_text())
    r = lambda x: [round(v, 3) if v is not None else None for v in x]  # noqa: E731
    print(f.stem, d["success_rate"], "survival", r(d["survival_per_cycle"]), "apex", r(d["apex_m_mean_per_cycle"]))
PY
