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
from matplotlib.figure import Figure

from pipeline.config import TRANSITIONS, Params
from pipeline.errors import JumpError, read_json
from pipeline.evaluation.matrix import RECORDED, VARIANTS, load_trajectories, matrix_table

#: what the paper reports (Sec. 3.2-3.4; Table 2 results are qualitative there: Figs. 8-9)
PAPER = {
    "landing_vs_target_hard": (-0.92, -0.49),  # m, x / y, nominal, without the corrector
    "landing_vs_target_corrector": (-0.10, -0.29),  # m, with it
    "apex_m": 2.5,  # "close to the target height of 2.5 m", both, nominal
    "table2_hard": "falls (Fig. 9)",
    "table2_corrector": "stable (Fig. 9)",
    "fig10_joint": {"t31": "j3", "t12": "upper body, propulsion", "t23": "j5 (knee)"},
}
#: the report's trajectory conditions (the ones the evaluation records)
TRAJ_CONDITIONS = RECORDED
COLORS = {"hard": "tab:red", "teacher": "tab:gray", "bc": "tab:orange", "rl": "tab:blue"}
README_BEGIN = "<!-- results:begin (written by jump report; edit pipeline/reporting/report.py, not here) -->"
README_END = "<!-- results:end -->"
FIGURES = "figures"
#: the PNG plots under ``figures/`` (plus ``jump.mp4``)
FIGURE_NAMES = ("training_curves", "height", "trajectories_3d", "corrections", "cycles", "sweep", "filmstrip")


def _save(fig: Figure, path: Path) -> Path:
    """Write a figure as PNG atomically (a temp file beside it, then rename)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    fig.savefig(tmp, format="png", dpi=110, bbox_inches="tight", metadata={"Software": None})
    tmp.replace(path)
    return path


def _read_curve(path: Path) -> dict[str, np.ndarray]:
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise JumpError(f"{path}: empty training curve")
    return {k: np.array([float(r[k]) if r[k] != "" else np.nan for r in rows]) for k in rows[0]}


# ----------------------------------------------------------------------------------------- plots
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
        spread = np.array([_scatter(c) for c in cells.values()])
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


# ----------------------------------------------------------------------------------------- tables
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


def _md_table(header: list[str]) -> list[str]:
    """A markdown table's first two lines: the header and its separator."""
    return ["| " + " | ".join(header) + " |", "| --- " * len(header) + "|"]


def _f(x: float, fmt: str = ".3f") -> str:
    return "n/a" if x is None or (isinstance(x, float) and np.isnan(x)) else format(x, fmt)


def results_table(metrics: dict[str, Any]) -> str:
    """The README's results table: success per condition and the nominal jump, per variant."""
    lines = _md_table(
        ["variant", "nominal", "Table 2", "2× Table 2", "5 jumps, nominal", "nominal apex (m)",
         "nominal landing vs start x / y (m)"]
    )  # fmt: skip
    for v, c in metrics.items():
        cells = [
            c[k]["success_rate"] if k in c else None
            for k in ("disturbed", "disturbed_2x", "nominal_5_cycles")
        ]
        n = c["nominal"]
        lines.append(
            f"| {v} | {_f(n['success_rate'])} | {' | '.join(_f(x) for x in cells)} | "
            f"{_f(n['apex_m_mean'])} | "
            f"{_f(n['landing_vs_start_x_m_mean'], '+.3f')} / {_f(n['landing_vs_start_y_m_mean'], '+.3f')} |"
        )
    c0 = next(iter(metrics.values()))["nominal"]
    seeds = ", ".join(str(s) for s in c0["seeds"])
    lines.append("")
    lines.append(
        f"Success rates, mean over seeds {seeds} ({c0['episodes']} episodes per cell, the same starts for "
        "every variant); the paper's figures beside them, per-seed values and the plots are in the "
        "report (`reports/report.md`)."
    )
    return "\n".join(lines) + "\n"


