"""Probe (session 48): the hand-over leg (`robust.handover_timesteps_full` 1.5M, its race of 3 seeds) behind
the release's landing (+4M, knee >= 0.3 to settle: it hands over crouched, ~0.36 rad). Session 45 raced it
behind a +8M landing that had lost the crouch (no rescue); session 44 found it restored five jumps behind a
crouched one; the nominal era's repeat leg lifted the later apexes to ~2.37 m (session 26). The release's
three legs (models/chain: push-off robust leg -> pushoff/robust/, flight, landing) are copied in with their
meta's params hash set to what these params give them, so `train_robust_chain(resume=True)` trains only the
race, as the stage would. Then docs/probes/2026-12-23_s48_eval_chain.py judges OUT.

Usage (repo root): python docs/probes/2026-12-23_s48_handover_race.py OUT
"""
import dataclasses
import json
import shutil
import sys
from pathlib import Path

from pipeline.config import load_params
from pipeline.experts.train import params_hash, train_robust_chain

out = Path(sys.argv[1])
p = load_params("params.yaml")
p = dataclasses.replace(p, robust=dataclasses.replace(p.robust, handover_timesteps_full=1_500_000))
for ph, dst in (("pushoff", out / "pushoff" / "robust"), ("flight", out / "flight"), ("landing", out / "landing")):
    if not (dst / "meta.json").exists():
        shutil.copytree(Path("models/chain") / ph, dst, ignore=shutil.ignore_patterns("timing.json", "robust", "handover"))
        m = json.loads((dst / "meta.json").read_text())
        m["params_hash"] = params_hash(p.robust_leg(ph), ph, robust_leg=True)
        (dst / "meta.json").write_text(json.dumps(m, indent=2) + "\n")
metas = train_robust_chain(p, Path("models/release/nominal"), out, resume=True)
print(json.dumps(metas["pushoff"]["handover_race"], indent=2))
