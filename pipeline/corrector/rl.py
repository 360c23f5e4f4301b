"""PPO fine-tuning of the BC corrector in :class:`pipeline.corrector.env.CorrectorEnv` (``corrector.rl``),
on disturbed jump cycles; the folder it writes is described in :mod:`pipeline.corrector.bc`. It goes on from
the BC weights (exploration from ``net.log_std_init``), keeps the best corrector on validation starts when
``corrector.rl.select`` is set (the BC start among them), resumes from its checkpoint, and saves through
:mod:`pipeline.io.artifacts` like the experts."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.utils import ConstantSchedule
from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

from pipeline.config import TRANSITIONS, Params
from pipeline.corrector.bc import corrector_meta
from pipeline.corrector.env import CorrectorEnv
from pipeline.corrector.net import NetworkCorrector, make_corrector_ppo
from pipeline.errors import JumpError
from pipeline.experts.chain import chain_outcomes
from pipeline.experts.ppo import KeepBest, UpdateLogger, UpdateThreads, configure_torch
from pipeline.io.artifacts import finish_run, resume_run, save_run
from pipeline.task.disturbance import Disturbance

RL_FIELDS = (
    "update",
    "timesteps",
    "reward_mean",
    "reward_norm",
    "success_rate",
    "fall_rate",
    "ep_len_mean",
    "episodes",
    "in_window_share",
    *(f"correction_abs_mean/{t}" for t in TRANSITIONS),
)


class KeepBC(BaseCallback):
    """PPO from a BC actor without unlearning it (``corrector.rl.critic_warmup_updates``,
    ``lr_ramp_updates``, ``lr_ramp_start``). The BC start has no critic: its first advantages are
    noise, and at full learning rate PPO's first updates move the actor away from what BC learned.

    * update u < ``warmup``: only the critic's own layers (``mlp_extractor.value_net``,
      ``value_net``) learn; the shared encoders, the actor and ``log_std`` are frozen, so the
      rollouts are BC's policy and the critic learns its values;
    * then the learning rate is ``lr x (start + (1 - start) min(1, (u - warmup) / ramp))``.

    The update count comes from the model's step counter, so a resumed run goes on where it was."""

    def __init__(self, lr: float, *, warmup: int, ramp: int, start: float) -> None:
        super().__init__()
        self.lr, self.warmup, self.ramp, self.start = lr, warmup, ramp, start

    def _critic_only(self, on: bool) -> None:
        policy = self.model.policy
        critic = {id(p) for m in (policy.mlp_extractor.value_net, policy.value_net) for p in m.parameters()}
        for p in policy.parameters():
            p.requires_grad_(not on or id(p) in critic)

    def update_index(self) -> int:
        """The index of the PPO update about to run (0-based)."""
        return self.model.num_timesteps // (self.model.n_steps * self.model.n_envs) - 1

    def _on_rollout_end(self) -> None:
        u = self.update_index()
        self._critic_only(u < self.warmup)
        k = 1.0 if self.ramp <= 0 else min(1.0, max(0, u - self.warmup) / self.ramp)
        self.model.lr_schedule = ConstantSchedule(self.lr * (self.start + (1.0 - self.start) * k))

    def _on_training_end(self) -> None:
        self._critic_only(False)

    def _on_step(self) -> bool:
        return True


class CorrectorOnValidation(KeepBest):
    """The corrector's validation (``corrector.rl.select``; :class:`pipeline.experts.ppo.KeepBest`):
    the current deterministic corrector (its meta ``meta``: windows, first cycle only, ...) runs
    ``episodes`` composed chains of ``experts`` from starts of seed ``seed`` with Table 2 errors x
    ``disturb_scale``, ``corrector.rl.cycles`` jump cycles each; the score is the share that
    completes them (:func:`pipeline.experts.chain.chain_outcomes`, the matrix's success rule). The BC
    start is scored first, when a run starts (not again when it resumes), so PPO's corrector is
    written only where it beats it; with ``min_gain_se`` > 0, only where it beats it by more than that
    many paired standard errors on the same chains (:class:`pipeline.experts.ppo.KeepBest`)."""

    def __init__(self, experts: dict[int, Any], params: Params, meta: dict[str, Any]) -> None:
        cfg = params.corrector.rl.select
        if cfg is None:
            raise JumpError("corrector.rl.select is not set")
        super().__init__(cfg.every, min_gain_se=cfg.min_gain_se)
        self.experts, self.params, self.cfg, self.meta = experts, params, cfg, meta
        self.cycles = params.corrector.rl.cycles

    def evaluate(self) -> tuple[float, np.ndarray]:
        won = chain_outcomes(
            self.experts,
            self.params,
            disturbance=Disturbance.table2(self.cfg.disturb_scale),
            cycles=self.cycles,
            episodes=self.cfg.episodes,
            seed=self.cfg.seed,
            corrector=NetworkCorrector(self.model, self.meta),
        )
        return float(won.mean()), won

    def score(self) -> float:
        return self.evaluate()[0]

    def selection_meta(self) -> dict[str, Any]:
        return {"episodes": self.cfg.episodes, "seed": self.cfg.seed,
                "disturb_scale": self.cfg.disturb_scale, "cycles": self.cycles}  # fmt: skip

    def _on_training_start(self) -> None:
        if not self.history:  # the BC start, before PPO's first update
            self.check()


