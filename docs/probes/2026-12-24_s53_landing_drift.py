"""Session 53: where the nominal jump's 0.23 m backward landing drift comes from (a diagnostic).

Usage: python docs/probes/2026-12-24_s53_landing_drift.py [CONTROLLER ...]
(default: models/release models/release/nominal). Hard switching, nominal starts, seeds 1301 / 1302
x 100, one cycle. Per env, the foot's first touchdown against its takeoff point is split into
  (CoM at touchdown - CoM at takeoff)      the CoM's flight, ~ v_xy(takeoff) x flight time
+ (foot - CoM at touchdown)                where the flight put the foot under the CoM
- (foot - CoM at takeoff)                  how the push-off left the foot behind / ahead of the CoM
with the takeoff CoM velocity and the flight time; mean (std) of each, x and y, over envs that landed.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.control.composed import ComposedController
from pipeline.experts.policy import load_experts

SEEDS = (1301, 1302)


def probe(controller: Path, params, seed: int, n: int = 100, steps: int = 400) -> dict[str, np.ndarray]:
    ctl = ComposedController(load_experts(controller), params, num_envs=n, seed=seed)
    nan2 = lambda: np.full((n, 2), np.nan)  # noqa: E731
    to_com, to_foot, td_com, td_foot, to_v, to_vb = nan2(), nan2(), nan2(), nan2(), nan2(), nan2()
    to_t, td_t = np.full(n, np.nan), np.full(n, np.nan)
    alive = np.ones(n, bool)
    dt = params.env.control_dt
    for k in range(steps):
        rec = ctl.step()
        kin = ctl.sim.kinematics()
        alive &= ~(rec.fall | rec.blowup)
        tk = alive & (rec.switched == 1) & np.isnan(to_t)
        to_com[tk], to_foot[tk], to_t[tk] = kin.com[tk, :2], rec.foot[tk, :2], k * dt
        to_v[tk] = kin.com_vel[tk, :2] if kin.com_vel is not None else np.nan
        to_vb[tk] = rec.next_state[tk, 1:3]  # the base's (what r_v scores)
        contact = ctl.sim.foot_min_z() < 0.01
        land = alive & ~np.isnan(to_t) & (ctl.phase == 3) & contact & np.isnan(td_t)
        td_com[land], td_foot[land], td_t[land] = kin.com[land, :2], rec.foot[land, :2], k * dt
    ok = ~np.isnan(td_t)
    return {
        "landing_vs_takeoff": (td_foot - to_foot)[ok],
        "com_flight": (td_com - to_com)[ok],
        "foot_vs_com_touchdown": (td_foot - td_com)[ok],
        "foot_vs_com_takeoff": (to_foot - to_com)[ok],
        "takeoff_com_vel": to_v[ok],
        "takeoff_base_vel": to_vb[ok],
        "flight_time": (td_t - to_t)[ok, None],
    }


def main(controllers: list[Path]) -> None:
    params = load_params(Path("params.yaml"))
    for c in controllers:
        parts = [probe(c, params, s) for s in SEEDS]
        res = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
        print(f"{c} ({len(res['flight_time'])} landed of {100 * len(SEEDS)})")
        for k, v in res.items():
            cols = " ".join(f"{v[:, i].mean():+.3f} ({v[:, i].std():.3f})" for i in range(v.shape[1]))
            print(f"  {k:22s} {cols}")


if __name__ == "__main__":
    args = [Path(a) for a in sys.argv[1:]] or [Path("models/release"), Path("models/release/nominal")]
    main(args)
