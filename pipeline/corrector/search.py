"""A teacher found by search on copies of the simulation (the corrector issue's suggestion), for the
cycle's first push-off: the start's t31 window (``transitions.start_window``).

Why there: under Table 2 the landing is decided at touchdown by the horizontal CoM-foot offset
(hard switching: < 0.08 m settles 98 %, 0.08-0.16 m 52 %, > 0.16 m <= 8 %), and that offset is made
by the disturbed push-off; corrections in the flight or landing windows barely move it
(docs/experiments.md). So for each disturbed start, K candidate corrections (constant over the
start's window, which is active until takeoff) are tried on copies of the same start: the same
seed, so every copy starts identically and the controller is deterministic. The label is the
candidate with the best score (``corrector.search.score``; the zero correction on ties):

* ``offset``: the smallest CoM-foot offset at the first touchdown (a fall before it scores worst);
* ``success``: every candidate runs to its touchdown, then the zero candidate and the ``top_k`` of
  the smallest offset run the whole cycle (``corrector.search.max_steps``); the label is the
  completed cycle of the smallest offset, else the smallest offset. The offset is a proxy of the
  landing.
* ``success_zero``: as ``success``, but the zero correction wherever its own cycle completes (the
  smallest correction that does): the teacher completes the same cycles, and BC learns to leave
  alone the starts hard switching lands (docs/experiments.md, 2026-12-24, session 58).

On the robust chain the "success" oracle completes Table 2 0.793 of probe starts with top_k 5 (0.780
with 3, 0.817 with every candidate's cycle run, 0.713 with offset labels) for 1.4x the offset search's
time (every cycle run: ~7x; docs/experiments.md, 2026-12-21).

The labelled frames are written as a LeRobot dataset
(``data/search/start``, one episode per start, ``teacher.correction`` = the label) for BC.

Candidates: 0 and a grid over the hip pitch and hip roll (j3, j4) of ``corrector.search.grid``
times ``max_correction`` (in units of the torque limits).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from pipeline.config import Params
from pipeline.control.composed import ComposedController, CorrectorInput, StepRecord
from pipeline.control.rollout import rollout
from pipeline.data import keys as K
from pipeline.task.disturbance import Disturbance

#: joints the candidates move (0-based): hip pitch j3, hip roll j4
SEARCH_JOINTS = (2, 3)


def candidates(params: Params) -> np.ndarray:
    """(K, 6) candidate corrections, the zero correction first."""
    grid = params.corrector.search.grid
    out = [np.zeros(6)]
    for combo in itertools.product(grid, repeat=len(SEARCH_JOINTS)):
        if any(combo):
            c = np.zeros(6)
            c[list(SEARCH_JOINTS)] = combo
            out.append(c * params.corrector.net.max_correction)
    return np.array(out)


def _start_only(offsets: np.ndarray) -> Callable[[CorrectorInput], np.ndarray]:
    """A corrector that adds ``offsets[i]`` (n, 6) to env i while its start's window is active."""

    def corr(inp: CorrectorInput) -> np.ndarray:
        a = np.zeros((len(inp.state), 6))
        a[inp.start] = offsets[inp.env[inp.start]]
        return a

    return corr


#: a score's penalty for a candidate whose cycle failed (m; more than any touchdown offset)
FAIL_PENALTY = 10.0


def candidate_outcomes(
    experts: dict[int, Any],
    params: Params,
    *,
    seed: int,
    num_envs: int,
    disturbance: Disturbance,
    top_k: int = 0,
) -> tuple[np.ndarray, np.ndarray]:
    """Every candidate on copies of the starts (seed, env): the touchdown CoM-foot offset (K, n), and
    whether the cycle completed (K, n), run for the zero candidate and for each start's ``top_k``
    candidates of the smallest offset (False for the others; all False with ``top_k`` 0)."""
    cand = candidates(params)
    n = num_envs
    run = lambda offsets, until_cycle: _run_candidate(  # noqa: E731
        experts, params, seed, n, offsets, disturbance, until_cycle
    )
    off = np.stack([run(np.repeat(c[None], n, 0), False).offset for c in cand])
    win = np.zeros(off.shape, bool)
    if top_k:
        ar = np.arange(n)
        for k in (np.zeros(n, np.int64), *np.argsort(off, axis=0, kind="stable")[:top_k]):
            win[k, ar] = run(cand[k], True).success
    return off, win


