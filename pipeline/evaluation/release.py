"""Copy trained experts into ``models/release/`` (tracked in git) with a model card and their
evaluation figures, so later stages and users can run without training first; and put the released
nominal experts back where their DVC stages write them (:func:`restore_nominal`)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml

from pipeline.config import PHASES, Params
from pipeline.errors import JumpError
from pipeline.experts.evaluate import APEX_TOLERANCE, SUCCESS_BAR, evaluate_expert_seeds
from pipeline.experts.train import HANDOVER_BASE
from pipeline.io.artifacts import TIMING_FILE, read_wall_s

FILES = ("model.zip", "vecnormalize.pkl", "meta.json", "curve.csv", "start_bank.npz", "timing.json")
BARS = {
    "pushoff": "takeoff upright (<10 deg) in >= 95 %, ballistic apex of the top within +-5 % of 2.5 m",
    "flight": ">= 95 % keep |roll|, |pitch| < 5 deg and touch down foot first, from the chain's takeoffs",
    "landing": (
        ">= 95 % settle (no fall, |v| < 0.3 m/s, tilt < 10 deg) at the end of the 1 s window, from the"
        " chain's touchdowns"
    ),
}
KEYS = {
    "pushoff": ("success_rate", "takeoff_rate", "apex_m_mean", "apex_m_std", "apex_within_5pct_rate"),
    "flight": (
        "success_rate",
        "max_abs_roll_deg",
        "max_abs_pitch_deg",
        "touchdown_rate",
        "fall_rate",
        "start_angmom_xy_mean",
        "touchdown_com_foot_m_mean",
        "touchdown_com_foot_m_p90",
    ),
    "landing": (
        "success_rate",
        "settled_rate",
        "fall_rate",
        "hop_rate",
        "unsettled_rate",
        "final_speed_mean",
        "start_com_foot_m_p90",
        "settled_rate_near_start",
        "settled_rate_far_start",
    ),
}


def read_leg_wall_s(d: Path, from_timesteps: int) -> float:
    """Wall time of an expert's last leg, the steps after ``from_timesteps`` (a fine-tune's
    ``finetune_from_timesteps``), from ``timing.json``'s per-update rows ``[update, timesteps,
    wall_s, steps_per_s]``: a fine-tune's ``wall_s`` goes on from its source's wall, when the
    source recorded one. The whole ``wall_s`` when there is no leg or no rows for it."""
    wall = read_wall_s(d)
    f = Path(d) / TIMING_FILE
    if from_timesteps <= 0 or not f.exists():
        return wall
    rows = [u for u in json.loads(f.read_text()).get("updates", []) if u[1] > from_timesteps]
    if not rows:
        return wall
    _, steps, at, sps = rows[0]
    start = at - (steps - from_timesteps) / max(sps, 1e-9)  # the wall when the leg began
    return max(wall - start, 0.0)


def meets_bar(phase: str, r: dict[str, Any], params: Params) -> bool:
    """The experts issue's bar for ``phase`` on an eval-expert result (landing: on its ``chain``
    figures, the touchdowns the composed chain hands over; flight: the push-off's takeoffs without
    the flight's own start noise; each when the result has them)."""
    if phase == "pushoff":
        target = params.phase("pushoff").targets.top_height
        ok = r["success_rate"] >= SUCCESS_BAR
        return ok and abs(r["apex_m_mean"] - target) <= APEX_TOLERANCE * target
    return r.get("chain", r)["success_rate"] >= SUCCESS_BAR


#: released beside the three experts when trained: the crouch-only push-off the flight starts from
#: (its bank's provenance; the chain's push-off is ``pushoff``, its repeat leg)
EXTRA = ("pushoff_crouch",)


