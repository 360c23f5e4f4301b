"""The phase reward of paper Table 1 / Eq. 3, as a dict of named terms computed vectorised.

R = w_v r_v + w_h r_h + w_p r_p + w_c r_c + w_a r_a, each r an exponential kernel:

* ``r_v = exp(-w_v (vx^2 + vy^2 [+ vz^2]))`` -- horizontal base velocity; with ``velocity_z`` the
  vertical velocity joins (extension, landing: settle without bouncing); ``velocity_com`` adds the
  CoM's horizontal velocity^2 with that weight (extension, push-off: no drift carried into the flight);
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
* ``r_k = exp(-w_k (theta_d,knee - q5)^2)`` -- extension, the knee alone against its posture target.
  The landing pays it (weight 0.2, w_k 4) so that it settles crouched, ready for the next push-off:
  r_p's six-joint sum is too far off to pull the knee off its straight limit, and the landing
  otherwise settled at q5 ~ -0.08, from where the next push-off reached ~2.0 m (issue 20). Weight 0
  elsewhere.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from pipeline.config import PhaseConfig
from pipeline.errors import ConfigError
from pipeline.robot import state as S
from pipeline.robot.model import GRAVITY
from pipeline.sim.kinematics import Kinematics


def ballistic_apex(state: np.ndarray, com_vz: np.ndarray | None = None) -> np.ndarray:
    """Apex of the top if the body flew ballistically from here, posture held:
    h + max(vz, 0)^2 / 2g, (N,), with vz the CoM's vertical velocity ``com_vz`` (N,) when given,
    else the base's. At takeoff the torso rises ~0.28 m/s faster than the CoM (the leg, the foot
    at rest, lags), so the base's vz promises ~0.09 m more apex than the flight gives."""
    vz = np.maximum(state[:, 3] if com_vz is None else com_vz, 0.0)
    return state[:, S.H] + vz * vz / (2 * GRAVITY)


@dataclass(frozen=True)
class RewardInputs:
    """What a reward term reads, for N envs: ``state`` (N, 22) (:mod:`pipeline.robot.state`
    layout), ``kin`` (top, foot, CoM positions, angular momentum, each (N, 3)), ``action`` and
    ``prev_action`` (N, 6) in [-1, 1]."""

    state: np.ndarray
    kin: Kinematics
    action: np.ndarray
    prev_action: np.ndarray


#: a term's squared error (N,) from the phase's config and the inputs; its kernel is
#: exp(-omega[name] * error) and its weight ``weights[name]``, both per phase in params.yaml
TermError = Callable[[PhaseConfig, RewardInputs], np.ndarray]

#: the reward terms, in the order of Eq. 3's sum, the logs (``reward/<name>``) and the curve columns.
#: Adding one: a function with ``@term("name")`` here and its ``omega``/``weights`` in every phase of
#: params.yaml; nothing else
TERMS: dict[str, TermError] = {}


def term(name: str) -> Callable[[TermError], TermError]:
    """Register ``fn`` as the reward term ``name`` (``r_name = exp(-omega_name * fn(cfg, x))``)."""

    def register(fn: TermError) -> TermError:
        if name in TERMS:
            raise ValueError(f"reward term {name!r} is registered twice")
        TERMS[name] = fn
        return fn

    return register


@term("v")
def velocity_error(cfg: PhaseConfig, x: RewardInputs) -> np.ndarray:
    """r_v: the base's horizontal velocity^2 (+ vz^2 with ``velocity_z``), plus ``velocity_com`` times
    the CoM's horizontal velocity^2."""
    v = x.state[:, 1:4] if cfg.velocity_z else x.state[:, 1:3]
    err = np.einsum("ij,ij->i", v, v)
    if cfg.velocity_com:
        if x.kin.com_vel is None:
            raise ValueError("velocity_com needs the CoM velocity (Kinematics.com_vel)")
        vc = x.kin.com_vel[:, :2]
        err = err + cfg.velocity_com * np.einsum("ij,ij->i", vc, vc)
    return err


@term("h")
def height_error(cfg: PhaseConfig, x: RewardInputs) -> np.ndarray:
    """r_h: top height (or its ballistic apex), body length and foot height against the targets."""
    tg, state, kin = cfg.targets, x.state, x.kin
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
    return h_err


