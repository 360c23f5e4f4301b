"""Harvest transition windows from the composed controller (hard switching) into one LeRobot
dataset per transition: exactly ``windows`` windows each (paper: 100 -> 2,000 / 5,000 / 10,000
frames for t31 / t12 / t23 at 0.01 s).

A window cut short by a fall (or a simulation blow-up), or by the same switch happening again
before it ended, is dropped and replaced by a later one; after a fall the env restarts from a fresh
push-off start. Windows of different transitions may overlap (the push-off is shorter than the
0.2 s t31 window): each runs its full length after its own switch. Windows are kept in the order
they complete (step, then env index), so the same seed gives the same datasets.
"""

from __future__ import annotations

import json
import shutil
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from pipeline.config import PHASE_NAMES, TRANSITION_PHASES, TRANSITIONS, Params
from pipeline.control.composed import ComposedController, StepRecord
from pipeline.control.rollout import rollout
from pipeline.data import keys as K
from pipeline.data.datasets import feature_table, write_dataset
from pipeline.errors import JumpError
from pipeline.experts.policy import load_experts

#: phase id -> the name a dataset card reads
PHASE_LABELS = {1: "push-off", 2: "flight", 3: "landing"}


class WindowProbe:
    """Collects each transition's full windows, frame by frame, from a rollout with respawn: a window
    cut short by a fall, a blow-up or the same switch again is dropped (``replaced``); the start's
    t31 window is no transition and is skipped. Done when every transition has ``windows``."""

    def __init__(self, ctl: ComposedController, *, windows: int, dt: float) -> None:
        self.windows = windows
        self.dt = dt
        self.kept: dict[str, list[dict[str, np.ndarray]]] = {t: [] for t in TRANSITIONS}
        self.replaced = dict.fromkeys(TRANSITIONS, 0)
        self.buf: list[list[dict[str, list] | None]] = [[None] * 3 for _ in range(ctl.n)]
        self.falls = self.blowups = 0

    def counts(self) -> dict[str, int]:
        return {t: len(v) for t, v in self.kept.items()}

    def done(self) -> bool:
        return all(len(self.kept[t]) >= self.windows for t in TRANSITIONS)

    def update(self, ctl: ComposedController, r: StepRecord) -> None:
        buf, kept, dt = self.buf, self.kept, self.dt
        ended = r.fall | r.blowup
        for i, t in zip(*np.nonzero(r.win_open), strict=True):
            if ctl.start_window(t, i):
                continue
            b = buf[i][t]
            k = int(r.win_step[i, t])
            if k == 0 and b is not None:  # the same switch again before its window ended: restart it
                self.replaced[TRANSITIONS[t]] += 1
                b = None
            if b is None:
                b = buf[i][t] = {key: [] for key in K.FEATURES}
            b[K.STATE].append(r.state[i])
            b[K.S_SWITCH].append(r.s_switch[i, t])
            b[K.TIME_SINCE_SWITCH].append(k * dt)
            b[K.ACTION].append(r.a_final[i])
            b[K.A_OUT].append(r.a_out[i, t])
            b[K.A_IN].append(r.a_in[i, t])
            b[K.A_DIFF].append(r.a_diff[i, t])
            b[K.A_SELECT].append(r.a_select[i])
            b[K.TEACHER].append(r.teacher[i, t])
            b[K.REWARD].append(r.reward[i])
            b[K.TRANSITION_ID].append(t)
            full = k + 1 == ctl.window_steps[t]
            b[K.DONE].append(full)
            b[K.COMPLETE].append(True)
            name = TRANSITIONS[t]
            if ended[i]:
                self.replaced[name] += 1
                buf[i][t] = None
            elif full:
                if len(kept[name]) < self.windows:
                    kept[name].append({key: np.asarray(v) for key, v in b.items()})
                buf[i][t] = None
        self.falls += int(r.fall.sum())
        self.blowups += int(r.blowup.sum())
        for i in np.flatnonzero(ended):
            buf[i] = [None] * 3


def collect_windows(
    experts: dict[int, Any],
    params: Params,
    *,
    windows: int = 100,
    num_envs: int = 100,
    seed: int = 0,
    max_steps: int = 20_000,
    progress: Callable[[dict[str, int]], None] | None = None,
) -> tuple[dict[str, list[dict[str, np.ndarray]]], dict[str, Any]]:
    """Roll the hard-switching controller until every transition has ``windows`` full windows.

    Returns ({tid: [episode dict]}, report with counts of replaced windows, falls, steps)."""
    ctl = ComposedController(experts, params, num_envs=num_envs, seed=seed)
    dt = params.env.control_dt
    probe = WindowProbe(ctl, windows=windows, dt=dt)

    def tick(step: int) -> None:
        if progress is not None and step % 20 == 0:
            progress(probe.counts())

    step = 0 if probe.done() else rollout(ctl, [probe], max_steps=max_steps, respawn=True, on_step=tick)
    if not probe.done():
        raise JumpError(
            f"harvest gave up after {max_steps} steps with windows {probe.counts()} (experts too weak?)"
        )
    kept, replaced, falls, blowups = probe.kept, probe.replaced, probe.falls, probe.blowups
    report = {
        "seed": seed,
        "num_envs": num_envs,
        "control_steps": step,
        "sim_seconds": step * dt,
        "falls": falls,
        "blowups": blowups,
        "windows": {t: len(v) for t, v in kept.items()},
        "frames": {t: int(sum(len(e[K.STATE]) for e in v)) for t, v in kept.items()},
        "replaced_windows": replaced,
    }
    return kept, report


#: timings in the harvest report: printed, but kept out of the datasets (an identical rerun must
#: write identical files, so DVC tells a real change from a clock)
CLOCK_KEYS = ("collect_s", "write_s")


