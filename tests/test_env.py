"""The batched VecEnv and the gymnasium env: API, checkers, determinism, blow-ups, bad input."""

import dataclasses

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env
from stable_baselines3.common.vec_env import VecEnv

import pipeline  # noqa: F401  (registers OneLegJump-v0)
from pipeline.envs.phase_env import BatchedJumpEnv, OneLegJumpEnv
from pipeline.errors import JumpError
from pipeline.task.phases import PhaseTask
from tests.conftest import RELEASE

pytestmark = pytest.mark.integration

PHASES = ["pushoff", "flight", "landing"]


@pytest.mark.parametrize("phase", PHASES)
def test_batched_env_is_an_sb3_vecenv(params, phase):
    env = BatchedJumpEnv(phase, num_envs=8, params=params, seed=3)
    assert isinstance(env, VecEnv) and env.num_envs == 8
    obs = env.reset()
    assert obs.shape == (8, 22) and obs.dtype == np.float32
    rng = np.random.default_rng(0)
    saw_done = False
    for _ in range(160):
        obs, rew, done, infos = env.step(rng.uniform(-1, 1, (8, 6)).astype(np.float32))
        assert obs.shape == (8, 22) and rew.shape == (8,) and done.shape == (8,)
        assert np.isfinite(obs).all() and np.isfinite(rew).all()
        assert all(f"reward/{k}" in infos[0] for k in "vhpcaw")
        for i in np.flatnonzero(done):
            saw_done = True
            info = infos[i]
            assert info["terminal_observation"].shape == (22,)
            assert {"is_success", "fall", "sim_blowup", "TimeLimit.truncated"} <= set(info)
            # auto-reset: the returned obs is a fresh episode's start, not the terminal one
            assert not np.array_equal(obs[i], info["terminal_observation"])
    assert saw_done


@pytest.mark.parametrize("phase", PHASES)
def test_initial_states_follow_the_phase(params, phase):
    from pipeline.robot import state as S

    env = BatchedJumpEnv(phase, num_envs=20, params=params, seed=0)
    obs = env.reset().astype(np.float64)
    foot = env.core.sim.foot_min_z()
    ini = params.phase(phase).init
    if ini.from_expert is None:  # push-off: a randomised crouch standing on the floor
        lo, hi = ini.foot_clearance
        assert (foot > lo - 1e-6).all() and (foot < hi + 1e-6).all()
        vlo, vhi = ini.vz
        assert (obs[:, 3] > vlo - ini.base_lin_vel_noise - 1e-5).all()
        assert (obs[:, 3] < vhi + ini.base_lin_vel_noise + 1e-5).all()
        return
    # flight / landing: a hand-over state of the previous expert, plus at most the noise
    m = env.model
    bank_q = np.clip(env.core.task.bank[:, S.JOINT_POS], m.jnt_range[1:, 0], m.jnt_range[1:, 1])
    dq = np.abs(obs[:, None, S.JOINT_POS] - bank_q[None]).max(axis=2)
    assert (dq.min(axis=1) <= ini.joint_noise + 1e-5).all()
    assert (foot > -1e-3).all()
    if phase == "flight":
        # moving up, off the floor by at least the takeoff clearance (never an instant touchdown)
        assert (obs[:, 3] > 2.0).all() and (foot > params.transitions.takeoff_foot_clearance - 1e-9).all()
    else:
        assert (obs[:, 3] < 0).all() and (obs[:, S.H] < params.transitions.landing_prep_height + 0.05).all()


def test_same_seed_same_rollout_other_seed_differs(params):
    def run(seed):
        env = BatchedJumpEnv("landing", num_envs=4, params=params, seed=seed)
        out = [env.reset()]
        acts = np.random.default_rng(1).uniform(-1, 1, (60, 4, 6)).astype(np.float32)
        for a in acts:
            out.append(env.step(a)[0])
        return np.stack(out)

    np.testing.assert_array_equal(run(5), run(5))
    assert not np.array_equal(run(5), run(6))


def test_seed_method_reseeds(params):
    env = BatchedJumpEnv("pushoff", num_envs=3, params=params, seed=0)
    env.seed(42)
    a = env.reset()
    env.seed(42)
    np.testing.assert_array_equal(a, env.reset())


