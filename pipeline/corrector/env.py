"""The corrector's RL environment: the frozen experts and the manager drive N robots through jump
cycles; PPO's action is the corrector's output, applied inside the transition windows only.

One episode is ``corrector.rl.cycles`` jump cycles (default one) of the composed controller
(:class:`pipeline.control.composed.ComposedController`),
from a push-off start with the Table 2 disturbance times a factor drawn per start from
``corrector.rl.disturb_scale`` (seed ``corrector.rl.seed``, disjoint from the evaluation seeds),
until the t31 window after the last cycle's 3 -> 1 switch has run (success), a fall or blow-up, or
``cycles x corrector.rl.max_steps``. The evaluation's success rule over K cycles, exactly.

Per step, for env i: observation = :func:`pipeline.corrector.corrector_obs` of the active window
(outside a window, or in one ``corrector.windows`` leaves out: a_diff, s_switch and the extras zero,
and the action has no effect);
``a_trans = max_correction * clip(action, -1, 1)``; reward (Eq. 8-9)::

    R_trans = R_phase + w * R_imitation,   R_imitation = exp(-sum_i (a_select,i - a_final,i)^2)

with R_phase the active phase's reward (Eq. 3) and w = ``imitation_weight``. Eq. 9 writes a^Trans
where the final action is meant (a^Trans itself is the correction, which would be compared with an
action); we read it as the applied action a_final = clip(a_select + a_trans). Extension: a
completed cycle is paid ``success_bonus`` once.

The steps before the first switch (the first push-off, ~0.1-0.3 s) and between windows are not in a
window; their share of the samples is logged (``in_window_share``, ~0.8 measured).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env.base_vec_env import VecEnvStepReturn

from pipeline.config import TRANSITIONS, Params
from pipeline.control.composed import ComposedController, Observation
from pipeline.corrector.obs import corrector_obs, obs_dim
from pipeline.envs.phase_env import SingleObjectVecEnv
from pipeline.task.disturbance import Disturbance

ACT_SPACE = spaces.Box(-1.0, 1.0, shape=(6,), dtype=np.float32)


class CorrectorEnv(SingleObjectVecEnv):
    """SB3 ``VecEnv`` of N jump cycles with the corrector's action in the windows (auto-reset).

    Args:
        experts: {1, 2, 3} -> loaded experts (:func:`pipeline.data.harvest.load_experts`).
        params: validated params (``corrector.net``, ``corrector.rl`` are read).
        num_envs: N.
        seed: seed of the start states.
        disturbance: the starts' disturbance (training: Table 2 x a range drawn per start).
    """

    def __init__(
        self,
        experts: dict[int, Any],
        params: Params,
        *,
        num_envs: int,
        seed: int,
        disturbance: Disturbance,
    ) -> None:
        self.params = params
        self.net = params.corrector.net
        self.rl = params.corrector.rl
        self.ctl = ComposedController(
            experts,
            params,
            num_envs=num_envs,
            seed=seed,
            disturbance=disturbance,
            corrector_windows=params.corrector.windows,
            corrector_first_cycle_only=params.corrector.first_cycle_only,
        )
        d = obs_dim(self.net.extra_inputs)
        super().__init__(num_envs, spaces.Box(-np.inf, np.inf, shape=(d,), dtype=np.float32), ACT_SPACE)
        self._actions: np.ndarray | None = None
        self._obs: Observation | None = None
        self.steps = np.zeros(num_envs, np.int64)
        self.cycles = np.zeros(num_envs, np.int64)  # cycles this episode has completed
        self.armed = np.zeros(num_envs, bool)  # switched 2 -> 3, the cycle's touchdown still to come
        self.max_steps = self.rl.max_steps * self.rl.cycles
        self.stats = CycleStats()

    # ------------------------------------------------------------------ observations
    def _observe(self) -> np.ndarray:
        self._obs = o = self.ctl.observe()
        n = self.num_envs
        rows = np.zeros((n, obs_dim(self.net.extra_inputs)), np.float32)
        t = np.maximum(o.active, 0)
        ar = np.arange(n)
        rows[:] = corrector_obs(
            o.a_diff[ar, t],
            self.ctl.s_switch[ar, t],
            o.a_select,
            self.ctl.state,
            t,
            np.maximum(self.ctl.win_step[ar, t], 0),
            self.ctl.window_steps[t],
            extra_inputs=self.net.extra_inputs,
            heading_frame=self.net.heading_frame,
            in_window=o.correct,
        )
        return rows

    def reset(self) -> np.ndarray:
        self.ctl.reset()
        self.steps[:] = 0
        self.cycles[:] = 0
        self.armed[:] = False
        return self._observe()

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions, np.float64)

    def step_wait(self) -> VecEnvStepReturn:
        assert self._obs is not None and self._actions is not None
        ctl = self.ctl
        a_trans = self.net.max_correction * np.clip(self._actions, -1.0, 1.0)
        in_win = self._obs.correct
        rec = ctl.apply(self._obs, a_trans)
        self.steps += 1
        imitation = np.exp(-np.sum((rec.a_select - rec.a_final) ** 2, axis=1))
        reward = rec.reward + self.rl.imitation_weight * imitation
        failed = rec.fall | rec.blowup
        cycle = ctl.cycle_done(rec)
        self.cycles += cycle
        success = cycle & (self.cycles >= self.rl.cycles)
        truncated = (self.steps >= self.max_steps) & ~failed & ~success
        end = np.maximum(self.max_steps - self.steps, 0) * reward if self.rl.end_bonus else 0.0
        sb = self.rl.success_bonus  # paid at every completed cycle; the end bonus at the last
        reward = reward + np.where(success, sb + end, np.where(cycle, sb, 0.0))
        self.armed |= rec.switched == 2
        if self.rl.touchdown_bonus:
            td = self.armed & (ctl.sim.foot_min_z() < self.params.env.foot_contact_eps)
            self.armed &= ~td
            off2 = np.sum(ctl.sim.kinematics().com_foot_xy() ** 2, axis=1)
            reward = reward + np.where(
                td, self.rl.touchdown_bonus * np.exp(-self.rl.touchdown_omega * off2), 0.0
            )
        reward[rec.blowup] = 0.0
        done = failed | success | truncated
        self.stats.add_step(reward, in_win, rec.a_trans, rec.active)
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        ids = np.flatnonzero(done)
        if truncated.any():  # SB3 bootstraps the value of a time-limit end from its observation
            obs_end = self._observe()
            for i in np.flatnonzero(truncated):
                infos[i]["terminal_observation"] = obs_end[i]
        for i in ids:
            infos[i].update(
                is_success=bool(success[i]),
                fall=bool(rec.fall[i]),
                sim_blowup=bool(rec.blowup[i]),
                **{"TimeLimit.truncated": bool(truncated[i])},
            )
            infos[i].setdefault("terminal_observation", np.zeros(self.observation_space.shape, np.float32))
        self.stats.add_episodes(success[ids], failed[ids], self.steps[ids])
        ctl.respawn(ids)
        self.steps[ids] = 0
        self.cycles[ids] = 0
        self.armed[ids] = False
        return self._observe(), reward.astype(np.float32), done, infos

    def seed(self, seed: int | None = None) -> list[int | None]:
        return [None] * self.num_envs


class CycleStats:
    """Running sums read (and cleared) once per PPO update by the training logger."""

    def __init__(self) -> None:
        self.clear()

    def clear(self) -> None:
        self.steps = 0
        self.reward_sum = 0.0
        self.in_window = 0
        self.corr_sum = np.zeros((3, 6))
        self.corr_n = np.zeros(3)
        self.episodes = self.successes = self.falls = 0
        self.len_sum = 0

    def add_step(
        self, reward: np.ndarray, in_win: np.ndarray, a_trans: np.ndarray, active: np.ndarray
    ) -> None:
        self.steps += reward.size
        self.reward_sum += float(reward.sum())
        self.in_window += int(in_win.sum())
        for t in range(3):
            m = active == t
            if m.any():
                self.corr_sum[t] += np.abs(a_trans[m]).sum(axis=0)
                self.corr_n[t] += m.sum()

    def add_episodes(self, success: np.ndarray, failed: np.ndarray, lengths: np.ndarray) -> None:
        self.episodes += success.size
        self.successes += int(success.sum())
        self.falls += int(failed.sum())
        self.len_sum += int(lengths.sum())

    def summary(self) -> dict[str, float]:
        n, e = max(self.steps, 1), max(self.episodes, 1)
        corr = self.corr_sum / np.maximum(self.corr_n, 1)[:, None]
        return {
            "reward_mean": self.reward_sum / n,
            "in_window_share": self.in_window / n,
            "episodes": self.episodes,
            "success_rate": self.successes / e,
            "fall_rate": self.falls / e,
            "ep_len_mean": self.len_sum / e,
            **{f"correction_abs_mean/{t}": float(corr[i].mean()) for i, t in enumerate(TRANSITIONS)},
        }
