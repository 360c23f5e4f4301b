"""Probe (session 39): the candidate-outcome model of 2026-12-22_candidate_model.py with the touchdown
CoM-foot offset as a 2-d vector in the start's heading frame, not its norm (the norm folds a smooth
map; the vector may be learnable where the norm was not, 38 % of its variance).

Usage (repo root):
  python docs/probes/2026-12-22_candidate_vec.py data VEC.npz SEED0 BATCHES
  python docs/probes/2026-12-22_candidate_vec.py judge OUTCOMES.npz VEC.npz   # same seeds, same order
"""
import importlib.util
import sys
from pathlib import Path

import numpy as np
import torch
from torch import nn

spec = importlib.util.spec_from_file_location("cm", Path(__file__).with_name("2026-12-22_candidate_model.py"))
cm = importlib.util.module_from_spec(spec)
spec.loader.exec_module(cm)

from pipeline.control.composed import ComposedController  # noqa: E402
from pipeline.control.rollout import rollout  # noqa: E402
from pipeline.corrector.obs import obs_from_input  # noqa: E402
from pipeline.corrector.search import _start_only, candidates  # noqa: E402
from pipeline.experts.policy import load_experts  # noqa: E402
from pipeline.robot import state as S  # noqa: E402
from pipeline.task.disturbance import Disturbance  # noqa: E402

params = cm.params


class VecProbe:
    """Each env's CoM-foot vector (world) at its first touchdown; NaN where it fell first."""

    def __init__(self, n, eps):
        self.vec = np.full((n, 2), np.nan)
        self.finished = np.zeros(n, bool)
        self.eps = eps
        self.yaw = np.full(n, np.nan)

    def update(self, ctl, r):
        if np.isnan(self.yaw).all():
            self.yaw = r.state[:, S.YAW].copy()  # the first control step's state: the start
        live = ~self.finished
        td = live & ctl.landed & (ctl.sim.foot_min_z() < self.eps) & ~r.fall
        self.vec[td] = ctl.sim.kinematics().com_foot_xy()[td]
        self.finished |= td | (live & (r.fall | r.blowup))

    def done(self):
        return self.finished


def to_heading(vec, yaw):
    c, s = np.cos(yaw), np.sin(yaw)
    return np.stack([c * vec[..., 0] + s * vec[..., 1], -s * vec[..., 0] + c * vec[..., 1]], -1)


def make_data(path, seed0, batches):
    experts = load_experts(Path("models/chain"))
    d = Disturbance.table2(tuple(params.corrector.rl.disturb_scale))
    cand = candidates(params)
    V = []
    for b in range(batches):
        s = seed0 + b
        vs = []
        for c in cand:
            ctl = ComposedController(experts, params, num_envs=100, seed=s, disturbance=d,
                                     corrector=_start_only(np.repeat(c[None], 100, 0)))
            p = VecProbe(100, params.env.foot_contact_eps)
            rollout(ctl, [p], max_steps=200)
            vs.append(to_heading(p.vec, p.yaw))
        V.append(np.stack(vs, 1))  # (n, K, 2)
        print("batch", b, flush=True)
    np.savez(path, vec=np.concatenate(V))


class VModel(nn.Module):
    def __init__(self, n_in, k, mean, std):
        super().__init__()
        self.register_buffer("mean", torch.as_tensor(mean))
        self.register_buffer("std", torch.as_tensor(std))
        self.body = nn.Sequential(nn.Linear(n_in, 256), nn.ELU(), nn.Linear(256, 256), nn.ELU(), nn.Linear(256, 4 * k))
        self.k = k

    def forward(self, x):
        y = self.body((x - self.mean) / self.std)
        k = self.k
        return y[:, : 2 * k].reshape(-1, k, 2), y[:, 2 * k : 3 * k], y[:, 3 * k :]  # vec, fell logit, win logit