@pytest.mark.parametrize("phase", ["pushoff", "flight"])
def test_two_seeds_share_no_start_state(params, phase):
    """Env i of a batch seeded s draws from its own stream: seeds s and s + 1 (and SB3's
    ``env.seed``, which PPO calls) give no start state in common."""

    def starts(seed, reseed=False):
        env = BatchedJumpEnv(phase, num_envs=40, params=params, seed=0 if reseed else seed)
        if reseed:
            env.seed(seed)
        first = env.reset()  # applies env.seed's streams
        return np.concatenate([first, *(env.core.reset() for _ in range(2))])  # 3 starts per env

    a, b = starts(1), starts(2)
    gap = np.abs(a[:, None, :] - b[None, :, :]).max(axis=-1)
    assert gap.min() > 1e-9
    np.testing.assert_array_equal(starts(2, reseed=True), b)


def test_gym_env_steps_like_env_0_of_the_batch(params):
    seed = 11
    batch = BatchedJumpEnv("flight", num_envs=5, params=params, seed=seed)
    single = OneLegJumpEnv("flight", params=params)
    ob_b = batch.reset()
    ob_s, _ = single.reset(seed=seed)
    np.testing.assert_array_equal(ob_s, ob_b[0])
    rng = np.random.default_rng(0)
    episodes = 0
    for _ in range(400):
        a = rng.uniform(-1, 1, (5, 6)).astype(np.float32)
        ob_b, r_b, d_b, info_b = batch.step(a)
        ob_s, r_s, term, trunc, _ = single.step(a[0])
        assert d_b[0] == (term or trunc)
        assert r_s == pytest.approx(float(r_b[0]), rel=1e-6)
        if d_b[0]:
            np.testing.assert_array_equal(ob_s, info_b[0]["terminal_observation"])
            ob_s, _ = single.reset()
            episodes += 1
        np.testing.assert_array_equal(ob_s, ob_b[0])
    assert episodes >= 2  # identical across auto-resets too


@pytest.mark.parametrize("phase", PHASES)
def test_gym_and_sb3_env_checkers_pass(params, phase):
    env = gym.make("OneLegJump-v0", phase=phase, params=params)
    gym_check_env(env.unwrapped, skip_render_check=True)
    sb3_check_env(OneLegJumpEnv(phase, params=params), warn=True)
    assert env.unwrapped.model.nu == 6
    assert env.unwrapped.data.qpos.shape == (13,)


def test_blowup_terminates_that_env_only_and_never_leaks_nan(params):
    env = BatchedJumpEnv("flight", num_envs=4, params=params, seed=0)
    env.reset()
    sim = env.core.sim
    qvel = sim.qvel
    qvel[2, :] = np.nan
    obs, rew, done, infos = env.step(np.zeros((4, 6), np.float32))
    assert done[2] and infos[2]["sim_blowup"] and not infos[2]["is_success"]
    assert not done[[0, 1, 3]].any()
    assert np.isfinite(obs).all() and np.isfinite(rew).all() and rew[2] == 0
    assert np.isfinite(infos[2]["terminal_observation"]).all()
    assert env.blowups == 1
    qvel[1, 7] = 1e6  # absurd speed
    _, _, done, infos = env.step(np.zeros((4, 6), np.float32))
    assert done[1] and infos[1]["sim_blowup"] and env.blowups == 2


@pytest.mark.parametrize(
    "actions, msg",
    [(np.zeros((3, 5)), "shape"), (np.full((4, 6), np.nan), "NaN"), (np.zeros(6), "shape")],
)
def test_bad_actions_raise_one_line(params, actions, msg):
    env = BatchedJumpEnv("pushoff", num_envs=4, params=params)
    env.reset()
    with pytest.raises(JumpError, match=msg):
        env.step(actions)


def test_unknown_phase(params):
    with pytest.raises(JumpError, match="unknown phase 'jump'"):
        BatchedJumpEnv("jump", num_envs=2, params=params)
    with pytest.raises(JumpError):
        gym.make("OneLegJump-v0", phase="hop", params=params)


