"""Probe (session 59): what a *constant* correction over the start's window (start -> takeoff, as the search's
candidates act) does to the nominal jump's drift, apex and success, and to Table 2. The drift (nominal landing
vs start x ~ -0.26 m, target |x| <= 0.05 m) is systematic, not start by start; if one constant correction
moved it without costing success, it would be learnable (a near-constant label), unlike the search's
start-by-start choice. For the nominal jumps it also prints where they fall (landing falls), the touchdown
CoM-foot offset and the takeoff |L_xy|.

Usage (repo root): python docs/probes/2026-12-25_s59_constant_corrections.py OUT.json [SEED]
(default seed 3401: fresh; 100 envs; the released chain models/chain, hard switching elsewhere)
"""

import json
import sys
from pathlib import Path

import numpy as np

from pipeline.config import CYCLE_SECONDS, load_params
from pipeline.control.composed import ComposedController
from pipeline.control.rollout import rollout
from pipeline.corrector.search import _start_only
from pipeline.evaluation.matrix import CycleProbe
from pipeline.experts.policy import load_experts
from pipeline.task.disturbance import NOMINAL, Disturbance

out = Path(sys.argv[1])
seed = int(sys.argv[2]) if len(sys.argv) > 2 else 3401
params = load_params(Path("params.yaml"))
experts = load_experts(Path("models/chain"))
n = 100
mc = params.corrector.net.max_correction


def run(c: np.ndarray, disturbance, cycles: int) -> dict:
    ctl = ComposedController(experts, params, num_envs=n, seed=seed, disturbance=disturbance,
                             corrector=_start_only(np.repeat(c[None], n, 0)))  # fmt: skip
    probe = CycleProbe(ctl, params, cycles=cycles)
    rollout(ctl, [probe], max_steps=int(round(cycles * 6.0 / params.env.control_dt)))
    ok = ~np.isnan(probe.land_xy[:, 0])
    d = probe.land_xy[ok] - probe.start_xy[ok]
    return {"success": float(probe.success.mean()), "x": float(d[:, 0].mean()), "y": float(d[:, 1].mean()),
            "apex": float(np.nanmean(probe.apex[:, 0])), "won": probe.success.copy(),
            "landing_falls": int((probe.fail_phase == 3).sum()),
            "touchdown_offset": float(np.nanmean(np.asarray(probe.touchdown_offset))),
            "takeoff_angmom": float(np.nanmean(np.asarray(probe.takeoff_angmom)))}  # fmt: skip


cands: dict[str, np.ndarray] = {"zero": np.zeros(6)}
for j in range(6):
    for v in (-0.2, -0.1, 0.1, 0.2):
        c = np.zeros(6)
        c[j] = v
        cands[f"j{j + 1}{v:+.1f}"] = c
rows = {}
base = {}
for name, c in cands.items():
    nom = run(c, NOMINAL, 1)
    t2 = run(c, Disturbance.table2(1.0), 1)
    if name == "zero":
        base = {"nom": nom["won"], "t2": t2["won"]}
    dt2 = t2["won"].astype(float) - base["t2"]
    rows[name] = {"a_trans": (c * 1.0).tolist(), "nominal": nom["success"], "drift_x": nom["x"],
                  "drift_y": nom["y"], "apex": nom["apex"], "landing_falls": nom["landing_falls"],
                  "touchdown_offset": nom["touchdown_offset"], "takeoff_angmom": nom["takeoff_angmom"],
                  "table2": t2["success"],
                  "table2_vs_zero": float(dt2.mean()), "table2_vs_zero_se": float(dt2.std(ddof=1) / np.sqrt(n))}
    r = rows[name]
    print(f"{name:8s} nominal {r['nominal']:.2f} drift x {r['drift_x']:+.3f} y {r['drift_y']:+.3f} apex "
          f"{r['apex']:.3f} (landing falls {r['landing_falls']}, touchdown CoM-foot {r['touchdown_offset']:.3f} m, "
          f"takeoff |L| {r['takeoff_angmom']:.3f})  Table 2 {r['table2']:.2f} ({r['table2_vs_zero']:+.2f} ± {r['table2_vs_zero_se']:.2f})",
          flush=True)  # fmt: skip
out.write_text(json.dumps({"seed": seed, "episodes": n, "max_correction": mc, "rows": rows}, indent=2))