def train(x, vec, win, off, seed=0, epochs=300):
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    n = len(x)
    perm = rng.permutation(n)
    va, tr = perm[: n // 7], perm[n // 7 :]
    model = VModel(x.shape[1], vec.shape[1], x[tr].mean(0), x[tr].std(0) + 1e-6)
    opt = torch.optim.Adam(model.parameters(), lr=1e-3, weight_decay=1e-4)
    fell = np.isnan(vec[..., 0])
    X, Vt = torch.as_tensor(x), torch.as_tensor(np.nan_to_num(np.clip(vec, -0.4, 0.4)), dtype=torch.float32)
    F = torch.as_tensor(fell, dtype=torch.float32)
    W = torch.as_tensor(win, dtype=torch.float32)
    M = torch.as_tensor(cm.run_mask(off), dtype=torch.float32)
    bce = nn.BCEWithLogitsLoss(reduction="none")

    def loss(i):
        pv, pf, pw = model(X[i])
        keep = 1 - F[i]
        lv = (((pv - Vt[i]) ** 2).sum(-1) * keep).sum() / keep.sum()
        return lv, bce(pf, F[i]).mean(), (bce(pw, W[i]) * M[i]).sum() / M[i].sum()

    best = np.inf
    for ep in range(epochs):
        model.train()
        for bi in np.array_split(rng.permutation(tr), max(1, len(tr) // 128)):
            lv, lf, lw = loss(torch.as_tensor(bi))
            opt.zero_grad()
            (lv / 0.01 + lf + lw).backward()
            opt.step()
        model.eval()
        with torch.no_grad():
            v = sum(t.item() * w for t, w in zip(loss(torch.as_tensor(va)), (100, 1, 1)))
        if v < best:
            best, state, best_ep = v, {k: t.clone() for k, t in model.state_dict().items()}, ep
    model.load_state_dict(state)
    with torch.no_grad():
        lv, lf, lw = loss(torch.as_tensor(va))
        keep = ~fell[tr]
        mu = np.nanmean(np.where(keep[..., None], vec[tr], np.nan), axis=0)
        d = np.where(~fell[va][..., None], (np.clip(vec[va], -0.4, 0.4) - mu) ** 2, np.nan)
        base = np.nansum(d) / (~fell[va]).sum()
        pv, _, _ = model(X[va])
        po = np.linalg.norm(pv.numpy(), axis=-1)
        oo = np.minimum(off[va], cm.CAP)
        r2n = 1 - ((po - oo)[~fell[va]] ** 2).mean() / ((oo - oo[~fell[va]].mean())[~fell[va]] ** 2).mean()
    print(f"epoch {best_ep}: val vector mse {lv.item():.5f} (mean predictor {base:.5f}, "
          f"{1 - lv.item() / base:.0%} explained); norm of it: {r2n:.0%} of the norm's variance; "
          f"fell bce {lf.item():.3f}, success bce {lw.item():.3f}")
    return model


def choose(model, x):
    with torch.no_grad():
        pv, pf, pw = model(torch.as_tensor(x))
    po = np.linalg.norm(pv.numpy(), axis=-1) + 10.0 * (torch.sigmoid(pf).numpy() > 0.5)
    pw = torch.sigmoid(pw).numpy()
    m = cm.run_mask(po)
    return np.argmin(po + 10.0 * ~((pw > 0.5) & m) + 100.0 * ~m, axis=1)


def judge(out_path, vec_path):
    import pipeline.evaluation.matrix as matrix

    z, v = np.load(out_path), np.load(vec_path)
    n = len(v["vec"])
    x, off, win, vec = z["x"][:n], z["off"][:n], z["win"][:n], v["vec"]
    assert np.allclose(np.linalg.norm(vec, axis=-1)[~np.isnan(vec[..., 0])], off[~np.isnan(vec[..., 0])])
    model = train(x, vec, win, off)
    cand = candidates(params)
    cfg = params.corrector.net

    def make(variant, controller_dir, corrector_dir):
        chosen = {}

        def f(inp):
            a = np.array(inp.teacher, np.float64)
            first = inp.start & (inp.win_step == 0)
            if first.any():
                o = obs_from_input(inp, cfg.extra_inputs, heading_frame=cfg.heading_frame)
                for e, c in zip(inp.env[first], choose(model, o[first])):
                    chosen[int(e)] = c
            for i in np.flatnonzero(inp.start):
                a[i] = a[i] + cand[chosen[int(inp.env[i])]]
            return a

        return f

    matrix.make_corrector = make
    for name, kw in (("Table 2", {"disturbance": Disturbance.table2()}), ("nominal", {})):
        r = [matrix.evaluate(Path("models/chain"), params, variant="bc", episodes=100, seed=s, max_time=6.0, **kw)
             ["success_rate"] for s in (201, 202, 203)]
        print(f"vector model: {name} per seed {r} mean {np.mean(r):.3f}", flush=True)


if __name__ == "__main__":
    if sys.argv[1] == "data":
        make_data(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]))
    else:
        judge(sys.argv[2], sys.argv[3])
