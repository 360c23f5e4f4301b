"""Probe (session 43): does a feedback landing keep what the session 42 search found? (distil, DAgger)

Session 42 (`2026-12-22_s42_oracle.py`) showed that from the release chain's own Table 2 touchdowns an
action sequence completing the cycle exists for 0.79 of the starts (the landing expert: 0.51). Here the
search's recoveries become labels for the landing:

``collect``  runs the chain (hard switching, Table 2) on collection seeds (never the matrix's 1/2/3 nor
             the probe's 201/202/203), snapshots every env at its 2 -> 3 switch, runs the CEM over held
             action offsets from each failure (as session 42), then replays every completed landing (the
             chain's own successes with no offset, the recovered failures with their found offsets) and
             keeps each landing step's raw state (22,) and the action acted (6,) as an (input, label) pair.
``train``    fine-tunes the controller's landing expert by behaviour cloning on those pairs (MSE of the
             policy mean to the label; the saved observation normalisation unchanged) and writes a
             controller folder with that landing (push-off and flight copied).
``eval``     the one-cycle chain success (hard switching) under Table 2 and nominal on probe seeds.
``linear``   CEM over a linear map from 8 touchdown features to one landing offset (or, ``--feedback N``,
             the same map recomputed from the current state every N landing steps), scored by the
             chain's success from the collection seeds' touchdowns; then judged on ``--eval-seeds``.

DAgger: ``collect`` with the trained controller labels the states *its* landing visits (the CEM now
searches offsets around the new landing), ``train`` on the union.

Usage (repo root):
  python docs/probes/2026-12-22_s43_distil.py collect models/release --seeds 301,302 --out /tmp/s43/d0
  python docs/probes/2026-12-22_s43_distil.py train models/release --data '/tmp/s43/d0_*.npz' --out /tmp/s43/c1
  python docs/probes/2026-12-22_s43_distil.py eval /tmp/s43/c1 --seeds 201,202,203
  python docs/probes/2026-12-22_s43_distil.py linear models/release --seeds 301,302,303 --k 24 --cem 10 \
      --cem-sigma 0.05 --out /tmp/s43/lin1   [--feedback 10 --init /tmp/s43/lin1.npy --cem 8]
"""

from __future__ import annotations

import argparse
import glob
import importlib.util
import shutil
import time
from pathlib import Path

import numpy as np
import torch

from pipeline.config import load_params
from pipeline.control.composed import ComposedController
from pipeline.control.rollout import rollout
from pipeline.evaluation.matrix import CycleProbe
from pipeline.experts.policy import load_expert, load_experts
from pipeline.task.disturbance import Disturbance

_spec = importlib.util.spec_from_file_location("s42", Path(__file__).with_name("2026-12-22_s42_oracle.py"))
s42 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(s42)
ARRAYS, Snap, Alive, Noisy, Touchdown = s42.ARRAYS, s42.Snap, s42.Alive, s42.Noisy, s42.Touchdown


class Landings:
    """Each env's first-cycle landing steps: raw state (22,) and the action acted (6,)."""

    def __init__(self, ctl: ComposedController) -> None:
        self.prev_alive = ctl.alive.copy()
        self.prev_settled = ctl.settled.copy()
        self.env, self.state, self.action = [], [], []

    def update(self, ctl, rec) -> None:
        m = (rec.phase == 3) & self.prev_alive & ~self.prev_settled
        if m.any():
            self.env.append(np.flatnonzero(m))
            self.state.append(rec.state[m].copy())
            self.action.append(rec.a_final[m].copy())
        self.prev_alive, self.prev_settled = ctl.alive.copy(), ctl.settled.copy()

    def done(self):
        return None


def restore(experts, params, snap, src, seed, dist) -> Noisy:
    c = Noisy(experts, params, num_envs=len(src), seed=seed, disturbance=dist)
    c.sim.write_rows(np.arange(len(src)), snap.rows[src])
    for key in ARRAYS:
        getattr(c, key)[:] = snap.ctl_arrays[key][src]
    return c


