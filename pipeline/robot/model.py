"""The one-legged robot: its MJCF, names, dimensions and torque limits, defined once.

Joint numbering follows the paper's findings (Fig. 10): joint 3 is the hip pitch, joint 5 the knee.
"""

from __future__ import annotations

from functools import lru_cache
from importlib import resources
from pathlib import Path

import mujoco
import numpy as np

JOINT_NAMES: tuple[str, ...] = (
    "j1_waist_roll",
    "j2_waist_pitch",
    "j3_hip_pitch",
    "j4_hip_roll",
    "j5_knee",
    "j6_ankle_pitch",
)
ACTUATOR_NAMES: tuple[str, ...] = tuple("m" + n[1:] for n in JOINT_NAMES)
NUM_JOINTS = 6
#: Offset of the ``top`` site in the torso (free-joint) frame, m. The state's ``h`` is its height.
TOP_OFFSET = np.array([0.0, 0.0, 0.7])
#: Height of the top when standing fully extended on flat ground, m.
STANDING_TOP_HEIGHT = 1.79
GRAVITY = 9.81


def model_path() -> Path:
    """Path of the packaged MJCF file."""
    return Path(str(resources.files("pipeline") / "assets" / "onelegjump.xml"))


@lru_cache(maxsize=1)
def _cached_model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(model_path()))


def load_model() -> mujoco.MjModel:
    """A fresh copy of the robot's MjModel (the cache keeps XML parsing to once per process)."""
    import copy

    return copy.copy(_cached_model())


def torque_limits(model: mujoco.MjModel | None = None) -> np.ndarray:
    """Per-joint torque limits, N m, shape (6,): the motor gears (ctrl range is [-1, 1])."""
    m = model or _cached_model()
    return m.actuator_gear[:, 0].copy()


def squat_pose(phi: np.ndarray | float) -> np.ndarray:
    """Joint angles of an upright squat of depth ``phi`` (rad): (..., 6) = (0, 0, phi, 0, 2phi, phi).

    The shank tilts forward by phi, the thigh back by phi, so the hip stays over the ankle and the
    torso stays vertical.
    """
    phi = np.asarray(phi, dtype=np.float64)
    z = np.zeros_like(phi)
    return np.stack([z, z, phi, z, 2 * phi, phi], axis=-1)
