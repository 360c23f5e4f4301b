"""Probe (session 50): the robust chain's landing leg trained to end its window slower (`phases.landing.settle.max_speed`
MAX_SPEED instead of 0.3 m/s), on the chain's own touchdowns, as `train_robust_chain` trains it (from the nominal
landing in models/release/nominal, the leg's env seed, validation on its hand-overs under the same rule).

Session 50's `dvc repro` with `robust.flight` on made a landing that hands over to the next push-off still
moving (|v_xy| 0.15-0.20 m/s at the 3 -> 1 guard, the release's 0.06; torso pitch 2.4 deg against 6) and five
jumps fell to 0.74-0.81. The push-off robust leg and the flight of CHAIN (that run's models/chain) are
copied in; the hand-over leg is off here (judge the landing with `jump compare` behind CHAIN's push-off).

usage: python docs/probes/2026-12-24_s50_landing_settle_speed.py CHAIN OUT [MAX_SPEED] [LANDING_STEPS]"""
import dataclasses
import json
import shutil
import sys
from pathlib import Path

from pipeline.config import load_params
from pipeline.experts.train import params_hash, train_robust_chain

chain, out = Path(sys.argv[1]), Path(sys.argv[2])
max_speed = float(sys.argv[3]) if len(sys.argv) > 3 else 0.1
steps = int(sys.argv[4]) if len(sys.argv) > 4 else 4_000_000
p = load_params("params.yaml")
land = p.phases.landing
land = dataclasses.replace(land, settle=dataclasses.replace(land.settle, max_speed=max_speed))
rob = dataclasses.replace(
    p.robust,
    timesteps_full=dataclasses.replace(p.robust.timesteps_full, landing=steps),
    handover_timesteps_full=0,
)
p = dataclasses.replace(p, robust=rob, phases=dataclasses.replace(p.phases, landing=land))
for ph, src in (("pushoff", chain / "pushoff" / "robust"), ("flight", chain / "flight")):
    dst = out / ph
    if not (dst / "meta.json").exists():
        shutil.copytree(src if src.exists() else chain / ph, dst, ignore=shutil.ignore_patterns("timing.json", "sb3_log"))
        m = json.loads((dst / "meta.json").read_text())
        m["params_hash"] = params_hash(p.robust_leg(ph), ph, robust_leg=True)
        (dst / "meta.json").write_text(json.dumps(m, indent=2) + "\n")
metas = train_robust_chain(p, Path("models/release/nominal"), out, seed=p.seed, resume=True)
sel = metas["landing"].get("selected", {})
print("landing selected", sel.get("validation_success"), sel.get("timesteps"), "last", metas["landing"]["timesteps"])