def _unclocked(report: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in report.items() if k not in CLOCK_KEYS}


def _aside(out_root: Path, what: str) -> Path:
    """The sibling folder of ``out_root`` that holds the ``new`` set while it is written, or the
    ``old`` set while the new one is moved in (same file system: each move is one rename)."""
    return out_root.with_name(f".{out_root.name}.{what}")


COMPLETE = ".complete"  # marker: the new set in the staging folder is whole


def recover_harvest(out_root: Path) -> None:
    """Finish or undo a harvest that was killed: a whole new set waiting beside ``out_root``
    (its marker written) goes into place; else the old set comes back; leftovers are removed."""
    new, old = _aside(out_root, "new"), _aside(out_root, "old")
    if not out_root.exists():
        if (new / COMPLETE).exists():
            new.rename(out_root)
        elif old.exists():
            old.rename(out_root)
    elif new.exists():  # killed while the old root's other entries moved over: they go back
        for entry in new.iterdir():
            if entry.name not in TRANSITIONS and entry.name != COMPLETE and not entry.name.startswith("."):
                entry.rename(out_root / entry.name)
    (out_root / COMPLETE).unlink(missing_ok=True)
    for d in (new, old):
        shutil.rmtree(d, ignore_errors=True)


def _swap_in(new: Path, out_root: Path) -> None:
    """Replace ``out_root`` by the complete set in ``new`` with two renames; entries of the old
    root that are not datasets of this harvest move over first. A kill at any point leaves the old
    set or the new one, which :func:`recover_harvest` settles on the next run."""
    (new / COMPLETE).write_text("")
    if out_root.exists():
        for entry in out_root.iterdir():
            if entry.name not in TRANSITIONS and not (new / entry.name).exists():
                entry.rename(new / entry.name)
        old = _aside(out_root, "old")
        out_root.rename(old)
        new.rename(out_root)
        shutil.rmtree(old)
    else:
        new.rename(out_root)
    (out_root / COMPLETE).unlink()


def harvest(
    controller_dir: Path,
    out_root: Path,
    params: Params,
    *,
    windows: int = 100,
    num_envs: int = 100,
    seed: int = 0,
    replace: bool = False,
    progress: Callable[[str, dict[str, int]], None] | None = None,
) -> dict[str, Any]:
    """Collect the windows and write ``out_root/{t31,t12,t23}``; returns the harvest report.

    All or nothing: the three datasets are written into a folder beside ``out_root`` and swapped in
    together once all three are complete, so a crash or a kill leaves the old set or the new one
    (:func:`recover_harvest`, run first, settles a harvest killed during the swap)."""
    out_root = Path(out_root)
    recover_harvest(out_root)
    if not replace:
        for t in TRANSITIONS:
            if (out_root / t).exists():
                raise JumpError(f"dataset exists: {out_root / t} (pass --replace to overwrite it)")
    experts = load_experts(controller_dir)
    t0 = time.perf_counter()
    kept, report = collect_windows(
        experts,
        params,
        windows=windows,
        num_envs=num_envs,
        seed=seed,
        progress=None if progress is None else (lambda c: progress("collect", c)),
    )
    report["collect_s"] = time.perf_counter() - t0
    report["controller"] = str(controller_dir)
    report["experts"] = {PHASE_NAMES[n]: e.meta.get("params_hash") for n, e in experts.items()}
    t1 = time.perf_counter()
    staging = _aside(out_root, "new")
    shutil.rmtree(staging, ignore_errors=True)
    staging.mkdir(parents=True)
    try:
        _write_all(staging, kept, report, params, controller_dir, seed, num_envs, progress)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)  # the old set stays as it was
        raise
    _swap_in(staging, out_root)
    report["write_s"] = time.perf_counter() - t1
    return report


def _write_all(
    staging: Path,
    kept: dict[str, list[dict[str, np.ndarray]]],
    report: dict[str, Any],
    params: Params,
    controller_dir: Path,
    seed: int,
    num_envs: int,
    progress: Callable[[str, dict[str, int]], None] | None,
) -> None:
    """The three datasets, written into ``staging``."""
    for t in TRANSITIONS:
        a, b = TRANSITION_PHASES[t]
        desc = "\n".join(
            [
                f"Transition **{t}**: {PHASE_LABELS[a]} -> {PHASE_LABELS[b]} of a one-legged robot's jump "
                "(MuJoCo), harvested from the composed controller with hard switching (no corrector).",
                "",
                f"- windows (episodes): {report['windows'][t]}, frames: {report['frames'][t]} "
                f"({params.transitions.windows[t]} s at {1 / params.env.control_dt:.0f} Hz each)",
                f"- windows cut short by a fall and replaced: {report['replaced_windows'][t]} "
                "(every kept window is complete)",
                f"- seed: {seed}; envs: {num_envs}; source experts: {controller_dir} "
                f"(params hashes {report['experts']})",
                "- teacher: `teacher.correction` = (1 - k/R) a_diff at the k-th step after the switch while "
                f"k < R = {int(params.corrector.teacher.ramp_steps[t])} (corrector.teacher.ramp_steps), "
                "else 0: a short ramp from the outgoing to the incoming expert",
                "",
                feature_table(),
            ]
        )
        write_dataset(
            staging,
            t,
            kept[t],
            task=f"transition {t}: {PHASE_LABELS[a]} -> {PHASE_LABELS[b]}",
            description=desc,
            replace=True,
            extra_files={"harvest.json": json.dumps({**_unclocked(report), "transition": t}, indent=2)},
            progress=None if progress is None else (lambda i, t=t: progress(f"write {t}", {t: i})),
        )
