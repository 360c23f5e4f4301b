"""Probe (session 49, issue 20 deliverable 2; session 40's flight_tilt.py with the capture point): the
foot placed *ahead* of the CoM, at the capture point, at the price of a larger torso tilt. Session 40 loosened
the tilt but still scored the foot under the CoM, where the flight already puts it (session 49: the foot
trails the CoM along its velocity, along = -0.17 |v| + 0.03 m, while the capture point is +0.31 |v|).
env CAPTURE=1 sets phases.flight.capture_point (r_c against CoM + v sqrt(z/g)); W_C=x its weight; LOG_STD=x resets the loaded
expert's exploration log std. The released robust flight goes on for FLIGHT_STEPS more PPO steps from the same
takeoffs (its own start bank: the robust push-off's takeoffs of Table 2 x U(0, 1.5) crouches) with
a sharper CoM-over-foot kernel (omega_c), a looser roll/pitch posture weight (k_rp) and the flight's
success bar (its validation selection) at TILT deg; then the released robust landing goes on for
LANDING_STEPS from *that* flight's touchdowns. The push-off is the release's. Then eval_experts and
the chain with hard switching on probe seeds 201 / 202 / 203 x 100 (Table 2, nominal).

usage: python docs/probes/2026-12-22_flight_tilt.py OUT OMEGA_C K_RP TILT [FLIGHT_STEPS LANDING_STEPS]
(OMEGA_C 10, K_RP 30, TILT 5: the released flight's settings, i.e. the control: same budget, same recipe;
env BASE=DIR goes on from the chain in DIR instead of models/release; a leg of 0 steps is BASE's)
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

from pipeline.config import load_params
from pipeline.experts.banks import make_bank
from pipeline.experts.train import ROBUST_SEED_OFFSET, _train_leg, copy_expert

out = Path(sys.argv[1])
omega_c, k_rp, tilt = float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
fsteps = int(sys.argv[5]) if len(sys.argv) > 5 else 2_000_000
lsteps = int(sys.argv[6]) if len(sys.argv) > 6 else 4_000_000
rel = Path(os.environ.get("BASE", "models/release"))  # the chain it goes on from
raw = yaml.safe_load(Path("params.yaml").read_text())
raw["phases"]["flight"]["omega"]["c"] = omega_c
raw["phases"]["flight"]["posture_roll_pitch"] = k_rp
raw["phases"]["success"]["flight_max_tilt_deg"] = tilt
raw["phases"]["flight"]["capture_point"] = os.environ.get("CAPTURE", "0") == "1"
if "W_C" in os.environ:
    raw["phases"]["flight"]["weights"]["c"] = float(os.environ["W_C"])
out.mkdir(parents=True, exist_ok=True)
pf = out / "params.yaml"
pf.write_text(yaml.safe_dump(raw, sort_keys=False))
params = load_params(pf)
if os.environ.get("CAPTURE_REL", "1") == "1":  # the CoM's height above the *foot* (its height at touchdown)
    import numpy as np

    from pipeline.robot.model import GRAVITY
    from pipeline.sim.kinematics import Kinematics

    def _capture_rel(self):
        t = np.sqrt(np.maximum(self.com[:, 2] - self.foot[:, 2], 0.0) / GRAVITY)
        return self.com[:, :2] + self.com_vel[:, :2] * t[:, None] - self.foot[:, :2]

    Kinematics.capture_foot_xy = _capture_rel
if "LOG_STD" in os.environ:  # wider exploration: the loaded expert's log std reset to this
    import pipeline.experts.train as _tr

    _load = _tr.PPO.load

    def _load_wide(*a, **k):
        model = _load(*a, **k)
        model.policy.log_std.data.fill_(float(os.environ["LOG_STD"]))
        return model

    _tr.PPO.load = _load_wide
seed = int(os.environ.get("SEED", 40))  # a probe stream: none of dvc repro's legs (seed 0: 0..6, race 1000 + 3 ...)

if not (out / "pushoff" / "model.zip").exists():
    copy_expert(rel / "pushoff", out / "pushoff")
for phase, steps in (("flight", fsteps), ("landing", lsteps)):
    dst = out / phase
    if (dst / "model.zip").exists() and not (dst / "checkpoint").exists():
        print(phase, "done", flush=True)
        continue
    src = rel / phase
    if steps == 0:  # this leg as in BASE
        copy_expert(src, dst)
        continue
    done = int(json.loads((src / "meta.json").read_text())["timesteps"])
    if phase == "flight":  # the release's own takeoffs (made from this push-off with these params)
        dst.mkdir(parents=True, exist_ok=True)
        shutil.copy(src / "start_bank.npz", dst / "start_bank.npz")
        from pipeline.envs.bank import load_bank

        bank = load_bank(dst)
        states, val = bank.states, bank.states
    else:
        made = make_bank("landing", params, out / "flight")
        made.save(dst)
        states = made.states
        val = made.chain_states if made.chain_states is not None else made.states
    t0 = time.time()
    m = _train_leg(phase, params.finetune_leg(phase), dst, done + steps, seed + ROBUST_SEED_OFFSET[phase],
                   True, None, None, states, src, robust_leg=True, val_bank=val,
                   extra_meta={"robust_from": str(src)})
    print(phase, f"{time.time() - t0:.0f} s", "selected", m.get("selected"), flush=True)

subprocess.run([sys.executable, "-m", "stages.eval_experts", str(out), str(out / "experts.json"), str(pf)],
               check=True)
for ev in (201, 202, 203):
    for name, extra in (("t2", ["--disturb", "table2"]), ("nom", [])):
        subprocess.run(
            ["jump", "evaluate", "--controller", str(out), "--variant", "hard", "--episodes", "100",
             "--seed", str(ev), "--out", str(out / f"ev_{name}_{ev}.json"), *extra],
            check=True, stdout=subprocess.DEVNULL,
        )
for name in ("t2", "nom"):
    r = [json.loads((out / f"ev_{name}_{ev}.json").read_text()) for ev in (201, 202, 203)]
    print(f"hard {name}:", [x["success_rate"] for x in r],
          "mean", round(sum(x["success_rate"] for x in r) / 3, 3), flush=True)
