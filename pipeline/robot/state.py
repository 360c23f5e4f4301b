"""The 22-d robot state of paper Eq. 2, built by one function that every consumer uses.

Layout (index: name)::

    0  h              top height (the ``top`` site), m
    1-3  vx vy vz     base linear velocity, world frame, m/s
    4-6  roll pitch yaw   base Euler angles (ZYX: yaw, then pitch, then roll), rad
    7-9  roll_rate pitch_rate yaw_rate   base angular velocity in the base frame (gyro), rad/s
    10-15 q1..q6      joint angles, rad
    16-21 dq1..dq6    joint velocities, rad/s

The "rates" are the base-frame angular velocity an IMU gyro measures (MuJoCo's free-joint qvel[3:6]);
they equal the Euler rates when roll and pitch are zero.
"""

from __future__ import annotations

import numpy as np

from pipeline.robot.model import TOP_OFFSET

STATE_NAMES: tuple[str, ...] = (
    "h",
    "vx",
    "vy",
    "vz",
    "roll",
    "pitch",
    "yaw",
    "roll_rate",
    "pitch_rate",
    "yaw_rate",
    *(f"q{i}" for i in range(1, 7)),
    *(f"dq{i}" for i in range(1, 7)),
)
STATE_DIM = 22
H = 0
LIN_VEL = slice(1, 4)
RPY = slice(4, 7)
ROLL, PITCH, YAW = 4, 5, 6
ANG_VEL = slice(7, 10)
JOINT_POS = slice(10, 16)
JOINT_VEL = slice(16, 22)
KNEE = 14  # q5, the knee (flexion +)
assert len(STATE_NAMES) == STATE_DIM


def quat_to_rpy(quat: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw (ZYX convention) of unit quaternions (w, x, y, z): (N, 4) -> (N, 3)."""
    w, x, y, z = (quat[..., i] for i in range(4))
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.stack([roll, pitch, yaw], axis=-1)


def rpy_to_quat(rpy: np.ndarray) -> np.ndarray:
    """Inverse of :func:`quat_to_rpy`: (N, 3) -> (N, 4) unit quaternions (w, x, y, z)."""
    r, p, y = (rpy[..., i] / 2 for i in range(3))
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.stack(
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ],
        axis=-1,
    )


def top_height(qpos: np.ndarray) -> np.ndarray:
    """Height of the top site from the free joint: (N, nq) -> (N,). Exact, no kinematics call."""
    pos, quat = qpos[:, 0:3], qpos[:, 3:7]
    w, x, y, z = (quat[:, i] for i in range(4))
    # third row of the rotation matrix, times the site offset
    r20 = 2 * (x * z - w * y)
    r21 = 2 * (y * z + w * x)
    r22 = 1 - 2 * (x * x + y * y)
    return pos[:, 2] + r20 * TOP_OFFSET[0] + r21 * TOP_OFFSET[1] + r22 * TOP_OFFSET[2]


def build_state(qpos: np.ndarray, qvel: np.ndarray) -> np.ndarray:
    """The paper's state s_t from MuJoCo's qpos (N, 13) and qvel (N, 12): returns (N, 22) float64."""
    qpos = np.atleast_2d(qpos)
    qvel = np.atleast_2d(qvel)
    out = np.empty((qpos.shape[0], STATE_DIM), dtype=np.float64)
    out[:, H] = top_height(qpos)
    out[:, LIN_VEL] = qvel[:, 0:3]
    out[:, RPY] = quat_to_rpy(qpos[:, 3:7])
    out[:, ANG_VEL] = qvel[:, 3:6]
    out[:, JOINT_POS] = qpos[:, 7:13]
    out[:, JOINT_VEL] = qvel[:, 6:12]
    return out


def heading_frame(states: np.ndarray) -> np.ndarray:
    """States as seen from the robot's heading: (N, 22) -> (N, 22) copy with the horizontal
    velocity (vx, vy) rotated by -yaw and yaw set to 0.

    The floor is flat and gravity vertical, so the physics does not depend on the heading; every
    other entry (roll, pitch, base-frame rates, joints, heights) is already heading-free. An expert
    trained on these inputs acts the same at any heading (``phases.<phase>.heading_frame``).
    """
    x = np.array(states, dtype=np.float64, ndmin=2)
    c, s = np.cos(x[:, YAW]), np.sin(x[:, YAW])
    vx, vy = x[:, 1].copy(), x[:, 2].copy()
    x[:, 1] = c * vx + s * vy
    x[:, 2] = -s * vx + c * vy
    x[:, YAW] = 0.0
    return x
