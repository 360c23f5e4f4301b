"""Probe (session 39): a learned model of the search's outcomes, then the teacher's rule on its
predictions, as the start window's corrector (no retraining of BC/PPO).

BC regresses the search label, an argmin over 25 candidates (discontinuous in the start); the
session-38 probes showed it picks the wrong candidate (snapping its output to the grid did not help).
Here a network learns the smooth things instead: for each start (the corrector's input at the first
frame of the start's window) and each of the 25 candidates, the touchdown CoM-foot offset (all 25 are
known) and whether the cycle completes (known for the zero and the top-5 candidates, masked
elsewhere). The choice mimics the teacher: among the zero and the 5 of the smallest predicted offset,
the smallest predicted offset whose predicted success is > 0.5, else the smallest predicted offset.
It is held constant over the start's window; after real switches, the ramp label (as the teacher).

Usage (repo root):
  python docs/probes/2026-12-22_candidate_model.py data OUT.npz SEED0 BATCHES   # search outcomes
  python docs/probes/2026-12-22_candidate_model.py judge OUT.npz [OUT2.npz ...]  # train, judge 201-203
"""
import sys
from pathlib import Path

import numpy as np
import torch
from torch import nn

from pipeline.config import load_params
from pipeline.control.composed import ComposedController
from pipeline.control.rollout import rollout
from pipeline.corrector.obs import obs_from_input
from pipeline.corrector.search import candidate_outcomes, candidates
from pipeline.experts.policy import load_experts
from pipeline.task.disturbance import Disturbance

params = load_params(Path("params.yaml"))
net_cfg = params.corrector.net
CAP = 0.4  # m: offsets (inf where it fell first) capped for the regression


def start_obs(experts, seed, n, disturbance):
    """(n, obs_dim) the corrector's input at the first frame of each start's window."""
    out = np.full((n, 61 if net_cfg.extra_inputs else 56), np.nan, np.float32)

    def corr(inp):
        m = inp.start & (inp.win_step == 0)
        if m.any():
            o = obs_from_input(inp, net_cfg.extra_inputs, heading_frame=net_cfg.heading_frame)
            out[inp.env[m]] = o[m]
        return np.zeros((len(inp.state), 6))

    ctl = ComposedController(experts, params, num_envs=n, seed=seed, disturbance=disturbance, corrector=corr)

    class P:
        def update(self, c, r): pass
        def done(self): return np.zeros(n, bool)

    rollout(ctl, [P()], max_steps=2)
    return out


def make_data(path, seed0, batches):
    experts = load_experts(Path("models/chain"))
    d = Disturbance.table2(tuple(params.corrector.rl.disturb_scale))
    X, OFF, WIN = [], [], []
    for b in range(batches):
        s = seed0 + b
        off, win = candidate_outcomes(experts, params, seed=s, num_envs=100, disturbance=d, top_k=5)
        X.append(start_obs(experts, s, 100, d))
        OFF.append(off.T)
        WIN.append(win.T)
        print("batch", b, "seed", s, flush=True)
    np.savez(path, x=np.concatenate(X), off=np.concatenate(OFF), win=np.concatenate(WIN))


class Model(nn.Module):
    def __init__(self, n_in, k, mean, std):
        super().__init__()
        self.register_buffer("mean", torch.as_tensor(mean))
        self.register_buffer("std", torch.as_tensor(std))
        self.body = nn.Sequential(nn.Linear(n_in, 256), nn.ELU(), nn.Linear(256, 256), nn.ELU(), nn.Linear(256, 2 * k))
        self.k = k

    def forward(self, x):
        y = self.body((x - self.mean) / self.std)
        return y[:, : self.k], y[:, self.k :]  # offset (m), success logit


def run_mask(off):
    """(n, K) True for the zero candidate and the 5 of the smallest offset (where success is known)."""
    m = np.zeros(off.shape, bool)
    m[:, 0] = True
    idx = np.argsort(off, axis=1, kind="stable")[:, :5]
    np.put_along_axis(m, idx, True, axis=1)
    return m


