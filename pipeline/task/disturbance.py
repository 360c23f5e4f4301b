"""The paper's Table 2 initial-state disturbance, defined once: what the evaluation applies to a
jump cycle's first push-off start (``Disturbance("table2", scale)``), what the corrector's RL trains
under, and, with ``robust.scale_max`` > 0, what the push-off expert trains from (its crouches)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pipeline.config import Params
from pipeline.errors import JumpError
from pipeline.robot.state import quat_to_rpy, rpy_to_quat

#: the start disturbances a jump cycle can have: none, or the paper's Table 2 errors (x a scale)
DISTURBANCES: tuple[str, ...] = ("none", "table2")


def check_disturbance(name: str) -> str:
    """``name`` if it is one of :data:`DISTURBANCES` (one clear error otherwise)."""
    if name not in DISTURBANCES:
        raise JumpError(f"unknown disturbance {name!r}; expected one of {', '.join(DISTURBANCES)}")
    return name


@dataclass(frozen=True)
class Disturbance:
    """A jump cycle's start disturbance: ``kind`` one of :data:`DISTURBANCES`, its errors times
    ``scale``, a factor or a (low, high) range drawn uniformly per start. Checked when made."""

    kind: str = "none"
    scale: float | tuple[float, float] = 1.0

    def __post_init__(self) -> None:
        check_disturbance(self.kind)
        if isinstance(self.scale, list | tuple):
            object.__setattr__(self, "scale", tuple(float(x) for x in self.scale))
            if len(self.scale) != 2 or self.scale[0] > self.scale[1]:
                raise JumpError(f"a disturbance scale range must be (low, high), got {self.scale}")
        bounds = self.scale if isinstance(self.scale, tuple) else (self.scale,)
        if not all(math.isfinite(k) and k >= 0 for k in bounds):
            raise JumpError(f"a disturbance scale must be finite and >= 0, got {self.scale}")

    @classmethod
    def table2(cls, scale: float | tuple[float, float] = 1.0) -> Disturbance:
        """The paper's Table 2 errors times ``scale``."""
        return cls("table2", scale)

    @property
    def active(self) -> bool:
        return self.kind != "none"

    def apply(
        self, rngs: list[np.random.Generator], qpos: np.ndarray, qvel: np.ndarray, params: Params
    ) -> tuple[np.ndarray, np.ndarray]:
        """Start states (qpos (n, 13), qvel (n, 12)) with this disturbance, env i's drawn from
        ``rngs[i]``; unchanged (and no draw) when it is ``none``."""
        if not self.active:
            return qpos, qvel
        return disturb_starts(rngs, qpos, qvel, params, self.scale)


#: no disturbance: the nominal starts
NOMINAL = Disturbance()


def disturb_starts(
    rngs: list[np.random.Generator],
    qpos: np.ndarray,
    qvel: np.ndarray,
    params: Params,
    scale: float | tuple[float, float],
) -> tuple[np.ndarray, np.ndarray]:
    """Table 2 errors added to n start states (qpos (n, 13), qvel (n, 12)), env i's drawn from its
    own ``rngs[i]`` (so a start does not depend on the others); ``scale`` multiplies the errors, a
    (low, high) pair draws the factor per start."""
    scales = [r.uniform(*scale) if isinstance(scale, tuple | list) else scale for r in rngs]
    parts = [sample_disturbance(r, 1, params, k) for r, k in zip(rngs, scales, strict=True)]
    dq, drpy, dv = (np.concatenate([p[j] for p in parts]) for j in range(3))
    return apply_disturbance(qpos, qvel, dq, drpy, dv)


def sample_disturbance(
    rng: np.random.Generator, n: int, params: Params, scale: float | np.ndarray = 1.0
) -> tuple[np.ndarray, ...]:
    """Table 2 initial-state errors for n envs: joint angles (n, 6) rad, base roll/pitch/yaw (n, 3)
    rad, base linear velocity (n, 3) m/s. Each magnitude is |N(mean, std)|; joint and base angle
    errors get a random sign each; the velocity error points along a uniformly random horizontal
    direction. ``scale`` (scalar or (n,)) multiplies every error (the sweep's k x Table 2)."""
    d = params.disturbance
    k = np.broadcast_to(np.asarray(scale, float), (n,))

    def mag(mean_std: tuple[float, float], shape: tuple[int, ...]) -> np.ndarray:
        x = np.abs(rng.normal(mean_std[0], mean_std[1], shape))
        return x * k.reshape((n,) + (1,) * (len(shape) - 1))

    sign = lambda shape: rng.choice([-1.0, 1.0], size=shape)  # noqa: E731
    dq = np.deg2rad(mag(d.joint_angle_deg, (n, 6))) * sign((n, 6))
    drpy = np.deg2rad(mag(d.base_angle_deg, (n, 3))) * sign((n, 3))
    heading = rng.uniform(0, 2 * np.pi, n)
    v = mag(d.velocity_mps, (n,))
    dv = np.stack([v * np.cos(heading), v * np.sin(heading), np.zeros(n)], axis=1)
    return dq, drpy, dv


def apply_disturbance(
    qpos: np.ndarray, qvel: np.ndarray, dq: np.ndarray, drpy: np.ndarray, dv: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Copies of start states (qpos (n, 13), qvel (n, 12)) with the errors of
    :func:`sample_disturbance` added: joint angles, base roll/pitch/yaw, base linear velocity."""
    qpos, qvel = qpos.copy(), qvel.copy()
    qpos[:, 7:13] += dq
    qpos[:, 3:7] = rpy_to_quat(quat_to_rpy(qpos[:, 3:7]) + drpy)
    qvel[:, 0:3] += dv
    return qpos, qvel