def test_pushoff_takeoff_ends_episode_with_bonus(params):
    """A scripted full-torque extension takes off: the episode ends as a success with the
    takeoff bonus, and a lazy policy that never leaves the ground earns less."""
    from pipeline.robot import state as S

    def episode(policy):
        env = BatchedJumpEnv("pushoff", num_envs=1, params=params, seed=0)
        obs = env.reset()
        ret = 0.0
        for _ in range(params.phase("pushoff").max_steps):
            obs_prev = obs
            obs, r, d, info = env.step(policy(obs_prev))
            ret += float(r[0])
            if d[0]:
                return ret, info[0]
        raise AssertionError("episode did not end")

    from pipeline.robot.model import torque_limits

    gear = torque_limits()
    target = np.array([0, 0, 0, 0, 0, -0.3])

    def push(obs):
        q, dq = obs[:, S.JOINT_POS], obs[:, S.JOINT_VEL]
        return np.clip((3000 * (target - q) - 50 * dq) / gear, -1, 1).astype(np.float32)

    def hold(obs):  # no torque: sags in place, never takes off
        return np.zeros((1, 6), np.float32)

    ret_push, info = episode(push)
    assert not info["fall"] and info["episode_steps"] < 60
    assert PhaseTask("pushoff", params).cfg.end_bonus
    ret_hold, _ = episode(hold)
    assert ret_push > ret_hold


def test_landing_hop_rule_and_settle(params):
    """Landing: a hop after touchdown ends the episode unsettled; settled only at the window's end."""
    from pipeline.robot import state as S

    task = PhaseTask("landing", params)
    st = np.zeros((3, 22))
    st[:, S.H] = 1.75
    lift = params.phase("landing").settle.max_foot_lift
    foot = np.array([lift + 0.01, lift + 0.01, 0.0])
    touched = np.array([True, False, True])
    steps = np.full(3, params.phase("landing").max_steps)
    out = task.outcome(st, foot, np.full(3, 0.5), steps, np.zeros(3), touched)
    assert out.terminated.tolist() == [True, False, False]  # hop only after a touchdown
    assert out.success.tolist() == [False, True, True]
    early = task.outcome(st, foot, np.full(3, 0.5), steps - 1, np.zeros(3), touched)
    assert not early.success.any()


def test_landing_min_knee_settles_only_crouched(params):
    """``settle.min_knee``: a settled end of the window also needs the knee bent that much, and its
    bonus grows with the bend; None (the default) settles any knee, straight included."""
    import dataclasses

    from pipeline.robot import state as S

    st = np.zeros((3, 22))
    st[:, S.H] = 1.72
    st[:, S.KNEE] = [-0.08, 0.29, 0.31]  # locked straight (the released landing), just short, bent
    steps = np.full(3, params.phase("landing").max_steps)
    args = (st, np.zeros(3), np.full(3, 0.5), steps, np.zeros(3), np.ones(3, bool))
    assert PhaseTask("landing", params).outcome(*args).success.tolist() == [True, True, True]
    cfg = params.phase("landing")
    cfg = dataclasses.replace(cfg, settle=dataclasses.replace(cfg.settle, min_knee=0.3))
    p = dataclasses.replace(params, phases=dataclasses.replace(params.phases, landing=cfg))
    out = PhaseTask("landing", p).outcome(*args)
    assert out.success.tolist() == [False, False, True]
    # the success bonus is graded by the knee: none straight, 29/30 of it just short, all of it bent
    sb = params.phase("landing").success_bonus
    np.testing.assert_allclose(out.bonus_steps, [0.0, sb * 0.29 / 0.3, sb])
    from pipeline.errors import ConfigError

    with pytest.raises(ConfigError, match="settle.min_knee"):
        dataclasses.replace(cfg.settle, min_knee=0.0)  # the bonus's share would divide by 0


def _with_init(params, phase, **init):
    import dataclasses

    cfg = params.phase(phase)
    cfg = dataclasses.replace(cfg, init=dataclasses.replace(cfg.init, **init))
    return dataclasses.replace(params, phases=dataclasses.replace(params.phases, **{phase: cfg}))


