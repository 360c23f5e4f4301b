"""Each reward term computed by hand for a known state."""

import dataclasses

import numpy as np
import pytest

from pipeline.robot import state as S
from pipeline.sim.kinematics import Kinematics
from pipeline.task.rewards import ballistic_apex, reward_terms, total_reward

pytestmark = pytest.mark.unit


def _known():
    s = np.zeros((1, 22))
    s[0, S.H] = 1.8
    s[0, 1:4] = [0.3, -0.4, 2.0]
    s[0, S.ROLL], s[0, S.PITCH] = 0.1, -0.2
    s[0, S.JOINT_POS] = [0.0, 0.1, 0.2, 0.0, 0.4, 0.1]
    s[0, S.ANG_VEL] = [0.5, -0.2, 0.0]
    s[0, S.JOINT_VEL] = [0.0, 3.0, 0.0, 0.0, -1.0, 0.0]
    kin = Kinematics(
        top=np.array([[0.0, 0.0, 1.8]]),
        foot=np.array([[0.1, 0.0, 0.05]]),
        com=np.array([[0.0, 0.2, 1.0]]),
        angmom=np.array([[0.5, -2.0, 0.3]]),
    )
    a = np.full((1, 6), 0.5)
    a_prev = np.zeros((1, 6))
    return s, kin, a, a_prev


def test_terms_by_hand(params):
    cfg = params.phase("pushoff")
    s, kin, a, a_prev = _known()
    terms = reward_terms(cfg, s, kin, a, a_prev)
    om, tg = cfg.omega, cfg.targets
    apex = 1.8 + 2.0**2 / (2 * 9.81)
    body = np.sqrt(0.1**2 + 1.75**2)
    hand = {
        "v": np.exp(-om["v"] * (0.09 + 0.16)),
        "h": np.exp(
            -om["h"] * ((tg.top_height - apex) ** 2 + (tg.body_length - body) ** 2 + (0.0 - 0.05) ** 2)
        ),
        "p": np.exp(
            -om["p"]
            * (
                sum((t - q) ** 2 for t, q in zip(tg.joint_angles, s[0, S.JOINT_POS], strict=True))
                + cfg.posture_roll_pitch * (0.1**2 + 0.2**2)
            )
        ),
        "c": np.exp(-om["c"] * (0.1**2 + 0.2**2)),
        "a": np.exp(-om["a"] * 6 * 0.25),
        "w": np.exp(
            -om["w"]
            * (0.5**2 + 2.0**2 + 0.3**2 * (1 + cfg.calm_spin) + cfg.calm_joint_vel * (3.0**2 + 1.0**2))
        ),
        "k": np.exp(-om["k"] * (tg.joint_angles[4] - 0.4) ** 2),
    }
    assert set(terms) == {"v", "h", "p", "c", "a", "w", "k"}
    for k, v in hand.items():
        assert terms[k][0] == pytest.approx(v, rel=1e-12), k
    total = total_reward(cfg, terms)[0]
    assert total == pytest.approx(sum(cfg.weights[k] * hand[k] for k in hand), rel=1e-12)


def test_null_target_drops_component_and_no_ballistic(params):
    cfg = params.phase("flight")
    assert cfg.targets.foot_height is None
    s, kin, a, a_prev = _known()
    cfg2 = dataclasses.replace(
        cfg, ballistic_height=False, targets=dataclasses.replace(cfg.targets, body_length=None)
    )
    h = reward_terms(cfg2, s, kin, a, a_prev)["h"][0]
    assert h == pytest.approx(np.exp(-cfg.omega["h"] * (cfg.targets.top_height - 1.8) ** 2))


def test_ballistic_apex_ignores_downward_speed():
    s = np.zeros((2, 22))
    s[:, 0] = 1.0
    s[:, 3] = [3.0, -3.0]
    np.testing.assert_allclose(ballistic_apex(s), [1.0 + 9 / 19.62, 1.0])


def test_perfect_state_scores_one(params):
    cfg = params.phase("landing")
    s = np.zeros((1, 22))
    s[0, S.H] = cfg.targets.top_height
    s[0, S.JOINT_POS] = cfg.targets.joint_angles
    kin = Kinematics(
        top=np.array([[0, 0, cfg.targets.body_length]]),
        foot=np.zeros((1, 3)),
        com=np.array([[0, 0, 1.0]]),
        angmom=np.zeros((1, 3)),
    )
    terms = reward_terms(cfg, s, kin, np.zeros((1, 6)), np.zeros((1, 6)))
    for k, v in terms.items():
        assert v[0] == pytest.approx(1.0), k


