"""The success rule of a jump chain, defined once (:class:`Survival`: the evaluation's
:class:`pipeline.evaluation.matrix.CycleProbe` counts with it), and judging a whole chain inside
training with it (:func:`chain_success`: the robust chain's hand-over race,
:func:`pipeline.experts.train._train_handover_leg`; the corrector's selection,
:class:`pipeline.corrector.rl.CorrectorOnValidation`): the composed chain of three experts (hard
switching or a corrector), and the share of envs that complete their jump cycles."""

from __future__ import annotations

from typing import Any

import numpy as np

from pipeline.config import CYCLE_SECONDS, Params
from pipeline.control.composed import ComposedController
from pipeline.control.rollout import rollout


class Survival:
    """Success over ``cycles`` jump cycles, per env of a rollout: an env has **succeeded** once it has
    completed ``cycles`` cycles (:meth:`ComposedController.cycle_done`: the t31 window after a 3 -> 1
    switch has run its full length) and **failed** when it falls or blows up before that; it is
    ``finished`` either way (a fall at the step that completes the last cycle still counts as a
    success). ``completed`` (n,) counts the cycles; done when every env is finished."""

    def __init__(self, n: int, cycles: int) -> None:
        self.cycles = cycles
        self.completed = np.zeros(n, np.int64)
        self.finished = np.zeros(n, bool)

    @property
    def success(self) -> np.ndarray:
        """(n,) bool: completed every cycle."""
        return self.completed >= self.cycles

    def update(self, ctl: Any, rec: Any) -> None:
        live = ~self.finished
        self.completed += live & ctl.cycle_done(rec)
        self.finished |= live & (rec.fall | rec.blowup | (self.completed >= self.cycles))

    def done(self) -> np.ndarray:
        return self.finished


def chain_success(experts: dict[int, Any], params: Params, **kw: Any) -> float:
    """The share of :func:`chain_outcomes` (its keyword arguments) that completed their cycles."""
    return float(chain_outcomes(experts, params, **kw).mean())


def chain_outcomes(
    experts: dict[int, Any],
    params: Params,
    *,
    disturbance: Any = None,
    cycles: int = 1,
    episodes: int = 100,
    seed: int = 0,
    corrector: Any = None,
) -> np.ndarray:
    """(episodes,) bool, per env of ``episodes`` (seed ``seed``): whether its composed chain (``experts``:
    {1: push-off, 2: flight, 3: landing}, hard switching or ``corrector``, ``disturbance`` on each start;
    None: nominal) completed ``cycles`` jump cycles without a fall: the matrix's success rule
    (``pipeline.evaluation.matrix``), for judging a chain (or a corrector) inside training; per env, so
    that two controllers on the same starts can be compared pair by pair."""
    kw = {} if disturbance is None else {"disturbance": disturbance}
    ctl = ComposedController(experts, params, num_envs=episodes, seed=seed, corrector=corrector, **kw)
    probe = Survival(episodes, cycles)
    rollout(ctl, [probe], max_steps=int(round(cycles * CYCLE_SECONDS / params.env.control_dt)))
    return probe.success.copy()
