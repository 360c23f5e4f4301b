"""``jump train-corrector bc|rl`` and ``jump release-corrector``: the skill-transition corrector."""

from __future__ import annotations

from pathlib import Path

import typer

from pipeline.cli import PARAMS_OPT, app, console, user_errors
from pipeline.config import CHAIN_DIR
from pipeline.errors import JumpError

corrector_app = typer.Typer(
    help="Train the skill-transition corrector: behaviour cloning, then PPO fine-tuning.",
    no_args_is_help=True,
)
app.add_typer(corrector_app, name="train-corrector")

CONTROLLER_OPT = typer.Option(Path(CHAIN_DIR), help="Folder with the experts pushoff/, flight/, landing/.")


def _bar(label: str, total: int, unit: str):
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    bar = Progress(
        TextColumn(f"[bold]{label}[/]"),
        BarColumn(),
        TextColumn("{task.completed:,.0f}/{task.total:,.0f} " + unit),
        TextColumn("{task.fields[info]}"),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=console,
    )
    return bar, bar.add_task(label, total=total, info="")


@corrector_app.command("bc")
@user_errors
def bc_cmd(
    data: Path = typer.Option(Path("data/transitions"), help="Root of the t31, t12, t23 datasets."),
    search: Path | None = typer.Option(
        None, help="Root of the search-labelled start dataset (data/search), if any."
    ),
    controller: Path = CONTROLLER_OPT,
    out: Path = typer.Option(Path("models/corrector/bc"), help="Corrector folder to write."),
    profile: str | None = typer.Option(None, help="smoke or full (default: params profile)."),
    epochs: int = typer.Option(0, help="Override the profile's epochs (0: profile)."),
    seed: int | None = typer.Option(None, help="Seed (default: params seed)."),
    params: Path = PARAMS_OPT,
) -> None:
    """Behaviour cloning of the teacher label on the harvested LeRobot datasets."""
    from pipeline.config import load_params
    from pipeline.corrector.bc import dataset_roots, train_bc
    from pipeline.experts.policy import load_experts

    p = load_params(params)
    if epochs < 0:
        raise JumpError(f"--epochs must be >= 0, got {epochs}")
    bc = p.corrector.bc
    n = epochs or p.profile_value(bc.epochs_smoke, bc.epochs_full, profile)
    bar, task = _bar("bc", n, "epochs")
    with bar:
        meta = train_bc(
            dataset_roots(data, search),
            load_experts(controller),
            p,
            out,
            epochs=n,
            seed=p.seed if seed is None else seed,
            progress=lambda e, row: bar.update(
                task, completed=e, info=f"train {row['train_loss']:.4f} val {row['val_loss']:.4f}"
            ),
        )
    per = ", ".join(f"{t} {v:.4f}" for t, v in meta["val_loss_per_transition"].items())
    console.print(f"bc: validation loss {meta['val_loss']:.4f} ({per}) in {meta['wall_s']:.0f} s -> {out}")


@corrector_app.command("rl")
@user_errors
def rl_cmd(
    bc: Path = typer.Option(Path("models/corrector/bc"), help="The BC corrector to start from."),
    controller: Path = CONTROLLER_OPT,
    out: Path = typer.Option(Path("models/corrector/rl"), help="Corrector folder to write."),
    profile: str | None = typer.Option(None, help="smoke or full (default: params profile)."),
    timesteps: int = typer.Option(0, help="Override the profile's timesteps (0: profile)."),
    resume: bool = typer.Option(False, "--resume", help="Continue from OUT/checkpoint if it exists."),
    params: Path = PARAMS_OPT,
) -> None:
    """PPO fine-tuning of the corrector on disturbed jump cycles (Table 2 x corrector.rl.disturb_scale)."""
    from pipeline.config import load_params
    from pipeline.corrector.rl import selection_line, train_rl
    from pipeline.experts.policy import load_experts

    p = load_params(params)
    if timesteps < 0:
        raise JumpError(f"--timesteps must be >= 0, got {timesteps}")
    rl = p.corrector.rl
    total = timesteps or p.profile_value(rl.timesteps_smoke, rl.timesteps_full, profile)
    bar, task = _bar("rl", total, "steps")
    with bar:
        meta = train_rl(
            bc,
            load_experts(controller),
            p,
            out,
            total_timesteps=total,
            resume=resume,
            progress=lambda s, row: bar.update(
                task, completed=s, info=f"R {row['reward_mean']:.3f} cycle succ {row['success_rate']:.2f}"
            ),
        )
    console.print(
        f"rl: {meta['timesteps']:,} steps in {meta['wall_s']:.0f} s "
        f"({meta['steps_per_s']:,.0f} steps/s) -> {out}"
    )
    if line := selection_line(meta):
        console.print(line)


