"""The skill-transition corrector's network (paper Fig. 4, Eq. 4-5) and its loader.

Inputs, one row per env inside a transition window (defined once,
:func:`pipeline.corrector.obs.corrector_obs`)::

    o_trans = [a_diff (6), s_switch (22)]            -> the transition encoder
    o_robot = [a_select (6), s_t (22)] (+ extras 5)  -> the robot-state encoder
    extras  = [k / K, one-hot transition (3), in-window flag]   (extension, ``net.extra_inputs``)

with k the 0-based step inside the window and K its length. The two encoders' features are
concatenated into the action model, whose output u (6) gives the correction
``a_trans = max_correction * clip(u, -1, 1)`` (in units of the torque limits); the controller
applies ``clip(a_select + a_trans, -1, 1)`` inside the windows only.

The network is an SB3 ``ActorCriticPolicy``: :class:`TransitionFeatures` is its features extractor
(the two encoders, plus fixed input normalisation stored as buffers, so the weights carry it), the
policy's ``mlp_extractor`` + ``action_net`` are the action model. The same ``model.zip`` goes from
behaviour cloning (pipeline/corrector/bc.py) to PPO fine-tuning (pipeline/corrector/rl.py) with no
conversion, and
``PPO.load`` opens it.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import torch
from gymnasium import spaces
from stable_baselines3 import PPO
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn

from pipeline.config import CORRECTOR_WINDOWS, CorrectorNetConfig, Params
from pipeline.control.composed import CorrectorInput
from pipeline.corrector.obs import TRANS_DIM, obs_dim, obs_from_input
from pipeline.errors import JumpError


def _mlp(n_in: int, sizes: tuple[int, ...]) -> nn.Sequential:
    layers: list[nn.Module] = []
    for n in sizes:
        layers += [nn.Linear(n_in, n), nn.ELU()]
        n_in = n
    return nn.Sequential(*layers)


class TransitionFeatures(BaseFeaturesExtractor):
    """The transition encoder (on o_trans) and the robot-state encoder (on o_robot and the extras),
    features concatenated: (batch, obs_dim) -> (batch, trans[-1] + robot[-1]).

    Inputs are normalised first with fixed ``obs_mean`` / ``obs_std`` buffers (set once from the
    behaviour-cloning data by :meth:`set_normalization`; saved with the weights)."""

    def __init__(
        self,
        observation_space: spaces.Box,
        *,
        transition_encoder: tuple[int, ...] = (64, 64),
        robot_encoder: tuple[int, ...] = (64, 64),
    ) -> None:
        d = int(observation_space.shape[0])
        super().__init__(observation_space, features_dim=transition_encoder[-1] + robot_encoder[-1])
        self.register_buffer("obs_mean", torch.zeros(d))
        self.register_buffer("obs_std", torch.ones(d))
        self.trans = _mlp(TRANS_DIM, tuple(transition_encoder))
        self.robot = _mlp(d - TRANS_DIM, tuple(robot_encoder))

    def set_normalization(self, mean: np.ndarray, std: np.ndarray) -> None:
        self.obs_mean.copy_(torch.as_tensor(mean, dtype=torch.float32))
        self.obs_std.copy_(torch.as_tensor(std, dtype=torch.float32))

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        z = torch.clamp((obs - self.obs_mean) / self.obs_std, -10.0, 10.0)
        return torch.cat([self.trans(z[:, :TRANS_DIM]), self.robot(z[:, TRANS_DIM:])], dim=1)


# SB3 pickles the extractor class by its module path into every corrector zip: the path of the
# released ones (before the corrector became a package), so old zips load and new ones are the
# same bytes; the package re-exports it (numpy's ``set_module`` practice)
TransitionFeatures.__module__ = "pipeline.corrector"


def policy_kwargs(net: CorrectorNetConfig) -> dict[str, Any]:
    return {
        "features_extractor_class": TransitionFeatures,
        "features_extractor_kwargs": {
            "transition_encoder": tuple(net.transition_encoder),
            "robot_encoder": tuple(net.robot_encoder),
        },
        "net_arch": {"pi": list(net.action_model), "vf": list(net.action_model)},
        "activation_fn": nn.ELU,
        "log_std_init": net.log_std_init,
    }


def action_mean(policy: Any, obs: torch.Tensor) -> torch.Tensor:
    """The policy's deterministic output u (batch, 6), before the clip (what BC fits)."""
    features = policy.extract_features(obs, policy.pi_features_extractor)
    return policy.action_net(policy.mlp_extractor.forward_actor(features))


