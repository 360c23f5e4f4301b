"""Phase episodes for training each expert: initial-state distributions and termination rules.

* push-off (1): from a randomised crouch standing on the floor until takeoff (foot clearly off the
  floor while moving up). Success: takeoff with |roll|, |pitch| below ``pushoff_max_tilt_deg``.
* flight (2): from a takeoff-like state (upward vz, foot just off the floor) until touchdown.
  Success: touches down on the foot, no fall, |roll|, |pitch| stayed below ``flight_max_tilt_deg``.

Extension (``end_bonus``, push-off and flight): these episodes end at an event (takeoff, touchdown)
and every step reward is positive, so a policy could earn more by delaying the event (standing on
the ground; tucking the leg in the air until the knee hits the floor). At the event, the step reward
is paid once more for every remaining step of the horizon, so the return is about ``max_steps x``
the quality of the event, and delaying never pays. With ``end_bonus_angmom_cut`` (push-off) that
bonus shrinks linearly with the horizontal angular momentum at takeoff above
``end_bonus_angmom_free``, by at most that fraction (reached at ``end_bonus_angmom_full``): what the
robot carries into the air it keeps to touchdown, and the landing pays for it.

Extension (``success_bonus``, landing): a settled end of the window is paid ``success_bonus`` step
rewards more; without it the landing expert learns to hop on (a stable one-legged gait that keeps
collecting step rewards) instead of settling.
* landing (3): from a descending state just above the floor, for ``max_steps`` (1 s).
  Success ("settled"): no fall and, at the end, |v| < ``settle.max_speed`` and tilt < ``settle.max_tilt_deg``
  (and, with ``settle.min_knee``, extension, the knee bent at least that much: ready to jump again;
  the success bonus is then paid for a settle with the knee at q5 in the share clip(q5 / min_knee, 0, 1),
  so that a policy settling straight-kneed is pulled towards the crouch step by step).

Landing also ends, unsettled, at a hop: the foot more than ``settle.max_foot_lift`` above the
floor after it has touched down (without this rule the expert learns to hop on, pogo-style).

A fall (any phase) ends the episode: top below ``fall.min_top_height``, |roll| or |pitch| above
``fall.max_tilt_deg``, or the knee on the floor.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.config import Params, check_phase
from pipeline.errors import ConfigError
from pipeline.robot import state as S
from pipeline.robot.model import squat_pose
from pipeline.robot.state import rpy_to_quat
from pipeline.task.disturbance import apply_disturbance, sample_disturbance
from pipeline.task.rewards import check_terms
from pipeline.task.transitions import takeoff

#: number of uniform draws per reset: squat 1, joints 6, rpy 3, lin vel 3, vz 1, ang vel 3,
#: joint vel 6, clearance 1
_DRAWS = 24


@dataclass
class PhaseOutcome:
    """What one control step meant for the phase episode, each (N,)."""

    terminated: np.ndarray
    truncated: np.ndarray
    success: np.ndarray
    fall: np.ndarray
    bonus_steps: np.ndarray  # extra step rewards paid (takeoff bonus), float


class PhaseTask:
    """Initial states and termination of one phase's training episode."""

    def __init__(self, phase: str, params: Params) -> None:
        self.phase = check_phase(phase)
        self.params = params
        self.cfg = params.phase(phase)
        check_terms(self.cfg, f"phases.{phase}")
        self.fall_cfg = params.env.fall
        self.contact_eps = params.env.foot_contact_eps
        if self.phase == "landing" and self.cfg.settle is None:
            raise ConfigError("the params lack the key 'phases.landing.settle'")
        self._lo, self._span = self._init_bounds()
        #: states to start from (n, 22) when ``init.from_expert`` is set, or the push-off's chain
        #: bank (its 3 -> 1 hand-overs, ``repeat``); filled by the env
        self.bank: np.ndarray | None = None
        #: the share of starts drawn from ``bank`` (the rest: the phase's own crouches); push-off
        #: starts from a bank are grounded (foot on the floor), the others' are exact
        rep = params.repeat
        self.bank_fraction = (rep.chain_fraction if rep is not None else 0.0) if phase == "pushoff" else 1.0
        #: flight starts off the floor by at least the takeoff guard's clearance: the joint noise
        #: added to a takeoff state can lower the toe into touchdown range (an instant "landing")
        self.min_foot_clearance = (
            params.transitions.takeoff_foot_clearance if self.phase == "flight" else None
        )
        #: push-off crouches get Table 2 errors x U(0, this) (``robust``; 0: none)
        rob = params.robust
        self.robust_scale_max = rob.scale_max if (rob is not None and phase == "pushoff") else 0.0
        self._joint_offset = np.asarray(self.cfg.init.joint_offset)
        self._joint_vel_offset = np.asarray(self.cfg.init.joint_vel_offset)

    def _init_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Low and span of the 24 sampled quantities (see ``sample_initial``)."""
        ini = self.cfg.init
        lo = np.zeros(_DRAWS)
        hi = np.ones(_DRAWS)
        sym = [
            (slice(1, 7), ini.joint_noise),
            (slice(7, 10), ini.base_angle_noise),
            (slice(10, 13), ini.base_lin_vel_noise),
            (slice(14, 17), ini.base_ang_vel_noise),
            (slice(17, 23), ini.joint_vel_noise),
        ]
        for sl, a in sym:
            lo[sl], hi[sl] = -a, a
        for i, (a, b) in ((0, ini.squat), (13, ini.vz), (23, ini.foot_clearance)):
            lo[i], hi[i] = a, b
        return lo, hi - lo

    def sample_initial(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """Map uniform draws u (n, 24) in [0, 1) to (qpos (n, 13), qvel (n, 12), clearance (n,)).

        Joint angles are ``squat_pose(phi) + init.joint_offset + noise``. Draws, in order: squat
        depth phi; 6 joint-angle noises; roll, pitch, yaw; base linear
        velocity noise (3); vz; base angular velocity (3); joint velocities (6); foot clearance.
        Each is uniform on its range in ``params.phases.<phase>.init`` (noise: symmetric +-).
        """
        f = self.bank_fraction
        if self.bank is None or f <= 0.0:
            return self._crouch(self._lo + u * self._span)
        if self.phase != "pushoff":  # hand-overs in the air: exact, no grounding
            return self._from_bank(u, self._lo + u * self._span)
        # push-off: u[:, 0] picks the source and, rescaled, the bank row or the squat depth
        use = self.from_bank(u)
        u = u.copy()
        u[:, 0] = np.where(use, u[:, 0] / f, (u[:, 0] - f) / max(1.0 - f, 1e-12))
        x = self._lo + u * self._span
        q_c, v_c, c_c = self._crouch(x)
        q_b, v_b, _ = self._from_bank(u, x)
        grounded = np.zeros(len(u))  # a 3 -> 1 hand-over stands on its foot
        return (
            np.where(use[:, None], q_b, q_c),
            np.where(use[:, None], v_b, v_c),
            np.where(use, grounded, c_c),
        )

    def from_bank(self, u: np.ndarray) -> np.ndarray:
        """(n,) which of the starts drawn by :meth:`sample_initial` from ``u`` are bank states."""
        if self.bank is None or self.bank_fraction <= 0.0:
            return np.zeros(len(u), bool)
        return u[:, 0] < self.bank_fraction if self.phase == "pushoff" else np.ones(len(u), bool)

    def disturb(
        self, rng: np.random.Generator, u: np.ndarray, qpos: np.ndarray, qvel: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """The ``robust`` errors on the crouch starts among (qpos, qvel) (drawn from ``u``): Table 2
        x U(0, ``robust_scale_max``), drawn from ``rng`` after ``u``; bank starts keep theirs.
        Unchanged (and nothing drawn) when ``robust_scale_max`` is 0."""
        if self.robust_scale_max <= 0.0:
            return qpos, qvel
        n = len(u)
        k = rng.uniform(0.0, self.robust_scale_max, n)
        k[self.from_bank(u)] = 0.0
        dq, drpy, dv = sample_disturbance(rng, n, self.params, k)
        m = k > 0  # the others stay bit for bit (the Euler round trip of the base angles is not exact)
        qpos, qvel = qpos.copy(), qvel.copy()
        qpos[m], qvel[m] = apply_disturbance(qpos[m], qvel[m], dq[m], drpy[m], dv[m])
        return qpos, qvel

    def _crouch(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The phase's own start (squat pose + offsets + noise) from the scaled draws x (n, 24)."""
        n = x.shape[0]
        qpos = np.zeros((n, 13))
        qpos[:, 7:13] = squat_pose(x[:, 0]) + self._joint_offset + x[:, 1:7]
        qpos[:, 3:7] = rpy_to_quat(x[:, 7:10])
        qvel = x[:, 10:22].copy()
        qvel[:, 2] += x[:, 13]
        qvel[:, 3:6] = x[:, 14:17]
        qvel[:, 6:12] = self._joint_vel_offset + x[:, 17:23]
        return qpos, qvel, x[:, 23]

    def joint_vel_noise(self, u: np.ndarray) -> np.ndarray:
        """The joint-speed noise part of ``sample_initial(u)``'s qvel, (n, 6) rad/s."""
        return (self._lo + u * self._span)[:, 17:23]

    def _from_bank(self, u: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, None]:
        """A bank state (index from u[:, 0]) plus the noise draws, as exact qpos/qvel (base x, y = 0;
        base z from the top height, so no grounding)."""
        from pipeline.robot.model import TOP_OFFSET

        s = self.bank[np.minimum((u[:, 0] * len(self.bank)).astype(int), len(self.bank) - 1)]
        n = s.shape[0]
        qpos = np.zeros((n, 13))
        qvel = np.zeros((n, 12))
        qpos[:, 3:7] = rpy_to_quat(s[:, S.RPY] + x[:, 7:10])
        qpos[:, 7:13] = s[:, S.JOINT_POS] + x[:, 1:7]
        w, qx, qy, _ = (qpos[:, 3 + i] for i in range(4))
        r2 = np.stack(
            [2 * (qx * qpos[:, 6] - w * qy), 2 * (qy * qpos[:, 6] + w * qx), 1 - 2 * (qx**2 + qy**2)], 1
        )
        qpos[:, 2] = s[:, S.H] - r2 @ TOP_OFFSET
        qvel[:, 0:3] = s[:, S.LIN_VEL] + x[:, 10:13]
        qvel[:, 3:6] = s[:, S.ANG_VEL] + x[:, 14:17]
        qvel[:, 6:12] = s[:, S.JOINT_VEL] + x[:, 17:23]
        return qpos, qvel, None

    def fallen(self, state: np.ndarray, knee_z: np.ndarray) -> np.ndarray:
        f = self.fall_cfg
        tilt = np.deg2rad(f.max_tilt_deg)
        return (
            (state[:, S.H] < f.min_top_height)
            | (np.abs(state[:, S.ROLL]) > tilt)
            | (np.abs(state[:, S.PITCH]) > tilt)
            | (knee_z < f.min_knee_height)
        )

    def outcome(
        self,
        state: np.ndarray,
        foot_min_z: np.ndarray,
        knee_z: np.ndarray,
        steps: np.ndarray,
        max_tilt: np.ndarray,
        touched: np.ndarray | None = None,
        angmom_xy: np.ndarray | None = None,
    ) -> PhaseOutcome:
        """Termination and success after a step.

        Args:
            state: (N, 22) state after the step.
            foot_min_z: (N,) lowest foot corner height.
            knee_z: (N,) knee height.
            steps: (N,) steps taken in the episode, including this one.
            max_tilt: (N,) largest max(|roll|, |pitch|) so far in the episode, rad.
            touched: (N,) the foot has touched the floor in this episode (landing's hop rule).
            angmom_xy: (N,) |horizontal angular momentum| about the CoM, kg m^2/s (the end
                bonus's ``end_bonus_angmom_cut``).
        """
        n = state.shape[0]
        fall = self.fallen(state, knee_z)
        timeout = steps >= self.cfg.max_steps
        bonus = np.zeros(n)
        succ_cfg = self.params.phases.success
        tilt_now = np.maximum(np.abs(state[:, S.ROLL]), np.abs(state[:, S.PITCH]))
        event = np.zeros(n, bool)
        paid = None  # the share of the success bonus each env is paid (default: 1 at a success)
        if self.phase == "pushoff":
            event = takeoff(foot_min_z, state, self.params.transitions) & ~fall
            terminated = event | fall
            success = event & (tilt_now < np.deg2rad(succ_cfg.pushoff_max_tilt_deg))
        elif self.phase == "flight":
            event = (foot_min_z < self.contact_eps) & ~fall  # foot-first touchdown
            terminated = event | fall
            success = event & (max_tilt < np.deg2rad(succ_cfg.flight_max_tilt_deg))
        else:
            settle = self.cfg.settle
            hop = np.zeros(n, bool) if touched is None else touched & (foot_min_z > settle.max_foot_lift)
            terminated = fall | hop
            speed = np.linalg.norm(state[:, S.LIN_VEL], axis=1)
            success = (
                timeout
                & ~terminated
                & (speed < settle.max_speed)
                & (tilt_now < np.deg2rad(settle.max_tilt_deg))
            )
            if settle.min_knee is not None:  # ends crouched, ready to jump (extension)
                knee = state[:, S.KNEE]
                paid = success * np.clip(knee / settle.min_knee, 0.0, 1.0)  # graded: bent half-way, half
                success &= knee >= settle.min_knee
        if self.cfg.end_bonus:
            bonus = np.where(event, np.maximum(self.cfg.max_steps - steps, 0), 0).astype(float)
            if self.cfg.end_bonus_angmom_cut and angmom_xy is not None:
                free, full = self.cfg.end_bonus_angmom_free, self.cfg.end_bonus_angmom_full
                excess = np.clip((angmom_xy - free) / (full - free), 0.0, 1.0)
                bonus *= 1.0 - self.cfg.end_bonus_angmom_cut * excess
        if self.cfg.success_bonus:
            bonus = bonus + self.cfg.success_bonus * (success if paid is None else paid)
        truncated = timeout & ~terminated
        return PhaseOutcome(terminated, truncated, success, fall, bonus)

    @staticmethod
    def draws() -> int:
        return _DRAWS
