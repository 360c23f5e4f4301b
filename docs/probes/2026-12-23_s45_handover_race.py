"""Session 45: the robust chain as `dvc repro` would train it with `robust.timesteps_full.landing` 8M and
the hand-over leg on (`robust.handover_timesteps_full` 1.5M, `robust.handover_race` 3 seeds), without
retraining the two legs that do not change: the released push-off robust leg and flight are copied in
(`pushoff/robust/`, `flight/`) with their meta's params hash set to what these params give them (their
training does not read the landing's budget), so `train_robust_chain(resume=True)` trains the landing leg
(+8M from the nominal landing, `models/release/nominal`) and the hand-over race, as the stage would.

Usage: python docs/probes/2026-12-23_s45_handover_race.py OUT_DIR [LANDING_STEPS]
"""

import dataclasses
import json
import shutil
import sys
from pathlib import Path

from pipeline.config import PhaseBudget, load_params
from pipeline.experts.train import params_hash, train_robust_chain

out = Path(sys.argv[1])
landing = int(sys.argv[2]) if len(sys.argv) > 2 else 8_000_000
p = load_params("params.yaml")
rob = p.robust
full = dataclasses.replace(rob.timesteps_full, landing=landing)
rob = dataclasses.replace(rob, timesteps_full=full, handover_timesteps_full=1_500_000)
p = dataclasses.replace(p, robust=rob)
assert isinstance(full, PhaseBudget)
for ph, dst in (("pushoff", out / "pushoff" / "robust"), ("flight", out / "flight")):
    if not (dst / "meta.json").exists():
        shutil.copytree(Path("models/release") / ph, dst, ignore=shutil.ignore_patterns("timing.json"))
        m = json.loads((dst / "meta.json").read_text())
        m["params_hash"] = params_hash(p.finetune_leg(ph), ph, robust_leg=True)
        (dst / "meta.json").write_text(json.dumps(m, indent=2) + "\n")
metas = train_robust_chain(p, Path("models/release/nominal"), out, resume=True)
print(json.dumps(metas["pushoff"]["handover_race"], indent=2))
print(
    "landing selected",
    metas["landing"].get("selected", {}).get("validation_success"),
    metas["landing"].get("selected", {}).get("timesteps"),
)