def test_joint_speed_noise_can_keep_the_angular_momentum(params):
    """With ``joint_vel_noise_keeps_angmom`` the joint-speed noise is internal motion: flight starts
    carry the angular momentum of the takeoffs they come from (up to round-off), while the same
    noise without it adds angular momentum; the joint speeds themselves are noisy either way."""
    quiet = dict(joint_noise=0.0, base_angle_noise=0.0, base_ang_vel_noise=0.0, base_lin_vel_noise=0.0)

    def starts(noise, keep):
        p = _with_init(params, "flight", joint_vel_noise=noise, joint_vel_noise_keeps_angmom=keep, **quiet)
        env = BatchedJumpEnv("flight", num_envs=32, params=p, seed=3)
        obs = env.reset()
        return obs, env.core.sim.kinematics().angmom.copy()

    obs0, l0 = starts(0.0, False)
    obs_k, l_k = starts(0.5, True)
    obs_n, l_n = starts(0.5, False)
    from pipeline.robot import state as S

    assert np.abs(obs_k[:, S.JOINT_VEL] - obs0[:, S.JOINT_VEL]).max() > 0.2
    np.testing.assert_allclose(l_k, l0, atol=1e-8)
    assert np.linalg.norm(l_n - l0, axis=1).mean() > 0.3


def test_takeoff_bonus_shrinks_with_angular_momentum(params):
    """``end_bonus_angmom_cut``: the takeoff bonus is cut linearly in |L_xy| above the free part,
    by at most the cut."""
    import dataclasses

    from pipeline.robot import state as S

    def with_pushoff(**kw):
        cfg = dataclasses.replace(params.phase("pushoff"), **kw)
        return dataclasses.replace(params, phases=dataclasses.replace(params.phases, pushoff=cfg))

    p = with_pushoff(end_bonus_angmom_cut=0.4, end_bonus_angmom_free=0.5, end_bonus_angmom_full=1.5)
    task = PhaseTask("pushoff", p)
    st = np.zeros((4, 22))
    st[:, S.H], st[:, 3] = 1.9, 2.0  # moving up, foot off the floor: a takeoff
    args = (st, np.full(4, 0.05), np.full(4, 0.5), np.full(4, 40), np.zeros(4))
    out = task.outcome(*args, angmom_xy=np.array([0.4, 1.0, 1.5, 5.0]))
    np.testing.assert_allclose(out.bonus_steps, 60 * np.array([1.0, 0.8, 0.6, 0.6]))
    task0 = PhaseTask("pushoff", with_pushoff(end_bonus_angmom_cut=0.0, end_bonus_angmom_free=0.5))
    np.testing.assert_allclose(task0.outcome(*args, angmom_xy=np.full(4, 5.0)).bonus_steps, 60.0)


def test_landing_bank_holds_the_training_and_the_chain_starts(params):
    """The landing bank's ``chain_states`` are the flight expert's hand-overs when it flies from
    exactly the push-off takeoffs (the composed chain); ``states`` when it flies from its own noisy
    training starts (``init.from_expert_noise: true``). The two differ."""
    from pipeline.envs.bank import load_bank
    from pipeline.experts.banks import handover_params
    from pipeline.robot import state as S

    bank = load_bank(RELEASE / "landing")
    assert bank.states.shape[1] == bank.chain_states.shape[1] == S.STATE_DIM
    assert bank.states.shape != bank.chain_states.shape or not np.allclose(bank.states, bank.chain_states)
    # the flight starts the chain bank was flown from: exactly the push-off takeoffs. Compared on the
    # speeds, angles and rates: a start's joint angles are clipped and its toe lifted, noise or not
    cols = np.r_[S.LIN_VEL, S.RPY, S.ANG_VEL, S.JOINT_VEL]
    takeoffs = load_bank(RELEASE / "flight").states
    for hp, exact in ((handover_params(params, "landing", from_expert_noise=False), True), (params, False)):
        starts = BatchedJumpEnv("flight", num_envs=24, params=hp, seed=5, start_bank=takeoffs).reset()
        nearest = np.abs(starts[:, None, cols] - takeoffs[None, :, cols]).max(-1).min(1)  # (24,)
        assert (nearest.max() < 1e-6) if exact else (nearest > 1e-3).all()