class NetworkCorrector:
    """A trained corrector folder (``model.zip`` + ``meta.json``) as a controller corrector:
    ``corrector(inp) -> a_trans`` (m, 6), deterministic."""

    def __init__(self, model: Any, meta: dict[str, Any]) -> None:
        self.model = model
        self.meta = meta
        self.max_correction = float(meta["max_correction"])
        self.extra_inputs = bool(meta["extra_inputs"])
        self.heading_frame = bool(meta.get("heading_frame", False))  # correctors before it: world frame
        #: the windows it acts in (``corrector.windows`` when trained; before it: every window)
        self.windows: tuple[str, ...] = tuple(meta.get("windows", CORRECTOR_WINDOWS))
        #: it acts in the first jump cycle only (``corrector.first_cycle_only`` when trained)
        self.first_cycle_only = bool(meta.get("first_cycle_only", False))

    def __call__(self, inp: CorrectorInput) -> np.ndarray:
        x = torch.as_tensor(obs_from_input(inp, self.extra_inputs, heading_frame=self.heading_frame))
        with torch.no_grad():
            u = action_mean(self.model.policy, x).numpy()
        return self.max_correction * np.clip(u, -1.0, 1.0)


def load_corrector(path: str | Path) -> NetworkCorrector:
    """Load a corrector folder written by ``jump train-corrector bc|rl`` (or its model.zip)."""
    from stable_baselines3 import PPO

    p = Path(path)
    d = p.parent if p.suffix == ".zip" else p
    if not (d / "model.zip").exists() or not (d / "meta.json").exists():
        raise JumpError(f"no corrector at {d} (model.zip / meta.json missing)")
    torch.set_num_threads(1)
    try:
        meta = json.loads((d / "meta.json").read_text())
    except (json.JSONDecodeError, UnicodeDecodeError):
        raise JumpError(f"{d / 'meta.json'}: not valid JSON") from None
    if meta.get("stage") not in ("bc", "rl") or "extra_inputs" not in meta:
        what = f"a {meta['phase']} expert" if "phase" in meta else "not a corrector"
        raise JumpError(f"{d}: {what}, expected a corrector folder (jump train-corrector bc|rl)")
    try:
        model = PPO.load(d / "model.zip", device="cpu")
    except Exception as exc:  # SB3 raises whatever zipfile, pickle or torch raise on a damaged file
        what = exc.__class__.__name__
        raise JumpError(f"{d / 'model.zip'}: not a readable SB3 corrector ({what})") from None
    want = obs_dim(bool(meta["extra_inputs"]))
    if model.observation_space.shape != (want,):
        raise JumpError(f"{d}: the network takes {model.observation_space.shape} inputs, meta says {want}")
    return NetworkCorrector(model, meta)


def make_corrector_ppo(env: Any, params: Params, seed: int) -> PPO:
    """SB3 PPO with the corrector network as its policy (``corrector.net``, ``corrector.rl.ppo``)."""
    p = params.corrector.rl.ppo
    return PPO(
        "MlpPolicy",
        env,
        **p.sb3_kwargs(),
        use_sde=p.use_sde,
        sde_sample_freq=p.sde_sample_freq,
        policy_kwargs=policy_kwargs(params.corrector.net),
        seed=seed,
        device="cpu",
        verbose=0,
    )
