"""Session 55: where a chain's later jumps fall, cycle by cycle (a diagnostic).

Usage: python docs/probes/2026-12-24_s55_cycles.py [CONTROLLER ...]
(default: models/release models/chain). Hard switching, nominal starts, seeds 1301 / 1302 x 100, five
cycles. Per cycle k, over the envs that took off in it: the knee at the push-off's start (q5, the 3 -> 1
hand-over for k >= 2), the CoM's and the base's horizontal velocity at takeoff (1 -> 2), the foot's first
touchdown against its takeoff point, and the share of those envs that survive the cycle's landing.
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.control.composed import ComposedController
from pipeline.experts.policy import load_experts
from pipeline.robot.state import KNEE

SEEDS = (1301, 1302)
CYCLES = 5


def probe(controller: Path, params, seed: int, n: int = 100) -> dict[str, np.ndarray]:
    ctl = ComposedController(load_experts(controller), params, num_envs=n, seed=seed)
    nan = lambda: np.full((n, CYCLES), np.nan)  # noqa: E731
    knee0, vcom, vbase, td_dx, surv = nan(), nan(), nan(), nan(), nan()
    to_foot = np.full((n, CYCLES, 2), np.nan)
    cyc = np.zeros(n, int)  # cycles begun (0-based index of the current one)
    alive = np.ones(n, bool)
    knee0[:, 0] = ctl.sim.state()[:, KNEE]
    touched = np.zeros(n, bool)
    steps = int(round(CYCLES * params.evaluate.max_time / params.env.control_dt))
    for _ in range(steps):
        rec = ctl.step()
        kin = ctl.sim.kinematics()
        died = alive & (rec.fall | rec.blowup)
        ok = cyc < CYCLES
        idx = np.minimum(cyc, CYCLES - 1)
        surv[died & ok, idx[died & ok]] = 0.0
        alive &= ~died
        r = np.arange(n)
        tk = alive & ok & (rec.switched == 1)  # t12: takeoff
        vcom[r[tk], idx[tk]] = kin.com_vel[tk, 0] if kin.com_vel is not None else np.nan
        vbase[r[tk], idx[tk]] = rec.next_state[tk, 1]
        to_foot[r[tk], idx[tk]] = rec.foot[tk, :2]
        touched[tk] = False
        contact = ctl.sim.foot_min_z() < 0.01
        td = alive & ok & (ctl.phase == 3) & contact & ~touched & ~np.isnan(to_foot[r, idx, 0])
        td_dx[r[td], idx[td]] = rec.foot[td, 0] - to_foot[r[td], idx[td], 0]
        touched |= td
        nx = alive & ok & (rec.switched == 0)  # t31: settled, the next cycle begins
        surv[r[nx], idx[nx]] = 1.0
        cyc[nx] += 1
        nk = nx & (cyc < CYCLES)
        knee0[r[nk], cyc[nk]] = rec.next_state[nk, KNEE]
    return {
        "knee0": knee0,
        "takeoff_com_vx": vcom,
        "takeoff_base_vx": vbase,
        "touchdown_dx": td_dx,
        "survived": surv,
    }


def main(controllers: list[Path]) -> None:
    warnings.simplefilter("ignore", RuntimeWarning)  # nanmean of a cycle no env reached
    params = load_params(Path("params.yaml"))
    for c in controllers:
        parts = [probe(c, params, s) for s in SEEDS]
        res = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
        print(c)
        for k, v in res.items():
            cols = " ".join(f"{np.nanmean(v[:, i]):+.3f} ({np.nanstd(v[:, i]):.3f})" for i in range(CYCLES))
            print(f"  {k:16s} {cols}")
        began = (~np.isnan(res["takeoff_com_vx"])).sum(0)
        print("  began           " + " ".join(f"{b:15d}" for b in began))


if __name__ == "__main__":
    args = [Path(a) for a in sys.argv[1:]] or [Path("models/release"), Path("models/chain")]
    main(args)
