"""The transition manager (paper Eq. 6): a pure, vectorised (phase, state) -> phase function.

The paper's literal Eq. 6 reads ``n = 1 if h < P_h,1 and n = 3``, ``n = 2 if h < P_h,2 and n = 1``,
``n = 3 if h < P_h,3 and n = 2``, with P_h the target height of each phase. Read literally it is
ambiguous: at the start of push-off the top is already below the flight target, so 1 -> 2 would fire
at once, and "below" cannot detect a takeoff, which is a rise. We keep its intent (switch on the
current phase and the robot's height) with these guards, thresholds in ``params.yaml: transitions``:

* **1 -> 2 (takeoff)**: the lowest foot corner is above ``takeoff_foot_clearance`` while the base
  moves up (vz > ``takeoff_min_vz``);
* **2 -> 3 (landing preparation)**: descending (vz < 0) with the top below ``landing_prep_height``;
* **3 -> 1 (ready to push again)**: at least ``settle_min_time`` after the 2 -> 3 switch, |v| below
  ``settle_speed`` and the top no higher than ``settle_max_height`` (crouched), so jumps repeat;
  with ``settle_min_knee`` (extension) the knee also bent at least that much.

Each switch opens a transition window (0.2 s after 3 -> 1, 0.5 s after 1 -> 2, 1.0 s after 2 -> 3).
With ``start_window`` a cycle's start counts as a 3 -> 1 switch (the robot starts crouched, where a
landing ends), so the first push-off has its t31 window too; no expert hands over there, so its
a_diff is 0 (the outgoing action is the incoming one) and the teacher adds nothing.
"""

from __future__ import annotations

import numpy as np

from pipeline.config import TransitionConfig
from pipeline.robot import state as S

#: transition id index of a switch *into* phase n (index n - 1): 1 <- t31, 2 <- t12, 3 <- t23
INTO = np.array([0, 1, 2])


def takeoff(foot_clearance: np.ndarray, state: np.ndarray, cfg: TransitionConfig) -> np.ndarray:
    """The 1 -> 2 guard, (N,) bool: the lowest foot corner (``foot_clearance``, (N,) m) above
    ``takeoff_foot_clearance`` while the base moves up. Also where a push-off episode ends."""
    return (foot_clearance > cfg.takeoff_foot_clearance) & (state[:, 3] > cfg.takeoff_min_vz)


def landing_prep(state: np.ndarray, cfg: TransitionConfig) -> np.ndarray:
    """The 2 -> 3 guard, (N,) bool: descending with the top below ``landing_prep_height``. Also
    where the landing's start bank takes the flight's states."""
    return (state[:, 3] < 0.0) & (state[:, S.H] < cfg.landing_prep_height)


def next_phase(
    phase: np.ndarray,
    state: np.ndarray,
    foot_clearance: np.ndarray,
    time_in_phase: np.ndarray,
    cfg: TransitionConfig,
) -> np.ndarray:
    """The phase each env should be in now. Pure and vectorised.

    Args:
        phase: (N,) current phase, 1 push-off, 2 flight, 3 landing.
        state: (N, 22) state (:mod:`pipeline.robot.state` layout).
        foot_clearance: (N,) height of the lowest foot corner above the floor, m.
        time_in_phase: (N,) seconds since the last switch.
        cfg: thresholds.

    Returns:
        (N,) next phase (equal to ``phase`` where no guard fires).
    """
    h = state[:, S.H]
    speed = np.linalg.norm(state[:, S.LIN_VEL], axis=1)
    up = (phase == 1) & takeoff(foot_clearance, state, cfg)
    prep = (phase == 2) & landing_prep(state, cfg)
    settled = (
        (phase == 3)
        & (time_in_phase >= cfg.settle_min_time)
        & (speed < cfg.settle_speed)
        & (h <= cfg.settle_max_height)
    )
    if cfg.settle_min_knee is not None:
        settled &= state[:, S.KNEE] >= cfg.settle_min_knee
    out = phase.copy()
    out[up] = 2
    out[prep] = 3
    out[settled] = 1
    return out


def transition_id(old: np.ndarray, new: np.ndarray) -> np.ndarray:
    """Index into :data:`pipeline.config.TRANSITIONS` of each switch old -> new, -1 where no switch: (N,)."""
    return np.where(old != new, INTO[np.clip(new, 1, 3) - 1], -1)
