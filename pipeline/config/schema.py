"""The typed sections of ``params.yaml``: one frozen dataclass per block, with the few training
procedures that read them (:meth:`Params.budget`, :meth:`Params.finetune_leg`, ...). Parsing and
validation are in :mod:`pipeline.config.load`."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, ClassVar

from pipeline.config.names import CORRECTOR_WINDOWS, SEARCH_SCORES, VARIANTS, check_phase, check_windows
from pipeline.errors import ConfigError


@dataclass(frozen=True)
class FallConfig:
    min_top_height: float
    max_tilt_deg: float
    min_knee_height: float


@dataclass(frozen=True)
class BlowupConfig:
    max_abs_qvel: float


@dataclass(frozen=True)
class EnvConfig:
    num_envs: int
    control_dt: float
    nthread: int
    fall: FallConfig
    blowup: BlowupConfig
    foot_contact_eps: float


@dataclass(frozen=True)
class Targets:
    """Phase targets of Table 1: P_dh, R_dh, F_dh (m; ``None`` drops the component), theta_d (6)."""

    top_height: float | None
    body_length: float | None
    foot_height: float | None
    joint_angles: tuple[float, ...]


@dataclass(frozen=True)
class InitConfig:
    """Initial-state randomisation of a phase episode (ranges are [low, high]).

    With ``from_expert`` (the previous phase's expert folder), a start state is one of the states
    that expert actually hands over in (push-off -> its takeoffs; flight -> its states at the 2 -> 3
    switch), plus the ``*_noise`` perturbations; ``squat``, the offsets, ``vz`` and
    ``foot_clearance`` are then unused. This keeps joint speeds, base rates and angular momentum
    correlated as they really are, which independent per-dimension sampling does not.

    With ``joint_vel_noise_keeps_angmom`` (extension, for starts in the air) the joint-speed noise
    is internal motion: the base angular velocity is corrected so that the robot's angular momentum
    about its CoM is what it was without that noise (in the air nothing the joints do changes it).
    ``base_ang_vel_noise`` still perturbs the angular momentum on purpose.

    ``from_expert_noise`` (extension, landing) says where the previous expert flies from when it
    makes the start states: true, from its own training starts (takeoffs plus the flight's
    ``*_noise``: wider touchdowns than the chain ever hands over, a robustness margin); false, from
    exactly the push-off expert's takeoffs, as in the composed chain. ``jump eval-expert landing``
    reports both (the ``chain`` figures are the second).
    """

    #: the symmetric noise ranges (rad, m/s, rad/s) added to a start
    NOISE_FIELDS: ClassVar[tuple[str, ...]] = (
        "joint_noise",
        "base_angle_noise",
        "base_lin_vel_noise",
        "base_ang_vel_noise",
        "joint_vel_noise",
    )

    squat: tuple[float, float]
    joint_offset: tuple[float, ...]
    joint_noise: float
    base_angle_noise: float
    base_lin_vel_noise: float
    base_ang_vel_noise: float
    joint_vel_noise: float
    joint_vel_offset: tuple[float, ...]
    vz: tuple[float, float]
    foot_clearance: tuple[float, float]
    from_expert: str | None = None
    joint_vel_noise_keeps_angmom: bool = False
    from_expert_noise: bool = True

    def without_noise(self) -> InitConfig:
        """The same starts with every ``*_noise`` range set to 0."""
        return dataclasses.replace(self, **dict.fromkeys(self.NOISE_FIELDS, 0.0))


@dataclass(frozen=True)
class SettleConfig:
    max_speed: float
    max_tilt_deg: float
    max_foot_lift: float  # m: after touchdown, the foot higher than this = a hop (ends the episode)
    #: extension (issue 20): settled also needs the knee bent at least this much (rad; the
    #: push-off's crouches bend it 0.3-1.2), so the landing ends ready to jump. None: any knee
    min_knee: float | None = None

    def __post_init__(self) -> None:
        if self.min_knee is not None and not self.min_knee > 0:
            raise ConfigError(f"params.yaml: 'settle.min_knee' must be > 0 rad or null, got {self.min_knee}")


@dataclass(frozen=True)
class FinetuneConfig:
    """Extension (a two-step curriculum): after its own budget, PPO continues the expert for
    ``timesteps_<profile>`` more steps with these phase settings in place of the phase's own
    (weights, normalisation statistics and the curve carry on). Push-off uses it for the takeoff
    angular-momentum cut: trained with the cut from scratch, the apex spreads; switched on once
    the expert jumps precisely, the apex stays precise."""

    timesteps_smoke: int
    timesteps_full: int
    end_bonus_angmom_cut: float
    end_bonus_angmom_free: float
    end_bonus_angmom_full: float
    omega: dict[str, float] | None = None  # kernel widths in place of the phase's (null: the same)


@dataclass(frozen=True)
class PhaseConfig:
    max_steps: int
    targets: Targets
    ballistic_height: bool
    end_bonus: bool
    posture_roll_pitch: float
    velocity_z: bool
    calm_joint_vel: float
    calm_spin: float
    heading_frame: bool  # the expert sees S.heading_frame(state) (velocities in its heading frame)
    success_bonus: float
    omega: dict[str, float]
    weights: dict[str, float]
    init: InitConfig
    settle: SettleConfig | None = None
    #: extension (push-off): the takeoff's end bonus is cut by this fraction times
    #: clip((|L_xy| - free) / (full - free), 0, 1), L_xy the horizontal angular momentum at takeoff
    end_bonus_angmom_cut: float = 0.0
    end_bonus_angmom_free: float = 0.0  # kg m^2/s
    end_bonus_angmom_full: float = 1.5  # kg m^2/s
    finetune: FinetuneConfig | None = None
    #: extension (flight; issue 20): r_c scores the foot against the capture point
    #: CoM_xy + v_CoM,xy sqrt(z_CoM / g) instead of the CoM itself: the foot placed where it stops
    #: the drift the takeoff carries (a hopper's foot placement), not merely under the CoM
    capture_point: bool = False
    #: extension (push-off; issue 20): r_v adds this times the CoM's horizontal velocity^2 to the
    #: base's. The base leaves nearly still (vx -0.07 m/s) while the CoM carries the leg's swing
    #: (-0.23 m/s), the drift that lands the foot 0.22 m behind its takeoff (docs/experiments.md,
    #: session 53); the CoM alone is exploited (torso flung forward), so both are scored. 0: base only
    velocity_com: float = 0.0


@dataclass(frozen=True)
class SuccessConfig:
    pushoff_max_tilt_deg: float
    flight_max_tilt_deg: float


@dataclass(frozen=True)
class PhasesConfig:
    pushoff: PhaseConfig
    flight: PhaseConfig
    landing: PhaseConfig
    success: SuccessConfig


@dataclass(frozen=True)
class BenchConfig:
    env_steps: int
    raw_steps: int
    dummyvec_steps: int


@dataclass(frozen=True)
class PPOCore:
    """The hyperparameters passed to ``stable_baselines3.PPO`` as they are (:meth:`sb3_kwargs`)."""

    n_steps: int
    batch_size: int
    n_epochs: int
    learning_rate: float
    gamma: float
    gae_lambda: float
    clip_range: float
    ent_coef: float
    vf_coef: float
    max_grad_norm: float
    #: torch threads during the gradient update (collection always runs on 1: its 100-row
    #: inferences sit between MuJoCo's batch steps, whose 2 threads a second torch thread contends).
    #: Not an SB3 argument; a different count sums in another order, so it is part of the run.
    update_threads: int = field(default=1, kw_only=True)

    def sb3_kwargs(self) -> dict[str, Any]:
        return {
            f.name: getattr(self, f.name) for f in dataclasses.fields(PPOCore) if f.name != "update_threads"
        }


@dataclass(frozen=True)
class PPOConfig(PPOCore):
    """The experts' PPO: :class:`PPOCore` plus the network and the obs/reward normalisation."""

    net_arch: tuple[int, ...]
    log_std_init: float
    norm_obs: bool
    norm_reward: bool


@dataclass(frozen=True)
class PhaseBudget:
    pushoff: int
    flight: int
    landing: int


@dataclass(frozen=True)
class TimestepsConfig:
    smoke: PhaseBudget
    full: PhaseBudget


@dataclass(frozen=True)
class SelectConfig:
    """Keep the best policy on a validation start set (the RL Zoo's practice; issue 20): every
    ``every`` PPO updates, the deterministic policy of a phase in ``phases`` runs ``episodes``
    episodes (one per env) from starts of seed ``seed`` (a stream no training or evaluation uses;
    flight and landing: the chain's hand-overs in the expert's bank); the expert written at the end
    of a training leg is the one with the highest validation success there. Training itself is
    unchanged (the validation draws nothing from its generators)."""

    phases: tuple[str, ...] = ()
    every: int = 20
    episodes: int = 100
    seed: int = 4000


@dataclass(frozen=True)
class RaceConfig:
    """Race the training seeds (issue 20, deliverable 4): a phase in ``phases`` is trained with
    ``seeds`` training seeds (``seed``, ``seed + stride``, ``seed + 2 * stride``, ...) for
    ``timesteps_<profile>`` steps each, every run keeping its best policy on the validation starts
    (:class:`SelectConfig`, which must list the phase); only the run with the highest validation
    success goes on to the phase's budget (env seed ``its seed + 3``). The RL Zoo's "several runs
    judged on a validation set", at the price of ``seeds - 1`` short runs."""

    phases: tuple[str, ...] = ()
    seeds: int = 3
    stride: int = 1000
    timesteps_smoke: int = 6400
    timesteps_full: int = 2_000_000

    def __post_init__(self) -> None:
        if self.seeds < 1:
            raise ConfigError(f"params.yaml: 'train.race.seeds' must be >= 1, got {self.seeds}")
        if self.stride < 1:
            raise ConfigError(f"params.yaml: 'train.race.stride' must be >= 1, got {self.stride}")
        if min(self.timesteps_smoke, self.timesteps_full) <= 0:
            raise ConfigError("params.yaml: 'train.race.timesteps_*' must be > 0")


@dataclass(frozen=True)
class TrainConfig:
    ppo: PPOConfig
    checkpoint_every: int
    timesteps: TimestepsConfig
    # a folder with pushoff/, flight/, landing/ experts (e.g. models/release): each expert goes on
    # from that one's weights for its budget (+ fine-tune) instead of starting from scratch
    warm_start: str | None = None
    select: SelectConfig | None = None
    race: RaceConfig | None = None

    def raced(self, phase: str) -> bool:
        """``phase`` is trained by a race of seeds (:class:`RaceConfig`). Not with ``warm_start``:
        that run goes on from a given expert, there is no draw of a fresh start to race."""
        return self.race is not None and phase in self.race.phases and not self.warm_start


@dataclass(frozen=True)
class RepeatConfig:
    """Repeated jumping (extension, ``pipeline/experts/banks.py: make_chain_bank``): the push-off expert goes
    on from the crouch-trained one (``models/experts/pushoff_crouch``) for ``timesteps_<profile>``
    more steps with its fine-tune settings, a ``chain_fraction`` of its starts drawn from the
    chain's 3 -> 1 hand-overs (the landing expert's states when the settle guard fires, grounded,
    plus the push-off's ``init.*_noise``) and the rest from its crouches."""

    chain_fraction: float
    timesteps_smoke: int
    timesteps_full: int
    #: the bank's chain runs this many jump cycles and keeps every 3 -> 1 hand-over (1: the first)
    bank_cycles: int = 1

    def __post_init__(self) -> None:
        if not 0.0 <= self.chain_fraction <= 1.0:
            raise ConfigError(
                f"params.yaml: 'repeat.chain_fraction' must be in [0, 1], got {self.chain_fraction}"
            )
        if self.bank_cycles < 1:
            raise ConfigError(f"params.yaml: 'repeat.bank_cycles' must be >= 1, got {self.bank_cycles}")


@dataclass(frozen=True)
class HandoverRaceConfig:
    """How the robust chain's hand-over leg is chosen (:class:`RobustConfig`): the leg is trained
    ``seeds`` times, env seeds ``seed + 7``, ``seed + 7 + stride``, ..., each to the leg's whole budget,
    and the chain judges them: with each candidate as its push-off (the chain's flight and landing,
    hard switching), ``episodes`` envs of evaluation seed ``seed`` run ``cycles`` nominal jump cycles
    and one Table 2 cycle; the candidate with the highest sum of the two success rates (a tie: the
    first) is the push-off. One draw in three of this leg lost the later jumps (docs/experiments.md
    2026-12-22, session 44), and no selection on the push-off's own success sees them. ``seed`` is a
    start stream no other stage draws (the matrix 1-3, the sweep 4-5, the expert bars 1000-3000,
    ``train.select`` 4000).

    ``every`` (updates; None: off): each run is also judged that way while it trains, its start (the
    robust leg it goes on from) first and every ``every`` PPO updates after, and the best policy it
    passes is the run's expert (:class:`pipeline.experts.train.BestOnChain`), so that a run which
    loses the later jumps late, or from its first update, hands on what it had."""

    seeds: int = 1
    stride: int = 1000
    episodes: int = 100
    seed: int = 6000
    cycles: int = 5
    every: int | None = None

    def __post_init__(self) -> None:
        for name in ("seeds", "stride", "episodes", "cycles"):
            if getattr(self, name) < 1:
                raise ConfigError(
                    f"params.yaml: 'robust.handover_race.{name}' must be >= 1, got {getattr(self, name)}"
                )
        if self.every is not None and self.every < 1:
            msg = f"params.yaml: 'robust.handover_race.every' must be >= 1 or null, got {self.every}"
            raise ConfigError(msg)


@dataclass(frozen=True)
class RobustFlightConfig:
    """The robust chain's flight leg placing the foot ahead (issue 20, deliverable 2; extension): r_c
    scores the foot against the capture point (``capture_point``), with its own kernel ``omega_c`` and
    weight ``weight_c``, a looser posture (``posture_roll_pitch``), the leg's own success bar
    ``max_tilt_deg`` (its validation selection; the experts' report keeps ``phases.success``), and PPO's
    exploration log std reset to ``log_std`` when the leg starts (the released flight's is ~-2.9: it
    does not find the tuck-and-swing that brings the foot forward). None: the flight's own value.
    Probe: docs/experiments.md session 49 (Table 2, hard switching, +0.065 +- 0.018 paired).

    ``keep_last``: the leg keeps its last policy instead of its best on ``train.select``'s validation
    (the nominal flight keeps its selection). Under the 25 deg bar that validation sits at 1.0 from
    the leg's first updates, so the best is the first of many ties: on training seed 0 it kept step
    4.9M of 8M, a flight that does not yet place the foot, and five jumps fell to 0.04
    (docs/experiments.md session 60)."""

    capture_point: bool = True
    omega_c: float | None = None
    weight_c: float | None = None
    posture_roll_pitch: float | None = None
    max_tilt_deg: float | None = None
    log_std: float | None = None
    keep_last: bool = False

    def __post_init__(self) -> None:
        for k in ("omega_c", "weight_c", "posture_roll_pitch", "max_tilt_deg"):
            v = getattr(self, k)
            if v is not None and not v > 0:
                raise ConfigError(f"params.yaml: 'robust.flight.{k}' must be > 0 or null, got {v}")


@dataclass(frozen=True)
class RobustConfig:
    """Robust experts (issue 20; extension): Table 2 errors x U(0, ``scale_max``) on the push-off's
    crouches (``pipeline.task.disturbance``). In ``dvc repro`` the nominal legs train on them from the
    start. ``jump train-robust`` (``pipeline.experts.train.train_robust_chain`` -> ``models/chain``) is
    the curriculum: PPO goes on from each nominal expert for ``timesteps_<profile>`` more steps, the
    push-off from those crouches, the flight from that push-off's takeoffs, the landing from those
    flights' touchdowns. ``scale_max`` 0: the paper's nominal chain."""

    scale_max: float = 0.0
    timesteps_smoke: PhaseBudget = PhaseBudget(pushoff=6400, flight=6400, landing=6400)
    timesteps_full: PhaseBudget = PhaseBudget(pushoff=1_500_000, flight=2_000_000, landing=4_000_000)
    #: a fourth leg (0: none): after the landing's, the push-off goes on for this many steps from its
    #: robust leg with a ``repeat.chain_fraction`` share of its starts this chain's own 3 -> 1 hand-overs
    #: (a push-off that never met the hand-overs of a retrained landing lost the later jumps,
    #: docs/experiments.md sessions 40 and 44)
    handover_timesteps_smoke: int = 0
    handover_timesteps_full: int = 0
    #: how that leg is chosen: several training seeds judged on the chain's five jumps and Table 2
    handover_race: HandoverRaceConfig = HandoverRaceConfig()
    #: the landing leg's ``settle.min_knee`` (rad; None: the landing's own): settled needs the knee
    #: bent at least this, so the leg keeps its hand-over crouched for the next push-off while it
    #: learns the disturbed touchdowns (:meth:`Params.robust_leg`; docs/experiments.md session 46)
    landing_min_knee: float | None = None
    #: the landing leg's ``settle.max_speed`` (m/s; None: the landing's own): it ends its window slower, so
    #: the 3 -> 1 guard hands the next push-off a robot nearer rest (:meth:`Params.robust_leg`;
    #: docs/experiments.md session 50)
    landing_max_speed: float | None = None
    #: the flight leg's foot placement (None: the flight's fine-tune as it is); :class:`RobustFlightConfig`
    flight: RobustFlightConfig | None = None
    #: whole robust chains trained (1: one), training seeds ``seed``, ``seed + draw_stride``, ...; the one
    #: with the best chain figures on ``handover_race``'s validation starts is the chain
    #: (:func:`pipeline.experts.train.train_robust_chain`; the RL Zoo's several runs judged on a
    #: validation set, issue 20 deliverable 4). Not in any leg's hash: a draw is the recipe's own leg
    #: with another seed
    draws: int = 1
    draw_stride: int = 1
    #: stop drawing once a draw's validation chains (``handover_race``'s seed) complete five nominal cycles
    #: (``handover_race.cycles``) at least this often (None: train all ``draws``): ``draws`` is then the cap.
    #: Session 62: of eight draws the three at 0.96-1.00 there gave five jumps 0.95-0.99 on fresh seeds, the
    #: other five (0.21-0.90) 0.20-0.85. Not in any leg's hash either
    draw_stop_cycles: float | None = None
    #: the push-off's robust and hand-over legs score r_v's error as |v_base,xy|^2 + this x |v_CoM,xy|^2
    #: (their ``phases.pushoff.velocity_com``; None: the phase's own): the nominal push-off keeps its
    #: reward, so ``dvc repro`` goes on from the same nominal chain (:meth:`Params.robust_leg`;
    #: docs/experiments.md session 56)
    pushoff_velocity_com: float | None = None

    def __post_init__(self) -> None:
        if self.scale_max < 0:
            raise ConfigError(f"params.yaml: 'robust.scale_max' must be >= 0, got {self.scale_max}")
        for prof in ("smoke", "full"):
            n = getattr(self, f"handover_timesteps_{prof}")
            if n < 0:
                raise ConfigError(f"params.yaml: 'robust.handover_timesteps_{prof}' must be >= 0, got {n}")
            for ph in ("pushoff", "flight", "landing"):
                n = getattr(getattr(self, f"timesteps_{prof}"), ph)
                if n <= 0:
                    raise ConfigError(f"params.yaml: 'robust.timesteps_{prof}.{ph}' must be > 0, got {n}")
        for name in ("draws", "draw_stride"):
            if getattr(self, name) < 1:
                raise ConfigError(f"params.yaml: 'robust.{name}' must be >= 1, got {getattr(self, name)}")
        if self.draw_stop_cycles is not None and not 0.0 <= self.draw_stop_cycles <= 1.0:
            v = self.draw_stop_cycles
            raise ConfigError(f"params.yaml: 'robust.draw_stop_cycles' must be in [0, 1] or null, got {v}")
        if self.landing_min_knee is not None and not self.landing_min_knee > 0:
            raise ConfigError(
                f"params.yaml: 'robust.landing_min_knee' must be > 0 rad or null, got {self.landing_min_knee}"
            )
        if self.pushoff_velocity_com is not None and not self.pushoff_velocity_com >= 0:
            v = self.pushoff_velocity_com
            raise ConfigError(f"params.yaml: 'robust.pushoff_velocity_com' must be >= 0 or null, got {v}")
        if self.landing_max_speed is not None and not self.landing_max_speed > 0:
            raise ConfigError(
                f"params.yaml: 'robust.landing_max_speed' must be > 0 m/s or null, "
                f"got {self.landing_max_speed}"
            )


@dataclass(frozen=True)
class DisturbanceConfig:
    """Table 2: (mean, std) of each initial-state error magnitude."""

    joint_angle_deg: tuple[float, float]
    base_angle_deg: tuple[float, float]
    velocity_mps: tuple[float, float]


@dataclass(frozen=True)
class TeacherConfig:
    """The BC label (pipeline/corrector/net.py ``teacher_correction``): a ramp from the outgoing to the
    incoming expert over the first ``ramp_steps[t]`` steps after each switch (0: no label)."""

    ramp_steps: dict[str, float]


@dataclass(frozen=True)
class CorrectorNetConfig:
    """The skill-transition corrector (paper Fig. 4): layer sizes of the transition encoder
    (on o_trans, 28), the robot-state encoder (on o_robot, 28, plus the extra inputs when
    ``extra_inputs``) and the action model; a_trans = max_correction * clip(output, -1, 1)."""

    transition_encoder: tuple[int, ...]
    robot_encoder: tuple[int, ...]
    action_model: tuple[int, ...]
    extra_inputs: bool
    max_correction: float
    log_std_init: float
    #: extension: s_switch and s_t enter through :func:`pipeline.robot.state.heading_frame` (each in
    #: its own heading), so the corrector acts the same at any heading, as the experts do
    heading_frame: bool = False


@dataclass(frozen=True)
class BCConfig:
    epochs_smoke: int
    epochs_full: int
    batch_size: int
    learning_rate: float
    weight_decay: float
    val_fraction: float  # of the windows (episodes) of each dataset, held out


@dataclass(frozen=True)
class CorrectorPPOConfig(PPOCore):
    """The corrector's PPO (its network is ``corrector.net``; inputs normalised inside it)."""

    norm_reward: bool
    #: generalised state-dependent exploration (SB3 gSDE): noise smooth in time, not white per step
    use_sde: bool = False
    sde_sample_freq: int = -1


@dataclass(frozen=True)
class CorrectorSelectConfig:
    """Keep the best corrector on a validation start set (``corrector.rl.select``; extension, issue
    20; :class:`pipeline.corrector.rl.CorrectorOnValidation`): the BC start and then, every ``every``
    PPO updates, the current deterministic corrector run ``episodes`` composed chains from starts of
    seed ``seed`` (a stream no training or evaluation draws) with Table 2 errors x ``disturb_scale``,
    ``corrector.rl.cycles`` jump cycles each; the corrector written is the one whose chains complete
    their cycles most often (the BC start itself when no PPO update beats it). Training itself is
    unchanged (the validation draws nothing from its generators). With ``min_gain_se`` > 0 a PPO
    corrector is a candidate only where it completes more chains than the BC start by more than
    ``min_gain_se`` paired standard errors (the same chains, pair by pair); 0: any gain."""

    every: int = 50
    episodes: int = 300
    seed: int = 8000
    disturb_scale: float = 1.0
    min_gain_se: float = 0.0

    def __post_init__(self) -> None:
        if self.every < 1 or self.episodes < 1:
            raise ConfigError("params.yaml: 'corrector.rl.select.every' and 'episodes' must be >= 1")
        if not self.min_gain_se >= 0:
            raise ConfigError(
                f"params.yaml: 'corrector.rl.select.min_gain_se' must be >= 0, got {self.min_gain_se}"
            )
        if self.disturb_scale < 0:
            raise ConfigError(
                f"params.yaml: 'corrector.rl.select.disturb_scale' must be >= 0, got {self.disturb_scale}"
            )


@dataclass(frozen=True)
class RLConfig:
    timesteps_smoke: int
    timesteps_full: int
    num_envs: int
    seed: int  # of the training starts; disjoint from every evaluation seed
    disturb_scale: tuple[float, float]  # Table 2 x U(low, high) per training start
    imitation_weight: float  # w of R_imitation (Eq. 8-9)
    success_bonus: float  # paid once when the cycle completes (extension)
    max_steps: int  # per episode (one jump cycle)
    checkpoint_every: int
    ppo: CorrectorPPOConfig
    #: at a completed cycle, the step reward is paid once more for every step left to max_steps
    #: (extension, as the experts' end_bonus): without it, hopping on until the time limit pays more
    #: than settling, since every step reward is positive
    end_bonus: bool = True
    #: shaping (extension): at the cycle's first touchdown, touchdown_bonus x
    #: exp(-touchdown_omega |CoM - foot|_xy^2); that offset decides the landing (docs/experiments.md)
    touchdown_bonus: float = 0.0
    touchdown_omega: float = 100.0
    #: jump cycles per episode (extension, issue 20): success = this many cycles without a fall, the
    #: success bonus and the touchdown bonus paid in every cycle, ``max_steps`` per cycle; with 2 or
    #: more the corrector cannot trade the next jump for this landing
    cycles: int = 1
    #: keep BC's skill when PPO starts (extension, issue 20; :class:`pipeline.corrector.rl.KeepBC`):
    #: the first ``critic_warmup_updates`` PPO updates train the critic only (the actor, its shared
    #: encoders and log_std frozen: the policy is exactly BC's), then the learning rate ramps
    #: linearly from ``lr_ramp_start`` x its value to its value over ``lr_ramp_updates`` updates
    critic_warmup_updates: int = 0
    lr_ramp_updates: int = 0
    lr_ramp_start: float = 0.1
    #: keep the best corrector on validation starts, the BC start first (None: the last one)
    select: CorrectorSelectConfig | None = None

    def __post_init__(self) -> None:
        if self.cycles < 1:
            raise ConfigError(f"params.yaml: 'corrector.rl.cycles' must be >= 1, got {self.cycles}")
        if self.critic_warmup_updates < 0 or self.lr_ramp_updates < 0:
            raise ConfigError(
                "params.yaml: 'corrector.rl.critic_warmup_updates' and 'lr_ramp_updates' must be >= 0"
            )
        if not 0.0 < self.lr_ramp_start <= 1.0:
            raise ConfigError(
                f"params.yaml: 'corrector.rl.lr_ramp_start' must be in (0, 1], got {self.lr_ramp_start}"
            )


@dataclass(frozen=True)
class HarvestConfig:
    """The DVC stage ``harvest``: windows (episodes) per transition dataset, by profile."""

    windows_smoke: int
    windows_full: int  # the paper's 100 windows -> 2,000 / 5,000 / 10,000 frames


@dataclass(frozen=True)
class SearchConfig:
    """The search-based teacher of the start's window (pipeline/corrector/search.py)."""

    grid: tuple[float, ...]  # candidate values of j3, j4 in units of max_correction
    starts_smoke: int
    starts_full: int
    seed: int  # of the searched starts; disjoint from the evaluation and RL seeds
    #: what a candidate is judged by: "offset" (the CoM-foot offset at the first touchdown),
    #: "success" (the cycle completed, then the offset; the cycle runs for the zero candidate and the
    #: ``top_k`` of the smallest offset) or "success_zero" (as "success", but the zero correction
    #: wherever its own cycle completes)
    score: str = "offset"
    max_steps: int = 300  # control steps a candidate's cycle may take with score "success"
    top_k: int = 5  # with score "success": the candidates of the smallest offset whose cycle is run

    def __post_init__(self) -> None:
        if self.score not in SEARCH_SCORES:
            raise ConfigError(
                f"params.yaml: 'corrector.search.score' must be one of {', '.join(SEARCH_SCORES)}, "
                f"got {self.score!r}"
            )
        if self.top_k < 1:  # more than the candidates: every candidate's cycle runs
            raise ConfigError(f"params.yaml: 'corrector.search.top_k' must be >= 1, got {self.top_k}")
        if self.max_steps < 1:
            raise ConfigError(f"params.yaml: 'corrector.search.max_steps' must be >= 1, got {self.max_steps}")


@dataclass(frozen=True)
class CorrectorConfig:
    teacher: TeacherConfig
    search: SearchConfig
    net: CorrectorNetConfig
    bc: BCConfig
    rl: RLConfig
    #: the windows the corrector acts in (:data:`pipeline.config.CORRECTOR_WINDOWS`; extension): BC
    #: learns from those windows' frames only, PPO trains with its action applied in them only, and the
    #: trained corrector keeps the list (its meta), so it is evaluated where it was trained
    windows: tuple[str, ...] = CORRECTOR_WINDOWS
    #: the corrector acts in the first jump cycle only: from the first landing -> push-off hand-over
    #: on, hard switching (extension; BC and PPO train so, the trained corrector keeps it in its meta)
    first_cycle_only: bool = False

    def __post_init__(self) -> None:
        check_windows(self.windows, "params.yaml: 'corrector.windows'")


@dataclass(frozen=True)
class EvaluateConfig:
    """The evaluation matrix: ``episodes`` envs per cell on each seed set of ``seeds`` (none of them
    a training seed), conditions ``nominal``, ``disturbed`` (Table 2) and ``disturbed_2x``."""

    episodes: int
    seeds: tuple[int, ...]
    max_time: float
    #: envs whose trajectories the matrix keeps (first seed; nominal and Table 2) for the report
    record_envs: int = 20
    #: the windows a trained corrector (bc, rl) acts in when evaluated: those of its own (its meta's
    #: ``windows``, where it was trained) that this lists; None: all of its own. Training is not
    #: changed by it (session 53: the rl corrector trained in start, t12, t23 and deployed without t23)
    corrector_windows: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        check_windows(self.corrector_windows, "params.yaml: 'evaluate.corrector_windows'", nullable=True)


@dataclass(frozen=True)
class AblationConfig:
    """The chain the evaluation sets beside this one (issue 20, deliverable 6; the DVC stage
    ``evaluate_ablation`` -> ``reports/ablation.json``): ``variants`` of the experts in
    ``controller`` (its correctors in ``controller/corrector/<variant>``) on the matrix's conditions,
    seeds and episodes (``evaluate``). ``models/release/nominal``: the nominal-trained chain."""

    controller: str
    variants: tuple[str, ...] = ("hard", "rl")
    #: ``evaluate.corrector_windows`` for this chain's correctors (null: all of their own, as the
    #: paper's corrector acts after every switch); :meth:`Params.ablation_params`
    corrector_windows: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        check_windows(self.corrector_windows, "params.yaml: 'ablation.corrector_windows'", nullable=True)
        bad = [v for v in self.variants if v not in VARIANTS]
        if bad or not self.variants:
            want, got = ", ".join(VARIANTS), list(self.variants)
            raise ConfigError(f"params.yaml: 'ablation.variants' must be some of {want}, got {got}")


@dataclass(frozen=True)
class EvalExpertsConfig:
    """The DVC stage ``eval_experts``: each expert on its phase, ``episodes`` envs on each seed of
    ``seeds`` (disjoint start sets; none a training seed: seed, seed + 1, seed + 2)."""

    episodes: int
    seeds: tuple[int, ...]


@dataclass(frozen=True)
class SweepConfig:
    """The disturbance sweep (``reports/sweep.json``): every variant at each Table 2 factor of
    ``scales``, ``episodes`` envs on each seed of ``seeds`` (disjoint from the matrix's)."""

    scales: tuple[float, ...]
    seeds: tuple[int, ...]
    episodes: int
    variants: tuple[str, ...]


@dataclass(frozen=True)
class RenderConfig:
    """Offscreen MuJoCo rendering of the report's filmstrip and video."""

    width: int
    height: int
    fps: int  # video frames per second (the control rate is 100 Hz: every 2nd step at 50)
    filmstrip_times: tuple[float, ...]  # s, one filmstrip column each


@dataclass(frozen=True)
class ReportConfig:
    """``jump report``: how the jump is rendered. Its trajectories are the evaluation's own
    (``evaluate.record_envs``), read from ``reports/trajectories.npz``."""

    render: RenderConfig


@dataclass(frozen=True)
class Params:
    seed: int
    profile: str
    env: EnvConfig
    phases: PhasesConfig
    bench: BenchConfig
    train: TrainConfig
    transitions: TransitionConfig
    disturbance: DisturbanceConfig
    harvest: HarvestConfig
    corrector: CorrectorConfig
    evaluate: EvaluateConfig
    sweep: SweepConfig
    report: ReportConfig
    repeat: RepeatConfig | None = None
    eval_experts: EvalExpertsConfig | None = None
    robust: RobustConfig | None = None
    ablation: AblationConfig | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    def profile_value(self, smoke: int, full: int, profile: str | None = None) -> int:
        """``smoke`` or ``full`` by ``profile`` (default ``params.profile``)."""
        prof = profile or self.profile
        if prof not in ("smoke", "full"):
            raise ConfigError(f"unknown profile {prof!r}; expected smoke or full")
        return smoke if prof == "smoke" else full

    def budget(self, phase: str, profile: str | None = None) -> int:
        """Training timesteps of ``phase`` in ``profile`` (default: ``params.profile``)."""
        check_phase(phase)
        prof = profile or self.profile
        if prof not in ("smoke", "full"):
            raise ConfigError(f"unknown profile {prof!r}; expected smoke or full")
        return getattr(getattr(self.train.timesteps, prof), phase)

    def phase(self, name: str) -> PhaseConfig:
        """The config of phase ``name`` (one of :data:`PHASES`)."""
        check_phase(name)
        return getattr(self.phases, name)

    def finetune_budget(self, phase: str, profile: str | None = None) -> int:
        """Fine-tune timesteps of ``phase`` after its budget (0: none), see :class:`FinetuneConfig`."""
        ft = self.phase(phase).finetune
        if ft is None:
            return 0
        prof = profile or self.profile
        if prof not in ("smoke", "full"):
            raise ConfigError(f"unknown profile {prof!r}; expected smoke or full")
        return ft.timesteps_smoke if prof == "smoke" else ft.timesteps_full

    def robust_budget(self, phase: str, profile: str | None = None) -> int:
        """Timesteps of ``phase``'s leg of the robust chain (0: none), see :class:`RobustConfig`."""
        check_phase(phase)
        if self.robust is None or self.robust.scale_max <= 0:
            return 0
        smoke = self.profile_value(1, 0, profile) == 1
        return getattr(self.robust.timesteps_smoke if smoke else self.robust.timesteps_full, phase)

    def handover_budget(self, profile: str | None = None) -> int:
        """Timesteps of the robust chain's hand-over leg of the push-off (0: none), see
        :class:`RobustConfig`; 0 also when the robust chain is off."""
        if self.robust is None or self.robust.scale_max <= 0:
            return 0
        rob = self.robust
        return self.profile_value(rob.handover_timesteps_smoke, rob.handover_timesteps_full, profile)

    def ablation_params(self) -> Params:
        """These params as the ablation's chain is evaluated (``evaluate_ablation``): the matrix's, with
        its correctors acting in ``ablation.corrector_windows``, not ``evaluate.corrector_windows``."""
        if self.ablation is None:
            raise ConfigError("params.yaml: no 'ablation' block (the chain to set beside this one)")
        return self.with_corrector_windows(self.ablation.corrector_windows)

    def with_corrector_windows(self, windows: tuple[str, ...] | None) -> Params:
        """These params with ``evaluate.corrector_windows`` set to ``windows`` (checked; None: all of
        each corrector's own)."""
        return dataclasses.replace(
            self, evaluate=dataclasses.replace(self.evaluate, corrector_windows=windows)
        )

    def without_robust(self) -> Params:
        """These params with the robust chain off: what the nominal chain's stages train on."""
        return dataclasses.replace(self, robust=None)

    def repeat_budget(self, profile: str | None = None) -> int:
        """Timesteps of the push-off's repeat leg (0: none), see :class:`RepeatConfig`."""
        if self.repeat is None:
            return 0
        return self.profile_value(self.repeat.timesteps_smoke, self.repeat.timesteps_full, profile)

    def _with_phase(self, phase: str, cfg: PhaseConfig) -> Params:
        return dataclasses.replace(self, phases=dataclasses.replace(self.phases, **{phase: cfg}))

    def base_leg(self, phase: str) -> Params:
        """These params without ``phase``'s fine-tune: what its first training leg runs on."""
        return self._with_phase(phase, dataclasses.replace(self.phase(phase), finetune=None))

    def robust_leg(self, phase: str) -> Params:
        """What ``phase``'s leg of the robust chain trains on: its fine-tune settings
        (:meth:`finetune_leg`); for the push-off, ``robust.pushoff_velocity_com`` as its ``velocity_com``
        when set; for the flight, ``robust.flight`` when set (r_c on the capture point,
        its kernel and weight, the posture weight, the leg's own tilt bar); for the landing,
        ``robust.landing_min_knee`` as its ``settle.min_knee`` and ``robust.landing_max_speed`` as its
        ``settle.max_speed``, each when set. With ``robust.flight.keep_last`` the flight leg is off
        ``train.select`` (it keeps its last policy)."""
        leg = self.finetune_leg(phase)
        rob = self.robust
        if rob is None:
            return leg
        fl = rob.flight
        if phase == "flight" and fl is not None:
            cfg = leg.phase(phase)
            cfg = dataclasses.replace(
                cfg,
                capture_point=fl.capture_point,
                omega=cfg.omega if fl.omega_c is None else {**cfg.omega, "c": fl.omega_c},
                weights=cfg.weights if fl.weight_c is None else {**cfg.weights, "c": fl.weight_c},
                posture_roll_pitch=(
                    cfg.posture_roll_pitch if fl.posture_roll_pitch is None else fl.posture_roll_pitch
                ),
            )
            leg = leg._with_phase(phase, cfg)
            if fl.max_tilt_deg is not None:
                success = dataclasses.replace(leg.phases.success, flight_max_tilt_deg=fl.max_tilt_deg)
                leg = dataclasses.replace(leg, phases=dataclasses.replace(leg.phases, success=success))
            sel = leg.train.select
            if fl.keep_last and sel is not None and phase in sel.phases:
                sel = dataclasses.replace(sel, phases=tuple(p for p in sel.phases if p != phase))
                leg = dataclasses.replace(leg, train=dataclasses.replace(leg.train, select=sel))
            return leg
        if phase == "pushoff" and rob.pushoff_velocity_com is not None:
            cfg = dataclasses.replace(leg.phase(phase), velocity_com=rob.pushoff_velocity_com)
            return leg._with_phase(phase, cfg)
        if phase != "landing":
            return leg
        over = {"min_knee": rob.landing_min_knee, "max_speed": rob.landing_max_speed}
        over = {k: v for k, v in over.items() if v is not None}
        if not over:
            return leg
        cfg = leg.phase(phase)
        settle = dataclasses.replace(cfg.settle, **over)
        return leg._with_phase(phase, dataclasses.replace(cfg, settle=settle))

    def finetune_leg(self, phase: str) -> Params:
        """These params with ``phase``'s fine-tune settings in force (the fine-tune block kept, so
        the expert's params hash names both legs). Unchanged when the phase has no fine-tune."""
        cfg = self.phase(phase)
        ft = cfg.finetune
        if ft is None:
            return self
        return self._with_phase(
            phase,
            dataclasses.replace(
                cfg,
                end_bonus_angmom_cut=ft.end_bonus_angmom_cut,
                end_bonus_angmom_free=ft.end_bonus_angmom_free,
                end_bonus_angmom_full=ft.end_bonus_angmom_full,
                omega=cfg.omega if ft.omega is None else ft.omega,
            ),
        )


@dataclass(frozen=True)
class TransitionConfig:
    takeoff_foot_clearance: float
    takeoff_min_vz: float
    landing_prep_height: float
    settle_speed: float
    settle_min_time: float
    settle_max_height: float
    windows: dict[str, float]
    #: extension (issue 20): 3 -> 1 also needs the knee bent at least this much (rad). None: any knee
    settle_min_knee: float | None = None
    #: the cycle starts with a 3 -> 1 switch: the robot starts where a landing ends (crouched on its
    #: foot), so the first push-off opens the t31 window like every later one (s_switch = the start)
    start_window: bool = False
