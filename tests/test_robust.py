"""``robust.scale_max``: the push-off's crouch starts carry Table 2 errors x U(0, scale_max); at 0
the starts are exactly the nominal ones (the paper's chain, and every expert trained before)."""

import dataclasses
import json

import numpy as np
import pytest

from pipeline.config import RobustConfig, load_params
from pipeline.envs.phase_env import PhaseCore
from tests.conftest import ROOT

pytestmark = pytest.mark.integration


def starts(params, phase="pushoff", n=40, seed=3, bank=None):
    core = PhaseCore(phase, num_envs=n, params=params, seed=seed, start_bank=bank)
    return np.concatenate([core.reset() for _ in range(3)])


@pytest.fixture(scope="module")
def base():
    return load_params(ROOT / "params.yaml")


def with_scale(p, k):
    return dataclasses.replace(p, robust=RobustConfig(scale_max=k))


def test_scale_zero_is_the_nominal_chain(base):
    nominal = starts(dataclasses.replace(base, robust=None))
    np.testing.assert_array_equal(starts(with_scale(base, 0.0)), nominal)


def test_robust_crouches_carry_table2_sized_errors(base):
    nominal = starts(with_scale(base, 0.0))
    robust = starts(with_scale(base, 1.5))
    d = robust - nominal
    v = np.hypot(d[:, 1], d[:, 2])  # the horizontal velocity error
    assert 0.1 < v.mean() < 0.7  # |N(0.46, 0.41)| x U(0, 1.5): about 0.4 m/s
    assert np.abs(d[:, 4:6]).max() > np.deg2rad(1.0)  # roll / pitch errors
    assert not np.allclose(d[:, 10:16], 0)  # joint errors


def test_the_chain_handovers_keep_their_states(base):
    """Push-off starts drawn from the 3 -> 1 hand-over bank are not disturbed (the landing made them)."""
    rng = np.random.default_rng(0)
    bank = np.tile(starts(with_scale(base, 0.0), n=10)[:1], (8, 1)) + rng.normal(0, 1e-3, (8, 22))
    params = dataclasses.replace(
        with_scale(base, 1.5), repeat=dataclasses.replace(base.repeat, chain_fraction=1.0)
    )
    a = starts(params, bank=bank)
    b = starts(dataclasses.replace(params, robust=RobustConfig(0.0)), bank=bank)
    np.testing.assert_array_equal(a, b)


def test_a_negative_scale_is_refused(base):
    from pipeline.config import load_raw, parse_params
    from pipeline.errors import ConfigError

    raw = load_raw(ROOT / "params.yaml")
    raw["robust"] = {"scale_max": -1.0}
    with pytest.raises(ConfigError, match="robust.scale_max"):
        parse_params(raw)


@pytest.mark.parametrize(
    ("knob", "field", "value"),
    [("landing_min_knee", "min_knee", 0.3), ("landing_max_speed", "max_speed", 0.1)],
)
def test_the_landing_leg_alone_trains_on_its_own_settle_rule(base, knob, field, value):
    """``robust.landing_min_knee`` / ``robust.landing_max_speed``: the robust chain's landing leg settles
    only with the knee bent / only slower (its ``settle.min_knee`` / ``settle.max_speed``, so its params
    hash names it); the push-off and flight legs and every nominal expert keep their params and hashes,
    so they are not retrained for it."""
    from pipeline.experts.train import params_hash

    on = dataclasses.replace(base, robust=dataclasses.replace(base.robust, **{knob: value}))
    off = dataclasses.replace(base, robust=dataclasses.replace(base.robust, **{knob: None}))
    assert getattr(on.robust_leg("landing").phase("landing").settle, field) == value
    nominal = getattr(off.phase("landing").settle, field)  # the knob changes its field only
    on_settle = on.robust_leg("landing").phase("landing").settle
    off_settle = off.robust_leg("landing").phase("landing").settle
    assert off_settle == dataclasses.replace(on_settle, **{field: nominal})
    assert getattr(on.phase("landing").settle, field) != value  # the nominal landing's rule is its own
    for ph in ("pushoff", "flight"):
        assert on.robust_leg(ph) == dataclasses.replace(off.robust_leg(ph), robust=on.robust)
        assert params_hash(on.robust_leg(ph), ph, robust_leg=True) == params_hash(
            off.robust_leg(ph), ph, robust_leg=True
        )
    for ph in ("pushoff", "flight", "landing"):
        assert params_hash(on, ph) == params_hash(off, ph)
    assert params_hash(on.robust_leg("landing"), "landing", robust_leg=True) != params_hash(
        off.robust_leg("landing"), "landing", robust_leg=True
    )