def release_experts(
    src: Path,
    dst: Path,
    params: Params,
    *,
    episodes: int = 100,
    seeds: Sequence[int] = (0,),
    extra_src: Path | None = None,
) -> dict[str, Any]:
    """Copy ``src/<phase>`` (and ``extra_src/pushoff_crouch``, default ``src``, when there) into
    ``dst``, judge each expert on every seed of ``seeds`` (:func:`evaluate_expert_seeds`) and write
    ``eval.json`` and the card."""
    for phase in PHASES:
        if not (src / phase / "model.zip").exists():
            raise JumpError(f"no trained expert at {src / phase}")
    dst.mkdir(parents=True, exist_ok=True)
    results: dict[str, Any] = {}
    # the push-off's robust leg, where a hand-over leg went on from it (robust.handover_timesteps_*):
    # the flight's bank is its takeoffs, and the push-off's bank the hand-overs of it, the flight and
    # the landing, so the release keeps it for their provenance
    leg = f"pushoff/{HANDOVER_BASE}"
    for name in (*PHASES, *EXTRA, leg):
        home = Path(extra_src or src) if name in EXTRA else src
        if not (home / name / "model.zip").exists():
            if name == leg and (dst / name).is_dir():
                shutil.rmtree(dst / name)  # the previous release's leg; this push-off has none
            continue
        (dst / name).mkdir(exist_ok=True)
        for f in FILES:
            if (home / name / f).exists():
                shutil.copy(home / name / f, dst / name / f)
            elif (dst / name / f).exists():
                (dst / name / f).unlink()  # the previous release's (e.g. a bank this expert has not)
    for phase in PHASES:
        results[phase] = evaluate_expert_seeds(phase, dst / phase, params, episodes=episodes, seeds=seeds)
    (dst / "eval.json").write_text(json.dumps(results, indent=2) + "\n")
    lines = [
        "# Released phase experts",
        "",
        "SB3 PPO experts of the full profile, one folder per phase (`model.zip`, `vecnormalize.pkl`",
        "with the observation statistics, `meta.json`, the training `curve.csv`; flight and landing",
        "also `start_bank.npz`, the hand-over states they start from, `pipeline/envs/bank.py`).",
        "Load one with `pipeline.experts.policy.load_expert('models/release/<phase>')`; judge it with",
        "`jump eval-expert <phase> --model models/release/<phase> --episodes 100 --seed 1000`.",
        "`pushoff_crouch/` is the nominal push-off trained from crouches alone; the nominal repeat leg",
        "went on from it, also from the 3 -> 1 hand-overs. With `robust.scale_max` > 0 (`meta.json`:",
        "`robust_from`) each expert then went on in chain order (`jump train-robust`): the push-off from",
        "crouches with Table 2 errors x U(0, scale_max), the flight from its takeoffs (`start_bank.npz`),",
        "the landing from those flights' touchdowns. With a hand-over leg (`robust.handover_timesteps_*`)",
        "the push-off went on once more, also from the chain's own 3 -> 1 hand-overs (its `start_bank.npz`);",
        "`pushoff/robust/` is the leg before it, whose takeoffs the flight's bank holds.",
        "",
        "Timesteps are the expert's in all; wall and steps/s are its last leg's (a robust leg's: the",
        "steps it went on for, from `finetune_from_timesteps`).",
        "",
        "| phase | params hash | timesteps | wall (s) | steps/s |",
        "| --- | --- | --- | --- | --- |",
    ]
    for phase in PHASES:
        meta = json.loads((dst / phase / "meta.json").read_text())
        start = int(meta.get("finetune_from_timesteps", 0))
        wall = read_leg_wall_s(dst / phase, start)
        leg = meta["timesteps"] - start  # this leg's steps
        rate = leg / max(wall, 1e-9)
        steps = f"{meta['timesteps']:,}"
        lines.append(f"| {phase} | `{meta['params_hash']}` | {steps} | {wall:.0f} | {rate:,.0f} |")
    lines += [
        "",
        f"## Evaluation ({episodes} episodes on each of seeds {list(seeds)}, each on its own phase's "
        "start states; disjoint start sets)",
        "",
    ]
    for phase in PHASES:
        for r in results[phase]["per_seed"]:
            ok = "meets the bar" if meets_bar(phase, r, params) else "**does not meet the bar**"
            figures = ", ".join(f"{k} {r[k]:.4g}" for k in KEYS[phase])
            if "chain" in r:
                where = {"pushoff": "the 3 -> 1 hand-overs", "flight": "the chain's takeoffs"}.get(
                    phase, "the chain's touchdowns"
                )
                chain = ", ".join(f"{k} {r['chain'][k]:.4g}" for k in KEYS[phase])
                figures = f"from {where}: {chain}; from the training starts: {figures}"
            lines.append(f"- **{phase}**, seed {r['seed']} ({ok}: {BARS[phase]}): {figures}")
    (dst / "MODEL_CARD.md").write_text("\n".join(lines) + "\n")
    return results


CORRECTOR_FILES = ("model.zip", "meta.json", "curve.csv", "vecnormalize.pkl", "timing.json")


