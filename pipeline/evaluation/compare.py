"""What changed, with its error: controllers compared on the same starts (``jump compare``).

Every entry (a chain of experts, a variant and, for bc / rl, a corrector folder) runs the same
episodes of each seed under one condition of the matrix (:data:`pipeline.evaluation.matrix.CONDITIONS`):
the starts depend only on the seed, so entry i and the first entry (the baseline) meet exactly the same
starts and their outcomes pair up. Per entry: the success rate of each seed, the mean over all
episodes and its binomial standard error sqrt(p (1 - p) / N). Against the baseline: the difference of
the means, its **paired** standard error std(d) / sqrt(N) over the per-episode differences
d in {-1, 0, +1} (smaller than the unpaired one where the two succeed on the same starts), and the
starts only the entry completes (``gained``) and only the baseline completes (``lost``).

This is the comparison the experiments of docs/experiments.md make by hand: judge a change on seeds
no training drew (the matrix's 1-3 and the sweep's 4-5 are the pipeline's own; e.g. 201, 202, 203),
more than one seed set, and read the difference against its error before believing it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pipeline.config import CYCLE_SECONDS, TRAINED_VARIANTS, VARIANTS, Params
from pipeline.errors import JumpError
from pipeline.evaluation.matrix import CONDITIONS, evaluate, parse_windows


@dataclass(frozen=True)
class Entry:
    """One controller of a comparison: ``controller`` (pushoff/, flight/, landing/), ``variant``
    (:data:`VARIANTS`) and, for bc / rl, ``corrector`` (None: ``<controller>/corrector/<variant>``)."""

    label: str
    controller: Path
    variant: str = "hard"
    corrector: Path | None = None
    #: the windows its trained corrector acts in (``evaluate.corrector_windows`` for this entry; None:
    #: the params' own)
    windows: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        if self.variant not in VARIANTS:
            raise JumpError(
                f"{self.label}: unknown variant {self.variant!r}; expected one of {', '.join(VARIANTS)}"
            )
        if self.windows is not None and self.variant not in TRAINED_VARIANTS:
            raise JumpError(
                f"{self.label}: corrector windows are for a trained corrector (bc, rl), not {self.variant}"
            )
        if not self.label:
            raise JumpError("an entry needs a label (LABEL=CONTROLLER)")


def parse_entry(spec: str) -> Entry:
    """``[LABEL=]CONTROLLER[:VARIANT[:CORRECTOR[:WINDOWS]]]`` -> :class:`Entry` (the label defaults to
    the whole spec; WINDOWS as :func:`pipeline.evaluation.matrix.parse_windows`). E.g.
    ``release=models/release:rl``, ``probe=/tmp/chain``, ``models/chain:bc:/tmp/bc``,
    ``all=models/release:rl::all`` (its default corrector, acting in all of its windows)."""
    label, sep, rest = spec.partition("=")
    if not sep:
        label, rest = spec, spec
    parts = rest.split(":")
    if len(parts) > 4 or not parts[0]:
        raise JumpError(f"entry {spec!r}: expected [LABEL=]CONTROLLER[:VARIANT[:CORRECTOR[:WINDOWS]]]")
    controller = Path(parts[0])
    variant = parts[1] if len(parts) > 1 and parts[1] else "hard"
    corrector = Path(parts[2]) if len(parts) > 2 and parts[2] else None
    windows = parse_windows(parts[3]) if len(parts) > 3 and parts[3] else None
    if not controller.is_dir():
        raise JumpError(f"entry {label!r}: no controller folder {controller}")
    if corrector is not None and not corrector.is_dir():
        raise JumpError(f"entry {label!r}: no corrector folder {corrector}")
    return Entry(label, controller, variant, corrector, windows)


def outcomes(
    entry: Entry, params: Params, *, condition: str, seed: int, episodes: int, max_time: float = CYCLE_SECONDS
) -> np.ndarray:
    """(episodes,) bool: whether each env of ``seed`` completed the condition's cycles."""
    disturbance, cycles = CONDITIONS[condition]
    cell = evaluate(
        entry.controller,
        params if entry.windows is None else params.with_corrector_windows(entry.windows),
        variant=entry.variant,
        disturbance=disturbance,
        episodes=episodes,
        seed=seed,
        max_time=max_time,
        corrector_dir=entry.corrector,
        cycles=cycles,
        outcomes=True,
    )
    return np.asarray(cell["success"], bool)


