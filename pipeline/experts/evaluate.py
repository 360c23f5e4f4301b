"""Judge one phase expert on its own phase's initial-state distribution (``jump eval-expert``).

Runs ``episodes`` envs in one batch, each for exactly one episode (an env that finishes is left
out of the figures afterwards), with the expert acting deterministically. Figures:

* all phases: ``success_rate`` (the phase's success rule, :mod:`pipeline.task.phases`), ``fall_rate``,
  ``blowups``, ``episode_steps_mean``;
* push-off: ``takeoff_rate``, ``apex_m_mean`` / ``apex_m_std`` (ballistic apex of the top at takeoff,
  h + vz^2/2g, over the episodes that took off), ``apex_within_5pct_rate``, ``takeoff_tilt_deg_max``;
* flight: ``max_abs_roll_deg`` / ``max_abs_pitch_deg`` (largest over the flight, mean and max over
  episodes), ``touchdown_rate`` (foot first, no fall), ``touchdown_com_foot_m_mean`` / ``_p90``
  (horizontal CoM-to-foot distance at touchdown: what the landing expert inherits);
* landing: ``settled_rate`` (= success), ``final_speed_mean``, and where the rest went:
  ``hop_rate`` (ended by the hop rule), ``unsettled_rate`` (up at the end of the window but still
  moving or tilted); with ``fall_rate`` and ``blowups`` they add up to all episodes. And how the
  start decides it: ``settled_rate_near_start`` / ``settled_rate_far_start`` over the episodes that
  start with the CoM within / beyond ``NEAR_START_M`` of the foot (horizontally), ``near_start_rate``.

What every phase inherits from the one before, at its start: ``start_angmom_xy_mean`` / ``_p90``
(horizontal angular momentum about the CoM, kg m^2/s: conserved in the air, so what a takeoff
carries the flight must absorb by swinging the leg or tilting the torso) and
``start_com_foot_m_mean`` / ``_p90`` (horizontal CoM-to-foot distance).

Landing, twice: the top-level figures on its training starts (the flight expert flying from its
own noisy training starts: touchdowns wider than the chain hands over), and ``chain``, the same
figures on the touchdowns of the composed chain (the flight expert flying from exactly the push-off
expert's takeoffs; ``init.from_expert_noise: false``), both plus the landing's own start noise. The
experts issue's landing bar ("from the touchdown distribution") is judged on ``chain``. Both start
sets come from the bank file beside the expert (``start_bank.npz``, :mod:`pipeline.experts.banks`), so
judging an expert needs no upstream policy.

Flight, twice: the top-level figures on its training starts (the push-off's takeoffs plus the
flight's own start noise) and ``chain``, on the same takeoffs as the composed chain hands them over
(no flight noise; the flight the landing's ``chain`` bank is made with). Its bar is judged on
``chain``: what the training noise adds is the flight's curriculum, not a start the chain meets.

Push-off, twice when its folder has a bank (the repeat leg's, ``repeat``): the top-level figures on
its crouches, and ``chain`` on the chain's 3 -> 1 hand-overs alone (where the cycle's later jumps
start), both plus the push-off's own start noise. With ``robust.scale_max`` > 0 the top-level
figures stay on the nominal crouches and ``robust`` holds those on the crouches it trained on (Table 2
x U(0, scale_max)).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pipeline.config import Params, RepeatConfig, check_phase
from pipeline.envs.bank import PREVIOUS_PHASE, bank_path, load_bank
from pipeline.envs.phase_env import BatchedJumpEnv
from pipeline.errors import JumpError
from pipeline.experts.policy import Expert, load_expert
from pipeline.robot import state as S

#: landing starts with the CoM this close to the foot (horizontally, m) count as "near"
NEAR_START_M = 0.10
#: each expert's bar (the experts issue): success in at least this share of the episodes ...
SUCCESS_BAR = 0.95
#: ... and, for the push-off, the apex within this fraction of its target
APEX_TOLERANCE = 0.05


def evaluate_expert(
    phase: str,
    model: str | Path,
    params: Params,
    *,
    episodes: int = 100,
    seed: int = 0,
) -> dict[str, Any]:
    check_phase(phase)
    if episodes <= 0:
        raise JumpError(f"--episodes must be > 0, got {episodes}")
    expert = load_expert(model)
    if expert.phase and expert.phase != phase:
        raise JumpError(f"{model} holds a {expert.phase} expert, not a {phase} one")
    out = {"phase": phase, "model": str(model), "episodes": episodes, "seed": seed}
    if phase == "pushoff" and params.robust is not None and params.robust.scale_max > 0:
        # the bar is judged on the nominal crouches (the paper's starts, where the chain's first jump
        # starts); the crouches x Table 2 U(0, scale_max) it trained on are a second figure
        out["robust"] = phase_figures(phase, expert, params, episodes, seed, None)
        params = dataclasses.replace(params, robust=None)
    bank = load_bank(model) if phase in PREVIOUS_PHASE else None
    out.update(phase_figures(phase, expert, params, episodes, seed, None if bank is None else bank.states))
    if bank is not None and bank.chain_states is not None and params.phase(phase).init.from_expert_noise:
        out["chain"] = phase_figures(phase, expert, params, episodes, seed, bank.chain_states)
    if phase == "flight" and bank is not None:  # the chain's takeoffs, as the chain hands them over
        cfg = params.phase("flight")
        exact = dataclasses.replace(cfg, init=cfg.init.without_noise())
        chain_params = dataclasses.replace(params, phases=dataclasses.replace(params.phases, flight=exact))
        out["chain"] = phase_figures(phase, expert, chain_params, episodes, seed, bank.states)
    if phase == "pushoff" and bank_path(model).exists():  # the repeat leg's 3 -> 1 hand-overs
        only_bank = dataclasses.replace(params, repeat=RepeatConfig(1.0, 0, 0))  # every start a hand-over
        out["chain"] = phase_figures(phase, expert, only_bank, episodes, seed, load_bank(model).states)
    return out


def evaluate_expert_seeds(
    phase: str, model: str | Path, params: Params, *, episodes: int, seeds: Sequence[int]
) -> dict[str, Any]:
    """:func:`evaluate_expert` on each of ``seeds`` (disjoint start sets): the first seed's figures
    at the top level as before, plus ``seeds``, ``per_seed`` (every seed's figures) and
    ``success_rate_per_seed`` (and ``chain_success_rate_per_seed`` where there is a chain)."""
    if not seeds:
        raise JumpError("no evaluation seeds given")
    runs = [evaluate_expert(phase, model, params, episodes=episodes, seed=s) for s in seeds]
    out = {**runs[0], "seeds": list(seeds), "per_seed": runs}
    out["success_rate_per_seed"] = [r["success_rate"] for r in runs]
    if "chain" in runs[0]:
        out["chain_success_rate_per_seed"] = [r["chain"]["success_rate"] for r in runs]
    if "robust" in runs[0]:  # the push-off on the disturbed crouches it trained on
        out["robust_success_rate_per_seed"] = [r["robust"]["success_rate"] for r in runs]
        out["robust_apex_within_5pct_rate_per_seed"] = [r["robust"]["apex_within_5pct_rate"] for r in runs]
    if phase == "pushoff":
        out["apex_within_5pct_rate_per_seed"] = [r["apex_within_5pct_rate"] for r in runs]
        if "chain" in runs[0]:
            out["chain_apex_within_5pct_rate_per_seed"] = [r["chain"]["apex_within_5pct_rate"] for r in runs]
    return out


def summary(r: dict[str, Any]) -> str:
    """One line of an :func:`evaluate_expert` (or ``_seeds``) result: success, and from the chain's
    handover (per seed where there are several)."""
    fmt = lambda xs: " / ".join(f"{x:.2f}" for x in xs)  # noqa: E731
    if "per_seed" in r:
        line = f"{r['phase']}: success {fmt(r['success_rate_per_seed'])} on seeds {r['seeds']}"
        if "chain_success_rate_per_seed" in r:
            line += f", from the chain's handover {fmt(r['chain_success_rate_per_seed'])}"
        if "apex_within_5pct_rate_per_seed" in r:
            line += f", apex within 5 % {fmt(r['apex_within_5pct_rate_per_seed'])}"
        if "chain_apex_within_5pct_rate_per_seed" in r:
            line += f" (from the 3 -> 1 hand-overs {fmt(r['chain_apex_within_5pct_rate_per_seed'])})"
        if "robust_success_rate_per_seed" in r:
            line += f"; from the disturbed crouches {fmt(r['robust_success_rate_per_seed'])}"
            line += f", apex within 5 % {fmt(r['robust_apex_within_5pct_rate_per_seed'])}"
        return line
    chain = f", from the chain's handover {r['chain']['success_rate']:.2f}" if "chain" in r else ""
    return f"{r['phase']}: success {r['success_rate']:.2f}{chain}"


def phase_figures(
    phase: str, expert: Expert, params: Params, n: int, seed: int, bank: np.ndarray | None
) -> dict[str, Any]:
    """The figures of ``n`` episodes of ``phase`` (one per env) under ``params``, from ``bank``."""
    env = BatchedJumpEnv(phase, num_envs=n, params=params, seed=seed, start_bank=bank)
    obs = env.reset()
    kin0 = env.core.sim.kinematics()
    start_l = np.linalg.norm(kin0.angmom[:, :2], axis=1)
    start_cf = np.linalg.norm(kin0.com_foot_xy(), axis=1)
    active = np.ones(n, bool)
    max_roll = np.abs(obs[:, S.ROLL]).astype(float)
    max_pitch = np.abs(obs[:, S.PITCH]).astype(float)
    final = np.zeros((n, S.STATE_DIM))
    rec: dict[str, np.ndarray] = {k: np.zeros(n, bool) for k in ("success", "fall", "blowup", "truncated")}
    steps = np.zeros(n, int)
    com_foot = np.zeros(n)
    apex_all = np.zeros(n)
    ret = np.zeros(n)
    while active.any():
        obs, rew, done, infos = env.step(expert.act(obs))
        ret[active] += rew[active]
        live = active & ~done
        max_roll[live] = np.maximum(max_roll[live], np.abs(obs[live, S.ROLL]))
        max_pitch[live] = np.maximum(max_pitch[live], np.abs(obs[live, S.PITCH]))
        for i in np.flatnonzero(active & done):
            info = infos[i]
            term = info["terminal_observation"]
            final[i] = term
            max_roll[i] = max(max_roll[i], abs(term[S.ROLL]))
            max_pitch[i] = max(max_pitch[i], abs(term[S.PITCH]))
            rec["success"][i] = info["is_success"]
            rec["fall"][i] = info["fall"]
            rec["blowup"][i] = info["sim_blowup"]
            rec["truncated"][i] = info["TimeLimit.truncated"]
            steps[i] = info["episode_steps"]
            com_foot[i] = info["com_foot_m"]
            apex_all[i] = info["apex_m"]
        active &= ~done
    out: dict[str, Any] = {
        "success_rate": float(rec["success"].mean()),
        "fall_rate": float(rec["fall"].mean()),
        "blowups": int(rec["blowup"].sum()),
        "episode_steps_mean": float(steps.mean()),
        "return_mean": float(ret.mean()),
        "start_angmom_xy_mean": float(start_l.mean()),
        "start_angmom_xy_p90": float(np.percentile(start_l, 90)),
        "start_com_foot_m_mean": float(start_cf.mean()),
        "start_com_foot_m_p90": float(np.percentile(start_cf, 90)),
    }
    if phase == "pushoff":
        took_off = ~rec["fall"] & ~rec["blowup"] & ~rec["truncated"]
        apex = apex_all[took_off]  # the env's: the top's apex if the CoM flew ballistically
        target = params.phase("pushoff").targets.top_height
        tilt = np.rad2deg(np.maximum(np.abs(final[:, S.ROLL]), np.abs(final[:, S.PITCH])))[took_off]
        out.update(
            takeoff_rate=float(took_off.mean()),
            apex_target_m=target,
            apex_m_mean=float(apex.mean()) if apex.size else float("nan"),
            apex_m_std=float(apex.std()) if apex.size else float("nan"),
            apex_within_5pct_rate=float((np.abs(apex - target) <= APEX_TOLERANCE * target).sum() / n),
            takeoff_vz_mean=float(final[took_off, 3].mean()) if apex.size else float("nan"),
            takeoff_tilt_deg_max=float(tilt.max()) if tilt.size else float("nan"),
        )
    elif phase == "flight":
        roll, pitch = np.rad2deg(max_roll), np.rad2deg(max_pitch)
        td = ~rec["fall"] & ~rec["blowup"] & ~rec["truncated"]
        out.update(
            max_abs_roll_deg=float(roll.max()),
            max_abs_pitch_deg=float(pitch.max()),
            max_abs_roll_deg_mean=float(roll.mean()),
            max_abs_pitch_deg_mean=float(pitch.mean()),
            touchdown_rate=float(td.mean()),
            touchdown_com_foot_m_mean=float(com_foot[td].mean()) if td.any() else float("nan"),
            touchdown_com_foot_m_p90=float(np.percentile(com_foot[td], 90)) if td.any() else float("nan"),
        )
    else:
        speed = np.linalg.norm(final[:, S.LIN_VEL], axis=1)
        hop = ~rec["truncated"] & ~rec["fall"] & ~rec["blowup"]
        near = start_cf <= NEAR_START_M
        out.update(
            settled_rate=out["success_rate"],
            final_speed_mean=float(speed.mean()),
            hop_rate=float(hop.mean()),
            unsettled_rate=float((rec["truncated"] & ~rec["success"]).mean()),
            near_start_rate=float(near.mean()),
            settled_rate_near_start=float(rec["success"][near].mean()) if near.any() else float("nan"),
            settled_rate_far_start=float(rec["success"][~near].mean()) if (~near).any() else float("nan"),
        )
    return out
