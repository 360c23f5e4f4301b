"""Errors the CLI turns into one-line messages (exit code 2), and the JSON reader that raises them."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any


class JumpError(Exception):
    """Base class for user-facing errors: bad params, bad input, bad shapes."""


class ConfigError(JumpError):
    """A missing, unknown or ill-typed key in params.yaml."""


def read_json(path: Path, what: str | None = None) -> Any:
    """``path``'s JSON; a missing file (named ``what`` when given) or bad JSON is a :class:`JumpError`."""
    if what is not None and not path.exists():
        raise JumpError(f"{what} not found: {path}")
    try:
        return json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise JumpError(f"{path}: not valid JSON ({exc.__class__.__name__})") from None
