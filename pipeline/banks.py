"""Start banks: the hand-over states the flight and landing episodes start from, as data.

The flight starts where the push-off expert takes off, the landing where the flight expert reaches
the 2 -> 3 guard; with ``repeat`` the push-off also starts where the chain's landing settles (the
3 -> 1 guard, :func:`make_chain_bank`), so it learns to jump again. Those states are made once,
by running the upstream expert, and stored beside the expert trained on them
(``<expert>/start_bank.npz``), so judging or re-running an expert needs its bank file, not the
upstream policy. The training stage writes the bank; the release copies it.

A bank file holds::

    states         (m, 22)  the training starts (paper Eq. 2 layout, pipeline/state.py)
    chain_states   (k, 22)  landing only: the composed chain's hand-overs (the flight flying from
                            exactly the push-off takeoffs, ``init.from_expert_noise: false``)
    meta           JSON: phase, source expert folder, its phase and params hash, n, seed, counts

The episode adds the phase's own ``init.*_noise`` to a bank state (:class:`pipeline.phases.PhaseTask`).
"""

from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from pipeline import state as S
from pipeline.config import Params
from pipeline.errors import JumpError

BANK_FILE = "start_bank.npz"
#: the phase whose expert hands over to each banked phase
PREVIOUS_PHASE = {"flight": "pushoff", "landing": "flight"}
#: the released experts (tracked in git): the default banks of the envs
RELEASE_DIR = Path(__file__).resolve().parents[1] / "models" / "release"
#: how the upstream expert is run to make a bank (fixed: changing them changes every bank)
BANK_ENVS = 1000
BANK_SEED = 12345


@dataclass(frozen=True)
class StartBank:
    """Start states of one phase: ``states`` (m, 22), ``chain_states`` (k, 22) or None, ``meta``."""

    states: np.ndarray
    chain_states: np.ndarray | None = None
    meta: dict[str, Any] = field(default_factory=dict)

    def save(self, path: Path) -> Path:
        """Write the bank atomically to ``path`` (a folder gets ``BANK_FILE``)."""
        path = Path(path)
        if path.suffix != ".npz":
            path = path / BANK_FILE
        path.parent.mkdir(parents=True, exist_ok=True)
        arrays = {"states": self.states, "meta": np.array(json.dumps(self.meta, sort_keys=True))}
        if self.chain_states is not None:
            arrays["chain_states"] = self.chain_states
        tmp = path.with_name(path.name + ".tmp.npz")
        np.savez(tmp, **arrays)
        tmp.replace(path)
        return path


def bank_path(expert_dir: str | Path) -> Path:
    p = Path(expert_dir)
    if p.suffix == ".npz":
        return p
    return (p.parent if p.suffix == ".zip" else p) / BANK_FILE


def load_bank(expert_dir: str | Path) -> StartBank:
    """The bank of the expert in ``expert_dir`` (or a ``.npz`` path). One-line error if missing."""
    path = bank_path(expert_dir)
    if not path.exists():
        raise JumpError(
            f"no start bank at {path} (flight and landing experts start from the states in it; "
            "it is written when the expert is trained)"
        )
    try:
        with np.load(path, allow_pickle=False) as z:
            states = np.asarray(z["states"], np.float64)
            chain = np.asarray(z["chain_states"], np.float64) if "chain_states" in z.files else None
            meta = json.loads(str(z["meta"])) if "meta" in z.files else {}
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
        raise JumpError(f"start bank {path} is unreadable ({exc.__class__.__name__}: {exc})") from None
    for name, a in (("states", states), ("chain_states", chain)):
        if a is not None and (a.ndim != 2 or a.shape[1] != S.STATE_DIM or not np.isfinite(a).all()):
            raise JumpError(f"start bank {path}: {name} must be finite, (m, {S.STATE_DIM}); got {a.shape}")
    if states.shape[0] == 0:
        raise JumpError(f"start bank {path}: no states (expected at least one row of {S.STATE_DIM})")
    return StartBank(states, chain, meta)


def release_bank(phase: str) -> StartBank:
    """The released expert's bank of ``phase`` (the envs' default)."""
    return load_bank(RELEASE_DIR / phase)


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
    from pipeline.env import BatchedJumpEnv

    prev = PREVIOUS_PHASE[phase]
    env = BatchedJumpEnv(prev, num_envs=n, params=params, seed=seed, start_bank=upstream_bank)
    obs = env.reset()
    active = np.ones(n, bool)
    got = np.zeros(n, bool)
    out = np.zeros((n, S.STATE_DIM))
    prep_h = params.transitions.landing_prep_height
    while active.any():
        obs, _, done, infos = env.step(expert.act(obs))
        if phase == "landing":
            m = active & ~done & ~got & (obs[:, S.H] < prep_h) & (obs[:, 3] < 0)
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
    from pipeline.experts import load_expert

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
    from pipeline.composed import ComposedController

    ctl = ComposedController(experts, params, num_envs=n, seed=seed)
    got: list[np.ndarray] = []
    count = np.zeros(n, np.int64)
    steps_per_cycle = round(6.0 / params.env.control_dt)  # the evaluation's 6 s per cycle
    for _ in range(cycles * steps_per_cycle):
        rec = ctl.step()
        m = (rec.switched == 0) & ctl.alive & (count < cycles)
        if m.any():
            got.append(rec.next_state[m])
            count[m] += 1
        if not (ctl.alive & (count < cycles)).any():
            break
    if count.sum() < 10:
        raise JumpError(f"the chain hands over 3 -> 1 in only {count.sum()} of {n * cycles} cycles")
    return np.concatenate(got)


def make_chain_bank(
    params: Params, pushoff: str | Path, flight: str | Path, landing: str | Path
) -> StartBank:
    """The push-off's bank (``repeat``): the chain of these three expert folders run for
    ``repeat.bank_cycles`` cycles, every 3 -> 1 hand-over kept (:func:`chain_handover_states`)."""
    from pipeline.experts import load_expert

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
