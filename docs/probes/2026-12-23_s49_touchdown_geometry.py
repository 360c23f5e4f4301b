"""Where the foot is at the first touchdown, against where it would stop the CoM (session 49, issue 20).
One hard-switching cycle per episode; at the 1 -> 2 switch the foot - CoM offset and the CoM's v_xy; in the
last control step in the air before the first foot contact the foot - CoM offset, the CoM's velocity, its
height above the foot h and the horizontal angular momentum. The foot's offset *along* the CoM's horizontal
velocity is set against the capture point |v| sqrt(h / g) (where a foot placed at touchdown stops the drift)
and success is binned by the difference. usage: python docs/probes/2026-12-23_s49_touchdown_geometry.py
CONTROLLER [SEEDS] [SCALE] [VARIANT] (SEEDS 201,202,203; SCALE 1: Table 2; VARIANT hard or a corrector)"""
import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.control.composed import ComposedController
from pipeline.control.rollout import rollout
from pipeline.evaluation.matrix import CycleProbe, make_corrector
from pipeline.experts.policy import load_experts
from pipeline.robot.model import GRAVITY
from pipeline.task.disturbance import Disturbance

ctrl = Path(sys.argv[1])
seeds = [int(s) for s in (sys.argv[2] if len(sys.argv) > 2 else "201,202,203").split(",")]
scale = float(sys.argv[3]) if len(sys.argv) > 3 else 1.0
variant = sys.argv[4] if len(sys.argv) > 4 else "hard"
params = load_params("params.yaml")
TD, TK, OK = [], [], []
for seed in seeds:
    dist = Disturbance.table2(scale) if scale > 0 else Disturbance()
    ctl = ComposedController(load_experts(ctrl), params, num_envs=100, seed=seed, disturbance=dist,
                             corrector=make_corrector(variant, ctrl, None))
    probe = CycleProbe(ctl, params, cycles=1)
    n = ctl.n
    rec = np.full((n, 8), np.nan)  # foot - CoM xy, CoM v xyz, h, L_xy: the last step in the air
    last = np.full((n, 8), np.nan)
    tk = np.full((n, 4), np.nan)  # at the 1 -> 2 switch: foot - CoM xy, CoM v_xy

    class P:
        def update(self, c, r):
            live = ~probe.finished
            k = c.sim.kinematics()
            for i in np.flatnonzero(live & (r.switched == 1) & np.isnan(tk[:, 0])):
                tk[i, :2] = k.foot[i, :2] - k.com[i, :2]; tk[i, 2:] = k.com_vel[i, :2]
            contact = c.sim.foot_min_z() < params.env.foot_contact_eps
            air = live & ~contact & np.isnan(rec[:, 0]) & (c.phase >= 2)
            last[air, :2] = k.foot[air, :2] - k.com[air, :2]; last[air, 2:5] = k.com_vel[air]
            last[air, 5] = k.com[air, 2] - k.foot[air, 2]; last[air, 6:8] = k.angmom[air, :2]
            for i in np.flatnonzero(live & (c.phase == 3) & contact & np.isnan(rec[:, 0])):
                rec[i] = last[i]
        def done(self):
            return None

    rollout(ctl, [P(), probe], max_steps=int(round(6.0 / params.env.control_dt)))
    print(ctrl, variant, seed, scale, "success", probe.success.mean())
    TD.append(rec); TK.append(tk); OK.append(probe.success.astype(float))
R, T, S = np.concatenate(TD), np.concatenate(TK), np.concatenate(OK)
keep = ~np.isnan(R[:, 0]) & ~np.isnan(T[:, 0])
print(f"touched down: {keep.sum()} of {len(R)} (the rest: success {S[~keep].mean() if (~keep).any() else float('nan'):.2f})")
R, T, S = R[keep], T[keep], S[keep]
v = R[:, 2:4]; sp = np.linalg.norm(v, axis=1); u = v / np.maximum(sp, 1e-9)[:, None]
along = (R[:, :2] * u).sum(1); along_tk = (T[:, :2] * u).sum(1)
cap = sp * np.sqrt(R[:, 5] / GRAVITY)
print(f"touchdown |v_xy| mean {sp.mean():.2f} m/s (takeoff {np.linalg.norm(T[:, 2:], axis=1).mean():.2f}), v_z {R[:, 4].mean():.2f},"
      f" h {R[:, 5].mean():.2f} m")
c, *_ = np.linalg.lstsq(np.c_[sp, np.ones_like(sp)], along, rcond=None)
print(f"foot along v at touchdown = {c[0]:+.3f} |v| {c[1]:+.3f} m (capture point: +{np.mean(cap / np.maximum(sp, 1e-9)):.3f} |v|)")
perp = np.c_[-u[:, 1], u[:, 0]]; Lp = (R[:, 6:8] * perp).sum(1)
A = np.c_[sp, Lp, np.ones_like(sp)]; c2, *_ = np.linalg.lstsq(A, along, rcond=None)
res = along - A @ c2
print(f"  with L_xy across v: along = {c2[0]:+.3f} |v| {c2[1]:+.3f} L_perp {c2[2]:+.3f} (R2 {1 - res.var() / along.var():.2f})")
print("|v| bin      n  success  foot along v: takeoff  touchdown  capture point")
for lo, hi in ((0, .4), (.4, .7), (.7, 1.), (1., 9)):
    m = (sp >= lo) & (sp < hi)
    if m.any():
        print(f"{lo:.1f}-{hi:.1f}   {m.sum():4d}  {S[m].mean():.2f}     {along_tk[m].mean():+.3f}    {along[m].mean():+.3f}    {cap[m].mean():.3f}")
print("foot along v - capture point (m)   n  success | |v| > 0.4: n success")
e = along - cap
for lo, hi in ((-9, -.4), (-.4, -.3), (-.3, -.2), (-.2, -.1), (-.1, 0), (0, 9)):
    m = (e >= lo) & (e < hi); m2 = m & (sp > 0.4)
    print(f"  {lo:+.1f} .. {hi:+.1f}   {m.sum():4d}  {S[m].mean() if m.any() else float('nan'):.2f}"
          f" | {m2.sum():4d}  {S[m2].mean() if m2.any() else float('nan'):.2f}")
ecom = np.linalg.norm(R[:, :2], axis=1)
print("|foot - CoM| (m)   n  success | |v| > 0.7: n success")
for lo, hi in ((0, .08), (.08, .16), (.16, .24), (.24, 9)):
    m = (ecom >= lo) & (ecom < hi); m2 = m & (sp > 0.7)
    print(f"  {lo:.2f} .. {hi:.2f}   {m.sum():4d}  {S[m].mean() if m.any() else float('nan'):.2f}"
          f" | {m2.sum():4d}  {S[m2].mean() if m2.any() else float('nan'):.2f}")
