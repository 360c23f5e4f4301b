"""The skill-transition corrector: its inputs, the teacher label, BC and RL end to end on a tiny
budget (CleanRL style), resume after a kill, PPO.load, and `jump evaluate --variant`."""

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from pipeline.config import CORRECTOR_WINDOWS
from pipeline.control.composed import ComposedController
from pipeline.corrector.obs import EXTRA_DIM, ROBOT_DIM, TRANS_DIM, corrector_obs, obs_dim
from pipeline.experts.policy import load_experts
from pipeline.task.disturbance import Disturbance
from tests.conftest import RELEASE, ROOT, kill_after_checkpoint, turned

pytestmark = pytest.mark.integration


JUMP = str(Path(sys.executable).with_name("jump"))


def jump(*args, check=True):
    return subprocess.run([JUMP, *args], cwd=ROOT, capture_output=True, text=True, check=check)


@pytest.fixture(scope="module")
def fast_params(tmp_path_factory):
    """params.yaml with RL checkpoints every update and the validation after every update on 10
    starts (for the kill test)."""
    raw = yaml.safe_load((ROOT / "params.yaml").read_text())
    raw["corrector"]["rl"]["checkpoint_every"] = 1
    raw["corrector"]["rl"]["select"] = {"every": 1, "episodes": 10, "seed": 8000, "disturb_scale": 1.0}
    path = tmp_path_factory.mktemp("cparams") / "params.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    return path


@pytest.fixture(scope="module")
def bc_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("corr")
    data = root / "transitions"
    jump("harvest", "--controller", str(RELEASE), "--out", str(data), "--windows", "4", "--envs", "20")
    r = jump("search-teacher", "--controller", str(RELEASE), "--out", str(root / "search"), "--starts", "20",
             "--envs", "20")  # fmt: skip
    assert "touchdown CoM-foot median" in r.stdout
    out = root / "bc"
    r = jump("train-corrector", "bc", "--data", str(data), "--search", str(root / "search"), "--controller",
             str(RELEASE), "--out", str(out), "--profile", "smoke")  # fmt: skip
    assert "validation loss" in r.stdout
    return out


def test_inputs_are_the_papers_28_plus_28_and_the_extras():
    rng = np.random.default_rng(0)
    a_diff, s_sw, a_sel, s = (
        rng.normal(size=(4, 6)),
        rng.normal(size=(4, 22)),
        rng.normal(size=(4, 6)),
        rng.normal(size=(4, 22)),
    )  # noqa: E501
    t, k, K = np.array([0, 1, 2, 1]), np.array([0, 10, 50, 49]), np.array([20, 50, 100, 50])
    paper = corrector_obs(a_diff, s_sw, a_sel, s, t, k, K, extra_inputs=False)
    assert paper.shape == (4, TRANS_DIM + ROBOT_DIM) == (4, 56) and obs_dim(False) == 56
    np.testing.assert_allclose(paper[:, :6], a_diff, rtol=1e-6)  # o_trans = [a_diff, s_switch]
    np.testing.assert_allclose(paper[:, 6:28], s_sw, rtol=1e-6)
    np.testing.assert_allclose(paper[:, 28:34], a_sel, rtol=1e-6)  # o_robot = [a_select, s_t]
    np.testing.assert_allclose(paper[:, 34:56], s, rtol=1e-6)
    ext = corrector_obs(a_diff, s_sw, a_sel, s, t, k, K, extra_inputs=True)
    assert ext.shape == (4, 56 + EXTRA_DIM)
    np.testing.assert_allclose(ext[:, 56], k / K, rtol=1e-6)
    np.testing.assert_array_equal(ext[:, 57:60].argmax(1), t)
    assert (ext[:, 60] == 1).all()
    out = corrector_obs(
        a_diff, s_sw, a_sel, s, t, k, K, extra_inputs=True, in_window=np.array([1, 0, 1, 0], bool)
    )
    assert (out[1, :28] == 0).all() and (out[1, 56:] == 0).all() and (out[1, 28:56] != 0).all()


