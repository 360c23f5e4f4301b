"""The transition manager's guards (paper Eq. 6 as documented), boundaries included."""

import numpy as np
import pytest

from pipeline.config import TRANSITIONS
from pipeline.robot import state as S
from pipeline.task.transitions import next_phase, transition_id

pytestmark = pytest.mark.unit


def st(h=1.8, vx=0.0, vz=0.0):
    s = np.zeros((1, 22))
    s[0, S.H], s[0, 1], s[0, 3] = h, vx, vz
    return s


@pytest.fixture()
def cfg(params):
    return params.transitions


def nxt(cfg, phase, s, foot=0.0, t=0.0):
    return int(next_phase(np.array([phase]), s, np.array([foot]), np.array([t]), cfg)[0])


def test_takeoff_guard(cfg):
    c = cfg.takeoff_foot_clearance
    assert nxt(cfg, 1, st(vz=2.0), foot=c + 1e-4) == 2
    assert nxt(cfg, 1, st(vz=2.0), foot=c) == 1  # on the boundary: not yet
    assert nxt(cfg, 1, st(vz=-0.1), foot=c + 0.1) == 1  # foot up but falling back: no takeoff
    assert nxt(cfg, 1, st(vz=2.0), foot=0.0) == 1


def test_landing_prep_guard(cfg):
    hp = cfg.landing_prep_height
    assert nxt(cfg, 2, st(h=hp - 1e-3, vz=-1.0)) == 3
    assert nxt(cfg, 2, st(h=hp, vz=-1.0)) == 2  # boundary: strictly below
    assert nxt(cfg, 2, st(h=hp - 0.2, vz=1.0)) == 2  # still rising after takeoff: stay in flight
    assert nxt(cfg, 2, st(h=2.4, vz=-0.5)) == 2


def test_settle_guard(cfg):
    t, v, hmax = cfg.settle_min_time, cfg.settle_speed, cfg.settle_max_height
    assert nxt(cfg, 3, st(h=hmax, vx=v - 1e-3), t=t) == 1  # boundaries t and h are inclusive
    assert nxt(cfg, 3, st(h=hmax, vx=v - 1e-3), t=t - 1e-3) == 3
    assert nxt(cfg, 3, st(h=hmax, vx=v), t=t) == 3  # speed strictly below
    assert nxt(cfg, 3, st(h=hmax + 1e-3, vx=0.0), t=t) == 3  # standing too tall


def test_settle_min_knee_guard(cfg):
    """``settle_min_knee``: 3 -> 1 also needs the knee bent that much (None: any knee)."""
    import dataclasses

    t, hmax = cfg.settle_min_time, cfg.settle_max_height
    straight, bent = st(h=hmax), st(h=hmax)
    straight[0, S.KNEE], bent[0, S.KNEE] = -0.08, 0.5
    assert cfg.settle_min_knee is None and nxt(cfg, 3, straight, t=t) == 1
    c = dataclasses.replace(cfg, settle_min_knee=0.3)
    assert nxt(c, 3, straight, t=t) == 3
    assert nxt(c, 3, bent, t=t) == 1


def test_guards_only_fire_from_their_phase(cfg):
    # a takeoff-like state in landing, a descending state in push-off: nothing happens
    assert nxt(cfg, 3, st(vz=2.0), foot=0.5, t=0.1) == 3
    assert nxt(cfg, 1, st(h=1.5, vz=-1.0), t=5.0) == 1


def test_vectorised_and_pure(cfg):
    phase = np.array([1, 2, 3, 1])
    s = np.concatenate([st(vz=2.0), st(h=1.5, vz=-1.0), st(h=1.7), st()])
    foot = np.array([0.1, 0.5, 0.0, 0.0])
    t = np.array([0.1, 0.3, 1.0, 0.0])
    before = (phase.copy(), s.copy())
    out = next_phase(phase, s, foot, t, cfg)
    np.testing.assert_array_equal(out, [2, 3, 1, 1])
    np.testing.assert_array_equal(phase, before[0])
    np.testing.assert_array_equal(s, before[1])
    tid = transition_id(phase, out)
    assert [TRANSITIONS[i] if i >= 0 else None for i in tid] == ["t12", "t23", "t31", None]


def test_windows_are_the_papers(cfg):
    assert cfg.windows == {"t31": 0.2, "t12": 0.5, "t23": 1.0}
