"""Settle first, then jump: the cycle starts in the landing phase (the landing expert balances the
disturbed crouch) and the push-off takes over at the manager's own 3 -> 1 settle guard; that first
hand-over is not a completed cycle. Hard switching, one or more cycles, the matrix's success rule.
Prints success and the drift figures of 2026-12-22_s44_drift.py.
usage: settle_first.py CONTROLLER SEED SCALE [CYCLES] [--plain]  (--plain: the usual start, as a check)"""
import sys
from pathlib import Path
import numpy as np
from pipeline.config import load_params
from pipeline.control.composed import ComposedController
from pipeline.control.rollout import rollout
from pipeline.evaluation.matrix import CycleProbe
from pipeline.experts.policy import load_experts
from pipeline.task.disturbance import Disturbance

args = [a for a in sys.argv[1:] if not a.startswith("--")]
plain = "--plain" in sys.argv
ctrl, seed, scale = args[0], int(args[1]), float(args[2])
cycles = int(args[3]) if len(args) > 3 else 1
params = load_params("params.yaml")


class SettleFirst(ComposedController):
    def _clear(self, ids):
        super()._clear(ids)
        if plain:
            return
        self.phase[ids] = 3
        self.win_step[ids] = -1  # no start window: the landing expert holds the start
        self.pre = getattr(self, "pre", np.zeros(self.n, bool))
        self.pre[ids] = True

    def apply(self, obs, a_trans):
        rec = super().apply(obs, a_trans)
        if not plain:
            first = self.pre & (rec.switched == 0)
            self.settled[first] = False  # the start's settle: the cycle begins here
            self.landed[first] = False
            self.pre[first] = False
            rec.switched[first] = -2  # not a cycle's hand-over for the probe's counters
        return rec


dist = Disturbance.table2(scale) if scale > 0 else Disturbance()
ctl = SettleFirst(load_experts(Path(ctrl)), params, num_envs=100, seed=seed, disturbance=dist)
probe = CycleProbe(ctl, params, cycles=cycles)
n = 100
t_push = np.full(n, np.nan)
tk_v = np.full((n, 2), np.nan)
step = [0]


class P:
    def update(self, c, r):
        live = ~probe.finished
        k = c.sim.kinematics()
        if not plain:
            st = live & (r.switched == -2)
            t_push[st] = step[0] * params.env.control_dt
        for i in np.flatnonzero(live & (r.switched == 1) & np.isnan(tk_v[:, 0])):
            tk_v[i] = k.com_vel[i, :2]
        step[0] += 1

    def done(self):
        return None


rollout(ctl, [P(), probe], max_steps=int(round(cycles * 6.0 / params.env.control_dt)))
sp = np.linalg.norm(tk_v, axis=1)
sp = sp[~np.isnan(sp)]
fails = np.bincount(probe.fail_phase[~probe.success], minlength=4)
print(f"{ctrl} seed {seed} scale {scale} cycles {cycles} {'plain' if plain else 'settle-first'}: success {probe.success.mean():.2f}"
      f"  falls by phase {fails[1:].tolist()}  never finished {(~probe.finished).sum()}")
if not plain:
    w = t_push[~np.isnan(t_push)]
    print(f"  push-off began after {w.mean():.2f} s (p90 {np.percentile(w, 90):.2f}); {np.isnan(t_push).sum()} never settled")
print(f"  takeoff |v_xy| mean {sp.mean():.3f} p90 {np.percentile(sp, 90):.3f}; apex {np.nanmean(probe.apex[:, 0]):.3f}")
