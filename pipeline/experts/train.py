"""Phase experts: PPO training on the batched env (with checkpoints and resume), and the one
loader that returns a ready-to-act expert (observation normalisation applied).

An expert folder holds::

    model.zip         SB3 PPO
    vecnormalize.pkl  observation statistics (when params train.ppo.norm_obs)
    meta.json         phase, timesteps, params hash, seed
    curve.csv         one row per PPO update (see :class:`CurveLogger`)
    start_bank.npz    flight / landing: the hand-over states it was trained from (pipeline/experts/banks.py)
    timing.json       wall time and steps/s (.dvcignore'd: a rerun with the same seed writes the
                      same bytes in every other file, so DVC tells a real change from a clock)
    checkpoint/       the latest resume point (same files), while training
"""

from __future__ import annotations

import hashlib
import json
import shutil
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecEnvWrapper, VecMonitor, VecNormalize

from pipeline.config import PHASES, Params, check_phase
from pipeline.envs.bank import PREVIOUS_PHASE
from pipeline.envs.phase_env import BatchedJumpEnv
from pipeline.errors import JumpError
from pipeline.experts.banks import make_bank, make_chain_bank
from pipeline.experts.policy import Expert, load_expert
from pipeline.experts.ppo import KeepBest, UpdateLogger, UpdateThreads, configure_torch, make_ppo
from pipeline.io.artifacts import (
    finish_run,
    read_curve,
    read_wall_s,
    resume_run,
    save_run,
    write_into,
)
from pipeline.robot import state as S
from pipeline.task.rewards import term_names


def curve_fields() -> tuple[str, ...]:
    """The columns of an expert's ``curve.csv``: one ``reward/<name>`` per registered reward term."""
    return (
        "update",
        "timesteps",
        "reward_mean",
        "reward_norm",
        *(f"reward/{name}" for name in term_names()),
        "ep_return_mean",
        "ep_len_mean",
        "success_rate",
        "fall_rate",
        "episodes",
        "blowups",
    )


#: options added after experts were released, per part of the phase's config (None: the phase's own
#: keys): left out of the hash while at these values, so an expert trained before they existed keeps
#: its hash
_HASH_OPTIONAL = {
    "init": {"joint_vel_noise_keeps_angmom": False, "from_expert_noise": True},
    "settle": {"min_knee": None},
    None: {
        "end_bonus_angmom_cut": 0.0,
        "end_bonus_angmom_free": 0.0,
        "end_bonus_angmom_full": 1.5,
        "finetune": None,
        "capture_point": False,
        "velocity_com": 0.0,
    },
}


def _robust_spec(
    params: Params, *, handover: bool = False, phase: str | None = None
) -> dict[str, Any] | None:
    """``params.robust`` as an expert's hash names it: the hand-over leg's budgets only for that leg
    (``handover``), so that the first three legs keep their hashes whatever it is; never its race, but
    for that leg how each run keeps its best on the chain when it does (``handover_race.every``);
    ``flight`` only when set and not for the push-off's robust leg (it trains before the flight: the
    flight and everything after it do not)."""
    if params.robust is None:
        return None
    d = asdict(params.robust)
    if d["flight"] is None or (phase == "pushoff" and not handover):
        del d["flight"]
    elif not d["flight"]["keep_last"]:  # off: the legs trained before it keep their hashes
        del d["flight"]["keep_last"]
    # which chain is kept, not how a leg trains (the chain's meta says)
    del d["draws"], d["draw_stride"], d["draw_stop_cycles"]
    race = d.pop("handover_race")  # how the hand-over leg is chosen, not how a run trains (its meta says) ...
    if handover and race["every"] is not None:  # ... but a run that keeps its best on the chain is another
        d["handover_select"] = {k: race[k] for k in ("every", "episodes", "seed", "cycles")}
    # in the landing leg's own phase params (Params.robust_leg)
    del d["landing_min_knee"], d["landing_max_speed"]
    # off: the hashes of legs trained before it stay; the push-off's legs name it in their own phase params
    if d["pushoff_velocity_com"] is None or phase == "pushoff":
        del d["pushoff_velocity_com"]
    if not handover:
        del d["handover_timesteps_smoke"], d["handover_timesteps_full"]
    return d


