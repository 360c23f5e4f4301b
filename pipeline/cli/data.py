"""``jump harvest`` and ``jump data info|show|verify``: the transition datasets."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.table import Table

from pipeline.cli import PARAMS_OPT, app, console, user_errors
from pipeline.errors import JumpError

data_app = typer.Typer(help="Browse the harvested transition datasets.", no_args_is_help=True)
app.add_typer(data_app, name="data")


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
    from pipeline.data.harvest import harvest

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
    """Verify a dataset (as data verify), then print its counts, harvest summary and per-feature stats."""
    from pipeline.data.datasets import dataset_info, verify_dataset

    verify_dataset(path)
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
    # one row per feature, its full name on the left; the stats of its first 6 components one a line
    tab = Table(title="features: mean / std / min / max of the first 6 components, one a line")
    tab.add_column("feature", no_wrap=True, overflow="fold")
    for c in ("mean", "std", "min", "max"):
        tab.add_column(c, justify="right")
    for k, st in info["features"].items():
        cells = [
            "\n".join(f"{v:.3g}" for v in list(st.get(s, []))[:6]) for s in ("mean", "std", "min", "max")
        ]
        tab.add_row(k, *cells)
    console.print(tab)


@data_app.command("verify")
@user_errors
def data_verify(path: Path = typer.Argument(..., help="A dataset root, e.g. data/transitions/t23.")) -> None:
    """Check a dataset's files: parquet readable, row counts match meta/, columns match the features,
    stats finite."""
    from pipeline.data.datasets import verify_dataset

    res = verify_dataset(path)
    console.print(f"OK {path}: {res['episodes']} episodes, {res['frames']} frames", highlight=False)


@data_app.command("show")
@user_errors
def data_show(
    path: Path = typer.Argument(..., help="A dataset root."),
    episode: int = typer.Option(0, "--episode", help="Episode (window) index."),
    plot: Path | None = typer.Option(None, help="Also save a PNG plot of the window here."),
) -> None:
    """Print one window frame by frame (and optionally plot it)."""
    import numpy as np

    from pipeline.data import keys as K
    from pipeline.data.datasets import read_table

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
