"""Training the corrector: behaviour cloning here (:func:`train_bc`), PPO fine-tuning in
:mod:`pipeline.corrector.rl`. Both write a corrector folder::

    model.zip     SB3 PPO (the corrector network, pipeline/corrector/net.py), opened by PPO.load
    meta.json     stage, max_correction, extra_inputs, seeds, sizes, (BC) validation losses
    curve.csv     BC: one row per epoch; RL: one row per PPO update
    vecnormalize.pkl  RL: the reward normalisation (the corrector's inputs are normalised inside it)
    timing.json   wall time and steps/s (.dvcignore'd)
    checkpoint/   RL: the latest resume point, while training

**BC** fits the deterministic output u to clip(teacher.correction / max_correction, -1, 1) (MSE) on
the frames of the three datasets, a torch DataLoader over them (read with ``datasets``), windows
(episodes) split into train and validation by ``corrector.bc.val_fraction`` per dataset. The input
normalisation (mean, std of the training inputs) is stored in the network.

**RL** continues from the BC weights with PPO (``corrector.rl.ppo``), on disturbed starts.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch

from pipeline.config import CORRECTOR_WINDOWS, TRANSITIONS, Params
from pipeline.corrector.env import CorrectorEnv
from pipeline.corrector.net import action_mean, make_corrector_ppo
from pipeline.corrector.obs import corrector_obs
from pipeline.data import keys as K
from pipeline.errors import JumpError
from pipeline.io.artifacts import (
    TIMING_FILE,
    save_model,
    write_curve,
    write_into,
)
from pipeline.task.disturbance import NOMINAL

BC_FIELDS = ("epoch", "train_loss", "val_loss", *(f"val_loss/{t}" for t in (*TRANSITIONS, "start")))


def corrector_meta(params: Params, stage: str, seed: int, **extra: Any) -> dict[str, Any]:
    """The meta of a corrector folder. ``windows`` (where it acts) only when not every window and
    ``first_cycle_only`` only when set: the correctors trained before them keep their meta."""
    net = params.corrector.net
    wins = params.corrector.windows
    return {
        **({"windows": list(wins)} if tuple(wins) != CORRECTOR_WINDOWS else {}),
        **({"first_cycle_only": True} if params.corrector.first_cycle_only else {}),
        "stage": stage,
        "sb3_algo": "PPO",
        "seed": seed,
        "max_correction": net.max_correction,
        "extra_inputs": net.extra_inputs,
        "heading_frame": net.heading_frame,
        "transition_encoder": list(net.transition_encoder),
        "robot_encoder": list(net.robot_encoder),
        "action_model": list(net.action_model),
        **extra,
    }


def dataset_roots(data_root: Path, search_root: Path | None = None) -> list[Path]:
    """The BC datasets: ``data_root/{t31,t12,t23}`` and, when given, the search labels
    ``search_root/start`` (pipeline/corrector/search.py)."""
    roots = [Path(data_root) / t for t in TRANSITIONS]
    if search_root is not None:
        roots.append(Path(search_root) / "start")
    return roots


def load_frames(roots: list[Path], params: Params) -> dict[str, dict[str, np.ndarray]]:
    """Per dataset (keyed by its folder name): corrector inputs ``x`` (n, D), BC targets ``y`` (n, 6)
    and ``episode`` (n,), read with ``datasets`` from the LeRobot parquet files."""
    import datasets

    from pipeline.data.datasets import verify_dataset

    names = [Path(r).name for r in roots]
    if len(set(names)) < len(names):  # keyed by name: a second dataset of a name would replace the first
        raise JumpError(
            f"BC: two datasets share a folder name ({', '.join(map(str, roots))}); merge them into one"
        )
    datasets.disable_progress_bars()
    dt = params.env.control_dt
    net = params.corrector.net
    steps = np.array([round(params.transitions.windows[t] / dt) for t in TRANSITIONS])
    out = {}
    for root in roots:
        verify_dataset(root)
        files = sorted(str(p) for p in (root / "data").glob("*/*.parquet"))
        ds = datasets.load_dataset("parquet", data_files=files, split="train").with_format("numpy")
        col = lambda k, ds=ds: np.asarray(ds[k], np.float64)  # noqa: E731
        n = len(ds)
        tid = col(K.TRANSITION_ID).reshape(n).astype(np.int64)
        x = corrector_obs(
            col(K.A_DIFF),
            col(K.S_SWITCH),
            col(K.A_SELECT),
            col(K.STATE),
            tid,
            np.rint(col(K.TIME_SINCE_SWITCH).reshape(n) / dt),
            steps[tid],
            extra_inputs=net.extra_inputs,
            heading_frame=net.heading_frame,
        )
        y = np.clip(col(K.TEACHER) / net.max_correction, -1.0, 1.0).astype(np.float32)
        out[root.name] = {"x": x, "y": y, "episode": np.asarray(ds["episode_index"]).reshape(n)}
    return out


def split_by_episode(
    frames: dict[str, dict[str, np.ndarray]], val_fraction: float, seed: int
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Train / validation masks per transition: whole windows (episodes) go to one side."""
    rng = np.random.default_rng([seed, 1])
    train, val = {}, {}
    for t, f in frames.items():
        eps = np.unique(f["episode"])
        n_val = max(1, int(round(val_fraction * len(eps)))) if len(eps) > 1 else 0
        held = rng.choice(eps, size=n_val, replace=False)
        val[t] = np.isin(f["episode"], held)
        train[t] = ~val[t]
    return train, val