def params_hash(
    params: Params, phase: str, *, repeat: bool = False, robust_leg: bool = False, handover: bool = False
) -> str:
    """Short hash of everything that defines an expert: env, its phase, PPO settings (and, for the
    push-off's repeat leg, ``repeat``; for a leg of the robust chain, ``robust``; for its hand-over
    leg, ``handover``, the hand-over budgets too)."""
    ph = asdict(params.phase(phase))
    for part, optional in _HASH_OPTIONAL.items():
        d = ph if part is None else ph.get(part)
        for k, neutral in optional.items():
            if d is not None and k in d and d[k] == neutral:
                del d[k]
    ppo = asdict(params.train.ppo)
    if ppo.get("update_threads") == 1:  # the default: hashes of experts trained before it stay
        del ppo["update_threads"]
    spec = {"env": asdict(params.env), "phase": ph, "ppo": ppo}
    if params.train.warm_start:  # only when set: the hashes of experts trained from scratch stay
        spec["warm_start"] = params.train.warm_start
    if repeat:
        spec["repeat"] = asdict(params.repeat) if params.repeat is not None else None
    sel = params.train.select
    if sel is not None and phase in sel.phases:  # only when on: the expert is another one
        spec["select"] = asdict(sel)
    if params.train.raced(phase):  # only when on: unraced experts keep their hashes
        spec["race"] = asdict(params.train.race)
    if phase == "pushoff" and params.robust is not None and params.robust.scale_max > 0:
        spec["robust"] = _robust_spec(params, phase=phase)  # only when on: nominal experts keep their hashes
    if robust_leg:
        spec["robust_leg"] = _robust_spec(params, handover=handover, phase=phase)
    blob = json.dumps(spec, sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()[:12]


class BestOnValidation(KeepBest):
    """The experts' validation (``params.train.select``; :class:`pipeline.experts.ppo.KeepBest`):
    the current deterministic policy runs ``episodes`` validation episodes of ``phase`` (seed
    ``seed``, from ``bank``); its score is their success rate."""

    def __init__(
        self, phase: str, params: Params, cfg: Any, bank: np.ndarray | None, heading_frame: bool
    ) -> None:
        super().__init__(cfg.every)
        self.phase, self.params, self.cfg, self.bank = phase, params, cfg, bank
        self.heading_frame = heading_frame

    def score(self) -> float:
        from pipeline.experts.evaluate import phase_figures

        expert = _current_expert(self.model, self.phase, self.heading_frame)
        r = phase_figures(self.phase, expert, self.params, self.cfg.episodes, self.cfg.seed, self.bank)
        return float(r["success_rate"])

    def selection_meta(self) -> dict[str, Any]:
        return {"episodes": self.cfg.episodes, "seed": self.cfg.seed}


def _current_expert(model: PPO, phase: str, heading_frame: bool) -> Expert:
    """The policy being trained as an :class:`Expert` (deterministic; the training env's observation
    statistics read, not changed: :meth:`KeepBest.check` keeps a copy of what it selects)."""
    venv = model.get_env()
    rms = venv.obs_rms if isinstance(venv, VecNormalize) and venv.norm_obs else None
    clip, eps = (venv.clip_obs, venv.epsilon) if isinstance(venv, VecNormalize) else (10.0, 1e-8)
    return Expert(model, rms, clip, eps, {"phase": phase, "heading_frame": heading_frame})


class BestOnChain(KeepBest):
    """The hand-over leg's selection within a run (``robust.handover_race.every``;
    :class:`pipeline.experts.ppo.KeepBest`): the push-off being trained is judged as the chain's
    push-off behind ``experts`` (its flight and landing) as the race judges finished runs
    (:func:`_chain_figures`: ``cycles`` nominal jump cycles + one Table 2 cycle on ``episodes`` starts
    of seed ``seed``); the start (the robust leg the run goes on from) is judged first, when a run
    starts (not again when it resumes), so a run keeps a policy only where it beats it."""

    def __init__(self, params: Params, experts: dict[int, Any], heading_frame: bool) -> None:
        race = params.robust.handover_race
        if race.every is None:
            raise JumpError("robust.handover_race.every is not set")
        super().__init__(race.every)
        self.params, self.experts, self.race, self.heading_frame = params, experts, race, heading_frame

    def score(self) -> float:
        chain = {**self.experts, 1: _current_expert(self.model, "pushoff", self.heading_frame)}
        return _chain_figures(self.params, chain)["score"]

    def selection_meta(self) -> dict[str, Any]:
        r = self.race
        return {"episodes": r.episodes, "seed": r.seed, "cycles": r.cycles, "every": r.every}

    def _on_training_start(self) -> None:
        if not self.history:  # the robust leg this run goes on from, before its first update
            self.check()


class CurveLogger(UpdateLogger):
    """The experts' per-update curve (:class:`pipeline.experts.ppo.UpdateLogger`): wall clock, SPS,
    the mean step reward, each reward term and the episode stats, plus SB3's own logger."""

    def __init__(self, **kw: Any) -> None:
        super().__init__(write=save_expert_files, **kw)

    def make_row(self, stats: dict[str, Any], sps: float) -> dict[str, Any]:
        return {
            "update": len(self.rows) + 1,
            "timesteps": self.num_timesteps,
            "wall_s": round(self.wall(), 2),
            "sps": round(sps, 1),
            **{k: stats[k] for k in curve_fields() if k in stats},
        }

    def log_row(self, stats: dict[str, Any], sps: float) -> None:
        for k in (
            "reward_mean",
            "success_rate",
            "ep_len_mean",
            "fall_rate",
            *(f"reward/{t}" for t in term_names()),
        ):
            self.logger.record(f"jump/{k}", stats[k])
        self.logger.record("jump/sps", sps)


def save_expert_files(
    d: Path, model: PPO, meta: dict[str, Any], rows: list[dict[str, Any]], wall_s: float
) -> None:
    save_run(d, model, meta, rows, wall_s, curve_fields())


def stale_checkpoint(out_dir: Path, params: Params, phase: str, *, repeat: bool = False) -> bool:
    """True when ``out_dir/checkpoint`` exists but was made with other params (for an expert with a
    fine-tune: other than those of its fine-tune leg; ``repeat``: of the push-off's repeat leg)."""
    meta = out_dir / "checkpoint" / "meta.json"
    if not meta.exists():
        return False
    want = params_hash(params.finetune_leg(phase), phase, repeat=repeat)
    return json.loads(meta.read_text()).get("params_hash") != want


def _complete(
    out_dir: Path,
    params: Params,
    phase: str,
    total_timesteps: int,
    *,
    repeat: bool = False,
    robust_leg: bool = False,
    handover: bool = False,
) -> bool:
    """``out_dir`` holds a finished expert of these params with at least ``total_timesteps``."""
    meta = out_dir / "meta.json"
    if not (out_dir / "model.zip").exists() or not meta.exists():
        return False
    m = json.loads(meta.read_text())
    want = params_hash(params, phase, repeat=repeat, robust_leg=robust_leg, handover=handover)
    same = m.get("params_hash") == want
    return same and int(m.get("timesteps", 0)) >= total_timesteps


class HeadingFrameObs(VecEnvWrapper):
    """Observations (and ``terminal_observation``) through :func:`pipeline.robot.state.heading_frame`."""

    def reset(self) -> np.ndarray:
        return S.heading_frame(self.venv.reset()).astype(np.float32)

    def step_wait(self):
        obs, rew, done, infos = self.venv.step_wait()
        for i in np.flatnonzero(done):
            term = infos[i].get("terminal_observation")
            if term is not None:
                infos[i]["terminal_observation"] = S.heading_frame(term)[0].astype(np.float32)
        return S.heading_frame(obs).astype(np.float32), rew, done, infos


def make_train_env(
    params: Params,
    phase: str,
    seed: int,
    num_envs: int | None = None,
    start_bank: np.ndarray | None = None,
) -> VecMonitor | VecEnvWrapper:
    venv = VecMonitor(
        BatchedJumpEnv(phase, num_envs=num_envs, params=params, seed=seed, start_bank=start_bank)
    )
    if params.phase(phase).heading_frame:
        venv = HeadingFrameObs(venv)
    ppo = params.train.ppo
    if ppo.norm_obs or ppo.norm_reward:
        venv = VecNormalize(
            venv, norm_obs=ppo.norm_obs, norm_reward=ppo.norm_reward, gamma=ppo.gamma, clip_obs=10.0
        )
    return venv


def train_expert(
    phase: str,
    params: Params,
    out_dir: Path,
    *,
    total_timesteps: int,
    finetune_timesteps: int = 0,
    seed: int = 0,
    resume: bool = False,
    num_envs: int | None = None,
    progress: Any = None,
    upstream: Path | None = None,
) -> dict[str, Any]:
    """Train (or resume) the PPO expert of ``phase``; writes the expert folder ``out_dir``.

    Flight and landing first write their start bank ``out_dir/start_bank.npz``, made by running the
    upstream expert (``upstream``, default ``phases.<phase>.init.from_expert``; see
    :mod:`pipeline.experts.banks`), and train from it.

    With ``resume``, training continues from ``out_dir/checkpoint`` when it exists: the timestep
    counter, curve and normalisation statistics carry on. With ``finetune_timesteps`` > 0 and a
    ``phases.<phase>.finetune`` block, the first ``total_timesteps`` train the base expert into
    ``out_dir/base`` (kept; skipped on resume once complete) and PPO then continues from it for
    ``finetune_timesteps`` with the fine-tune settings (env seed ``seed + 1``). With
    ``train.warm_start``, PPO instead goes on from that folder's expert of ``phase`` for
    ``total_timesteps + finetune_timesteps`` more steps (one leg). Returns the meta dict.
    """
    check_phase(phase)
    if total_timesteps <= 0:
        raise JumpError(f"total timesteps must be > 0, got {total_timesteps}")
    if finetune_timesteps < 0:
        raise JumpError(f"fine-tune timesteps must be >= 0, got {finetune_timesteps}")
    raced = params.train.raced(phase)
    if raced and (params.train.select is None or phase not in params.train.select.phases):
        raise JumpError(
            f"train.race lists {phase}, which train.select.phases does not: a race is judged on validation"
        )
    if raced and finetune_timesteps and params.phase(phase).finetune is not None:
        raise JumpError(f"train.race: {phase} has a fine-tune; race a phase trained in one leg")
    bank = val = None
    if phase in PREVIOUS_PHASE:
        made = make_bank(phase, params, upstream)
        made.save(Path(out_dir))
        bank = made.states
        val = made.chain_states if made.chain_states is not None else made.states
    args = (resume, num_envs, progress, bank)
    if raced:
        return _race(phase, params, Path(out_dir), total_timesteps, seed, args, val)
    if params.train.warm_start:  # one leg from the given expert, with the fine-tune settings if any
        src = Path(params.train.warm_start) / phase
        if not (src / "model.zip").is_file():
            raise JumpError(f"train.warm_start: no {phase} expert in {params.train.warm_start}")
        done = int(json.loads((src / "meta.json").read_text())["timesteps"])
        total = done + total_timesteps + finetune_timesteps
        if progress is not None:  # this run's steps, not the warm-start expert's counter
            args = (resume, num_envs, _offset_progress(progress, done), bank)
        return _train_leg(phase, params.finetune_leg(phase), out_dir, total, seed, *args, src, val_bank=val)
    if finetune_timesteps == 0 or params.phase(phase).finetune is None:
        return _train_leg(phase, params, out_dir, total_timesteps, seed, *args, None, val_bank=val)
    base, base_dir = params.base_leg(phase), out_dir / "base"
    if not (resume and _complete(base_dir, base, phase, total_timesteps)):
        _train_leg(phase, base, base_dir, total_timesteps, seed, *args, None, val_bank=val)
    total = total_timesteps + finetune_timesteps
    leg = params.finetune_leg(phase)
    return _train_leg(phase, leg, out_dir, total, seed + 1, *args, base_dir, val_bank=val)


def race_seeds(params: Params, seed: int) -> list[int]:
    """The training seeds a race of ``params.train.race`` runs for training seed ``seed``."""
    race = params.train.race
    return [seed] if race is None else [seed + k * race.stride for k in range(race.seeds)]


def _race(
    phase: str,
    params: Params,
    out_dir: Path,
    total_timesteps: int,
    seed: int,
    args: tuple[Any, ...],
    val_bank: np.ndarray | None,
) -> dict[str, Any]:
    """``params.train.race``: one short run per seed of :func:`race_seeds` into
    ``out_dir/race/seed_<s>`` (kept, like a fine-tune's ``base/``; a complete one is not rerun on
    resume), each keeping its best policy on the validation starts; the run with the highest
    validation success (a tie: the first seed) goes on to ``total_timesteps`` into ``out_dir``, with
    env seed ``its seed + 3`` (a stream no other leg draws). The meta's ``race`` lists each run."""
    race = params.train.race
    resume, num_envs, progress, bank = args
    steps = min(params.profile_value(race.timesteps_smoke, race.timesteps_full), total_timesteps)
    runs: list[dict[str, Any]] = []
    for s in race_seeds(params, seed):
        d = out_dir / "race" / f"seed_{s}"
        if resume and _complete(d, params, phase, steps):
            m = json.loads((d / "meta.json").read_text())
        else:
            if stale_checkpoint(d, params, phase):
                shutil.rmtree(d / "checkpoint")
            leg = (phase, params, d, steps, s, resume, num_envs, progress, bank, None)
            m = _train_leg(*leg, val_bank=val_bank)
        sel = m.get("selected") or {}
        score = sel.get("validation_success")
        if score is None:
            raise JumpError(f"train.race: the {phase} run of seed {s} was never scored on validation")
        runs.append({"seed": s, "validation_success": score, "at_timesteps": sel.get("timesteps")})
    win = max(range(len(runs)), key=lambda i: (runs[i]["validation_success"], -i))
    s_win = runs[win]["seed"]
    record = {"seeds": [r["seed"] for r in runs], "runs": runs, "timesteps": steps, "winner": s_win}
    args = (resume, num_envs, progress, bank, out_dir / "race" / f"seed_{s_win}")
    leg = (phase, params, out_dir, total_timesteps, s_win + 3, *args)
    return _train_leg(*leg, val_bank=val_bank, extra_meta={"race": record})


def train_pushoff_repeat(
    params: Params,
    out_dir: Path,
    *,
    crouch: Path,
    flight: Path,
    landing: Path,
    timesteps: int,
    seed: int = 0,
    resume: bool = False,
    num_envs: int | None = None,
    progress: Any = None,
) -> dict[str, Any]:
    """The push-off that jumps again (``params.repeat``): PPO goes on from the crouch-trained
    push-off expert in ``crouch`` for ``timesteps`` more steps, with its fine-tune settings, from
    a ``repeat.chain_fraction`` share of the chain's 3 -> 1 hand-overs (the chain of ``crouch``,
    ``flight`` and ``landing``; the bank is written to ``out_dir/start_bank.npz``) and its crouches
    for the rest (env seed ``seed + 2``). Returns the meta dict."""
    if params.repeat is None:
        raise JumpError("params.yaml has no 'repeat' block (the push-off's repeat leg)")
    if timesteps <= 0:
        raise JumpError(f"repeat timesteps must be > 0, got {timesteps}")
    crouch = Path(crouch)
    if not (crouch / "model.zip").is_file():
        raise JumpError(f"no crouch-trained push-off expert at {crouch} (model.zip missing)")
    bank = make_chain_bank(params, crouch, flight, landing)
    bank.save(Path(out_dir))
    done = int(json.loads((crouch / "meta.json").read_text())["timesteps"])
    leg = params.finetune_leg("pushoff")
    args = (resume, num_envs, progress, bank.states, crouch)
    return _train_leg("pushoff", leg, Path(out_dir), done + timesteps, seed + 2, *args, repeat=True)


def _train_leg(
    phase: str,
    params: Params,
    out_dir: Path,
    total_timesteps: int,
    seed: int,
    resume: bool,
    num_envs: int | None,
    progress: Any,
    start_bank: np.ndarray | None,
    init_from: Path | None,
    *,
    repeat: bool = False,
    robust_leg: bool = False,
    handover: bool = False,
    val_bank: np.ndarray | None = None,
    extra_meta: dict[str, Any] | None = None,
    log_std: float | None = None,
    keep_best: KeepBest | None = None,
) -> dict[str, Any]:
    """One PPO run to ``total_timesteps`` into ``out_dir``: from ``out_dir/checkpoint`` (resume),
    else from the expert in ``init_from`` (its weights, normalisation statistics, curve and step
    counter; with ``log_std``, its exploration log std reset to that), else from scratch. ``repeat``:
    the push-off's repeat leg (its hash names ``repeat``); ``robust_leg``: a leg of the robust chain
    (its hash names ``robust``; ``handover``: its hand-over leg); ``extra_meta``: more keys for the
    expert's meta (a race's record); ``keep_best``: the selection to keep the best policy by, in place
    of ``train.select``'s."""
    configure_torch()
    out_dir.mkdir(parents=True, exist_ok=True)
    ckpt = out_dir / "checkpoint"
    ppo = params.train.ppo
    meta = {
        "phase": phase,
        "seed": seed,
        "params_hash": params_hash(params, phase, repeat=repeat, robust_leg=robust_leg, handover=handover),
        "total_timesteps": total_timesteps,
        "sb3_algo": "PPO",
        "num_envs": num_envs or params.env.num_envs,
        "heading_frame": params.phase(phase).heading_frame,
        **(extra_meta or {}),
    }
    venv = make_train_env(params, phase, seed, num_envs, start_bank)
    rows: list[dict[str, Any]] = []
    wall_offset = 0.0
    resumed = False
    if resume and (ckpt / "model.zip").exists():
        old = json.loads((ckpt / "meta.json").read_text())
        if old.get("params_hash") != meta["params_hash"]:
            raise JumpError(f"checkpoint in {ckpt} was made with other params; train without --resume")
        model, venv, rows, wall_offset, done = resume_run(ckpt, venv)
        resumed = True
    elif init_from is not None:
        old = json.loads((init_from / "meta.json").read_text())
        if isinstance(venv, VecNormalize) and (init_from / "vecnormalize.pkl").exists():
            stats = VecNormalize.load(str(init_from / "vecnormalize.pkl"), venv.venv)
            venv.obs_rms, venv.ret_rms = stats.obs_rms, stats.ret_rms
        model = PPO.load(init_from / "model.zip", env=venv, device="cpu")
        if log_std is not None:  # wider exploration from here (robust.flight.log_std)
            model.policy.log_std.data.fill_(log_std)
        model.set_random_seed(seed)
        rows = read_curve(init_from / "curve.csv")
        wall_offset = read_wall_s(init_from)
        done = int(old["timesteps"])
        meta["finetune_from_timesteps"] = done
    else:
        model = make_ppo(venv, ppo, seed)
        done = 0
    from stable_baselines3.common.logger import configure

    model.set_logger(configure(str(out_dir / "sb3_log"), ["csv"]))
    sel = params.train.select
    best = keep_best
    if best is None and sel is not None and phase in sel.phases:
        vb = val_bank if val_bank is not None else start_bank
        best = BestOnValidation(phase, params, sel, vb, params.phase(phase).heading_frame)
    if best is not None and resumed:
        best.load_state(ckpt)
    cb = CurveLogger(
        out_dir=out_dir,
        rows=rows,
        wall_offset=wall_offset,
        checkpoint_every=params.train.checkpoint_every,
        meta=meta,
        progress=progress,
        extra=best.save_state if best is not None else None,
    )
    remaining = total_timesteps - done
    if remaining > 0:
        # the selection scores before the checkpoint is written (so a checkpoint holds its score),
        # on 1 thread
        cbs = [*([best] if best else []), cb, UpdateThreads(ppo.update_threads)]
        model.learn(remaining, callback=cbs, reset_num_timesteps=done == 0)
    if best is not None:
        best.check()  # the last policy competes too
        meta["selected"] = best.restore()
    meta = {**meta, "timesteps": int(model.num_timesteps)}
    wall = cb.wall()

    def write(d: Path) -> None:
        save_expert_files(d, model, meta, rows, wall)

    finish_run(out_dir, write)  # the finished expert: files replaced whole, the checkpoint dropped
    return {**meta, "wall_s": round(wall, 2)}


#: the env seed of each robust leg is ``seed + ROBUST_SEED_OFFSET[phase]``: streams no other leg draws
#: (base ``seed``, fine-tune ``seed + 1``, repeat ``seed + 2``, race winners ``s + 3``); ``handover``:
#: the push-off's hand-over leg
ROBUST_SEED_OFFSET = {"pushoff": 4, "flight": 5, "landing": 6, "handover": 7}
#: with a hand-over leg, the push-off's robust leg (the one the flight's bank comes from) is kept in
#: ``<chain>/pushoff/HANDOVER_BASE``, the push-off that goes on from it in ``<chain>/pushoff``
HANDOVER_BASE = "robust"


def copy_expert(src: Path, dst: Path) -> None:
    """Copy the finished expert in ``src`` (every file: model, normalisation, meta, curve, start bank,
    its ``base/`` and ``race/`` records) into ``dst``, replacing what was there; never a checkpoint."""
    if not (src / "model.zip").is_file():
        raise JumpError(f"no trained expert at {src} (model.zip missing)")
    tmp = dst.with_name(dst.name + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    shutil.copytree(src, tmp, ignore=shutil.ignore_patterns("checkpoint"))
    shutil.rmtree(dst, ignore_errors=True)
    tmp.rename(dst)  # whole or not at all: a crash leaves the old folder or the new one


def _drop_stale_checkpoint(out_dir: Path, want_hash: str) -> None:
    """Remove ``out_dir/checkpoint`` when it was made with other params (hash): the leg starts again."""
    ck = out_dir / "checkpoint" / "meta.json"
    if ck.exists() and json.loads(ck.read_text()).get("params_hash") != want_hash:
        shutil.rmtree(out_dir / "checkpoint")


def _offset_progress(progress: Any, done: int) -> Any:
    """``progress`` fed this leg's steps, not the counter of the expert it goes on from."""
    return lambda steps, row: progress(steps - done, row)


def train_robust_chain(
    params: Params,
    nominal: Path,
    out_dir: Path,
    *,
    seed: int = 0,
    resume: bool = False,
    num_envs: int | None = None,
    progress: Any = None,
) -> dict[str, dict[str, Any]]:
    """The robust chain (``params.robust``; issue 20) as a curriculum on the nominal chain in
    ``nominal`` (its ``pushoff/``, ``flight/``, ``landing/``), written to ``out_dir/<phase>``.

    With ``robust.scale_max`` > 0, PPO goes on from each nominal expert in chain order for
    ``robust.timesteps_<profile>`` more steps, each leg keeping its best on validation
    (``train.select``) like the nominal one:

    - push-off (its fine-tune settings): from its crouches with Table 2 errors x U(0, ``scale_max``)
      only. With a ``repeat.chain_fraction`` share of the *nominal* chain's 3 -> 1 hand-overs in the
      mix, hard switching lost the later jumps (five jumps 0.58-0.62 against 0.84-0.90; those are
      not the hand-overs of this chain's landing; docs/experiments.md 2026-12-18 session 32);
    - flight: from that push-off's takeoffs of those disturbed crouches;
    - landing: from those flights' touchdowns;
    - with ``robust.handover_timesteps_<profile>`` > 0, the push-off once more (its hand-over leg,
      :func:`_train_handover_leg`): from the push-off above (kept in ``pushoff/robust/``) with a
      ``repeat.chain_fraction`` share of its starts this chain's own 3 -> 1 hand-overs, into ``pushoff/``.

    Trained from scratch on the wide starts the landing never learned to settle (docs/experiments.md
    2026-12-18); going on from the nominal chain it keeps its nominal skill. With ``scale_max`` 0
    the nominal experts are copied (:func:`copy_expert`): the paper's chain. With ``robust.draws`` > 1,
    :func:`_train_draws`: that many whole chains, the best on the chain's validation starts kept.
    ``progress(phase)``, when given, returns the progress callback of that leg. Returns each phase's
    meta."""
    nominal, out_dir = Path(nominal), Path(out_dir)
    rob = params.robust
    if rob is None or rob.scale_max <= 0:
        for phase in PHASES:
            copy_expert(nominal / phase, out_dir / phase)
        return {ph: json.loads((out_dir / ph / "meta.json").read_text()) for ph in PHASES}
    for phase in PHASES:
        if not (nominal / phase / "model.zip").is_file():
            raise JumpError(f"the robust chain goes on from the nominal one: no {phase} expert in {nominal}")
    if rob.draws > 1:
        return _train_draws(params, nominal, out_dir, seed, resume, num_envs, progress)
    return _train_one_chain(params, nominal, out_dir, seed, resume, num_envs, progress)


#: with ``robust.draws`` > 1, draw ``s`` of the robust chain is trained in ``<chain>/DRAWS_DIR/seed_<s>``
DRAWS_DIR = "draws"


def draw_seeds(params: Params, seed: int) -> list[int]:
    """The training seeds of the robust chain's draws for training seed ``seed`` (``robust.draws``):
    ``seed``, then ``robust.draw_stride`` apart."""
    rob = params.robust
    n, stride = (1, 1) if rob is None else (rob.draws, rob.draw_stride)
    return [seed + k * stride for k in range(n)]


def _train_draws(
    params: Params,
    nominal: Path,
    out_dir: Path,
    seed: int,
    resume: bool,
    num_envs: int | None,
    progress: Any,
) -> dict[str, dict[str, Any]]:
    """``robust.draws`` whole robust chains (:func:`_train_one_chain`), training seeds
    :func:`draw_seeds`, each into ``out_dir/draws/seed_<s>`` (kept; a complete one is not rerun on
    resume), judged on the chain (:func:`_chain_figures`: ``robust.handover_race``'s validation seed,
    hard switching, its nominal cycles + one Table 2 cycle; with a hand-over leg, the figures its race
    already measured for its winner). The best draw (a tie: the first) is copied into
    ``out_dir/<phase>``, each phase's meta with ``chain_draws`` (every draw's figures, the winner).
    With ``robust.draw_stop_cycles`` no draw is trained after one whose validation chains complete
    their nominal cycles at least that often (``draws`` is the cap; the record names the rule).
    Session 60: the three draws of training seeds 0 / 1 / 2 ranked on those figures as on fresh
    evaluation seeds. Returns the winner's metas."""
    runs: list[dict[str, Any]] = []
    stop = params.robust.draw_stop_cycles
    for s in draw_seeds(params, seed):
        if stop is not None and runs and max(r["nominal_cycles_success"] for r in runs) >= stop:
            break  # a draw is good enough already (robust.draw_stop_cycles)
        d = out_dir / DRAWS_DIR / f"seed_{s}"
        metas = _train_one_chain(params, nominal, d, s, resume, num_envs, progress)
        race = metas["pushoff"].get("handover_race")
        if race is not None:
            fig = next(r for r in race["runs"] if r["seed"] == race["winner"])
            fig = {k: fig[k] for k in ("nominal_cycles_success", "table2_success", "score")}
        else:
            fig = _chain_figures(params, {k: load_expert(d / ph) for k, ph in enumerate(PHASES, 1)})
        runs.append({"seed": s, **fig})
    win = max(range(len(runs)), key=lambda i: (runs[i]["score"], -i))
    src = out_dir / DRAWS_DIR / f"seed_{runs[win]['seed']}"
    record = {"draws": runs, "winner": runs[win]["seed"]}
    if stop is not None:
        record["stop_cycles"] = stop
    metas = {}
    for phase in PHASES:
        copy_expert(src / phase, out_dir / phase)
        meta = {**json.loads((src / phase / "meta.json").read_text()), "chain_draws": record}
        tmp = out_dir / phase / "meta.json.tmp"
        tmp.write_text(json.dumps(meta, indent=2) + "\n")
        tmp.replace(out_dir / phase / "meta.json")
        metas[phase] = meta
    return metas


def _train_one_chain(
    params: Params,
    nominal: Path,
    out_dir: Path,
    seed: int,
    resume: bool,
    num_envs: int | None,
    progress: Any,
) -> dict[str, dict[str, Any]]:
    """One robust chain, training seed ``seed``, into ``out_dir/<phase>`` (:func:`train_robust_chain`)."""
    rob = params.robust
    metas: dict[str, dict[str, Any]] = {}
    handover = params.handover_budget()
    #: where each leg's expert goes; the flight's bank comes from the push-off's robust leg
    legs = {ph: out_dir / ph for ph in PHASES}
    if handover > 0:
        legs["pushoff"] = out_dir / "pushoff" / HANDOVER_BASE
    for phase in PHASES:
        src, dst = nominal / phase, legs[phase]
        done = int(json.loads((src / "meta.json").read_text())["timesteps"])
        total = done + params.robust_budget(phase)
        leg = params.robust_leg(phase)
        if resume and _complete(dst, leg, phase, total, robust_leg=True):
            metas[phase] = json.loads((dst / "meta.json").read_text())
            continue
        _drop_stale_checkpoint(dst, params_hash(leg, phase, robust_leg=True))
        bank = val = None  # the push-off: its disturbed crouches
        if phase in PREVIOUS_PHASE:
            made = make_bank(phase, params, legs[PREVIOUS_PHASE[phase]])
            made.save(dst)
            bank = made.states
            val = made.chain_states if made.chain_states is not None else made.states
        cb = _offset_progress(progress(phase), done) if progress is not None else None
        metas[phase] = _train_leg(
            phase,
            leg,
            dst,
            total,
            seed + ROBUST_SEED_OFFSET[phase],
            resume,
            num_envs,
            cb,
            bank,
            src,
            robust_leg=True,
            val_bank=val,
            extra_meta={"robust_from": str(src)},
            log_std=rob.flight.log_std if phase == "flight" and rob.flight is not None else None,
        )
    if handover > 0:
        cb = progress("pushoff") if progress is not None else None
        metas["pushoff"] = _train_handover_leg(params, out_dir, handover, seed, resume, num_envs, cb)
    return metas


def handover_seeds(params: Params, seed: int) -> list[int]:
    """The env seeds of the hand-over leg's candidates for training seed ``seed``
    (``robust.handover_race``): ``seed + 7``, then ``stride`` apart."""
    race = params.robust.handover_race if params.robust is not None else None
    n, stride = (1, 1) if race is None else (race.seeds, race.stride)
    return [seed + ROBUST_SEED_OFFSET["handover"] + k * stride for k in range(n)]


def _judge_handover(params: Params, pushoff: Path, out_dir: Path) -> dict[str, float]:
    """The chain's figures (:func:`_chain_figures`) with the push-off in ``pushoff`` and ``out_dir``'s
    flight and landing."""
    dirs = {1: pushoff, 2: out_dir / "flight", 3: out_dir / "landing"}
    return _chain_figures(params, {k: load_expert(d) for k, d in dirs.items()})


def _chain_figures(params: Params, experts: dict[int, Any]) -> dict[str, float]:
    """The chain's figures with ``experts`` ({1: push-off, 2: flight, 3: landing}, hard switching;
    ``robust.handover_race``): ``cycles`` nominal jump cycles, one Table 2 cycle, and their sum, the
    ``score`` the race picks by."""
    from pipeline.experts.chain import chain_success
    from pipeline.task.disturbance import Disturbance

    race = params.robust.handover_race
    kw = {"episodes": race.episodes, "seed": race.seed}
    cycles = chain_success(experts, params, cycles=race.cycles, **kw)
    table2 = chain_success(experts, params, disturbance=Disturbance.table2(1.0), **kw)
    return {"nominal_cycles_success": cycles, "table2_success": table2, "score": cycles + table2}


def _train_handover_leg(
    params: Params,
    out_dir: Path,
    timesteps: int,
    seed: int,
    resume: bool,
    num_envs: int | None,
    progress: Any,
) -> dict[str, Any]:
    """The robust chain's last leg: PPO goes on from the push-off of ``out_dir/pushoff/robust`` for
    ``timesteps`` more steps (its fine-tune settings, Table 2 x U(0, ``scale_max``) crouches) with a
    ``repeat.chain_fraction`` share of its starts the 3 -> 1 hand-overs of this chain (that push-off,
    ``out_dir/flight``, ``out_dir/landing``; the bank saved beside each run), once per env seed of
    :func:`handover_seeds` into ``out_dir/pushoff/handover/seed_<s>`` (kept; a complete one is not
    rerun on resume). Each run is judged as the chain's push-off (:func:`_judge_handover`) and the
    best one's files go into ``out_dir/pushoff``, its meta with ``handover_race`` (the settings, every
    run's figures, the winner). With ``robust.handover_race.every`` each run keeps its best on the chain
    while it trains (:class:`BestOnChain`, its start included). Returns that meta."""
    if params.repeat is None:
        raise JumpError("robust.handover_timesteps needs params.yaml's 'repeat' block (its chain_fraction)")
    race = asdict(params.robust.handover_race)
    if race["every"] is None:  # off: the record of a race from before the option reads the same
        del race["every"]
    base, dst = out_dir / "pushoff" / HANDOVER_BASE, out_dir / "pushoff"
    done = int(json.loads((base / "meta.json").read_text())["timesteps"])
    total = done + timesteps
    leg = params.robust_leg("pushoff")
    flags = {"repeat": True, "robust_leg": True, "handover": True}
    if resume and _complete(dst, leg, "pushoff", total, **flags):
        m = json.loads((dst / "meta.json").read_text())
        if (m.get("handover_race") or {}).get("settings") == race:
            return m
    bank = None
    runs: list[dict[str, Any]] = []
    for s in handover_seeds(params, seed):
        d = dst / "handover" / f"seed_{s}"
        if not (resume and _complete(d, leg, "pushoff", total, **flags)):
            _drop_stale_checkpoint(d, params_hash(leg, "pushoff", **flags))
            if bank is None:
                bank = make_chain_bank(params, base, out_dir / "flight", out_dir / "landing")
            bank.save(d)
            cb = _offset_progress(progress, done) if progress is not None else None
            extra = {
                "robust_from": str(base),
                "handovers_of": [str(base), str(out_dir / "flight"), str(out_dir / "landing")],
            }
            args = (resume, num_envs, cb, bank.states, base)
            keep = None
            if params.robust.handover_race.every is not None:
                rest = {2: load_expert(out_dir / "flight"), 3: load_expert(out_dir / "landing")}
                keep = BestOnChain(params, rest, leg.phase("pushoff").heading_frame)
            _train_leg("pushoff", leg, d, total, s, *args, **flags, extra_meta=extra, keep_best=keep)
        runs.append({"seed": s, **_judge_handover(params, d, out_dir)})
    win = max(range(len(runs)), key=lambda i: (runs[i]["score"], -i))
    src = dst / "handover" / f"seed_{runs[win]['seed']}"
    meta = json.loads((src / "meta.json").read_text())
    meta["handover_race"] = {"settings": race, "runs": runs, "winner": runs[win]["seed"]}
    (dst / "meta.json").unlink(missing_ok=True)  # a crash below leaves no complete-looking expert

    def write(tmp: Path) -> None:
        for f in src.iterdir():
            if f.is_file() and f.name != "meta.json":
                shutil.copy2(f, tmp / f.name)
        (tmp / "meta.json").write_text(json.dumps(meta, indent=2) + "\n")

    write_into(dst, write)
    return meta
