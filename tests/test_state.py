"""The 22-d state layout (paper Eq. 2), pinned against MuJoCo's own data."""

import mujoco
import numpy as np
import pytest

from pipeline import state as S
from pipeline.robot import load_model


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
