"""Probe: the robust push-off goes on REPEAT steps from a CHAIN_FRACTION share of the chain's own 3 -> 1
hand-overs (chain = SRC pushoff/flight/landing), the rest Table-2-disturbed crouches (robust.scale_max);
flight and landing copied from SRC. usage: [CUT=0.8 FULL=1.0] python docs/probes/2026-12-22_s41_pushoff_repeat_own.py SRC OUT STEPS [CHAIN_FRACTION]"""
import shutil, sys, time
from pathlib import Path
import yaml
from pipeline.config import load_params
from pipeline.experts.train import train_pushoff_repeat
src, out, steps = Path(sys.argv[1]), Path(sys.argv[2]), int(sys.argv[3])
raw = yaml.safe_load(Path("params.yaml").read_text())
if len(sys.argv) > 4:
    raw["repeat"]["chain_fraction"] = float(sys.argv[4])
import os  # CUT / FULL: the fine-tune's takeoff-bonus cut and its full-cut |L_xy| (kg m^2/s)
ft = raw["phases"]["pushoff"]["finetune"]
ft["end_bonus_angmom_cut"] = float(os.environ.get("CUT", ft["end_bonus_angmom_cut"]))
ft["end_bonus_angmom_full"] = float(os.environ.get("FULL", ft["end_bonus_angmom_full"]))
out.mkdir(parents=True, exist_ok=True)
(out / "params.yaml").write_text(yaml.safe_dump(raw, sort_keys=False))
params = load_params(out / "params.yaml")
for ph in ("flight", "landing"):
    if not (out / ph).exists():
        shutil.copytree(src / ph, out / ph)
t0 = time.time()
m = train_pushoff_repeat(params, out / "pushoff", crouch=src / "pushoff", flight=src / "flight",
                         landing=src / "landing", timesteps=steps, seed=0, resume=True)
print("push-off repeat", m["timesteps"], f"{time.time() - t0:.0f} s", flush=True)
