"""N simulations of the robot on MuJoCo's native batch (``mujoco.batch.Batch``).

One MjModel, one MjData per simulation (``persistent=True``), stepped ``substeps`` physics steps
per control step on a thread pool in C; every read below is a vectorised numpy view over all N.
After :meth:`RobotBatch.step` the position/velocity stage is recomputed at the new state
(``stage=mjSTAGE_VEL``, free for a persistent batch), so sites, CoM and sensors match the state.
"""

from __future__ import annotations

import mujoco
import numpy as np
from mujoco import batch as mjbatch

from pipeline.errors import JumpError
from pipeline.robot import state as S
from pipeline.robot.model import load_model
from pipeline.sim.kinematics import Kinematics

_CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)


def _span(offset_size: tuple[int, int]) -> tuple[int, int]:
    return offset_size[0], offset_size[0] + offset_size[1]


class RobotBatch:
    """N robots in one ``mujoco.batch.Batch``.

    Args:
        num_envs: number of simulations N.
        control_dt: control period, s; must be a whole multiple of the MJCF timestep.
        nthread: batch threads (the simulations are bit-identical at any thread count).
        max_abs_qvel: |qvel| above this counts as a blow-up.
        model: an MjModel of the robot (default: the packaged MJCF).
        scratch: a kinematics-only helper batch (no per-simulation MjData).
    """

    def __init__(
        self,
        *,
        num_envs: int,
        control_dt: float = 0.01,
        nthread: int = 2,
        max_abs_qvel: float = 500.0,
        model: mujoco.MjModel | None = None,
        scratch: bool = False,
    ) -> None:
        if num_envs < 1:
            raise JumpError(f"num_envs must be >= 1, got {num_envs}")
        self.model = model if model is not None else load_model()
        ratio = control_dt / self.model.opt.timestep
        self.substeps = round(ratio)
        if self.substeps < 1 or abs(ratio - self.substeps) > 1e-6:
            raise JumpError(
                f"control_dt {control_dt} is not a multiple of the timestep {self.model.opt.timestep}"
            )
        self.num_envs = num_envs
        self.max_abs_qvel = max_abs_qvel
        self.batch = mjbatch.Batch(self.model, nsim=num_envs, nthread=nthread, persistent=not scratch)
        b = self.batch
        self.qpos = b.bind("qpos")  # (N, 13) live state views
        self.qvel = b.bind("qvel")  # (N, 12)
        self.ctrl = b.bind("ctrl")  # (N, 6)
        self._sensordata = b.bind("sensordata")
        self._geom_xpos = b.bind("geom_xpos")
        self._geom_xmat = b.bind("geom_xmat")
        self._xpos = b.bind("xpos")
        m = self.model
        self._foot_geom = m.geom("foot").id
        self._corners_T = (_CORNERS * m.geom_size[self._foot_geom]).T  # (3, 8)
        self._knee_body = m.body("shank").id
        self._sens = {n: m.sensor(n).adr[0] for n in ("foot_pos", "com", "top_pos", "angmom", "comvel")}
        self._jnt_lo = m.jnt_range[1:, 0].copy()
        self._jnt_hi = m.jnt_range[1:, 1].copy()
        self._warn_seen = self._warning_count()
        b.reset(stage=mujoco.mjtStage.mjSTAGE_NONE)
        self._default_row = b.state[0].copy()
        self._qpos_cols = slice(*_span(b._component(mujoco.mjtState.mjSTATE_QPOS)))
        self._qvel_cols = slice(*_span(b._component(mujoco.mjtState.mjSTATE_QVEL)))
        self.blowups_total = 0

    # ---------------------------------------------------------------- reads
    def state(self, ids: np.ndarray | None = None) -> np.ndarray:
        """The paper's state of all N simulations (or of ``ids``), (N, 22) float64."""
        if ids is None:
            return S.build_state(self.qpos, self.qvel)
        return S.build_state(self.qpos[ids], self.qvel[ids])

    def kinematics(self) -> Kinematics:
        sd = self._sensordata
        return Kinematics(
            top=sd[:, self._sens["top_pos"] : self._sens["top_pos"] + 3],
            foot=sd[:, self._sens["foot_pos"] : self._sens["foot_pos"] + 3],
            com=sd[:, self._sens["com"] : self._sens["com"] + 3],
            angmom=sd[:, self._sens["angmom"] : self._sens["angmom"] + 3],
            com_vel=sd[:, self._sens["comvel"] : self._sens["comvel"] + 3],
        )

    def foot_min_z(self, ids: np.ndarray | None = None) -> np.ndarray:
        """Height of the lowest corner of the foot box, (N,) m (or (len(ids),))."""
        g = self._foot_geom
        sel = slice(None) if ids is None else ids
        rz = self._geom_xmat[sel, g, 6:9]  # third row of each foot rotation, (n, 3)
        dz = rz @ self._corners_T  # (n, 8)
        return self._geom_xpos[sel, g, 2] + dz.min(axis=1)

    def knee_z(self) -> np.ndarray:
        """Height of the knee (origin of the shank body), (N,) m."""
        return self._xpos[:, self._knee_body, 2]

    def _warning_count(self) -> np.ndarray:
        return self.batch.warning[:, :, 1].sum(axis=1).astype(np.int64)

    # ---------------------------------------------------------------- writes
    def step(self, action: np.ndarray) -> np.ndarray:
        """Apply actions (N, 6) in [-1, 1] for one control period. Returns blow-up flags (N,).

        A blow-up (MuJoCo error or warning, NaN/inf, |qvel| > ``max_abs_qvel``) never raises: the
        flag is set and the caller must reset those simulations.
        """
        self.ctrl[:] = action
        failed = np.zeros(self.num_envs, bool)
        try:
            self.batch.step(nstep=self.substeps, stage=mujoco.mjtStage.mjSTAGE_VEL)
        except mjbatch.SimulationError as exc:
            failed[exc.ids] = True
        warn = self._warning_count()
        bad = failed | (warn > self._warn_seen)
        self._warn_seen = warn
        # |qvel| absurd, NaN or inf (NaN fails the <= test); qpos integrates qvel, so it follows
        bad |= ~(np.abs(self.qvel).max(axis=1) <= self.max_abs_qvel)
        self.blowups_total += int(bad.sum())
        return bad

    def make_rows(
        self,
        qpos: np.ndarray,
        qvel: np.ndarray,
        foot_clearance: np.ndarray | None = None,
        min_foot_clearance: float | None = None,
    ) -> np.ndarray:
        """Integration-state rows (n, nstate) for (qpos (n, 13), qvel (n, 12)), joints clipped to
        their ranges. A reset is a write of a whole row (time 0, no warm start, zero controls and
        applied forces), so a row made here is a complete initial state.

        With ``foot_clearance`` (n,), the base is moved vertically so that the lowest foot corner
        is that far above the floor (0: standing on it); with ``min_foot_clearance``, only the
        states whose foot is lower than that are lifted to it. The kinematics for both run on a
        scratch batch, not on these simulations.
        """
        n = qpos.shape[0]
        rows = np.repeat(self._default_row[None], n, axis=0)
        q = self.clip_joints(qpos)
        if foot_clearance is not None or min_foot_clearance is not None:
            scratch = self._scratch(n)
            scratch.qpos[:] = q
            scratch.batch.forward(stage=mujoco.mjtStage.mjSTAGE_POS)
            z = scratch.foot_min_z()
            if foot_clearance is not None:
                q[:, 2] += foot_clearance - z
            else:
                q[:, 2] += np.maximum(min_foot_clearance - z, 0.0)
        rows[:, self._qpos_cols] = q
        rows[:, self._qvel_cols] = qvel
        return rows

    def clip_joints(self, qpos: np.ndarray) -> np.ndarray:
        """A copy of ``qpos`` (n, 13) with the joint angles clipped to their ranges."""
        q = qpos.copy()
        q[:, 7:13] = np.clip(q[:, 7:13], self._jnt_lo, self._jnt_hi)
        return q

    def angmom_of(self, qpos: np.ndarray, qvel: np.ndarray) -> np.ndarray:
        """Angular momentum about the CoM of states (qpos (n, 13), qvel (n, 12)), (n, 3) kg m^2/s,
        computed on a scratch batch (these simulations are untouched)."""
        scratch = self._scratch(qpos.shape[0])
        scratch.qpos[:] = qpos
        scratch.qvel[:] = qvel
        scratch.batch.forward(stage=mujoco.mjtStage.mjSTAGE_VEL)
        return scratch.kinematics().angmom.copy()

    def cancel_angmom(self, qpos: np.ndarray, qvel: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """``qvel`` (n, 12) with its base angular velocity corrected so that the joint-speed part
        ``dq`` (n, 6) of it adds no angular momentum about the CoM: the correction w solves
        A w = -L(dq), with A (n, 3, 3) the momentum per unit base rate (L is linear in qvel)."""
        n = qpos.shape[0]
        dv = np.zeros((n, 12))
        dv[:, 6:12] = dq
        added = self.angmom_of(qpos, dv)
        cols = []
        for k in range(3):
            e = np.zeros((n, 12))
            e[:, 3 + k] = 1.0
            cols.append(self.angmom_of(qpos, e))
        a = np.stack(cols, axis=2)  # (n, 3, 3): column k = L per unit base rate k
        out = qvel.copy()
        out[:, 3:6] -= np.linalg.solve(a, added[..., None])[..., 0]
        return out

    def rows_qpos_qvel(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The qpos (..., 13) and qvel (..., 12) parts of state rows."""
        return rows[..., self._qpos_cols], rows[..., self._qvel_cols]

    def _scratch(self, n: int) -> RobotBatch:
        cache = self.__dict__.setdefault("_scratch_cache", {})
        if n not in cache:
            cache[n] = RobotBatch(num_envs=n, nthread=0, model=self.model, scratch=True)
        return cache[n]

    def write_rows(self, ids: np.ndarray, rows: np.ndarray) -> None:
        """Reset simulations ``ids`` to state rows (len(ids), nstate), then compute positions."""
        ids = np.asarray(ids, dtype=np.int64)
        if ids.size == 0:
            return
        self.batch.state[ids] = rows
        self.batch.forward(ids, stage=mujoco.mjtStage.mjSTAGE_VEL)
        self._warn_seen[ids] = self._warning_count()[ids]

    def set_state(
        self,
        ids: np.ndarray,
        qpos: np.ndarray,
        qvel: np.ndarray,
        foot_clearance: np.ndarray | None = None,
    ) -> None:
        """Reset simulations ``ids`` to (qpos (n, 13), qvel (n, 12)); see :meth:`make_rows`."""
        self.write_rows(ids, self.make_rows(qpos, qvel, foot_clearance))

    def get_data(self, sim: int = 0, data: mujoco.MjData | None = None) -> mujoco.MjData:
        """Simulation ``sim``'s whole MjData (a copy), e.g. to render it."""
        return self.batch.get_data(sim, data)
