"""The report's PNG plots (paper Figs. 6-10, the cycles and the sweep), each written atomically."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from pipeline.config import TRANSITIONS
from pipeline.evaluation.matrix import RECORDED, VARIANTS
from pipeline.reporting.tables import PAPER, landing_scatter

#: the trajectory conditions the plots show (the ones the evaluation records)
TRAJ_CONDITIONS = RECORDED
COLORS = {"hard": "tab:red", "teacher": "tab:gray", "bc": "tab:orange", "rl": "tab:blue"}


def _save(fig: Figure, path: Path) -> Path:
    """Write a figure as PNG atomically (a temp file beside it, then rename)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    fig.savefig(tmp, format="png", dpi=110, bbox_inches="tight", metadata={"Software": None})
    tmp.replace(path)
    return path


def plot_training_curves(curves: dict[str, dict[str, np.ndarray]], path: Path) -> Path:
    """Fig. 6: each PPO model's mean step reward / its maximum against the share of its training
    (experts and the RL corrector), and the BC corrector's validation loss / its first value."""
    fig = Figure(figsize=(10, 3.6))
    ax, bx = fig.subplots(1, 2)
    for name, c in curves.items():
        if "reward_mean" in c:
            r = c["reward_mean"]
            ax.plot(c["timesteps"] / c["timesteps"][-1], r / np.nanmax(r), label=name, lw=1.2)
        elif "val_loss" in c:
            bx.plot(c["epoch"], c["val_loss"] / c["val_loss"][0], "o-", label=f"{name} (all)")
    ax.set(xlabel="share of training", ylabel="mean step reward / max", title="PPO (normalised to 1)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    bx.set(xlabel="epoch", ylabel="validation loss / first", title="behaviour cloning")
    bx.legend(fontsize=8)
    bx.grid(alpha=0.3)
    return _save(fig, path)


def plot_height(trajs: dict[tuple[str, str], dict[str, Any]], dt: float, path: Path) -> Path:
    """Figs. 8-9: the top's height over time, one thin line per env until it finished (o: completed
    the cycle) or fell (x), a panel per variant (columns) and condition (rows)."""
    variants = sorted({v for v, _ in trajs}, key=VARIANTS.index)
    conds = [c for c in TRAJ_CONDITIONS if any((v, c) in trajs for v in variants)]
    fig = Figure(figsize=(3.2 * len(variants), 2.8 * len(conds)))
    axes = np.atleast_2d(fig.subplots(len(conds), len(variants), sharex=True, sharey=True, squeeze=False))
    for i, c in enumerate(conds):
        for j, v in enumerate(variants):
            ax = axes[i, j]
            r = trajs.get((v, c))
            if r is None:
                ax.set_visible(False)
                continue
            h, live, ok = r["trajectory"]["h"], r["trajectory"]["live"], r["success"]
            t = np.arange(len(h)) * dt
            for e in range(h.shape[1]):
                last = int(np.flatnonzero(live[:, e])[-1]) if live[:, e].any() else 0
                ax.plot(t[: last + 1], h[: last + 1, e], color=COLORS[v], lw=0.6, alpha=0.6)
                ax.plot(t[last], h[last, e], "o" if ok[e] else "x", color="k" if ok[e] else "r", ms=3)
            ax.axhline(2.5, color="k", ls=":", lw=0.8)
            ax.set_title(f"{v}, {c}: {ok.mean():.0%} complete", fontsize=9)
            if j == 0:
                ax.set_ylabel("top height (m)")
            if i == len(conds) - 1:
                ax.set_xlabel("time (s)")
    return _save(fig, path)


def plot_trajectories_3d(trajs: dict[tuple[str, str], dict[str, Any]], path: Path) -> Path:
    """Fig. 7: the top's 3-D path of each env, the foot's landing points (dots on the floor) and its
    start points (the target, black +), for hard switching and the corrector variants."""
    keys = [k for k in trajs if k[0] in ("hard", "rl", "bc")]
    keys.sort(key=lambda k: (list(TRAJ_CONDITIONS).index(k[1]), VARIANTS.index(k[0])))
    ncol = max(1, len({k[0] for k in keys}))
    nrow = max(1, len({k[1] for k in keys}))
    fig = Figure(figsize=(4.2 * ncol, 3.8 * nrow))
    xy = [np.abs(trajs[k]["trajectory"]["top"][..., :2][trajs[k]["trajectory"]["live"]]) for k in keys]
    lim = 1.1 * max([0.5] + [float(np.nanmax(a)) for a in xy if a.size])  # one scale for every panel
    for n, (v, c) in enumerate(keys):
        r = trajs[(v, c)]
        ax = fig.add_subplot(nrow, ncol, n + 1, projection="3d")
        top, live = r["trajectory"]["top"], r["trajectory"]["live"]
        for e in range(top.shape[1]):
            m = live[:, e]
            ax.plot(top[m, e, 0], top[m, e, 1], top[m, e, 2], color=COLORS[v], lw=0.5, alpha=0.6)
        p = r["points"]
        ax.scatter(p["land_xy"][:, 0], p["land_xy"][:, 1], 0, color="k", s=6, label="landing")
        ax.scatter(p["start_xy"][:, 0], p["start_xy"][:, 1], 0, color="g", marker="+", s=20, label="start")
        ax.set(
            xlabel="x (m)",
            ylabel="y (m)",
            zlabel="top z (m)",
            xlim=(-lim, lim),
            ylim=(-lim, lim),
            zlim=(0, 2.7),
        )
        ax.set_title(f"{v}, {c}", fontsize=9)
        if n == 0:
            ax.legend(fontsize=7, loc="upper left")
    return _save(fig, path)


def plot_corrections(metrics: dict[str, Any], condition: str, path: Path) -> Path:
    """Fig. 10: mean |a_trans| per joint inside each transition's window, per corrector variant."""
    variants = [v for v in ("teacher", "bc", "rl") if v in metrics and condition in metrics[v]]
    fig = Figure(figsize=(11, 3.2))
    axes = fig.subplots(1, 3, sharey=True)
    w = 0.8 / max(len(variants), 1)
    for ax, t in zip(axes, TRANSITIONS, strict=True):
        for k, v in enumerate(variants):
            y = metrics[v][condition]["correction_abs_mean_per_joint"][t]
            ax.bar(np.arange(6) + (k - (len(variants) - 1) / 2) * w, y, w, label=v, color=COLORS[v])
        ax.set_xticks(range(6), [f"j{i}" for i in range(1, 7)])
        ax.set_title(f"{t} (paper: {PAPER['fig10_joint'][t]})", fontsize=9)
        ax.grid(alpha=0.3, axis="y")
    axes[0].set_ylabel(f"mean |a_trans| ({condition})")
    axes[0].legend(fontsize=8)
    return _save(fig, path)


def plot_cycles(metrics: dict[str, Any], condition: str, path: Path) -> Path:
    """Repeated jumps: the share still up after each cycle and each cycle's apex."""
    fig = Figure(figsize=(10, 3.4))
    ax, bx = fig.subplots(1, 2)
    for v, conds in metrics.items():
        c = conds.get(condition)
        if c is None:
            continue
        k = np.arange(1, len(c["survival_per_cycle"]) + 1)
        ax.plot(k, c["survival_per_cycle"], "o-", color=COLORS.get(v), label=v)
        bx.errorbar(k, c["apex_m_mean_per_cycle"], c["apex_m_std_per_cycle"], fmt="o-", color=COLORS.get(v))
    ax.set(xlabel="jump cycle", ylabel="completed (share of envs)", ylim=(0, 1.05), title=condition)
    ax.legend(fontsize=8)
    bx.axhspan(2.375, 2.625, color="g", alpha=0.1, label="2.5 m +- 5 %")
    bx.set(xlabel="jump cycle", ylabel="apex of the top (m)", title="apex per cycle (envs that took off)")
    bx.legend(fontsize=8)
    for a in (ax, bx):
        a.grid(alpha=0.3)
    return _save(fig, path)


def plot_sweep(sweep: dict[str, dict[str, dict[str, Any]]], path: Path) -> Path:
    """Success rate and landing scatter against the Table 2 factor, per variant."""
    fig = Figure(figsize=(10, 3.4))
    ax, bx = fig.subplots(1, 2)
    for v, cells in sweep.items():
        k = np.array([float(s) for s in cells])
        ok = np.array([c["success_rate"] for c in cells.values()])
        spread = np.array([landing_scatter(c) for c in cells.values()])
        ax.plot(k, ok, "o-", color=COLORS.get(v), label=v)
        bx.plot(k, spread, "o-", color=COLORS.get(v), label=v)
    ax.set(xlabel="disturbance (x Table 2)", ylabel="success rate", ylim=(0, 1.05), title="one jump cycle")
    bx.set(
        xlabel="disturbance (x Table 2)", ylabel="landing scatter vs start (m)", title="std of x, y, combined"
    )
    for a in (ax, bx):
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    return _save(fig, path)