def assert_same_bank(made: np.ndarray, released: np.ndarray, *, atol: float) -> None:
    """A bank made again equals the released one: bit for bit on the machine that made it; on another
    CPU the float rounding differs in the last digits and a rollout amplifies it a little
    (docs/experiments.md, 2026-12-18). So: the same hand-overs (count), the typical state within
    1e-4 and every state within ``atol``. A changed expert, env or guard moves them by far more."""
    assert made.shape == released.shape
    row = np.abs(made - released).max(axis=1)  # (n,)
    assert np.median(row) < 1e-4, np.median(row)
    assert row.max() < atol, row.max()


@pytest.mark.parametrize(
    ("chain", "phase", "upstream"),
    [
        ("release", "flight", "pushoff"),  # the robust push-off, from its disturbed crouches
        ("release", "landing", "flight"),
        ("nominal", "flight", "pushoff_crouch"),  # the nominal chain: from the crouch-trained push-off
        ("nominal", "landing", "flight"),
    ],
)
def test_released_banks_are_what_the_released_upstream_expert_hands_over(params, chain, phase, upstream):
    """Provenance: running the released upstream expert again makes the released bank, bit for bit:
    the release (the robust chain, under ``params.robust``) and the nominal chain beside it (robust off)."""
    from pipeline.envs.bank import PREVIOUS_PHASE, load_bank
    from pipeline.experts.banks import make_bank

    root = RELEASE if chain == "release" else RELEASE / "nominal"
    p = params if chain == "release" else dataclasses.replace(params, robust=None)
    from pipeline.experts.train import HANDOVER_BASE

    up = root / upstream
    if (up / HANDOVER_BASE / "model.zip").exists():  # a hand-over leg went on from it: the takeoffs are its
        up = up / HANDOVER_BASE
    made = make_bank(phase, p, up)
    released = load_bank(root / phase)
    assert_same_bank(made.states, released.states, atol=1e-3)  # measured: 6.7e-5 across CPUs
    if phase == "landing":
        assert_same_bank(made.chain_states, released.chain_states, atol=1e-3)
    assert released.meta["source_phase"] == PREVIOUS_PHASE[phase]


def test_released_pushoff_bank_is_what_the_released_chain_hands_over(params):
    """Provenance of the nominal push-off's bank (its repeat leg): the nominal chain (crouch-trained
    push-off, flight, landing) run again hands over 3 -> 1 in exactly the released states."""
    from pipeline.envs.bank import load_bank
    from pipeline.experts.banks import make_chain_bank

    nominal = RELEASE / "nominal"
    p = dataclasses.replace(params, robust=None)
    made = make_chain_bank(p, nominal / "pushoff_crouch", nominal / "flight", nominal / "landing")
    released = load_bank(nominal / "pushoff")
    assert_same_bank(made.states, released.states, atol=0.05)  # three experts in a row: 8.5e-3
    assert released.meta["source_phase"] == "landing"


def test_released_handover_bank_is_what_the_released_robust_chain_hands_over(params):
    """The robust push-off's bank, where its hand-over leg (``robust.handover_timesteps_*``) trained on
    the chain's own 3 -> 1 hand-overs: the push-off's robust leg (``pushoff/robust``), the flight and the
    landing of the release run again hand over in the released states; without that leg, no bank."""
    from pipeline.envs.bank import bank_path, load_bank
    from pipeline.experts.banks import make_chain_bank
    from pipeline.experts.train import HANDOVER_BASE

    leg = RELEASE / "pushoff" / HANDOVER_BASE
    if not (leg / "model.zip").exists():
        assert not bank_path(RELEASE / "pushoff").exists()
        return
    made = make_chain_bank(params, leg, RELEASE / "flight", RELEASE / "landing")
    released = load_bank(RELEASE / "pushoff")
    assert_same_bank(made.states, released.states, atol=0.05)
    assert released.meta["source_phase"] == "landing"


def test_missing_bank_is_one_clear_error(params, tmp_path):
    with pytest.raises(JumpError, match="no start bank"):
        BatchedJumpEnv("flight", num_envs=2, params=params, start_bank=tmp_path)