@term("p")
def posture_error(cfg: PhaseConfig, x: RewardInputs) -> np.ndarray:
    """r_p: joint angles against the targets, + ``posture_roll_pitch`` (roll^2 + pitch^2)."""
    dq = np.asarray(cfg.targets.joint_angles) - x.state[:, S.JOINT_POS]
    p_err = np.einsum("ij,ij->i", dq, dq)
    if cfg.posture_roll_pitch:
        p_err += cfg.posture_roll_pitch * (x.state[:, S.ROLL] ** 2 + x.state[:, S.PITCH] ** 2)
    return p_err


@term("c")
def com_foot_error(cfg: PhaseConfig, x: RewardInputs) -> np.ndarray:
    """r_c: the CoM (or, with ``capture_point``, the capture point) over the foot, horizontally."""
    dc = x.kin.capture_foot_xy() if cfg.capture_point else x.kin.com_foot_xy()
    return np.einsum("ij,ij->i", dc, dc)


@term("a")
def action_rate_error(cfg: PhaseConfig, x: RewardInputs) -> np.ndarray:
    """r_a: the change of the action since the last step."""
    da = x.action - x.prev_action
    return np.einsum("ij,ij->i", da, da)


@term("w")
def calm_error(cfg: PhaseConfig, x: RewardInputs) -> np.ndarray:
    """r_w: angular momentum about the CoM, + ``calm_joint_vel`` joint speeds^2 + ``calm_spin`` L_z^2."""
    jv, am = x.state[:, S.JOINT_VEL], x.kin.angmom
    return (
        np.einsum("ij,ij->i", am, am)
        + cfg.calm_joint_vel * np.einsum("ij,ij->i", jv, jv)
        + cfg.calm_spin * am[:, 2] ** 2
    )


@term("k")
def knee_error(cfg: PhaseConfig, x: RewardInputs) -> np.ndarray:
    """r_k: the knee (q5) alone against its posture target (extension, issue 20 probe): a wide kernel
    that pays a bent knee at every step, where r_p's six-joint sum is too far off to pull."""
    return (cfg.targets.joint_angles[S.KNEE - S.JOINT_POS.start] - x.state[:, S.KNEE]) ** 2


def term_names() -> tuple[str, ...]:
    """The registered terms' names, in registration order (Eq. 3's sum, the logs, the curves)."""
    return tuple(TERMS)


def check_terms(cfg: PhaseConfig, where: str) -> None:
    """A phase's ``omega`` and ``weights`` name exactly the registered terms (one clear error)."""
    for what in ("omega", "weights"):
        keys = set(getattr(cfg, what))
        if keys != set(TERMS):
            extra, gone = sorted(keys - set(TERMS)), sorted(set(TERMS) - keys)
            raise ConfigError(
                f"params.yaml: '{where}.{what}' names reward terms {sorted(keys)}; pipeline/task/rewards.py"
                f" has {list(TERMS)}" + (f" (no function for {extra})" if extra else f" (missing {gone})")
            )


def reward_terms(
    cfg: PhaseConfig,
    state: np.ndarray,
    kin: Kinematics,
    action: np.ndarray,
    prev_action: np.ndarray,
) -> dict[str, np.ndarray]:
    """Every registered term's kernel for N envs: name -> (N,) in (0, 1].

    Args:
        cfg: the phase's targets and kernel widths (``cfg.omega``).
        state: (N, 22) states, :mod:`pipeline.robot.state` layout.
        kin: top, foot and CoM positions, (N, 3) each.
        action: (N, 6) actions in [-1, 1]; prev_action the previous step's, (N, 6).
    """
    x = RewardInputs(state, kin, action, prev_action)
    return {name: np.exp(-cfg.omega[name] * err(cfg, x)) for name, err in TERMS.items()}


def total_reward(cfg: PhaseConfig, terms: dict[str, np.ndarray]) -> np.ndarray:
    """Eq. 3: the weighted sum of the terms, (N,)."""
    return sum(cfg.weights[k] * terms[k] for k in TERMS)
