"""Evaluate the composed controller through K jump cycles (``jump evaluate``, default K = 1).

Each of N envs starts at a push-off start state (the same for every variant with the same seed;
with ``--disturb table2`` the paper's Table 2 errors are added) and runs 1 -> 2 -> 3 -> 1, K times.
**Success** = no fall (top below the fall height, tilt above the fall angle, knee on the floor, or a
simulation blow-up) from the start until the t31 window after the K-th 3 -> 1 switch has run its full
0.2 s; an env that has not got there within K x ``max_time`` s counts as a failure too.

Figures per cell (variant x condition):

- ``success_rate``; ``survival_per_cycle`` (fraction that completed cycle 1, 2, ..., K);
- ``apex_m_mean`` / ``_std``: highest top height of the first cycle, all envs;
  ``apex_m_mean_per_cycle`` / ``_std_per_cycle``: of each cycle, over the envs that took off in it;
- ``landing_{x,y}_m_{mean,std}``: the foot's first floor contact after the 2 -> 3 switch against
  the takeoff point (foot at the 1 -> 2 switch), first cycle, envs that landed;
  ``landing_vs_start_{x,y}_m_{mean,std}``: the same landing point against the foot's start point,
  the paper's "target point" of a jump in place (Sec. 3.2: x = -0.92, y = -0.49 m without the
  corrector, -0.10 / -0.29 with it);
- per transition (t31, t12, t23), across each switch (the first control step of the incoming
  expert, state s_k at the switch -> s_k+1): ``switch_action_jump_max`` (largest ||a_k - a_k-1||),
  ``switch_roll_rate_jump_max`` and ``switch_pitch_rate_jump_max`` (largest |delta roll rate| and
  |delta pitch rate|, rad/s, the posture discontinuity of the paper's Figs. 8-9);
- where the episodes end: ``failure_share`` {pushoff, flight, landing, timeout}, the share of all
  envs that fell in each phase (any cycle) or ran out of time; per cycle, over the envs that got
  there: ``takeoff_angmom_xy_mean_per_cycle`` (|L_xy| about the CoM at the 1 -> 2 switch, kg m^2/s;
  what tips the later landings over), ``touchdown_com_foot_m_mean_per_cycle`` (|CoM - foot|_xy at
  the first foot contact after the 2 -> 3 switch, m) and ``handover_knee_rad_mean_per_cycle`` (the
  knee q5 at the 3 -> 1 switch: the crouch the next push-off starts from);
- ``correction_abs_mean_per_joint`` (the paper's Fig. 10): per transition, the mean |a_trans| of
  each joint over the steps its window was the active one (0 for ``hard``); also as scalar keys
  ``correction_<t>_j<k>`` (k = 1..6), since DVC's metrics drop list values.

Variants: ``hard`` (no corrector), ``teacher`` (the BC labels themselves as the corrector, an
oracle: the search label in the start's window, found on copies of these very starts, and the ramp
after each real switch; :func:`pipeline.corrector.search.teacher_corrector`), ``bc`` and ``rl`` (the
trained corrector networks in ``<controller>/corrector/<variant>`` or ``corrector_dir``), which act in
the windows of their own that ``evaluate.corrector_windows`` lists (:func:`deploy_windows`; each cell
names them, ``corrector_windows``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from pipeline.config import (
    CORRECTOR_WINDOWS,
    CYCLE_SECONDS,
    PHASE_NAMES,
    TRAINED_VARIANTS,
    TRANSITIONS,
    VARIANTS,
    Params,
    check_windows,
)
from pipeline.control.composed import ComposedController, Corrector, StepRecord, teacher_oracle
from pipeline.control.rollout import Trajectory, record_fields, rollout
from pipeline.errors import JumpError
from pipeline.experts.chain import Survival
from pipeline.experts.policy import load_experts
from pipeline.robot import state as S
from pipeline.task.disturbance import NOMINAL, Disturbance


def make_corrector(variant: str, controller_dir: Path, corrector_dir: Path | None) -> Corrector | None:
    """The corrector of a variant (None for hard switching)."""
    if variant == "hard":
        return None
    if variant == "teacher":
        return teacher_oracle
    from pipeline.corrector.net import load_corrector

    return load_corrector(corrector_dir or controller_dir / "corrector" / variant)


def deploy_windows(variant: str, corrector: Corrector | None, params: Params) -> tuple[str, ...] | None:
    """The windows a trained corrector (``bc``, ``rl``) acts in here: those of its own (its
    ``windows``, where it was trained) that ``evaluate.corrector_windows`` lists. None (the
    corrector's own) for hard switching and the teacher, or without that knob."""
    mask = params.evaluate.corrector_windows
    if variant not in TRAINED_VARIANTS or corrector is None or mask is None:
        return None
    return tuple(w for w in getattr(corrector, "windows", CORRECTOR_WINDOWS) if w in mask)


def parse_windows(spec: str) -> tuple[str, ...]:
    """``"start+t12"`` -> ("start", "t12"); ``"all"`` -> every window (a corrector's own, all of them):
    the command-line form of ``evaluate.corrector_windows``."""
    wins = CORRECTOR_WINDOWS if spec.strip() == "all" else tuple(w.strip() for w in spec.split("+"))
    return check_windows(wins, f"corrector windows {spec!r} ('all', or names joined by '+', e.g. start+t12)")


def _per_cycle_mean(x: np.ndarray) -> list[float]:
    """Column means of (n, cycles) with NaN where an env never got there; NaN for an empty column."""
    return [_stat(col[~np.isnan(col)])[0] for col in x.T]


def _stat(x: np.ndarray) -> tuple[float, float]:
    return (float(x.mean()), float(x.std())) if x.size else (float("nan"), float("nan"))


def evaluate(
    controller_dir: Path,
    params: Params,
    *,
    variant: str = "hard",
    disturbance: Disturbance = NOMINAL,
    episodes: int = 100,
    seed: int = 0,
    max_time: float = CYCLE_SECONDS,
    record: bool = False,
    corrector_dir: Path | None = None,
    cycles: int = 1,
    outcomes: bool = False,
) -> dict[str, Any]:
    """One cell: ``episodes`` envs seeded ``seed`` run ``cycles`` jump cycles (``max_time`` s each at
    most) with one variant; returns the figures listed in the module docstring. ``record`` adds
    ``trajectory``: per control step, the top position (T, N, 3), height h (T, N), phase (T, N),
    final action and correction (T, N, 6), the MuJoCo qpos (T, N, 13) for rendering and ``live``
    (T, N; the env had neither finished nor fallen before the step), plus ``success`` (N,) and
    ``points``: the foot's ``start_xy``, ``takeoff_xy`` and first ``land_xy`` (N, 2; NaN if none).
    ``outcomes`` adds ``success`` alone (a paired comparison's per-episode outcomes,
    :mod:`pipeline.evaluation.compare`)."""
    if variant not in VARIANTS:
        raise JumpError(f"unknown variant {variant!r}; expected one of {', '.join(VARIANTS)}")
    if episodes <= 0:
        raise JumpError(f"--episodes must be > 0, got {episodes}")
    if cycles < 1:
        raise JumpError(f"--cycles must be >= 1, got {cycles}")
    experts = load_experts(controller_dir)
    if variant == "teacher":
        from pipeline.corrector.search import teacher_corrector

        corrector = teacher_corrector(experts, params, seed=seed, num_envs=episodes, disturbance=disturbance)
    else:
        corrector = make_corrector(variant, Path(controller_dir), corrector_dir)
    ctl = ComposedController(
        experts,
        params,
        num_envs=episodes,
        seed=seed,
        disturbance=disturbance,
        corrector=corrector,
        corrector_windows=deploy_windows(variant, corrector, params),
    )
    probe = CycleProbe(ctl, params, cycles=cycles)
    probes: list[Any] = [probe]
    if record:  # rides first, so ``live`` is the envs' state before this step's update
        traj = Trajectory(
            {
                **record_fields("top"),
                "h": lambda c, r: r.next_state[:, S.H],
                **record_fields("phase", "a_final", "a_trans", "qpos"),
                "live": lambda c, r: ~probe.finished,
            }
        )
        probes.insert(0, traj)
    rollout(ctl, probes, max_steps=int(round(cycles * max_time / params.env.control_dt)))
    n = episodes
    success, apex, flew = probe.success, probe.apex, probe.flew
    start_xy, takeoff_xy, land_xy = probe.start_xy, probe.takeoff_xy, probe.land_xy
    jump_max, rate_jump, corr_sum, corr_n = probe.jump_max, probe.rate_jump, probe.corr_sum, probe.corr_n
    completed = probe.completed
    landed = ~np.isnan(land_xy[:, 0]) & ~np.isnan(takeoff_xy[:, 0])
    dxy = land_xy[landed] - takeoff_xy[landed]
    dst = land_xy[landed] - start_xy[landed]
    a_mean, a_std = _stat(apex[:, 0])
    out: dict[str, Any] = {
        "variant": variant,
        "disturb": disturbance.kind,
        "episodes": n,
        "seed": seed,
        "cycles": cycles,
        "corrector_windows": list(ctl.corrector_windows) if corrector is not None else [],
        "success_rate": float(success.mean()),
        "survival_per_cycle": [float((completed >= k + 1).mean()) for k in range(cycles)],
        "apex_target_m": params.phase("pushoff").targets.top_height,
        "apex_m_mean": a_mean,
        "apex_m_std": a_std,
        "apex_m_mean_per_cycle": [_stat(apex[flew[:, k], k])[0] for k in range(cycles)],
        "apex_m_std_per_cycle": [_stat(apex[flew[:, k], k])[1] for k in range(cycles)],
        "landed": int(landed.sum()),
        **_xy_stats("landing", dxy),
        **_xy_stats("landing_vs_start", dst),
        "switch_action_jump_max": {t: float(jump_max[:, i].max()) for i, t in enumerate(TRANSITIONS)},
        "switch_roll_rate_jump_max": {t: float(rate_jump[:, i, 0].max()) for i, t in enumerate(TRANSITIONS)},
        "switch_pitch_rate_jump_max": {t: float(rate_jump[:, i, 1].max()) for i, t in enumerate(TRANSITIONS)},
        "correction_abs_mean_per_joint": {
            t: (corr_sum[i] / max(corr_n[i], 1)).round(6).tolist() for i, t in enumerate(TRANSITIONS)
        },
        # the same as scalars, which `dvc metrics show|diff` and `dvc plots` see (they drop lists)
        **{
            f"correction_{t}_j{j + 1}": round(float(corr_sum[i][j] / max(corr_n[i], 1)), 6)
            for i, t in enumerate(TRANSITIONS)
            for j in range(6)
        },
        "disturb_scale": disturbance.scale,
        "failure_share": {
            **{name: float((probe.fail_phase == k).mean()) for k, name in PHASE_NAMES.items()},
            "timeout": float((~success & (probe.fail_phase == 0)).mean()),
        },
        "takeoff_angmom_xy_mean_per_cycle": _per_cycle_mean(probe.takeoff_angmom),
        "touchdown_com_foot_m_mean_per_cycle": _per_cycle_mean(probe.touchdown_offset),
        "handover_knee_rad_mean_per_cycle": _per_cycle_mean(probe.handover_knee),
        "switch_action_jump_mean": {
            t: float(jump_max[:, i][jump_max[:, i] > 0].mean()) if (jump_max[:, i] > 0).any() else 0.0
            for i, t in enumerate(TRANSITIONS)
        },
    }
    if record:
        out["trajectory"] = traj.arrays()
        out["success"] = success
        out["points"] = {"start_xy": start_xy, "takeoff_xy": takeoff_xy, "land_xy": land_xy}
    elif outcomes:
        out["success"] = success
    return out


class CycleProbe:
    """The evaluation's bookkeeping over one rollout of N envs through ``cycles`` jump cycles
    (:func:`pipeline.control.rollout.rollout`): success, survival, apex per cycle, the first cycle's
    takeoff and landing points, the jumps across each switch and the mean correction per window.
    Success, ``completed`` and ``finished`` are :class:`pipeline.experts.chain.Survival`'s (the rule,
    defined there once); the probe is done when every env is finished."""

    def __init__(self, ctl: ComposedController, params: Params, *, cycles: int) -> None:
        n = ctl.n
        self.cycles = cycles
        self.eps = params.env.foot_contact_eps
        self.survival = Survival(n, cycles)
        self.in_cycle = np.zeros(n, np.int64)  # the cycle each env is in (0-based; 3 -> 1 switches seen)
        self.apex = np.full((n, cycles), np.nan)
        self.apex[:, 0] = ctl.state[:, S.H]
        self.flew = np.zeros((n, cycles), bool)  # took off (1 -> 2) in each cycle
        self.start_xy = ctl.sim.kinematics().foot[:, :2].copy()
        self.takeoff_xy = np.full((n, 2), np.nan)
        self.land_xy = np.full((n, 2), np.nan)
        self.jump_max = np.zeros((n, 3))
        self.rate_jump = np.zeros((n, 3, 2))  # |delta roll rate|, |delta pitch rate| across each switch
        self.prev_a = np.zeros((n, 6))
        self.corr_sum = np.zeros((3, 6))
        self.corr_n = np.zeros(3)
        self.fail_phase = np.zeros(n, np.int64)  # phase (1, 2, 3) the env fell in; 0 none
        self.takeoff_angmom = np.full((n, cycles), np.nan)  # |L_xy| at each cycle's 1 -> 2 switch
        self.touchdown_offset = np.full((n, cycles), np.nan)  # |CoM - foot|_xy at its first touchdown
        self.handover_knee = np.full((n, cycles), np.nan)  # q5 at its 3 -> 1 switch

    @property
    def finished(self) -> np.ndarray:
        """(n,) bool: succeeded or failed."""
        return self.survival.finished

    @property
    def success(self) -> np.ndarray:
        """(n,) bool: completed every cycle."""
        return self.survival.success

    @property
    def completed(self) -> np.ndarray:
        """(n,) cycles completed (the t31 window after a 3 -> 1 switch run in full)."""
        return self.survival.completed

    def done(self) -> np.ndarray:
        return self.finished

    def update(self, ctl: ComposedController, r: StepRecord) -> None:
        cycles = self.cycles
        live = ~self.finished
        first = r.win_open & (r.win_step == 0) & live[:, None]  # first action after each switch
        first[:, 0] &= ~ctl.start_window(0)
        if first.any():
            jmp = np.linalg.norm(r.a_final - self.prev_a, axis=1)
            rates = slice(S.ANG_VEL.start, S.ANG_VEL.start + 2)  # roll rate, pitch rate
            drate = np.abs(r.next_state[:, rates] - r.state[:, rates])
            for t in range(3):
                m = first[:, t]
                self.jump_max[m, t] = np.maximum(self.jump_max[m, t], jmp[m])
                self.rate_jump[m, t] = np.maximum(self.rate_jump[m, t], drate[m])
        self.prev_a = r.a_final
        for t in range(3):
            m = live & (r.active == t)
            self.corr_sum[t] += np.abs(r.a_trans[m]).sum(axis=0)
            self.corr_n[t] += m.sum()
        in_cycle = self.in_cycle
        c = np.minimum(in_cycle, cycles - 1)
        h = r.next_state[:, S.H]
        upd = live & (in_cycle < cycles)
        self.apex[upd, c[upd]] = np.fmax(self.apex[upd, c[upd]], h[upd])
        first_cycle = live & (in_cycle == 0)  # landing figures: the first jump
        tk = live & (r.switched == 1) & (in_cycle < cycles)
        self.flew[tk, in_cycle[tk]] = True
        self.takeoff_xy[tk & first_cycle] = r.foot[tk & first_cycle, :2]
        kin = ctl.sim.kinematics()
        self.takeoff_angmom[tk, in_cycle[tk]] = np.linalg.norm(kin.angmom[tk, :2], axis=1)
        contact = ctl.sim.foot_min_z() < self.eps
        new_land = first_cycle & (ctl.phase == 3) & np.isnan(self.land_xy[:, 0]) & contact
        self.land_xy[new_land] = r.foot[new_land, :2]
        rows = np.arange(len(c))
        td = upd & (ctl.phase == 3) & contact & np.isnan(self.touchdown_offset[rows, c])
        self.touchdown_offset[td, c[td]] = np.linalg.norm(kin.com_foot_xy()[td], axis=1)
        ho = upd & (r.switched == 0)
        self.handover_knee[ho, c[ho]] = r.next_state[ho, S.KNEE]
        self.in_cycle += (r.switched == 0) & live
        failed = live & (r.fall | r.blowup)
        self.fail_phase[failed] = r.phase[failed]
        self.survival.update(ctl, r)


def _xy_stats(name: str, dxy: np.ndarray) -> dict[str, float]:
    """``{name}_x_m_mean``, ``_x_m_std``, ``_y_m_mean``, ``_y_m_std`` of offsets (n, 2)."""
    x_mean, x_std = _stat(dxy[:, 0])
    y_mean, y_std = _stat(dxy[:, 1])
    return {
        f"{name}_x_m_mean": x_mean,
        f"{name}_x_m_std": x_std,
        f"{name}_y_m_mean": y_mean,
        f"{name}_y_m_std": y_std,
    }


#: the matrix's conditions: (start disturbance, jump cycles)
CONDITIONS: dict[str, tuple[Disturbance, int]] = {
    "nominal": (NOMINAL, 1),
    "disturbed": (Disturbance.table2(1.0), 1),
    "disturbed_2x": (Disturbance.table2(2.0), 1),
    "nominal_5_cycles": (NOMINAL, 5),
}


#: the conditions whose trajectories the matrix keeps, on its first seed, for the report's plots and
#: video (``reports/trajectories.npz``; the report reads them and simulates nothing itself)
RECORDED = ("nominal", "disturbed")


def _split_record(cell: dict[str, Any], envs: int) -> tuple[dict[str, Any], dict[str, Any]]:
    """A recorded cell (``evaluate(record=True)``) -> (its figures, the record of its first ``envs``
    envs: ``trajectory`` (T, envs, ...), ``success`` (envs,), ``points`` (envs, 2) each, ``seed``)."""
    cell = dict(cell)
    traj, success, points = cell.pop("trajectory"), cell.pop("success"), cell.pop("points")
    rec = {
        "trajectory": {k: v[:, :envs] for k, v in traj.items()},
        "success": success[:envs],
        "points": {k: v[:envs] for k, v in points.items()},
        "seed": cell["seed"],
    }
    return cell, rec


def _matrix_cell(
    controller_dir: Path,
    params: Params,
    variant: str,
    condition: str,
    *,
    seed: int,
    episodes: int,
    corrector_dirs: dict[str, Path] | None,
    record: bool,
) -> dict[str, Any]:
    """One matrix cell: ``variant`` under ``condition`` (:data:`CONDITIONS`) on ``episodes`` envs of
    ``seed`` (:func:`evaluate`'s figures; with ``record``, its trajectories too)."""
    disturbance, cycles = CONDITIONS[condition]
    return evaluate(
        controller_dir,
        params,
        variant=variant,
        disturbance=disturbance,
        episodes=episodes,
        seed=seed,
        max_time=params.evaluate.max_time,
        corrector_dir=(corrector_dirs or {}).get(variant),
        cycles=cycles,
        record=record,
    )


def record_trajectories(
    controller_dir: Path,
    params: Params,
    *,
    variants: tuple[str, ...] | list[str],
    corrector_dirs: dict[str, Path] | None = None,
    progress: Any = None,
) -> dict[tuple[str, str], dict[str, Any]]:
    """The records :func:`evaluate_matrix` keeps (each variant x :data:`RECORDED`, the first
    ``evaluate.record_envs`` envs of the first seed), for models without a recorded matrix (``jump
    report`` on the release): the same starts, run on just those envs."""
    ev = params.evaluate
    out = {}
    for v in variants:
        for cond in RECORDED:
            cell = _matrix_cell(
                controller_dir,
                params,
                v,
                cond,
                seed=ev.seeds[0],
                episodes=ev.record_envs,
                corrector_dirs=corrector_dirs,
                record=True,
            )
            _, out[(v, cond)] = _split_record(cell, ev.record_envs)
            if progress is not None:
                progress(v, cond, cell)
    return out


def save_trajectories(path: Path, recorded: dict[tuple[str, str], dict[str, Any]]) -> Path:
    """Write :func:`evaluate_matrix`'s records to one npz (keys ``variant|condition|field``), whole
    or not at all."""
    arrays: dict[str, np.ndarray] = {}
    for (v, c), rec in recorded.items():
        arrays[f"{v}|{c}|seed"] = np.asarray(rec["seed"])
        arrays[f"{v}|{c}|success"] = np.asarray(rec["success"])
        for group in ("trajectory", "points"):
            for k, a in rec[group].items():
                arrays[f"{v}|{c}|{group}|{k}"] = np.asarray(a)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp.npz")
    np.savez_compressed(tmp, **arrays)
    tmp.replace(path)
    return path


def load_trajectories(path: Path) -> dict[tuple[str, str], dict[str, Any]]:
    """:func:`save_trajectories`' file back: {(variant, condition): record}."""
    if not Path(path).exists():
        raise JumpError(f"no recorded trajectories at {path} (the evaluate stage writes them)")
    out: dict[tuple[str, str], dict[str, Any]] = {}
    with np.load(path) as z:
        for key in z.files:
            v, c, *field = key.split("|")
            rec = out.setdefault((v, c), {"trajectory": {}, "points": {}})
            if len(field) == 2:
                rec[field[0]][field[1]] = z[key]
            else:
                rec[field[0]] = int(z[key]) if field[0] == "seed" else z[key]
    return out


def _mean_cells(cells: list[dict[str, Any]]) -> dict[str, Any]:
    """Average of per-seed cells (same episodes each): numbers and lists/dicts of numbers elementwise."""
    out: dict[str, Any] = {}
    for k, v in cells[0].items():
        vals = [c[k] for c in cells]
        if isinstance(v, bool) or k in ("seed", "variant", "disturb"):
            continue
        if k == "corrector_windows":  # names, the same in every seed's cell
            out[k] = v
            continue
        if isinstance(v, int | float):
            out[k] = float(np.nanmean(vals)) if k != "landed" else int(sum(vals))
        elif isinstance(v, list):
            out[k] = np.nanmean(np.array(vals, float), axis=0).round(6).tolist()
        elif isinstance(v, dict):
            out[k] = {kk: (np.nanmean([c[k][kk] for c in cells], axis=0).round(6).tolist()) for kk in v}
    out["episodes"] = int(sum(c["episodes"] for c in cells))
    out["seeds"] = [c["seed"] for c in cells]
    out["success_rate_per_seed"] = [c["success_rate"] for c in cells]
    return out


def evaluate_matrix(
    controller_dir: Path,
    params: Params,
    *,
    variants: tuple[str, ...] = VARIANTS,
    corrector_dirs: dict[str, Path] | None = None,
    progress: Any = None,
    recorded: dict[tuple[str, str], dict[str, Any]] | None = None,
) -> dict[str, dict[str, dict[str, Any]]]:
    """Every variant x condition (:data:`CONDITIONS`) on each of ``evaluate.seeds`` (``evaluate.episodes``
    envs each, the same starts for every variant): ``{variant: {condition: cell}}``, each cell the
    per-seed mean of :func:`evaluate`'s figures plus ``success_rate_per_seed``. With ``recorded``
    (a dict, filled in place), the first seed's cells of :data:`RECORDED` are recorded and their first
    ``evaluate.record_envs`` envs kept (:func:`save_trajectories` writes them)."""
    ev = params.evaluate
    out: dict[str, dict[str, dict[str, Any]]] = {}
    for v in variants:
        out[v] = {}
        for cond in CONDITIONS:
            cells = []
            for k, s in enumerate(ev.seeds):
                record = recorded is not None and k == 0 and cond in RECORDED and ev.record_envs > 0
                cell = _matrix_cell(
                    controller_dir,
                    params,
                    v,
                    cond,
                    seed=s,
                    episodes=ev.episodes,
                    corrector_dirs=corrector_dirs,
                    record=record,
                )
                if record:
                    cell, recorded[(v, cond)] = _split_record(cell, ev.record_envs)  # type: ignore[index]
                cells.append(cell)
            out[v][cond] = _mean_cells(cells)
            if progress is not None:
                progress(v, cond, out[v][cond])
    return out


def acted_windows(matrix: dict[str, dict[str, dict[str, Any]]]) -> str:
    """Where a matrix's trained correctors acted (their cells' ``corrector_windows``, set by
    ``evaluate.corrector_windows``), e.g. ``"bc in start, t12; rl in start, t12"``; "" for a matrix
    without them (none trained, or from before that knob)."""
    acted = {
        v: next(iter(matrix[v].values())).get("corrector_windows") for v in TRAINED_VARIANTS if v in matrix
    }
    return "; ".join(f"{v} in {', '.join(w) or 'no window'}" for v, w in acted.items() if w is not None)


def matrix_table(matrix: dict[str, dict[str, dict[str, Any]]]) -> str:
    """The evaluation matrix as a markdown table (one row per variant x condition)."""
    lines = [
        "| variant | condition | success (per seed) | apex (m) | landing x / y vs takeoff (m) | "
        "switch jump max t31 / t12 / t23 | mean \\|a_trans\\| t31 / t12 / t23 |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for v, conds in matrix.items():
        for c, r in conds.items():
            per = ", ".join(f"{x:.2f}" for x in r["success_rate_per_seed"])
            jump = " / ".join(f"{r['switch_action_jump_max'][t]:.2f}" for t in TRANSITIONS)
            corr = " / ".join(f"{np.mean(r['correction_abs_mean_per_joint'][t]):.3f}" for t in TRANSITIONS)
            lines.append(
                f"| {v} | {c} | **{r['success_rate']:.3f}** ({per}) | {r['apex_m_mean']:.3f} ± "
                f"{r['apex_m_std']:.3f} | {r['landing_x_m_mean']:+.3f} ± {r['landing_x_m_std']:.3f} / "
                f"{r['landing_y_m_mean']:+.3f} ± {r['landing_y_m_std']:.3f} | {jump} | {corr} |"
            )
    return "\n".join(lines)


def evaluate_sweep(
    controller_dir: Path,
    params: Params,
    *,
    corrector_dirs: dict[str, Path] | None = None,
    progress: Any = None,
) -> dict[str, dict[str, dict[str, Any]]]:
    """The disturbance sweep (``params.sweep``): each variant at Table 2 x each scale (0: the
    nominal starts), ``episodes`` envs on each of ``seeds``, one jump cycle:
    ``{variant: {f"{scale:g}": cell}}`` with each cell as in :func:`evaluate_matrix`."""
    sw = params.sweep
    bad = [v for v in sw.variants if v not in VARIANTS]
    if bad:
        raise JumpError(f"sweep.variants: unknown variant {bad[0]!r}; expected some of {', '.join(VARIANTS)}")
    if any(k < 0 for k in sw.scales):
        raise JumpError(f"sweep.scales must be >= 0, got {list(sw.scales)}")
    out: dict[str, dict[str, dict[str, Any]]] = {}
    for v in sw.variants:
        out[v] = {}
        for k in sw.scales:
            cells = [
                evaluate(
                    controller_dir,
                    params,
                    variant=v,
                    disturbance=Disturbance.table2(float(k)),
                    episodes=sw.episodes,
                    seed=s,
                    max_time=params.evaluate.max_time,
                    corrector_dir=(corrector_dirs or {}).get(v),
                )
                for s in sw.seeds
            ]
            out[v][f"{k:g}"] = _mean_cells(cells)
            if progress is not None:
                progress(v, f"x{k:g}", out[v][f"{k:g}"])
    return out


def cell_line(variant: str, condition: str, c: dict[str, Any]) -> str:
    """One progress line for a finished cell (the evaluate and sweep stages print these)."""
    surv = f", per cycle {c['survival_per_cycle']}" if c.get("cycles", 1) > 1 else ""
    return (
        f"{variant:>7}/{condition:<16}: success {c['success_rate']:.3f} {c['success_rate_per_seed']}{surv}, "
        f"apex {c['apex_m_mean']:.3f} m, "
        f"landing x {c['landing_x_m_mean']:+.3f} y {c['landing_y_m_mean']:+.3f} m"
    )
