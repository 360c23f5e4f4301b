"""Where can the flight put the foot? (session 49, issue 20). The release chain, hard switching, Table 2:
at the 1 -> 2 switch each episode's MuJoCo state (qpos, qvel) and its time to the first foot contact T are
kept; then each takeoff is flown again in bare MuJoCo with gravity off and contacts off (in the air the
CoM-relative motion does not depend on gravity; angular momentum is conserved) under a PD to fixed joint
targets (waist pitch j2, hip pitch j3, knee j5 on a grid; the others at the flight's touchdown pose) for T.
At T: the foot's offset from the CoM along the CoM's horizontal velocity, and the torso's tilt. Episodes
whose takeoff velocity is mostly fore-aft in the torso's frame (the grid moves the leg in the sagittal
plane only). Printed: per bin of |v| the expert's along, the capture point |v| sqrt(h/g), and the largest
along the grid reaches with the torso tilted at most 5 / 10 / 15 / 25 degrees.
With env STRICT=2 only the knee rule below applies; with STRICT=1 a sequence counts at a tilt only if the torso stayed within it over the whole flight
and the knee is at 0.15-1.0 rad at touchdown (the landing's range). With env PIECES=K (K > 0) the fixed targets are replaced by SAMPLES random sequences of K piecewise-constant
targets (each piece T/K long; j2, j3, j5 uniform over their whole ranges): motions that tuck and swing the
leg, which can turn a free body more than a fixed posture does.
usage: python docs/probes/2026-12-23_s49_flight_reach.py [CONTROLLER] [SEEDS]"""
import os
import sys
from pathlib import Path

import mujoco
import numpy as np

from pipeline.config import load_params
from pipeline.control.composed import ComposedController
from pipeline.control.rollout import rollout
from pipeline.experts.policy import load_experts
from pipeline.robot.model import GRAVITY, load_model
from pipeline.task.disturbance import Disturbance

ctrl = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("models/release")
seeds = [int(s) for s in (sys.argv[2] if len(sys.argv) > 2 else "201,202,203").split(",")]
params = load_params("params.yaml")
dt = params.env.control_dt
rows = []  # (qpos, qvel, T, expert along at touchdown, success)
for seed in seeds:
    ctl = ComposedController(load_experts(ctrl), params, num_envs=100, seed=seed, disturbance=Disturbance.table2(1.0))
    n = ctl.n
    q0 = np.full((n, ctl.sim.qpos.shape[1]), np.nan); v0 = np.full((n, ctl.sim.qvel.shape[1]), np.nan)
    t_sw = np.full(n, -1); t_td = np.full(n, -1); along = np.full(n, np.nan); fell = np.zeros(n, bool)
    clock = [0]
    acts = [[] for _ in range(n)]

    class P:
        def update(self, c, r):
            k = c.sim.kinematics()
            for i in np.flatnonzero((t_sw >= 0) & (t_td < 0)):
                acts[i].append(r.a_final[i].copy())
            new = (r.switched == 1) & (t_sw < 0)
            q0[new] = c.sim.qpos[new]; v0[new] = c.sim.qvel[new]; t_sw[new] = clock[0] + 1
            contact = c.sim.foot_min_z() < params.env.foot_contact_eps
            td = (c.phase == 3) & contact & (t_td < 0) & (t_sw >= 0)
            for i in np.flatnonzero(td):
                vv = k.com_vel[i, :2]; u = vv / max(np.linalg.norm(vv), 1e-9)
                along[i] = float((k.foot[i, :2] - k.com[i, :2]) @ u); t_td[i] = clock[0] + 1
            clock[0] += 1
        def done(self):
            return bool(np.all(t_td >= 0) or clock[0] > 400)

    rollout(ctl, [P()], max_steps=300)
    for i in np.flatnonzero((t_td > t_sw) & (t_sw >= 0)):
        rows.append((q0[i].copy(), v0[i].copy(), int(t_td[i] - t_sw[i]), along[i], np.array(acts[i])))
print(len(rows), "takeoffs")

