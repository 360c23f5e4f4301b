"""The runtime phase expert: one loader (:func:`load_expert`) that returns a ready-to-act
expert with its observation normalisation, and :func:`load_experts` for a controller folder
(``pushoff/``, ``flight/``, ``landing/``)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import torch
from stable_baselines3 import PPO

from pipeline.config import PHASE_NAMES
from pipeline.errors import JumpError
from pipeline.robot import state as S


class Expert:
    """A trained phase expert, ready to act on raw 22-d states.

    ``act(states)`` maps (N, 22) states to (N, 6) actions in [-1, 1], applying the saved
    observation normalisation (after :func:`pipeline.robot.state.heading_frame` when the expert was
    trained on heading-frame inputs, ``meta["heading_frame"]``); deterministic (the policy mean).
    """

    def __init__(self, model: PPO, obs_rms: Any | None, clip_obs: float, eps: float, meta: dict) -> None:
        self.model = model
        self.obs_rms = obs_rms
        self.clip_obs = clip_obs
        self.eps = eps
        self.meta = meta
        self.phase = meta.get("phase")
        self.heading_frame = bool(meta.get("heading_frame", False))

    def normalize(self, states: np.ndarray) -> np.ndarray:
        """Raw states (N, 22) -> the policy's inputs (N, 22) float32."""
        if self.heading_frame:
            states = S.heading_frame(states)
        x = np.asarray(states, dtype=np.float32)
        if self.obs_rms is None:
            return x
        z = (x - self.obs_rms.mean) / np.sqrt(self.obs_rms.var + self.eps)
        return np.clip(z, -self.clip_obs, self.clip_obs).astype(np.float32)

    def act(self, states: np.ndarray) -> np.ndarray:
        x = self.normalize(np.atleast_2d(states))
        with torch.no_grad():
            a = self.model.policy._predict(torch.as_tensor(x), deterministic=True).numpy()
        return np.clip(a, -1.0, 1.0)


def load_expert(path: str | Path, phase: str | None = None) -> Expert:
    """Load an expert folder (or its ``model.zip``) written by :func:`train_expert`. With ``phase``,
    the folder must hold that phase's expert (its ``meta.json``). A damaged or foreign file is a
    one-line :class:`JumpError` naming it and what was expected."""
    import pickle

    p = Path(path)
    d = p.parent if p.suffix == ".zip" else p
    if not (d / "model.zip").exists():
        raise JumpError(f"no expert at {d} (model.zip missing)")
    torch.set_num_threads(1)
    meta: dict[str, Any] = {}
    if (d / "meta.json").exists():
        try:
            meta = json.loads((d / "meta.json").read_text())
        except (json.JSONDecodeError, UnicodeDecodeError):
            raise JumpError(f"{d / 'meta.json'}: not valid JSON") from None
    if meta.get("stage") in ("bc", "rl") or "bc_val_loss" in meta:
        raise JumpError(f"{d}: a corrector, not a phase expert (expected a PPO expert folder)")
    if phase is not None and meta.get("phase") not in (None, phase):
        raise JumpError(f"{d}: a {meta['phase']} expert, expected the {phase} expert")
    try:
        model = PPO.load(d / "model.zip", device="cpu")
    except Exception as exc:  # SB3 raises whatever zipfile, pickle or torch raise on a damaged file
        raise JumpError(
            f"{d / 'model.zip'}: not a readable SB3 PPO model ({exc.__class__.__name__})"
        ) from None
    if model.observation_space.shape != (S.STATE_DIM,) or model.action_space.shape != (6,):
        raise JumpError(
            f"{d / 'model.zip'}: observations {model.observation_space.shape}, actions "
            f"{model.action_space.shape}; a phase expert takes ({S.STATE_DIM},) and gives (6,)"
        )
    obs_rms, clip_obs, eps = None, 10.0, 1e-8
    if (d / "vecnormalize.pkl").exists():
        try:
            with (d / "vecnormalize.pkl").open("rb") as f:
                vn = pickle.load(f)
            norm_obs = vn.norm_obs
        except Exception as exc:  # unpickling garbage raises almost anything
            raise JumpError(
                f"{d / 'vecnormalize.pkl'}: not a readable SB3 VecNormalize file ({exc.__class__.__name__})"
            ) from None
        if norm_obs:
            obs_rms, clip_obs, eps = vn.obs_rms, vn.clip_obs, vn.epsilon
            if np.shape(obs_rms.mean) != (S.STATE_DIM,):
                raise JumpError(f"{d / 'vecnormalize.pkl'}: statistics of shape {np.shape(obs_rms.mean)}")
    return Expert(model, obs_rms, clip_obs, eps, meta)


def load_experts(controller_dir: Path) -> dict[int, Any]:
    controller_dir = Path(controller_dir)
    if not controller_dir.is_dir():
        raise JumpError(f"controller folder not found: {controller_dir}")
    return {n: load_expert(controller_dir / d, phase=d) for n, d in PHASE_NAMES.items()}
