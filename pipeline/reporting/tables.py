"""The report's markdown tables: the results block, the paper side by side, posture, landing,
cycles, the experts' bars and the sweep. Pure functions of the evaluation's JSON."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from pipeline.config import PHASES, TRANSITIONS

#: what the paper reports (Sec. 3.2-3.4; Table 2 results are qualitative there: Figs. 8-9)
PAPER = {
    "landing_vs_target_hard": (-0.92, -0.49),  # m, x / y, nominal, without the corrector
    "landing_vs_target_corrector": (-0.10, -0.29),  # m, with it
    "apex_m": 2.5,  # "close to the target height of 2.5 m", both, nominal
    "table2_hard": "falls (Fig. 9)",
    "table2_corrector": "stable (Fig. 9)",
    "fig10_joint": {"t31": "j3", "t12": "upper body, propulsion", "t23": "j5 (knee)"},
}


#: the matrix's conditions the results and the ablation show, and their column heads
CONDITION_HEADS = {
    "nominal": "nominal",
    "disturbed": "Table 2",
    "disturbed_2x": "2× Table 2",
    "nominal_5_cycles": "5 jumps, nominal",
}


def _md_table(header: list[str]) -> list[str]:
    """A markdown table's first two lines: the header and its separator."""
    return ["| " + " | ".join(header) + " |", "| --- " * len(header) + "|"]


def _f(x: float, fmt: str = ".3f") -> str:
    return "n/a" if x is None or (isinstance(x, float) and np.isnan(x)) else format(x, fmt)


def results_table(metrics: dict[str, Any]) -> str:
    """The README's results table: success per condition and the nominal jump, per variant."""
    lines = _md_table(
        ["variant", *CONDITION_HEADS.values(), "nominal apex (m)", "nominal landing vs start x / y (m)"]
    )
    for v, c in metrics.items():
        cells = [c[k]["success_rate"] if k in c else None for k in list(CONDITION_HEADS)[1:]]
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


def _per_cycle(r: dict[str, Any], key: str, fmt: str) -> str:
    """A per-cycle list of a cell as "a, b, ..." ("n/a" for a cell evaluated before it existed)."""
    return ", ".join(_f(x, fmt) for x in r[key]) if key in r else "n/a"


def cycles_table(metrics: dict[str, Any], condition: str) -> str:
    """Per variant, through the cycles: survival, apex, the takeoff's angular momentum, the
    touchdown's CoM-foot offset and the knee the landing hands over with (the next push-off's crouch)."""
    lines = _md_table(
        [
            "variant",
            "success",
            "completed after cycle 1, 2, ...",
            "apex per cycle (m)",
            "takeoff \\|L_xy\\| (kg m²/s)",
            "touchdown \\|CoM − foot\\| (m)",
            "hand-over knee q5 (rad)",
        ]
    )
    for v, conds in metrics.items():
        r = conds.get(condition)
        if r is None:
            continue
        surv = ", ".join(f"{x:.2f}" for x in r["survival_per_cycle"])
        cells = [
            _per_cycle(r, "apex_m_mean_per_cycle", ".2f"),
            _per_cycle(r, "takeoff_angmom_xy_mean_per_cycle", ".2f"),
            _per_cycle(r, "touchdown_com_foot_m_mean_per_cycle", ".3f"),
            _per_cycle(r, "handover_knee_rad_mean_per_cycle", ".2f"),
        ]
        lines.append(f"| {v} | {r['success_rate']:.3f} | {surv} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def failures_table(metrics: dict[str, Any]) -> str:
    """Where the episodes that failed ended, per variant and condition: the share of all episodes
    that fell in each phase (any cycle) or ran out of time."""
    head = ["variant", "condition", "success", "fell in push-off", "flight", "landing", "timed out"]
    lines = _md_table(head)
    for v, conds in metrics.items():
        for c, r in conds.items():
            f = r.get("failure_share")
            if f is None:
                continue
            shares = " | ".join(f"{f[k]:.3f}" for k in (*PHASES, "timeout"))
            lines.append(f"| {v} | {c} | {r['success_rate']:.3f} | {shares} |")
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
    row("flight", BARS["flight"], "flight", chained)
    row("landing", BARS["landing"], "landing", chained)
    return "\n".join(lines)


def chained(r: dict[str, Any]) -> str:
    """An expert's success from the chain's hand-overs (its bar), and from its training starts."""
    if "chain" not in r:
        return f"{r['success_rate']:.2f}"
    return f"{r['chain']['success_rate']:.2f} (training starts {r['success_rate']:.2f})"


def landing_scatter(c: dict[str, Any]) -> float:
    """Landing scatter against the start: the std of x and y combined, m."""
    return float(np.hypot(c["landing_vs_start_x_m_std"], c["landing_vs_start_y_m_std"]))


def sweep_table(sweep: dict[str, dict[str, dict[str, Any]]]) -> str:
    scales = list(next(iter(sweep.values())))
    lines = _md_table(["variant", *(f"{s}× Table 2" for s in scales)])
    for v, cells in sweep.items():
        lines.append(
            f"| {v} | "
            + " | ".join(f"{c['success_rate']:.3f} ({landing_scatter(c):.2f} m)" for c in cells.values())
            + " |"
        )
    return "\n".join(lines)


def ablation_table(chains: dict[str, dict[str, dict[str, Any]]]) -> str:
    """Chains side by side (issue 20, deliverable 6): ``{chain label: matrix}``, each matrix as
    :func:`pipeline.evaluation.matrix.evaluate_matrix` writes it; one row per chain x variant, each
    cell the mean success (per seed)."""

    def cell(r: dict[str, Any] | None) -> str:
        if r is None:
            return "n/a"
        per = " / ".join(f"{x:.2f}" for x in r["success_rate_per_seed"])
        return f"**{_f(r['success_rate'])}** ({per})"

    lines = _md_table(["chain", "variant", *CONDITION_HEADS.values()])
    for label, matrix in chains.items():
        for v, conds in matrix.items():
            cells = " | ".join(cell(conds.get(c)) for c in CONDITION_HEADS)
            lines.append(f"| {label} | {v} | {cells} |")
    return "\n".join(lines)
