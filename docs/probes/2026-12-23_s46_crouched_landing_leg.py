"""Session 46: the robust chain's landing leg trained with its hand-over kept crouched from the start.

Session 45 found that the landing leg trained longer (+8M instead of +4M) hands over with a straighter
knee (0.245 rad against the release's 0.366) and the later jumps fall (five jumps 0.44 against 0.97),
and that 2M steps of `phases.landing.settle.min_knee` 0.3 *after* the +8M leg did not bring the crouch
back. This probe trains the landing leg as `train_robust_chain` does (from the nominal landing in
`models/release/nominal`, on the robust chain's touchdowns, validation on its hand-overs, the leg's own
env seed) with `settle.min_knee` MIN_KNEE (`robust.landing_min_knee`) from its first step (settled needs q5 >= MIN_KNEE; the success
bonus paid in the share q5 / MIN_KNEE) and optionally the knee term's weight `phases.landing.weights.k`.
The released push-off robust leg and flight are copied in (their training reads none of these knobs).

Usage: python docs/probes/2026-12-23_s46_crouched_landing_leg.py OUT [LANDING_STEPS] [MIN_KNEE] [K_WEIGHT] [SEED]
(MIN_KNEE `-`: none, the control; K_WEIGHT `-`: params.yaml's; SEED: `train_robust_chain`'s, the landing leg's env seed is SEED + 6)
A resume (same OUT, larger LANDING_STEPS) goes on from the leg's checkpoint.
"""

import dataclasses
import json
import shutil
import sys
from pathlib import Path

from pipeline.config import load_params
from pipeline.experts.train import params_hash, train_robust_chain

out = Path(sys.argv[1])
steps = int(sys.argv[2]) if len(sys.argv) > 2 else 4_000_000
min_knee = (float(sys.argv[3]) if sys.argv[3] != "-" else None) if len(sys.argv) > 3 else 0.3
k_weight = float(sys.argv[4]) if len(sys.argv) > 4 and sys.argv[4] != "-" else None
seed = int(sys.argv[5]) if len(sys.argv) > 5 else 0
p = load_params("params.yaml")
land = p.phases.landing
# the knee rule as `robust.landing_min_knee` sets it (the leg's params hash is the same either way); the
# first runs set `phases.landing.settle.min_knee` before that knob existed, with the same hashes
if k_weight is not None:
    land = dataclasses.replace(land, weights={**land.weights, "k": k_weight})
rob = dataclasses.replace(
    p.robust, timesteps_full=dataclasses.replace(p.robust.timesteps_full, landing=steps), landing_min_knee=min_knee
)
p = dataclasses.replace(p, robust=rob, phases=dataclasses.replace(p.phases, landing=land))
for ph in ("pushoff", "flight"):
    dst = out / ph
    if not (dst / "meta.json").exists():
        shutil.copytree(Path("models/release") / ph, dst, ignore=shutil.ignore_patterns("timing.json"))
        m = json.loads((dst / "meta.json").read_text())
        m["params_hash"] = params_hash(p.finetune_leg(ph), ph, robust_leg=True)
        (dst / "meta.json").write_text(json.dumps(m, indent=2) + "\n")
metas = train_robust_chain(p, Path("models/release/nominal"), out, seed=seed, resume=True)
sel = metas["landing"].get("selected", {})
print("landing selected", sel.get("validation_success"), sel.get("timesteps"), "last", metas["landing"]["timesteps"])
print(json.dumps(sel.get("validation", [])[-8:]))
