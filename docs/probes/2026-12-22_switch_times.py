"""Probe (session 39): are the flipped outcomes of 2026-12-22_start_sensitivity.py the guards'? Hard
switching, the same Table 2 draws x 1 and x (1 + eps); per env the control step of each of its first
three switches (t12 takeoff, t23 landing, t31 the next push-off) and the cycle's outcome. Among the
starts whose outcome flipped, the share whose takeoff or touchdown switch comes at another control step, against the
share among the others.

Usage (repo root): python docs/probes/2026-12-22_switch_times.py [EPS] [SEED ...]
"""
import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.control.composed import ComposedController
from pipeline.control.rollout import rollout
from pipeline.corrector.search import CandidateProbe
from pipeline.experts.policy import load_experts
from pipeline.task.disturbance import Disturbance

params = load_params(Path("params.yaml"))
experts = load_experts(Path("models/chain"))
eps = float(sys.argv[1]) if len(sys.argv) > 1 else 1e-4
seeds = [int(s) for s in sys.argv[2:]] or [70000, 70001, 70002]


class Switches:
    def __init__(self, n):
        self.steps = np.full((n, 3), -1)
        self.count = np.zeros(n, int)
        self.t = 0

    def update(self, ctl, r):
        for i in np.flatnonzero(r.switched >= 0):
            if self.count[i] < 3:
                self.steps[i, self.count[i]] = self.t
            self.count[i] += 1
        self.t += 1

    def done(self):
        return np.zeros(len(self.count), bool)


def run(s, scale):
    ctl = ComposedController(experts, params, num_envs=100, seed=s, disturbance=Disturbance.table2(scale))
    p = CandidateProbe(100, params.env.foot_contact_eps, until_cycle=True)
    sw = Switches(100)
    rollout(ctl, [p, sw], max_steps=params.corrector.search.max_steps)
    return p, sw.steps


flip_diff, same_diff, n_flip = [], [], 0
for s in seeds:
    (a, sa), (b, sb) = run(s, 1.0), run(s, 1.0 + eps)
    flipped = a.success != b.success
    d2 = sa[:, :2] != sb[:, :2]  # takeoff and touchdown: both before the landing decides
    differ = d2.any(1)
    first = np.where(differ, np.argmax(d2, axis=1), -1)
    n_flip += flipped.sum()
    flip_diff += list(differ[flipped])
    same_diff += list(differ[~flipped])
    print(f"seed {s}: flipped {flipped.sum()}, of those switch steps differ {differ[flipped].sum()} "
          f"(first differing switch {np.bincount(first[flipped & differ], minlength=2).tolist()} = takeoff/touchdown); "
          f"not flipped: differ {differ[~flipped].sum()} of {(~flipped).sum()}; "
          f"step shift where they differ {np.abs(sa - sb)[:, :2][differ].max(1).tolist()[:12]}", flush=True)
print(f"eps {eps:g}: flipped {n_flip}: switch steps differ {np.mean(flip_diff):.2f}; "
      f"not flipped: {np.mean(same_diff):.2f}")
