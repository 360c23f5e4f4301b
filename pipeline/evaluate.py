"""Evaluate the composed controller through one full jump cycle (``jump evaluate``).

Each of N envs starts at a push-off start state (the same for every variant with the same seed;
with ``--disturb table2`` the paper's Table 2 errors are added) and runs 1 -> 2 -> 3 -> 1.
**Success** = no fall (top below the fall height, tilt above the fall angle, knee on the floor, or a
simulation blow-up) from the start until the t31 window after the 3 -> 1 switch has run its full
0.2 s; an env that has not got there within ``max_time`` s counts as a failure too.

Figures per cell (variant x disturbance): success rate; apex of the top (highest top height of the
cycle, m); landing point of the foot (first floor contact after the 2 -> 3 switch) against the
takeoff point (foot at the 1 -> 2 switch), x and y mean/std over the envs that landed; and, per
transition, the largest action jump across the switch, ||a_t - a_t-1|| with a_t the first action
after the switch; and ``correction_abs_mean_per_joint`` (the paper's Fig. 10): per transition, the
mean |a_trans| of each joint over the steps its window was the active one (0 for ``hard``).

Variants: ``hard`` (no corrector), ``teacher`` (the BC labels themselves as the corrector, an
oracle: the search label in the start's window, found on copies of these very starts, and the ramp
after each real switch; :func:`pipeline.search_teacher.teacher_corrector`), ``bc`` and ``rl`` (the
trained corrector networks in ``<controller>/corrector/<variant>`` or ``corrector_dir``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from pipeline import state as S
from pipeline.composed import ComposedController, Corrector, teacher_oracle
from pipeline.config import Params
from pipeline.errors import JumpError
from pipeline.harvest import load_experts
from pipeline.transitions import TRANSITIONS

VARIANTS = ("hard", "teacher", "bc", "rl")
DISTURBANCES = ("none", "table2")


def make_corrector(variant: str, controller_dir: Path, corrector_dir: Path | None) -> Corrector | None:
    """The corrector of a variant (None for hard switching)."""
    if variant == "hard":
        return None
    if variant == "teacher":
        return teacher_oracle
    from pipeline.corrector import load_corrector

    return load_corrector(corrector_dir or controller_dir / "corrector" / variant)


def _stat(x: np.ndarray) -> tuple[float, float]:
    return (float(x.mean()), float(x.std())) if x.size else (float("nan"), float("nan"))


def evaluate(
    controller_dir: Path,
    params: Params,
    *,
    variant: str = "hard",
    disturb: str = "none",
    episodes: int = 100,
    seed: int = 0,
    max_time: float = 6.0,
    record: bool = False,
    corrector_dir: Path | None = None,
    disturb_scale: float = 1.0,
) -> dict[str, Any]:
    if variant not in VARIANTS:
        raise JumpError(f"unknown variant {variant!r}; expected one of {', '.join(VARIANTS)}")
    if disturb not in DISTURBANCES:
        raise JumpError(f"unknown disturbance {disturb!r}; expected one of {', '.join(DISTURBANCES)}")
    if episodes <= 0:
        raise JumpError(f"--episodes must be > 0, got {episodes}")
    experts = load_experts(controller_dir)
    if variant == "teacher":
        from pipeline.search_teacher import teacher_corrector

        corrector = teacher_corrector(
            experts, params, seed=seed, num_envs=episodes, scale=disturb_scale, disturb=disturb
        )
    else:
        corrector = make_corrector(variant, Path(controller_dir), corrector_dir)
    ctl = ComposedController(
        experts,
        params,
        num_envs=episodes,
        seed=seed,
        disturb=disturb,
        disturb_scale=disturb_scale,
        corrector=corrector,
    )
    n = episodes
    eps = params.env.foot_contact_eps
    done = np.zeros(n, bool)  # finished (success or failure)
    success = np.zeros(n, bool)
    apex = ctl.state[:, S.H].copy()
    takeoff_xy = np.full((n, 2), np.nan)
    land_xy = np.full((n, 2), np.nan)
    jump_max = np.zeros((n, 3))
    prev_a = np.zeros((n, 6))
    corr_sum = np.zeros((3, 6))
    corr_n = np.zeros(3)
    traj: dict[str, list] = {"top": [], "phase": [], "a_final": [], "h": []}
    for _ in range(int(round(max_time / params.env.control_dt))):
        r = ctl.step()
        live = ~done
        first = r.win_open & (r.win_step == 0) & live[:, None]  # first action after each switch
        first[:, 0] &= ctl.settled  # not the start's t31 window (transitions.start_window): no switch
        if first.any():
            jmp = np.linalg.norm(r.a_final - prev_a, axis=1)
            for t in range(3):
                m = first[:, t]
                jump_max[m, t] = np.maximum(jump_max[m, t], jmp[m])
        prev_a = r.a_final
        for t in range(3):
            m = live & (r.active == t)
            corr_sum[t] += np.abs(r.a_trans[m]).sum(axis=0)
            corr_n[t] += m.sum()
        apex[live] = np.maximum(apex[live], r.next_state[live, S.H])
        takeoff_xy[(r.switched == 1) & live] = r.foot[(r.switched == 1) & live, :2]
        contact = ctl.sim.foot_min_z() < eps
        new_land = live & (ctl.phase == 3) & np.isnan(land_xy[:, 0]) & contact
        land_xy[new_land] = r.foot[new_land, :2]
        failed = live & (r.fall | r.blowup)
        ok = live & ctl.cycle_done(r)
        success |= ok
        done |= failed | ok
        if record:
            traj["top"].append(r.top.copy())
            traj["phase"].append(r.phase.copy())
            traj["a_final"].append(r.a_final.copy())
            traj["h"].append(r.next_state[:, S.H].copy())
        if done.all():
            break
    landed = ~np.isnan(land_xy[:, 0]) & ~np.isnan(takeoff_xy[:, 0])
    dxy = land_xy[landed] - takeoff_xy[landed]
    x_mean, x_std = _stat(dxy[:, 0])
    y_mean, y_std = _stat(dxy[:, 1])
    a_mean, a_std = _stat(apex)
    out: dict[str, Any] = {
        "variant": variant,
        "disturb": disturb,
        "episodes": n,
        "seed": seed,
        "success_rate": float(success.mean()),
        "apex_target_m": params.phase("pushoff").targets.top_height,
        "apex_m_mean": a_mean,
        "apex_m_std": a_std,
        "landed": int(landed.sum()),
        "landing_x_m_mean": x_mean,
        "landing_x_m_std": x_std,
        "landing_y_m_mean": y_mean,
        "landing_y_m_std": y_std,
        "switch_action_jump_max": {t: float(jump_max[:, i].max()) for i, t in enumerate(TRANSITIONS)},
        "correction_abs_mean_per_joint": {
            t: (corr_sum[i] / max(corr_n[i], 1)).round(6).tolist() for i, t in enumerate(TRANSITIONS)
        },
        "disturb_scale": disturb_scale,
        "switch_action_jump_mean": {
            t: float(jump_max[:, i][jump_max[:, i] > 0].mean()) if (jump_max[:, i] > 0).any() else 0.0
            for i, t in enumerate(TRANSITIONS)
        },
    }
    if record:
        out["trajectory"] = {k: np.stack(v) for k, v in traj.items()}
    return out


#: the matrix's conditions: (disturbance, Table 2 factor)
CONDITIONS: dict[str, tuple[str, float]] = {
    "nominal": ("none", 1.0),
    "disturbed": ("table2", 1.0),
    "disturbed_2x": ("table2", 2.0),
}


def _mean_cells(cells: list[dict[str, Any]]) -> dict[str, Any]:
    """Average of per-seed cells (same episodes each): numbers and lists/dicts of numbers elementwise."""
    out: dict[str, Any] = {}
    for k, v in cells[0].items():
        vals = [c[k] for c in cells]
        if isinstance(v, bool) or k in ("seed", "variant", "disturb"):
            continue
        if isinstance(v, int | float):
            out[k] = float(np.nanmean(vals)) if k != "landed" else int(sum(vals))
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
) -> dict[str, dict[str, dict[str, Any]]]:
    """Every variant x condition (:data:`CONDITIONS`) on each of ``evaluate.seeds`` (``evaluate.episodes``
    envs each, the same starts for every variant): ``{variant: {condition: cell}}``, each cell the
    per-seed mean of :func:`evaluate`'s figures plus ``success_rate_per_seed``."""
    ev = params.evaluate
    out: dict[str, dict[str, dict[str, Any]]] = {}
    for v in variants:
        out[v] = {}
        for cond, (disturb, scale) in CONDITIONS.items():
            cells = [
                evaluate(
                    controller_dir,
                    params,
                    variant=v,
                    disturb=disturb,
                    disturb_scale=scale,
                    episodes=ev.episodes,
                    seed=s,
                    max_time=ev.max_time,
                    corrector_dir=(corrector_dirs or {}).get(v),
                )  # fmt: skip
                for s in ev.seeds
            ]
            out[v][cond] = _mean_cells(cells)
            if progress is not None:
                progress(v, cond, out[v][cond])
    return out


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
