"""Session 58 probe: where bc trained on ``success_zero`` labels errs, on its own held-out searched starts.

bc (``corrector.search.score: success_zero``, 4000 starts) is no worse than hard switching but 0.12 below its
teacher on Table 2. Is it missing *which* starts need a correction (it outputs ~0 where the label is not zero),
or *which* correction (a correction, but another than the label)? No simulation: the validation episodes of the
search dataset (``train_bc``'s split), bc's output on each start's first frame, mapped to the nearest candidate.

Usage: python docs/probes/2026-12-24_s58_bc_errors.py SEARCH_ROOT BC_DIR PARAMS
(e.g. /tmp/s58/search_zf4000 /tmp/s58/bc_zf4000 /tmp/cand_t12/params.yaml)
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import torch
from stable_baselines3 import PPO

from pipeline.config import load_params
from pipeline.corrector.bc import load_frames, split_by_episode
from pipeline.corrector.net import action_mean
from pipeline.corrector.search import candidates


def main(search: Path, bc_dir: Path, params_path: Path) -> None:
    params = load_params(params_path)
    frames = load_frames([search / "start"], params)
    _, val = split_by_episode(frames, params.corrector.bc.val_fraction, params.seed)
    f, m = frames["start"], val["start"]
    ep = f["episode"]
    first = np.r_[True, ep[1:] != ep[:-1]] & m  # each held-out start's first frame
    policy = PPO.load(bc_dir / "model.zip", device="cpu").policy
    with torch.no_grad():
        u = action_mean(policy, torch.as_tensor(f["x"][first])).numpy()  # (n, 6) in units of max_correction
    cand = candidates(params) / params.corrector.net.max_correction  # (K, 6)
    y = f["y"][first]
    lab = np.abs(y[:, None] - cand[None]).max(-1).argmin(1)
    near = np.linalg.norm(u[:, None] - cand[None], axis=-1).argmin(1)
    need = lab != 0
    print(f"held-out starts {len(lab)}, labelled a correction {need.mean():.3f}")
    for name, sel in (("labelled zero", ~need), ("labelled a correction", need)):
        mag = np.linalg.norm(u[sel][:, [2, 3]], axis=1)
        print(f"{name} ({sel.sum()}): bc's nearest candidate is zero {np.mean(near[sel] == 0):.3f}, "
              f"the label {np.mean(near[sel] == lab[sel]):.3f}; |u_j3,j4| median {np.median(mag):.3f}, "
              f"p90 {np.quantile(mag, 0.9):.3f} (a grid step: 0.3)")


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3]))
