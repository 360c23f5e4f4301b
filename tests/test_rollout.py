"""The one rollout loop (pipeline/control/rollout.py): what every consumer of the composed controller
relies on."""

import numpy as np
import pytest

from pipeline.control.composed import ComposedController
from pipeline.control.rollout import SwitchLog, Trajectory, record_fields, rollout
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
