"""`jump evaluate` and the composed controller on the released experts."""

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pipeline.control.composed import ComposedController
from pipeline.errors import JumpError
from pipeline.experts.policy import load_experts
from pipeline.task.disturbance import NOMINAL, Disturbance, sample_disturbance
from tests.conftest import RELEASE, ROOT

pytestmark = pytest.mark.integration

JUMP = str(Path(sys.executable).with_name("jump"))


def jump(*args, check=True):
    return subprocess.run([JUMP, *args], cwd=ROOT, capture_output=True, text=True, check=check)


@pytest.mark.parametrize("disturb", ["none", "table2"])
def test_evaluate_cell(tmp_path, disturb):
    out = tmp_path / "cell.json"
    jump("evaluate", "--controller", str(RELEASE), "--variant", "hard", "--disturb", disturb,
         "--episodes", "10", "--seed", "0", "--out", str(out))  # fmt: skip
    res = json.loads(out.read_text())
    for k in ("variant", "disturb", "episodes", "seed", "success_rate", "apex_m_mean", "apex_m_std",
              "landing_x_m_mean", "landing_x_m_std", "landing_y_m_mean", "landing_y_m_std"):  # fmt: skip
        assert k in res, k
    assert set(res["switch_action_jump_max"]) == {"t31", "t12", "t23"}
    assert res["disturb"] == disturb and res["episodes"] == 10 and 0 <= res["success_rate"] <= 1


def test_cycles_survival_apex_and_switch_figures(params):
    """K cycles: survival falls cycle by cycle and ends at the success rate; the first cycle's
    figures are K = 1's; every switch has a posture-rate jump; landing is also against the start."""
    from pipeline.evaluation.matrix import evaluate

    one = evaluate(RELEASE, params, episodes=12, seed=11)
    three = evaluate(RELEASE, params, episodes=12, seed=11, cycles=3)
    surv = three["survival_per_cycle"]
    assert len(surv) == 3 and surv[0] == one["success_rate"] and np.all(np.diff(surv) <= 0)
    assert three["success_rate"] == surv[-1]
    assert three["apex_m_mean_per_cycle"][0] == pytest.approx(one["apex_m_mean"], abs=0.02)
    assert three["apex_m_mean_per_cycle"][1] > 1.8  # the second jump leaves the floor (~1.98 m today)
    for k in ("landing_x_m_mean", "landing_y_m_std"):  # the landing figures are the first jump's
        assert three[k] == one[k]
    for t, jump_max in one["switch_action_jump_max"].items():  # a max over every cycle's switches
        assert three["switch_action_jump_max"][t] >= jump_max
    for k in ("switch_roll_rate_jump_max", "switch_pitch_rate_jump_max"):
        assert all(v > 0 for v in one[k].values()), k  # every switch happened and moved the base
    # the robot starts on the spot it takes off from (within a few cm): both landing figures agree
    assert abs(one["landing_vs_start_x_m_mean"] - one["landing_x_m_mean"]) < 0.05


@pytest.mark.parametrize("disturb, cycles", [("none", 3), ("table2", 1)])
def test_training_judges_a_chain_by_the_matrix_success_rule(params, disturb, cycles):
    """The hand-over race's judge (``pipeline.experts.chain.chain_success``, below the evaluation
    layer) gives the matrix's success rate on the same starts, for several cycles and under Table 2."""
    from pipeline.evaluation.matrix import evaluate
    from pipeline.experts.chain import chain_success

    dist = Disturbance.table2(1.0) if disturb == "table2" else NOMINAL
    cell = evaluate(RELEASE, params, episodes=16, seed=5, cycles=cycles, disturbance=dist)
    got = chain_success(load_experts(RELEASE), params, disturbance=dist, cycles=cycles, episodes=16, seed=5)
    assert got == cell["success_rate"]
    if disturb == "table2":
        assert 0 < got < 1  # the release chain falls on some Table 2 starts (about half)


