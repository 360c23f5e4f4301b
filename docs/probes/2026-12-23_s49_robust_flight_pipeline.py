"""Probe (session 49): `robust.flight` through the pipeline's own code (`train_robust_chain`), as `dvc repro`'s
`train_robust` would run it with these params: training seed 0, the flight leg from the nominal flight
(`models/experts/flight`) for FLIGHT_STEPS with the knob on, the landing leg from the nominal landing on that
flight's touchdowns (robust.timesteps_full.landing). The push-off leg's hash does not name `robust.flight`, so
the released robust push-off (`models/chain/pushoff`) is copied in and found complete (resume).
usage: python docs/probes/2026-12-23_s49_robust_flight_pipeline.py OUT [FLIGHT_STEPS]

Not run to its end: session 49's machine was shut down mid-run; session 50 ran the same params through
`dvc repro` instead (docs/experiments.md, session 50)."""
import dataclasses
import sys
import time
from pathlib import Path

from pipeline.config import load_params
from pipeline.config.schema import RobustFlightConfig
from pipeline.experts.train import copy_expert, train_robust_chain

out = Path(sys.argv[1])
fsteps = int(sys.argv[2]) if len(sys.argv) > 2 else 4_000_000
p = load_params("params.yaml")
fl = RobustFlightConfig(omega_c=5.0, weight_c=1.0, posture_roll_pitch=3.0, max_tilt_deg=25.0, log_std=-1.5)
rob = dataclasses.replace(p.robust, flight=fl, timesteps_full=dataclasses.replace(p.robust.timesteps_full, flight=fsteps))
p = dataclasses.replace(p, robust=rob)
if not (out / "pushoff" / "model.zip").exists():
    copy_expert(Path("models/chain/pushoff"), out / "pushoff")
t0 = time.time()
metas = train_robust_chain(p, Path("models/experts"), out, resume=True)
for ph, m in metas.items():
    print(ph, m["timesteps"], m.get("selected", {}).get("validation_success"), flush=True)
print(f"{time.time() - t0:.0f} s")
