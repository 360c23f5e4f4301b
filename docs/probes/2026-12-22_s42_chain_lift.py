"""Session 42: how high the chain's own landing lifts the foot after its first contact (hard switching,
one cycle), by outcome; the oracle probe's searched recoveries hop (2026-12-22_s42_oracle.py).

Usage: python docs/probes/2026-12-22_s42_chain_lift.py CONTROLLER_DIR [SCALE] (default 1.0: Table 2)
"""
import importlib.util
import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.control.composed import ComposedController
from pipeline.control.rollout import rollout
from pipeline.evaluation.matrix import CycleProbe
from pipeline.experts.policy import load_experts
from pipeline.task.disturbance import Disturbance

spec = importlib.util.spec_from_file_location("oracle", Path(__file__).with_name("2026-12-22_s42_oracle.py"))
oracle = importlib.util.module_from_spec(spec)
spec.loader.exec_module(oracle)
params = load_params(Path("params.yaml"))
experts = load_experts(Path(sys.argv[1]))
scale = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
for seed in (201, 202, 203):
    ctl = ComposedController(experts, params, num_envs=100, seed=seed,
                             disturbance=Disturbance.table2(scale) if scale else Disturbance())
    p = CycleProbe(ctl, params, cycles=1)
    fl = oracle.FootLift(ctl, params.env.foot_contact_eps)
    rollout(ctl, [p, fl], max_steps=int(round(params.evaluate.max_time / params.env.control_dt)))
    s = p.success
    q = lambda x: np.percentile(x, [50, 90]).round(3).tolist() if x.size else []  # noqa: E731
    print(f"seed {seed} scale {scale}: success {s.mean():.2f}; lift > 0.03 m: successes "
          f"{(fl.lift[s] > 0.03).mean():.2f} (median, p90 {q(fl.lift[s])}), failures "
          f"{(fl.lift[~s] > 0.03).mean() if (~s).any() else float('nan'):.2f} ({q(fl.lift[~s])})")