def test_capture_point_scores_the_foot_ahead_of_a_moving_com(params):
    """``capture_point`` (flight): r_c is 1 with the foot at CoM + v sqrt(h / g), h the CoM's height
    above the foot, not under the CoM."""
    import dataclasses

    import numpy as np

    from pipeline.robot.model import GRAVITY
    from pipeline.sim.kinematics import Kinematics
    from pipeline.task.rewards import reward_terms

    cfg = dataclasses.replace(params.phase("flight"), capture_point=True)
    ahead = 0.8 * np.sqrt(1.0 / GRAVITY)  # 0.8 m/s forward, CoM 1 m above the foot (in the air)
    kin = Kinematics(
        top=np.array([[0.0, 0.0, 1.8], [0.0, 0.0, 1.8]]),
        foot=np.array([[ahead, 0.0, 0.1], [0.0, 0.0, 0.1]]),  # placed ahead / under the CoM
        com=np.array([[0.0, 0.0, 1.1], [0.0, 0.0, 1.1]]),
        angmom=np.zeros((2, 3)),
        com_vel=np.array([[0.8, 0.0, -1.0], [0.8, 0.0, -1.0]]),
    )
    s, a = np.zeros((2, 22)), np.zeros((2, 6))
    rc = reward_terms(cfg, s, kin, a, a)["c"]
    assert rc[0] == pytest.approx(1.0) and rc[1] == pytest.approx(np.exp(-cfg.omega["c"] * ahead**2))
    plain = reward_terms(params.phase("flight"), s, kin, a, a)["c"]
    assert plain[1] == pytest.approx(1.0) and plain[0] < 1.0  # the paper's r_c: CoM over the foot


def test_velocity_com_scores_the_com_beside_the_base(params):
    """``velocity_com`` K (push-off): r_v = exp(-w_v (|v_base,xy|^2 + K |v_CoM,xy|^2)). A still base
    over a CoM carried backward by the leg's swing scores below 1, and a base flung forward over a
    still CoM scores as the base alone does (both are scored, so neither velocity can buy the other)."""
    base = np.zeros((2, 22))
    base[1, S.LIN_VEL.start] = 0.5  # env 1: the base moves forward 0.5 m/s
    kin = Kinematics(
        top=np.tile([0.0, 0.0, 1.8], (2, 1)),
        foot=np.zeros((2, 3)),
        com=np.tile([0.0, 0.0, 1.0], (2, 1)),
        angmom=np.zeros((2, 3)),
        com_vel=np.array([[-0.25, 0.0, 1.0], [0.0, 0.0, 1.0]]),  # env 0: the CoM drifts back
    )
    a = np.zeros((2, 6))
    cfg = dataclasses.replace(params.phase("pushoff"), velocity_com=2.0)
    w = cfg.omega["v"]
    rv = reward_terms(cfg, base, kin, a, a)["v"]
    assert rv[0] == pytest.approx(np.exp(-w * 2.0 * 0.25**2))
    assert rv[1] == pytest.approx(np.exp(-w * 0.5**2))
    plain = reward_terms(params.phase("pushoff"), base, kin, a, a)["v"]
    assert plain[0] == pytest.approx(1.0)  # the base's r_v alone never sees the CoM's drift


def _with_term(raw, name, omega=1.0, weight=0.5):
    for ph in ("pushoff", "flight", "landing"):
        raw["phases"][ph]["omega"][name] = omega
        raw["phases"][ph]["weights"][name] = weight
    raw["phases"]["pushoff"]["finetune"]["omega"][name] = omega
    return raw


def test_a_new_reward_term_is_one_function_and_its_params():
    """Adding a term: a registered function plus its omega and weight in params.yaml. The env then
    logs it (``reward/<name>``), Eq. 3 sums it, and the experts' curve gets its column."""
    from pipeline.config import load_raw, parse_params
    from pipeline.envs.phase_env import BatchedJumpEnv
    from pipeline.experts.train import curve_fields
    from pipeline.task import rewards as R
    from tests.conftest import ROOT, release_chained

    @R.term("z")
    def constant_error(cfg, x):
        return np.full(x.state.shape[0], 2.0)

    try:
        params = release_chained(parse_params(_with_term(load_raw(ROOT / "params.yaml"), "z")))
        env = BatchedJumpEnv("flight", num_envs=2, params=params, seed=0)
        env.reset()
        _, reward, _, infos = env.step(np.zeros((2, 6), np.float32))
        assert infos[0]["reward/z"] == pytest.approx(np.exp(-2.0))
        terms = {k: np.array([infos[0][f"reward/{k}"]]) for k in R.term_names()}
        assert "reward/z" in curve_fields()
        with_z = R.total_reward(params.phases.flight, terms)
        terms["z"] = np.zeros(1)
        assert with_z[0] - R.total_reward(params.phases.flight, terms)[0] == pytest.approx(0.5 * np.exp(-2.0))
    finally:
        R.TERMS.pop("z")


def test_a_term_in_params_without_a_function_is_one_clear_error():
    from pipeline.config import load_raw, parse_params
    from pipeline.envs.phase_env import BatchedJumpEnv
    from pipeline.errors import ConfigError
    from tests.conftest import ROOT, release_chained

    params = release_chained(parse_params(_with_term(load_raw(ROOT / "params.yaml"), "q")))
    with pytest.raises(
        ConfigError, match=r"'phases.flight.omega' .*pipeline/task/rewards.py.*no function for \['q'\]"
    ):
        BatchedJumpEnv("flight", num_envs=2, params=params, seed=0)


def test_every_phase_names_the_same_terms():
    from pipeline.config import load_raw, parse_params
    from pipeline.errors import ConfigError
    from tests.conftest import ROOT

    raw = load_raw(ROOT / "params.yaml")
    raw["phases"]["landing"]["weights"]["q"] = 0.1
    with pytest.raises(ConfigError, match="unknown key 'phases.landing.weights.q'"):
        parse_params(raw)
