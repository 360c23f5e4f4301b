"""Probe (session 42): is a Table 2 jump recoverable after a given point of the cycle, and by whom?

Runs the chain with hard switching on probe seeds (default 201 202 203) x 100 under Table 2 and keeps
each env's whole simulation + controller state at an event (``--at touchdown``: the 2 -> 3 switch;
``takeoff``: the 1 -> 2 switch; ``start``: the first step). From each snapshot, K exact copies go on
with the chain (hard switching, same guards and success rule as `jump evaluate`), copy 0 as is and
copies 1..K-1 with Gaussian noise on the actions of the phases from that event on (held for HOLD
control steps, sigma cycling over SIGMAS). The simulation is deterministic, so a copy that succeeds is
an action sequence that completes the cycle from that exact state: the best of K is a lower bound on
what any controller of those phases could do from there (an existence test, not a policy).

Usage (repo root): python docs/probes/2026-12-22_s42_oracle.py CONTROLLER_DIR [--at touchdown] [--k 128]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.control.composed import ComposedController
from pipeline.control.rollout import rollout
from pipeline.evaluation.matrix import CycleProbe
from pipeline.experts.policy import load_experts
from pipeline.task.disturbance import Disturbance

ARRAYS = ("phase", "t_phase", "win_step", "s_switch", "prev_action", "alive", "landed", "settled", "episode", "state")
EVENT_SWITCH = {"takeoff": 1, "touchdown": 2}
EVENT_PHASES = {"start": (1, 2, 3), "takeoff": (2, 3), "touchdown": (3,)}


class Touchdown:
    """At each env's first foot contact after the 2 -> 3 switch: the CoM - foot offset, the
    capture-point error (:meth:`Kinematics.capture_foot_xy`) and the CoM's horizontal velocity."""

    def __init__(self, ctl: ComposedController, eps: float) -> None:
        n = ctl.n
        self.eps = eps
        self.offset = np.full((n, 2), np.nan)
        self.cp = np.full((n, 2), np.nan)
        self.vel = np.full((n, 2), np.nan)

    def update(self, ctl, rec) -> None:
        m = (ctl.phase == 3) & ctl.alive & (ctl.sim.foot_min_z() < self.eps) & np.isnan(self.offset[:, 0])
        if m.any():
            kin = ctl.sim.kinematics().select(m)
            self.offset[m] = kin.com_foot_xy()
            self.cp[m] = kin.capture_foot_xy()
            self.vel[m] = kin.com_vel[:, :2]

    def done(self):
        return None


class Snap:
    """Records each env's state at its first ``event``; rides along a CycleProbe."""

    def __init__(self, ctl: ComposedController, event: str, steps: list[int]) -> None:
        n = ctl.n
        self.event, self.steps = event, steps
        self.rows = np.zeros((n, ctl.sim.batch.state.shape[1]))
        self.ctl_arrays = {k: np.zeros_like(getattr(ctl, k)) for k in ARRAYS}
        self.taken = np.zeros(n, bool)
        self.t = np.zeros(n)
        if event == "start":
            self._take(ctl, np.ones(n, bool))

    def _take(self, ctl: ComposedController, m: np.ndarray) -> None:
        self.rows[m] = ctl.sim.batch.state[m]
        for k in ARRAYS:
            self.ctl_arrays[k][m] = getattr(ctl, k)[m]
        self.t[m] = self.steps[0] * ctl.dt
        self.taken |= m

    def update(self, ctl, rec) -> None:
        self.steps[0] += 1
        if self.event != "start":
            self._take(ctl, (rec.switched == EVENT_SWITCH[self.event]) & ~self.taken & ctl.alive)

    def done(self):
        return None


class Alive:
    """Control steps each env ran before it finished (fell, or completed the cycle)."""

    def __init__(self, probe: CycleProbe) -> None:
        self.probe, self.steps = probe, np.zeros(len(probe.finished))

    def update(self, ctl, rec) -> None:
        self.steps += ~self.probe.finished

    def done(self):
        return None


