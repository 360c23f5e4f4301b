"""``jump bench env|ppo``: throughput benchmarks."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.table import Table

from pipeline.cli import PARAMS_OPT, app, console, user_errors, write_json
from pipeline.errors import JumpError

bench_app = typer.Typer(help="Throughput benchmarks (ratios measured in one run).", no_args_is_help=True)
app.add_typer(bench_app, name="bench")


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


@bench_app.command("ppo")
@user_errors
def bench_ppo(
    phase: str = typer.Option("pushoff", help="Phase trained."),
    updates: int = typer.Option(4, help="PPO updates timed (100 envs x n_steps each)."),
    seed: int = typer.Option(0, help="Seed."),
    controller: Path | None = typer.Option(
        Path("models/release"), help="Experts folder for the corrector's RL env (--no-controller: skip)."
    ),
    out: Path | None = typer.Option(None, help="Write the figures as JSON here."),
    params: Path = PARAMS_OPT,
) -> None:
    """End-to-end PPO env steps/s against the env alone, the previous settings and SB3's default
    minibatch 64, and the same for the corrector's RL env (~1 min)."""
    from pipeline.bench import ppo_summary, run_ppo_bench
    from pipeline.config import check_phase, load_params

    p = load_params(params)
    check_phase(phase)
    if updates < 1:
        raise JumpError("--updates must be >= 1")
    if controller is not None and not controller.is_dir():
        raise JumpError(f"controller folder not found: {controller}")
    with console.status("benchmarking PPO") as status:
        res = run_ppo_bench(
            p,
            phase=phase,
            updates=updates,
            seed=seed,
            controller=str(controller) if controller else None,
            progress=lambda msg: status.update(f"benchmarking: {msg}"),
        )
    console.print(ppo_summary(res))
    if out:
        write_json(out, res)
        console.print(f"wrote {out}")
