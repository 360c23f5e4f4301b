"""The evaluation report (``jump report``; the last DVC stage): one markdown page with PNG plots and a
video, opened offline (no scripts, no CDN).

Inputs: the evaluation matrix (``reports/metrics.json``, :func:`pipeline.evaluation.matrix.evaluate_matrix`),
the disturbance sweep (``reports/sweep.json``, optional), the models' training curves (``curve.csv``
in each model folder) and the trajectories the evaluation recorded (``reports/trajectories.npz``:
the first ``evaluate.record_envs`` envs of the matrix's first seed, nominal and Table 2) for the
trajectory plots and the rendering. The report simulates nothing. Outputs, under ``out``:

- ``report.md``: the figures beside the paper's, the matrix, posture discontinuity, landing points,
  repeated jumps, the sweep, the plots and the video;
- ``results.md``: the short results table the README shows (:func:`update_readme` copies it there);
- ``figures/``: ``training_curves.png`` (paper Fig. 6), ``height.png`` (Figs. 8-9),
  ``trajectories_3d.png`` (Fig. 7), ``corrections.png`` (Fig. 10), ``cycles.png``, ``sweep.png``,
  ``filmstrip.png`` (Fig. 5) and ``jump.mp4`` (MuJoCo's offscreen renderer, ``MUJOCO_GL=egl``).
"""

from __future__ import annotations

import csv
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from pipeline.config import Params
from pipeline.errors import JumpError, read_json
from pipeline.evaluation.matrix import VARIANTS, acted_windows, load_trajectories, matrix_table
from pipeline.reporting.plots import (
    plot_corrections,
    plot_cycles,
    plot_height,
    plot_sweep,
    plot_training_curves,
    plot_trajectories_3d,
)
from pipeline.reporting.tables import (
    ablation_table,
    cycles_table,
    experts_table,
    failures_table,
    landing_table,
    paper_table,
    posture_table,
    results_table,
    sweep_table,
)

FIGURES = "figures"
#: the PNG plots under ``figures/`` (plus ``jump.mp4``)
FIGURE_NAMES = ("training_curves", "height", "trajectories_3d", "corrections", "cycles", "sweep", "filmstrip")


def _read_curve(path: Path) -> dict[str, np.ndarray]:
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise JumpError(f"{path}: empty training curve")
    return {k: np.array([float(r[k]) if r[k] != "" else np.nan for r in rows]) for k in rows[0]}