def test_the_robust_pushoff_legs_score_the_com_velocity_and_the_nominal_pushoff_does_not(base):
    """``robust.pushoff_velocity_com``: the push-off's robust and hand-over legs train with r_v on the
    CoM beside the base (their ``velocity_com``); the nominal push-off keeps its reward and its hash, so
    ``dvc repro`` goes on from the same nominal chain, and every leg of the robust chain is another
    expert (the flight and landing train on the new takeoffs). Off, every hash is what it was."""
    from pipeline.experts.train import params_hash

    on = dataclasses.replace(base, robust=dataclasses.replace(base.robust, pushoff_velocity_com=1.0))
    off = dataclasses.replace(base, robust=dataclasses.replace(base.robust, pushoff_velocity_com=None))
    assert on.robust_leg("pushoff").phase("pushoff").velocity_com == 1.0
    assert (
        off.robust_leg("pushoff").phase("pushoff").velocity_com == base.phase("pushoff").velocity_com == 0.0
    )
    assert on.phase("pushoff") == off.phase("pushoff")  # the nominal push-off's task
    for ph in ("pushoff", "flight", "landing"):
        assert params_hash(on, ph) == params_hash(off, ph)
        assert params_hash(on.robust_leg(ph), ph, robust_leg=True) != params_hash(
            off.robust_leg(ph), ph, robust_leg=True
        )
    flags = {"repeat": True, "robust_leg": True, "handover": True}
    assert params_hash(on.robust_leg("pushoff"), "pushoff", **flags) != params_hash(
        off.robust_leg("pushoff"), "pushoff", **flags
    )
    from pipeline.errors import ConfigError

    with pytest.raises(ConfigError, match="pushoff_velocity_com"):
        dataclasses.replace(base.robust, pushoff_velocity_com=-1.0)


@pytest.mark.parametrize("knob", ["landing_min_knee", "landing_max_speed"])
@pytest.mark.parametrize("value", [0.0, -0.3])
def test_a_landing_settle_override_must_be_positive(knob, value):
    from pipeline.config import load_raw, parse_params
    from pipeline.errors import ConfigError

    raw = load_raw(ROOT / "params.yaml")
    raw["robust"][knob] = value
    with pytest.raises(ConfigError, match=f"robust.{knob}"):
        parse_params(raw)


def test_the_flight_leg_places_the_foot_at_the_capture_point(base):
    """``robust.flight``: only the robust chain's flight leg scores the foot against the capture point,
    with its own r_c kernel and weight, posture weight and tilt bar; the push-off's robust leg and every
    nominal expert keep their hashes, the flight's and the landing's after it change."""
    from pipeline.config.schema import RobustFlightConfig
    from pipeline.experts.train import params_hash

    fl = RobustFlightConfig(
        omega_c=5.0, weight_c=1.0, posture_roll_pitch=3.0, max_tilt_deg=25.0, log_std=-1.5
    )
    on = dataclasses.replace(base, robust=dataclasses.replace(base.robust, flight=fl))
    off = dataclasses.replace(base, robust=dataclasses.replace(base.robust, flight=None))
    leg = on.robust_leg("flight")
    cfg, nominal = leg.phase("flight"), off.robust_leg("flight").phase("flight")
    assert cfg.capture_point and not nominal.capture_point
    assert cfg.omega["c"] == 5.0 and cfg.weights["c"] == 1.0 and cfg.posture_roll_pitch == 3.0
    others = lambda w: {k: v for k, v in w.items() if k != "c"}  # noqa: E731
    assert others(cfg.weights) == others(nominal.weights)
    bar = base.phases.success.flight_max_tilt_deg
    assert leg.phases.success.flight_max_tilt_deg == 25.0
    assert off.robust_leg("flight").phases.success.flight_max_tilt_deg == bar
    assert on.robust_leg("landing").phases == off.robust_leg("landing").phases  # the landing trains as before
    for ph in ("pushoff", "flight", "landing"):
        assert params_hash(on, ph) == params_hash(off, ph)  # the nominal experts
    assert params_hash(on.robust_leg("pushoff"), "pushoff", robust_leg=True) == params_hash(
        off.robust_leg("pushoff"), "pushoff", robust_leg=True
    )
    for ph in ("flight", "landing"):  # the flight is another one, and the landing learns from its touchdowns
        assert params_hash(on.robust_leg(ph), ph, robust_leg=True) != params_hash(
            off.robust_leg(ph), ph, robust_leg=True
        )


