"""Probe (session 50): the landing's 3 -> 1 hand-over state per cycle of a five-jump nominal run (hard
switching, 100 envs, seed SEED): knee q5, torso roll / pitch (deg), CoM velocity |v_xy|, CoM - foot xy along
and across the heading, and at the next takeoff (1 -> 2) |v_xy|; falls per cycle.
usage: python docs/probes/2026-12-24_s50_handover_state.py CONTROLLER [SEED]"""
import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.control.composed import ComposedController
from pipeline.control.rollout import rollout
from pipeline.evaluation.matrix import CycleProbe
from pipeline.experts.policy import load_experts
from pipeline.robot import state as S

ctrl, seed, C = sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 201, 5
params = load_params("params.yaml")
ctl = ComposedController(load_experts(Path(ctrl)), params, num_envs=100, seed=seed)
probe = CycleProbe(ctl, params, cycles=C)
keys = ("q5", "roll", "pitch", "vxy_ho", "off_x", "off_y", "vxy_to", "fall")
rec = {k: [[] for _ in range(C)] for k in keys}


class P:
    def update(self, c, r):
        live = ~probe.finished
        cyc = np.minimum(probe.in_cycle, C - 1)
        k = c.sim.kinematics()
        for i in np.flatnonzero(live & (r.switched == 0)):  # 3 -> 1
            s = r.next_state[i]
            rec["q5"][cyc[i]].append(s[S.KNEE])
            rec["roll"][cyc[i]].append(np.degrees(s[S.ROLL]))
            rec["pitch"][cyc[i]].append(np.degrees(s[S.PITCH]))
            rec["vxy_ho"][cyc[i]].append(np.linalg.norm(k.com_vel[i, :2]))
            rec["off_x"][cyc[i]].append(k.com[i, 0] - k.foot[i, 0])
            rec["off_y"][cyc[i]].append(k.com[i, 1] - k.foot[i, 1])
        for i in np.flatnonzero(live & (r.switched == 1)):  # 1 -> 2
            rec["vxy_to"][cyc[i]].append(np.linalg.norm(k.com_vel[i, :2]))
        for i in np.flatnonzero(live & (r.fall | r.blowup)):
            rec["fall"][cyc[i]].append(int(r.phase[i]))

    def done(self):
        return None


rollout(ctl, [P(), probe], max_steps=int(round(C * 6.0 / params.env.control_dt)))
print(ctrl, seed, "five jumps", probe.success.mean())
for c in range(C):
    m = {k: (f"{np.mean(rec[k][c]):+.3f}" if rec[k][c] else "-") for k in keys[:-1]}
    sd = {k: (f"{np.std(rec[k][c]):.3f}" if rec[k][c] else "-") for k in ("off_x", "off_y", "pitch")}
    falls = np.bincount(rec["fall"][c], minlength=4)[1:].tolist() if rec["fall"][c] else [0, 0, 0]
    print(f" cycle {c}: hand-over q5 {m['q5']} roll {m['roll']} pitch {m['pitch']} (sd {sd['pitch']}) |v_xy| "
          f"{m['vxy_ho']} CoM-foot x {m['off_x']} (sd {sd['off_x']}) y {m['off_y']} (sd {sd['off_y']}); next takeoff "
          f"|v_xy| {m['vxy_to']}; falls by phase 1/2/3 {falls}")
