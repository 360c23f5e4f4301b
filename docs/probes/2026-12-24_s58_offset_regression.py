"""Session 58 probe: can a network predict every candidate's touchdown offset from the start (the search keeps
25 offsets per start; the label keeps one)? Offline, no simulation.

Inputs: the corrector's inputs on the first frame of each searched start (the label has not acted yet), from
SEARCH_ROOT (any labelling of seeds 50000-50039); targets: OUT/outcomes/<seed>.npz's offsets (25, n), capped at
0.5 m (a fall before touchdown is inf). Split by start as ``train_bc`` does. A small MLP regresses the 25 offsets;
on the held-out starts: the true offset of the candidate it picks (argmin of its prediction) against no
correction and the search's best, and how often its pick completes the cycle where that is known.

Usage: python docs/probes/2026-12-24_s58_offset_regression.py SEARCH_ROOT OUT PARAMS
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import torch

from pipeline.config import load_params
from pipeline.corrector.bc import load_frames, split_by_episode

CAP = 0.5


def main(search: Path, out: Path, params_path: Path) -> None:
    params = load_params(params_path)
    f = load_frames([search / "start"], params)["start"]
    _, val = split_by_episode({"start": f}, params.corrector.bc.val_fraction, params.seed)
    ep = f["episode"]
    first = np.r_[True, ep[1:] != ep[:-1]]
    x, held = f["x"][first], val["start"][first]
    z = [np.load(out / "outcomes" / f"{params.corrector.search.seed + b}.npz") for b in range(40)]
    off = np.concatenate([a["off"] for a in z], 1).T  # (n, 25)
    win = np.concatenate([a["win"] for a in z], 1).T
    assert len(off) == len(x), (len(off), len(x))
    y = np.minimum(off, CAP)
    mu, sd = x[~held].mean(0), np.where(x[~held].std(0) < 1e-3, 1, x[~held].std(0))
    xt = torch.as_tensor((x - mu) / sd, dtype=torch.float32)
    yt = torch.as_tensor(y, dtype=torch.float32)
    torch.manual_seed(0)
    net = torch.nn.Sequential(torch.nn.Linear(x.shape[1], 128), torch.nn.ELU(), torch.nn.Linear(128, 128),
                              torch.nn.ELU(), torch.nn.Linear(128, y.shape[1]))
    opt = torch.optim.Adam(net.parameters(), lr=1e-3, weight_decay=1e-4)
    tr = np.flatnonzero(~held)
    for epoch in range(300):
        perm = np.random.default_rng(epoch).permutation(tr)
        for i in range(0, len(perm), 128):
            b = perm[i:i + 128]
            loss = ((net(xt[b]) - yt[b]) ** 2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
    with torch.no_grad():
        p = net(xt[held]).numpy()
    yh, wh = y[held], win[held]
    r = np.arange(len(yh))
    pick = p.argmin(1)
    print(f"held-out starts {held.sum()}: val MSE {((p - yh) ** 2).mean():.5f}, predict-the-mean "
          f"{((yh - y[~held].mean(0)) ** 2).mean():.5f}")
    print(f"touchdown offset median: zero {np.median(yh[:, 0]):.3f}, the regression's pick "
          f"{np.median(yh[r, pick]):.3f}, the search's best {np.median(yh.min(1)):.3f} m")
    for name, sel in (("zero completes", wh[:, 0]), ("zero fails", ~wh[:, 0])):
        known = wh[sel][:, :].any(1)
        print(f"{name} ({sel.sum()}): pick is zero {np.mean(pick[sel] == 0):.3f}; pick's offset < zero's "
              f"{np.mean(yh[sel][r[:sel.sum()], pick[sel]] < yh[sel][:, 0]):.3f}; known to complete "
              f"{np.mean(wh[sel][r[:sel.sum()], pick[sel]]):.3f} (some candidate known to: {known.mean():.3f})")


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3]))
