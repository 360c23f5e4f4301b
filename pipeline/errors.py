"""Errors the CLI turns into one-line messages (exit code 2)."""


class JumpError(Exception):
    """Base class for user-facing errors: bad params, bad input, bad shapes."""


class ConfigError(JumpError):
    """A missing, unknown or ill-typed key in params.yaml."""
