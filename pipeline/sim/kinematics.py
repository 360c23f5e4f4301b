"""The kinematic quantities beyond the 22-d state (top, foot, CoM, angular momentum) that the
rewards, guards and figures read; :class:`pipeline.sim.batch.RobotBatch` computes them."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.robot.model import GRAVITY


@dataclass(frozen=True)
class Kinematics:
    """What the rewards need beyond the state, each (N, 3) in the world frame."""

    top: np.ndarray
    foot: np.ndarray
    com: np.ndarray
    angmom: np.ndarray  # angular momentum of the whole robot about its CoM, kg m^2/s
    com_vel: np.ndarray | None = None  # velocity of the CoM, m/s (None: the base's stands in)

    def select(self, mask: np.ndarray) -> Kinematics:
        cv = None if self.com_vel is None else self.com_vel[mask]
        return Kinematics(self.top[mask], self.foot[mask], self.com[mask], self.angmom[mask], cv)

    def com_foot_xy(self) -> np.ndarray:
        """Horizontal offset of the CoM from the foot site, (N, 2) m (r_c's error)."""
        return self.com[:, :2] - self.foot[:, :2]

    def capture_foot_xy(self) -> np.ndarray:
        """Horizontal offset of the capture point p_CoM + v_CoM sqrt(h / g) from the foot site, h the
        CoM's height above the foot (what it is at touchdown, also in the air), (N, 2) m (r_c's error
        with ``capture_point``; the base's velocity is not known here, so the CoM's is required)."""
        if self.com_vel is None:
            raise ValueError("capture_foot_xy needs the CoM velocity (Kinematics.com_vel)")
        t = np.sqrt(np.maximum(self.com[:, 2] - self.foot[:, 2], 0.0) / GRAVITY)
        return self.com[:, :2] + self.com_vel[:, :2] * t[:, None] - self.foot[:, :2]
