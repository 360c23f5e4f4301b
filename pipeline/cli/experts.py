"""``jump train-expert|train-pushoff-repeat|train-robust|eval-expert|release-experts|restore-nominal``: the
phase experts."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.table import Table

from pipeline.cli import PARAMS_OPT, app, console, user_errors, write_json
from pipeline.config import CHAIN_DIR, EXPERTS_DIR
from pipeline.errors import JumpError


@app.command("train-expert")
@user_errors
def train_expert_cmd(
    phase: str = typer.Argument(..., help="pushoff, flight or landing."),
    out: Path | None = typer.Option(None, help="Expert folder (default models/experts/PHASE)."),
    profile: str | None = typer.Option(None, help="smoke or full (default: params profile)."),
    timesteps: int = typer.Option(0, help="Override the profile's training timesteps (0: profile)."),
    finetune_timesteps: int = typer.Option(
        -1, help="Fine-tune timesteps after that, where the phase has a fine-tune (-1: profile; 0: none)."
    ),
    seed: int | None = typer.Option(None, help="Seed (default: params seed)."),
    num_envs: int = typer.Option(0, help="Envs (0: params env.num_envs)."),
    checkpoint_every: int = typer.Option(0, help="Updates between checkpoints (0: params)."),
    resume: bool = typer.Option(False, "--resume", help="Continue from OUT/checkpoint if it exists."),
    params: Path = PARAMS_OPT,
) -> None:
    """Train one phase expert with SB3 PPO on the batched env (checkpoints, resumable, curves)."""
    import dataclasses

    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    from pipeline.config import check_phase, load_params
    from pipeline.experts.train import train_expert

    p = load_params(params)
    check_phase(phase)
    if checkpoint_every < 0 or timesteps < 0 or num_envs < 0:
        raise JumpError("--timesteps, --num-envs and --checkpoint-every must be >= 0")
    if checkpoint_every:
        p = dataclasses.replace(p, train=dataclasses.replace(p.train, checkpoint_every=checkpoint_every))
    total = timesteps or p.budget(phase, profile)
    finetune = p.finetune_budget(phase, profile) if finetune_timesteps < 0 else finetune_timesteps
    out = out or Path("models/experts") / phase
    with Progress(
        TextColumn(f"[bold]{phase}[/]"),
        BarColumn(),
        TextColumn("{task.completed:,.0f}/{task.total:,.0f} steps"),
        TextColumn("{task.fields[info]}"),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=console,
    ) as bar:
        task = bar.add_task("train", total=total + (finetune if p.phase(phase).finetune else 0), info="")

        def progress(steps: int, row: dict) -> None:
            bar.update(
                task,
                completed=steps,
                info=f"R {row['reward_mean']:.3f} succ {row['success_rate']:.2f} {row['sps']:,.0f} sps",
            )

        meta = train_expert(
            phase,
            p,
            out,
            total_timesteps=total,
            finetune_timesteps=finetune,
            seed=p.seed if seed is None else seed,
            resume=resume,
            num_envs=num_envs or None,
            progress=progress,
        )
    console.print(
        f"{phase}: {meta['timesteps']:,} steps in {meta['wall_s']:.0f} s "
        f"({meta['timesteps'] / max(meta['wall_s'], 1e-9):,.0f} steps/s) -> {out}"
    )


@app.command("train-pushoff-repeat")
@user_errors
def train_pushoff_repeat_cmd(
    crouch: Path = typer.Option(
        Path("models/experts/pushoff_crouch"), help="The crouch-trained push-off expert to go on from."
    ),
    flight: Path = typer.Option(Path("models/experts/flight"), help="Flight expert of the chain."),
    landing: Path = typer.Option(Path("models/experts/landing"), help="Landing expert of the chain."),
    out: Path = typer.Option(Path("models/experts/pushoff"), help="Expert folder to write."),
    timesteps: int = typer.Option(0, help="Steps of the repeat leg (0: params repeat.timesteps_<profile>)."),
    profile: str | None = typer.Option(None, help="smoke or full (default: params profile)."),
    seed: int | None = typer.Option(None, help="Seed (default: params seed; the env uses seed + 2)."),
    resume: bool = typer.Option(False, "--resume", help="Continue from OUT/checkpoint if it exists."),
    params: Path = PARAMS_OPT,
) -> None:
    """The push-off that jumps again: go on from CROUCH with starts mixed from its crouches and the
    chain's 3 -> 1 hand-overs (params ``repeat``); writes OUT and OUT/start_bank.npz."""
    from pipeline.config import load_params
    from pipeline.experts.train import train_pushoff_repeat

    p = load_params(params)
    if timesteps < 0:
        raise JumpError("--timesteps must be >= 0")
    steps = timesteps or p.repeat_budget(profile)
    with console.status(f"push-off repeat leg: {steps:,} steps (bank, then PPO)"):
        meta = train_pushoff_repeat(
            p,
            out,
            crouch=crouch,
            flight=flight,
            landing=landing,
            timesteps=steps,
            seed=p.seed if seed is None else seed,
            resume=resume,
        )
    console.print(f"pushoff (repeat): {meta['timesteps']:,} steps in {meta['wall_s']:.0f} s -> {out}")


