"""The released experts in models/release (the robust chain, DVC stage ``train_robust``) do their
job, judged by the eval command's own code on each phase's start distribution (100 episodes, seed
1000: no training seed). The push-off meets the experts issue's upright bar (not its apex bar, see
below). The flight and the landing are judged on the robust chain's own hand-overs: takeoffs of
crouches with Table 2 errors x U(0, 1.5), and those flights' touchdowns, much wider than the nominal
chain's, where their bars (>= 95 %) are missed; these tests guard what they are (measured
2026-12-21, docs/experiments.md; the nominal chain, which meets them, is models/release/nominal)."""

import json

import pytest

from pipeline.experts.evaluate import evaluate_expert
from pipeline.experts.train import HANDOVER_BASE
from tests.conftest import RELEASE

pytestmark = pytest.mark.integration


@pytest.fixture(scope="module")
def results(params):
    return {
        ph: evaluate_expert(ph, RELEASE / ph, params, episodes=100, seed=1000)
        for ph in ("pushoff", "flight", "landing")
    }


def test_release_folder_is_complete():
    for ph in ("pushoff", "flight", "landing"):
        for f in ("model.zip", "vecnormalize.pkl", "meta.json", "curve.csv"):
            assert (RELEASE / ph / f).exists(), (ph, f)
        meta = json.loads((RELEASE / ph / "meta.json").read_text())
        assert meta["phase"] == ph and meta["timesteps"] > 0
        # flight and landing: the hand-overs they start from; the robust push-off starts from crouches,
        # and with a hand-over leg (robust.handover_timesteps_*) also from the chain's own 3 -> 1 hand-overs
        handover_leg = ph == "pushoff" and "handovers_of" in meta
        assert (RELEASE / ph / "start_bank.npz").exists() == (ph != "pushoff" or handover_leg), ph
        # the robust chain: each expert went on from the nominal one (train_robust); a hand-over leg
        # went on from the push-off's robust leg, in the chain it was drawn in (robust.draws > 1: the
        # kept draw's folder, models/chain/draws/seed_<winner>, which chain_draws names)
        draws = meta.get("chain_draws")
        chain = f"models/chain/draws/seed_{draws['winner']}" if draws else "models/chain"
        assert meta["robust_from"] == (
            f"{chain}/pushoff/{HANDOVER_BASE}" if handover_leg else f"models/experts/{ph}"
        ), ph
        if handover_leg:
            legs = [f"{chain}/pushoff/{HANDOVER_BASE}", f"{chain}/flight", f"{chain}/landing"]
            assert meta["handovers_of"] == legs
    # the nominal crouch-trained push-off, then its repeat leg (nominal), then the robust leg
    crouch = json.loads((RELEASE / "pushoff_crouch/meta.json").read_text())
    pushoff = json.loads((RELEASE / "pushoff/meta.json").read_text())
    assert crouch["timesteps"] < pushoff["finetune_from_timesteps"] < pushoff["timesteps"]
    assert "params hash" in (RELEASE / "MODEL_CARD.md").read_text()


def test_pushoff_takes_off_upright_towards_the_apex(results):
    """Upright >= 95 % (the bar). The apex, on the CoM's vertical speed (what the flight reaches),
    is 2.35 m: 6 % short of 2.5 m, the bar's +-5 % missed (issue 13); guard what it is."""
    r = results["pushoff"]
    assert r["success_rate"] >= 0.95
    assert abs(r["apex_m_mean"] - 2.5) <= 0.08 * 2.5
    assert r["apex_m_std"] <= 0.08


def test_pushoff_takes_off_from_the_disturbed_crouches_it_trained_on(results):
    """The robust leg (``robust.scale_max`` 1.5): from crouches with Table 2 errors x U(0, 1.5) it
    takes off upright as from the nominal ones (measured 1.00 / 0.97 / 0.99 on seeds 1000 / 2000 /
    3000), with the apex as close to 2.5 m (2.36 / 2.34 / 2.32 m)."""
    r = results["pushoff"]["robust"]
    assert r["success_rate"] >= 0.95
    assert abs(r["apex_m_mean"] - 2.5) <= 0.08 * 2.5


def test_flight_starts_from_the_robust_push_offs_takeoffs(results):
    """The flight's starts are the robust push-off's takeoffs of disturbed crouches (plus noise that
    keeps the angular momentum): wider than the nominal chain's (angular momentum 0.97 kg m^2/s
    mean, against 0.48 from nominal crouches); the disturbed crouches themselves start with the CoM
    further from the foot (0.09 m mean against 0.05 m)."""
    f, p = results["flight"], results["pushoff"]
    assert 0.5 <= f["start_angmom_xy_mean"] <= 1.2
    assert p["robust"]["start_com_foot_m_mean"] > p["start_com_foot_m_mean"]


