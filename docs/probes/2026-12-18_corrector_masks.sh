#!/usr/bin/env bash
# Probe (session 32, issue 20): which of its windows a corrector breaks the later jumps in. The
# released rl corrector, unchanged, is told to act in some of its windows only (`windows` in a copy of
# its meta.json: what `corrector.windows` writes) and judged over five jumps and under Table 2, on the
# release chain and on the robust fine-tuned chain of 2026-12-18_robust_finetune.sh (OUT; run it first).
# Usage: OUT=/tmp/robust_ft bash docs/probes/2026-12-18_corrector_masks.sh   (~15 min on 2 cores)
set -euo pipefail
OUT=${OUT:-/tmp/robust_ft}
S=${S:-201}
export HF_HUB_OFFLINE=1 MUJOCO_GL=egl
for W in start,t31,t12,t23 start,t12,t23 start t31; do
  C="$OUT/masks/rl_${W//,/+}"
  mkdir -p "$C" && cp models/release/corrector/rl/* "$C/"
  python - "$C/meta.json" "$W" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m["windows"] = sys.argv[2].split(",")
json.dump(m, open(sys.argv[1], "w"), indent=2)
PY
  for CH in models/release "$OUT"; do
    tag=$(basename "$CH")_${W//,/+}
    jump evaluate --controller "$CH" --variant rl --corrector "$C" --cycles 5 --episodes 100 --seed $S --out "$OUT/masks/ev_${tag}_5c.json" >/dev/null
    jump evaluate --controller "$CH" --variant rl --corrector "$C" --disturb table2 --episodes 100 --seed $S --out "$OUT/masks/ev_${tag}_t2.json" >/dev/null
  done
done
python - "$OUT/masks" <<'PY'
import json, sys
from pathlib import Path
for f in sorted(Path(sys.argv[1]).glob("ev_*.json")):
    r = json.loads(f.read_text())
    print(f.stem, r["success_rate"], "per cycle", r.get("survival_per_cycle"))
PY
