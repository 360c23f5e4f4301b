"""``jump rollout|evaluate|report``: the composed controller and the report."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from pipeline.cli import MAX_SEED, PARAMS_OPT, app, console, user_errors, write_json
from pipeline.errors import JumpError


@app.command("rollout")
@user_errors
def rollout_cmd(
    controller: Path = typer.Option(Path("models/release"), help="Folder with pushoff/, flight/, landing/."),
    envs: int = typer.Option(4, help="Envs rolled out."),
    seconds: float = typer.Option(5.0, help="Simulated seconds (two jumps take about 4 s)."),
    seed: int = typer.Option(0, help="Seed of the start states."),
    disturb: str = typer.Option("none", help="none or table2."),
    out: Path = typer.Option(Path("reports/rollout.npz"), help="Trajectory file (npz)."),
    params: Path = PARAMS_OPT,
) -> None:
    """Run the composed controller (hard switching) and save its trajectory for plots."""
    import numpy as np

    from pipeline.config import load_params
    from pipeline.control.composed import ComposedController
    from pipeline.control.rollout import SwitchLog, Trajectory, record_fields, rollout
    from pipeline.experts.policy import load_experts
    from pipeline.task.disturbance import Disturbance

    p = load_params(params)
    if envs <= 0 or seconds <= 0:
        raise JumpError("--envs and --seconds must be > 0")
    ctl = ComposedController(
        load_experts(controller), p, num_envs=envs, seed=seed, disturbance=Disturbance(disturb)
    )
    traj = Trajectory(
        record_fields(
            "state", "phase", "a_select", "a_final", "a_trans", "active", "win_open", "top", "foot", "fall"
        )
    )
    log = SwitchLog()
    rollout(ctl, [traj, log], max_steps=int(round(seconds / p.env.control_dt)))
    rec, switches = traj.arrays(), log.rows
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp.npz")
    np.savez_compressed(
        tmp,
        dt=p.env.control_dt,
        switches=np.array(switches).reshape(-1, 3),
        **rec,
    )
    tmp.replace(out)
    console.print(f"{len(switches)} switches, {int(rec['fall'].any(0).sum())} falls -> {out}")


@app.command("evaluate")
@user_errors
def evaluate_cmd(
    controller: Path = typer.Option(Path("models/release"), help="Folder with pushoff/, flight/, landing/."),
    variant: str = typer.Option(
        "hard", help="hard (no corrector), teacher (the BC label as an oracle), bc or rl (trained corrector)."
    ),
    corrector: Path | None = typer.Option(
        None, help="Corrector folder for bc / rl (default: <controller>/corrector/<variant>)."
    ),
    disturb: str = typer.Option("none", help="none or table2 (the paper's initial-state errors)."),
    scale: float = typer.Option(1.0, help="Disturbance = Table 2 x this (with --disturb table2)."),
    episodes: int = typer.Option(100, help="Envs, one jump cycle each."),
    seed: int = typer.Option(0, help="Seed of the start states (same for every variant)."),
    cycles: int = typer.Option(1, help="Consecutive jump cycles K; success = K cycles without a fall."),
    corrector_windows: str | None = typer.Option(
        None,
        help="Where a bc / rl corrector acts: start+t12, all, ... (default: evaluate.corrector_windows).",
    ),
    out: Path | None = typer.Option(None, help="Write the JSON cell here."),
    params: Path = PARAMS_OPT,
) -> None:
    """Run the composed controller through K jump cycles 1 -> 2 -> 3 -> 1 and report."""
    from pipeline.config import load_params
    from pipeline.evaluation.matrix import evaluate, parse_windows
    from pipeline.task.disturbance import Disturbance

    if episodes <= 0:
        raise JumpError(f"--episodes must be > 0, got {episodes}")
    if scale < 0:
        raise JumpError(f"--scale must be >= 0, got {scale}")
    disturbance = Disturbance(disturb, scale)
    p = load_params(params)
    if corrector_windows is not None:
        p = p.with_corrector_windows(parse_windows(corrector_windows))
    res = evaluate(
        controller,
        p,
        variant=variant,
        disturbance=disturbance,
        episodes=episodes,
        seed=seed,
        corrector_dir=corrector,
        cycles=cycles,
    )
    console.print_json(json.dumps(res))
    if out:
        write_json(out, res)


@app.command("compare")
@user_errors
def compare_cmd(
    entries: list[str] = typer.Argument(
        ...,
        help="[LABEL=]CONTROLLER[:VARIANT[:CORRECTOR[:WINDOWS]]], the first is the baseline; e.g. "
        "release=models/release new=/tmp/chain new_rl=/tmp/chain:rl all=models/release:rl::all "
        "(WINDOWS: where its corrector acts, start+t12 or all; default: params evaluate.corrector_windows).",
        show_default=False,
    ),
    condition: str = typer.Option(
        "disturbed", help="nominal, disturbed (Table 2), disturbed_2x or nominal_5_cycles (the matrix's)."
    ),
    seeds: str = typer.Option(
        "201,202,203", help="Comma-separated seed sets (none the pipeline trains or evaluates on by default)."
    ),
    episodes: int = typer.Option(100, help="Envs per seed set."),
    out: Path | None = typer.Option(None, help="Write the comparison (JSON) here."),
    params: Path = PARAMS_OPT,
) -> None:
    """Controllers on the same starts: success per seed set, and each one's difference from the first
    with its paired standard error ("what changed")."""
    from rich.table import Table

    from pipeline.config import load_params
    from pipeline.evaluation.compare import compare, format_table, parse_entry

    try:
        seed_list = [int(s) for s in seeds.split(",") if s.strip()]
    except ValueError:
        raise JumpError(f"--seeds must be comma-separated integers, got {seeds!r}") from None
    bad = [s for s in seed_list if not 0 <= s <= MAX_SEED]
    if bad:
        raise JumpError(f"--seeds must be in 0 .. {MAX_SEED}, got {bad[0]}")
    p = load_params(params)
    parsed = [parse_entry(e) for e in entries]
    res = compare(
        parsed,
        p,
        condition=condition,
        seeds=seed_list,
        episodes=episodes,
        progress=lambda label, s: console.print(f"[dim]{label}: seed {s} done[/]", highlight=False),
    )
    rows = format_table(res)
    table = Table(title=f"{condition}, seeds {', '.join(map(str, seed_list))} x {episodes}")
    for h in rows[0]:
        table.add_column(h)
    for r in rows[1:]:
        table.add_row(*r)
    console.print(table)
    if out:
        write_json(out, res)


@app.command("report")
@user_errors
def report_cmd(
    controller: Path = typer.Option(
        Path("models/release"),
        help="Experts folder (pushoff/, flight/, landing/); models/release: no training.",
    ),
    correctors: Path | None = typer.Option(
        None, help="Folder with the bc/ and rl/ correctors (default: <controller>/corrector)."
    ),
    metrics: Path | None = typer.Option(
        None, help="Evaluation matrix JSON (default: <controller>/corrector/eval.json; the stage: reports/)."
    ),
    sweep: Path | None = typer.Option(None, help="Sweep JSON (default: <controller>/corrector/sweep.json)."),
    ablation: Path | None = typer.Option(
        None,
        help="The matrix of the chain set beside this one (params.yaml: ablation; default: "
        "<controller>/corrector/ablation.json, shown where it exists).",
    ),
    trajectories: Path | None = typer.Option(
        None,
        help="The evaluation's recorded trajectories (the evaluate stage: reports/trajectories.npz). "
        "Default: trajectories.npz beside the matrix, else recorded now into <out>/.",
    ),
    out: Path = typer.Option(Path("reports/quick"), help="Folder for report.md, results.md and figures/."),
    render: bool = typer.Option(True, help="Render the filmstrip and the video (MuJoCo offscreen, EGL)."),
    readme: Path | None = typer.Option(None, help="Also copy the results table into this README's block."),
    params: Path = PARAMS_OPT,
) -> None:
    """Build the report: the matrix beside the paper, plots, filmstrip and video (a few minutes).

    With the defaults it runs on the released models and their stored matrix and sweep: a quick look
    at the method without training. `dvc repro` runs it on the pipeline's own models (stage report).
    """
    from pipeline.config import load_params
    from pipeline.evaluation.matrix import VARIANTS, record_trajectories, save_trajectories
    from pipeline.reporting.readme import update_readme
    from pipeline.reporting.report import build_report

    p = load_params(params)
    cdir = correctors or controller / "corrector"
    found = {v: cdir / v for v in ("bc", "rl") if (cdir / v).exists()}  # curves even if not trained
    dirs = {v: d for v, d in found.items() if (d / "model.zip").exists()}
    metrics_path = metrics or controller / "corrector" / "eval.json"
    traj = trajectories or metrics_path.parent / "trajectories.npz"
    if trajectories is None and not traj.exists():  # the evaluation records them, on its first seed
        variants = [v for v in VARIANTS if v in ("hard", "teacher") or v in dirs]
        console.print(f"[dim]recording {', '.join(variants)} on {p.evaluate.record_envs} envs[/]")
        recorded = record_trajectories(controller, p, variants=variants, corrector_dirs=dirs)
        traj = save_trajectories(out / "trajectories.npz", recorded)
    path = build_report(
        controller=controller,
        correctors=found,
        metrics_path=metrics_path,
        sweep_path=sweep or controller / "corrector" / "sweep.json",
        trajectories_path=traj,
        experts_path=controller / "eval.json",
        ablation_path=ablation or controller / "corrector" / "ablation.json",
        out=out,
        params=p,
        render=render,
        progress=lambda s: console.print(f"[dim]{s}[/]"),
    )
    console.print(f"report -> {path}")
    if readme is not None:
        changed = update_readme(readme, (out / "results.md").read_text())
        console.print(f"{readme}: results block {'updated' if changed else 'unchanged'}")
