"""Strict JSON files for the pipeline's figures (metrics, benchmarks, evaluation cells)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from pipeline.errors import JumpError


def _nan_to_null(obj: Any) -> Any:
    """NaN (a mean over no episodes: no value) as JSON's ``null``, in nested dicts and lists."""
    if isinstance(obj, float) and math.isnan(obj):
        return None
    if isinstance(obj, dict):
        return {k: _nan_to_null(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_nan_to_null(v) for v in obj]
    return obj


def write_json(path: Path, obj: Any) -> None:
    """Write strict JSON atomically (temp file + rename), creating parent folders. A NaN (a figure
    over no episodes, e.g. the apex of a cycle none reached) is written as ``null``; an infinity is
    refused (:class:`JumpError`): neither is ever written as the non-standard ``NaN`` / ``Infinity``."""
    try:
        text = json.dumps(_nan_to_null(obj), indent=2, sort_keys=False, allow_nan=False)
    except ValueError:
        raise JumpError(f"{path}: refusing to write an infinite number as JSON") from None
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(text + "\n")
    tmp.replace(path)