@app.command("release-corrector")
@user_errors
def release_corrector_cmd(
    src: Path = typer.Option(Path("models/corrector"), help="Trained correctors (bc/, rl/)."),
    dst: Path = typer.Option(Path("models/release/corrector"), help="Release folder (tracked in git)."),
    metrics: Path = typer.Option(
        Path("reports/metrics.json"),
        help="The matrix of these models (the evaluate stage's) -> DST/eval.json.",
    ),
    sweep: Path = typer.Option(Path("reports/sweep.json"), help="Their disturbance sweep -> DST/sweep.json."),
    ablation: Path = typer.Option(
        Path("reports/ablation.json"),
        help="The matrix of the chain set beside them (evaluate_ablation), if any -> DST/ablation.json.",
    ),
) -> None:
    """Copy the trained correctors (bc, rl) into the release folder with a model card, and the
    evaluation of the same models (the evaluate and sweep stages' JSON, and the ablation's where it
    exists) beside them."""
    import shutil

    from pipeline.evaluation.release import release_corrector, write_corrector_evaluation

    for f in (metrics, sweep):
        if not f.exists():
            raise JumpError(f"{f} not found: run `dvc repro evaluate sweep` on these models first")
    release_corrector(src, dst)
    shutil.copy(metrics, dst / "eval.json")
    shutil.copy(sweep, dst / "sweep.json")
    written = ["MODEL_CARD.md", "eval.json", "sweep.json"]
    if ablation.exists():
        shutil.copy(ablation, dst / "ablation.json")
        written.append("ablation.json")
    write_corrector_evaluation(dst)
    console.print("wrote " + ", ".join(f"{dst}/{f}" for f in written))


@app.command("search-teacher")
@user_errors
def search_teacher_cmd(
    controller: Path = CONTROLLER_OPT,
    out: Path = typer.Option(Path("data/search"), help="Root of the labelled dataset (writes OUT/start)."),
    profile: str | None = typer.Option(None, help="smoke or full (default: params profile)."),
    starts: int = typer.Option(0, help="Override the profile's number of searched starts (0: profile)."),
    envs: int = typer.Option(100, help="Envs per batch of starts."),
    params: Path = PARAMS_OPT,
) -> None:
    """Label the cycle start's corrections by search on copies of the simulation -> OUT/start (LeRobot)."""
    from pipeline.config import load_params
    from pipeline.corrector.search import search_labels, write_search_dataset
    from pipeline.experts.policy import load_experts

    p = load_params(params)
    if starts < 0 or envs <= 0:
        raise JumpError("--starts must be >= 0 and --envs > 0")
    sc = p.corrector.search
    n = starts or p.profile_value(sc.starts_smoke, sc.starts_full, profile)
    bar, task = _bar("search", -(-n // envs), "batches")
    with bar:
        eps, rep = search_labels(
            load_experts(controller), p, starts=n, seed=sc.seed, num_envs=min(envs, n),
            progress=lambda b, total: bar.update(task, completed=b),
        )  # fmt: skip
    write_search_dataset(out, eps, rep)
    console.print(
        f"search: {rep['starts']} starts, touchdown CoM-foot median "
        f"{rep['touchdown_offset_median_zero']:.3f} m "
        f"-> {rep['touchdown_offset_median_best']:.3f} m with the labels -> {out / 'start'}"
    )
    if "share_success_best" in rep:
        console.print(
            f"search: cycles completed {rep['share_success_zero']:.2f} without a correction "
            f"-> {rep['share_success_best']:.2f} with the labels"
        )
