"""The robot: joint numbering, torque actuators, and a 2.5 m apex reachable from physics."""

import mujoco
import numpy as np
import pytest

from pipeline.robot.info import robot_info
from pipeline.robot.model import JOINT_NAMES, load_model, squat_pose, torque_limits

pytestmark = pytest.mark.unit


def test_six_torque_controlled_hinges_numbered_like_the_paper():
    m = load_model()
    assert m.njnt == 7 and m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    assert all(m.jnt_type[i] == mujoco.mjtJoint.mjJNT_HINGE for i in range(1, 7))
    assert [m.joint(i).name for i in range(1, 7)] == list(JOINT_NAMES)
    assert JOINT_NAMES[2] == "j3_hip_pitch" and JOINT_NAMES[4] == "j5_knee"
    assert m.nu == 6
    for i in range(6):
        assert m.actuator_trntype[i] == mujoco.mjtTrn.mjTRN_JOINT
        assert m.actuator_trnid[i, 0] == i + 1  # motor i drives joint i+1
        np.testing.assert_allclose(m.actuator_ctrlrange[i], [-1, 1])
    assert (torque_limits(m) > 0).all()
    info = robot_info(m)
    assert info["total_mass_kg"] > 20 and len(info["state_layout"]) == 22


def test_standing_top_height():
    m = load_model()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    assert abs(d.site("top").xpos[2] - robot_info()["standing_top_height_m"]) < 0.01


def _scripted_jump(phi: float) -> float:
    """A non-learned jump: crouch to squat depth phi, then full-torque extension (PD with
    saturation) and hold the extended pose in flight. Returns the highest top height reached."""
    m = load_model()
    d = mujoco.MjData(m)
    d.qpos[7:13] = squat_pose(phi)
    mujoco.mj_kinematics(m, d)
    g = m.geom("foot").id
    corners = [
        d.geom_xpos[g] + d.geom_xmat[g].reshape(3, 3) @ (m.geom_size[g] * [sx, sy, sz])
        for sx in (-1, 1)
        for sy in (-1, 1)
        for sz in (-1, 1)
    ]
    d.qpos[2] -= min(c[2] for c in corners)
    mujoco.mj_forward(m, d)
    gear = torque_limits(m)
    target = np.array([0, 0, 0, 0, 0, -0.3])
    apex = 0.0
    for _ in range(150):
        tau = 3000 * (target - d.qpos[7:13]) - 50 * d.qvel[6:12]
        d.ctrl[:] = np.clip(tau / gear, -1, 1)
        mujoco.mj_step(m, d, nstep=5)
        apex = max(apex, d.site("top").xpos[2])
    return apex


def test_target_apex_is_physically_reachable():
    # the best of a few crouch depths of a crude bang-bang push must clear the 2.5 m target
    assert max(_scripted_jump(phi) for phi in (0.7, 0.9)) >= 2.5