def release_corrector(src: Path, dst: Path) -> None:
    """Copy ``src/{bc,rl}`` (trained correctors) into ``dst`` with a model card."""
    for v in ("bc", "rl"):
        if not (src / v / "model.zip").exists():
            raise JumpError(f"no trained corrector at {src / v}")
    lines = [
        "# Released skill-transition correctors",
        "",
        "SB3 PPO policies (pipeline/corrector/net.py: transition encoder on [a_diff, s_switch], robot-state",
        "encoder on [a_select, s_t], action model -> a_trans), open with `PPO.load(.../model.zip)` or",
        "`pipeline.corrector.net.load_corrector`; judge with",
        "`jump evaluate --controller models/release --variant bc|rl --disturb none|table2 --seed 1`.",
        "",
    ]
    for v in ("bc", "rl"):
        (dst / v).mkdir(parents=True, exist_ok=True)
        for f in CORRECTOR_FILES:
            if (src / v / f).exists():
                shutil.copy(src / v / f, dst / v / f)
        meta = json.loads((src / v / "meta.json").read_text())
        wall = read_wall_s(src / v)
        keys = ("seed", "max_correction", "extra_inputs", "epochs", "val_loss", "timesteps", "disturb_scale",
                "imitation_weight", "success_bonus")  # fmt: skip
        figures = ", ".join(f"{k} {meta[k]}" for k in keys if k in meta)
        sel = meta.get("selected")
        if sel:  # corrector.rl.select: the policy written is the best on validation, not the last
            n = len(sel["validation"])
            gate = sel.get("min_gain_se")
            best = "kept among" if gate else "best of"
            figures += (f"; the policy of step {sel['timesteps']} ({best} {n} on validation: "
                        f"{sel['validation_success']:.3f} of {sel['episodes']} chains, seed {sel['seed']}, "
                        f"Table 2 x {sel['disturb_scale']}, {sel['cycles']} cycles; the BC start "
                        f"{sel['validation'][0][1]:.3f}"
                        + (f"; a PPO policy only where it beat the BC start by more than {gate:g} paired "
                           f"standard errors, the highest score {max(v for _, v in sel['validation']):.3f}"
                           if gate else "")
                        + ")")  # fmt: skip
        lines.append(f"- **{v}**: {figures}; wall {wall:.0f} s")
    # BC's seed is the pipeline's (params `seed`), the one the harvest drew its windows with
    bc_seed = json.loads((src / "bc" / "meta.json").read_text()).get("seed", "?")
    lines += [
        "",
        "The RL corrector trained on push-off starts with Table 2 disturbances x U(disturb_scale) from the",
        f"seed above; the search labels of BC came from seeds 50000+, the harvest from seed {bc_seed}.",
        "Evaluation seeds (params evaluate.seeds: 1, 2, 3) are none of these: no evaluated start was seen",
        "in training.",
    ]
    (dst / "MODEL_CARD.md").write_text("\n".join(lines) + "\n")
    write_corrector_evaluation(dst)


def write_corrector_evaluation(dst: Path) -> None:
    """(Re)write the evaluation section of ``dst/MODEL_CARD.md`` from ``dst/eval.json`` (the matrix
    of :func:`pipeline.evaluation.matrix.evaluate_matrix`), keeping the card's text above it."""
    card = dst / "MODEL_CARD.md"
    lines = card.read_text().split("\n## Evaluation")[0].rstrip("\n").split("\n")
    if (dst / "eval.json").exists():
        from pipeline.evaluation.matrix import acted_windows, matrix_table

        ev = json.loads((dst / "eval.json").read_text())
        first = next(iter(next(iter(ev.values())).values()))
        lines += [
            "",
            f"## Evaluation (`eval.json`; {first['episodes']} episodes per cell = seeds {first['seeds']} x "
            f"{first['episodes'] // len(first['seeds'])}, the same starts for every variant)",
            "",
            matrix_table(ev),
            "",
            *(
                [f"The correctors acted in these windows (`evaluate.corrector_windows`): {acted}.", ""]
                if (acted := acted_windows(ev))
                else []
            ),
            "Five jumps in a row (`nominal_5_cycles`), the posture discontinuity at each switch, the landing",
            "point against the start and the disturbance sweep (`sweep.json`), with plots and the rendered",
            "jump: `jump report --controller models/release` (-> `reports/quick/report.md`).",
        ]
    (dst / "MODEL_CARD.md").write_text("\n".join(lines) + "\n")