@app.command("train-robust")
@user_errors
def train_robust_cmd(
    nominal: Path = typer.Option(
        Path(EXPERTS_DIR), help="The nominal chain to go on from (pushoff/, flight/, landing/)."
    ),
    out: Path = typer.Option(Path(CHAIN_DIR), help="Folder of the robust chain (one folder per phase)."),
    profile: str | None = typer.Option(None, help="smoke or full (default: params profile)."),
    seed: int | None = typer.Option(None, help="Seed (default: params seed; the legs use seed + 4, 5, 6)."),
    resume: bool = typer.Option(False, "--resume", help="Keep finished legs; continue from checkpoints."),
    draws: int | None = typer.Option(
        None, min=1, help="Whole chains to train, the best on validation kept (default: params robust.draws)."
    ),
    draw_stop_cycles: float | None = typer.Option(
        None,
        min=0.0,
        max=1.0,
        help="Stop drawing once a draw completes this share of the validation's nominal cycles "
        "(default: params robust.draw_stop_cycles).",
    ),
    params: Path = PARAMS_OPT,
) -> None:
    """The robust chain (params ``robust``): PPO goes on from each NOMINAL expert in chain order, the
    push-off from Table 2 x U(0, scale_max) crouches, the flight from its takeoffs, the landing from
    those touchdowns. ``scale_max`` 0 copies NOMINAL. With ``robust.draws`` > 1, that many chains
    (training seeds SEED, SEED + draw_stride, ...) in OUT/draws/, the best on the chain's validation
    starts copied into OUT (with ``robust.draw_stop_cycles``, no more draws after a good enough one)."""
    import dataclasses

    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from pipeline.config import PHASES, load_params
    from pipeline.experts.train import train_robust_chain

    p = load_params(params)
    if profile is not None:
        p = dataclasses.replace(p, profile=profile)
        p.profile_value(0, 0)  # an unknown profile: one clear error before any work
    over = {"draws": draws, "draw_stop_cycles": draw_stop_cycles}
    over = {k: v for k, v in over.items() if v is not None}
    if over:
        if p.robust is None:
            flags = ", ".join("--" + k.replace("_", "-") for k in over)
            raise JumpError(f"{flags}: params.yaml has no 'robust' block")
        p = dataclasses.replace(p, robust=dataclasses.replace(p.robust, **over))
    with Progress(
        TextColumn("[bold]{task.description}[/]"),
        BarColumn(),
        TextColumn("{task.completed:,.0f}/{task.total:,.0f} steps"),
        TextColumn("{task.fields[info]}"),
        TimeElapsedColumn(),
        console=console,
    ) as bar:
        tasks = {ph: bar.add_task(f"robust {ph}", total=p.robust_budget(ph) or 1, info="") for ph in PHASES}

        def progress(phase: str):
            def show(steps: int, row: dict) -> None:
                info = f"R {row['reward_mean']:.3f} succ {row['success_rate']:.2f} {row['sps']:,.0f} sps"
                bar.update(tasks[phase], completed=steps, info=info)

            return show

        metas = train_robust_chain(
            p, nominal, out, seed=p.seed if seed is None else seed, resume=resume, progress=progress
        )
    for ph, m in metas.items():
        console.print(f"{ph}: {m['timesteps']:,} steps -> {out / ph}")
    rec = metas["pushoff"].get("chain_draws")
    for r in rec["draws"] if rec else []:
        won = " (kept)" if r["seed"] == rec["winner"] else ""
        console.print(
            f"draw seed {r['seed']}: five nominal cycles {r['nominal_cycles_success']:.2f}, "
            f"Table 2 {r['table2_success']:.2f}{won}"
        )


