"""Feature keys of the transition datasets, defined once (LeRobot naming style).

Every frame is one control step (0.01 s) inside a transition window; a window is one episode.
"""

from __future__ import annotations

from pipeline.robot.model import JOINT_NAMES
from pipeline.robot.state import STATE_NAMES

STATE = "observation.state"  # s_t (22)
S_SWITCH = "observation.state_at_switch"  # s_switch (22)
TIME_SINCE_SWITCH = "observation.time_since_switch"  # s (1)
ACTION = "action"  # the action applied, a_final (6)
A_OUT = "action.outgoing"  # outgoing expert's action a^1 (6)
A_IN = "action.incoming"  # incoming (selected) expert's action a^2 (6)
A_DIFF = "action.diff"  # a_diff = a_out - a_in (6)
A_SELECT = "action.select"  # a_select = pi_n(s_t) (6)
TEACHER = "teacher.correction"  # BC label: a ramp of a_diff after the switch (6)
REWARD = "next.reward"  # phase reward of the incoming phase (1)
DONE = "next.done"  # last frame of the window (1)
COMPLETE = "window.complete"  # the window ran its full length without a fall (1)
TRANSITION_ID = "transition.id"  # 0 t31, 1 t12, 2 t23 (1)

_J = list(JOINT_NAMES)
FEATURES: dict[str, dict] = {
    STATE: {"dtype": "float32", "shape": (22,), "names": list(STATE_NAMES)},
    S_SWITCH: {"dtype": "float32", "shape": (22,), "names": list(STATE_NAMES)},
    TIME_SINCE_SWITCH: {"dtype": "float32", "shape": (1,), "names": None},
    ACTION: {"dtype": "float32", "shape": (6,), "names": _J},
    A_OUT: {"dtype": "float32", "shape": (6,), "names": _J},
    A_IN: {"dtype": "float32", "shape": (6,), "names": _J},
    A_DIFF: {"dtype": "float32", "shape": (6,), "names": _J},
    A_SELECT: {"dtype": "float32", "shape": (6,), "names": _J},
    TEACHER: {"dtype": "float32", "shape": (6,), "names": _J},
    REWARD: {"dtype": "float32", "shape": (1,), "names": None},
    DONE: {"dtype": "bool", "shape": (1,), "names": None},
    COMPLETE: {"dtype": "bool", "shape": (1,), "names": None},
    TRANSITION_ID: {"dtype": "int64", "shape": (1,), "names": None},
}
DESCRIPTIONS: dict[str, str] = {
    STATE: "robot state s_t, paper Eq. 2 (pipeline/robot/state.py layout)",
    S_SWITCH: "state at the moment of the switch, s_switch (Eq. 4)",
    TIME_SINCE_SWITCH: "seconds since the switch (0.0 at the first frame, which acts on s_switch)",
    ACTION: "action applied to the robot, a_final in [-1, 1] (hard switching: = a_select)",
    A_OUT: "outgoing expert's action a^1",
    A_IN: "incoming expert's action a^2",
    A_DIFF: "a_diff = a^1 - a^2 (Eq. 4)",
    A_SELECT: "selected expert's action a_select (Eq. 5, 7)",
    TEACHER: "BC teacher correction (1 - k/R) a_diff for k < R steps after the switch, else 0 (short ramp)",
    REWARD: "phase reward of the incoming phase after the step",
    DONE: "last frame of the window",
    COMPLETE: "the window ran its full length without a fall",
    TRANSITION_ID: "0 = t31 (landing -> push-off), 1 = t12 (push-off -> flight), 2 = t23 (flight -> landing)",
}