def paper_table(metrics: dict[str, Any]) -> str:
    """Our cells beside what the paper reports."""
    vs = list(metrics)
    lines = _md_table(["", "paper, no corrector", "paper, corrector", *vs])

    def row(name: str, ph: str, pc: str, fn: Callable[[dict[str, Any]], str]) -> None:
        lines.append(f"| {name} | {ph} | {pc} | " + " | ".join(fn(metrics[v]) for v in vs) + " |")

    row("success, nominal", "jumps (Fig. 8)", "jumps (Fig. 8)", lambda m: _f(m["nominal"]["success_rate"]))
    row(
        "success, Table 2",
        PAPER["table2_hard"],
        PAPER["table2_corrector"],
        lambda m: _f(m["disturbed"]["success_rate"]),
    )
    row("apex, nominal (m)", "≈ 2.5", "≈ 2.5", lambda m: _f(m["nominal"]["apex_m_mean"]))
    ph, pc = PAPER["landing_vs_target_hard"], PAPER["landing_vs_target_corrector"]
    row(
        "landing vs target x / y, nominal (m)",
        f"{ph[0]:+.2f} / {ph[1]:+.2f}",
        f"{pc[0]:+.2f} / {pc[1]:+.2f}",
        lambda m: (
            f"{_f(m['nominal']['landing_vs_start_x_m_mean'], '+.3f')} / "
            f"{_f(m['nominal']['landing_vs_start_y_m_mean'], '+.3f')}"
        ),
    )
    for t in TRANSITIONS:
        row(
            f"largest mean correction {t}, Table 2",
            "-",
            PAPER["fig10_joint"][t],
            lambda m, t=t: (
                f"j{int(np.argmax(m['disturbed']['correction_abs_mean_per_joint'][t])) + 1} "
                f"({max(m['disturbed']['correction_abs_mean_per_joint'][t]):.3f})"
                if max(m["disturbed"]["correction_abs_mean_per_joint"][t]) > 0
                else "-"
            ),
        )
    return "\n".join(lines)


def posture_table(metrics: dict[str, Any]) -> str:
    lines = _md_table(
        ["variant", "condition", "roll-rate jump t31 / t12 / t23 (rad/s)", "pitch-rate jump t31 / t12 / t23",
         "action jump t31 / t12 / t23"]
    )  # fmt: skip
    for v, conds in metrics.items():
        for c in ("nominal", "disturbed"):
            r = conds[c]
            cols = [
                " / ".join(f"{r[k][t]:.2f}" for t in TRANSITIONS)
                for k in ("switch_roll_rate_jump_max", "switch_pitch_rate_jump_max", "switch_action_jump_max")
            ]
            lines.append(f"| {v} | {c} | " + " | ".join(cols) + " |")
    return "\n".join(lines)


def landing_table(metrics: dict[str, Any]) -> str:
    lines = _md_table(
        ["variant", "condition", "landed", "vs takeoff x / y (m)", "vs start (target) x / y (m)"]
    )
    for v, conds in metrics.items():
        for c in ("nominal", "disturbed"):
            r = conds[c]
            xy = [
                f"{_f(r[f'{p}_x_m_mean'], '+.3f')} ± {_f(r[f'{p}_x_m_std'])} / "
                f"{_f(r[f'{p}_y_m_mean'], '+.3f')} ± {_f(r[f'{p}_y_m_std'])}"
                for p in ("landing", "landing_vs_start")
            ]
            lines.append(f"| {v} | {c} | {r['landed']} of {r['episodes']} | {xy[0]} | {xy[1]} |")
    return "\n".join(lines)


def cycles_table(metrics: dict[str, Any], condition: str) -> str:
    lines = _md_table(["variant", "success", "completed after cycle 1, 2, ...", "apex per cycle (m)"])
    for v, conds in metrics.items():
        r = conds.get(condition)
        if r is None:
            continue
        surv = ", ".join(f"{x:.2f}" for x in r["survival_per_cycle"])
        apex = ", ".join(_f(x, ".2f") for x in r["apex_m_mean_per_cycle"])
        lines.append(f"| {v} | {r['success_rate']:.3f} | {surv} | {apex} |")
    return "\n".join(lines)


