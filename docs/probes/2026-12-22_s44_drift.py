"""Where the nominal landing drift comes from: per episode of one hard-switching cycle, at the 1 -> 2 switch
(takeoff) the CoM velocity xy (world), CoM - foot xy; at the first touchdown CoM - foot xy and the foot
vs its takeoff point; a fit of the takeoff's CoM v_xy on the start's. usage: drift.py CONTROLLER SEED [SCALE] [VARIANT]
(VARIANT: hard, the default, or a corrector of CONTROLLER/corrector/, e.g. rl)"""
import sys
from pathlib import Path
import numpy as np
from pipeline.config import load_params
from pipeline.control.composed import ComposedController
from pipeline.control.rollout import rollout
from pipeline.evaluation.matrix import CycleProbe, make_corrector
from pipeline.experts.policy import load_experts
from pipeline.task.disturbance import Disturbance
ctrl, seed = sys.argv[1], int(sys.argv[2])
scale = float(sys.argv[3]) if len(sys.argv) > 3 else 0.0
variant = sys.argv[4] if len(sys.argv) > 4 else "hard"
params = load_params("params.yaml")
dist = Disturbance.table2(scale) if scale > 0 else Disturbance()
ctl = ComposedController(load_experts(Path(ctrl)), params, num_envs=100, seed=seed, disturbance=dist,
                          corrector=make_corrector(variant, Path(ctrl), None))
probe = CycleProbe(ctl, params, cycles=1)
n = 100
v0 = ctl.sim.kinematics().com_vel[:, :2].copy()  # the start's CoM velocity (Table 2's velocity error)
tk = {k: np.full((n, 2), np.nan) for k in ("v", "cf", "foot", "com")}
td = {k: np.full((n, 2), np.nan) for k in ("cf", "foot", "v")}
top = np.zeros(n)
tk_t, tk_vz, tk_h = np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan)
clock = [0]
class P:
    def update(self, c, r):
        live = ~probe.finished
        k = c.sim.kinematics()
        for i in np.flatnonzero(live & (r.switched == 1) & np.isnan(tk["v"][:, 0])):
            tk["v"][i] = k.com_vel[i, :2]; tk["cf"][i] = k.com[i, :2] - k.foot[i, :2]
            tk["foot"][i] = k.foot[i, :2]; tk["com"][i] = k.com[i, :2]
            tk_t[i], tk_vz[i], tk_h[i] = (clock[0] + 1) * params.env.control_dt, k.com_vel[i, 2], k.com[i, 2] - k.foot[i, 2]
        fl = live & (c.phase == 2) & ~np.isnan(tk["v"][:, 0]) & np.isnan(td["cf"][:, 0])
        top[fl] = np.maximum(top[fl], k.top[fl, 2])
        contact = c.sim.foot_min_z() < params.env.foot_contact_eps
        for i in np.flatnonzero(live & (c.phase == 3) & contact & np.isnan(td["cf"][:, 0])):
            td["cf"][i] = k.com[i, :2] - k.foot[i, :2]; td["foot"][i] = k.foot[i, :2]; td["v"][i] = k.com_vel[i, :2]
        clock[0] += 1
    def done(self): return None
rollout(ctl, [P(), probe], max_steps=int(round(6.0 / params.env.control_dt)))
m = lambda a: np.nanmean(a, axis=0)
print(ctrl, variant, seed, scale, "success", probe.success.mean())
print(" takeoff  v_xy", m(tk["v"]).round(3), " CoM-foot", m(tk["cf"]).round(3))
print(" touchdown CoM-foot", m(td["cf"]).round(3), " v_xy", m(td["v"]).round(3))
print(" foot td - foot tk", m(td["foot"] - tk["foot"]).round(3), " CoM td - CoM tk", m(td["foot"] + td["cf"] - tk["com"]).round(3))
sp = np.linalg.norm(tk["v"], axis=1); sp = sp[~np.isnan(sp)]
tdd = np.linalg.norm(td["cf"], axis=1); tdd = tdd[~np.isnan(tdd)]
print(f" takeoff |v_xy| mean {sp.mean():.3f} p90 {np.percentile(sp, 90):.3f}; flight top max mean {top[top > 0].mean():.3f};"
      f" touchdown |CoM-foot| mean {tdd.mean():.3f} p90 {np.percentile(tdd, 90):.3f}")
ok = ~np.isnan(tk["v"][:, 0])
A = np.c_[v0[ok], np.ones(ok.sum())]
coef, *_ = np.linalg.lstsq(A, tk["v"][ok], rcond=None)
print(f" start |v_xy| mean {np.linalg.norm(v0, axis=1).mean():.3f}; takeoff v_xy ~ start v_xy: x slope {coef[0, 0]:.2f}"
      f" (y on x {coef[0, 1]:.2f}), y slope {coef[1, 1]:.2f}; bias {coef[2].round(3)}")
res = tk["v"][ok] - A @ coef
tot = tk["v"][ok] - tk["v"][ok].mean(axis=0)
print(f" share of takeoff v_xy variance the start's velocity explains: {1 - (res**2).sum() / (tot**2).sum():.2f}")
print(f" push-off: takeoff after {np.nanmean(tk_t):.3f} s, CoM vz {np.nanmean(tk_vz):.2f} m/s, CoM above foot {np.nanmean(tk_h):.2f} m")