def selection_line(meta: dict[str, Any]) -> str | None:
    """One line on which corrector a run kept (``meta["selected"]``), or None without a selection."""
    sel = meta.get("selected")
    if not sel:
        return None
    return (f"kept the corrector of step {sel['timesteps']:,}: validation {sel['validation_success']:.3f} "
            f"(BC start {sel['validation'][0][1]:.3f}, last {sel['validation'][-1][1]:.3f}; "
            f"{sel['episodes']} chains of seed {sel['seed']}, {sel['cycles']} cycles)")  # fmt: skip


def _write_rl(d: Path, model: PPO, meta: dict[str, Any], rows: list[dict[str, Any]], wall: float) -> None:
    """The RL corrector's files into the existing folder ``d``."""
    save_run(d, model, meta, rows, wall, RL_FIELDS)


def train_rl(
    bc_dir: Path,
    experts: dict[int, Any],
    params: Params,
    out_dir: Path,
    *,
    total_timesteps: int,
    resume: bool = False,
    progress: Any = None,
) -> dict[str, Any]:
    """PPO fine-tuning of the BC corrector in ``bc_dir``; writes the corrector folder ``out_dir``.
    With ``resume``, continues from ``out_dir/checkpoint`` when it exists."""
    if total_timesteps <= 0:
        raise JumpError(f"total timesteps must be > 0, got {total_timesteps}")
    bc_dir, out_dir = Path(bc_dir), Path(out_dir)
    if not (bc_dir / "model.zip").exists():
        raise JumpError(f"no BC corrector at {bc_dir} (run `jump train-corrector bc` first)")
    bc_meta = json.loads((bc_dir / "meta.json").read_text())
    if bool(bc_meta.get("heading_frame", False)) != params.corrector.net.heading_frame:
        raise JumpError(
            f"{bc_dir}: BC corrector trained with heading_frame {bc_meta.get('heading_frame', False)}, "
            f"corrector.net.heading_frame is {params.corrector.net.heading_frame}: retrain BC"
        )
    configure_torch()
    rl = params.corrector.rl
    env = CorrectorEnv(
        experts,
        params,
        num_envs=rl.num_envs,
        seed=rl.seed,
        disturbance=Disturbance.table2(tuple(rl.disturb_scale)),
    )
    venv: Any = VecMonitor(env)
    if rl.ppo.norm_reward:
        venv = VecNormalize(venv, norm_obs=False, norm_reward=True, gamma=rl.ppo.gamma)
    ckpt = out_dir / "checkpoint"
    meta = corrector_meta(params, "rl", rl.seed, init_from=str(bc_dir), bc_val_loss=bc_meta.get("val_loss"),
                 disturb_scale=list(rl.disturb_scale), imitation_weight=rl.imitation_weight,
                 success_bonus=rl.success_bonus, total_timesteps=total_timesteps)  # fmt: skip
    if rl.cycles != 1:  # only when set: correctors trained on one cycle keep their meta
        meta["cycles"] = rl.cycles
    rows: list[dict[str, Any]] = []
    wall_offset, done = 0.0, 0
    resumed = resume and (ckpt / "model.zip").exists()
    if resumed:
        model, venv, rows, wall_offset, done = resume_run(ckpt, venv)
    else:
        model = make_corrector_ppo(venv, params, rl.seed)
        bc = PPO.load(bc_dir / "model.zip", device="cpu")
        weights = {k: v for k, v in bc.policy.state_dict().items() if k != "log_std"}
        missing, unexpected = model.policy.load_state_dict(weights, strict=False)
        if unexpected or set(missing) - {"log_std"}:
            raise JumpError(
                f"{bc_dir}: the BC network does not match corrector.net ({missing or unexpected})"
            )
        with torch.no_grad():  # BC fits the mean only: exploration starts at net.log_std_init
            model.policy.log_std.fill_(params.corrector.net.log_std_init)
    best = None
    if rl.select is not None:
        best = CorrectorOnValidation(experts, params, meta)
        if resumed:
            best.load_state(ckpt)
    callbacks: list[BaseCallback] = [UpdateThreads(rl.ppo.update_threads)]
    if rl.critic_warmup_updates or rl.lr_ramp_updates:
        start = rl.lr_ramp_start if rl.lr_ramp_updates else 1.0
        callbacks.append(KeepBC(rl.ppo.learning_rate, warmup=rl.critic_warmup_updates,
                                ramp=rl.lr_ramp_updates, start=start))  # fmt: skip
        meta.update(critic_warmup_updates=rl.critic_warmup_updates, lr_ramp_updates=rl.lr_ramp_updates,
                    lr_ramp_start=start)  # fmt: skip

    cb = UpdateLogger(
        out_dir=out_dir,
        rows=rows,
        wall_offset=wall_offset,
        checkpoint_every=rl.checkpoint_every,
        meta=meta,
        write=_write_rl,
        progress=progress,
        extra=best.save_state if best is not None else None,  # a resumed run selects over the whole run
    )
    if total_timesteps > done:
        # the selection scores before the checkpoint is written (so a checkpoint holds its score)
        model.learn(
            total_timesteps - done,
            callback=[*([best] if best else []), cb, *callbacks],
            reset_num_timesteps=done == 0,
        )
    if best is not None:
        best.check()  # the last corrector competes too
        meta["selected"] = best.restore()
    meta = {**meta, "timesteps": int(model.num_timesteps)}
    wall = cb.wall()
    finish_run(out_dir, lambda d: _write_rl(d, model, meta, rows, wall))
    return {**meta, "wall_s": round(wall, 2), "steps_per_s": round(meta["timesteps"] / max(wall, 1e-9), 1)}
