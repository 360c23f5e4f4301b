"""SB3 PPO as the experts and the corrector use it: the torch settings, the thread switch
between collection and update, and the PPO factory for a params block."""

from __future__ import annotations

from typing import Any

import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback

from pipeline.config import PPOConfig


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
