"""Evaluate the composed controller through one full jump cycle (``jump evaluate``).

Each of N envs starts at a push-off start state (the same for every variant with the same seed;
with ``--disturb table2`` the paper's Table 2 errors are added) and runs 1 -> 2 -> 3 -> 1.
**Success** = no fall (top below the fall height, tilt above the fall angle, knee on the floor, or a
simulation blow-up) from the start until the t31 window after the 3 -> 1 switch has run its full
0.2 s; an env that has not got there within ``max_time`` s counts as a failure too.

Figures per cell (variant x disturbance): success rate; apex of the top (highest top height of the
cycle, m); landing point of the foot (first floor contact after the 2 -> 3 switch) against the
takeoff point (foot at the 1 -> 2 switch), x and y mean/std over the envs that landed; and, per
transition, the largest action jump across the switch, ||a_t - a_t-1|| with a_t the first action
after the switch.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from pipeline import state as S
from pipeline.composed import ComposedController
from pipeline.config import Params
from pipeline.errors import JumpError
from pipeline.harvest import load_experts
from pipeline.transitions import TRANSITIONS

VARIANTS = ("hard",)
DISTURBANCES = ("none", "table2")


def _stat(x: np.ndarray) -> tuple[float, float]:
    return (float(x.mean()), float(x.std())) if x.size else (float("nan"), float("nan"))


def evaluate(
    controller_dir: Path,
    params: Params,
    *,
    variant: str = "hard",
    disturb: str = "none",
    episodes: int = 100,
    seed: int = 0,
    max_time: float = 6.0,
    record: bool = False,
) -> dict[str, Any]:
    if variant not in VARIANTS:
        raise JumpError(f"unknown variant {variant!r}; expected one of {', '.join(VARIANTS)}")
    if disturb not in DISTURBANCES:
        raise JumpError(f"unknown disturbance {disturb!r}; expected one of {', '.join(DISTURBANCES)}")
    if episodes <= 0:
        raise JumpError(f"--episodes must be > 0, got {episodes}")
    experts = load_experts(controller_dir)
    ctl = ComposedController(experts, params, num_envs=episodes, seed=seed, disturb=disturb)
    n = episodes
    eps = params.env.foot_contact_eps
    done = np.zeros(n, bool)  # finished (success or failure)
    success = np.zeros(n, bool)
    apex = ctl.state[:, S.H].copy()
    takeoff_xy = np.full((n, 2), np.nan)
    land_xy = np.full((n, 2), np.nan)
    jump_max = np.zeros((n, 3))
    prev_a = np.zeros((n, 6))
    traj: dict[str, list] = {"top": [], "phase": [], "a_final": [], "h": []}
    for _ in range(int(round(max_time / params.env.control_dt))):
        r = ctl.step()
        live = ~done
        first = r.win_open & (r.win_step == 0) & live[:, None]  # first action after each switch
        if first.any():
            jmp = np.linalg.norm(r.a_final - prev_a, axis=1)
            for t in range(3):
                m = first[:, t]
                jump_max[m, t] = np.maximum(jump_max[m, t], jmp[m])
        prev_a = r.a_final
        apex[live] = np.maximum(apex[live], r.next_state[live, S.H])
        takeoff_xy[(r.switched == 1) & live] = r.foot[(r.switched == 1) & live, :2]
        contact = ctl.sim.foot_min_z() < eps
        new_land = live & (ctl.phase == 3) & np.isnan(land_xy[:, 0]) & contact
        land_xy[new_land] = r.foot[new_land, :2]
        failed = live & (r.fall | r.blowup)
        ok = live & r.win_open[:, 0] & (r.win_step[:, 0] + 1 == ctl.window_steps[0]) & ~failed
        success |= ok
        done |= failed | ok
        if record:
            traj["top"].append(r.top.copy())
            traj["phase"].append(r.phase.copy())
            traj["a_final"].append(r.a_final.copy())
            traj["h"].append(r.next_state[:, S.H].copy())
        if done.all():
            break
    landed = ~np.isnan(land_xy[:, 0]) & ~np.isnan(takeoff_xy[:, 0])
    dxy = land_xy[landed] - takeoff_xy[landed]
    x_mean, x_std = _stat(dxy[:, 0])
    y_mean, y_std = _stat(dxy[:, 1])
    a_mean, a_std = _stat(apex)
    out: dict[str, Any] = {
        "variant": variant,
        "disturb": disturb,
        "episodes": n,
        "seed": seed,
        "success_rate": float(success.mean()),
        "apex_target_m": params.phase("pushoff").targets.top_height,
        "apex_m_mean": a_mean,
        "apex_m_std": a_std,
        "landed": int(landed.sum()),
        "landing_x_m_mean": x_mean,
        "landing_x_m_std": x_std,
        "landing_y_m_mean": y_mean,
        "landing_y_m_std": y_std,
        "switch_action_jump_max": {t: float(jump_max[:, i].max()) for i, t in enumerate(TRANSITIONS)},
        "switch_action_jump_mean": {
            t: float(jump_max[:, i][jump_max[:, i] > 0].mean()) if (jump_max[:, i] > 0).any() else 0.0
            for i, t in enumerate(TRANSITIONS)
        },
    }
    if record:
        out["trajectory"] = {k: np.stack(v) for k, v in traj.items()}
    return out
