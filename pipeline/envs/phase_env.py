"""Phase environments: the batched SB3 ``VecEnv`` and the single-env gymnasium ``OneLegJump-v0``.

Both run the same :class:`PhaseCore` (N simulations of :class:`pipeline.sim.batch.RobotBatch` plus a
:class:`pipeline.task.phases.PhaseTask`), so env 0 of a batched env seeded ``s`` and a gymnasium env
seeded ``s`` step identically for the same actions. Env ``i`` of a batch seeded ``s`` draws its
initial states from ``numpy.random.default_rng([s, i])`` (:func:`env_rng`): no two (seed, env)
pairs share a stream, so figures on seeds s and s + 1 are independent.

Observations are the paper's 22-d state (:mod:`pipeline.robot.state`) as float32; actions are 6 values
in [-1, 1] scaled by the motor gears to joint torques. ``infos`` carry each reward term as
``reward/v`` ... ``reward/a`` and, at an episode end, ``is_success``, ``fall``, ``sim_blowup`` and
``terminal_observation`` (SB3 convention), plus ``apex_m``, ``max_tilt_deg`` and ``com_foot_m``
(horizontal distance of the CoM from the foot site at the end, m).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices, VecEnvStepReturn

from pipeline.config import Params, load_params
from pipeline.envs.bank import load_bank, release_bank
from pipeline.errors import JumpError
from pipeline.robot import state as S
from pipeline.sim.batch import RobotBatch
from pipeline.task.phases import PhaseTask
from pipeline.task.rewards import ballistic_apex, reward_terms, term_names, total_reward

OBS_SPACE = spaces.Box(-np.inf, np.inf, shape=(S.STATE_DIM,), dtype=np.float32)
ACT_SPACE = spaces.Box(-1.0, 1.0, shape=(6,), dtype=np.float32)
#: initial states drawn (and grounded) per env at a time; env i's k-th episode starts from the
#: k-th draw of env_rng(seed, i), whatever the bank size or the other envs do.
INIT_BANK = 16


def env_rng(seed: int | None, i: int) -> np.random.Generator:
    """The start-state stream of env ``i`` of a batch seeded ``seed``: ``default_rng([seed, i])``,
    a stream no other (seed, env) pair shares (``seed + i`` would give seeds s and s + 1 all but one
    env's stream in common). ``None``: fresh OS entropy."""
    return np.random.default_rng(None if seed is None else [int(seed), int(i)])


def check_actions(actions: Any, num_envs: int) -> np.ndarray:
    """Validate actions: shape (num_envs, 6), finite. Returns float64 clipped to [-1, 1]."""
    a = np.asarray(actions, dtype=np.float64)
    if a.shape != (num_envs, 6):
        raise JumpError(f"actions must have shape ({num_envs}, 6), got {a.shape}")
    if not np.isfinite(a).all():
        raise JumpError("actions contain NaN or inf")
    return np.clip(a, -1.0, 1.0)


class PhaseCore:
    """N phase episodes with explicit resets (no auto-reset): the engine of both env classes."""

    def __init__(
        self,
        phase: str,
        *,
        num_envs: int,
        params: Params | None = None,
        seed: int | None = 0,
        nthread: int | None = None,
        start_bank: np.ndarray | str | Path | None = None,
    ) -> None:
        self.params = params or load_params()
        self.task = PhaseTask(phase, self.params)
        if self.task.cfg.init.from_expert:  # starts from hand-over states: the given or released bank
            if start_bank is None:
                self.task.bank = release_bank(phase).states
            elif isinstance(start_bank, str | Path):
                self.task.bank = load_bank(start_bank).states
            else:
                self.task.bank = np.asarray(start_bank, np.float64)
        elif start_bank is not None:  # push-off: the chain's 3 -> 1 hand-overs, mixed with crouches
            bank = load_bank(start_bank).states if isinstance(start_bank, str | Path) else start_bank
            self.task.bank = np.asarray(bank, np.float64)
        env = self.params.env
        self.sim = RobotBatch(
            num_envs=num_envs,
            control_dt=env.control_dt,
            nthread=env.nthread if nthread is None else nthread,
            max_abs_qvel=env.blowup.max_abs_qvel,
        )
        self.num_envs = num_envs
        self.steps = np.zeros(num_envs, np.int64)
        self.max_tilt = np.zeros(num_envs)
        self.touched = np.zeros(num_envs, bool)
        self.prev_action = np.zeros((num_envs, 6))
        self._rngs = [env_rng(seed, i) for i in range(num_envs)]
        nstate = self.sim.batch.nstate
        self._bank_rows = np.empty((num_envs, INIT_BANK, nstate))
        self._bank_obs = np.empty((num_envs, INIT_BANK, S.STATE_DIM))
        self._bank_next = np.full(num_envs, INIT_BANK, np.int64)

    def seed(self, seeds: Sequence[int | None]) -> None:
        """Env i's stream becomes :func:`env_rng` (seeds[i], i) (None: left as it is)."""
        for i, s in enumerate(seeds):
            if s is not None:
                self._rngs[i] = env_rng(s, i)
                self._bank_next[i] = INIT_BANK

    def _refill(self, i: int) -> None:
        """Draw env i's next INIT_BANK initial states from its own generator (so env i's
        episodes depend on its seed alone), grounded once, ready to write on reset."""
        u = self._rngs[i].random((INIT_BANK, PhaseTask.draws()))
        qpos, qvel, clearance = self.task.sample_initial(u)
        qpos, qvel = self.task.disturb(self._rngs[i], u, qpos, qvel)  # robust.scale_max (0: as is)
        if self.task.cfg.init.joint_vel_noise_keeps_angmom:  # at the joint angles make_rows will write
            qvel = self.sim.cancel_angmom(self.sim.clip_joints(qpos), qvel, self.task.joint_vel_noise(u))
        rows = self.sim.make_rows(qpos, qvel, clearance, min_foot_clearance=self.task.min_foot_clearance)
        self._bank_rows[i] = rows
        self._bank_obs[i] = S.build_state(*self.sim.rows_qpos_qvel(rows))
        self._bank_next[i] = 0

    def reset(self, ids: np.ndarray | None = None) -> np.ndarray:
        """Start new episodes in ``ids`` (default all). Returns their states, (len(ids), 22)."""
        ids = np.arange(self.num_envs) if ids is None else np.asarray(ids, np.int64)
        for i in ids[self._bank_next[ids] >= INIT_BANK]:
            self._refill(int(i))
        k = self._bank_next[ids]
        self._bank_next[ids] += 1
        self.sim.write_rows(ids, self._bank_rows[ids, k])
        st = self._bank_obs[ids, k]
        self.steps[ids] = 0
        self.touched[ids] = False
        self.prev_action[ids] = 0.0
        self.max_tilt[ids] = np.maximum(np.abs(st[:, S.ROLL]), np.abs(st[:, S.PITCH]))
        return st

    def step(self, action: np.ndarray) -> dict[str, np.ndarray]:
        """One control step of all N envs with checked actions (N, 6). Returns per-env arrays:
        ``state`` (N, 22), ``reward``, ``terms`` (dict of (N,)), ``terminated``, ``truncated``,
        ``success``, ``fall``, ``blowup`` (N,)."""
        blowup = self.sim.step(action)
        st = self.sim.state()
        if blowup.any():
            st[blowup] = np.nan_to_num(st[blowup], nan=0.0, posinf=0.0, neginf=0.0)
        self.steps += 1
        self.max_tilt = np.maximum(self.max_tilt, np.maximum(np.abs(st[:, S.ROLL]), np.abs(st[:, S.PITCH])))
        kin = self.sim.kinematics()
        terms = reward_terms(self.task.cfg, st, kin, action, self.prev_action)
        reward = total_reward(self.task.cfg, terms)
        foot_z = self.sim.foot_min_z()
        self.touched |= foot_z < self.params.env.foot_contact_eps
        out = self.task.outcome(
            st,
            foot_z,
            self.sim.knee_z(),
            self.steps,
            self.max_tilt,
            self.touched,
            angmom_xy=np.linalg.norm(kin.angmom[:, :2], axis=1),
        )
        reward = reward * (1.0 + out.bonus_steps)
        reward[blowup] = 0.0
        for k in terms:
            terms[k][blowup] = 0.0
        self.prev_action = action.copy()
        return {
            "state": st,
            "reward": reward,
            "terms": terms,
            "terminated": out.terminated | blowup,
            "truncated": out.truncated & ~blowup,
            "success": out.success & ~blowup,
            "fall": out.fall & ~blowup,
            "blowup": blowup,
        }


class RolloutStats:
    """Running sums over steps and finished episodes, read (and cleared) by the training logger:
    cheap vectorised accumulation instead of walking 100 info dicts per step."""

    def __init__(self) -> None:
        self.clear()

    def clear(self) -> None:
        self.steps = 0
        self.reward_sum = 0.0
        self.term_sums = dict.fromkeys(term_names(), 0.0)
        self.episodes = 0
        self.successes = 0
        self.falls = 0
        self.blowups = 0
        self.ep_len_sum = 0
        self.ep_return_sum = 0.0

    def add_step(self, r: dict[str, Any]) -> None:
        self.steps += r["reward"].size
        self.reward_sum += float(r["reward"].sum())
        for k, v in r["terms"].items():
            self.term_sums[k] += float(v.sum())

    def add_episodes(
        self, r: dict[str, Any], idx: np.ndarray, lengths: np.ndarray, returns: np.ndarray
    ) -> None:
        self.episodes += idx.size
        self.successes += int(r["success"][idx].sum())
        self.falls += int(r["fall"][idx].sum())
        self.blowups += int(r["blowup"][idx].sum())
        self.ep_len_sum += int(lengths.sum())
        self.ep_return_sum += float(returns.sum())

    def summary(self) -> dict[str, float]:
        """Means since the last clear: per-step reward and terms, per-episode rates."""
        n, e = max(self.steps, 1), max(self.episodes, 1)
        out = {"reward_mean": self.reward_sum / n}
        out.update({f"reward/{k}": v / n for k, v in self.term_sums.items()})
        out.update(
            episodes=self.episodes,
            success_rate=self.successes / e,
            fall_rate=self.falls / e,
            blowups=self.blowups,
            ep_len_mean=self.ep_len_sum / e,
            ep_return_mean=self.ep_return_sum / e,
        )
        return out


class SingleObjectVecEnv(VecEnv):
    """SB3 ``VecEnv`` plumbing for a batched env that is one object for all its indices (attributes
    and methods are that object's), with nothing to close or render."""

    def close(self) -> None:
        pass

    def _n(self, indices: VecEnvIndices) -> int:
        return len(list(self._get_indices(indices)))

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        return [getattr(self, attr_name)] * self._n(indices)

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        setattr(self, attr_name, value)

    def env_method(self, method_name: str, *args, indices: VecEnvIndices = None, **kwargs) -> list:
        return [getattr(self, method_name)(*args, **kwargs) for _ in range(self._n(indices))]

    def env_is_wrapped(self, wrapper_class: type, indices: VecEnvIndices = None) -> list[bool]:
        return [False] * self._n(indices)

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [None] * self.num_envs


class BatchedJumpEnv(SingleObjectVecEnv):
    """SB3 ``VecEnv`` of N phase episodes on one MjModel / N MjData, with auto-reset.

    Args:
        phase: ``pushoff``, ``flight`` or ``landing``.
        num_envs: N (default ``params.env.num_envs``, 100).
        params: validated params (default: ``params.yaml`` in the working directory).
        seed: base seed; env i draws from ``default_rng([seed, i])`` (:func:`env_rng`).
        nthread: MuJoCo batch threads (default ``params.env.nthread``).
        start_bank: flight / landing: the hand-over states to start from, (m, 22) (default: the
            released expert's bank, :mod:`pipeline.experts.banks`).
    """

    def __init__(
        self,
        phase: str = "pushoff",
        *,
        num_envs: int | None = None,
        params: Params | None = None,
        seed: int | None = 0,
        nthread: int | None = None,
        start_bank: np.ndarray | str | Path | None = None,
    ) -> None:
        params = params or load_params()
        n = params.env.num_envs if num_envs is None else num_envs
        self.core = PhaseCore(
            phase, num_envs=n, params=params, seed=seed, nthread=nthread, start_bank=start_bank
        )
        self.phase = phase
        self.render_mode = None
        super().__init__(n, OBS_SPACE, ACT_SPACE)
        self._actions: np.ndarray | None = None
        self.episodes_done = 0
        self.blowups = 0
        self.stats = RolloutStats()
        self._ep_return = np.zeros(n)

    @property
    def model(self):
        return self.core.sim.model

    def seed(self, seed: int | None = None) -> Sequence[None | int]:
        """SB3's ``VecEnv.seed``: every env's stream becomes ``env_rng(seed, i)`` at the next reset
        (SB3's own default, ``seed + i`` per env, would share streams across seeds)."""
        if seed is None:
            seed = int(np.random.randint(0, np.iinfo(np.uint32).max, dtype=np.uint32))
        self._seeds = [seed] * self.num_envs
        return self._seeds

    def reset(self) -> np.ndarray:
        self.core.seed(self._seeds)
        self._reset_seeds()
        self._reset_options()
        self.reset_infos = [{} for _ in range(self.num_envs)]
        return self.core.reset().astype(np.float32)

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = check_actions(actions, self.num_envs)

    def step_wait(self) -> VecEnvStepReturn:
        if self._actions is None:
            raise JumpError("step_wait called without step_async")
        r = self.core.step(self._actions)
        self._actions = None
        t = r["terms"]
        keys = [f"reward/{k}" for k in t]
        infos: list[dict[str, Any]] = [
            dict(zip(keys, vals, strict=True)) for vals in zip(*(v.tolist() for v in t.values()), strict=True)
        ]
        done = r["terminated"] | r["truncated"]
        obs = r["state"]
        self._ep_return += r["reward"]
        self.stats.add_step(r)
        idx = np.flatnonzero(done)
        if idx.size:
            terminal = obs[idx].astype(np.float32)
            kin = self.core.sim.kinematics()
            apex = ballistic_apex(obs[idx], kin.com_vel[idx, 2])
            tilt = np.rad2deg(self.core.max_tilt[idx])
            com_foot = np.linalg.norm(kin.com_foot_xy()[idx], axis=1)
            self.stats.add_episodes(r, idx, self.core.steps[idx], self._ep_return[idx])
            for j, i in enumerate(idx):
                info = infos[i]
                info["terminal_observation"] = terminal[j]
                info["TimeLimit.truncated"] = bool(r["truncated"][i])
                info["is_success"] = bool(r["success"][i])
                info["fall"] = bool(r["fall"][i])
                info["sim_blowup"] = bool(r["blowup"][i])
                info["episode_steps"] = int(self.core.steps[i])
                info["episode_return"] = float(self._ep_return[i])
                info["apex_m"] = float(apex[j])
                info["max_tilt_deg"] = float(tilt[j])
                info["com_foot_m"] = float(com_foot[j])
            self._ep_return[idx] = 0.0
            obs[idx] = self.core.reset(idx)
            self.episodes_done += idx.size
            self.blowups += int(r["blowup"].sum())
        return obs.astype(np.float32), r["reward"].astype(np.float32), done, infos


class OneLegJumpEnv(gym.Env):
    """Single-env gymnasium version (``gym.make("OneLegJump-v0", phase="flight")``).

    Exposes ``.model`` (MjModel) and ``.data`` (a fresh copy of the MjData) like gymnasium's
    MuJoCo envs. ``params`` may be a :class:`Params` or a path to a params YAML file; flight and
    landing start from ``start_bank`` (states, an expert folder or a bank file; default the released
    expert's bank).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 100}

    def __init__(
        self,
        phase: str = "pushoff",
        params: Params | str | None = None,
        render_mode: str | None = None,
        start_bank: np.ndarray | str | None = None,
    ) -> None:
        if isinstance(params, str):
            params = load_params(params)
        self.core = PhaseCore(phase, num_envs=1, params=params, seed=None, nthread=0, start_bank=start_bank)
        self.phase = phase
        self.observation_space = OBS_SPACE
        self.action_space = ACT_SPACE
        self.render_mode = render_mode
        self._renderer = None
        self._data = None

    @property
    def model(self):
        return self.core.sim.model

    @property
    def data(self):
        self._data = self.core.sim.get_data(0, self._data)
        return self._data

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self.core.seed([seed])
        obs = self.core.reset()[0].astype(np.float32)
        return obs, {}

    def step(self, action):
        a = check_actions(np.asarray(action).reshape(1, -1), 1)
        r = self.core.step(a)
        info: dict[str, Any] = {f"reward/{k}": float(v[0]) for k, v in r["terms"].items()}
        terminated, truncated = bool(r["terminated"][0]), bool(r["truncated"][0])
        if terminated or truncated:
            info.update(
                is_success=bool(r["success"][0]),
                fall=bool(r["fall"][0]),
                sim_blowup=bool(r["blowup"][0]),
            )
        obs = r["state"][0].astype(np.float32)
        return obs, float(r["reward"][0]), terminated, truncated, info

    def render(self):
        import mujoco

        if self._renderer is None:
            self._renderer = mujoco.Renderer(self.model, 240, 320)
        self._renderer.update_scene(self.data, camera="side")
        return self._renderer.render()

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