def train_bc(
    roots: list[Path],
    experts: dict[int, Any],
    params: Params,
    out_dir: Path,
    *,
    epochs: int,
    seed: int = 0,
    progress: Any = None,
) -> dict[str, Any]:
    """Behaviour cloning of the teacher label; writes the corrector folder ``out_dir``."""
    from torch.utils.data import DataLoader, TensorDataset

    if epochs <= 0:
        raise JumpError(f"epochs must be > 0, got {epochs}")
    torch.set_num_threads(1)
    t0 = time.perf_counter()
    cfg = params.corrector.bc
    windows = params.corrector.windows  # BC learns where the corrector acts (dataset t31: the hand-overs)
    roots = [Path(r) for r in roots if Path(r).name in windows]
    if not roots:
        raise JumpError(f"BC: no dataset of the corrector's windows ({', '.join(windows)})")
    frames = load_frames(roots, params)
    train_m, val_m = split_by_episode(frames, cfg.val_fraction, seed)
    xs = np.concatenate([f["x"][train_m[t]] for t, f in frames.items()])
    ys = np.concatenate([f["y"][train_m[t]] for t, f in frames.items()])
    mean = xs.mean(axis=0)
    std = xs.std(axis=0)
    std = np.where(std < 1e-3, 1.0, std)  # constant inputs (flags) pass through centred
    env = CorrectorEnv(experts, params, num_envs=2, seed=seed, disturbance=NOMINAL)
    model = make_corrector_ppo(env, params, seed)
    policy = model.policy
    policy.features_extractor.set_normalization(mean, std)
    params_to_fit = [
        *policy.features_extractor.parameters(),
        *policy.mlp_extractor.policy_net.parameters(),
        *policy.action_net.parameters(),
    ]
    opt = torch.optim.Adam(params_to_fit, lr=cfg.learning_rate, weight_decay=cfg.weight_decay)
    gen = torch.Generator().manual_seed(seed)
    loader = DataLoader(
        TensorDataset(torch.as_tensor(xs), torch.as_tensor(ys)),
        batch_size=cfg.batch_size,
        shuffle=True,
        generator=gen,
    )
    val = {
        t: (torch.as_tensor(f["x"][val_m[t]]), torch.as_tensor(f["y"][val_m[t]])) for t, f in frames.items()
    }

    def val_losses() -> dict[str, float]:
        with torch.no_grad():
            return {t: float(((action_mean(policy, x) - y) ** 2).mean()) for t, (x, y) in val.items()}

    #: the loss of a corrector that outputs 0 (hard switching), for scale
    zero = {t: float((y**2).mean()) for t, (_, y) in val.items()}

    rows: list[dict[str, Any]] = []
    for epoch in range(1, epochs + 1):
        policy.train()
        total, count = 0.0, 0
        for xb, yb in loader:
            loss = ((action_mean(policy, xb) - yb) ** 2).mean()
            if not torch.isfinite(loss):
                raise JumpError(f"BC: the training loss is {float(loss)} in epoch {epoch}; no model written")
            opt.zero_grad()
            loss.backward()
            opt.step()
            total += loss.item() * len(xb)
            count += len(xb)
        policy.eval()
        vl = val_losses()
        n_val = {t: len(v[0]) for t, v in val.items()}
        overall = sum(vl[t] * n_val[t] for t in vl) / max(sum(n_val.values()), 1)
        if not np.isfinite(overall):
            raise JumpError(f"BC: the validation loss is {overall} in epoch {epoch}; no model written")
        row = {"epoch": epoch, "train_loss": total / max(count, 1), "val_loss": overall}
        row.update({f"val_loss/{t}": v for t, v in vl.items()})
        rows.append(row)
        if progress is not None:
            progress(epoch, row)
    last = rows[-1]
    meta = corrector_meta(
        params,
        "bc",
        seed,
        epochs=epochs,
        train_frames=int(len(xs)),
        val_frames={t: int(v[0].shape[0]) for t, v in val.items()},
        val_loss=last["val_loss"],
        val_loss_per_transition={t: last[f"val_loss/{t}"] for t in frames},
        datasets=[str(r) for r in roots],
        val_loss_zero_per_transition=zero,
        train_loss=last["train_loss"],
        teacher_ramp_steps={t: int(v) for t, v in params.corrector.teacher.ramp_steps.items()},
    )
    wall = time.perf_counter() - t0

    def write(d: Path) -> None:
        save_model(model, d / "model.zip")
        (d / "meta.json").write_text(json.dumps(meta, indent=2) + "\n")
        write_curve(d / "curve.csv", rows, BC_FIELDS)
        (d / TIMING_FILE).write_text(json.dumps({"wall_s": round(wall, 2)}) + "\n")

    write_into(Path(out_dir), write)
    return {**meta, "wall_s": round(wall, 2)}
