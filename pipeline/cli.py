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
data_app = typer.Typer(help="Browse the harvested transition datasets.", no_args_is_help=True)
bench_app = typer.Typer(help="Throughput benchmarks (ratios measured in one run).", no_args_is_help=True)
app.add_typer(env_app, name="env")
app.add_typer(bench_app, name="bench")
app.add_typer(data_app, name="data")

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


@bench_app.command("ppo")
@user_errors
def bench_ppo(
    phase: str = typer.Option("pushoff", help="Phase trained."),
    updates: int = typer.Option(4, help="PPO updates timed (100 envs x n_steps each)."),
    seed: int = typer.Option(0, help="Seed."),
    out: Path | None = typer.Option(None, help="Write the figures as JSON here."),
    params: Path = PARAMS_OPT,
) -> None:
    """End-to-end PPO env steps/s with the project's settings vs SB3's default minibatch 64."""
    from pipeline.bench import run_ppo_bench
    from pipeline.config import check_phase, load_params

    p = load_params(params)
    check_phase(phase)
    if updates < 1:
        raise JumpError("--updates must be >= 1")
    with console.status("benchmarking PPO"):
        res = run_ppo_bench(p, phase=phase, updates=updates, seed=seed)
    console.print(
        f"PPO {res['ppo_env_steps_per_s']:,.0f} env steps/s (updates {res['ppo_update_time_share']:.0%} of "
        f"wall) vs SB3 default minibatch {res['sb3_default_minibatch_env_steps_per_s']:,.0f} "
        f"(updates {res['sb3_default_minibatch_update_time_share']:.0%}): "
        f"{res['ratio_vs_sb3_default_minibatch']:.1f}x"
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
    from pipeline.experts import train_expert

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
    src: Path = typer.Option(Path("models/experts"), help="Trained experts (one folder per phase)."),
    dst: Path = typer.Option(Path("models/release"), help="Release folder (tracked in git)."),
    episodes: int = typer.Option(100, help="Evaluation episodes per phase."),
    seed: int = typer.Option(0, help="Evaluation seed."),
    params: Path = PARAMS_OPT,
) -> None:
    """Copy the trained experts into the release folder with a model card and eval figures."""
    from pipeline.config import load_params
    from pipeline.eval_expert import summary
    from pipeline.release import release_experts

    res = release_experts(src, dst, load_params(params), episodes=episodes, seed=seed)
    for r in res.values():
        console.print(summary(r))
    console.print(f"wrote {dst}/MODEL_CARD.md")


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

    from pipeline.composed import ComposedController
    from pipeline.config import load_params
    from pipeline.harvest import load_experts

    p = load_params(params)
    if envs <= 0 or seconds <= 0:
        raise JumpError("--envs and --seconds must be > 0")
    ctl = ComposedController(load_experts(controller), p, num_envs=envs, seed=seed, disturb=disturb)
    keys = (
        "state",
        "phase",
        "a_select",
        "a_final",
        "a_trans",
        "active",
        "win_open",
        "top",
        "foot",
        "fall",
    )
    rec: dict[str, list] = {k: [] for k in keys}
    switches = []
    for t in range(int(round(seconds / p.env.control_dt))):
        r = ctl.step()
        for k in keys:
            rec[k].append(getattr(r, k))
        for i in np.flatnonzero(r.switched >= 0):
            switches.append((t, int(i), int(r.switched[i])))
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp.npz")
    np.savez_compressed(
        tmp,
        dt=p.env.control_dt,
        switches=np.array(switches).reshape(-1, 3),
        **{k: np.stack(v) for k, v in rec.items()},
    )
    tmp.replace(out)
    console.print(f"{len(switches)} switches, {int(np.stack(rec['fall']).any(0).sum())} falls -> {out}")


@app.command("harvest")
@user_errors
def harvest_cmd(
    controller: Path = typer.Option(Path("models/release"), help="Folder with pushoff/, flight/, landing/."),
    out: Path = typer.Option(Path("data/transitions"), help="Root of the three datasets."),
    windows: int = typer.Option(100, help="Windows (episodes) per transition."),
    envs: int = typer.Option(0, help="Envs (0: params env.num_envs)."),
    seed: int | None = typer.Option(None, help="Seed (default: params seed)."),
    replace: bool = typer.Option(False, "--replace", help="Overwrite existing datasets."),
    params: Path = PARAMS_OPT,
) -> None:
    """Harvest transition windows into one LeRobot dataset per transition (t31, t12, t23)."""
    from rich.progress import Progress

    from pipeline.config import load_params
    from pipeline.harvest import harvest

    p = load_params(params)
    if windows <= 0 or envs < 0:
        raise JumpError("--windows must be > 0 and --envs >= 0")
    with Progress(console=console) as bar:
        tasks: dict[str, int] = {}

        def progress(stage: str, counts: dict[str, int]) -> None:
            for t, c in counts.items():
                key = f"{stage.split()[0]} {t}"
                if key not in tasks:
                    tasks[key] = bar.add_task(key, total=windows)
                bar.update(tasks[key], completed=c)

        rep = harvest(
            controller,
            out,
            p,
            windows=windows,
            num_envs=envs or p.env.num_envs,
            seed=p.seed if seed is None else seed,
            replace=replace,
            progress=progress,
        )
    for t in rep["windows"]:
        console.print(
            f"{t}: {rep['windows'][t]} windows, {rep['frames'][t]} frames, "
            f"{rep['replaced_windows'][t]} replaced -> {out / t}"
        )
    console.print(
        f"collect {rep['collect_s']:.1f} s ({rep['sim_seconds']:.1f} s simulated, {rep['falls']} falls), "
        f"LeRobot write {rep['write_s']:.1f} s"
    )


