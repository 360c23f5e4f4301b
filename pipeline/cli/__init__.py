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

import functools
import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("HF_DATASETS_OFFLINE", "1")

import typer  # noqa: E402
from rich.console import Console  # noqa: E402

from pipeline.errors import JumpError  # noqa: E402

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


def user_errors(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Turn :class:`JumpError` (and missing files) into one red line and exit code 2."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except (JumpError, FileNotFoundError) as exc:
            # soft_wrap: one line whatever the terminal width (paths stay whole for copy and grep)
            err_console.print(f"[bold red]error:[/] {exc}", highlight=False, soft_wrap=True)
            raise typer.Exit(code=2) from None

    return wrapper


def write_json(path: Path, obj: Any) -> None:
    """Write JSON atomically (temp file + rename), creating parent folders."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(obj, indent=2, sort_keys=False) + "\n")
    tmp.replace(path)


# The command groups: importing each module registers its commands on ``app`` (``jump --help``
# lists the top-level commands in this order, then the sub-groups env, bench, data).
from pipeline.cli import env, bench, experts, data, corrector, evaluate  # noqa: E402, F401, I001


def main() -> None:  # pragma: no cover
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
