"""The one rollout loop (pipeline/control/rollout.py) and the trajectories the evaluation records for
the report (pipeline/evaluation/matrix.py): what every consumer of the composed controller relies on."""

import dataclasses

import numpy as np
import pytest

from pipeline.control.composed import ComposedController
from pipeline.control.rollout import SwitchLog, Trajectory, record_fields, rollout
from pipeline.evaluation.matrix import (
    RECORDED,
    evaluate_matrix,
    load_trajectories,
    record_trajectories,
    save_trajectories,
)
from pipeline.experts.policy import load_experts
from tests.conftest import RELEASE

pytestmark = pytest.mark.integration


class FallWatch:
    """Done once every env has fallen or blown up at least once."""

    def __init__(self, n):
        self.fell = np.zeros(n, bool)
        self.steps = 0

    def update(self, ctl, rec):
        self.fell |= rec.fall | rec.blowup
        self.steps += 1

    def done(self):
        return self.fell


@pytest.fixture(scope="module")
def experts():
    return load_experts(RELEASE)


def test_rollout_stops_when_every_probe_with_a_say_is_done(experts, params):
    ctl = ComposedController(experts, params, num_envs=3, seed=0)
    traj = Trajectory(record_fields("phase", "qpos"))
    log = SwitchLog()
    # riders alone have no say: the rollout runs its full length
    assert rollout(ctl, [traj, log], max_steps=30) == 30
    a = traj.arrays()
    assert a["phase"].shape == (30, 3) and a["qpos"].shape == (30, 3, 13)
    assert a["qpos"][0].base is not ctl.sim.qpos  # frames are copies, not views of the live state
    # a probe with a say ends it early; the riders saw exactly the same steps
    ctl = ComposedController(experts, params, num_envs=3, seed=0)
    traj = Trajectory(record_fields("phase"))

    class Steps:
        def __init__(self):
            self.n = 0

        def update(self, ctl, rec):
            self.n += 1

        def done(self):
            return self.n >= 7

    s = Steps()
    assert rollout(ctl, [traj, s], max_steps=30) == 7
    assert len(traj.frames["phase"]) == 7
    np.testing.assert_array_equal(traj.arrays()["phase"], a["phase"][:7])  # same seed, same steps


def test_rollout_respawns_fallen_envs_only_when_asked(experts, params):
    # hold the joints with zero torque from a disturbed start: the robot falls within ~2 s
    zero = {k: type("Z", (), {"act": staticmethod(lambda s: np.zeros((len(s), 6)))})() for k in (1, 2, 3)}
    for respawn in (False, True):
        ctl = ComposedController(zero, params, num_envs=2, seed=1)
        w = FallWatch(2)
        steps = rollout(ctl, [w], max_steps=400, respawn=respawn)
        assert w.fell.all() and steps < 400
        # held dead without respawn; a fresh start (alive, next episode) with it
        assert ctl.alive.any() == respawn
        assert (ctl.episode > 0).any() == respawn


def test_matrix_records_what_the_report_needs_and_the_cli_records_the_same(experts, params, tmp_path):
    ev = dataclasses.replace(params.evaluate, episodes=4, seeds=(1,), max_time=1.0, record_envs=2)
    p = dataclasses.replace(params, evaluate=ev)
    recorded: dict = {}
    evaluate_matrix(RELEASE, p, variants=("hard",), recorded=recorded)
    assert set(recorded) == {("hard", c) for c in RECORDED}
    rec = recorded[("hard", "disturbed")]
    assert rec["seed"] == 1 and rec["success"].shape == (2,)
    assert {"top", "h", "phase", "a_final", "a_trans", "qpos", "live"} <= set(rec["trajectory"])
    assert rec["trajectory"]["qpos"].shape[1:] == (2, 13)
    path = save_trajectories(tmp_path / "t.npz", recorded)
    assert not list(tmp_path.glob(".*tmp*"))
    back = load_trajectories(path)
    for k, r in recorded.items():
        assert back[k]["seed"] == r["seed"]
        np.testing.assert_array_equal(back[k]["success"], r["success"])
        for f, x in r["trajectory"].items():
            np.testing.assert_array_equal(back[k]["trajectory"][f], x)
        for f, x in r["points"].items():
            np.testing.assert_array_equal(back[k]["points"][f], x)
    # `jump report` on models without a recorded matrix records the same envs on the same starts
    # (torch's batched inference differs in the last bits with the batch size, and the touchdown's
    # contacts amplify it: the session-56 release, 4 envs against 2, is within 1e-5 rad for 0.84 s,
    # 0.07 rad apart at 1 s)
    again = record_trajectories(RELEASE, p, variants=["hard"])
    for k, r in recorded.items():
        np.testing.assert_array_equal(again[k]["success"], r["success"])
        t = min(len(again[k]["trajectory"]["qpos"]), len(r["trajectory"]["qpos"]))
        np.testing.assert_array_equal(again[k]["trajectory"]["phase"][:t], r["trajectory"]["phase"][:t])
        a, b = again[k]["trajectory"]["qpos"][:80], r["trajectory"]["qpos"][:80]  # the first 0.8 s
        np.testing.assert_allclose(a, b, atol=1e-5)


def test_missing_trajectories_are_one_clear_error(tmp_path):
    from pipeline.errors import JumpError

    with pytest.raises(JumpError, match="no recorded trajectories"):
        load_trajectories(tmp_path / "none.npz")
