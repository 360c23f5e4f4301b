"""SB3 PPO as the experts and the corrector use it: the torch settings, the thread switch
between collection and update, the per-update curve logger with its checkpoints, keeping the best
policy on a validation set, and the PPO factory for a params block."""

from __future__ import annotations

import copy
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import VecNormalize

from pipeline.config import PPOConfig
from pipeline.io.artifacts import atomic_dir_write


def configure_torch() -> None:
    """Torch as SB3 training here wants it: 1 intra-op thread (see :class:`UpdateThreads`) and no
    argument validation in ``torch.distributions`` (SB3 builds a Normal per forward pass; the checks
    cost ~15 % of a 100-row inference and change no number)."""
    torch.set_num_threads(1)
    torch.distributions.Distribution.set_default_validate_args(False)


class UpdateThreads(BaseCallback):
    """Torch intra-op threads by PPO's phase: 1 while rollouts are collected (100-row inferences
    between MuJoCo batch steps that already use both cores), ``threads`` during the gradient update,
    when nothing else runs. Back to 1 when learning ends."""

    def __init__(self, threads: int) -> None:
        super().__init__()
        self.threads = max(1, int(threads))

    def _on_rollout_start(self) -> None:
        torch.set_num_threads(1)

    def _on_rollout_end(self) -> None:
        torch.set_num_threads(self.threads)

    def _on_training_end(self) -> None:
        torch.set_num_threads(1)

    def _on_step(self) -> bool:
        return True


class KeepBest(BaseCallback):
    """Keep the best policy on a validation set (the RL Zoo's practice), for the experts
    (:class:`pipeline.experts.train.BestOnValidation`) and the corrector
    (:class:`pipeline.corrector.rl.CorrectorOnValidation`) alike: every ``every`` PPO updates (at the
    end of a rollout, before the update) :meth:`score` the current deterministic policy and keep a
    copy of it and its observation statistics when the score is at least the best so far (a tie keeps
    the later, longer-trained policy: a saturated validation would otherwise keep the first policy to
    reach it). :meth:`restore` puts the best back at the end. The score must draw nothing from the
    training generators.

    With ``min_gain_se`` > 0 and per-episode outcomes (:meth:`evaluate`), a policy is kept only where it
    beats the *first* one scored (the run's start, e.g. the BC corrector) by more than ``min_gain_se``
    paired standard errors on the same validation episodes: the best of many noisy scores is otherwise
    a lucky draw more often than a better policy (docs/experiments.md, 2026-12-24, session 59)."""

    def __init__(self, every: int, *, min_gain_se: float = 0.0) -> None:
        super().__init__()
        self.every = every
        self.min_gain_se = float(min_gain_se)
        self.updates = 0
        self.best: dict[str, Any] | None = None
        self.history: list[list[float]] = []
        self.reference: np.ndarray | None = None  # (episodes,) outcomes of the first policy scored

    def score(self) -> float:
        """The current policy's validation score (higher is better)."""
        raise NotImplementedError

    def evaluate(self) -> tuple[float, np.ndarray | None]:
        """The score and, where the validation has them, its (episodes,) per-episode outcomes (the
        same episodes every time, so two policies are compared pair by pair). Default: :meth:`score`."""
        return self.score(), None

    def selection_meta(self) -> dict[str, Any]:
        """What the validation was (episodes, seed, ...), for the meta :meth:`restore` returns."""
        return {}

    def _on_step(self) -> bool:
        return True

    def _on_rollout_end(self) -> None:
        self.updates += 1
        if self.updates % self.every == 0:
            self.check()

    def check(self) -> float:
        """Score the current policy; keep it if it is the best so far. Returns its score."""
        venv = self.model.get_env()
        rms = copy.deepcopy(venv.obs_rms) if isinstance(venv, VecNormalize) and venv.norm_obs else None
        first = not self.history
        score, per = self.evaluate()
        score = float(score)
        self.history.append([int(self.num_timesteps), round(score, 4)])
        if first and per is not None:
            self.reference = np.asarray(per, float)
        elif self.min_gain_se > 0 and per is not None and self.reference is not None:
            gain, se = paired_gain(np.asarray(per, float), self.reference)
            if not gain > self.min_gain_se * se:
                return score  # not beyond the paired noise of the start: not kept
        if self.best is None or score >= self.best["score"]:  # ties: the later (longer-trained) policy
            self.best = {
                "score": score,
                "timesteps": int(self.num_timesteps),
                "policy": copy.deepcopy(self.model.policy.state_dict()),
                "obs_rms": rms,
            }
        return score

    def restore(self) -> dict[str, Any] | None:
        """Put the best policy (and its observation statistics) back into the model; returns what
        was selected (for the meta), or None when nothing was scored."""
        if self.best is None:
            return None
        self.model.policy.load_state_dict(self.best["policy"])
        venv = self.model.get_env()
        if self.best["obs_rms"] is not None:
            venv.obs_rms = self.best["obs_rms"]
        out = {"timesteps": self.best["timesteps"], "validation_success": self.best["score"],
               "validation": self.history, **self.selection_meta()}  # fmt: skip
        if self.min_gain_se > 0:  # only then: runs without the gate keep their meta
            out["min_gain_se"] = self.min_gain_se
        return out

    STATE_FILE = "select.pt"

    def save_state(self, d: Path) -> None:
        """The selection so far (the best policy, its statistics, the scores) into a checkpoint."""
        state = {"updates": self.updates, "best": self.best, "history": self.history}
        torch.save({**state, "reference": self.reference}, d / self.STATE_FILE)

    def load_state(self, d: Path) -> None:
        """Go on with the selection a checkpoint holds (a resumed run selects over the whole run)."""
        if (d / self.STATE_FILE).exists():
            s = torch.load(d / self.STATE_FILE, weights_only=False)
            self.updates, self.best, self.history = s["updates"], s["best"], s["history"]
            self.reference = s.get("reference")


