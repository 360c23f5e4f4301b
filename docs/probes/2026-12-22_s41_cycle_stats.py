"""Per cycle of a 5-cycle hard-switching run: at takeoff |v_xy| and |L_xy|; at first touchdown |CoM-foot|_xy;
at the 3 -> 1 hand-over the knee q5 and top height; and the landing falls. usage: cyclestats.py CONTROLLER SEED"""
import sys
from pathlib import Path
import numpy as np
from pipeline.config import load_params
from pipeline.control.composed import ComposedController
from pipeline.control.rollout import rollout
from pipeline.evaluation.matrix import CycleProbe
from pipeline.experts.policy import load_experts
from pipeline.robot import state as S
ctrl, seed, C = sys.argv[1], int(sys.argv[2]), 5
params = load_params("params.yaml")
ctl = ComposedController(load_experts(Path(ctrl)), params, num_envs=100, seed=seed)
probe = CycleProbe(ctl, params, cycles=C)
rec = {k: [[] for _ in range(C)] for k in ("vxy", "Lxy", "td", "q5", "top", "fall")}
landed = np.zeros((100, C), bool)
class P:
    def update(self, c, r):
        live = ~probe.finished
        cyc = np.minimum(probe.in_cycle, C - 1)
        k = c.sim.kinematics()
        for i in np.flatnonzero(live & (r.switched == 1)):
            rec["vxy"][cyc[i]].append(np.linalg.norm(k.com_vel[i, :2])); rec["Lxy"][cyc[i]].append(np.linalg.norm(k.angmom[i, :2]))
        contact = c.sim.foot_min_z() < params.env.foot_contact_eps
        for i in np.flatnonzero(live & (c.phase == 3) & contact & ~landed[np.arange(100), cyc]):
            landed[i, cyc[i]] = True; rec["td"][cyc[i]].append(np.linalg.norm(k.com[i, :2] - k.foot[i, :2]))
        for i in np.flatnonzero(live & (r.switched == 0)):
            rec["q5"][cyc[i]].append(r.next_state[i, S.KNEE])
            rec["top"][cyc[i]].append(r.top[i, 2])
        for i in np.flatnonzero(live & (r.fall | r.blowup)):
            rec["fall"][cyc[i]].append(int(r.phase[i]))
    def done(self): return None
rollout(ctl, [P(), probe], max_steps=int(round(C * 6.0 / params.env.control_dt)))
print(ctrl, seed, "success", probe.success.mean())
for c in range(C):
    f = lambda k: (f"{np.mean(rec[k][c]):.3f}" if rec[k][c] else "-")
    p90 = f"{np.percentile(rec['td'][c], 90):.3f}" if rec["td"][c] else "-"
    print(f" cycle {c}: vxy {f('vxy')} Lxy {f('Lxy')} touchdown {f('td')} (p90 {p90}) handover q5 {f('q5')} top {f('top')} falls {len(rec['fall'][c])}")
later = lambda k: np.mean([x for c in range(1, C) for x in rec[k][c]])
print(f"SUMMARY {ctrl} {seed} five_jumps {probe.success.mean():.2f} handover_q5 {np.mean(rec['q5'][0]):.3f} "
      f"later_takeoff_Lxy {later('Lxy'):.3f} later_touchdown {later('td'):.3f} first_Lxy {np.mean(rec['Lxy'][0]):.3f}")