def compare(
    entries: list[Entry],
    params: Params,
    *,
    condition: str = "disturbed",
    seeds: list[int],
    episodes: int = 100,
    max_time: float = CYCLE_SECONDS,
    progress: Callable[[str, int], None] | None = None,
) -> dict[str, Any]:
    """Every entry on ``episodes`` envs of each seed under ``condition``; the figures of the module
    docstring, the first entry the baseline. ``progress(label, seed)`` is called after each run."""
    if condition not in CONDITIONS:
        raise JumpError(f"unknown condition {condition!r}; expected one of {', '.join(CONDITIONS)}")
    if not entries:
        raise JumpError("nothing to compare: give at least one entry")
    if not seeds or len(set(seeds)) != len(seeds):
        raise JumpError(f"--seeds must be distinct seeds, got {seeds}")
    if episodes <= 0:
        raise JumpError(f"--episodes must be > 0, got {episodes}")
    labels = [e.label for e in entries]
    if len(set(labels)) != len(labels):
        raise JumpError(f"entry labels must differ, got {labels}")
    won: dict[str, np.ndarray] = {}  # label -> (seeds, episodes)
    for e in entries:
        rows = []
        for s in seeds:
            rows.append(
                outcomes(e, params, condition=condition, seed=s, episodes=episodes, max_time=max_time)
            )
            if progress is not None:
                progress(e.label, s)
        won[e.label] = np.stack(rows)
    base = won[labels[0]]
    out: dict[str, Any] = {
        "condition": condition,
        "seeds": list(seeds),
        "episodes_per_seed": episodes,
        "baseline": labels[0],
        "entries": [],
    }
    for e in entries:
        w = won[e.label]
        p = float(w.mean())
        row: dict[str, Any] = {
            "label": e.label,
            "controller": str(e.controller),
            "variant": e.variant,
            "corrector": None if e.corrector is None else str(e.corrector),
            "corrector_windows": None if e.windows is None else list(e.windows),
            "success_per_seed": [float(x) for x in w.mean(axis=1)],
            "success": p,
            "success_se": float(np.sqrt(p * (1 - p) / w.size)),
        }
        d = w.astype(np.int8) - base.astype(np.int8)
        row.update(
            diff=float(d.mean()),
            diff_per_seed=[float(x) for x in d.mean(axis=1)],
            diff_se_paired=float(d.std(ddof=1) / np.sqrt(d.size)) if d.size > 1 else 0.0,
            gained=int((d > 0).sum()),
            lost=int((d < 0).sum()),
        )
        out["entries"].append(row)
    return out


def format_table(res: dict[str, Any]) -> list[list[str]]:
    """The rows of the comparison's table (header first), for the CLI."""
    rows = [
        [
            "entry",
            "variant",
            "success per seed",
            "success ± se",
            f"vs {res['baseline']} ± paired se",
            "gained / lost",
        ]
    ]
    for r in res["entries"]:
        rows.append(
            [
                r["label"],
                r["variant"],
                " / ".join(f"{x:.2f}" for x in r["success_per_seed"]),
                f"{r['success']:.3f} ± {r['success_se']:.3f}",
                "—" if r["label"] == res["baseline"] else f"{r['diff']:+.3f} ± {r['diff_se_paired']:.3f}",
                "—" if r["label"] == res["baseline"] else f"{r['gained']} / {r['lost']}",
            ]
        )
    return rows
