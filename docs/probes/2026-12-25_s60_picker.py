"""Session 60 probe: a corrector that *chooses* among the search's candidates instead of regressing to one label.

Session 58 found that bc mostly knows *whether* a start needs a correction but rarely *which* (its nearest candidate is
the label on 0.24 of the corrected held-out starts), and that regressing all 25 touchdown offsets explains ~39 % of
their variance. Session 59's oracle probe found that labels known to 1 % of the start's error still complete ~0.91 of
Table 2: the shortfall of bc (~0.84) is learning, not chaos. Here the learner gets what the search knows of every start
(the 25 candidates' touchdown offsets and, for the zero candidate and the top 5 by offset, whether the cycle completed)
and picks one candidate at the start's first frame; that constant correction then acts over the start's window, as
the search's candidates act (open loop, as the labels do), then hard switching.

Data: the corrector's inputs on the first frame of each of session 58's 8000 searched starts (SEARCH/start, seeds
50000-50079 x 100, Table 2 x U(0, 1.5)) and their outcomes (OUTCOMES/<seed>.npz, (25, 100) ``off`` and ``win``).

Learners (each trained on the first N starts, judged on the last 1200, split by start):
* ``mlp``: a 2 x 256 MLP with 25 logits P(cycle completes | start, candidate) (BCE where known) and 25 capped touchdown
  offsets (MSE, an auxiliary head); the pick: zero where P(zero) >= tau, else the candidate of the largest P;
* ``linear``: the same two heads, linear in the inputs (logistic regression for the completions);
* ``knn``: the k nearest training starts (standardised inputs); each candidate's share of completed cycles among the
  neighbours where it was run; the same pick rule.
Offline figure: on held-out starts the pick's known outcome (zero and the top 5 were run; a pick outside them is
"unknown" and counted both ways). Then the chosen learner in simulation on fresh seeds (Table 2 x 1, seeds SEEDS x 100),
paired against hard switching and the release's rl corrector on the same starts.

Usage: python docs/probes/2026-12-25_s60_picker.py SEARCH OUTCOMES [offline] [sim SEED ...]
(session 60: /tmp/s58/search_zf8000 /tmp/s58/outcomes offline, then sim 3601 3602 3603)
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import torch

import pipeline.evaluation.matrix as matrix
from pipeline.config import load_params
from pipeline.corrector.bc import load_frames
from pipeline.corrector.obs import obs_from_input
from pipeline.corrector.search import candidates
from pipeline.task.disturbance import Disturbance

CAP = 0.5
HELD = 1200
TOP_K = 5
params = load_params(Path("params.yaml"))
torch.set_num_threads(1)


def load(search: Path, outcomes: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """x (n, D) first-frame inputs, off (n, 25), win (n, 25), known (n, 25)."""
    f = load_frames([search / "start"], params)["start"]
    ep = f["episode"]
    first = np.r_[True, ep[1:] != ep[:-1]]
    x = f["x"][first]
    files = sorted(outcomes.glob("*.npz"), key=lambda p: int(p.stem))
    z = [np.load(p) for p in files]
    off = np.concatenate([a["off"] for a in z], 1).T
    win = np.concatenate([a["win"] for a in z], 1).T
    assert len(off) == len(x), (len(off), len(x))
    known = np.zeros(off.shape, bool)
    known[:, 0] = True
    known[np.arange(len(off))[:, None], np.argsort(off, axis=1, kind="stable")[:, :TOP_K]] = True
    return x, off, win, known


class MLP:
    def __init__(
        self,
        x: np.ndarray,
        off: np.ndarray,
        win: np.ndarray,
        known: np.ndarray,
        *,
        epochs: int = 200,
        seed: int = 0,
        hidden: int = 256,
        wd: float = 1e-4,
    ) -> None:
        self.mu = x.mean(0)
        self.sd = np.where(x.std(0) < 1e-3, 1.0, x.std(0))
        xt = torch.as_tensor((x - self.mu) / self.sd, dtype=torch.float32)
        wt = torch.as_tensor(win, dtype=torch.float32)
        kt = torch.as_tensor(known, dtype=torch.float32)
        ot = torch.as_tensor(np.minimum(off, CAP), dtype=torch.float32)
        torch.manual_seed(seed)
        k = off.shape[1]
        self.net = (
            torch.nn.Sequential(
                torch.nn.Linear(x.shape[1], hidden),
                torch.nn.ELU(),
                torch.nn.Linear(hidden, hidden),
                torch.nn.ELU(),
                torch.nn.Linear(hidden, 2 * k),
            )
            if hidden
            else torch.nn.Linear(x.shape[1], 2 * k)
        )  # hidden 0: logistic / linear
        opt = torch.optim.Adam(self.net.parameters(), lr=1e-3, weight_decay=wd)
        bce = torch.nn.BCEWithLogitsLoss(reduction="none")
        n = len(x)
        for e in range(epochs):
            perm = np.random.default_rng([seed, e]).permutation(n)
            for i in range(0, n, 128):
                b = perm[i : i + 128]
                out = self.net(xt[b])
                lw = (bce(out[:, :k], wt[b]) * kt[b]).sum() / kt[b].sum()
                lo = ((out[:, k:] - ot[b]) ** 2).mean()
                loss = lw + lo
                opt.zero_grad()
                loss.backward()
                opt.step()
        self.k = k

    def p_win(self, x: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            out = self.net(torch.as_tensor((x - self.mu) / self.sd, dtype=torch.float32))
        return torch.sigmoid(out[:, : self.k]).numpy()


class KNN:
    def __init__(self, x: np.ndarray, win: np.ndarray, known: np.ndarray, *, k: int = 25) -> None:
        self.mu = x.mean(0)
        self.sd = np.where(x.std(0) < 1e-3, 1.0, x.std(0))
        self.x = (x - self.mu) / self.sd
        self.win, self.known, self.kk = win, known, k

    def p_win(self, x: np.ndarray) -> np.ndarray:
        q = (x - self.mu) / self.sd
        d = (q**2).sum(1)[:, None] + (self.x**2).sum(1)[None] - 2 * q @ self.x.T
        nn = np.argsort(d, axis=1)[:, : self.kk]
        w, kn = self.win[nn], self.known[nn]  # (m, k, 25)
        return (w.sum(1) + 0.5) / (kn.sum(1) + 1.0)  # a prior of 1/2 where seldom run


def pick(p: np.ndarray, tau: float) -> np.ndarray:
    best = p.argmax(1)
    return np.where(p[:, 0] >= tau, 0, best)


def offline(x, off, win, known) -> None:
    n = len(x)
    te = np.arange(n - HELD, n)
    r = np.arange(HELD)
    zero_rate = win[te, 0].mean()
    some = (win[te] & known[te]).any(1).mean()
    print(
        f"held-out {HELD} starts (Table 2 x U(0, 1.5)): zero completes {zero_rate:.3f}; some run candidate "
        f"completes {some:.3f}",
        flush=True,
    )
    for ntr in (1000, 2000, 4000, n - HELD):
        tr = np.arange(ntr)
        models = {
            "mlp": MLP(x[tr], off[tr], win[tr], known[tr]),
            "linear": MLP(x[tr], off[tr], win[tr], known[tr], hidden=0),
            "knn25": KNN(x[tr], win[tr], known[tr], k=25),
            "knn100": KNN(x[tr], win[tr], known[tr], k=100),
        }
        for name, m in models.items():
            p = m.p_win(x[te])
            auc0 = _auc(p[:, 0], win[te, 0])
            row = [f"N {ntr:5d} {name:6s} AUC(zero completes) {auc0:.3f}"]
            for tau in (0.3, 0.5, 0.7, 0.9):
                c = pick(p, tau)
                kn = known[te][r, c]
                w = win[te][r, c]
                lo, hi = (w & kn).mean(), (w | ~kn).mean()
                row.append(f"tau {tau}: changed {np.mean(c != 0):.3f} done {lo:.3f}-{hi:.3f}")
            print("; ".join(row), flush=True)


def _auc(score: np.ndarray, y: np.ndarray) -> float:
    o = np.argsort(score)
    rank = np.empty(len(score))
    rank[o] = np.arange(1, len(score) + 1)
    pos = y.astype(bool)
    return float((rank[pos].sum() - pos.sum() * (pos.sum() + 1) / 2) / max(pos.sum() * (~pos).sum(), 1))


def picker_corrector(model, tau: float, cand: np.ndarray):
    """Decide at each env's first frame of the start's window; hold that candidate over the window."""
    chosen: dict[int, np.ndarray] = {}
    net = params.corrector.net

    def corr(inp):
        a = np.zeros((len(inp.state), 6))
        idx = np.flatnonzero(inp.start)
        if idx.size:
            new = [i for i in idx if int(inp.env[i]) not in chosen]
            if new:
                obs = obs_from_input(inp, net.extra_inputs, heading_frame=net.heading_frame)[new]
                c = pick(model.p_win(obs), tau)
                for i, ci in zip(new, c):
                    chosen[int(inp.env[i])] = cand[ci]
            for i in idx:
                a[i] = chosen[int(inp.env[i])]
        return a

    return corr


def sim(x, off, win, known, seeds: list[int], tau: float) -> None:
    cand = candidates(params)
    model = MLP(x, off, win, known)
    real = matrix.make_corrector
    res: dict[str, list[np.ndarray]] = {"hard": [], "rl": [], "picker": []}
    for s in seeds:
        for v in ("hard", "rl"):
            matrix.make_corrector = real
            res[v].append(
                matrix.evaluate(
                    Path("models/chain"),
                    params,
                    variant=v,
                    episodes=100,
                    seed=s,
                    max_time=6.0,
                    disturbance=Disturbance.table2(1.0),
                    outcomes=True,
                    corrector_dir=Path("models/corrector/rl") if v == "rl" else None,
                )["success"]
            )
        corr = picker_corrector(model, tau, cand)
        matrix.make_corrector = lambda v, c, d, corr=corr: corr
        res["picker"].append(
            matrix.evaluate(
                Path("models/chain"),
                params,
                variant="bc",
                episodes=100,
                seed=s,
                max_time=6.0,
                disturbance=Disturbance.table2(1.0),
                outcomes=True,
            )["success"]
        )
        print(f"seed {s}: " + ", ".join(f"{k} {v[-1].mean():.2f}" for k, v in res.items()), flush=True)
    a = {k: np.concatenate(v).astype(int) for k, v in res.items()}
    for k in ("hard", "rl"):
        d = a["picker"] - a[k]
        print(f"picker (tau {tau}) vs {k}: {d.mean():+.3f} +- {d.std(ddof=1) / np.sqrt(d.size):.3f}")
    print("means: " + ", ".join(f"{k} {v.mean():.3f}" for k, v in a.items()))


if __name__ == "__main__":
    args = sys.argv[1:]
    data = load(Path(args[0]), Path(args[1]))
    if "offline" in args:
        offline(*data)
    if "sim" in args:
        i = args.index("sim")
        rest = args[i + 1 :]
        tau = float(rest[0].split("=")[1]) if rest and rest[0].startswith("tau=") else 0.5
        seeds = [int(a) for a in rest if not a.startswith("tau=")]
        sim(*data, seeds, tau)