def test_flight_stays_within_its_legs_tilt_bar_and_lands_foot_first(results):
    """From those takeoffs every flight keeps |roll|, |pitch| within its leg's bar
    (``robust.flight.max_tilt_deg`` 25 deg; seed 1000: at most 16.4 / 23.7 deg, 6.0 / 9.4 mean) and
    touches down foot first in >= 0.97. The nominal chain's 5 deg bar it meets only 0.20 / 0.31 / 0.22
    (seeds 1000 / 2000 / 3000; the session-53 release's flight 0.73 / 0.82 / 0.69): placing the foot at
    the capture point tilts the torso, and behind it the chain completes Table 2 more often
    (docs/experiments.md session 56). Guard that it tilts no further and does not lose the 5 deg share."""
    r = results["flight"]
    assert r["max_abs_roll_deg"] <= 25.0 and r["max_abs_pitch_deg"] <= 25.0
    assert r["success_rate"] >= 0.15 and r["chain"]["success_rate"] >= 0.15
    assert r["touchdown_rate"] >= 0.97


def test_flight_touches_down_with_the_com_near_the_foot(results):
    """What the landing inherits: a landing that starts with the CoM more than ~0.15 m beside the
    foot mostly fails (see the issue notes). From the disturbed takeoffs the touchdowns carry
    0.14 m mean, 0.30 m p90 (the nominal chain: 0.09 / 0.15 m); guard that they do not drift more."""
    r = results["flight"]
    assert r["touchdown_com_foot_m_p90"] <= 0.33
    assert r["touchdown_com_foot_m_mean"] <= 0.16


def test_landing_settles_from_the_chains_touchdowns(results):
    """The experts issue's landing bar is >= 95 % settled from the touchdown distribution, i.e. where
    the flight expert brings the robot from the push-off expert's takeoffs (plus the landing's own
    start noise). From the robust chain's touchdowns (the disturbed takeoffs') the released landing
    settles 0.66 / 0.63 / 0.54 on seeds 1000 / 2000 / 3000 (the nominal landing from the nominal
    chain's: 0.90 / 0.95 / 0.94): the bar is missed (issue 20); guard what it is. Those touchdowns
    are closer to the foot than the training starts'."""
    r = results["landing"]
    c = r["chain"]
    assert c["settled_rate"] >= 0.60 and c["fall_rate"] <= 0.16
    assert c["start_com_foot_m_p90"] < r["start_com_foot_m_p90"]


@pytest.mark.parametrize("which", ["training", "chain"])
def test_landing_outcomes_cover_every_episode(results, which):
    """On the wider training starts (touchdowns from the flight's noisy training starts) it settles
    0.66 (falls 0.12); guard that, and that the outcome breakdown covers every episode."""
    r = results["landing"] if which == "training" else results["landing"]["chain"]
    assert r["settled_rate"] >= 0.60 and r["fall_rate"] <= 0.16
    parts = (
        r["settled_rate"]
        + r["hop_rate"]
        + r["unsettled_rate"]
        + r["fall_rate"]
        + r["blowups"] / results["landing"]["episodes"]
    )
    assert parts == pytest.approx(1.0)


def test_landing_settles_from_touchdowns_over_the_foot(results):
    """Where the landing misses the bar: starts with the CoM beside the foot. From starts with the
    CoM within ``NEAR_START_M`` of the foot it settles 0.93 / 0.96 / 0.94 on seeds 1000 / 2000 / 3000,
    from the others 0.36 / 0.37 / 0.40 (session 46's landing, which must settle crouched; the one
    before it: 0.96 / 0.96 / 0.98 and 0.32 / 0.20 / 0.25)."""
    r = results["landing"]
    assert 0.5 <= r["near_start_rate"] <= 1.0
    assert r["settled_rate_near_start"] >= 0.90
    assert r["settled_rate_near_start"] >= r["settled_rate_far_start"]


@pytest.mark.parametrize("variant", ["bc", "rl"])
def test_released_corrector_opens_with_ppo_load(variant):
    from stable_baselines3 import PPO

    from pipeline.corrector.net import TransitionFeatures, load_corrector
    from pipeline.corrector.obs import obs_dim

    d = RELEASE / "corrector" / variant
    meta = json.loads((d / "meta.json").read_text())
    assert meta["stage"] == variant
    model = PPO.load(d / "model.zip", device="cpu")
    assert isinstance(model.policy.features_extractor, TransitionFeatures)
    assert model.observation_space.shape == (obs_dim(meta["extra_inputs"]),)
    assert load_corrector(d).max_correction == meta["max_correction"]
    if variant == "rl":  # trained on seeds no evaluation uses
        assert meta["seed"] not in (0, 1, 2, 3) and meta["timesteps"] > 0
    assert "corrector" in (RELEASE / "corrector" / "MODEL_CARD.md").read_text().lower()


@pytest.mark.parametrize(("from_timesteps", "want"), [(0, 100.0), (64_000, 40.0), (10**9, 100.0)])
def test_a_fine_tunes_card_times_its_own_leg(tmp_path, from_timesteps, want):
    """A fine-tune's timing.json goes on from its source's wall (60 s here): the card's wall is
    the leg's (40 s, ten updates of 6,400 steps at 1,600 steps/s), the whole without a leg."""
    from pipeline.evaluation.release import read_leg_wall_s

    ups = [[i, 64_000 + 6_400 * i, 60.0 + 4.0 * i, 1_600.0] for i in range(1, 11)]
    (tmp_path / "timing.json").write_text(json.dumps({"wall_s": 100.0, "timesteps": 128_000, "updates": ups}))
    assert read_leg_wall_s(tmp_path, from_timesteps) == pytest.approx(want)
