"""Making start banks: run the upstream expert (or the whole chain, for the push-off's 3 -> 1
hand-overs) and keep the states where it hands over. What a bank file holds and how it is read:
:mod:`pipeline.envs.bank`."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from pipeline.config import CYCLE_SECONDS, Params
from pipeline.envs.bank import PREVIOUS_PHASE, StartBank, load_bank
from pipeline.errors import JumpError
from pipeline.robot import state as S
from pipeline.task.transitions import landing_prep

#: how the upstream expert is run to make a bank (fixed: changing them changes every bank)
BANK_ENVS = 1000
BANK_SEED = 12345


def handover_params(params: Params, phase: str, *, from_expert_noise: bool | None = None) -> Params:
    """The params the previous phase's expert runs under when it makes ``phase``'s start states:
    ``params`` itself, or with ``phases.<phase>.init.from_expert_noise`` false, the previous phase's
    start noise set to 0 where that phase itself starts from handover states (landing: the flight
    then starts exactly from the push-off expert's takeoffs, as in the composed chain). Push-off's
    randomised crouches are the root of the chain and keep their noise. ``from_expert_noise``, when
    given, overrides the params' flag (the chain bank)."""
    prev = PREVIOUS_PHASE[phase]
    cfg = params.phase(prev)
    noise = params.phase(phase).init.from_expert_noise if from_expert_noise is None else from_expert_noise
    if noise or not cfg.init.from_expert:
        return params
    return replace(
        params, phases=replace(params.phases, **{prev: replace(cfg, init=cfg.init.without_noise())})
    )


def handover_states(
    expert: Any,
    phase: str,
    params: Params,
    *,
    upstream_bank: np.ndarray | None = None,
    n: int = BANK_ENVS,
    seed: int = BANK_SEED,
) -> np.ndarray:
    """States (m, 22) in which ``expert`` (the previous phase's, loaded) hands over to ``phase``:
    for flight, the push-off expert's successful takeoffs; for landing, the flight expert's states
    when the 2 -> 3 guard fires (descending below ``transitions.landing_prep_height``, no fall).
    Runs n envs of the previous phase's episodes under ``params`` (starting from ``upstream_bank``
    when that phase has one). Deterministic for a seed."""
    from pipeline.envs.phase_env import BatchedJumpEnv

    prev = PREVIOUS_PHASE[phase]
    env = BatchedJumpEnv(prev, num_envs=n, params=params, seed=seed, start_bank=upstream_bank)
    obs = env.reset()
    active = np.ones(n, bool)
    got = np.zeros(n, bool)
    out = np.zeros((n, S.STATE_DIM))
    while active.any():
        obs, _, done, infos = env.step(expert.act(obs))
        if phase == "landing":
            m = active & ~done & ~got & landing_prep(obs, params.transitions)
            out[m], got[m] = obs[m], True
        for i in np.flatnonzero(active & done):
            if phase == "flight" and infos[i]["is_success"]:
                out[i], got[i] = infos[i]["terminal_observation"], True
        active &= ~done
    if got.sum() < 10:
        raise JumpError(f"the {prev} expert hands over in only {got.sum()} of {n} episodes")
    return out[got]


def make_bank(phase: str, params: Params, upstream_dir: str | Path | None = None) -> StartBank:
    """Run the upstream expert (``upstream_dir``, default ``phases.<phase>.init.from_expert``) and
    return ``phase``'s bank: the training starts under ``init.from_expert_noise`` and, for the
    landing, the chain's hand-overs too. The upstream expert's own bank (flight's, for the landing)
    is read from its folder."""
    from pipeline.experts.policy import load_expert

    if phase not in PREVIOUS_PHASE:
        raise JumpError(f"phase {phase!r} has no previous phase to start from")
    src = Path(upstream_dir or params.phase(phase).init.from_expert or "")
    prev = PREVIOUS_PHASE[phase]
    expert = load_expert(src)
    if expert.phase and expert.phase != prev:
        raise JumpError(f"{src} holds a {expert.phase} expert; the {phase} bank needs a {prev} one")
    up = load_bank(src).states if prev in PREVIOUS_PHASE else None  # the flight's own starts
    states = handover_states(expert, phase, handover_params(params, phase), upstream_bank=up)
    chain = None
    if phase == "landing":
        cp = handover_params(params, phase, from_expert_noise=False)
        chain = states if cp is params else handover_states(expert, phase, cp, upstream_bank=up)
    meta = {
        "phase": phase,
        "source_expert": str(src),
        "source_phase": prev,
        "source_params_hash": expert.meta.get("params_hash"),
        "from_expert_noise": params.phase(phase).init.from_expert_noise,
        "envs": BANK_ENVS,
        "seed": BANK_SEED,
        "states": int(len(states)),
        "chain_states": None if chain is None else int(len(chain)),
    }
    return StartBank(states, chain, meta)


class HandoverProbe:
    """The states in which each env's chain hands over 3 -> 1, its first ``cycles`` times (an env
    that falls hands over no more). Done when no live env has hand-overs left to give."""

    def __init__(self, n: int, cycles: int) -> None:
        self.got: list[np.ndarray] = []
        self.count = np.zeros(n, np.int64)
        self.cycles = cycles
        self.more = np.ones(n, bool)

    def update(self, ctl: Any, rec: Any) -> None:
        m = (rec.switched == 0) & ctl.alive & (self.count < self.cycles)
        if m.any():
            self.got.append(rec.next_state[m])
            self.count[m] += 1
        self.more = ctl.alive & (self.count < self.cycles)

    def done(self) -> bool:
        return not self.more.any()


def chain_handover_states(
    experts: dict[int, Any],
    params: Params,
    *,
    cycles: int = 1,
    n: int = BANK_ENVS,
    seed: int = BANK_SEED,
) -> np.ndarray:
    """States (m, 22) in which the composed chain (hard switching, nominal push-off starts) hands
    over from landing to push-off: the landing expert's states when the 3 -> 1 settle guard fires,
    in each of the first ``cycles`` jump cycles of n envs (an env that falls hands over no more).
    ``experts``: {1: push-off, 2: flight, 3: landing}. Deterministic for a seed."""
    from pipeline.control.composed import ComposedController
    from pipeline.control.rollout import rollout

    ctl = ComposedController(experts, params, num_envs=n, seed=seed)
    probe = HandoverProbe(n, cycles)
    rollout(ctl, [probe], max_steps=cycles * round(CYCLE_SECONDS / params.env.control_dt))
    got, count = probe.got, probe.count
    if count.sum() < 10:
        raise JumpError(f"the chain hands over 3 -> 1 in only {count.sum()} of {n * cycles} cycles")
    return np.concatenate(got)


def make_chain_bank(
    params: Params, pushoff: str | Path, flight: str | Path, landing: str | Path
) -> StartBank:
    """The push-off's bank (``repeat``): the chain of these three expert folders run for
    ``repeat.bank_cycles`` cycles, every 3 -> 1 hand-over kept (:func:`chain_handover_states`)."""
    from pipeline.experts.policy import load_expert

    dirs = {1: Path(pushoff), 2: Path(flight), 3: Path(landing)}
    experts = {k: load_expert(d) for k, d in dirs.items()}
    cycles = params.repeat.bank_cycles if params.repeat is not None else 1
    states = chain_handover_states(experts, params, cycles=cycles)
    meta = {
        "phase": "pushoff",
        "source_experts": {k: str(d) for k, d in dirs.items()},
        "source_phase": "landing",
        "source_params_hash": {k: e.meta.get("params_hash") for k, e in experts.items()},
        "cycles": cycles,
        "envs": BANK_ENVS,
        "seed": BANK_SEED,
        "states": int(len(states)),
        "chain_states": None,
    }
    return StartBank(states, None, meta)
