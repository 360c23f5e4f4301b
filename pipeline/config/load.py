"""``params.yaml`` -> :class:`pipeline.config.schema.Params`: every key converted to its declared
type and checked once, with errors that name the key (and the file)."""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from pathlib import Path
from typing import Any

import yaml

from pipeline.config.names import PHASES, TRANSITIONS
from pipeline.config.schema import Params
from pipeline.errors import ConfigError

DEFAULT_PARAMS = Path("params.yaml")


def _convert(tp: Any, value: Any, key: str) -> Any:
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        if value is None:
            return None
        return _convert(args[0], value, key)
    if dataclasses.is_dataclass(tp):
        return _build(tp, value, key)
    if origin is tuple:
        if not isinstance(value, list | tuple):
            raise ConfigError(f"params.yaml: {key!r} must be a list, got {value!r}")
        args = typing.get_args(tp)
        n = len(value) if args[-1] is Ellipsis else len(args)
        six = key.endswith(("joint_angles", "joint_offset", "joint_vel_offset"))
        if len(value) != n or (six and len(value) != 6):
            want = 6 if six else n
            raise ConfigError(f"params.yaml: {key!r} must have {want} numbers, got {len(value)}")
        return tuple(_convert(args[0], v, f"{key}[{i}]") for i, v in enumerate(value))
    if origin is dict:
        if not isinstance(value, dict):
            raise ConfigError(f"params.yaml: {key!r} must be a mapping, got {value!r}")
        if key.endswith(("windows", "ramp_steps")):
            _check_keys(key, value, TRANSITIONS)
        out = {k: _convert(float, v, f"{key}.{k}") for k, v in value.items()}
        if key.endswith("windows"):  # a window of no length never closes: the harvest would spin
            bad = [k for k, v in out.items() if v <= 0]
            if bad:
                raise ConfigError(f"params.yaml: '{key}.{bad[0]}' must be > 0 s, got {out[bad[0]]}")
        return out
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"params.yaml: {key!r} must be true/false, got {value!r}")
        return value
    if tp in (int, float):
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"params.yaml: {key!r} must be a number, got {value!r}")
        if not math.isfinite(value):
            raise ConfigError(f"params.yaml: {key!r} must be a finite number, got {value!r}")
        if tp is int and float(value) != int(value):
            raise ConfigError(f"params.yaml: {key!r} must be an integer, got {value!r}")
        return tp(value)
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"params.yaml: {key!r} must be a string, got {value!r}")
        return value
    return value


def _build(cls: Any, raw: Any, prefix: str) -> Any:
    if not isinstance(raw, dict):
        raise ConfigError(f"params.yaml: {prefix or 'top level'!r} must be a mapping")
    hints = typing.get_type_hints(cls)
    kwargs: dict[str, Any] = {}
    names = {f.name for f in dataclasses.fields(cls)}
    for f in dataclasses.fields(cls):
        key = f"{prefix}.{f.name}" if prefix else f.name
        if f.name == "extra":
            continue
        if f.name not in raw:
            has_default = f.default is not dataclasses.MISSING
            if has_default:
                continue
            raise ConfigError(f"params.yaml: missing key {key!r}")
        kwargs[f.name] = _convert(hints[f.name], raw[f.name], key)
    unknown = [k for k in raw if k not in names]
    if "extra" in names:
        kwargs["extra"] = {k: raw[k] for k in unknown}
    elif unknown:
        key = f"{prefix}.{unknown[0]}" if prefix else unknown[0]
        raise ConfigError(f"params.yaml: unknown key {key!r}")
    return cls(**kwargs)


def _check_keys(key: str, value: dict[str, Any], names: tuple[str, ...]) -> None:
    missing = [k for k in names if k not in value]
    unknown = [k for k in value if k not in names]
    if missing or unknown:
        bad = missing[0] if missing else unknown[0]
        what = "missing" if missing else "unknown"
        raise ConfigError(f"params.yaml: {what} key '{key}.{bad}' (keys: {names})")


def _check_reward_keys(params: Params) -> None:
    """Every phase's ``omega`` and ``weights`` name the same reward terms as the push-off's weights
    (which terms exist is the registry's, :data:`pipeline.task.rewards.TERMS`, checked per phase
    task)."""
    names = tuple(params.phases.pushoff.weights)
    for ph in PHASES:
        cfg = getattr(params.phases, ph)
        _check_keys(f"phases.{ph}.omega", cfg.omega, names)
        _check_keys(f"phases.{ph}.weights", cfg.weights, names)
    ft = params.phases.pushoff.finetune
    if ft is not None and ft.omega is not None:
        _check_keys("phases.pushoff.finetune.omega", ft.omega, names)


def parse_params(raw: dict[str, Any]) -> Params:
    """Validate a raw params mapping (as read from YAML) into :class:`Params`."""
    params = _build(Params, raw, "")
    _check_reward_keys(params)
    return params


def load_params(path: str | Path = DEFAULT_PARAMS) -> Params:
    """Read and validate ``params.yaml``. Raises :class:`ConfigError` naming the bad key."""
    path = Path(path)
    if not path.exists():
        raise ConfigError(f"params file not found: {path}")
    try:
        raw = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML ({exc.__class__.__name__})") from None
    try:
        return parse_params(raw or {})
    except ConfigError as exc:  # name the file read, not always params.yaml
        msg = str(exc).removeprefix("params.yaml: ")
        raise ConfigError(msg if msg.startswith(f"{path}: ") else f"{path}: {msg}") from None


def load_raw(path: str | Path = DEFAULT_PARAMS) -> dict[str, Any]:
    return yaml.safe_load(Path(path).read_text()) or {}
