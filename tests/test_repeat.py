"""Repeated jumping: the chain's 3 -> 1 hand-overs as push-off starts (params ``repeat``), mixed with
the push-off's own crouches, and the push-off judged from them."""

import dataclasses
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pipeline.envs.bank import StartBank
from pipeline.envs.phase_env import BatchedJumpEnv
from pipeline.experts.banks import chain_handover_states
from pipeline.experts.evaluate import evaluate_expert_seeds, summary
from pipeline.experts.policy import load_experts
from pipeline.robot import state as S
from tests.conftest import RELEASE, ROOT

pytestmark = pytest.mark.integration


JUMP = str(Path(sys.executable).with_name("jump"))


@pytest.fixture(scope="module")
def handovers(params):
    return chain_handover_states(load_experts(RELEASE), params, cycles=1, n=24, seed=3)


def with_fraction(params, f):
    return dataclasses.replace(params, repeat=dataclasses.replace(params.repeat, chain_fraction=f))


def test_handovers_are_where_the_settle_guard_fires(params, handovers):
    tr = params.transitions
    assert len(handovers) >= 12  # most of 24 envs land and settle
    assert (np.linalg.norm(handovers[:, S.LIN_VEL], axis=1) < tr.settle_speed).all()
    assert (handovers[:, S.H] <= tr.settle_max_height).all()


@pytest.mark.parametrize("fraction", [0.0, 0.5, 1.0])
def test_pushoff_starts_mix_handovers_and_crouches(params, handovers, fraction):
    env = BatchedJumpEnv(
        "pushoff", num_envs=200, params=with_fraction(params, fraction), seed=4, start_bank=handovers
    )
    starts = env.reset()
    # a hand-over start is a bank state plus the push-off's small noise: its joints stay near one;
    # a crouch is a squat (0, 0, phi, 0, 2 phi, phi) plus noise, far from every hand-over
    gap = np.abs(starts[:, None, S.JOINT_POS] - handovers[None, :, S.JOINT_POS]).max(axis=-1).min(axis=1)
    from_bank = gap < 0.2
    assert abs(from_bank.mean() - fraction) < 0.1
    foot = env.core.sim.foot_min_z()
    np.testing.assert_allclose(foot[from_bank], 0.0, atol=2e-3)  # grounded: standing on its foot


def test_pushoff_judged_from_its_handovers_on_each_seed(params, handovers, tmp_path):
    d = tmp_path / "pushoff"
    shutil.copytree(RELEASE / "pushoff", d)
    StartBank(handovers, None, {"phase": "pushoff"}).save(d)
    r = evaluate_expert_seeds("pushoff", d, params, episodes=8, seeds=[1000, 2000])
    assert r["seeds"] == [1000, 2000] and len(r["per_seed"]) == 2
    assert len(r["chain_apex_within_5pct_rate_per_seed"]) == 2
    assert r["per_seed"][0]["chain"]["episode_steps_mean"] > 0
    assert "from the 3 -> 1 hand-overs" in summary(r)


def test_repeat_leg_needs_a_crouch_trained_pushoff(tmp_path):
    r = subprocess.run(
        [JUMP, "train-pushoff-repeat", "--crouch", str(tmp_path / "none"), "--out", str(tmp_path / "o")],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert r.returncode != 0
    assert "no crouch-trained push-off expert" in r.stdout + r.stderr
    assert not (tmp_path / "o").exists()