def test_heading_frame_inputs_are_the_same_at_any_heading():
    """``corrector.net.heading_frame``: a chain turned about the vertical gives the corrector the
    same inputs (so the same correction); in the world frame it does not."""
    rng = np.random.default_rng(3)
    a_diff, s_sw, a_sel, s = (rng.normal(size=(5, n)) for n in (6, 22, 6, 22))
    t, k, K = np.array([0, 1, 2, 1, 0]), np.array([0, 10, 50, 49, 3]), np.array([20, 50, 100, 50, 20])

    def obs(sw, st, hf):
        return corrector_obs(a_diff, sw, a_sel, st, t, k, K, extra_inputs=True, heading_frame=hf)

    turned_sw, turned_s = turned(s_sw, 1.3), turned(s, -2.0)
    np.testing.assert_allclose(obs(s_sw, s, True), obs(turned_sw, turned_s, True), atol=1e-5)
    assert not np.allclose(obs(s_sw, s, False), obs(turned_sw, turned_s, False), atol=1e-3)


def test_teacher_is_a_short_ramp_after_each_switch(params):
    ctl = ComposedController(load_experts(RELEASE), params, num_envs=3, seed=0)
    ctl.win_step[:] = [[0, 1, -1], [2, -1, 5], [-1, 0, 99]]
    ctl.ramp_steps = np.array([3, 2, 0])
    a_diff = np.ones((3, 3, 6))
    w = ctl.teacher_correction(a_diff, ctl.win_step >= 0)[..., 0]
    # k = win_step + 1; label (1 - k/R) a_diff while k < R
    np.testing.assert_allclose(w, [[2 / 3, 0, 0], [0, 0, 0], [0, 0.5, 0]])


def test_teacher_with_no_ramp_and_no_search_candidates_is_hard_switching(params):
    """The oracle corrector with every ramp 0 and only the zero candidate adds nothing: exactly the
    hard-switching cycle."""
    from pipeline.evaluation.matrix import evaluate

    c = params.corrector
    zero = dataclasses.replace(
        params,
        corrector=dataclasses.replace(
            c,
            teacher=dataclasses.replace(c.teacher, ramp_steps=dict.fromkeys(("t31", "t12", "t23"), 0.0)),
            search=dataclasses.replace(c.search, grid=(0.0,)),
        ),
    )
    a = evaluate(RELEASE, zero, variant="hard", disturbance=Disturbance.table2(), episodes=8, seed=5)
    b = evaluate(RELEASE, zero, variant="teacher", disturbance=Disturbance.table2(), episodes=8, seed=5)
    for k in ("success_rate", "apex_m_mean", "landing_x_m_mean"):
        assert a[k] == b[k] or (np.isnan(a[k]) and np.isnan(b[k]))
    assert all(v == 0 for t in b["correction_abs_mean_per_joint"].values() for v in t)