def test_where_the_episodes_end_and_the_per_cycle_figures(params):
    """Every failed episode is counted once, in the phase it fell in (or as a timeout); each cycle's
    takeoff angular momentum, touchdown offset and hand-over knee are measured, the first cycle's the
    same with K = 1 and K = 3; under Table 2 the falls are in the landing (docs/experiments.md)."""
    from pipeline.evaluation.matrix import evaluate

    one = evaluate(RELEASE, params, episodes=12, seed=11)
    three = evaluate(RELEASE, params, episodes=12, seed=11, cycles=3)
    t2 = evaluate(RELEASE, params, episodes=30, seed=11, disturbance=Disturbance.table2(2.0))
    for cell in (one, three, t2):
        share = cell["failure_share"]
        assert set(share) == {"pushoff", "flight", "landing", "timeout"}
        assert sum(share.values()) == pytest.approx(1.0 - cell["success_rate"])
    assert t2["success_rate"] < 0.9 and t2["failure_share"]["landing"] > 0.5 * (1 - t2["success_rate"])
    for k in ("takeoff_angmom_xy_mean_per_cycle", "touchdown_com_foot_m_mean_per_cycle",
              "handover_knee_rad_mean_per_cycle"):  # fmt: skip
        assert len(three[k]) == 3 and len(one[k]) == 1, k
        assert three[k][0] == pytest.approx(one[k][0]), k
    assert all(0.0 < x < 3.0 for x in three["takeoff_angmom_xy_mean_per_cycle"])
    assert all(0.0 <= x < 0.3 for x in three["touchdown_com_foot_m_mean_per_cycle"])
    assert all(0.1 < x < 1.2 for x in three["handover_knee_rad_mean_per_cycle"])  # a crouch to push from


def test_same_seed_same_starts_for_every_variant(params):
    experts = load_experts(RELEASE)
    a = ComposedController(experts, params, num_envs=6, seed=4)
    b = ComposedController(
        experts, params, num_envs=6, seed=4, corrector=lambda inp: np.zeros((len(inp.state), 6))
    )
    np.testing.assert_array_equal(a.state, b.state)
    d = ComposedController(experts, params, num_envs=6, seed=4, disturbance=Disturbance.table2())
    assert not np.array_equal(a.state, d.state)


def test_table2_disturbance_statistics(params):
    dq, drpy, dv = sample_disturbance(np.random.default_rng(0), 20000, params)
    # |N(mu, sigma)| has mean close to mu when mu >> sigma; check against a direct sample
    ref = np.random.default_rng(1)
    for x, (mu, sd), conv in ((dq, params.disturbance.joint_angle_deg, np.rad2deg),
                              (drpy, params.disturbance.base_angle_deg, np.rad2deg)):  # fmt: skip
        assert abs(np.abs(conv(x)).mean() - np.abs(ref.normal(mu, sd, 200000)).mean()) < 0.05
        assert abs((x > 0).mean() - 0.5) < 0.02
    speed = np.linalg.norm(dv, axis=1)
    mu, sd = params.disturbance.velocity_mps
    assert abs(speed.mean() - np.abs(ref.normal(mu, sd, 200000)).mean()) < 0.01
    assert np.allclose(dv[:, 2], 0.0)


@pytest.mark.parametrize(
    "args, msg",
    [
        (["--variant", "soft"], "unknown variant"),
        (["--controller", "/nonexistent/dir"], "not found"),
        (["--episodes", "-3"], "episodes"),
        (["--disturb", "wind"], "unknown disturbance"),
        (["--cycles", "0"], "--cycles must be >= 1"),
    ],
)
def test_bad_arguments(args, msg):
    base = ["evaluate", "--controller", str(RELEASE), "--episodes", "2"]
    r = jump(*base, *args, check=False)
    assert r.returncode == 2 and msg in r.stderr and "Traceback" not in r.stderr