def collect(a, params) -> None:
    experts = load_experts(a.controller)
    dist = Disturbance.table2(a.scale)
    max_time = params.evaluate.max_time
    dt = params.env.control_dt
    a.out.parent.mkdir(parents=True, exist_ok=True)
    for seed in (int(s) for s in a.seeds.split(",")):
        t0 = time.time()
        n = a.n
        ctl = ComposedController(experts, params, num_envs=n, seed=seed, disturbance=dist)
        probe = CycleProbe(ctl, params, cycles=1)
        snap = Snap(ctl, "touchdown", [0])
        rollout(ctl, [probe, snap], max_steps=int(round(max_time / dt)))
        base = probe.success.copy()
        fails = np.flatnonzero(snap.taken & ~base)
        winners: dict[int, np.ndarray] = {}
        for lo in range(0, len(fails), a.chunk):
            part = fails[lo : lo + a.chunk]
            m, k = len(part), a.k
            src = np.repeat(part, k)
            steps_left = int(round((max_time - snap.t[part].min()) / dt)) + 1
            blocks = steps_left // a.hold + 1
            mu = np.zeros((m, blocks, 6))
            sd = np.full((m, blocks, 6), a.cem_sigma)
            found = np.zeros(m, bool)
            rng = np.random.default_rng([seed, lo, 7])
            for _ in range(a.cem):
                z = rng.normal(size=(m, k, blocks, 6))
                z[:, 0] = 0.0
                seq = mu[:, None] + sd[:, None] * z
                c2 = restore(experts, params, snap, src, seed, dist)
                c2.setup_sequence(seq.reshape(m * k, blocks, 6), a.hold, (3,))
                p2 = CycleProbe(c2, params, cycles=1)
                alive = Alive(p2)
                rollout(c2, [p2, alive], max_steps=steps_left)
                ok = p2.success.reshape(m, k)
                j = np.argmax(ok, axis=1)
                for r in np.flatnonzero(ok.any(axis=1) & ~found):
                    winners[int(part[r])] = seq[r, j[r]].copy()
                found |= ok.any(axis=1)
                score = ok * 1e6 + alive.steps.reshape(m, k)
                elite = np.argsort(-score, axis=1)[:, : max(k // 8, 2)]
                el = np.take_along_axis(seq, elite[:, :, None, None], axis=1)
                mu, sd = el.mean(axis=1), el.std(axis=1) + 0.02
        # replay every completed landing and keep its (state, action) pairs
        keep = np.flatnonzero(snap.taken & (base | np.isin(np.arange(n), list(winners))))
        blocks = max([w.shape[0] for w in winners.values()] + [1])
        seqs = np.zeros((len(keep), blocks, 6))
        for r, i in enumerate(keep):
            if int(i) in winners:
                w = winners[int(i)]
                seqs[r, : w.shape[0]] = w
        c3 = restore(experts, params, snap, keep, seed, dist)
        c3.setup_sequence(seqs, a.hold, (3,))
        p3 = CycleProbe(c3, params, cycles=1)
        rec = Landings(c3)
        rollout(c3, [p3, rec], max_steps=int(round((max_time - snap.t[keep].min()) / dt)) + 1)
        env = np.concatenate(rec.env)
        good = p3.success[env]  # a replay that does not reproduce is dropped
        env_id = keep[env]
        out = Path(f"{a.out}_{seed}.npz")
        np.savez(out, state=np.concatenate(rec.state)[good], action=np.concatenate(rec.action)[good],
                 env=env_id[good], recovered=np.isin(env_id[good], list(winners)), seed=seed)
        print(f"seed {seed}: chain {base.mean():.2f}; recovered {len(winners)}/{len(fails)} failures; "
              f"replays reproduce {p3.success.mean():.3f}; {good.sum()} pairs "
              f"({np.isin(env_id[good], list(winners)).sum()} from recoveries) -> {out}; {time.time() - t0:.0f} s",
              flush=True)


def train(a, params) -> None:
    files = sorted(f for pat in a.data.split(",") for f in glob.glob(pat))
    if not files:
        raise SystemExit(f"no data matches {a.data}")
    d = [np.load(f) for f in files]
    state = np.concatenate([x["state"] for x in d])
    action = np.concatenate([x["action"] for x in d])
    rec = np.concatenate([x["recovered"] for x in d])
    episode = np.concatenate([x["env"] + 1000 * int(x["seed"]) for x in d])
    ex = load_expert(a.controller / "landing", phase="landing")
    torch.manual_seed(a.seed)
    rng = np.random.default_rng(a.seed)
    eps_ids = np.unique(episode)
    val_eps = rng.choice(eps_ids, size=max(1, int(len(eps_ids) * a.val)), replace=False)
    val = np.isin(episode, val_eps)
    x = torch.as_tensor(ex.normalize(state))
    y = torch.as_tensor(action, dtype=torch.float32)
    w = torch.as_tensor(np.where(rec, a.w_rec, 1.0), dtype=torch.float32)
    pol = ex.model.policy
    pol.set_training_mode(True)
    opt = torch.optim.Adam(pol.parameters(), lr=a.lr)

    def loss_of(idx):
        mean = pol.get_distribution(x[idx]).distribution.mean
        t = y[idx]
        diff = mean - t
        free = ~(((t >= 0.999) & (diff > 0)) | ((t <= -0.999) & (diff < 0)))  # past the clip: no loss
        per = (diff.pow(2) * free).mean(dim=1)
        return per, (per * w[idx]).sum() / w[idx].sum()

    tr = np.flatnonzero(~val)
    vi = torch.as_tensor(np.flatnonzero(val))
    print(f"{len(files)} files, {len(state)} pairs ({rec.mean():.2f} from recoveries), {len(eps_ids)} episodes, "
          f"val {val.sum()}", flush=True)
    for ep in range(a.epochs):
        rng.shuffle(tr)
        for lo in range(0, len(tr), a.batch):
            idx = torch.as_tensor(tr[lo : lo + a.batch])
            _, loss = loss_of(idx)
            opt.zero_grad()
            loss.backward()
            opt.step()
        if ep % max(1, a.epochs // 5) == 0 or ep == a.epochs - 1:
            with torch.no_grad():
                per, _ = loss_of(vi)
                rv = torch.as_tensor(rec[val])
                ti = torch.as_tensor(tr[:20000])
                pt, _ = loss_of(ti)
                rt = torch.as_tensor(rec[tr[:20000]])
                print(f"  epoch {ep}: train mse own {pt[~rt].mean():.4f} recovered {pt[rt].mean():.4f}; "
                      f"val own {per[~rv].mean():.4f} recovered {per[rv].mean():.4f}", flush=True)
    pol.set_training_mode(False)
    if a.out.exists():
        shutil.rmtree(a.out)
    shutil.copytree(a.controller, a.out, ignore=shutil.ignore_patterns("*.mp4", "corrector*"))
    ex.model.save(a.out / "landing" / "model.zip")
    print(f"wrote {a.out}")


def evaluate(a, params) -> None:
    experts = load_experts(a.controller)
    max_steps = int(round(params.evaluate.max_time / params.env.control_dt))
    for name, dist, cycles in (("table2", Disturbance.table2(a.scale), 1), ("nominal", Disturbance(), 1),
                               ("five", Disturbance(), 5)):
        if name not in a.cells.split(","):
            continue
        out = []
        for seed in (int(s) for s in a.seeds.split(",")):
            ctl = ComposedController(experts, params, num_envs=a.n, seed=seed, disturbance=dist)
            p = CycleProbe(ctl, params, cycles=cycles)
            rollout(ctl, [p], max_steps=max_steps * cycles)
            out.append(p.success.mean())
        print(f"{a.controller} {name}: " + " ".join(f"{v:.2f}" for v in out) + f" (mean {np.mean(out):.3f})",
              flush=True)


FEATURE_SCALE = np.array([0.15, 0.15, 0.6, 0.6, 0.1, 0.1, 1.0, 1.0])


def features(c) -> np.ndarray:
    """(N, 8) heading-frame CoM - foot offset xy, CoM velocity xy, roll, pitch, roll and pitch rates of
    controller ``c``'s envs, over FEATURE_SCALE."""
    from pipeline.robot import state as S

    kin = c.sim.kinematics()
    st = c.state
    cs, sn = np.cos(st[:, S.YAW]), np.sin(st[:, S.YAW])

    def rot(v):
        return np.stack([cs * v[:, 0] + sn * v[:, 1], -sn * v[:, 0] + cs * v[:, 1]], axis=1)

    return np.concatenate([rot(kin.com_foot_xy()), rot(kin.com_vel[:, :2]), st[:, S.ROLL:S.PITCH + 1],
                           st[:, S.ANG_VEL.start:S.ANG_VEL.start + 2]], axis=1) / FEATURE_SCALE


class Residual(ComposedController):
    """Hard switching plus, in the landing, a linear feedback offset clip(W f(s) + b, -lim, lim) on
    :func:`features`, recomputed every ``hold`` steps; env i uses candidate ``which[i]`` of ``theta``."""

    def setup(self, theta: np.ndarray, which: np.ndarray, hold: int, lim: float) -> None:
        nf = len(FEATURE_SCALE)
        self.w = theta[:, : 6 * nf].reshape(-1, 6, nf)[which]
        self.b = theta[:, 6 * nf :][which]
        self.hold, self.lim, self.k = hold, lim, 0
        self.off = np.zeros((self.n, 6))

    def _act(self, phase, states):
        out = super()._act(phase, states)
        if states.shape[0] == self.n and hasattr(self, "w"):
            if self.k % self.hold == 0:
                self.off = np.clip(np.einsum("nij,nj->ni", self.w, features(self)) + self.b, -self.lim, self.lim)
            self.k += 1
            out = out + np.where((phase == 3)[:, None], self.off, 0.0)
        return out


def touchdowns(experts, params, seeds, dist, n):
    """Snapshots of the chain at each env's 2 -> 3 switch over ``seeds`` (n envs each): rows (M, nstate),
    controller arrays, touchdown features (M, 8), time and the chain's success."""
    dt = params.env.control_dt
    rows, arrays, feats, times, base = [], {k: [] for k in ARRAYS}, [], [], []
    for seed in seeds:
        ctl = ComposedController(experts, params, num_envs=n, seed=seed, disturbance=dist)
        probe = CycleProbe(ctl, params, cycles=1)
        snap = Snap(ctl, "touchdown", [0])
        rollout(ctl, [probe, snap], max_steps=int(round(params.evaluate.max_time / dt)))
        ids = np.flatnonzero(snap.taken)
        f = features(restore(experts, params, snap, ids, seed, dist))
        rows.append(snap.rows[ids])
        for k in ARRAYS:
            arrays[k].append(snap.ctl_arrays[k][ids])
        feats.append(f)
        times.append(snap.t[ids])
        base.append(probe.success[ids])
    return (np.concatenate(rows), {k: np.concatenate(v) for k, v in arrays.items()}, np.concatenate(feats),
            np.concatenate(times), np.concatenate(base))


def _tiled_run(c, params, td, reps):
    """Restore the touchdowns ``td`` tiled ``reps`` times into controller ``c`` (already set up) and run
    the rest of the cycle: (reps * M,) success and alive steps."""
    rows, arrays, _, times, _ = td
    c.sim.write_rows(np.arange(reps * len(rows)), np.tile(rows, (reps, 1)))
    for k in ARRAYS:
        getattr(c, k)[:] = np.concatenate([arrays[k]] * reps)
    p = CycleProbe(c, params, cycles=1)
    alive = Alive(p)
    rollout(c, [p, alive], max_steps=int(round((params.evaluate.max_time - times.min()) / params.env.control_dt)) + 1)
    return p.success, alive.steps


def run_offsets(experts, params, td, offsets, dist, reps):
    """Chain success of the touchdowns ``td`` tiled ``reps`` times, each copy acting its constant landing
    offset ``offsets`` (reps * M, 6): (reps * M,) success and alive steps."""
    c = Noisy(experts, params, num_envs=reps * len(td[0]), seed=0, disturbance=dist)
    c.setup_sequence(offsets[:, None, :], 10**6, (3,))
    return _tiled_run(c, params, td, reps)


def run_feedback(experts, params, td, theta, dist, hold, lim):
    """Chain success of the touchdowns ``td`` under each candidate of ``theta`` (P, dim) as a
    :class:`Residual` landing: (P * M,) success and alive steps (candidate-major)."""
    m, reps = len(td[0]), len(theta)
    c = Residual(experts, params, num_envs=reps * m, seed=0, disturbance=dist)
    c.setup(theta, np.repeat(np.arange(reps), m), hold, lim)
    return _tiled_run(c, params, td, reps)


def linear(a, params) -> None:
    """CEM over a linear map from the touchdown features to a constant landing offset,
    offset = clip(W f + b, -LIM, LIM), scored by the chain's success on the training seeds' touchdowns;
    then that map on the probe seeds (``--eval-seeds``), Table 2 and nominal."""
    experts = load_experts(a.controller)
    dist = Disturbance.table2(a.scale)
    seeds = [int(s) for s in a.seeds.split(",")]
    td = touchdowns(experts, params, seeds, dist, a.n)
    f = td[2]
    m, nf = f.shape
    dim = 6 * nf + 6
    rng = np.random.default_rng(a.seed)
    mu, sd = np.zeros(dim), np.full(dim, a.cem_sigma)
    if a.init is not None:
        mu = np.load(a.init)
    lim = a.limit
    fb = a.feedback > 0

    def run(theta, tdx, d):
        if fb:
            return run_feedback(experts, params, tdx, theta, d, a.feedback, lim)
        return run_offsets(experts, params, tdx, offsets_of(theta, tdx[2]), d, len(theta))

    def offsets_of(theta, feats):  # (P, dim), (M, nf) -> (P * M, 6)
        w = theta[:, : 6 * nf].reshape(-1, 6, nf)
        b = theta[:, 6 * nf :]
        return np.clip(np.einsum("pij,mj->pmi", w, feats) + b[:, None], -lim, lim).reshape(-1, 6)

    print(f"{m} touchdowns of seeds {seeds}; chain {td[4].mean():.3f} of them", flush=True)
    for it in range(a.cem):
        t0 = time.time()
        theta = mu + sd * rng.normal(size=(a.k, dim))
        theta[0] = mu
        ok, steps = run(theta, td, dist)
        score = ok.reshape(a.k, m).mean(1) + 1e-5 * steps.reshape(a.k, m).mean(1)
        el = theta[np.argsort(-score)[: max(a.k // 4, 2)]]
        print(f"  it {it}: mean's success {score[0]:.3f}; best {score.max():.3f}; {time.time() - t0:.0f} s", flush=True)
        mu, sd = el.mean(0), el.std(0) + 0.01
    np.save(a.out.with_suffix(".npy"), mu)
    for name, d in (("table2", dist), ("nominal", Disturbance())):
        out = []
        for s in (int(x) for x in a.eval_seeds.split(",")):
            tde = touchdowns(experts, params, [s], d, 100)
            ok0, _ = run_offsets(experts, params, tde, np.zeros((len(tde[0]), 6)), d, 1)
            ok, _ = run(mu[None], tde, d)
            out.append((ok0.sum() / 100, ok.sum() / 100))
        print(f"{name} on seeds {a.eval_seeds}: chain " + " ".join(f"{x:.2f}" for x, _ in out)
              + " -> with the map " + " ".join(f"{y:.2f}" for _, y in out), flush=True)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("cmd", choices=["collect", "train", "eval", "linear"])
    ap.add_argument("controller", type=Path)
    ap.add_argument("--seeds", default="301")
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--scale", type=float, default=1.0)
    ap.add_argument("--k", type=int, default=64)
    ap.add_argument("--cem", type=int, default=5)
    ap.add_argument("--cem-sigma", type=float, default=0.2)
    ap.add_argument("--hold", type=int, default=5)
    ap.add_argument("--chunk", type=int, default=60)
    ap.add_argument("--out", type=Path, default=Path("/tmp/s43/d0"))
    ap.add_argument("--data", default="")
    ap.add_argument("--epochs", type=int, default=30)
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--lr", type=float, default=1e-4)
    ap.add_argument("--w-rec", type=float, default=1.0, help="loss weight of the recoveries' pairs")
    ap.add_argument("--val", type=float, default=0.1, help="episodes held out")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--cells", default="table2,nominal")
    ap.add_argument("--eval-seeds", default="201,202,203")
    ap.add_argument("--feedback", type=int, default=0, help="linear: recompute the offset from the current "
                    "state every N steps of the landing (0: one offset from the touchdown)")
    ap.add_argument("--init", type=Path, default=None, help="linear: start the CEM mean from this .npy")
    ap.add_argument("--limit", type=float, default=0.6, help="linear: |offset| bound")
    ap.add_argument("--params", type=Path, default=Path("params.yaml"))
    a = ap.parse_args()
    params = load_params(a.params)
    {"collect": collect, "train": train, "eval": evaluate, "linear": linear}[a.cmd](a, params)


if __name__ == "__main__":
    main()
