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
* ``batched_env_steps_per_s``: :class:`pipeline.envs.phase_env.BatchedJumpEnv` (N envs) stepped with seeded
  random actions, resets, rewards and infos included; ``ratio_vs_raw_2threads`` is its physics
  steps/s (env steps x substeps) over the 2-thread ceiling.
* ``dummyvec_env_steps_per_s``: N ``OneLegJump-v0`` gymnasium envs in SB3's ``DummyVecEnv``.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import mujoco
import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from pipeline.config import Params
from pipeline.envs.phase_env import BatchedJumpEnv, OneLegJumpEnv
from pipeline.robot.model import load_model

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


class _RolloutClock(BaseCallback):
    """SB3 callback: wall time spent collecting rollouts (the rest of ``learn`` is the update)."""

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


def _best_pair(ours: Callable[[], dict], previous: Callable[[], dict], say: Callable[[str], None],
               what: str) -> tuple[dict, dict, float]:  # fmt: skip
    """Two alternating repeats of ``ours`` and ``previous`` (the machine's noise hits both alike):
    the faster of each, and the best env-alone figure of all four runs."""
    a, b = [], []
    for _ in range(2):
        say(f"{what}, the project's settings")
        a.append(ours())
        say(f"{what}, the previous settings (1 update thread, argument checks)")
        b.append(previous())
    fast = lambda rs: max(rs, key=lambda r: r["env_steps_per_s"])  # noqa: E731
    return fast(a), fast(b), max(r["env_alone_steps_per_s"] for r in a + b)


def _learn_timed(model, steps: int, update_threads: int, validate: bool) -> tuple[float, float]:
    """``model.learn(steps)`` with the given update threads and torch argument validation; returns
    (env steps/s, share of the wall time in updates). Leaves torch as :func:`configure_torch` sets it."""
    import torch

    from pipeline.experts.ppo import UpdateThreads, configure_torch

    configure_torch()
    torch.distributions.Distribution.set_default_validate_args(validate)
    clock = _RolloutClock()
    try:
        wall = _timed(lambda: model.learn(steps, callback=[clock, UpdateThreads(update_threads)]))
    finally:
        configure_torch()
    return steps / wall, 1.0 - clock.rollout_s / wall


def _env_alone(venv, steps: int, seed: int) -> float:
    """Steps/s of a (wrapped) VecEnv stepped with seeded random actions, no learner."""
    venv.reset()
    acts = np.random.default_rng(seed).uniform(-ACTION_SCALE, ACTION_SCALE, (steps, *venv.action_space.shape))
    batch = np.repeat(acts[:, None], venv.num_envs, axis=1).astype(np.float32)
    return steps * venv.num_envs / _timed(lambda: [venv.step(batch[k]) for k in range(steps)])


def ppo_throughput(
    params: Params,
    *,
    phase: str = "pushoff",
    updates: int = 4,
    seed: int = 0,
    batch_size: int | None = None,
    n_epochs: int | None = None,
    net_arch: tuple[int, ...] | None = None,
    update_threads: int | None = None,
    validate: bool = False,
) -> dict:
    """End-to-end SB3 PPO env steps/s on the batched env (rollouts + gradient updates), and the
    share of wall time spent in updates. Overrides give the reference configurations; ``validate``
    turns torch.distributions' argument checks back on (SB3's default)."""
    import dataclasses

    ppo = params.train.ppo
    over: dict = {}
    if batch_size:
        over["batch_size"] = batch_size
    if n_epochs:
        over["n_epochs"] = n_epochs
    if net_arch:
        over["net_arch"] = net_arch
    if update_threads:
        over["update_threads"] = update_threads
    ppo = dataclasses.replace(ppo, **over)
    p = dataclasses.replace(params, train=dataclasses.replace(params.train, ppo=ppo))
    from pipeline.experts.ppo import configure_torch, make_ppo
    from pipeline.experts.train import make_train_env

    configure_torch()
    venv = make_train_env(p, phase, seed)
    model = make_ppo(venv, ppo, seed)
    steps = updates * ppo.n_steps * venv.num_envs
    sps, share = _learn_timed(model, steps, ppo.update_threads, validate)
    return {
        "env_steps_per_s": sps,
        "update_time_share": share,
        "batch_size": ppo.batch_size,
        "n_epochs": ppo.n_epochs,
        "net_arch": list(ppo.net_arch),
        "update_threads": ppo.update_threads,
        "timesteps": steps,
        "env_alone_steps_per_s": _env_alone(venv, ppo.n_steps * updates, seed),
    }


