"""The ``jump`` command line: one sub-command per pipeline stage (typer + rich).

Errors in user input (a bad params key, an unknown phase, a wrong shape, a missing file) print one
red line and exit with code 2; no traceback wall.
"""

from __future__ import annotations

import functools
import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("HF_DATASETS_OFFLINE", "1")

import typer  # noqa: E402
from rich.console import Console  # noqa: E402
from rich.table import Table  # noqa: E402

from pipeline.errors import JumpError  # noqa: E402

console = Console()
err_console = Console(stderr=True)

app = typer.Typer(
    help="Phase-wise modular RL of a one-legged robot's jump: robot, envs, experts, "
    "transition datasets, corrector, evaluation.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
env_app = typer.Typer(help="The robot and its batched MuJoCo environment.", no_args_is_help=True)
bench_app = typer.Typer(help="Throughput benchmarks (ratios measured in one run).", no_args_is_help=True)
app.add_typer(env_app, name="env")
app.add_typer(bench_app, name="bench")

PARAMS_OPT = typer.Option(Path("params.yaml"), "--params", help="params.yaml to read.")


def user_errors(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Turn :class:`JumpError` (and missing files) into one red line and exit code 2."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except (JumpError, FileNotFoundError) as exc:
            err_console.print(f"[bold red]error:[/] {exc}", highlight=False)
            raise typer.Exit(code=2) from None

    return wrapper


def write_json(path: Path, obj: Any) -> None:
    """Write JSON atomically (temp file + rename), creating parent folders."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(obj, indent=2, sort_keys=False) + "\n")
    tmp.replace(path)


@env_app.command("info")
@user_errors
def env_info(
    as_json: bool = typer.Option(False, "--json", help="Print JSON instead of tables."),
) -> None:
    """Print the robot's dimensions, masses, torque limits and the 22-d state layout."""
    from pipeline.robot import robot_info

    info = robot_info()
    if as_json:
        console.print_json(json.dumps(info))
        return
    console.print(f"[bold]MJCF[/] {info['mjcf']}")
    console.print(
        f"total mass {info['total_mass_kg']:.1f} kg, standing top height "
        f"{info['standing_top_height_m']:.2f} m, physics dt {info['physics_timestep_s']} s"
    )
    t = Table(title="joints (actuated, torque-controlled)")
    for col in ("#", "joint", "range (rad)", "torque limit (N m)"):
        t.add_column(col)
    for i, j in enumerate(info["joints"], start=1):
        lo, hi = info["joint_ranges_rad"][j]
        t.add_row(str(i), j, f"[{lo:+.2f}, {hi:+.2f}]", f"{info['torque_limits_Nm'][j]:.0f}")
    console.print(t)
    t = Table(title="bodies")
    t.add_column("body")
    t.add_column("mass (kg)")
    for b, m in info["body_masses_kg"].items():
        t.add_row(b, f"{m:.2f}")
    console.print(t)
    console.print(
        "segment lengths (m): " + ", ".join(f"{k} {v}" for k, v in info["segment_lengths_m"].items())
    )
    console.print("state s_t (22): " + " ".join(f"{i}:{n}" for i, n in enumerate(info["state_layout"])))
    console.print(f"action a_t (6): {info['action']}")


@bench_app.command("env")
@user_errors
def bench_env(
    phase: str = typer.Option("pushoff", help="Phase whose episodes are stepped."),
    num_envs: int = typer.Option(0, help="Envs in the batch (0: params env.num_envs)."),
    steps: int = typer.Option(0, help="Batched-env steps timed (0: params bench.env_steps)."),
    seed: int = typer.Option(0, help="Seed of the envs and the random actions."),
    out: Path | None = typer.Option(None, help="Write the figures as JSON here."),
    params: Path = PARAMS_OPT,
) -> None:
    """Raw MuJoCo vs the batched env vs SB3 DummyVecEnv, with ratios, in one run (< 2 min)."""
    from pipeline.bench import run_env_bench
    from pipeline.config import check_phase, load_params

    p = load_params(params)
    check_phase(phase)
    if num_envs < 0 or steps < 0:
        raise JumpError("--num-envs and --steps must be >= 0")
    with console.status("benchmarking") as status:
        res = run_env_bench(
            p,
            phase=phase,
            num_envs=num_envs or None,
            env_steps=steps or None,
            seed=seed,
            progress=lambda msg: status.update(f"benchmarking: {msg}"),
        )
    t = Table(title=f"env throughput ({res['num_envs']} envs, {res['substeps']} substeps)")
    t.add_column("measure")
    t.add_column("value", justify="right")
    for k, v in res.items():
        if isinstance(v, float):
            t.add_row(k, f"{v:,.3f}" if "ratio" in k else f"{v:,.0f}")
    console.print(t)
    console.print(
        f"batched env = {res['ratio_vs_raw_2threads']:.0%} of the raw {res['nthread']}-thread "
        f"physics ceiling, {res['ratio_vs_dummyvec']:.1f}x DummyVecEnv"
    )
    if out:
        write_json(out, res)
        console.print(f"wrote {out}")


@app.command("train-expert")
@user_errors
def train_expert_cmd(
    phase: str = typer.Argument(..., help="pushoff, flight or landing."),
    out: Path | None = typer.Option(None, help="Expert folder (default models/experts/PHASE)."),
    profile: str | None = typer.Option(None, help="smoke or full (default: params profile)."),
    timesteps: int = typer.Option(0, help="Override the profile's training timesteps (0: profile)."),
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
    from pipeline.experts import train_expert

    p = load_params(params)
    check_phase(phase)
    if checkpoint_every < 0 or timesteps < 0 or num_envs < 0:
        raise JumpError("--timesteps, --num-envs and --checkpoint-every must be >= 0")
    if checkpoint_every:
        p = dataclasses.replace(p, train=dataclasses.replace(p.train, checkpoint_every=checkpoint_every))
    total = timesteps or p.budget(phase, profile)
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
        task = bar.add_task("train", total=total, info="")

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
            seed=p.seed if seed is None else seed,
            resume=resume,
            num_envs=num_envs or None,
            progress=progress,
        )
    console.print(
        f"{phase}: {meta['timesteps']:,} steps in {meta['wall_s']:.0f} s "
        f"({meta['timesteps'] / max(meta['wall_s'], 1e-9):,.0f} steps/s) -> {out}"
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
    from pipeline.eval_expert import evaluate_expert

    p = load_params(params)
    if not model.exists():
        raise JumpError(f"model not found: {model}")
    res = evaluate_expert(phase, model, p, episodes=episodes, seed=seed)
    t = Table(title=f"{phase} expert, {episodes} episodes, seed {seed}")
    t.add_column("measure")
    t.add_column("value", justify="right")
    for k, v in res.items():
        if isinstance(v, float | int) and not isinstance(v, bool):
            t.add_row(k, f"{v:.4g}")
    console.print(t)
    if out:
        write_json(out, res)
        console.print(f"wrote {out}")


def main() -> None:  # pragma: no cover
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
