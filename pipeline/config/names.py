"""The names every layer shares: the phases, the transitions between them and the jump cycle's
length. Defined here once; the rest of the pipeline imports them."""

from __future__ import annotations

from pipeline.errors import ConfigError

PHASES: tuple[str, ...] = ("pushoff", "flight", "landing")
PHASE_IDS: dict[str, int] = {"pushoff": 1, "flight": 2, "landing": 3}
#: phase id -> name (1 push-off, 2 flight, 3 landing): the folder of each expert in a controller
PHASE_NAMES: dict[int, str] = {i: n for n, i in PHASE_IDS.items()}
#: the transitions, named by the phases they join (3 -> 1 landing to push-off, 1 -> 2, 2 -> 3)
TRANSITIONS: tuple[str, ...] = ("t31", "t12", "t23")
TRANSITION_PHASES: dict[str, tuple[int, int]] = {"t31": (3, 1), "t12": (1, 2), "t23": (2, 3)}
#: the windows a corrector can act in: the cycle start's t31 window (``transitions.start_window``;
#: no expert hands over there) and each transition's window after its switch
CORRECTOR_WINDOWS: tuple[str, ...] = ("start", *TRANSITIONS)
#: what the search teacher judges a candidate by (``corrector.search.score``)
SEARCH_SCORES: tuple[str, ...] = ("offset", "success", "success_zero")
#: the controllers the evaluation compares: hard switching, the search teacher as the controller,
#: and the BC and RL correctors
VARIANTS: tuple[str, ...] = ("hard", "teacher", "bc", "rl")
#: the variants that are trained corrector networks (the ones ``evaluate.corrector_windows`` masks)
TRAINED_VARIANTS: tuple[str, ...] = ("bc", "rl")
#: the folders of the experts: the nominal chain (DVC stages train_*) and the robust chain made from it
#: by ``jump train-robust`` (:func:`pipeline.experts.train.train_robust_chain`)
EXPERTS_DIR = "models/experts"
CHAIN_DIR = "models/chain"
#: one jump cycle 1 -> 2 -> 3 -> 1 in the evaluation, s (a cycle takes ~1.4 s): the time a start
#: bank and the matrix give each cycle
CYCLE_SECONDS = 6.0


def check_windows(
    wins: tuple[str, ...] | None, what: str, *, nullable: bool = False
) -> tuple[str, ...] | None:
    """``wins`` if it is distinct names among :data:`CORRECTOR_WINDOWS` (or None, when ``nullable``);
    else one ConfigError naming ``what`` (e.g. ``"params.yaml: 'corrector.windows'"``)."""
    if wins is None and nullable:
        return None
    if (
        wins is None
        or not wins
        or len(set(wins)) != len(wins)
        or any(w not in CORRECTOR_WINDOWS for w in wins)
    ):
        raise ConfigError(
            f"{what} must be {'null or ' if nullable else ''}distinct names among "
            f"{', '.join(CORRECTOR_WINDOWS)}, got {None if wins is None else list(wins)}"
        )
    return tuple(wins)


def check_phase(name: str) -> str:
    if name not in PHASES:
        raise ConfigError(f"unknown phase {name!r}; expected one of {', '.join(PHASES)}")
    return name
