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
  ``settle_speed`` and the top no higher than ``settle_max_height`` (crouched), so jumps repeat.

Each switch opens a transition window (0.2 s after 3 -> 1, 0.5 s after 1 -> 2, 1.0 s after 2 -> 3).
With ``start_window`` a cycle's start counts as a 3 -> 1 switch (the robot starts crouched, where a
landing ends), so the first push-off has its t31 window too; no expert hands over there, so its
a_diff is 0 (the outgoing action is the incoming one) and the teacher adds nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline import state as S

#: transition ids, in the order used for arrays and dataset names
TRANSITIONS: tuple[str, ...] = ("t31", "t12", "t23")
#: (from phase, to phase) of each transition id
TRANSITION_PHASES: dict[str, tuple[int, int]] = {"t31": (3, 1), "t12": (1, 2), "t23": (2, 3)}
#: transition id index of a switch *into* phase n (index n - 1): 1 <- t31, 2 <- t12, 3 <- t23
INTO = np.array([0, 1, 2])


@dataclass(frozen=True)
class TransitionConfig:
    takeoff_foot_clearance: float
    takeoff_min_vz: float
    landing_prep_height: float
    settle_speed: float
    settle_min_time: float
    settle_max_height: float
    windows: dict[str, float]
    #: the cycle starts with a 3 -> 1 switch: the robot starts where a landing ends (crouched on its
    #: foot), so the first push-off opens the t31 window like every later one (s_switch = the start)
    start_window: bool = False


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
        state: (N, 22) state (:mod:`pipeline.state` layout).
        foot_clearance: (N,) height of the lowest foot corner above the floor, m.
        time_in_phase: (N,) seconds since the last switch.
        cfg: thresholds.

    Returns:
        (N,) next phase (equal to ``phase`` where no guard fires).
    """
    h, vz = state[:, S.H], state[:, 3]
    speed = np.linalg.norm(state[:, S.LIN_VEL], axis=1)
    takeoff = (phase == 1) & (foot_clearance > cfg.takeoff_foot_clearance) & (vz > cfg.takeoff_min_vz)
    prep = (phase == 2) & (vz < 0.0) & (h < cfg.landing_prep_height)
    settled = (
        (phase == 3)
        & (time_in_phase >= cfg.settle_min_time)
        & (speed < cfg.settle_speed)
        & (h <= cfg.settle_max_height)
    )
    out = phase.copy()
    out[takeoff] = 2
    out[prep] = 3
    out[settled] = 1
    return out


def transition_id(old: np.ndarray, new: np.ndarray) -> np.ndarray:
    """Index into :data:`TRANSITIONS` of each switch old -> new, -1 where no switch: (N,)."""
    return np.where(old != new, INTO[np.clip(new, 1, 3) - 1], -1)