@app.command("eval-expert")
@user_errors
def eval_expert_cmd(
    phase: str = typer.Argument(..., help="pushoff, flight or landing."),
    model: Path = typer.Option(..., help="Expert folder (or its model.zip)."),
    episodes: int = typer.Option(100, help="Episodes (one env each)."),
    seed: int = typer.Option(0, help="Seed of the initial states."),
    out: Path | None = typer.Option(None, help="Write the figures as JSON here."),
    params: Path = PARAMS_OPT,
) -> None:
    """Judge one expert on its own phase's initial-state distribution."""
    from pipeline.config import load_params
    from pipeline.experts.evaluate import evaluate_expert

    p = load_params(params)
    if not model.exists():
        raise JumpError(f"model not found: {model}")
    res = evaluate_expert(phase, model, p, episodes=episodes, seed=seed)
    chain = res.get("chain")
    t = Table(title=f"{phase} expert, {episodes} episodes, seed {seed}")
    t.add_column("measure")
    t.add_column("training starts" if chain else "value", justify="right")
    if chain:
        t.add_column("chain starts", justify="right")
    for k, v in res.items():
        if isinstance(v, float | int) and not isinstance(v, bool):
            t.add_row(k, f"{v:.4g}", *([f"{chain[k]:.4g}"] if chain and k in chain else []))
    console.print(t)
    if out:
        write_json(out, res)
        console.print(f"wrote {out}")


@app.command("release-experts")
@user_errors
def release_experts_cmd(
    src: Path = typer.Option(
        Path(CHAIN_DIR), help="The chain's experts (one folder per phase; DVC stage train_robust)."
    ),
    nominal: Path = typer.Option(
        Path(EXPERTS_DIR), help="The nominal chain's legs: pushoff_crouch/ (the flight's bank source)."
    ),
    dst: Path = typer.Option(Path("models/release"), help="Release folder (tracked in git)."),
    episodes: int = typer.Option(0, help="Evaluation episodes per phase and seed (0: params eval_experts)."),
    seed: list[int] = typer.Option(
        [], help="Evaluation seed, repeatable (default: params eval_experts.seeds)."
    ),
    params: Path = PARAMS_OPT,
) -> None:
    """Copy the trained experts into the release folder with a model card and eval figures."""
    from pipeline.config import load_params
    from pipeline.evaluation.release import release_experts
    from pipeline.experts.evaluate import summary

    p = load_params(params)
    ev = p.eval_experts
    seeds = seed or (list(ev.seeds) if ev else [1000])
    n = episodes or (ev.episodes if ev else 100)
    res = release_experts(src, dst, p, episodes=n, seeds=seeds, extra_src=nominal)
    for r in res.values():
        console.print(summary(r))
    console.print(f"wrote {dst}/MODEL_CARD.md")


@app.command("restore-nominal")
@user_errors
def restore_nominal_cmd(
    src: Path = typer.Option(
        Path("models/release/nominal"),
        help="The released nominal chain (pushoff_crouch/ flight/ landing/ pushoff/).",
    ),
) -> None:
    """Restore the nominal experts' DVC stages (train_pushoff_crouch, train_flight, train_landing,
    train_pushoff) from the release into the workspace and the DVC cache, when dvc.lock says they
    made exactly these files, so that `dvc repro` on a fresh clone starts at train_robust (~66 min
    less on a 2-core machine). Run from the repository root; on any mismatch nothing changes."""
    from pipeline.evaluation.release import NOMINAL_STAGES, restore_nominal

    for stage in restore_nominal(src):
        console.print(f"{stage}: restored {EXPERTS_DIR}/{NOMINAL_STAGES[stage]} from {src} (up to date)")
