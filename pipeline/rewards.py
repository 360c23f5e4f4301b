"""The phase reward of paper Table 1 / Eq. 3, as a dict of named terms computed vectorised.

R = w_v r_v + w_h r_h + w_p r_p + w_c r_c + w_a r_a, each r an exponential kernel:

* ``r_v = exp(-w_v (vx^2 + vy^2 [+ vz^2]))`` -- horizontal base velocity; with ``velocity_z`` the
  vertical velocity joins (extension, landing: settle without bouncing);
* ``r_h = exp(-w_h (|P_dh - P_h|^2 + |R_dh - R_h|^2 + |F_dh - F_h|^2))`` -- top height, body length
  (|top - foot|) and foot height against the phase targets. Extensions: with
  ``ballistic_height`` the top height is scored on the ballistic apex ``h + max(vz, 0)^2 / 2g``
  with the base's vz (it promises ~0.1 m more than the flight gives; the evaluation's apex uses the
  CoM's vz, :func:`ballistic_apex`)
  (rewards takeoff speed towards the target apex); a target set to ``null`` drops its component;
* ``r_p = exp(-w_p (sum_i |theta_d,i - theta_i|^2 + k_rp (roll^2 + pitch^2)))`` -- posture; roll and
  pitch join with weight ``k_rp = posture_roll_pitch`` (extension; the paper's text: keep the upper
  body upright; 0 gives the paper's joint-only sum);
* ``r_c = exp(-w_c |p_CoM,xy - p_foot,xy|^2)`` -- CoM over the foot; with ``capture_point``
  (extension, flight) the foot is scored against the capture point p_CoM,xy + v_CoM,xy sqrt(z_CoM / g)
  (:meth:`Kinematics.capture_foot_xy`), where a foot placed at touchdown stops the drift;
* ``r_a = exp(-w_a |a_t - a_t-1|^2)`` -- action smoothness;
* ``r_w = exp(-w_w (|L|^2 + k_z L_z^2 + k_dq sum_i dq_i^2))`` -- extension, "calm": the robot's
  angular momentum L about its CoM (MuJoCo ``subtreeangmom``, world frame), its vertical part again
  with weight ``k_z = calm_spin``, and joint speeds (``k_dq = calm_joint_vel``). Without the |L| and
  joint terms the push-off expert takes off with its joints swinging at 30-50 rad/s and ~5 kg m^2/s
  of pitch angular momentum, which no flight expert can undo (angular momentum is conserved in the
  air). The spin term: the robot is slender about its vertical axis (I_zz ~ 0.2 kg m^2), so |L|
  barely sees a spin, yet L_z ~ 0.2 kg m^2/s at takeoff turns the torso at ~1 rad/s once the
  joints stop swinging in the air; without ``k_z`` the robot touched down turned by up to 1.5 rad
  with its drift sideways to the foot, and most landing falls were roll falls.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline import state as S
from pipeline.config import REWARD_TERMS, PhaseConfig
from pipeline.robot import GRAVITY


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
        """Horizontal offset of the capture point p_CoM + v_CoM sqrt(z_CoM / g) from the foot site,
        (N, 2) m (r_c's error with ``capture_point``; the base's velocity is not known here, so the
        CoM's is required)."""
        if self.com_vel is None:
            raise ValueError("capture_foot_xy needs the CoM velocity (Kinematics.com_vel)")
        t = np.sqrt(np.maximum(self.com[:, 2], 0.0) / GRAVITY)
        return self.com[:, :2] + self.com_vel[:, :2] * t[:, None] - self.foot[:, :2]


def ballistic_apex(state: np.ndarray, com_vz: np.ndarray | None = None) -> np.ndarray:
    """Apex of the top if the body flew ballistically from here, posture held:
    h + max(vz, 0)^2 / 2g, (N,), with vz the CoM's vertical velocity ``com_vz`` (N,) when given,
    else the base's. At takeoff the torso rises ~0.28 m/s faster than the CoM (the leg, the foot
    at rest, lags), so the base's vz promises ~0.09 m more apex than the flight gives."""
    vz = np.maximum(state[:, 3] if com_vz is None else com_vz, 0.0)
    return state[:, S.H] + vz * vz / (2 * GRAVITY)


def reward_terms(
    cfg: PhaseConfig,
    state: np.ndarray,
    kin: Kinematics,
    action: np.ndarray,
    prev_action: np.ndarray,
) -> dict[str, np.ndarray]:
    """The kernels r_v, r_h, r_p, r_c, r_a, r_w for N envs: each (N,) in (0, 1].

    Args:
        cfg: the phase's targets and kernel widths (``cfg.omega``).
        state: (N, 22) states, :mod:`pipeline.state` layout.
        kin: top, foot and CoM positions, (N, 3) each.
        action: (N, 6) actions in [-1, 1]; prev_action the previous step's, (N, 6).
    """
    om, tg = cfg.omega, cfg.targets
    v = state[:, 1:4] if cfg.velocity_z else state[:, 1:3]
    v2 = np.einsum("ij,ij->i", v, v)
    h_err = np.zeros(state.shape[0])
    if tg.top_height is not None:
        # the base's vz (not the CoM's): scored on the CoM's, the push-off learned to fling its
        # leg at takeoff (|L| 16 kg m^2/s, flights 0.44 upright), docs/experiments.md
        h = ballistic_apex(state) if cfg.ballistic_height else state[:, S.H]
        h_err += (tg.top_height - h) ** 2
    if tg.body_length is not None:
        d = kin.top - kin.foot
        h_err += (tg.body_length - np.sqrt(np.einsum("ij,ij->i", d, d))) ** 2
    if tg.foot_height is not None:
        h_err += (tg.foot_height - kin.foot[:, 2]) ** 2
    dq = np.asarray(tg.joint_angles) - state[:, S.JOINT_POS]
    p_err = np.einsum("ij,ij->i", dq, dq)
    if cfg.posture_roll_pitch:
        p_err += cfg.posture_roll_pitch * (state[:, S.ROLL] ** 2 + state[:, S.PITCH] ** 2)
    dc = kin.capture_foot_xy() if cfg.capture_point else kin.com_foot_xy()
    da = action - prev_action
    c_err = np.einsum("ij,ij->i", dc, dc)
    a_err = np.einsum("ij,ij->i", da, da)
    jv = state[:, S.JOINT_VEL]
    w_err = (
        np.einsum("ij,ij->i", kin.angmom, kin.angmom)
        + cfg.calm_joint_vel * np.einsum("ij,ij->i", jv, jv)
        + cfg.calm_spin * kin.angmom[:, 2] ** 2
    )
    return {
        "v": np.exp(-om["v"] * v2),
        "h": np.exp(-om["h"] * h_err),
        "p": np.exp(-om["p"] * p_err),
        "c": np.exp(-om["c"] * c_err),
        "a": np.exp(-om["a"] * a_err),
        "w": np.exp(-om["w"] * w_err),
    }


def total_reward(cfg: PhaseConfig, terms: dict[str, np.ndarray]) -> np.ndarray:
    """Eq. 3: the weighted sum of the terms, (N,)."""
    return sum(cfg.weights[k] * terms[k] for k in REWARD_TERMS)
