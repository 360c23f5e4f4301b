"""The one rollout loop: step a :class:`~pipeline.control.composed.ComposedController` and let
probes record what they need.

Every consumer of the composed controller (the evaluation, the harvest, the search teacher, the
push-off's chain bank, ``jump rollout``) runs this loop with its own probe; the RL corrector env
(pipeline/corrector/env.py) calls the same ``observe`` / ``apply`` step with PPO's action in between.
A change to how the controller is stepped (a push, a sensor delay, a respawn rule) is made here once.

A probe is any object with::

    update(ctl, rec) -> None     # after each control step; rec is that step's StepRecord
    done() -> bool | np.ndarray | None  # True (or all-True per env) once it needs no more
                                        # steps; None: no say (it rides along)

Probes update in the order given, after the step and before envs that fell are respawned.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Protocol

import numpy as np

from pipeline.control.composed import ComposedController, StepRecord


class Probe(Protocol):
    def update(self, ctl: ComposedController, rec: StepRecord) -> None: ...

    def done(self) -> bool | np.ndarray | None: ...


def rollout(
    ctl: ComposedController,
    probes: Sequence[Probe],
    *,
    max_steps: int,
    respawn: bool = False,
    on_step: Callable[[int], None] | None = None,
) -> int:
    """Step ``ctl`` until every probe with a say is done, or ``max_steps`` control steps have run.

    Args:
        ctl: the controller, already reset (its current state is step 0).
        probes: see the module docstring; when none has a say, runs ``max_steps`` steps.
        max_steps: upper bound on control steps.
        respawn: restart envs that fell or blew up at their next start (the harvest); otherwise
            they are held dead (the controller's own rule).
        on_step: called with the number of steps taken so far, after the probes.

    Returns:
        the number of control steps taken.
    """
    for step in range(1, max_steps + 1):
        rec = ctl.step()
        for p in probes:
            p.update(ctl, rec)
        if respawn:
            ctl.respawn(np.flatnonzero(rec.fall | rec.blowup))
        if on_step is not None:
            on_step(step)
        votes = [d for d in (p.done() for p in probes) if d is not None]
        if votes and all(np.all(v) for v in votes):
            return step
    return max_steps


class Trajectory:
    """Records named per-step arrays, ``fields[name](ctl, rec) -> array``, copied each step.
    It has no say in when the rollout ends (it rides along with another probe, or runs ``max_steps``)."""

    def __init__(self, fields: dict[str, Callable[[ComposedController, StepRecord], Any]]) -> None:
        self.fields = fields
        self.frames: dict[str, list[np.ndarray]] = {k: [] for k in fields}

    def update(self, ctl: ComposedController, rec: StepRecord) -> None:
        for k, f in self.fields.items():
            self.frames[k].append(np.array(f(ctl, rec)))

    def done(self) -> None:
        return None

    def arrays(self) -> dict[str, np.ndarray]:
        """name -> (T, ...) stacked frames."""
        return {k: np.stack(v) for k, v in self.frames.items()}


def record_fields(*names: str) -> dict[str, Callable[[ComposedController, StepRecord], Any]]:
    """:class:`Trajectory` fields that read StepRecord attributes by name (``qpos``: the simulation's
    joint positions after the step)."""

    def field(name: str) -> Callable[[ComposedController, StepRecord], Any]:
        if name == "qpos":
            return lambda ctl, rec: ctl.sim.qpos
        return lambda ctl, rec: getattr(rec, name)

    return {n: field(n) for n in names}


class SwitchLog:
    """Every switch of the rollout as (step, env, transition index) rows; no say in the end."""

    def __init__(self) -> None:
        self.rows: list[tuple[int, int, int]] = []
        self.step = 0

    def update(self, ctl: ComposedController, rec: StepRecord) -> None:
        for i in np.flatnonzero(rec.switched >= 0):
            self.rows.append((self.step, int(i), int(rec.switched[i])))
        self.step += 1

    def done(self) -> None:
        return None
