"""The corrector's inputs (paper Fig. 4, Eq. 4-5), defined once.

Inputs, one row per env inside a transition window (defined once, :func:`corrector_obs`)::

    o_trans = [a_diff (6), s_switch (22)]            -> the transition encoder
    o_robot = [a_select (6), s_t (22)] (+ extras 5)  -> the robot-state encoder
    extras  = [k / K, one-hot transition (3), in-window flag]   (extension, ``net.extra_inputs``)

with k the 0-based step inside the window and K its length.
"""

from __future__ import annotations

import numpy as np

from pipeline.control.composed import CorrectorInput
from pipeline.robot import state as S

TRANS_DIM = 6 + S.STATE_DIM  # o_trans (28)


ROBOT_DIM = 6 + S.STATE_DIM  # o_robot (28)


EXTRA_DIM = 5


def obs_dim(extra_inputs: bool) -> int:
    return TRANS_DIM + ROBOT_DIM + (EXTRA_DIM if extra_inputs else 0)


def corrector_obs(
    a_diff: np.ndarray,
    s_switch: np.ndarray,
    a_select: np.ndarray,
    state: np.ndarray,
    transition: np.ndarray,
    win_step: np.ndarray,
    window_steps: np.ndarray,
    *,
    extra_inputs: bool,
    heading_frame: bool = False,
    in_window: np.ndarray | None = None,
) -> np.ndarray:
    """The corrector's input rows, (m, 56) or (m, 61) float32 (layout in the module docstring).
    ``heading_frame``: s_switch and s_t each through :func:`pipeline.robot.state.heading_frame`
    (``corrector.net.heading_frame``). ``in_window`` (m,) bool, default all True: rows outside a
    window have a_diff, s_switch and the extras zeroed (the RL env's steps between windows, where
    the correction is not applied)."""
    m = len(state)
    if heading_frame:
        s_switch, state = S.heading_frame(s_switch), S.heading_frame(state)
    cols = [a_diff, s_switch, a_select, state]
    if extra_inputs:
        ext = np.zeros((m, EXTRA_DIM))
        t = np.asarray(transition, np.int64)
        ext[:, 0] = np.asarray(win_step, float) / np.maximum(np.asarray(window_steps, float), 1.0)
        ext[np.arange(m), 1 + np.clip(t, 0, 2)] = 1.0
        ext[:, 4] = 1.0
        cols.append(ext)
    x = np.concatenate([np.asarray(c, np.float64).reshape(m, -1) for c in cols], axis=1)
    if in_window is not None:
        out = ~np.asarray(in_window, bool)
        x[out, :TRANS_DIM] = 0.0
        x[out, TRANS_DIM + ROBOT_DIM :] = 0.0
    return x.astype(np.float32)


def obs_from_input(inp: CorrectorInput, extra_inputs: bool, *, heading_frame: bool = False) -> np.ndarray:
    return corrector_obs(
        inp.a_diff,
        inp.s_switch,
        inp.a_select,
        inp.state,
        inp.transition,
        inp.win_step,
        inp.window_steps,
        extra_inputs=extra_inputs,
        heading_frame=heading_frame,
    )
