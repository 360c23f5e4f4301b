"""Probe (session 59): where the chain fails under a constant hip-pitch / ankle correction over the start window
(nominal, seed 3401 x 100; see 2026-12-25_s59_constant_corrections.py): fail phase, touchdown CoM-foot offset,
takeoff |L_xy|. Usage (repo root): python docs/probes/2026-12-25_s59_constant_fail_phase.py"""
import numpy as np
from pathlib import Path
from pipeline.config import load_params
from pipeline.control.composed import ComposedController
from pipeline.control.rollout import rollout
from pipeline.corrector.search import _start_only
from pipeline.evaluation.matrix import CycleProbe
from pipeline.experts.policy import load_experts
from pipeline.task.disturbance import NOMINAL
params = load_params(Path("params.yaml")); experts = load_experts(Path("models/chain")); n = 100
for j, v in [(2, 0.0), (2, -0.1), (2, -0.2), (5, -0.2)]:
    c = np.zeros(6); c[j] = v
    ctl = ComposedController(experts, params, num_envs=n, seed=3401, disturbance=NOMINAL, corrector=_start_only(np.repeat(c[None], n, 0)))
    p = CycleProbe(ctl, params, cycles=1)
    rollout(ctl, [p], max_steps=600)
    fp = {k: int((p.fail_phase == k).sum()) for k in (1, 2, 3)}
    td = np.asarray(p.touchdown_offset)
    print(f"j{j+1}{v:+.1f} success {p.success.mean():.2f} fail phase {fp} touchdown CoM-foot {np.nanmean(td):.3f} m, takeoff L {np.nanmean(np.asarray(p.takeoff_angmom)):.3f}")