def corrector_throughput(
    params: Params,
    controller: str,
    *,
    updates: int = 2,
    seed: int = 0,
    update_threads: int | None = None,
    validate: bool = False,
) -> dict:
    """The corrector's RL env (frozen experts of ``controller``, Table 2 starts, wrapped as
    ``train_rl`` wraps it) alone with random actions, and SB3 PPO on it with the corrector network."""
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from pipeline.corrector.env import CorrectorEnv
    from pipeline.corrector.net import make_corrector_ppo
    from pipeline.experts.policy import load_experts
    from pipeline.experts.ppo import configure_torch
    from pipeline.task.disturbance import Disturbance

    configure_torch()
    rl = params.corrector.rl
    env = CorrectorEnv(load_experts(controller), params, num_envs=rl.num_envs, seed=seed,
                       disturbance=Disturbance.table2(tuple(rl.disturb_scale)))  # fmt: skip
    venv = VecMonitor(env)
    if rl.ppo.norm_reward:
        venv = VecNormalize(venv, norm_obs=False, norm_reward=True, gamma=rl.ppo.gamma)
    env_sps = _env_alone(venv, rl.ppo.n_steps * updates, seed)
    model = make_corrector_ppo(venv, params, seed)
    threads = update_threads or rl.ppo.update_threads
    sps, share = _learn_timed(model, updates * rl.ppo.n_steps * rl.num_envs, threads, validate)
    return {"env_alone_steps_per_s": env_sps, "env_steps_per_s": sps, "update_time_share": share,
            "update_threads": threads}  # fmt: skip


def run_ppo_bench(
    params: Params,
    *,
    phase: str = "pushoff",
    updates: int = 4,
    seed: int = 0,
    controller: str | None = "models/release",
    progress: Callable[[str], None] | None = None,
) -> dict:
    """PPO with the project's settings against, in the same run: the env alone (the same wrapped
    env, random actions), the settings before the throughput work (1 update thread, torch's
    argument checks on: ``previous``), and SB3's default minibatch 64 / 10 epochs. With a
    ``controller`` (experts folder), the same for the corrector's RL env. The best of two
    alternating repeats of ours and ``previous`` is kept: the machine's noise hits both alike."""
    say = progress or (lambda _msg: None)
    best, before, env_sps = _best_pair(
        lambda: ppo_throughput(params, phase=phase, updates=updates, seed=seed),
        lambda: ppo_throughput(
            params, phase=phase, updates=updates, seed=seed, update_threads=1, validate=True
        ),
        say,
        "PPO",
    )
    say("PPO, SB3's default minibatch 64 / 10 epochs")
    ref = ppo_throughput(params, phase=phase, updates=max(1, updates // 2), seed=seed, batch_size=64,
                         n_epochs=10, update_threads=1, validate=True)  # fmt: skip
    out = {
        "phase": phase,
        "ppo_env_steps_per_s": best["env_steps_per_s"],
        "ppo_update_time_share": best["update_time_share"],
        "ppo_settings": {k: best[k] for k in ("batch_size", "n_epochs", "net_arch", "update_threads")},
        "env_alone_steps_per_s": env_sps,
        "ratio_ppo_vs_env": best["env_steps_per_s"] / env_sps,
        "previous_env_steps_per_s": before["env_steps_per_s"],
        "previous_update_time_share": before["update_time_share"],
        "ratio_vs_previous": best["env_steps_per_s"] / before["env_steps_per_s"],
        "sb3_default_minibatch_env_steps_per_s": ref["env_steps_per_s"],
        "sb3_default_minibatch_update_time_share": ref["update_time_share"],
        "ratio_vs_sb3_default_minibatch": best["env_steps_per_s"] / ref["env_steps_per_s"],
    }
    if controller:
        cb, cp, c_env = _best_pair(
            lambda: corrector_throughput(params, controller, seed=seed),
            lambda: corrector_throughput(params, controller, seed=seed, update_threads=1, validate=True),
            say,
            "corrector RL",
        )
        out.update(
            corrector_env_alone_steps_per_s=c_env,
            corrector_ppo_env_steps_per_s=cb["env_steps_per_s"],
            corrector_ppo_update_time_share=cb["update_time_share"],
            corrector_ratio_ppo_vs_env=cb["env_steps_per_s"] / c_env,
            corrector_previous_env_steps_per_s=cp["env_steps_per_s"],
            corrector_ratio_vs_previous=cb["env_steps_per_s"] / cp["env_steps_per_s"],
        )
    return out


def ppo_summary(res: dict) -> str:
    """The PPO benchmark's figures in a few lines (also printed by the DVC stage)."""
    lines = [
        f"PPO {res['ppo_env_steps_per_s']:,.0f} env steps/s (updates {res['ppo_update_time_share']:.0%} of "
        f"the wall) = {res['ratio_ppo_vs_env']:.2f} of the env alone ({res['env_alone_steps_per_s']:,.0f}); "
        f"{res['ratio_vs_previous']:.2f}x the previous settings, "
        f"{res['ratio_vs_sb3_default_minibatch']:.1f}x SB3's default minibatch 64"
    ]
    if "corrector_ppo_env_steps_per_s" in res:
        lines.append(
            f"corrector RL {res['corrector_ppo_env_steps_per_s']:,.0f} env steps/s (updates "
            f"{res['corrector_ppo_update_time_share']:.0%}) = {res['corrector_ratio_ppo_vs_env']:.2f} of its "
            f"env alone ({res['corrector_env_alone_steps_per_s']:,.0f}); "
            f"{res['corrector_ratio_vs_previous']:.2f}x the previous settings"
        )
    return "\n".join(lines)
