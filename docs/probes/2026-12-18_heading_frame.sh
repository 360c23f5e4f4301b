#!/usr/bin/env bash
# Issue 20, five jumps: the chain of `dvc repro` (2026-12-18, session 28) turns by ~100 deg about the
# vertical in its second jump, and its push-off and flight read the world-frame heading (yaw, and
# vx / vy in the world frame: phases.<phase>.heading_frame false). This probe gives those two experts
# heading-frame inputs (pipeline.robot.state.heading_frame: yaw 0, velocity rotated by -yaw) with no
# retraining, by setting meta.json "heading_frame": true in a copy: at yaw 0 the inputs are the same,
# and the physics does not depend on the heading. Then the matrix's cells, hard and rl (the released
# corrector of the same dvc repro, models/corrector/rl), seeds 1 / 2 / 3 x 100. Run from the repo root.
set -euo pipefail
R=${R:-$PWD}; W=${W:-/tmp/hf}
export PATH=$R/.venv/bin:$PATH PYTHONPATH=$R HF_HUB_OFFLINE=1 HF_DATASETS_OFFLINE=1 MUJOCO_GL=egl
rm -rf "$W"; mkdir -p "$W"
for d in pushoff flight landing; do cp -r "$R/models/experts/$d" "$W/$d"; rm -rf "$W/$d/checkpoint"; done
python - "$R" "$W" <<'PY'
import json, sys
from pathlib import Path
from pipeline.config import load_params
from pipeline.evaluation.matrix import CONDITIONS, evaluate
r, w = Path(sys.argv[1]), Path(sys.argv[2])
for d in ("pushoff", "flight"):
    f = w / d / "meta.json"; m = json.loads(f.read_text()); m["heading_frame"] = True; f.write_text(json.dumps(m))
p = load_params(r / "params.yaml")
for v in ("hard", "rl"):
    for cond, (dist, cyc) in CONDITIONS.items():
        rows = [evaluate(w, p, variant=v, disturbance=dist, episodes=100, seed=s, cycles=cyc,
                         corrector_dir=r / "models/corrector/rl" if v == "rl" else None) for s in (1, 2, 3)]
        print(json.dumps({"variant": v, "cell": cond, "success": [e["success_rate"] for e in rows],
                          "survival": [round(x, 2) for x in rows[0]["survival_per_cycle"]],
                          "apex": [None if x is None else round(x, 3) for x in rows[0]["apex_m_mean_per_cycle"]],
                          "landing_x": round(rows[0]["landing_vs_start_x_m_mean"], 3)}), flush=True)
PY