@pytest.mark.parametrize(
    ("kind", "scale", "error"),
    [
        ("wind", 1.0, "unknown disturbance 'wind'"),
        ("table2", -0.5, "must be finite and >= 0"),
        ("table2", float("nan"), "must be finite and >= 0"),
        ("table2", (1.0, 0.5), "must be (low, high)"),
        ("table2", (0.0, 1.0, 2.0), "must be (low, high)"),
    ],
)
def test_a_bad_disturbance_is_one_clear_error(kind, scale, error):
    with pytest.raises(JumpError, match=re.escape(error)):
        Disturbance(kind, scale)


def test_the_nominal_disturbance_draws_nothing(params):
    """``none`` leaves the starts and the generators untouched; table2 moves them, a range per start."""
    q, v = np.zeros((3, 13)), np.zeros((3, 12))
    q[:, 3] = 1.0
    rngs = [np.random.default_rng(i) for i in range(3)]
    q2, v2 = NOMINAL.apply(rngs, q, v, params)
    assert q2 is q and v2 is v
    assert [r.random() for r in rngs] == [np.random.default_rng(i).random() for i in range(3)]
    q3, v3 = Disturbance.table2([0.5, 1.5]).apply([np.random.default_rng(i) for i in range(3)], q, v, params)
    assert Disturbance.table2([0.5, 1.5]).scale == (0.5, 1.5)
    assert not np.array_equal(q3, q) and not np.array_equal(v3, v)


def _masked(params, windows):
    import dataclasses

    ev = dataclasses.replace(params.evaluate, corrector_windows=windows)
    return dataclasses.replace(params, evaluate=ev)


def test_the_evaluation_masks_a_trained_corrector_to_evaluate_corrector_windows(params, tmp_path):
    """``evaluate.corrector_windows``: the released rl corrector (trained in start, t12, t23) acts in
    the listed windows of its own only, exactly as the same network whose meta names those windows;
    null gives its own; the teacher is not masked."""
    import shutil

    from pipeline.evaluation.matrix import evaluate

    rl = RELEASE / "corrector" / "rl"
    trained = json.loads((rl / "meta.json").read_text())["windows"]
    assert trained == ["start", "t12", "t23"]
    kw = dict(variant="rl", disturbance=Disturbance.table2(1.0), episodes=16, seed=21)
    own = evaluate(RELEASE, _masked(params, None), **kw)
    masked = evaluate(RELEASE, _masked(params, ("start", "t31", "t12")), **kw)  # t31: not its own
    assert own["corrector_windows"] == trained and masked["corrector_windows"] == ["start", "t12"]
    t23 = [f"correction_t23_j{j}" for j in range(1, 7)]
    assert sum(own[k] for k in t23) > 0 and sum(masked[k] for k in t23) == 0
    copy = tmp_path / "rl"
    shutil.copytree(rl, copy)
    meta = json.loads((copy / "meta.json").read_text())
    (copy / "meta.json").write_text(json.dumps({**meta, "windows": ["start", "t12"]}))
    same = evaluate(RELEASE, _masked(params, None), corrector_dir=copy, **kw)
    for k in ("success_rate", "apex_m_mean", "landing_x_m_mean", *t23, "correction_t12_j3"):
        assert same[k] == masked[k], k
    teacher = evaluate(RELEASE, _masked(params, ("start",)), **{**kw, "variant": "teacher", "episodes": 4})
    assert teacher["corrector_windows"] == ["start", "t31", "t12", "t23"]


def test_the_command_takes_where_the_corrector_acts(tmp_path):
    """``jump evaluate --corrector-windows``: this run's ``evaluate.corrector_windows``; a bad name is
    one clear line."""
    out = tmp_path / "cell.json"
    jump("evaluate", "--controller", str(RELEASE), "--variant", "rl", "--corrector-windows", "start",
         "--episodes", "4", "--seed", "5", "--out", str(out))  # fmt: skip
    cell = json.loads(out.read_text())
    assert cell["corrector_windows"] == ["start"]
    assert all(cell[f"correction_{t}_j{j}"] == 0 for t in ("t12", "t23") for j in range(1, 7))
    r = jump(
        "evaluate", "--variant", "rl", "--corrector-windows", "start+t99", "--episodes", "2", check=False
    )
    assert r.returncode == 2 and "corrector windows 'start+t99'" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