m = load_model()
m.opt.gravity[:] = 0.0
m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
d = mujoco.MjData(m)
sub = int(round(dt / m.opt.timestep))
gear = m.actuator_gear[:, 0].copy()
j_lo, j_hi = m.jnt_range[1:, 0], m.jnt_range[1:, 1]
com_id = m.sensor("com").adr[0]; foot_id = m.sensor("foot_pos").adr[0]; vel_id = m.sensor("comvel").adr[0]
base = np.array([0.0, 0.0, 0.25, 0.0, 0.5, 0.25])  # the flight's touchdown pose (its joint targets)
STRICT = int(os.environ.get("STRICT", "0"))
PIECES = int(os.environ.get("PIECES", "0")); SAMPLES = int(os.environ.get("SAMPLES", "300"))
grid = [(a, b, c) for a in (-0.6, -0.3, 0.0, 0.3, 0.6) for b in (-0.3, 0.0, 0.3, 0.6, 0.9, 1.2) for c in (0.2, 0.5, 0.9)]
kp, kd = 800.0, 40.0
out = []
torso = m.body("torso").id
for q, v, T, al_exp, A in rows:
    d.qpos[:] = q; d.qvel[:] = v; mujoco.mj_forward(m, d)
    R = d.xmat[m.body("torso").id].reshape(3, 3)
    vx = d.sensordata[vel_id:vel_id + 3][:2].copy()
    sp = np.linalg.norm(vx); u = vx / max(sp, 1e-9)
    ux = R[:2, 0] / max(np.linalg.norm(R[:2, 0]), 1e-9)  # the torso's forward axis, horizontal
    if abs(u @ ux) < 0.85:  # not fore-aft in the torso's frame
        continue
    def measure():
        foot = d.sensordata[foot_id:foot_id + 3]; com = d.sensordata[com_id:com_id + 3]
        tl = np.degrees(np.arccos(np.clip(d.xmat[m.body("torso").id].reshape(3, 3)[2, 2], -1, 1)))
        return float((foot[:2] - com[:2]) @ u), float(tl)

    d.qpos[:] = q; d.qvel[:] = v; mujoco.mj_forward(m, d)
    for a_t in A[:T]:  # the expert's own actions replayed: checks the gravity-free, contact-free flight
        d.ctrl[:] = a_t
        mujoco.mj_step(m, d, nstep=sub)
    mujoco.mj_forward(m, d)
    al_rep, tilt_rep = measure()
    best = {5: np.nan, 10: np.nan, 15: np.nan, 25: np.nan, 90: np.nan}
    rs = np.random.default_rng(len(out))
    if PIECES:
        plans = []
        for _ in range(SAMPLES):
            seq = np.tile(base, (PIECES, 1))
            seq[:, 1] = rs.uniform(j_lo[1], j_hi[1], PIECES)
            seq[:, 2] = rs.uniform(j_lo[2], j_hi[2], PIECES)
            seq[:, 4] = rs.uniform(j_lo[4], j_hi[4], PIECES)
            plans.append(seq)
    else:
        plans = [np.clip(np.r_[base[:1], a, b, base[3], c, base[5]], j_lo, j_hi)[None] for a, b, c in grid]
    for seq in plans:
        d.qpos[:] = q; d.qvel[:] = v; mujoco.mj_forward(m, d)
        peak = 0.0
        for t in range(T):
            tgt = seq[min(t * len(seq) // T, len(seq) - 1)]
            tau = kp * (tgt - d.qpos[7:]) - kd * d.qvel[6:]
            d.ctrl[:] = np.clip(tau / gear, -1, 1)
            mujoco.mj_step(m, d, nstep=sub)
            peak = max(peak, np.degrees(np.arccos(np.clip(d.xmat[torso][8], -1, 1))))
        mujoco.mj_forward(m, d)
        al, tilt = measure()
        if STRICT:  # the tilt over the whole flight, and a touchdown knee the landing knows
            tilt = (peak if STRICT == 1 else tilt) if 0.15 <= d.qpos[7 + 4] <= 1.0 else 99.0
        for lim in best:
            if tilt <= lim:
                best[lim] = np.nanmax([best[lim], al])
    h = 0.94  # the CoM's height above the foot at touchdown (mean, this chain)
    out.append((sp, al_exp, al_rep, tilt_rep, sp * np.sqrt(h / GRAVITY), best[5], best[10], best[15], best[25], best[90]))
out = np.array(out)
print(len(out), "fore-aft takeoffs flown on", f"{SAMPLES} random {PIECES}-piece target sequences" if PIECES else f"the grid of {len(grid)}")
print("|v| bin  n   expert (replayed, its tilt)  capture  grid best at tilt <= 5 / 10 / 15 / 25 / any deg [share reaching the tilt]")
for lo, hi in ((0, .4), (.4, .7), (.7, 1.0), (1.0, 9)):
    s = (out[:, 0] >= lo) & (out[:, 0] < hi)
    if s.any():
        r = np.nanmean(out[s], axis=0); share = np.mean(~np.isnan(out[s][:, 5:]), axis=0)
        print(f"{lo:.1f}-{hi:.1f} {s.sum():3d}  {r[1]:+.3f} ({r[2]:+.3f}, {r[3]:4.1f})  {r[4]:.3f}   "
              + " / ".join(f"{x:+.3f} [{f:.2f}]" for x, f in zip(r[5:], share)))