@data_app.command("info")
@user_errors
def data_info(path: Path = typer.Argument(..., help="A dataset root, e.g. data/transitions/t23.")) -> None:
    """Print a dataset's counts, harvest summary and per-feature stats."""
    from pipeline.datasets import dataset_info

    info = dataset_info(path)
    console.print(
        f"[bold]{info['repo_id']}[/] ({info['codebase_version']}, {info['fps']} fps): "
        f"{info['total_episodes']} episodes, {info['total_frames']} frames"
    )
    h = info["harvest"]
    if h:
        t = h.get("transition")
        console.print(
            f"harvest: seed {h['seed']}, {h['num_envs']} envs, "
            f"replaced windows {h['replaced_windows'].get(t)}, experts {h['experts']}"
        )
    tab = Table(title="features (mean / std / min / max, first 6 components)")
    for c in ("feature", "mean", "std", "min", "max"):
        tab.add_column(c)
    for k, st in info["features"].items():
        cells = [" ".join(f"{v:.3g}" for v in list(st.get(s, []))[:6]) for s in ("mean", "std", "min", "max")]
        tab.add_row(k, *cells)
    console.print(tab)


@data_app.command("show")
@user_errors
def data_show(
    path: Path = typer.Argument(..., help="A dataset root."),
    episode: int = typer.Option(0, "--episode", help="Episode (window) index."),
    plot: Path | None = typer.Option(None, help="Also save a PNG plot of the window here."),
) -> None:
    """Print one window frame by frame (and optionally plot it)."""
    import numpy as np

    from pipeline import keys as K
    from pipeline.datasets import read_table

    table = read_table(path).to_pydict()
    idx = [i for i, e in enumerate(table["episode_index"]) if e == episode]
    if not idx:
        raise JumpError(f"episode {episode} not in {path}")
    tab = Table(title=f"{path.name} episode {episode} ({len(idx)} frames)")
    for c in ("t (s)", "h", "vz", "a_select", "a_diff", "teacher", "reward"):
        tab.add_column(c)
    fmt = lambda v: " ".join(f"{x:+.2f}" for x in v)  # noqa: E731
    scalar = lambda v: v[0] if isinstance(v, list) else v  # noqa: E731  (shape-(1,) features)
    for i in idx:
        s = table[K.STATE][i]
        tab.add_row(
            f"{scalar(table[K.TIME_SINCE_SWITCH][i]):.2f}",
            f"{s[0]:.3f}",
            f"{s[3]:+.2f}",
            fmt(table[K.A_SELECT][i]),
            fmt(table[K.A_DIFF][i]),
            fmt(table[K.TEACHER][i]),
            f"{scalar(table[K.REWARD][i]):.3f}",
        )
    console.print(tab)
    if plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        t = np.array([scalar(table[K.TIME_SINCE_SWITCH][i]) for i in idx])
        fig, ax = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
        ax[0].plot(t, [table[K.STATE][i][0] for i in idx])
        ax[0].set_ylabel("top height (m)")
        ax[1].plot(t, np.array([table[K.A_DIFF][i] for i in idx]))
        ax[1].set_ylabel("a_diff")
        ax[2].plot(t, np.array([table[K.TEACHER][i] for i in idx]))
        ax[2].set_ylabel("teacher correction")
        ax[2].set_xlabel("time since switch (s)")
        fig.tight_layout()
        plot.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(plot, dpi=100)
        console.print(f"wrote {plot}")


@app.command("evaluate")
@user_errors
def evaluate_cmd(
    controller: Path = typer.Option(Path("models/release"), help="Folder with pushoff/, flight/, landing/."),
    variant: str = typer.Option("hard", help="Controller variant: hard (no corrector)."),
    disturb: str = typer.Option("none", help="none or table2 (the paper's initial-state errors)."),
    episodes: int = typer.Option(100, help="Envs, one jump cycle each."),
    seed: int = typer.Option(0, help="Seed of the start states (same for every variant)."),
    out: Path | None = typer.Option(None, help="Write the JSON cell here."),
    params: Path = PARAMS_OPT,
) -> None:
    """Run the composed controller through a full jump cycle 1 -> 2 -> 3 -> 1 and report."""
    from pipeline.config import load_params
    from pipeline.evaluate import evaluate

    if episodes <= 0:
        raise JumpError(f"--episodes must be > 0, got {episodes}")
    res = evaluate(
        controller, load_params(params), variant=variant, disturb=disturb, episodes=episodes, seed=seed
    )
    console.print_json(json.dumps(res))
    if out:
        write_json(out, res)


def main() -> None:  # pragma: no cover
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
