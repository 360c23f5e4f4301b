"""Where does the chain fall in each cycle, and how do the 3 -> 1 hand-overs change from cycle to cycle?"""
import sys
import numpy as np
from pipeline.config import load_params
from pipeline.control.composed import ComposedController
from pipeline.control.rollout import rollout
from pipeline.experts.policy import load_expert
from pipeline.robot import state as S
root = sys.argv[1] if len(sys.argv) > 1 else "models/experts"
flight = sys.argv[2] if len(sys.argv) > 2 else f"{root}/flight"
p = load_params("params.yaml")
ex = {1: load_expert(f"{root}/pushoff"), 2: load_expert(flight), 3: load_expert(f"{root}/landing")}
n, cycles = 200, 4
class Probe:
    def __init__(self):
        self.cyc = np.zeros(n, int); self.got = {}; self.falls = []; self.alive = np.ones(n, bool)
    def update(self, ctl, r):
        m = (r.switched == 0) & ctl.alive
        for i in np.flatnonzero(m):
            self.got.setdefault(self.cyc[i], []).append(r.next_state[i])
        self.cyc[m] += 1
        f = self.alive & (r.fall | r.blowup)
        for i in np.flatnonzero(f):
            self.falls.append((self.cyc[i], int(r.phase[i])))
        self.alive &= ~f
    def done(self):
        return bool((~self.alive | (self.cyc >= cycles)).all())
ctl = ComposedController(ex, p, num_envs=n, seed=777)
pr = Probe()
rollout(ctl, [pr], max_steps=cycles * 300)
from collections import Counter
print("falls (cycle, phase):", sorted(Counter(pr.falls).items()))
for c in sorted(pr.got):
    h = np.array(pr.got[c])
    print(f"hand-over {c}: n {len(h)} knee {h[:, S.KNEE].mean():.2f}±{h[:, S.KNEE].std():.2f} h {h[:, S.H].mean():.3f} "
          f"|v| {np.linalg.norm(h[:, 1:4], axis=1).mean():.3f} roll {np.rad2deg(h[:, S.ROLL]).mean():.1f}±{np.rad2deg(h[:, S.ROLL]).std():.1f} "
          f"pitch {np.rad2deg(h[:, S.PITCH]).mean():.1f}±{np.rad2deg(h[:, S.PITCH]).std():.1f} yaw {np.rad2deg(h[:, S.YAW]).mean():.1f}±{np.rad2deg(h[:, S.YAW]).std():.1f} joints {np.round(h[:, S.JOINT_POS].mean(0), 2)}")