#: the DVC stages of the nominal chain, in chain order (each one's deps include the one before's
#: outputs), and the released folder of each: its outs in ``dvc.lock`` are ``models/experts/<name>``
#: (that folder) and ``reports/curves/<name>.csv`` (its ``curve.csv``)
NOMINAL_STAGES: dict[str, str] = {
    "train_pushoff_crouch": "pushoff_crouch",
    "train_flight": "flight",
    "train_landing": "landing",
    "train_pushoff": "pushoff",
}


def _dvc(root: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "DVC_NO_ANALYTICS": "1"}
    cmd = [sys.executable, "-m", "dvc", *args]
    return subprocess.run(cmd, cwd=root, capture_output=True, text=True, env=env)


def _last_line(r: subprocess.CompletedProcess[str]) -> str:
    lines = (r.stderr or r.stdout).strip().splitlines()
    return lines[-1] if lines else f"exit status {r.returncode}"


def restore_nominal(src: Path, root: Path = Path(".")) -> list[str]:
    """Put the released nominal experts (``src/<name>``, e.g. ``models/release/nominal``) back where
    the DVC stages of :data:`NOMINAL_STAGES` write them (their outs in ``dvc.lock``), and into the
    DVC cache, when ``dvc.lock`` says those stages made exactly these files; ``dvc repro`` then
    starts after them (on a fresh clone, which has no DVC cache, it would retrain all four).

    DVC judges it: after the copy, ``dvc status`` of the four stages may only say that their
    outputs are not in the cache; on any changed dep, param or output hash the workspace is put
    back as it was and :class:`JumpError` says which. Then ``dvc commit`` caches the outputs,
    rewriting the same lock entries. Returns the stages restored."""
    root = Path(root)
    src = src if Path(src).is_absolute() else root / src
    lock_file = root / "dvc.lock"
    if not lock_file.is_file():
        raise JumpError(f"no dvc.lock in {root}: run this from the repository root")
    lock = yaml.safe_load(lock_file.read_text()).get("stages", {})
    copies: list[tuple[Path, Path]] = []  # (released file or folder, workspace path)
    for stage, name in NOMINAL_STAGES.items():
        if stage not in lock:
            raise JumpError(f"dvc.lock has no stage {stage}: nothing to restore it to")
        if not (src / name / "model.zip").is_file() or not (src / name / "curve.csv").is_file():
            raise JumpError(f"no released nominal expert at {src / name} (model.zip, curve.csv)")
        for out in lock[stage].get("outs", []):
            path = Path(out["path"])
            copies.append((src / name / "curve.csv" if path.suffix == ".csv" else src / name, root / path))
    aside = Path(tempfile.mkdtemp(prefix=".restore-nominal-", dir=root))
    moved: list[tuple[Path, Path | None]] = []  # (workspace path, its previous content kept aside)
    try:
        for what, dst in copies:
            kept = None
            if dst.exists():
                kept = aside / str(len(moved))
                shutil.move(dst, kept)
            moved.append((dst, kept))
            dst.parent.mkdir(parents=True, exist_ok=True)
            if what.is_dir():
                shutil.copytree(what, dst)
            else:
                shutil.copy2(what, dst)
        stages = list(NOMINAL_STAGES)
        r = _dvc(root, "status", "--json", *stages)
        if r.returncode != 0:
            raise JumpError(f"dvc status failed: {_last_line(r)}")
        wrong = []
        for stage, changes in json.loads(r.stdout or "{}").items():
            for change in changes:
                if not isinstance(change, dict):
                    wrong.append(f"{stage}: {change}")
                    continue
                outs = change.get("changed outs", {})
                if set(change) - {"changed outs"} or any(v != "not in cache" for v in outs.values()):
                    wrong.append(f"{stage}: {json.dumps(change)}")
        if wrong:
            raise JumpError(
                f"dvc.lock does not record {src} as the nominal stages' outputs (changed code, params "
                "or files), nothing restored: " + "; ".join(wrong)
            )
        r = _dvc(root, "commit", "--force", *stages)
        if r.returncode != 0:
            raise JumpError(f"dvc commit failed: {_last_line(r)}")
    except BaseException:
        for dst, kept in reversed(moved):
            if dst.is_dir():
                shutil.rmtree(dst)
            elif dst.exists():
                dst.unlink()
            if kept is not None:
                shutil.move(kept, dst)
        raise
    finally:
        shutil.rmtree(aside, ignore_errors=True)
    return list(NOMINAL_STAGES)
