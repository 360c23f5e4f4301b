"""(Needs docs/probes/2026-12-22_s44_speed_cut.patch applied.) The robust chain (train_robust_chain, as `dvc repro`'s train_robust runs it) with the push-off's
takeoff end bonus cut by the CoM's horizontal speed (robust.takeoff_speed_cut / _full), going on from
the released nominal chain. usage: speed_cut_chain.py OUT CUT FULL"""
import dataclasses
import sys
from pathlib import Path
from pipeline.config import load_params
from pipeline.experts.train import train_robust_chain
from stages.train_expert import progress_printer
out, cut, full = Path(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3])
params = load_params("params.yaml")
params = dataclasses.replace(params, robust=dataclasses.replace(params.robust, takeoff_speed_cut=cut, takeoff_speed_full=full))
metas = train_robust_chain(params, Path("models/release/nominal"), out, seed=params.seed, resume=True,
                           progress=lambda phase: progress_printer(f"chain {phase}"))
for ph, m in metas.items():
    print(ph, m["timesteps"], m["params_hash"])