def paired_gain(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """The mean of ``a - b`` (two (n,) outcome arrays on the same episodes) and its standard error."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.shape != b.shape or a.ndim != 1 or a.size < 2:
        raise ValueError(f"paired outcomes need two (n >= 2,) arrays of one shape, got {a.shape}, {b.shape}")
    d = a - b
    return float(d.mean()), float(d.std(ddof=1) / np.sqrt(d.size))


class UpdateLogger(BaseCallback):
    """Per PPO update, for the experts and the corrector alike: the env's running stats
    (``training_env.unwrapped.stats``: ``summary()``, ``clear()``) become one curve row
    (:meth:`make_row`), ``reward_norm`` = reward_mean / max so far (the paper's Fig. 6) is refreshed on
    every row, ``progress(timesteps, row)`` is told, and every ``checkpoint_every`` updates
    ``write(folder, model, meta, rows, wall_s)`` fills ``out_dir/checkpoint`` atomically.

    Args:
        out_dir: the run's folder (the checkpoint goes to ``out_dir/checkpoint``).
        rows: the curve so far (resumed runs pass theirs); appended in place.
        wall_offset: seconds already spent before this process (resume, fine-tune).
        checkpoint_every: updates between checkpoints.
        meta: the run's meta; ``timesteps`` is added at each checkpoint.
        write: fills a folder with the run's files (model, meta, curve, timing).
        progress: optional ``progress(timesteps, row)``.
        extra: optional ``extra(folder)``: more state into each checkpoint (a selection's scores).
    """

    def __init__(
        self,
        *,
        out_dir: Path,
        rows: list[dict[str, Any]],
        wall_offset: float,
        checkpoint_every: int,
        meta: dict[str, Any],
        write: Callable[[Path, Any, dict[str, Any], list[dict[str, Any]], float], None],
        progress: Any = None,
        extra: Callable[[Path], None] | None = None,
    ) -> None:
        super().__init__()
        self.out_dir = out_dir
        self.rows = rows
        self.wall_offset = wall_offset
        self.checkpoint_every = checkpoint_every
        self.meta = meta
        self.write = write
        self.progress = progress
        self.extra = extra
        self._t0 = time.perf_counter()
        self._t_last = self._t0
        self._steps_last = 0

    def wall(self) -> float:
        """Seconds of training so far, this process and before."""
        return self.wall_offset + time.perf_counter() - self._t0

    def _on_training_start(self) -> None:
        self._steps_last = self.num_timesteps
        self.training_env.unwrapped.stats.clear()

    def _on_step(self) -> bool:
        return True

    def make_row(self, stats: dict[str, Any], sps: float) -> dict[str, Any]:
        """The curve row of this update from the env's stats summary."""
        return {"update": len(self.rows) + 1, "timesteps": self.num_timesteps, **stats}

    def log_row(self, stats: dict[str, Any], sps: float) -> None:
        """Hook: more logging of this update (SB3's logger, say)."""

    def _on_rollout_end(self) -> None:
        env = self.training_env.unwrapped
        s = env.stats.summary()
        env.stats.clear()
        now = time.perf_counter()
        sps = (self.num_timesteps - self._steps_last) / max(now - self._t_last, 1e-9)
        self._t_last, self._steps_last = now, self.num_timesteps
        row = self.make_row(s, sps)
        self.rows.append(row)
        best = max(r["reward_mean"] for r in self.rows) or 1.0
        for r in self.rows:
            r["reward_norm"] = r["reward_mean"] / best
        self.log_row(s, sps)
        if self.progress is not None:
            self.progress(self.num_timesteps, row)
        if row["update"] % self.checkpoint_every == 0:
            self.save_checkpoint()

    def save_checkpoint(self) -> None:
        meta = {**self.meta, "timesteps": self.num_timesteps}

        def fill(d: Path) -> None:
            self.write(d, self.model, meta, self.rows, self.wall())
            if self.extra is not None:
                self.extra(d)

        atomic_dir_write(self.out_dir / "checkpoint", fill)


def make_ppo(venv: Any, ppo: PPOConfig, seed: int) -> PPO:
    """SB3 PPO with the project's hyperparameters (``params.yaml: train.ppo``), on the CPU."""
    return PPO(
        "MlpPolicy",
        venv,
        **ppo.sb3_kwargs(),
        policy_kwargs={"net_arch": list(ppo.net_arch), "log_std_init": ppo.log_std_init},
        seed=seed,
        device="cpu",
        verbose=0,
    )