def test_the_flight_leg_keeps_its_last_policy(base):
    """``robust.flight.keep_last``: the robust chain's flight leg trains off ``train.select`` (its 25 deg
    validation saturates, so the best was the first of many ties: session 60), the nominal flight and the
    landing leg keep their selection; off, every leg keeps its hash (the release's); on, the flight leg
    and the legs after it are other experts, the push-off's robust leg and the nominal experts are not."""
    from pipeline.config.schema import RobustFlightConfig
    from pipeline.experts.train import params_hash

    fl = RobustFlightConfig(omega_c=5.0, weight_c=1.0, posture_roll_pitch=3.0, max_tilt_deg=25.0)
    off = dataclasses.replace(base, robust=dataclasses.replace(base.robust, flight=fl))
    on = dataclasses.replace(
        base, robust=dataclasses.replace(base.robust, flight=dataclasses.replace(fl, keep_last=True))
    )
    assert "flight" in base.train.select.phases
    assert "flight" not in on.robust_leg("flight").train.select.phases
    assert "flight" in off.robust_leg("flight").train.select.phases
    assert on.robust_leg("landing").train.select == base.train.select
    assert on.robust_leg("flight").phases == off.robust_leg("flight").phases  # the reward is the same
    for ph in ("pushoff", "flight", "landing"):
        assert params_hash(on, ph) == params_hash(off, ph)  # the nominal experts
    legs = {
        ph: [params_hash(p.robust_leg(ph), ph, robust_leg=True) for p in (on, off)]
        for ph in ("pushoff", "flight", "landing")
    }
    assert legs["pushoff"][0] == legs["pushoff"][1]
    assert legs["flight"][0] != legs["flight"][1] and legs["landing"][0] != legs["landing"][1]
    hand = [
        params_hash(p.robust_leg("pushoff"), "pushoff", robust_leg=True, handover=True) for p in (on, off)
    ]
    assert hand[0] != hand[1]  # the hand-over leg trains behind the new flight


@pytest.mark.parametrize("key", ["omega_c", "weight_c", "posture_roll_pitch", "max_tilt_deg"])
def test_a_robust_flight_setting_must_be_positive(key):
    from pipeline.config import load_raw, parse_params
    from pipeline.errors import ConfigError

    raw = load_raw(ROOT / "params.yaml")
    raw["robust"]["flight"] = {key: 0.0}
    with pytest.raises(ConfigError, match=f"robust.flight.{key}"):
        parse_params(raw)


@pytest.mark.parametrize("knob", ["draws", "draw_stride"])
def test_a_draw_count_must_be_positive(knob):
    from pipeline.config import load_raw, parse_params
    from pipeline.errors import ConfigError

    raw = load_raw(ROOT / "params.yaml")
    raw["robust"][knob] = 0
    with pytest.raises(ConfigError, match=f"robust.{knob}"):
        parse_params(raw)


@pytest.mark.parametrize("value", [-0.1, 1.5])
def test_a_draw_stop_share_must_be_a_share(value):
    from pipeline.config import load_raw, parse_params
    from pipeline.errors import ConfigError

    raw = load_raw(ROOT / "params.yaml")
    raw["robust"]["draw_stop_cycles"] = value
    with pytest.raises(ConfigError, match="robust.draw_stop_cycles"):
        parse_params(raw)