def search_outcomes(
    experts: dict[int, Any],
    params: Params,
    *,
    seed: int,
    num_envs: int,
    disturbance: Disturbance,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`candidate_outcomes` as ``corrector.search`` asks, and every candidate's score, lower is
    better: (off, win, score), each (K, n). "offset": the score is the touchdown CoM-foot offset (inf
    where it fell first; ``win`` all False); "success": the same plus :data:`FAIL_PENALTY` unless the
    cycle completed (run for the zero candidate and the ``top_k`` of the smallest offset);
    "success_zero": as "success", and the zero candidate scores -inf wherever its cycle completed."""
    sc = params.corrector.search
    top_k = sc.top_k if sc.score != "offset" else 0
    off, win = candidate_outcomes(
        experts, params, seed=seed, num_envs=num_envs, disturbance=disturbance, top_k=top_k
    )
    return off, win, candidate_scores(off, win, sc.score)


def candidate_scores(off: np.ndarray, win: np.ndarray, score: str) -> np.ndarray:
    """(K, n) each candidate's score, lower is better, from its touchdown offset ``off`` (K, n) and
    whether its cycle completed ``win`` (K, n; candidate 0 is the zero correction), as
    ``corrector.search.score`` (:data:`pipeline.config.names.SEARCH_SCORES`) says."""
    if score == "offset":
        return off
    out = off + FAIL_PENALTY * ~win
    if score == "success_zero":
        out[0, win[0]] = -np.inf
    return out


def oracle_offsets(
    experts: dict[int, Any],
    params: Params,
    *,
    seed: int,
    num_envs: int,
    disturbance: Disturbance,
) -> np.ndarray:
    """(n, 6) the best candidate of each start (seed, env), found on copies of the same starts
    (the first minimum: the zero correction on ties)."""
    _, _, scores = search_outcomes(experts, params, seed=seed, num_envs=num_envs, disturbance=disturbance)
    return candidates(params)[np.argmin(scores, axis=0)]


def teacher_corrector(
    experts: dict[int, Any], params: Params, *, seed: int, num_envs: int, disturbance: Disturbance
) -> Callable[[CorrectorInput], np.ndarray]:
    """The whole teacher as a corrector (``jump evaluate --variant teacher``): the search label in the
    start's window (searched on copies of these very starts), the ramp label after real switches."""
    offsets = oracle_offsets(experts, params, seed=seed, num_envs=num_envs, disturbance=disturbance)
    start = _start_only(offsets)
    return lambda inp: inp.teacher + start(inp)


def _run_candidate(
    experts: dict[int, Any],
    params: Params,
    seed: int,
    num_envs: int,
    offsets: np.ndarray,
    disturbance: Disturbance,
    until_cycle: bool,
) -> CandidateProbe:
    ctl = ComposedController(
        experts, params, num_envs=num_envs, seed=seed, disturbance=disturbance, corrector=_start_only(offsets)
    )
    probe = CandidateProbe(num_envs, params.env.foot_contact_eps, until_cycle=until_cycle)
    rollout(ctl, [probe], max_steps=params.corrector.search.max_steps if until_cycle else 200)
    return probe


class CandidateProbe:
    """Each env's horizontal CoM-foot distance at its first touchdown (inf where it fell first) and,
    with ``until_cycle``, whether its jump cycle then completed (:meth:`ComposedController.cycle_done`);
    an env is finished at its touchdown (or, with ``until_cycle``, at its cycle's end) or fall."""

    def __init__(self, n: int, eps: float, *, until_cycle: bool = False) -> None:
        self.offset = np.full(n, np.inf)
        self.touched = np.zeros(n, bool)
        self.success = np.zeros(n, bool)
        self.finished = np.zeros(n, bool)
        self.eps = eps
        self.until_cycle = until_cycle

    def update(self, ctl: ComposedController, r: StepRecord) -> None:
        live = ~self.finished
        td = live & ~self.touched & ctl.landed & (ctl.sim.foot_min_z() < self.eps) & ~r.fall
        self.offset[td] = np.linalg.norm(ctl.sim.kinematics().com_foot_xy()[td], axis=1)
        self.touched |= td
        failed = live & (r.fall | r.blowup)
        if self.until_cycle:
            won = live & ctl.cycle_done(r)
            self.success |= won
            self.finished |= won | failed
        else:
            self.finished |= td | failed

    def done(self) -> np.ndarray:
        return self.finished


def search_labels(
    experts: dict[int, Any],
    params: Params,
    *,
    starts: int,
    seed: int,
    num_envs: int = 100,
    progress: Callable[[int, int], None] | None = None,
) -> tuple[list[dict[str, np.ndarray]], dict[str, Any]]:
    """Search every start of ``starts`` (batches of ``num_envs``, seeds ``seed``, ``seed + 1``, ...)
    and return its start-window frames as episodes (feature key -> (T, ...) array) with the best
    candidate as ``teacher.correction``, plus a report (mean offset with and without the label)."""
    cand = candidates(params)
    disturbance = Disturbance.table2(tuple(params.corrector.rl.disturb_scale))
    success_scored = params.corrector.search.score != "offset"
    episodes: list[dict[str, np.ndarray]] = []
    zero_off, best_off, zero_win, best_win, chosen = [], [], [], [], []
    batches = -(-starts // num_envs)
    for b in range(batches):
        s = seed + b
        off, win, scores = search_outcomes(
            experts, params, seed=s, num_envs=num_envs, disturbance=disturbance
        )
        best = np.argmin(scores, axis=0)  # first minimum: the zero candidate on ties
        ar = np.arange(num_envs)
        zero_off.append(off[0])
        best_off.append(off[best, ar])
        zero_win.append(win[0])
        best_win.append(win[best, ar])
        chosen.append(best)
        episodes += _frames(experts, params, s, num_envs, cand[best], disturbance)
        if progress is not None:
            progress(b + 1, batches)
    episodes = episodes[:starts]
    z, bo = np.concatenate(zero_off)[:starts], np.concatenate(best_off)[:starts]
    report = {
        "starts": starts,
        "seed": seed,
        "candidates": int(len(cand)),
        "grid": list(params.corrector.search.grid),
        "touchdown_offset_median_zero": float(np.median(z)),
        "touchdown_offset_median_best": float(np.median(bo)),
        "share_below_0.08m_zero": float((z < 0.08).mean()),
        "share_below_0.08m_best": float((bo < 0.08).mean()),
        "share_zero_label": float((np.concatenate(chosen)[:starts] == 0).mean()),
    }
    if success_scored:  # only then: an offset-scored search keeps its report
        report.update(
            score=params.corrector.search.score,
            share_success_zero=float(np.concatenate(zero_win)[:starts].mean()),
            share_success_best=float(np.concatenate(best_win)[:starts].mean()),
        )
    return episodes, report


def _frames(
    experts: dict[int, Any], params: Params, seed: int, n: int, offsets: np.ndarray, disturbance: Disturbance
) -> list[dict[str, np.ndarray]]:
    """Run the labelled starts once and keep the frames while each start's window is active."""
    ctl = ComposedController(
        experts, params, num_envs=n, seed=seed, disturbance=disturbance, corrector=_start_only(offsets)
    )
    probe = StartWindowProbe(n, offsets, params.env.control_dt)
    rollout(ctl, [probe], max_steps=int(ctl.window_steps[0]) + 1)  # the window closes by then
    eps = []
    for b in probe.buf:
        if b[K.STATE]:
            b[K.DONE][-1] = True
            eps.append({k: np.asarray(v) for k, v in b.items()})
    return eps


class StartWindowProbe:
    """The frames of each env while its start's window is active (it closes at takeoff, or at a fall);
    the label is the env's offset. Done when every env's window has closed."""

    def __init__(self, n: int, offsets: np.ndarray, dt: float) -> None:
        self.buf: list[dict[str, list]] = [{k: [] for k in K.FEATURES} for _ in range(n)]
        self.open = np.ones(n, bool)
        self.offsets = offsets
        self.dt = dt

    def update(self, ctl: ComposedController, rec: StepRecord) -> None:
        act = ctl.start_window(rec.active) & self.open
        self.open &= act
        for i in np.flatnonzero(act):
            b = self.buf[i]
            b[K.STATE].append(rec.state[i])
            b[K.S_SWITCH].append(rec.s_switch[i, 0])
            b[K.TIME_SINCE_SWITCH].append(rec.win_step[i, 0] * self.dt)
            b[K.ACTION].append(rec.a_final[i])
            b[K.A_OUT].append(rec.a_out[i, 0])
            b[K.A_IN].append(rec.a_in[i, 0])
            b[K.A_DIFF].append(rec.a_diff[i, 0])
            b[K.A_SELECT].append(rec.a_select[i])
            b[K.TEACHER].append(self.offsets[i])
            b[K.REWARD].append(rec.reward[i])
            b[K.TRANSITION_ID].append(0)
            b[K.DONE].append(False)
            b[K.COMPLETE].append(True)
        self.open &= ~(rec.fall | rec.blowup)

    def done(self) -> np.ndarray:
        return ~self.open


def write_search_dataset(
    out_root: Path, episodes: list[dict[str, np.ndarray]], report: dict[str, Any]
) -> Path:
    import json

    from pipeline.data.datasets import feature_table, write_dataset

    desc = "\n".join(
        [
            "Search-based teacher labels for the cycle's first push-off (the start's t31 window of a",
            "one-legged robot's jump, MuJoCo), under Table 2 disturbances x U(corrector.rl.disturb_scale).",
            "",
            f"- starts (episodes): {len(episodes)}, seed {report['seed']} (+1 per batch of envs)",
            f"- candidates: {report['candidates']} constant corrections of j3, j4 (grid {report['grid']} x",
            "  max_correction); label = the one with the smallest CoM-foot offset at the first touchdown"
            + (" among those whose cycle completed (else of all)" if "share_success_best" in report else "")
            + (
                "; the zero correction wherever its own cycle completed"
                if report.get("score") == "success_zero"
                else ""
            ),
            f"- touchdown CoM-foot offset, median: {report['touchdown_offset_median_zero']:.3f} m without a",
            f"  correction, {report['touchdown_offset_median_best']:.3f} m with the label",
            *(
                [
                    f"- cycles completed: {report['share_success_zero']:.2f} without a correction, "
                    f"{report['share_success_best']:.2f} with the label"
                ]
                if "share_success_best" in report
                else []
            ),
            "- frames: while the start's window is active (until takeoff)",
            "",
            feature_table(),
        ]
    )
    return write_dataset(
        out_root,
        "start",
        episodes,
        task="cycle start: push-off under disturbance, search-labelled correction",
        description=desc,
        replace=True,
        extra_files={"search.json": json.dumps(report, indent=2)},
    )