def train(x, off, win, seed=0, epochs=300):
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    n = len(x)
    perm = rng.permutation(n)
    va, tr = perm[: n // 7], perm[n // 7 :]
    mean, std = x[tr].mean(0), x[tr].std(0) + 1e-6
    model = Model(x.shape[1], off.shape[1], mean, std)
    opt = torch.optim.Adam(model.parameters(), lr=1e-3, weight_decay=1e-4)
    X = torch.as_tensor(x)
    O = torch.as_tensor(np.minimum(off, CAP), dtype=torch.float32)
    W = torch.as_tensor(win, dtype=torch.float32)
    M = torch.as_tensor(run_mask(off), dtype=torch.float32)
    bce = nn.BCEWithLogitsLoss(reduction="none")

    def loss(i):
        po, pw = model(X[i])
        lo = ((po - O[i]) ** 2).mean()
        lw = (bce(pw, W[i]) * M[i]).sum() / M[i].sum()
        return lo, lw

    best, state = np.inf, None
    for ep in range(epochs):
        model.train()
        for bi in np.array_split(rng.permutation(tr), max(1, len(tr) // 128)):
            lo, lw = loss(torch.as_tensor(bi))
            opt.zero_grad()
            (lo / 0.01 + lw).backward()
            opt.step()
        model.eval()
        with torch.no_grad():
            lo, lw = loss(torch.as_tensor(va))
        v = lo.item() / 0.01 + lw.item()
        if v < best:
            best, state, best_ep = v, {k: t.clone() for k, t in model.state_dict().items()}, ep
    model.load_state_dict(state)
    with torch.no_grad():
        lo, lw = loss(torch.as_tensor(va))
        base = ((O[va] - O[tr].mean(0)) ** 2).mean().item()
    print(f"val offset mse {lo.item():.5f} (mean predictor {base:.5f}), success bce {lw.item():.3f}, epoch {best_ep}")
    # the choice on validation starts vs the teacher's label
    ch = choose(model, x[va])
    lab = teacher_label(off[va], win[va])
    print(f"val: choice = teacher label {np.mean(ch == lab):.3f}; true success of choice where known "
          f"{win[va][np.arange(len(va)), ch][run_mask(off[va])[np.arange(len(va)), ch]].mean():.3f}; "
          f"teacher label's {win[va][np.arange(len(va)), lab].mean():.3f}, zero's {win[va][:, 0].mean():.3f}")
    return model


def teacher_label(off, win):
    return np.argmin(off + 10.0 * ~win, axis=1)


def choose(model, x):
    with torch.no_grad():
        po, pw = model(torch.as_tensor(x))
    po, pw = po.numpy(), torch.sigmoid(pw).numpy()
    m = run_mask(po)
    score = po + 10.0 * ~((pw > 0.5) & m) + 100.0 * ~m
    return np.argmin(score, axis=1)


def judge(paths):
    import pipeline.evaluation.matrix as matrix

    d = [np.load(p) for p in paths]
    x, off, win = (np.concatenate([z[k] for z in d]) for k in ("x", "off", "win"))
    print("starts", len(x), "zero success", win[:, 0].mean(), "teacher label success",
          win[np.arange(len(x)), teacher_label(off, win)].mean())
    model = train(x, off, win)
    cand = candidates(params)

    def make(variant, controller_dir, corrector_dir):
        chosen = {}

        def f(inp):
            a = np.array(inp.teacher, np.float64)
            m = inp.start
            first = m & (inp.win_step == 0)
            if first.any():
                o = obs_from_input(inp, net_cfg.extra_inputs, heading_frame=net_cfg.heading_frame)
                for e, c in zip(inp.env[first], choose(model, o[first])):
                    chosen[int(e)] = c
            for i in np.flatnonzero(m):
                a[i] = a[i] + cand[chosen[int(inp.env[i])]]
            return a

        return f

    matrix.make_corrector = make
    from pipeline.evaluation.matrix import evaluate

    for name, kw in (("Table 2", {"disturbance": Disturbance.table2()}), ("nominal", {})):
        r = [evaluate(Path("models/chain"), params, variant="bc", episodes=100, seed=s, max_time=6.0, **kw)
             ["success_rate"] for s in (201, 202, 203)]
        print(f"candidate model: {name} per seed {r} mean {np.mean(r):.3f}", flush=True)


if __name__ == "__main__":
    if sys.argv[1] == "data":
        make_data(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]))
    else:
        judge(sys.argv[2:])