def _tiny_draws_params(*, draws: int, stop: float | None):
    """params.yaml at smoke size for whole-chain draws: 640 steps a leg, no hand-over leg, a 10-episode,
    2-cycle validation race, training seeds 3, 8, ... (``draw_stride`` 5), ``draw_stop_cycles`` ``stop``."""
    from pipeline.config import PhaseBudget

    p = load_params(ROOT / "params.yaml")
    race = dataclasses.replace(p.robust.handover_race, episodes=10, cycles=2)
    rob = dataclasses.replace(
        p.robust,
        timesteps_smoke=PhaseBudget(pushoff=640, flight=640, landing=640),
        handover_timesteps_smoke=0,
        handover_race=race,
        draws=draws,
        draw_stride=5,
        draw_stop_cycles=stop,
    )
    return dataclasses.replace(p, profile="smoke", robust=rob)


def test_no_draw_is_trained_after_one_good_enough(tmp_path):
    """``robust.draw_stop_cycles``: with the first draw's validation chains at or above it, the other
    draws are not trained; that draw is the chain and its record names the rule."""
    from pipeline.experts.train import DRAWS_DIR, train_robust_chain
    from tests.conftest import RELEASE

    p = _tiny_draws_params(draws=3, stop=0.0)  # any first draw is good enough
    chain = tmp_path / "chain"
    metas = train_robust_chain(p, RELEASE / "nominal", chain, seed=3, num_envs=10)
    rec = metas["pushoff"]["chain_draws"]
    assert [r["seed"] for r in rec["draws"]] == [3]
    assert rec["winner"] == 3 and rec["stop_cycles"] == 0.0
    assert sorted(d.name for d in (chain / DRAWS_DIR).iterdir()) == ["seed_3"]
    won = chain / DRAWS_DIR / "seed_3"
    for ph in ("pushoff", "flight", "landing"):
        assert (chain / ph / "model.zip").read_bytes() == (won / ph / "model.zip").read_bytes()


def test_the_best_of_several_robust_chain_draws_is_the_chain(tmp_path):
    """``robust.draws``: whole robust chains with training seeds ``seed``, ``seed + draw_stride``, each
    kept in ``<chain>/draws/seed_<s>``; the one with the best chain figures on the validation starts is
    copied into ``<chain>/<phase>`` with every draw's figures in its meta; each leg keeps the hash it has
    without draws, and a resumed run trains nothing again."""
    from pipeline.experts.train import DRAWS_DIR, params_hash, train_robust_chain
    from tests.conftest import RELEASE

    # no stop rule (params.yaml has one): both draws are trained whatever the first one scores
    p = _tiny_draws_params(draws=2, stop=None)
    chain = tmp_path / "chain"
    metas = train_robust_chain(p, RELEASE / "nominal", chain, seed=3, num_envs=10)
    rec = metas["pushoff"]["chain_draws"]
    assert [r["seed"] for r in rec["draws"]] == [3, 8]
    best = max(rec["draws"], key=lambda r: r["score"])
    assert rec["winner"] == best["seed"]
    for r in rec["draws"]:
        assert r["score"] == pytest.approx(r["nominal_cycles_success"] + r["table2_success"])
    won = chain / DRAWS_DIR / f"seed_{rec['winner']}"
    for ph in ("pushoff", "flight", "landing"):
        assert (chain / ph / "model.zip").read_bytes() == (won / ph / "model.zip").read_bytes()
        meta = json.loads((chain / ph / "meta.json").read_text())
        assert meta["chain_draws"] == rec and meta["seed"] == metas[ph]["seed"]
        one = dataclasses.replace(p, robust=dataclasses.replace(p.robust, draws=1))
        assert meta["params_hash"] == params_hash(one.robust_leg(ph), ph, robust_leg=True)
    stamp = {f: f.stat().st_mtime_ns for f in (chain / DRAWS_DIR).rglob("model.zip")}
    again = train_robust_chain(p, RELEASE / "nominal", chain, seed=3, num_envs=10, resume=True)
    assert again["pushoff"]["chain_draws"] == rec
    assert {f: f.stat().st_mtime_ns for f in (chain / DRAWS_DIR).rglob("model.zip")} == stamp