class FootLift:
    """Highest foot clearance (lowest corner) of each env in its first landing after its first contact, m
    (a copy that completed its cycle goes on jumping: its next landing is not counted)."""

    def __init__(self, ctl: ComposedController, eps: float) -> None:
        self.eps = eps
        self.touched = np.zeros(ctl.n, bool)
        self.lift = np.zeros(ctl.n)

    def update(self, ctl, rec) -> None:
        z = ctl.sim.foot_min_z()
        land = (ctl.phase == 3) & ctl.alive & ~ctl.settled  # the first cycle's landing only
        self.touched |= land & (z < self.eps)
        m = land & self.touched
        self.lift[m] = np.maximum(self.lift[m], z[m])

    def done(self):
        return None


class Noisy(ComposedController):
    """Hard switching with held Gaussian noise (sigma per env) on the actions of ``phases``."""

    def setup(self, sigma: np.ndarray, hold: int, phases: tuple[int, ...], seed: int) -> None:
        self.sigma, self.hold, self.noisy_phases = sigma, hold, np.array(phases)
        self.rng = np.random.default_rng(seed)
        self.k = 0
        self.eps = np.zeros((self.n, 6))

    def setup_sequence(self, seq: np.ndarray, hold: int, phases: tuple[int, ...]) -> None:
        """Fixed noise: env i acts seq[i, k // hold] at its k-th step from here, (N, B, 6)."""
        self.seq, self.hold, self.noisy_phases, self.k = seq, hold, np.array(phases), 0
        self.sigma = None

    def _act(self, phase, states):
        out = super()._act(phase, states)
        if states.shape[0] == self.n and hasattr(self, "sigma"):
            if self.sigma is None:
                self.eps = self.seq[:, min(self.k // self.hold, self.seq.shape[1] - 1)]
            elif self.k % self.hold == 0:
                self.eps = self.rng.normal(size=(self.n, 6)) * self.sigma[:, None]
            self.k += 1
            out = out + np.where(np.isin(phase, self.noisy_phases)[:, None], self.eps, 0.0)
        return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("controller", type=Path)
    ap.add_argument("--at", default="touchdown", choices=list(EVENT_PHASES))
    ap.add_argument("--k", type=int, default=128)
    ap.add_argument("--sigmas", default="0.05,0.1,0.2,0.3")
    ap.add_argument("--hold", type=int, default=5)
    ap.add_argument("--seeds", default="201,202,203")
    ap.add_argument("--scale", type=float, default=1.0)
    ap.add_argument("--chunk", type=int, default=50, help="snapshots per batch")
    ap.add_argument("--failures-only", action="store_true", help="search only from the chain's failures")
    ap.add_argument("--cem", type=int, default=0, help="cross-entropy iterations (K samples each) instead of random noise")
    ap.add_argument("--cem-sigma", type=float, default=0.2)
    ap.add_argument("--moved", default="", help="with --at start --cem: replay the found sequences on starts "
                    "with Table 2 x scale (1 + eps), e.g. 0,1e-3,1e-2 (what survives a move of the start)")
    ap.add_argument("--save", type=Path, default=None, help="npz of per-env outcomes and touchdown figures")
    ap.add_argument("--params", type=Path, default=Path("params.yaml"))
    a = ap.parse_args()
    params = load_params(a.params)
    experts = load_experts(a.controller)
    sigmas = np.array([float(x) for x in a.sigmas.split(",")])
    max_time = params.evaluate.max_time
    dist = Disturbance.table2(a.scale) if a.scale > 0 else Disturbance()
    for seed in (int(s) for s in a.seeds.split(",")):
        t0 = time.time()
        ctl = ComposedController(experts, params, num_envs=100, seed=seed, disturbance=dist)
        probe = CycleProbe(ctl, params, cycles=1)
        snap = Snap(ctl, a.at, [0])
        td = Touchdown(ctl, params.env.foot_contact_eps)
        rollout(ctl, [probe, snap, td], max_steps=int(round(max_time / params.env.control_dt)))
        base = probe.success.copy()
        ids = np.flatnonzero(snap.taken & (~base if a.failures_only else True))
        best = np.zeros(100, bool)
        winners: dict[int, np.ndarray] = {}  # env -> the first successful offset sequence found
        hop = np.full(100, np.nan)  # foot lift in the landing of the first search success found
        repro = np.zeros(100, bool)
        by_sigma = np.zeros(len(sigmas))
        for lo in range(0, len(ids), a.chunk):
            part = ids[lo : lo + a.chunk]
            m, k = len(part), a.k
            src = np.repeat(part, k)
            left = max_time - snap.t[part].min()
            steps_left = int(round(left / params.env.control_dt)) + 1

            def fresh():
                c2 = Noisy(experts, params, num_envs=m * k, seed=seed, disturbance=dist)
                c2.sim.write_rows(np.arange(m * k), snap.rows[src])
                for key in ARRAYS:
                    getattr(c2, key)[:] = snap.ctl_arrays[key][src]
                return c2

            if a.cem:
                blocks = steps_left // a.hold + 1
                mu = np.zeros((m, blocks, 6))
                sd = np.full((m, blocks, 6), a.cem_sigma)
                found = np.zeros(m, bool)
                first = np.zeros(m, bool)
                rng = np.random.default_rng([seed, lo, 7])
                for it in range(a.cem):
                    z = rng.normal(size=(m, k, blocks, 6))
                    z[:, 0] = 0.0  # copy 0: the mean itself
                    seq = mu[:, None] + sd[:, None] * z
                    c2 = fresh()
                    c2.setup_sequence(seq.reshape(m * k, blocks, 6), a.hold, EVENT_PHASES[a.at])
                    p2 = CycleProbe(c2, params, cycles=1)
                    alive = Alive(p2)
                    fl = FootLift(c2, params.env.foot_contact_eps)
                    rollout(c2, [p2, alive, fl], max_steps=steps_left)
                    ok = p2.success.reshape(m, k)
                    new = ok.any(axis=1) & ~found
                    j = np.argmax(ok, axis=1)
                    hop[part[new]] = fl.lift.reshape(m, k)[new, j[new]]
                    for r in np.flatnonzero(new):
                        winners[int(part[r])] = seq[r, j[r]].copy()
                    if it == 0:
                        first = ok[:, 0].copy()
                    found |= ok.any(axis=1)
                    score = ok * 1e6 + alive.steps.reshape(m, k)
                    elite = np.argsort(-score, axis=1)[:, : max(k // 8, 2)]
                    el = np.take_along_axis(seq, elite[:, :, None, None], axis=1)
                    mu, sd = el.mean(axis=1), el.std(axis=1) + 0.02
                    print(f"  seed {seed} chunk {lo} cem it {it}: found {found.mean():.2f}", flush=True)
                best[part] = found
                repro[part] = first
                continue
            c2 = fresh()
            copy = np.tile(np.arange(k), m)
            sig = np.where(copy == 0, 0.0, sigmas[(copy - 1) % len(sigmas)])
            c2.setup(sig, a.hold, EVENT_PHASES[a.at], seed=[seed, lo])
            p2 = CycleProbe(c2, params, cycles=1)
            rollout(c2, [p2], max_steps=steps_left)
            ok = p2.success.reshape(m, k)
            best[part] = ok.any(axis=1)
            repro[part] = ok[:, 0]
            for j, s in enumerate(sigmas):
                by_sigma[j] += ok[:, 1:][:, ((np.arange(1, k) - 1) % len(sigmas)) == j].mean(axis=1).sum()
        if a.moved and a.at == "start" and winners:
            blocks = next(iter(winners.values())).shape[0]
            seqs = np.zeros((100, blocks, 6))
            for i, w in winners.items():
                seqs[i] = w
            for eps in (float(x) for x in a.moved.split(",")):
                c3 = Noisy(experts, params, num_envs=100, seed=seed, disturbance=Disturbance.table2(a.scale * (1 + eps)))
                c3.setup_sequence(seqs, a.hold, EVENT_PHASES["start"])
                p3 = CycleProbe(c3, params, cycles=1)
                rollout(c3, [p3], max_steps=int(round(max_time / params.env.control_dt)))
                z3 = Noisy(experts, params, num_envs=100, seed=seed, disturbance=Disturbance.table2(a.scale * (1 + eps)))
                p4 = CycleProbe(z3, params, cycles=1)
                rollout(z3, [p4], max_steps=int(round(max_time / params.env.control_dt)))
                print(f"  seed {seed} start moved by eps {eps:g}: found sequences {p3.success.mean():.2f} "
                      f"(of the recovered {p3.success[list(winners)].mean():.2f}); chain {p4.success.mean():.2f}",
                      flush=True)
        if a.moved and a.at != "start" and winners:
            blocks = max(w.shape[0] for w in winners.values())
            seqs = np.zeros((100, blocks, 6))
            for i, w in winners.items():
                seqs[i, : w.shape[0]] = w
            all_ids = np.flatnonzero(snap.taken)
            for eps in (float(x) for x in a.moved.split(",")):
                out_ok = []
                for zero in (False, True):
                    rows = snap.rows[all_ids].copy()
                    ctl.sim.rows_qpos_qvel(rows)[1][:] *= 1 + eps  # every velocity moved by eps of itself
                    c3 = Noisy(experts, params, num_envs=len(all_ids), seed=seed, disturbance=dist)
                    c3.sim.write_rows(np.arange(len(all_ids)), rows)
                    for key in ARRAYS:
                        getattr(c3, key)[:] = snap.ctl_arrays[key][all_ids]
                    c3.setup_sequence(np.zeros_like(seqs[all_ids]) if zero else seqs[all_ids], a.hold,
                                      EVENT_PHASES[a.at])
                    p3 = CycleProbe(c3, params, cycles=1)
                    left = max_time - snap.t[all_ids].min()
                    rollout(c3, [p3], max_steps=int(round(left / params.env.control_dt)) + 1)
                    out_ok.append(p3.success)
                rec = np.isin(all_ids, list(winners))
                print(f"  seed {seed} {a.at} velocities moved by eps {eps:g}: found sequences "
                      f"{out_ok[0].mean():.2f} (of the recovered {out_ok[0][rec].mean():.2f}); chain {out_ok[1].mean():.2f}",
                      flush=True)
        n_taken = len(ids)
        if a.save is not None:
            out = Path(f"{a.save}_{seed}.npz")
            np.savez(out, base=base, best=best, searched=np.isin(np.arange(100), ids), offset=td.offset,
                     cp=td.cp, vel=td.vel, fail_phase=probe.fail_phase, hop=hop)
        print(
            f"seed {seed} at {a.at}: searched {n_taken}/100; chain success {base.mean():.2f}; "
            f"copy-0 reproduces {np.mean(repro[ids] == base[ids]):.3f}; chain or search completes {(base | best).mean():.2f} "
            f"(of the chain's failures that reached it: {best[ids][~base[ids]].mean():.2f}); "
            f"search successes with a hop > 0.03 m: {(hop[np.isfinite(hop)] > 0.03).mean() if np.isfinite(hop).any() else float('nan'):.2f}; "
            f"mean success per sigma {dict(zip(sigmas.tolist(), np.round(by_sigma / max(n_taken, 1), 3).tolist()))}; "
            f"{time.time() - t0:.0f} s",
            flush=True,
        )


if __name__ == "__main__":
    main()
