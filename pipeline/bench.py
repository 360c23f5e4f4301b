"""Throughput benchmark of the batched env against raw MuJoCo and SB3's DummyVecEnv.

All figures come from one run on the same machine, and the ratios are what to compare:
machines here are noisy, absolute steps/s are not.

* ``raw_physics_sps_1thread``: ``mj_step(m, d, nstep=substeps)`` in a loop, one MjData.
* ``raw_physics_sps_2threads``: the 2-thread ceiling for the *same physics*: the batched env's own
  run (states before every control step, and its controls) replayed through
  ``mujoco.batch.Batch.step`` (N sims, 2 threads) with no Python work between calls. Physics cost
  depends on the states (a fallen robot has more contacts), so only a replay is like for like.
  For reference, ``mujoco.rollout`` (persistent 2-thread pool) and a fresh ``Batch`` stepping from
  the default pose are reported too (``..._rollout``, ``..._batch``).
* ``batched_env_steps_per_s``: :class:`pipeline.env.BatchedJumpEnv` (N envs) stepped with seeded
  random actions, resets, rewards and infos included; ``ratio_vs_raw_2threads`` is its physics
  steps/s (env steps x substeps) over the 2-thread ceiling.
* ``dummyvec_env_steps_per_s``: N ``OneLegJump-v0`` gymnasium envs in SB3's ``DummyVecEnv``.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import mujoco
import numpy as np

from pipeline.config import Params
from pipeline.env import BatchedJumpEnv, OneLegJumpEnv
from pipeline.robot import load_model

REPEATS = 3  # timed repeats of the env run and its replay; the best of each is reported
ACTION_SCALE = 0.3  # random actions in [-0.3, 0.3]: moves every joint without instant falls


def _timed(fn: Callable[[], None]) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def raw_single(substeps: int, physics_steps: int, seed: int) -> float:
    m = load_model()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    calls = max(1, physics_steps // substeps)
    ctrl = np.random.default_rng(seed).uniform(-ACTION_SCALE, ACTION_SCALE, (calls, m.nu))

    def run() -> None:
        for k in range(calls):
            d.ctrl[:] = ctrl[k]
            mujoco.mj_step(m, d, nstep=substeps)

    return calls * substeps / _timed(run)


def raw_rollout(num_envs: int, substeps: int, calls: int, nthread: int, seed: int) -> float:
    from mujoco import rollout

    m = load_model()
    datas = [mujoco.MjData(m) for _ in range(nthread)]
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS.value
    mujoco.mj_forward(m, datas[0])
    s0 = np.empty(mujoco.mj_stateSize(m, spec))
    mujoco.mj_getState(m, datas[0], s0, spec)
    state = np.tile(s0, (num_envs, 1))
    rng = np.random.default_rng(seed)
    ctrl = rng.uniform(-ACTION_SCALE, ACTION_SCALE, (calls, num_envs, substeps, m.nu))
    out_state = np.empty((num_envs, substeps, state.shape[1]))
    out_sens = np.empty((num_envs, substeps, m.nsensordata))
    with rollout.Rollout(nthread=nthread) as r:

        def run() -> None:
            nonlocal state
            for k in range(calls):
                r.rollout(m, datas, state, ctrl[k], state=out_state, sensordata=out_sens)
                state = out_state[:, -1, :]
                if k % 50 == 49:  # restart from the initial state before anything falls over
                    state = np.tile(s0, (num_envs, 1))

        return calls * num_envs * substeps / _timed(run)


def raw_batch(num_envs: int, substeps: int, calls: int, nthread: int, seed: int) -> float:
    from mujoco import batch as mjbatch

    m = load_model()
    b = mjbatch.Batch(m, nsim=num_envs, nthread=nthread, persistent=True)
    b.forward()
    ctrl = b.bind("ctrl")
    acts = np.random.default_rng(seed).uniform(-ACTION_SCALE, ACTION_SCALE, (calls, num_envs, m.nu))

    def run() -> None:
        for k in range(calls):
            ctrl[:] = acts[k]
            b.step(nstep=substeps)
            if k % 50 == 49:
                b.reset()

    return calls * num_envs * substeps / _timed(run)


def batched_env(params: Params, phase: str, num_envs: int, steps: int, seed: int) -> tuple[float, float]:
    """Env steps/s of the batched env, and the raw 2-thread physics steps/s of the very same
    physics: the states and controls of that run replayed through ``Batch.step`` alone."""
    acts = (
        np.random.default_rng(seed)
        .uniform(-ACTION_SCALE, ACTION_SCALE, (steps, num_envs, 6))
        .astype(np.float32)
    )
    # pass 1 (untimed): record the physics state before every control step
    env = BatchedJumpEnv(phase, num_envs=num_envs, params=params, seed=seed)
    env.reset()
    sim = env.core.sim
    states = np.empty((steps, *sim.batch.state.shape))
    ctrls = np.empty((steps, num_envs, 6))
    for k in range(steps):
        states[k] = sim.batch.state
        ctrls[k] = acts[k]
        env.step(acts[k])
    # pass 2 (timed): the same run again, same seed, so the same trajectories

    def run() -> None:
        for k in range(steps):
            env.step(acts[k])

    # pass 3 (timed): replay the recorded physics with no Python work between calls
    b = sim.batch
    ctrl = b.bind("ctrl")

    def replay() -> None:
        for k in range(steps):
            b.state[:] = states[k]
            ctrl[:] = ctrls[k]
            b.step(nstep=sim.substeps)

    # alternate the two, best of REPEATS each: the machine's noise hits both alike
    env_t, replay_t = [], []
    for _ in range(REPEATS):
        env.seed(seed)
        env.reset()
        env_t.append(_timed(run))
        replay_t.append(_timed(replay))
    return steps * num_envs / min(env_t), steps * num_envs * sim.substeps / min(replay_t)


def dummyvec(params: Params, phase: str, num_envs: int, steps: int, seed: int) -> float:
    from stable_baselines3.common.vec_env import DummyVecEnv

    venv = DummyVecEnv([lambda: OneLegJumpEnv(phase, params=params) for _ in range(num_envs)])
    venv.seed(seed)
    venv.reset()
    acts = (
        np.random.default_rng(seed)
        .uniform(-ACTION_SCALE, ACTION_SCALE, (steps, num_envs, 6))
        .astype(np.float32)
    )

    def run() -> None:
        for k in range(steps):
            venv.step(acts[k])

    return steps * num_envs / _timed(run)


def run_env_bench(
    params: Params,
    *,
    phase: str = "pushoff",
    num_envs: int | None = None,
    env_steps: int | None = None,
    seed: int = 0,
    progress: Callable[[str], None] | None = None,
) -> dict:
    """Measure everything once; returns the JSON-ready dict (keys documented in the module)."""
    n = num_envs or params.env.num_envs
    steps = env_steps or params.bench.env_steps
    nthread = params.env.nthread
    substeps = round(params.env.control_dt / load_model().opt.timestep)
    say = progress or (lambda _msg: None)
    say("raw physics, 1 thread")
    single = raw_single(substeps, params.bench.raw_steps, seed)
    say(f"raw physics, {nthread} threads (rollout)")
    calls = max(50, steps // 2)
    rollout_sps = raw_rollout(n, substeps, calls, nthread, seed)
    say(f"raw physics, {nthread} threads (batch)")
    batch_sps = raw_batch(n, substeps, calls, nthread, seed)
    say(f"batched env, {n} envs, and the replay of its physics")
    env_sps, replay_sps = batched_env(params, phase, n, steps, seed)
    say(f"DummyVecEnv({n}) of OneLegJump-v0")
    dv_sps = dummyvec(params, phase, n, params.bench.dummyvec_steps, seed)
    ceiling = replay_sps
    return {
        "phase": phase,
        "num_envs": n,
        "substeps": substeps,
        "nthread": nthread,
        "raw_physics_sps_1thread": single,
        "raw_physics_sps_2threads": ceiling,
        "raw_physics_sps_2threads_rollout": rollout_sps,
        "raw_physics_sps_2threads_batch": batch_sps,
        "raw_physics_sps_2threads_replay": replay_sps,
        "batched_env_steps_per_s": env_sps,
        "batched_env_physics_sps": env_sps * substeps,
        "dummyvec_env_steps_per_s": dv_sps,
        "ratio_vs_raw_2threads": env_sps * substeps / ceiling,
        "ratio_vs_raw_1thread": env_sps * substeps / single,
        "ratio_vs_fresh_batch_2threads": env_sps * substeps / max(rollout_sps, batch_sps),
        "ratio_vs_dummyvec": env_sps / dv_sps,
    }


def ppo_throughput(
    params: Params,
    *,
    phase: str = "pushoff",
    updates: int = 4,
    seed: int = 0,
    batch_size: int | None = None,
    n_epochs: int | None = None,
    net_arch: tuple[int, ...] | None = None,
) -> dict:
    """End-to-end SB3 PPO env steps/s on the batched env (rollouts + gradient updates), and the
    share of wall time spent in updates. Overrides give the reference configuration."""
    import dataclasses

    import torch
    from stable_baselines3.common.callbacks import BaseCallback

    torch.set_num_threads(1)
    ppo = params.train.ppo
    over = {}
    if batch_size:
        over["batch_size"] = batch_size
    if n_epochs:
        over["n_epochs"] = n_epochs
    if net_arch:
        over["net_arch"] = net_arch
    ppo = dataclasses.replace(ppo, **over)
    p = dataclasses.replace(params, train=dataclasses.replace(params.train, ppo=ppo))
    from pipeline.experts import make_ppo, make_train_env

    venv = make_train_env(p, phase, seed)

    class Split(BaseCallback):
        def __init__(self) -> None:
            super().__init__()
            self.rollout_s = 0.0
            self._t = 0.0

        def _on_rollout_start(self) -> None:
            self._t = time.perf_counter()

        def _on_rollout_end(self) -> None:
            self.rollout_s += time.perf_counter() - self._t

        def _on_step(self) -> bool:
            return True

    model = make_ppo(venv, ppo, seed)
    cb = Split()
    steps = updates * ppo.n_steps * venv.num_envs
    wall = _timed(lambda: model.learn(steps, callback=cb))
    return {
        "env_steps_per_s": steps / wall,
        "update_time_share": 1.0 - cb.rollout_s / wall,
        "batch_size": ppo.batch_size,
        "n_epochs": ppo.n_epochs,
        "net_arch": list(ppo.net_arch),
        "timesteps": steps,
    }


def run_ppo_bench(params: Params, *, phase: str = "pushoff", updates: int = 4, seed: int = 0) -> dict:
    """PPO with the project's settings vs SB3's default minibatch 64 / 10 epochs, same run."""
    ours = ppo_throughput(params, phase=phase, updates=updates, seed=seed)
    ref = ppo_throughput(
        params, phase=phase, updates=max(1, updates // 2), seed=seed, batch_size=64, n_epochs=10
    )
    return {
        "phase": phase,
        "ppo_env_steps_per_s": ours["env_steps_per_s"],
        "ppo_update_time_share": ours["update_time_share"],
        "ppo_settings": {k: ours[k] for k in ("batch_size", "n_epochs", "net_arch")},
        "sb3_default_minibatch_env_steps_per_s": ref["env_steps_per_s"],
        "sb3_default_minibatch_update_time_share": ref["update_time_share"],
        "ratio_vs_sb3_default_minibatch": ours["env_steps_per_s"] / ref["env_steps_per_s"],
    }
