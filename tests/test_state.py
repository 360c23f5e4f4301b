"""The 22-d state layout (paper Eq. 2), pinned against MuJoCo's own data."""

import mujoco
import numpy as np
import pytest

from pipeline.robot import state as S
from pipeline.robot.model import load_model
from tests.conftest import turned

pytestmark = pytest.mark.unit


def test_layout_order_is_the_papers():
    assert S.STATE_NAMES[:10] == (
        "h",
        "vx",
        "vy",
        "vz",
        "roll",
        "pitch",
        "yaw",
        "roll_rate",
        "pitch_rate",
        "yaw_rate",
    )
    assert S.STATE_NAMES[10:16] == tuple(f"q{i}" for i in range(1, 7))
    assert S.STATE_NAMES[16:] == tuple(f"dq{i}" for i in range(1, 7))
    assert S.STATE_DIM == 22


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_build_state_matches_mujoco(seed):
    m = load_model()
    d = mujoco.MjData(m)
    rng = np.random.default_rng(seed)
    rpy = rng.uniform(-0.6, 0.6, 3)
    d.qpos[0:3] = rng.uniform(-1, 1, 3) + [0, 0, 1.5]
    d.qpos[3:7] = S.rpy_to_quat(rpy[None])[0]
    d.qpos[7:13] = rng.uniform(-0.4, 0.4, 6)
    d.qvel[:] = rng.normal(size=m.nv)
    mujoco.mj_forward(m, d)
    s = S.build_state(d.qpos[None], d.qvel[None])[0]
    assert s.shape == (22,)
    assert s[S.H] == pytest.approx(d.site("top").xpos[2], abs=1e-9)
    np.testing.assert_allclose(s[S.LIN_VEL], d.qvel[0:3])
    np.testing.assert_allclose(s[S.RPY], rpy, atol=1e-9)
    # roll/pitch/yaw recompose MuJoCo's own rotation matrix of the base (ZYX)
    r, p, y = s[S.RPY]
    rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    np.testing.assert_allclose(rz @ ry @ rx, d.xmat[m.body("torso").id].reshape(3, 3), atol=1e-9)
    # rates are the base-frame angular velocity a gyro reads
    np.testing.assert_allclose(s[S.ANG_VEL], d.qvel[3:6])
    for i in range(6):
        j = m.joint(i + 1)
        assert s[S.JOINT_POS][i] == d.qpos[j.qposadr[0]]
        assert s[S.JOINT_VEL][i] == d.qvel[j.dofadr[0]]


def test_build_state_is_vectorised():
    q = np.zeros((5, 13))
    q[:, 3] = 1.0
    q[:, 2] = np.arange(5)
    s = S.build_state(q, np.zeros((5, 12)))
    assert s.shape == (5, 22)
    np.testing.assert_allclose(s[:, 0], np.arange(5) + 0.7)


@pytest.mark.parametrize("angle", [0.3, -1.2, 3.0])
def test_heading_frame_does_not_see_a_turn(angle):
    rng = np.random.default_rng(1)
    x = rng.normal(size=(5, S.STATE_DIM))
    x[:, S.YAW] = rng.uniform(-np.pi, np.pi, 5)
    a, b = S.heading_frame(x), S.heading_frame(turned(x, angle))
    np.testing.assert_allclose(a, b, atol=1e-12)
    assert (a[:, S.YAW] == 0).all()
    # speed kept, everything else untouched, input not modified
    np.testing.assert_allclose(np.hypot(a[:, 1], a[:, 2]), np.hypot(x[:, 1], x[:, 2]))
    keep = [i for i in range(S.STATE_DIM) if i not in (1, 2, S.YAW)]
    np.testing.assert_array_equal(a[:, keep], x[:, keep])


def test_heading_frame_of_a_robot_walking_forward():
    x = np.zeros((1, S.STATE_DIM))
    x[0, S.YAW] = np.pi / 2  # facing +y ...
    x[0, 2] = 0.5  # ... and moving along +y: forward at 0.5 m/s
    np.testing.assert_allclose(S.heading_frame(x)[0, 1:3], [0.5, 0.0], atol=1e-12)