def experts_table(experts: dict[str, Any]) -> str:
    """Each expert's bar on every seed set of an eval-experts result (``reports/experts.json``, the
    release's ``eval.json``): one column per seed."""
    from pipeline.evaluation.release import BARS

    runs = {ph: r.get("per_seed", [r]) for ph, r in experts.items()}
    lines = _md_table(["expert", "bar", *(f"seed {r['seed']}" for r in runs["pushoff"])])

    def row(name: str, bar: str, ph: str, fn: Callable[[dict[str, Any]], str]) -> None:
        bar = bar.replace("|", "\\|")  # |roll| inside a markdown table cell
        lines.append(f"| {name} | {bar} | " + " | ".join(fn(r) for r in runs[ph]) + " |")

    def pushoff(r: dict[str, Any]) -> str:
        apex = f"apex {r['apex_m_mean']:.3f} m, {r['apex_within_5pct_rate']:.2f} within 5 %"
        return f"{r['success_rate']:.2f}; {apex}"

    row("push-off, from crouches", BARS["pushoff"], "pushoff", pushoff)
    if all("chain" in r for r in runs["pushoff"]):
        row(
            "push-off, from the 3 → 1 hand-overs",
            "(where the later jumps start)",
            "pushoff",
            lambda r: pushoff(r["chain"]),
        )
    row("flight", BARS["flight"], "flight", lambda r: f"{r['success_rate']:.2f}")
    row("landing", BARS["landing"], "landing", lambda r: f"{r.get('chain', r)['success_rate']:.2f}")
    return "\n".join(lines)


def _scatter(c: dict[str, Any]) -> float:
    """Landing scatter against the start: the std of x and y combined, m."""
    return float(np.hypot(c["landing_vs_start_x_m_std"], c["landing_vs_start_y_m_std"]))


def sweep_table(sweep: dict[str, dict[str, dict[str, Any]]]) -> str:
    scales = list(next(iter(sweep.values())))
    lines = _md_table(["variant", *(f"{s}× Table 2" for s in scales)])
    for v, cells in sweep.items():
        lines.append(
            f"| {v} | "
            + " | ".join(f"{c['success_rate']:.3f} ({_scatter(c):.2f} m)" for c in cells.values())
            + " |"
        )
    return "\n".join(lines)


# ----------------------------------------------------------------------------------------- report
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
    render: bool = True,
    progress: Callable[[str], None] = lambda s: None,
) -> Path:
    """Write ``out/report.md``, ``out/results.md`` and ``out/figures/*``; returns the report's path.
    ``trajectories_path``: the evaluation's records (:func:`pipeline.evaluation.matrix.save_trajectories`)
    the plots and the video show. ``experts_path``: the experts' figures on their seed sets
    (``reports/experts.json``), if any."""
    metrics = _null_to_nan(read_json(metrics_path, "evaluation matrix"))
    missing = [k for k in ("hard",) if k not in metrics]
    if missing or any("nominal" not in c or "disturbed" not in c for c in metrics.values()):
        raise JumpError(f"{metrics_path}: not an evaluation matrix (expected hard, ... x nominal, disturbed)")
    sweep = read_json(sweep_path, "sweep") if sweep_path is not None and sweep_path.exists() else None
    sweep = _null_to_nan(sweep) if sweep is not None else None  # (None itself would read as NaN)
    has_experts = experts_path is not None and experts_path.exists()
    experts = _null_to_nan(read_json(experts_path, "expert evaluation")) if has_experts else None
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

    results = results_table(metrics)
    c0 = metrics["hard"]["nominal"]
    md = [
        "# One-legged jump: evaluation report",
        "",
        f"Built by `jump report` from the experts in `{controller}`, the correctors in "
        f"`{', '.join(str(p) for p in correctors.values()) or '-'}` and the matrix `{metrics_path}`. "
        f"Matrix cells: {c0['episodes']} episodes each, seeds {', '.join(map(str, c0['seeds']))}, the same "
        "starts for every variant. Definitions of every figure: `pipeline/evaluation/matrix.py`.",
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


def update_readme(readme: Path, results: str) -> bool:
    """Replace the README's block between :data:`README_BEGIN` and :data:`README_END` with
    ``results``; returns whether the file changed."""
    text = readme.read_text()
    if README_BEGIN not in text or README_END not in text:
        raise JumpError(f"{readme}: no results block ({README_BEGIN} ... {README_END})")
    head, rest = text.split(README_BEGIN, 1)
    _, tail = rest.split(README_END, 1)
    new = f"{head}{README_BEGIN}\n{results}{README_END}{tail}"
    if new != text:
        readme.write_text(new)
    return new != text


def readme_results(readme: Path) -> str:
    """The README's current results block (between the markers)."""
    text = readme.read_text()
    return text.split(README_BEGIN, 1)[1].split(README_END, 1)[0].removeprefix("\n")
