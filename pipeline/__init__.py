"""Phase-wise modular RL of a one-legged robot's jump, with a skill-transition corrector.

Importing the package registers the gymnasium env ``OneLegJump-v0``.
"""

import os

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("HF_DATASETS_OFFLINE", "1")
os.environ.setdefault("MUJOCO_GL", "egl")  # headless rendering (jump report); read at import of mujoco

import gymnasium as _gym  # noqa: E402

if "OneLegJump-v0" not in _gym.registry:
    _gym.register(id="OneLegJump-v0", entry_point="pipeline.envs.phase_env:OneLegJumpEnv")

__version__ = "0.1.0"