def test_bc_writes_a_corrector_that_ppo_load_opens(bc_dir, params):
    from stable_baselines3 import PPO

    from pipeline.corrector.net import TransitionFeatures

    meta = json.loads((bc_dir / "meta.json").read_text())
    assert meta["stage"] == "bc" and set(meta["val_loss_per_transition"]) == set(params.corrector.windows)
    assert all(np.isfinite(v) for v in meta["val_loss_per_transition"].values())
    rows = (bc_dir / "curve.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 and rows[0].startswith("epoch,train_loss,val_loss")  # smoke: 2 epochs
    model = PPO.load(bc_dir / "model.zip", device="cpu")
    fe = model.policy.features_extractor
    assert isinstance(fe, TransitionFeatures) and model.observation_space.shape == (61,)
    assert not np.allclose(fe.obs_std.numpy(), 1.0)  # the input normalisation travels with the weights
    assert meta["heading_frame"] is True  # corrector.net.heading_frame: load_corrector reads it back


def test_bc_refuses_two_datasets_of_one_name_instead_of_dropping_one(params, tmp_path):
    from pipeline.corrector.bc import load_frames
    from pipeline.errors import JumpError

    with pytest.raises(JumpError, match="share a folder name"):
        load_frames([tmp_path / "a" / "start", tmp_path / "b" / "start"], params)


def test_rl_refuses_a_bc_corrector_of_the_other_frame(bc_dir, tmp_path):
    raw = yaml.safe_load((ROOT / "params.yaml").read_text())
    raw["corrector"]["net"]["heading_frame"] = False
    p = tmp_path / "params.yaml"
    p.write_text(yaml.safe_dump(raw, sort_keys=False))
    r = jump("train-corrector", "rl", "--bc", str(bc_dir), "--controller", str(RELEASE), "--out",
             str(tmp_path / "rl"), "--profile", "smoke", "--params", str(p), check=False)  # fmt: skip
    assert r.returncode == 2 and "heading_frame" in r.stderr and "retrain BC" in r.stderr
    assert not (tmp_path / "rl").exists()


def test_rl_smoke_profile_runs_end_to_end(bc_dir, tmp_path):
    out = tmp_path / "rl_smoke"
    r = jump("train-corrector", "rl", "--bc", str(bc_dir), "--controller", str(RELEASE), "--out", str(out),
             "--profile", "smoke")  # fmt: skip
    assert "steps/s" in r.stdout
    assert json.loads((out / "meta.json").read_text())["timesteps"] == 6400  # corrector.rl.timesteps_smoke


def test_rl_resumes_after_a_kill_and_moves_the_weights(bc_dir, tmp_path, fast_params):
    from pipeline.corrector.net import load_corrector

    out = tmp_path / "rl"
    cmd = ["train-corrector", "rl", "--bc", str(bc_dir), "--controller", str(RELEASE), "--out", str(out),
           "--timesteps", "32000", "--params", str(fast_params)]  # fmt: skip
    meta = out / "checkpoint" / "meta.json"
    killed_at = kill_after_checkpoint([JUMP, *cmd], meta, 12800)
    assert 0 < killed_at < 32000
    jump(*cmd, "--resume")
    final = json.loads((out / "meta.json").read_text())
    assert final["timesteps"] == 32000 and final["stage"] == "rl"
    steps = [int(r.split(",")[1]) for r in (out / "curve.csv").read_text().splitlines()[1:]]
    assert steps == list(range(6400, 32001, 6400))
    assert not (out / "checkpoint").exists()
    # the selection resumed with the run: the BC start once, then one score per rollout, then the last
    seen = [t for t, _ in final["selected"]["validation"]]
    assert seen == [0, *range(6400, 32001, 6400), 32000]
    w0 = load_corrector(bc_dir).model.policy.state_dict()
    w1 = load_corrector(out).model.policy.state_dict()
    if final["selected"]["timesteps"] > 6400:  # a PPO update's corrector was kept
        assert any(not np.allclose(w0[k].numpy(), w1[k].numpy()) for k in w0)
    np.testing.assert_array_equal(w0["features_extractor.obs_std"], w1["features_extractor.obs_std"])


def test_rl_writes_the_corrector_best_on_validation(bc_dir, tmp_path):
    """``corrector.rl.select``: the BC start and the corrector of every rollout are scored on the
    validation chains; the folder written holds the best (the later one on a tie), and it scores what
    its meta says when the evaluation's success rule runs it again."""
    from pipeline.config import parse_params
    from pipeline.corrector.net import load_corrector
    from pipeline.experts.chain import chain_success

    raw = yaml.safe_load((ROOT / "params.yaml").read_text())
    raw["corrector"]["rl"]["select"] = {"every": 1, "episodes": 20, "seed": 8000, "disturb_scale": 1.0}
    raw["corrector"]["rl"]["ppo"]["learning_rate"] = 0.01  # so the updates move the score
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    out = tmp_path / "rl"
    r = jump("train-corrector", "rl", "--bc", str(bc_dir), "--controller", str(RELEASE), "--out", str(out),
             "--timesteps", "19200", "--params", str(path))  # fmt: skip
    sel = json.loads((out / "meta.json").read_text())["selected"]
    assert f"kept the corrector of step {sel['timesteps']:,}" in r.stdout
    seen, scores = zip(*sel["validation"], strict=True)
    assert seen == (0, 6400, 12800, 19200, 19200)
    best = max(scores)
    assert sel["validation_success"] == pytest.approx(best)
    assert sel["timesteps"] == seen[max(i for i, s in enumerate(scores) if s == best)]
    params = parse_params(raw)
    again = chain_success(load_experts(RELEASE), params, disturbance=Disturbance.table2(1.0),
                          cycles=params.corrector.rl.cycles, episodes=20, seed=8000,
                          corrector=load_corrector(out))  # fmt: skip
    assert again == pytest.approx(best)


def test_rl_gated_selection_writes_the_bc_start_unless_beaten_beyond_noise(bc_dir, tmp_path):
    """``corrector.rl.select.min_gain_se``: with a gate no PPO update can pass, the corrector written is
    the BC start itself (selected at step 0, BC's weights), though PPO ran."""
    import torch

    from pipeline.corrector.net import load_corrector

    raw = yaml.safe_load((ROOT / "params.yaml").read_text())
    raw["corrector"]["rl"]["select"] = {"every": 1, "episodes": 20, "seed": 8000, "disturb_scale": 1.0,
                                        "min_gain_se": 1e6}  # fmt: skip
    raw["corrector"]["rl"]["ppo"]["learning_rate"] = 0.01
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    out = tmp_path / "rl"
    jump("train-corrector", "rl", "--bc", str(bc_dir), "--controller", str(RELEASE), "--out", str(out),
         "--timesteps", "12800", "--params", str(path))  # fmt: skip
    sel = json.loads((out / "meta.json").read_text())["selected"]
    assert sel["timesteps"] == 0 and sel["min_gain_se"] == 1e6
    assert len(sel["validation"]) == 4  # the start, two updates, the last corrector: all scored
    rl, bc = (load_corrector(d).model.policy.state_dict() for d in (out, bc_dir))
    assert set(rl) == set(bc)
    assert all(torch.equal(rl[k], bc[k]) for k in bc if k != "log_std")  # log_std: PPO's exploration
    assert len((out / "curve.csv").read_text().splitlines()) == 1 + 2  # PPO did run its 2 updates


@pytest.mark.parametrize("variant", ["teacher", "bc"])
def test_evaluate_variant_reports_corrections_per_joint(variant, bc_dir, tmp_path):
    out = tmp_path / "cell.json"
    extra = ["--corrector", str(bc_dir)] if variant == "bc" else []
    jump("evaluate", "--controller", str(RELEASE), "--variant", variant, *extra, "--episodes", "6",
         "--seed", "1", "--out", str(out))  # fmt: skip
    res = json.loads(out.read_text())
    corr = res["correction_abs_mean_per_joint"]
    assert set(corr) == {"t31", "t12", "t23"} and all(len(v) == 6 for v in corr.values())
    assert max(max(v) for v in corr.values()) > 0  # it did correct somewhere
    for t, per_joint in corr.items():  # the scalar keys DVC sees hold the same figures
        assert [res[f"correction_{t}_j{j}"] for j in range(1, 7)] == pytest.approx(per_joint, abs=1e-6)


def test_missing_corrector_is_one_clear_error(tmp_path):
    r = jump("evaluate", "--controller", str(RELEASE), "--variant", "rl", "--corrector", str(tmp_path),
             "--episodes", "2", check=False)  # fmt: skip
    assert r.returncode == 2 and "no corrector" in r.stderr and "Traceback" not in r.stderr


def test_the_start_opens_a_t31_window_that_does_not_end_the_cycle(params):
    """transitions.start_window: the cycle starts as after a 3 -> 1 switch (the corrector may act on
    the first push-off), with a_diff 0 there (no expert hands over); only the t31 window of the
    cycle's own 3 -> 1 switch completes it."""
    assert params.transitions.start_window
    ctl = ComposedController(load_experts(RELEASE), params, num_envs=4, seed=2)
    assert (ctl.win_step[:, 0] == 0).all() and (ctl.active_window() == 0).all()
    np.testing.assert_array_equal(ctl.s_switch[:, 0], ctl.state)
    obs = ctl.observe()
    assert np.abs(obs.a_diff).max() == 0 and np.abs(obs.teacher).max() == 0
    rec = ctl.apply(obs, np.zeros((4, 6)))
    rec.win_step[:, 0] = ctl.window_steps[0] - 1  # as if at the window's last step
    ctl.landed[:] = True
    assert not ctl.cycle_done(rec).any()
    ctl.settled[:] = True
    assert ctl.cycle_done(rec).all()


@pytest.mark.parametrize(
    ("score", "labels"),
    [
        ("offset", [1, 2, 1]),  # the smallest offset, completed or not
        ("success", [2, 0, 1]),  # the completed cycle of the smallest offset, else the smallest offset
        ("success_zero", [0, 0, 1]),  # the zero correction wherever its own cycle completed
    ],
)
def test_search_score_picks_the_label_the_params_name(score, labels):
    """Three candidates (0: no correction) on three starts: the label of each ``corrector.search.score``."""
    from pipeline.corrector.search import candidate_scores

    off = np.array([[0.10, 0.05, 0.30], [0.02, 0.09, 0.10], [0.04, 0.01, 0.20]])  # (K, n) offsets
    win = np.array([[True, True, False], [False, True, False], [True, False, False]])  # (K, n) completed
    np.testing.assert_array_equal(np.argmin(candidate_scores(off, win, score), axis=0), labels)


def test_search_labels_are_candidates_that_beat_no_correction_on_copies(bc_dir, params):
    """Every start's label is one of the candidates, and on a copy of that start it scores at least as
    well as no correction (the search's argmin, re-run on copies): with a success score (params.yaml:
    ``success_zero``) its cycle completes wherever the uncorrected one does, and the report says how
    often each did; ``success_zero`` labels no correction wherever the uncorrected cycle completes."""
    import pyarrow.parquet as pq

    from pipeline.corrector.search import candidate_outcomes, candidate_scores, candidates
    from pipeline.data import keys as K

    assert params.corrector.search.score in ("success", "success_zero")
    root = bc_dir.parent / "search" / "start"
    info = json.loads((root / "search.json").read_text())
    assert info["starts"] == 20 and info["score"] == params.corrector.search.score
    assert info["share_success_best"] >= info["share_success_zero"]
    table = pq.read_table(sorted((root / "data").glob("*/*.parquet"))[0])
    labels = np.array(table.column(K.TEACHER).to_pylist())
    cand = candidates(params)
    match = np.abs(labels[:, None, :] - cand[None]).max(-1) < 1e-6  # (frames, K)
    assert match.any(1).all()
    ep = np.array(table.column("episode_index").to_pylist()).ravel()
    k = match.argmax(1)[np.r_[0, np.flatnonzero(np.diff(ep)) + 1]]  # (20,) the label's candidate per start
    off, win = candidate_outcomes(
        load_experts(RELEASE),
        params,
        seed=params.corrector.search.seed,
        num_envs=20,
        disturbance=Disturbance.table2(tuple(params.corrector.rl.disturb_scale)),
        top_k=params.corrector.search.top_k,
    )
    score = candidate_scores(off, win, params.corrector.search.score)  # (K, 20)
    ar = np.arange(20)
    # the same correction gives the same rollout up to float rounding (~3e-8 m measured): each
    # expert acts on the envs in its phase as one batch, and a batch of other size rounds differently
    assert (score[k, ar] <= score[0] + 1e-6).all() and (win[k, ar] >= win[0]).all()
    assert np.isclose(win[k, ar].mean(), info["share_success_best"])
    if params.corrector.search.score == "success_zero":
        assert (k[win[0]] == 0).all() and np.isclose((k == 0).mean(), info["share_zero_label"])


def test_success_is_run_for_the_zero_and_the_top_k_offsets_only(params):
    """``top_k``: the cycle runs for the zero candidate and each start's k candidates of the smallest
    touchdown offset, no other (the expensive part); the offsets are those of the offset-only search."""
    from pipeline.corrector.search import candidate_outcomes

    args = dict(seed=5, num_envs=8, disturbance=Disturbance.table2())
    off_a, win_a = candidate_outcomes(load_experts(RELEASE), params, top_k=0, **args)
    off_b, win_b = candidate_outcomes(load_experts(RELEASE), params, top_k=2, **args)
    assert not win_a.any() and win_b.any()
    np.testing.assert_array_equal(off_a, off_b)
    ran = np.zeros_like(win_b)
    ran[0] = True
    for k in np.argsort(off_b, axis=0, kind="stable")[:2]:
        ran[k, np.arange(8)] = True
    assert not (win_b & ~ran).any()


def test_critic_warmup_keeps_the_bc_actor_then_ramps(bc_dir, tmp_path):
    """``corrector.rl.critic_warmup_updates``: the first updates train the critic only, so the actor
    (its encoders and log_std included) is still exactly BC's; after them it learns, at the ramp's
    reduced rate first."""
    from pipeline.corrector.net import load_corrector

    raw = yaml.safe_load((ROOT / "params.yaml").read_text())
    # select: null writes the last policy (with it, a run this short may keep its BC start)
    raw["corrector"]["rl"].update(critic_warmup_updates=2, lr_ramp_updates=4, lr_ramp_start=0.1, select=None)
    params = tmp_path / "params.yaml"
    params.write_text(yaml.safe_dump(raw, sort_keys=False))
    w0 = load_corrector(bc_dir).model.policy.state_dict()
    runs = {}
    for steps in (12800, 19200):  # 2 updates (warm-up only), 3 (one actor update)
        out = tmp_path / f"rl{steps}"
        jump("train-corrector", "rl", "--bc", str(bc_dir), "--controller", str(RELEASE), "--out", str(out),
             "--timesteps", str(steps), "--params", str(params))  # fmt: skip
        runs[steps] = load_corrector(out).model.policy.state_dict()
        meta = json.loads((out / "meta.json").read_text())
        assert meta["critic_warmup_updates"] == 2 and meta["lr_ramp_updates"] == 4
    actor = [k for k in w0 if not k.startswith(("value_net", "mlp_extractor.value_net", "log_std"))]
    critic = [k for k in w0 if k.startswith(("value_net", "mlp_extractor.value_net"))]
    for k in actor:
        np.testing.assert_array_equal(runs[12800][k].numpy(), w0[k].numpy(), err_msg=k)
    assert any(not np.allclose(runs[12800][k].numpy(), w0[k].numpy()) for k in critic)
    assert any(not np.allclose(runs[19200][k].numpy(), w0[k].numpy()) for k in actor if "weight" in k)


def _constant_corrector_chain(params, **kw):
    """6 envs of the released chain with a constant correction (0.05) as the corrector."""
    corrector = lambda inp: np.full((len(inp.env), 6), 0.05)  # noqa: E731
    return ComposedController(load_experts(RELEASE), params, num_envs=6, seed=3, corrector=corrector, **kw)


def _acting_windows(params, windows, steps=260):
    """The kinds of window ("start", "t31", "t12", "t23") in which a constant correction was applied
    while 6 envs of the released chain ran ``steps`` steps (~two jump cycles)."""
    ctl = _constant_corrector_chain(params, corrector_windows=windows)
    names = np.array(["t31", "t12", "t23", "none"])
    seen: set[str] = set()
    for _ in range(steps):
        active = ctl.active_window()
        kind = np.where(ctl.start_window(np.maximum(active, 0)) & (active == 0), "start", names[active])
        rec = ctl.step()
        seen |= set(kind[np.abs(rec.a_trans).sum(axis=1) > 0])
    return seen


@pytest.mark.parametrize(
    "windows", [("start", "t31", "t12", "t23"), ("start", "t12", "t23"), ("t31",)], ids=lambda w: "+".join(w)
)
def test_the_corrector_acts_in_its_windows_only(params, windows):
    """``corrector.windows``: the correction is applied in the windows listed and nowhere else; the
    landing -> push-off hand-over's t31 window is told apart from the cycle start's."""
    assert _acting_windows(params, windows) == set(windows)


@pytest.mark.parametrize("first_cycle_only", [False, True])
def test_a_first_cycle_corrector_leaves_the_later_cycles_to_hard_switching(params, first_cycle_only):
    """``corrector.first_cycle_only``: no correction once an env has handed over 3 -> 1 (its second
    jump cycle on); without it the second cycle's windows are corrected too."""
    ctl = _constant_corrector_chain(
        params, corrector_windows=("start", "t12", "t23"), corrector_first_cycle_only=first_cycle_only
    )
    before = after = 0
    for _ in range(260):  # ~two jump cycles
        settled = ctl.settled.copy()
        corrected = np.abs(ctl.step().a_trans).sum(axis=1) > 0
        before += int((corrected & ~settled).sum())
        after += int((corrected & settled).sum())
    assert settled.any() and before > 0
    assert (after == 0) == first_cycle_only


@pytest.mark.parametrize("block", ["corrector", "evaluate"])
def test_unknown_corrector_window_is_refused_at_load(tmp_path, block):
    """``corrector.windows`` (where it trains) and ``evaluate.corrector_windows`` (where it acts when
    evaluated) name windows among CORRECTOR_WINDOWS; a wrong name is one clear error at load."""
    from pipeline.config import load_params
    from pipeline.errors import ConfigError

    raw = yaml.safe_load((ROOT / "params.yaml").read_text())
    key = "windows" if block == "corrector" else "corrector_windows"
    raw[block][key] = ["start", "t13"]
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    with pytest.raises(ConfigError, match=f"{block}.{key}"):
        load_params(path)


def test_a_corrector_keeps_its_windows_from_training_to_evaluation(bc_dir, tmp_path, params):
    """BC with ``corrector.windows`` [start, t12, t23] learns without the t31 hand-over frames and its
    meta names the windows; loaded, it acts there only (the evaluation's controller reads them)."""
    from pipeline.corrector.net import load_corrector

    raw = yaml.safe_load((ROOT / "params.yaml").read_text())
    raw["corrector"]["windows"] = ["start", "t12", "t23"]
    raw["corrector"]["first_cycle_only"] = True
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    data, search = bc_dir.parent / "transitions", bc_dir.parent / "search"
    out = tmp_path / "bc"
    jump("train-corrector", "bc", "--data", str(data), "--search", str(search), "--controller", str(RELEASE),
         "--out", str(out), "--profile", "smoke", "--params", str(path))  # fmt: skip
    meta = json.loads((out / "meta.json").read_text())
    assert meta["windows"] == ["start", "t12", "t23"]
    assert set(meta["val_frames"]) == {"start", "t12", "t23"}
    default = json.loads((bc_dir / "meta.json").read_text())  # params.yaml's windows (none: every one)
    assert tuple(default.get("windows", CORRECTOR_WINDOWS)) == params.corrector.windows
    corr = load_corrector(out)
    ctl = ComposedController(load_experts(RELEASE), params, num_envs=2, seed=0, corrector=corr)
    assert ctl.corrector_windows == ("start", "t12", "t23")
    assert meta["first_cycle_only"] is True and ctl.corrector_first_cycle_only
