"""Start banks as data: the hand-over states the flight and landing episodes start from, as data.

The flight starts where the push-off expert takes off, the landing where the flight expert reaches
the 2 -> 3 guard; with ``repeat`` the push-off also starts where the chain's landing settles (the
3 -> 1 guard, :func:`make_chain_bank`), so it learns to jump again. Those states are made once,
by running the upstream expert, and stored beside the expert trained on them
(``<expert>/start_bank.npz``), so judging or re-running an expert needs its bank file, not the
upstream policy. The training stage writes the bank (:mod:`pipeline.experts.banks` makes it); the
release copies it.

A bank file holds::

    states         (m, 22)  the training starts (paper Eq. 2 layout, pipeline/robot/state.py)
    chain_states   (k, 22)  landing only: the composed chain's hand-overs (the flight flying from
                            exactly the push-off takeoffs, ``init.from_expert_noise: false``)
    meta           JSON: phase, source expert folder, its phase and params hash, n, seed, counts

The episode adds the phase's own ``init.*_noise`` to a bank state (:class:`pipeline.task.phases.PhaseTask`).
"""

from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from pipeline.errors import JumpError
from pipeline.robot import state as S

BANK_FILE = "start_bank.npz"


#: the phase whose expert hands over to each banked phase
PREVIOUS_PHASE = {"flight": "pushoff", "landing": "flight"}


#: the released experts (tracked in git): the default banks of the envs
RELEASE_DIR = Path(__file__).resolve().parents[2] / "models" / "release"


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
