"""Probe (session 39): does the candidate-outcome model (2026-12-22_candidate_model.py) learn more from
more starts? The same network trained on the first N training starts (a fixed validation set,
1/7 of the starts); validation share of the touchdown offset's variance explained, per N.

Usage (repo root): python docs/probes/2026-12-22_outcome_learning_curve.py OUTCOMES.npz [MORE.npz ...]
"""
import importlib.util
import sys
from pathlib import Path

import numpy as np
import torch

spec = importlib.util.spec_from_file_location("cm", Path(__file__).with_name("2026-12-22_candidate_model.py"))
cm = importlib.util.module_from_spec(spec)
spec.loader.exec_module(cm)

zs = [np.load(a) for a in sys.argv[1:]]
x = np.concatenate([z["x"] for z in zs])
off = np.minimum(np.concatenate([z["off"] for z in zs]), cm.CAP).astype(np.float32)
rng = np.random.default_rng(0)
perm = rng.permutation(len(x))
va, pool = perm[: len(x) // 7], perm[len(x) // 7 :]
base = ((off[va] - off[pool].mean(0)) ** 2).mean()
for n in (250, 500, 1000, 2000, 4000, len(pool)):
    tr = pool[:n]
    torch.manual_seed(0)
    m = cm.Model(x.shape[1], off.shape[1], x[tr].mean(0), x[tr].std(0) + 1e-6)
    opt = torch.optim.Adam(m.parameters(), lr=1e-3, weight_decay=1e-4)
    X, O = torch.as_tensor(x), torch.as_tensor(off)
    best = np.inf
    for ep in range(400):
        for bi in np.array_split(rng.permutation(tr), max(1, n // 128)):
            bi = torch.as_tensor(bi)
            loss = ((m(X[bi])[0] - O[bi]) ** 2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
        with torch.no_grad():
            v = ((m(X[va])[0] - O[va]) ** 2).mean().item()
        best = min(best, v)
    print(f"train starts {n}: val offset mse {best:.5f}, explained {1 - best / base:.0%}", flush=True)
