"""The robot in one dict: dimensions, masses, limits and the state layout (``jump env info``)."""

from __future__ import annotations

import mujoco

from pipeline.robot.model import (
    JOINT_NAMES,
    NUM_JOINTS,
    STANDING_TOP_HEIGHT,
    _cached_model,
    model_path,
    torque_limits,
)
from pipeline.robot.state import STATE_NAMES


def robot_info(model: mujoco.MjModel | None = None) -> dict:
    """Dimensions, masses, limits and the state layout, for ``jump env info`` and the docs."""
    m = model or _cached_model()
    bodies = {m.body(i).name: float(m.body_mass[i]) for i in range(1, m.nbody)}
    ranges = {
        JOINT_NAMES[i]: [float(x) for x in m.jnt_range[m.joint(JOINT_NAMES[i]).id]] for i in range(NUM_JOINTS)
    }
    return {
        "mjcf": str(model_path()),
        "physics_timestep_s": float(m.opt.timestep),
        "total_mass_kg": float(m.body_subtreemass[1]),
        "body_masses_kg": bodies,
        "segment_lengths_m": {
            "sole_to_ankle": 0.07,
            "shank": 0.45,
            "thigh": 0.45,
            "hip_to_waist": 0.12,
            "waist_to_top": 0.70,
        },
        "standing_top_height_m": STANDING_TOP_HEIGHT,
        "joints": list(JOINT_NAMES),
        "joint_ranges_rad": ranges,
        "torque_limits_Nm": dict(zip(JOINT_NAMES, torque_limits(m).tolist(), strict=True)),
        "state_layout": list(STATE_NAMES),
        "action": "6 joint torques, policy output in [-1, 1] times the torque limits",
    }
