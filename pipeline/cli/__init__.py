"""The ``jump`` command line: one sub-command per pipeline stage (typer + rich).

Errors in user input (a bad params key, an unknown phase, a wrong shape, a missing file) print one
red line and exit with code 2; no traceback wall.

This module holds the root ``app`` and what every command shares (``console``, ``user_errors``,
``write_json``, ``PARAMS_OPT``). Each command group lives in its own module, which decorates its
commands onto ``app`` (``@app.command(...)``) or onto its own sub-``typer.Typer`` that it adds with
``app.add_typer(..., name=...)``; importing the module at the bottom of this file registers them.
A new group is one new module plus its name in that import.
"""

from __future__ import annotations

import errno
import functools
import math
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("HF_DATASETS_OFFLINE", "1")

import typer  # noqa: E402
from rich.console import Console  # noqa: E402

from pipeline.errors import JumpError  # noqa: E402
from pipeline.io import write_json  # noqa: E402, F401  (re-exported for the command modules)

console = Console()
err_console = Console(stderr=True)

app = typer.Typer(
    help="Phase-wise modular RL of a one-legged robot's jump: robot, envs, experts, "
    "transition datasets, corrector, evaluation.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

PARAMS_OPT = typer.Option(Path("params.yaml"), "--params", help="params.yaml to read.")


#: the largest count a command accepts per option (a typo of a few zeros would otherwise run for
#: days or exhaust memory before saying anything)
COUNT_LIMITS = {
    "episodes": 100_000,
    "envs": 10_000,
    "num_envs": 10_000,
    "windows": 100_000,
    "updates": 100_000,
    "steps": 10_000_000,
    "timesteps": 10_000_000_000,
    "epochs": 100_000,
    "cycles": 1_000,
}
#: seeds feed numpy, torch and SB3 (``np.random.seed`` takes < 2**32; stages add small offsets)
MAX_SEED = 2**31 - 1


def check_numbers(kwargs: dict[str, Any]) -> None:
    """Every float option finite, every seed in [0, 2**31), every count within
    :data:`COUNT_LIMITS`; raises :class:`JumpError` naming the option."""
    for name, v in kwargs.items():
        opt = "--" + name.replace("_", "-")
        if isinstance(v, float) and not math.isfinite(v):
            raise JumpError(f"{opt} must be a finite number, got {v}")
        if isinstance(v, bool) or not isinstance(v, int):
            continue
        if (name == "seed" or name.endswith("_seed")) and not 0 <= v <= MAX_SEED:
            raise JumpError(f"{opt} must be in 0 .. {MAX_SEED}, got {v}")
        if name in COUNT_LIMITS and v > COUNT_LIMITS[name]:
            raise JumpError(f"{opt} {v:,} is more than this command takes ({COUNT_LIMITS[name]:,})")


def _os_error(exc: OSError) -> str:
    """An expected OS error (permission, not a directory, disk full, ...) as one line."""
    what = {errno.ENOSPC: "disk full", errno.EROFS: "read-only file system"}.get(exc.errno or 0)
    where = f"{exc.filename}: " if exc.filename else ""
    return f"{where}{what or exc.strerror or exc.__class__.__name__}"


def user_errors(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Turn :class:`JumpError`, a non-finite or out-of-range number (:func:`check_numbers`) and the
    expected OS errors (a missing file, permission, not a directory, disk full) into one red line
    and exit code 2. An ``out`` option is checked writable before the command starts."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            check_numbers(kwargs)
            if isinstance(kwargs.get("out"), Path):  # before a long run, not after it
                check_writable(kwargs["out"])
            return fn(*args, **kwargs)
        except (JumpError, OSError) as exc:
            msg = str(exc) if isinstance(exc, JumpError) else _os_error(exc)
            # soft_wrap: one line whatever the terminal width (paths stay whole for copy and grep)
            err_console.print(f"[bold red]error:[/] {msg}", highlight=False, soft_wrap=True)
            raise typer.Exit(code=2) from None

    return wrapper


def check_writable(path: Path) -> None:
    """Fail before a long run when ``path`` (a file or folder to be written) cannot be created:
    its nearest existing parent must be a writable folder."""
    p = Path(path).absolute()
    parent = p if p.is_dir() else p.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise JumpError(f"{path}: cannot be written ({parent} is not a folder)")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise JumpError(f"{path}: cannot be written ({parent} is not writable)")


# The command groups: importing each module registers its commands on ``app`` (``jump --help``
# lists the top-level commands in this order, then the sub-groups env, bench, data).
from pipeline.cli import env, bench, experts, data, corrector, evaluate  # noqa: E402, F401, I001


def main() -> None:  # pragma: no cover
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