def _null_to_nan(obj: Any) -> Any:
    """JSON's ``null`` (a figure over no episodes, :func:`pipeline.io.write_json`) back to NaN, which
    the tables print as n/a and the plots skip."""
    if obj is None:
        return float("nan")
    if isinstance(obj, dict):
        return {k: _null_to_nan(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_null_to_nan(v) for v in obj]
    return obj


def pick_env(trajs: dict[tuple[str, str], dict[str, Any]], corrected: str) -> tuple[int, str]:
    """The env rendered: the first where hard switching falls under Table 2 and ``corrected`` does
    not (else env 0), with the reason in words."""
    hard, corr = trajs[("hard", "disturbed")]["success"], trajs[(corrected, "disturbed")]["success"]
    both = np.flatnonzero(~hard & corr)
    if both.size:
        return int(
            both[0]
        ), f"the first of the {hard.size} envs where hard switching falls and {corrected} does not"
    return 0, "env 0 (no env where hard switching falls and the corrector does not)"


def render_media(
    trajs: dict[tuple[str, str], dict[str, Any]], corrected: str, env: int, params: Params, fig_dir: Path
) -> tuple[Path, Path]:
    """Filmstrip (PNG) and side-by-side video (mp4) of ``env`` under Table 2, hard vs ``corrected``."""
    from pipeline.reporting.render import filmstrip, render_frames, write_video

    rc, dt = params.report.render, params.env.control_dt
    every = max(1, round(1.0 / (dt * rc.fps)))
    clips: dict[str, np.ndarray] = {}
    strips: dict[str, np.ndarray] = {}
    for v in ("hard", corrected):
        r = trajs[(v, "disturbed")]
        qpos = r["trajectory"]["qpos"][:, env]
        idx = [min(round(t / dt), len(qpos) - 1) for t in rc.filmstrip_times]
        label = f"{v}: {'completes' if r['success'][env] else 'falls'}"
        strips[label] = render_frames(qpos[idx], width=rc.width, height=rc.height)
        clips[label] = render_frames(qpos[::every], width=rc.width, height=rc.height)
    strip = filmstrip(
        strips,
        rc.filmstrip_times,
        fig_dir / "filmstrip.png",
        title=f"Table 2 start, env {env}: hard vs {corrected}",
    )
    return strip, write_video(clips, fig_dir / "jump.mp4", fps=rc.fps)


def ablation_section(
    controller: Path, metrics: dict[str, Any], ablation: dict[str, Any], params: Params
) -> str:
    """The ablation's table (issue 20, deliverable 6) with its heading and what each chain is:
    ``params.ablation``'s chain, then this one, each with the variants the ablation evaluates."""
    assert params.ablation is not None
    k = params.robust.scale_max if params.robust is not None else 0.0
    this = f"`{controller}` (push-off crouches {f'× Table 2 U(0, {k:g})' if k > 0 else 'nominal'})"
    chains = {
        f"`{params.ablation.controller}`": ablation,
        this: {v: metrics[v] for v in ablation if v in metrics},
    }
    return (
        "### The chains side by side\n\n"
        + ablation_table(chains)
        + "\n\nThe same starts in every row (the matrix's seeds and episodes; mean success, per seed in "
        f"brackets). `{params.ablation.controller}` is the chain `params.yaml: ablation` sets beside "
        "this one (its README says how it was trained; `reports/ablation.json`).\n"
    )


def results_markdown(
    controller: Path, metrics: dict[str, Any], ablation: dict[str, Any] | None, params: Params
) -> str:
    """``results.md`` (the README's results block): the results table, then the ablation's where
    there is one."""
    results = results_table(metrics)
    if ablation is not None and params.ablation is not None:
        results += "\n" + ablation_section(controller, metrics, ablation, params)
    return results


def build_report(
    *,
    controller: Path,
    correctors: dict[str, Path],
    metrics_path: Path,
    sweep_path: Path | None,
    trajectories_path: Path,
    out: Path,
    params: Params,
    experts_path: Path | None = None,
    ablation_path: Path | None = None,
    render: bool = True,
    progress: Callable[[str], None] = lambda s: None,
) -> Path:
    """Write ``out/report.md``, ``out/results.md`` and ``out/figures/*``; returns the report's path.
    ``trajectories_path``: the evaluation's records (:func:`pipeline.evaluation.matrix.save_trajectories`)
    the plots and the video show. ``experts_path``: the experts' figures on their seed sets
    (``reports/experts.json``), if any. ``ablation_path``: the matrix of the chain set beside this
    one (``reports/ablation.json``, ``params.ablation``), if any: the report and ``results.md`` show
    both chains' hard and corrected rows side by side."""
    metrics = _null_to_nan(read_json(metrics_path, "evaluation matrix"))
    missing = [k for k in ("hard",) if k not in metrics]
    if missing or any("nominal" not in c or "disturbed" not in c for c in metrics.values()):
        raise JumpError(f"{metrics_path}: not an evaluation matrix (expected hard, ... x nominal, disturbed)")
    sweep = read_json(sweep_path, "sweep") if sweep_path is not None and sweep_path.exists() else None
    sweep = _null_to_nan(sweep) if sweep is not None else None  # (None itself would read as NaN)
    has_experts = experts_path is not None and experts_path.exists()
    experts = _null_to_nan(read_json(experts_path, "expert evaluation")) if has_experts else None
    has_ablation = ablation_path is not None and ablation_path.exists() and params.ablation is not None
    ablation = _null_to_nan(read_json(ablation_path, "ablation matrix")) if has_ablation else None
    fig_dir = out / FIGURES
    fig_dir.mkdir(parents=True, exist_ok=True)
    dt = params.env.control_dt

    curves = {}
    for ph in ("pushoff", "flight", "landing"):
        if (controller / ph / "curve.csv").exists():
            curves[ph] = _read_curve(controller / ph / "curve.csv")
    for v in ("bc", "rl"):
        if v in correctors and (correctors[v] / "curve.csv").exists():
            curves[f"corrector {v}"] = _read_curve(correctors[v] / "curve.csv")
    plot_training_curves(curves, fig_dir / "training_curves.png")
    progress("training curves")

    trained = {v for v, d in correctors.items() if (d / "model.zip").exists()}
    variants = [v for v in VARIANTS if v in metrics and (v in ("hard", "teacher") or v in trained)]
    trajs = {k: r for k, r in load_trajectories(trajectories_path).items() if k[0] in variants}
    if ("hard", "disturbed") not in trajs:
        raise JumpError(f"{trajectories_path}: no recorded hard-switching trajectories under Table 2")
    variants = [v for v in variants if (v, "disturbed") in trajs]  # the ones the evaluation recorded
    traj_seed = trajs[("hard", "disturbed")]["seed"]
    traj_envs = len(trajs[("hard", "disturbed")]["success"])
    plot_height(trajs, dt, fig_dir / "height.png")
    plot_trajectories_3d(trajs, fig_dir / "trajectories_3d.png")
    plot_corrections(metrics, "disturbed", fig_dir / "corrections.png")
    cyc = next((c for c in next(iter(metrics.values())) if c.endswith("_cycles")), None)
    if cyc:
        plot_cycles(metrics, cyc, fig_dir / "cycles.png")
    if sweep:
        plot_sweep(sweep, fig_dir / "sweep.png")
    progress("plots")

    corrected = next((v for v in ("rl", "bc", "teacher") if v in variants), None)
    media = ""
    if render and corrected:
        env, why = pick_env(trajs, corrected)
        times = ", ".join(f"{t:g}" for t in params.report.render.filmstrip_times)
        render_media(trajs, corrected, env, params, fig_dir)
        media = (
            f"Env {env} of evaluation seed {traj_seed} under Table 2 ({why}), hard switching (top) and "
            f"{corrected} (bottom), at t = {times} s:\n\n"
            f"![filmstrip]({FIGURES}/filmstrip.png)\n\nThe same two jumps side by side, followed by the "
            f"camera: [{FIGURES}/jump.mp4]({FIGURES}/jump.mp4).\n"
        )
        progress("filmstrip and video")

    results = results_markdown(controller, metrics, ablation, params)
    c0 = metrics["hard"]["nominal"]
    md = [
        "# One-legged jump: evaluation report",
        "",
        f"Built by `jump report` from the experts in `{controller}`, the correctors in "
        f"`{', '.join(str(p) for p in correctors.values()) or '-'}` and the matrix `{metrics_path}`. "
        f"Matrix cells: {c0['episodes']} episodes each, seeds {', '.join(map(str, c0['seeds']))}, the same "
        "starts for every variant. Definitions of every figure: `pipeline/evaluation/matrix.py`."
        + (
            f" The trained correctors act in these windows (`evaluate.corrector_windows`): {w}."
            if (w := acted_windows(metrics))
            else ""
        ),
        "",
        "## Beside the paper",
        "",
        paper_table(metrics),
        "",
        "The paper gives no success rates; its Table 2 results are Figs. 8-9 (without the corrector the "
        "robot falls, with it the jump is stable). Its landing error is against the target point; ours is "
        "the foot's first touchdown against the foot's start point (the robot jumps in place).",
        "",
        "## Results",
        "",
        results,
        "## The evaluation matrix",
        "",
        matrix_table(
            {v: {k: c for k, c in cs.items() if not k.endswith("_cycles")} for v, cs in metrics.items()}
        ),
        "",
        "## Posture discontinuity at the switches",
        "",
        "Largest change of the base's roll and pitch rate over the first control step of the incoming "
        "expert (10 ms), over all envs, and the largest action jump there.",
        "",
        posture_table(metrics),
        "",
        "## Landing point",
        "",
        landing_table(metrics),
        "",
        "## Where the episodes end",
        "",
        "The share of all episodes of each cell that fell in each phase (in any cycle) or ran out of "
        "time; the rest succeeded.",
        "",
        failures_table(metrics),
        "",
    ]
    if experts:
        md += [
            "## The experts, each on its own phase",
            "",
            "Each expert on its phase's start states, on disjoint start sets (seeds of "
            "`params.yaml: eval_experts`; none a training seed), 100 episodes each unless said "
            "(`jump eval-expert`). The apex is the top's, were the CoM to fly ballistically.",
            "",
            experts_table(experts),
            "",
        ]
    if cyc:
        md += [
            f"## Repeated jumps ({cyc})",
            "",
            "Target (issue 13, hard switching): success ≥ 0.90, every cycle's apex within ±5 % of 2.5 m.",
            "",
            cycles_table(metrics, cyc),
            "",
            f"![cycles]({FIGURES}/cycles.png)",
            "",
        ]
    if sweep:
        md += [
            "## Disturbance sweep (beyond the paper)",
            "",
            f"Success rate (landing scatter against the start, m) at k × Table 2, seeds "
            f"{', '.join(map(str, params.sweep.seeds))} × {params.sweep.episodes} episodes "
            "(`reports/sweep.json`).",
            "",
            sweep_table(sweep),
            "",
            f"![sweep]({FIGURES}/sweep.png)",
            "",
        ]
    md += [
        "## Plots",
        "",
        f"Training curves (paper Fig. 6): ![training curves]({FIGURES}/training_curves.png)",
        "",
        f"Top height over time, the first {traj_envs} envs of evaluation seed {traj_seed} (Figs. 8-9): "
        f"![height]({FIGURES}/height.png)",
        "",
        f"3-D paths of the top, landing and start points (Fig. 7): ![3-D]({FIGURES}/trajectories_3d.png)",
        "",
        f"Per-joint corrections per transition, Table 2 (Fig. 10): ![corrections]({FIGURES}/corrections.png)",
        "",
        "## The jump, rendered (Fig. 5)",
        "",
        media or "(not rendered)",
    ]
    (out / "results.md").write_text(results)
    path = out / "report.md"
    tmp = path.with_name(".report.md.tmp")
    tmp.write_text("\n".join(md) + "\n")
    tmp.replace(path)
    return path
