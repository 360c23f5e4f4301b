#!/usr/bin/env bash
# mask probe of the robust chain's rl corrector (session 36): which of its windows loses five jumps
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
export PATH=$PWD/.venv/bin:$PATH HF_HUB_OFFLINE=1 MUJOCO_GL=egl
S=${S:-201}
OUT=${OUT:-/tmp/probe}
for W in start t12,t23 start,t12 start,t23; do
  C="$OUT/masks/rl_${W//,/+}"
  mkdir -p "$C" && cp models/corrector/rl/* "$C/"
  python - "$C/meta.json" "$W" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m["windows"] = sys.argv[2].split(",")
json.dump(m, open(sys.argv[1], "w"), indent=2)
PY
  jump evaluate --controller models/chain --variant rl --corrector "$C" --cycles 5 --episodes 100 --seed $S --out "$OUT/masks/ev_${W//,/+}_5c.json" >/dev/null
  jump evaluate --controller models/chain --variant rl --corrector "$C" --disturb table2 --episodes 100 --seed $S --out "$OUT/masks/ev_${W//,/+}_t2.json" >/dev/null
done
for V in rl; do
  jump evaluate --controller models/chain --variant rl --corrector models/corrector/rl --cycles 5 --episodes 100 --seed $S --out "$OUT/masks/ev_all_5c.json" >/dev/null
done
python - "$OUT/masks" <<'PY'
import json, sys
from pathlib import Path
for f in sorted(Path(sys.argv[1]).glob("ev_*.json")):
    r = json.loads(f.read_text())
    print(f.stem, r["success_rate"], "per cycle", r.get("survival_per_cycle"), "apex", r.get("apex_per_cycle", r.get("apex")))
PY
