"""Phase experts: the real training command end to end on a tiny budget (CleanRL style), resume
after a kill, the loader, determinism."""

import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pipeline.errors import ConfigError
from pipeline.experts.policy import load_expert
from tests.conftest import ROOT, kill_after_checkpoint

pytestmark = pytest.mark.integration


JUMP = str(Path(sys.executable).with_name("jump"))


def jump(*args, check=True):
    return subprocess.run([JUMP, *args], cwd=ROOT, capture_output=True, text=True, check=check)


def curve(path):
    with open(path) as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def smoke_expert(tmp_path_factory, params_file):
    out = tmp_path_factory.mktemp("exp") / "flight"
    jump(
        "train-expert",
        "flight",
        "--profile",
        "smoke",
        "--out",
        str(out),
        "--seed",
        "3",
        "--params",
        str(params_file),
    )
    return out


def test_train_smoke_writes_an_expert(smoke_expert):
    for f in ("model.zip", "vecnormalize.pkl", "meta.json", "curve.csv"):
        assert (smoke_expert / f).exists(), f
    assert not (smoke_expert / "checkpoint").exists()
    meta = json.loads((smoke_expert / "meta.json").read_text())
    assert meta["phase"] == "flight" and meta["timesteps"] >= 12800 and len(meta["params_hash"]) == 12
    rows = curve(smoke_expert / "curve.csv")
    assert len(rows) == 2  # 12800 steps = 2 updates of 100 envs x 64 steps
    assert max(float(r["reward_norm"]) for r in rows) == pytest.approx(1.0)
    for k in ("reward/v", "reward/h", "reward/p", "reward/c", "reward/a", "reward/w", "success_rate"):
        assert 0.0 <= float(rows[-1][k]) <= 1.0, k  # kernels exp(-omega e^2) and a rate
    assert 0.0 < float(rows[-1]["ep_len_mean"]) <= 150  # flight.max_steps


def test_eval_expert_command(smoke_expert, tmp_path, params_file):
    out = tmp_path / "e.json"
    jump("eval-expert", "flight", "--model", str(smoke_expert), "--episodes", "12", "--out", str(out),
         "--params", str(params_file))  # fmt: skip
    res = json.loads(out.read_text())
    assert res["episodes"] == 12 and 0.0 <= res["success_rate"] <= 1.0
    for k in ("max_abs_roll_deg", "max_abs_pitch_deg", "touchdown_rate"):
        assert k in res and k in res["chain"]  # chain: the push-off's takeoffs without the flight's noise


def test_the_flights_chain_figures_are_its_takeoffs_without_its_own_noise(smoke_expert):
    """With the flight's start noise set to 0, its training starts are the chain's takeoffs: the
    two sets of figures agree; with the noise they are different episodes."""
    import dataclasses

    from pipeline.config import load_params
    from pipeline.experts.evaluate import evaluate_expert

    p = load_params(ROOT / "params.yaml")
    noisy = evaluate_expert("flight", smoke_expert, p, episodes=12, seed=5)
    assert noisy["chain"]["max_abs_roll_deg_mean"] != noisy["max_abs_roll_deg_mean"]
    cfg = p.phase("flight")
    quiet = dataclasses.replace(p, phases=dataclasses.replace(p.phases, flight=dataclasses.replace(
        cfg, init=cfg.init.without_noise())))  # fmt: skip
    r = evaluate_expert("flight", smoke_expert, quiet, episodes=12, seed=5)
    assert r["chain"] == {k: v for k, v in r.items() if k in r["chain"]}


def test_eval_bad_input(tmp_path):
    r = jump("eval-expert", "flight", "--model", str(tmp_path / "none"), check=False)
    assert r.returncode == 2 and "not found" in r.stderr
    r = jump("train-expert", "hop", check=False)
    assert r.returncode == 2 and "unknown phase" in r.stderr


def test_eval_expert_refuses_an_expert_of_another_phase():
    from tests.conftest import RELEASE

    r = jump("eval-expert", "pushoff", "--model", str(RELEASE / "landing"), "--episodes", "2", check=False)
    assert r.returncode == 2 and "holds a landing expert, not a pushoff one" in r.stderr


def test_loader_applies_saved_normalisation(smoke_expert):
    import pickle

    from pipeline.robot import state as S

    ex = load_expert(smoke_expert)
    with open(smoke_expert / "vecnormalize.pkl", "rb") as f:
        vn = pickle.load(f)
    states = np.random.default_rng(0).normal(size=(7, 22)).astype(np.float32)
    assert ex.heading_frame  # phases.flight.heading_frame: the meta carries it to the loader
    seen = S.heading_frame(states).astype(np.float32)
    expected, _ = ex.model.predict(vn.normalize_obs(seen), deterministic=True)
    np.testing.assert_allclose(ex.act(states), np.clip(expected, -1, 1), atol=1e-6)
    assert ex.act(states).shape == (7, 6)


def test_heading_frame_expert_acts_the_same_at_any_heading(smoke_expert):
    from tests.conftest import turned

    ex = load_expert(smoke_expert)
    x = np.random.default_rng(2).normal(size=(6, 22))
    x_turned = turned(x, 0.9)
    ex.heading_frame = True
    np.testing.assert_allclose(ex.act(x), ex.act(x_turned), atol=1e-6)
    ex.heading_frame = False
    assert not np.allclose(ex.act(x), ex.act(x_turned), atol=1e-3)


def test_same_seed_same_expert(smoke_expert, tmp_path, params_file):
    again = tmp_path / "flight"
    jump(
        "train-expert",
        "flight",
        "--profile",
        "smoke",
        "--out",
        str(again),
        "--seed",
        "3",
        "--params",
        str(params_file),
    )
    states = np.random.default_rng(1).normal(size=(16, 22)).astype(np.float32)
    np.testing.assert_array_equal(load_expert(smoke_expert).act(states), load_expert(again).act(states))
    # the same bytes in every file DVC hashes (timing.json and sb3_log/ are .dvcignore'd), so an
    # identical `dvc repro` leaves dvc.lock unchanged
    files = lambda d: sorted(  # noqa: E731
        str(f.relative_to(d))
        for f in d.rglob("*")
        if f.is_file() and f.name != "timing.json" and "sb3_log" not in f.parts
    )
    assert files(again) == files(smoke_expert) and "start_bank.npz" in files(again)
    for f in files(again):
        assert (again / f).read_bytes() == (smoke_expert / f).read_bytes(), f
    ignored = (ROOT / ".dvcignore").read_text().split()
    assert "timing.json" in ignored and "sb3_log/" in ignored
    # nothing in the zip names the machine (SB3's system_info.txt carries the kernel build)
    import zipfile

    info = zipfile.ZipFile(again / "model.zip").read("system_info.txt").decode()
    assert "Stable-Baselines3:" in info and "- OS:" not in info
    assert "wall_s" in json.loads((again / "timing.json").read_text())


def test_resume_after_kill_continues_the_step_counter(tmp_path, params_file):
    """One training leg (the race off: its runs' resume is test_race_end_to_end_and_resume)."""
    import yaml

    raw = yaml.safe_load(params_file.read_text())
    raw["train"]["race"]["phases"] = []
    pf = tmp_path / "params.yaml"
    pf.write_text(yaml.safe_dump(raw, sort_keys=False))
    out = tmp_path / "landing"
    cmd = ["train-expert", "landing", "--timesteps", "96000", "--checkpoint-every", "1"]
    cmd += ["--out", str(out), "--params", str(pf)]
    meta = out / "checkpoint" / "meta.json"
    killed_at = kill_after_checkpoint([JUMP, *cmd], meta, 12800)
    assert 0 < killed_at < 96000
    before = curve(out / "checkpoint" / "curve.csv")
    jump(*cmd, "--resume")
    final = json.loads((out / "meta.json").read_text())
    assert final["timesteps"] == 96000
    rows = curve(out / "curve.csv")
    assert [r["update"] for r in rows[: len(before)]] == [r["update"] for r in before]
    assert [int(r["update"]) for r in rows] == list(range(1, len(rows) + 1))
    steps = [int(r["timesteps"]) for r in rows]
    assert steps == sorted(steps) and steps[-1] == 96000 and len(rows) == 15


def test_pushoff_finetune_continues_the_base_expert(tmp_path, params_file):
    """Push-off's fine-tune: the base expert is trained and kept in OUT/base, then PPO goes on from
    it with the fine-tune settings; the step counter and the curve continue, the hash names the
    fine-tune leg, and the weights moved."""
    from pipeline.config import load_params
    from pipeline.experts.train import params_hash

    out = tmp_path / "pushoff"
    jump("train-expert", "pushoff", "--profile", "smoke", "--out", str(out), "--params", str(params_file))
    p = load_params(params_file)
    ft = p.finetune_budget("pushoff", "smoke")
    assert ft > 0 and p.phase("pushoff").finetune.end_bonus_angmom_cut > 0
    base = json.loads((out / "base" / "meta.json").read_text())
    meta = json.loads((out / "meta.json").read_text())
    assert base["timesteps"] == 12800 and meta["timesteps"] == 12800 + ft
    assert meta["finetune_from_timesteps"] == base["timesteps"]
    assert base["params_hash"] == params_hash(p.base_leg("pushoff"), "pushoff")
    assert meta["params_hash"] == params_hash(p.finetune_leg("pushoff"), "pushoff") != base["params_hash"]
    steps = [int(r["timesteps"]) for r in curve(out / "curve.csv")]
    assert steps == sorted(steps) and steps[-1] == meta["timesteps"] and len(steps) == 3
    w0 = load_expert(out / "base").model.policy.state_dict()
    w1 = load_expert(out).model.policy.state_dict()
    assert any(not np.allclose(w0[k].numpy(), w1[k].numpy()) for k in w0)
    assert not (out / "checkpoint").exists() and not (out / "base" / "checkpoint").exists()


def test_update_threads_apply_to_the_update_only_and_runs_repeat():
    """``train.ppo.update_threads``: torch runs 1 thread while rollouts are collected (between MuJoCo's
    2-thread batch steps), ``update_threads`` in the gradient update, 1 again after learning; and a
    2-thread update is still deterministic: the same seed gives the same weights."""
    import dataclasses

    import torch
    from stable_baselines3.common.callbacks import BaseCallback

    from pipeline.config import load_params
    from pipeline.experts.ppo import UpdateThreads, configure_torch, make_ppo
    from pipeline.experts.train import make_train_env

    p = load_params(ROOT / "params.yaml")
    ppo = dataclasses.replace(p.train.ppo, n_steps=16, batch_size=80, n_epochs=2, update_threads=2)

    class Seen(BaseCallback):
        def __init__(self) -> None:
            super().__init__()
            self.collect: set[int] = set()

        def _on_step(self) -> bool:
            self.collect.add(torch.get_num_threads())
            return True

    def run() -> tuple[torch.Tensor, set[int], set[int]]:
        configure_torch()
        model = make_ppo(make_train_env(p, "pushoff", 5, num_envs=10), ppo, 5)
        update: set[int] = set()
        train = model.train

        def spy() -> None:
            update.add(torch.get_num_threads())
            train()

        model.train = spy
        seen = Seen()
        model.learn(3 * 16 * 10, callback=[seen, UpdateThreads(ppo.update_threads)])
        assert torch.get_num_threads() == 1
        w = torch.cat([t.detach().flatten() for t in model.policy.parameters()])
        return w, seen.collect, update

    w1, collect, update = run()
    w2, _, _ = run()
    assert collect == {1} and update == {2}
    assert torch.equal(w1, w2)


def test_a_warm_started_progress_counts_this_runs_steps(tmp_path):
    """Going on from a released expert (``train.warm_start``), the progress reports the steps of this
    run (0 .. its budget), not the released expert's counter (which read 8,012,800 / 1,500,001)."""
    import dataclasses

    from pipeline.config import load_params
    from pipeline.experts.train import train_expert
    from tests.conftest import RELEASE

    p = load_params(ROOT / "params.yaml")
    p = dataclasses.replace(p, train=dataclasses.replace(p.train, warm_start=str(RELEASE)))
    seen: list[int] = []
    meta = train_expert("pushoff", p, tmp_path / "pushoff", total_timesteps=1280, finetune_timesteps=0,
                        seed=4, num_envs=10, progress=lambda steps, row: seen.append(steps))  # fmt: skip
    assert seen and seen[-1] == 1280 and all(0 < s <= 1280 for s in seen)
    released = json.loads((RELEASE / "pushoff" / "meta.json").read_text())["timesteps"]
    assert meta["timesteps"] == released + 1280


def test_select_keeps_the_best_validation_policy(tmp_path):
    """``train.select``: the expert written is the policy with the best validation success among
    those scored, and scoring the written expert again gives that success (same starts)."""
    import dataclasses

    from pipeline.config import SelectConfig, load_params
    from pipeline.experts.evaluate import phase_figures
    from pipeline.experts.train import train_expert

    p = load_params(ROOT / "params.yaml")
    sel = SelectConfig(phases=("pushoff",), every=1, episodes=12, seed=4000)
    p = dataclasses.replace(p, train=dataclasses.replace(p.train, select=sel))
    meta = train_expert("pushoff", p, tmp_path / "pushoff", total_timesteps=2560, finetune_timesteps=0,
                        seed=4, num_envs=10)  # fmt: skip
    chosen = meta["selected"]
    scores = [s for _, s in chosen["validation"]]
    assert len(scores) == 4 + 1  # every update, and the last policy
    assert chosen["validation_success"] == max(scores)
    latest_best = max(t for t, s in chosen["validation"] if s == max(scores))
    assert chosen["timesteps"] == latest_best  # a tie keeps the later policy
    again = phase_figures("pushoff", load_expert(tmp_path / "pushoff"), p, 12, 4000, None)
    assert again["success_rate"] == chosen["validation_success"]


def test_select_survives_a_resume(tmp_path, params_file):
    """A run killed after a checkpoint and resumed selects over the whole run: the scores from
    before the kill are in the written expert's ``selected`` (one per update, plus the last)."""
    import yaml

    raw = yaml.safe_load(params_file.read_text())
    raw["train"]["select"] = {"phases": ["pushoff"], "every": 1, "episodes": 12, "seed": 4000}
    pf = tmp_path / "params.yaml"
    pf.write_text(yaml.safe_dump(raw, sort_keys=False))
    out = tmp_path / "pushoff"
    cmd = ["train-expert", "pushoff", "--timesteps", "7680", "--finetune-timesteps", "0", "--num-envs", "10"]
    cmd += ["--checkpoint-every", "1", "--out", str(out), "--params", str(pf)]
    killed_at = kill_after_checkpoint([JUMP, *cmd], out / "checkpoint" / "meta.json", 1920)
    assert 0 < killed_at < 7680
    jump(*cmd, "--resume")
    chosen = json.loads((out / "meta.json").read_text())["selected"]
    steps = [t for t, _ in chosen["validation"]]
    assert steps[: killed_at // 640] == [640 * k for k in range(1, killed_at // 640 + 1)]  # before the kill
    assert len(steps) == 7680 // 640 + 1  # every update of the whole run, and the last policy
    best = max(s for _, s in chosen["validation"])
    assert chosen["validation_success"] == pytest.approx(best, abs=1e-4)


def _race_params(seeds=3):
    import dataclasses

    from pipeline.config import RaceConfig, SelectConfig, load_params

    p = load_params(ROOT / "params.yaml")
    sel = SelectConfig(phases=("pushoff",), every=1, episodes=12, seed=4000)
    race = RaceConfig(phases=("pushoff",), seeds=seeds, timesteps_smoke=1280, timesteps_full=1280)
    return dataclasses.replace(p, train=dataclasses.replace(p.train, select=sel, race=race))


def test_race_goes_on_from_the_best_seed(tmp_path, monkeypatch):
    """``train.race``: each seed trains a short run; the one with the best validation success
    (a tie: the first) goes on to the budget from its own folder, with env seed ``its seed + 3``."""
    import pipeline.experts.train as T

    scores = {4: 0.30, 1004: 0.70, 2004: 0.70}
    calls = []

    def fake_leg(phase, params, out_dir, total, seed, resume, num_envs, progress, bank, init_from, **kw):
        calls.append({"seed": seed, "total": total, "init_from": init_from, **kw})
        chosen = {"validation_success": scores.get(seed), "timesteps": total}
        return {"seed": seed, "timesteps": total, "selected": chosen}

    monkeypatch.setattr(T, "_train_leg", fake_leg)
    meta = T.train_expert("pushoff", _race_params(), tmp_path / "pushoff", total_timesteps=2560, seed=4)
    assert [c["seed"] for c in calls] == [4, 1004, 2004, 1007]
    assert all(c["total"] == 1280 and c["init_from"] is None for c in calls[:3])
    final = calls[-1]
    assert final["total"] == 2560 and final["init_from"] == tmp_path / "pushoff" / "race" / "seed_1004"
    race = final["extra_meta"]["race"]
    assert race["winner"] == 1004 and [r["validation_success"] for r in race["runs"]] == [0.3, 0.7, 0.7]
    assert meta["seed"] == 1007


def test_race_end_to_end_and_resume(tmp_path, monkeypatch):
    """The real race: every seed's run is kept under ``race/``, the expert's curve continues the
    winner's, its meta names each run's validation score; a resume does not train the runs again."""
    import pipeline.experts.train as T

    p = _race_params(seeds=2)
    out = tmp_path / "pushoff"
    meta = T.train_expert("pushoff", p, out, total_timesteps=2560, seed=4, num_envs=10)
    race = meta["race"]
    assert race["seeds"] == [4, 1004] and race["timesteps"] == 1280
    for r in race["runs"]:
        m = json.loads((out / "race" / f"seed_{r['seed']}" / "meta.json").read_text())
        assert m["timesteps"] == 1280 and m["selected"]["validation_success"] == r["validation_success"]
    win = race["winner"]
    assert win == max(race["runs"], key=lambda r: r["validation_success"])["seed"]

    def raw(rows):  # reward_norm is the curve's own max-normalised column
        return [{k: v for k, v in r.items() if k != "reward_norm"} for r in rows]

    winner_rows = raw(curve(out / "race" / f"seed_{win}" / "curve.csv"))
    rows = raw(curve(out / "curve.csv"))
    assert rows[: len(winner_rows)] == winner_rows and len(rows) == 4  # 2560 steps = 4 updates of 640
    assert json.loads((out / "meta.json").read_text())["race"] == race
    legs = []
    real = T._train_leg
    monkeypatch.setattr(T, "_train_leg", lambda *a, **kw: legs.append(a[4]) or real(*a, **kw))
    T.train_expert("pushoff", p, out, total_timesteps=2560, seed=4, num_envs=10, resume=True)
    assert legs == [win + 3]  # the complete runs are read back, only the last leg trains


def test_race_needs_the_validation_and_keeps_other_hashes(tmp_path):
    """A raced phase must be scored (``train.select``): one-line error before anything trains. A
    phase not raced keeps its params hash, and so does a warm-started run (which is not raced)."""
    import dataclasses

    from pipeline.config import SelectConfig, load_params
    from pipeline.errors import JumpError
    from pipeline.experts.train import params_hash, train_expert
    from tests.conftest import RELEASE

    p = _race_params()
    unscored = dataclasses.replace(
        p, train=dataclasses.replace(p.train, select=SelectConfig(phases=("flight",)))
    )
    with pytest.raises(JumpError, match="train.select.phases"):
        train_expert("pushoff", unscored, tmp_path / "pushoff", total_timesteps=1280, num_envs=10)
    assert not (tmp_path / "pushoff").exists()
    plain = load_params(ROOT / "params.yaml")
    unraced = dataclasses.replace(plain, train=dataclasses.replace(plain.train, race=None))
    assert params_hash(plain, "flight") == params_hash(unraced, "flight")
    assert params_hash(plain, "landing") != params_hash(unraced, "landing")
    warm = dataclasses.replace(plain, train=dataclasses.replace(plain.train, warm_start=str(RELEASE)))
    warm_unraced = dataclasses.replace(warm, train=dataclasses.replace(warm.train, race=None))
    assert not warm.train.raced("landing")
    assert params_hash(warm, "landing") == params_hash(warm_unraced, "landing")


def test_a_robust_pushoff_is_judged_on_the_nominal_crouches(params):
    """With ``robust.scale_max`` > 0 the push-off's bar (the top-level figures) stays on the nominal
    crouches, the same episodes as with it off; the disturbed crouches it trained on are ``robust``."""
    import dataclasses

    from pipeline.config import RobustConfig
    from pipeline.experts.evaluate import evaluate_expert
    from tests.conftest import RELEASE

    model = RELEASE / "pushoff_crouch"
    off = dataclasses.replace(params, robust=None)  # params.yaml has the robust chain on
    nominal = evaluate_expert("pushoff", model, off, episodes=8, seed=5)
    robust = dataclasses.replace(params, robust=RobustConfig(scale_max=1.5))
    r = evaluate_expert("pushoff", model, robust, episodes=8, seed=5)
    assert "robust" not in nominal
    assert {k: v for k, v in r.items() if k != "robust"} == nominal
    assert r["robust"]["start_com_foot_m_mean"] > nominal["start_com_foot_m_mean"]  # Table 2 starts


def test_the_robust_chain_goes_on_from_the_nominal_one_in_chain_order(tmp_path):
    """``jump train-robust`` (``robust``): each expert goes on from the nominal one for its budget, the
    flight from the robust push-off's takeoffs (not the nominal flight's bank), the landing from those
    flights' touchdowns; a resume finds the chain done; ``scale_max`` 0 copies the nominal chain whole."""
    import dataclasses

    from pipeline.config import PHASES, PhaseBudget, RobustConfig, load_params
    from pipeline.experts.train import train_robust_chain
    from tests.conftest import RELEASE

    p = load_params(ROOT / "params.yaml")
    budget = PhaseBudget(pushoff=1280, flight=1280, landing=1280)
    rob = RobustConfig(scale_max=1.5, timesteps_smoke=budget, timesteps_full=budget)
    p = dataclasses.replace(p, profile="smoke", robust=rob)
    seen: dict[str, list[int]] = {}

    def progress(phase):
        return lambda steps, row: seen.setdefault(phase, []).append(steps)

    metas = train_robust_chain(p, RELEASE, tmp_path / "chain", num_envs=10, progress=progress)
    for ph in PHASES:
        nominal = json.loads((RELEASE / ph / "meta.json").read_text())
        assert metas[ph]["timesteps"] == nominal["timesteps"] + 1280
        assert metas[ph]["robust_from"] == str(RELEASE / ph)
        assert metas[ph]["params_hash"] != nominal["params_hash"]
        assert seen[ph][-1] == 1280  # the progress counts this leg's steps
    takeoffs = np.load(tmp_path / "chain" / "flight" / "start_bank.npz")["states"]
    released = np.load(RELEASE / "flight" / "start_bank.npz")["states"]
    assert takeoffs.shape[1:] == released.shape[1:] and not np.array_equal(takeoffs[:10], released[:10])
    before = (tmp_path / "chain" / "landing" / "model.zip").read_bytes()
    again = train_robust_chain(p, RELEASE, tmp_path / "chain", num_envs=10, resume=True)
    assert again == {ph: json.loads((tmp_path / "chain" / ph / "meta.json").read_text()) for ph in PHASES}
    assert (tmp_path / "chain" / "landing" / "model.zip").read_bytes() == before  # done: not retrained

    off = dataclasses.replace(p, robust=dataclasses.replace(rob, scale_max=0.0))
    train_robust_chain(off, RELEASE, tmp_path / "copy")

    def files(d):
        return sorted(f.relative_to(d) for f in d.rglob("*") if f.is_file())

    for ph in PHASES:
        a, b = RELEASE / ph, tmp_path / "copy" / ph
        assert files(a) == files(b)
        assert all((a / f).read_bytes() == (b / f).read_bytes() for f in files(a))


def test_the_robust_chain_hands_over_to_a_pushoff_that_knows_its_handovers(tmp_path):
    """``robust.handover_timesteps``: after the three legs, the push-off goes on from its robust leg
    (kept in ``pushoff/robust/``, where the flight's takeoffs come from) with this chain's own 3 -> 1
    hand-overs in its bank, once per seed of ``robust.handover_race``; the chain judges each run and
    the best is the push-off. The first three legs keep the hashes they have without it, a resume
    finds the whole chain done, and a resume with another race judges again without retraining."""
    import dataclasses

    from pipeline.config import HandoverRaceConfig, PhaseBudget, RobustConfig, load_params
    from pipeline.envs.bank import load_bank
    from pipeline.experts.train import handover_seeds, params_hash, train_robust_chain
    from tests.conftest import RELEASE

    p = load_params(ROOT / "params.yaml")
    budget = PhaseBudget(pushoff=640, flight=640, landing=640)
    race = HandoverRaceConfig(seeds=2, episodes=6, cycles=2)
    rob = RobustConfig(
        scale_max=1.5,
        timesteps_smoke=budget,
        timesteps_full=budget,
        handover_timesteps_smoke=640,
        handover_race=race,
    )
    p = dataclasses.replace(p, profile="smoke", robust=rob)
    chain = tmp_path / "chain"
    metas = train_robust_chain(p, RELEASE, chain, seed=p.seed, num_envs=10)
    leg1 = json.loads((chain / "pushoff" / "robust" / "meta.json").read_text())
    assert metas["pushoff"]["timesteps"] == leg1["timesteps"] + 640
    assert metas["pushoff"]["robust_from"] == str(chain / "pushoff" / "robust")
    without = dataclasses.replace(p, robust=dataclasses.replace(rob, handover_timesteps_smoke=0))
    assert leg1["params_hash"] == params_hash(without.finetune_leg("pushoff"), "pushoff", robust_leg=True)
    assert metas["pushoff"]["params_hash"] != leg1["params_hash"]
    flight_bank = load_bank(chain / "flight").meta
    assert flight_bank["source_expert"] == str(chain / "pushoff" / "robust")  # takeoffs of the robust leg
    handovers = load_bank(chain / "pushoff")
    assert handovers.meta["source_phase"] == "landing" and len(handovers.states) > 0
    # the race: one run per seed, each judged on the chain; the push-off is the best run's files
    record = metas["pushoff"]["handover_race"]
    seeds = handover_seeds(p, p.seed)
    assert seeds == [p.seed + 7, p.seed + 7 + race.stride]
    assert [r["seed"] for r in record["runs"]] == seeds and record["settings"]["episodes"] == 6
    assert "every" not in record["settings"]  # off: the record reads as before the option existed
    for r in record["runs"]:
        assert 0 <= r["nominal_cycles_success"] <= 1 and 0 <= r["table2_success"] <= 1
        assert r["score"] == r["nominal_cycles_success"] + r["table2_success"]
    best = max(record["runs"], key=lambda r: r["score"])  # a tie: the first
    assert record["winner"] == best["seed"]
    runs = {s: chain / "pushoff" / "handover" / f"seed_{s}" for s in seeds}
    assert (runs[seeds[0]] / "model.zip").read_bytes() != (runs[seeds[1]] / "model.zip").read_bytes()
    before = (chain / "pushoff" / "model.zip").read_bytes()
    assert before == (runs[record["winner"]] / "model.zip").read_bytes()
    again = train_robust_chain(p, RELEASE, chain, num_envs=10, resume=True)
    assert again["pushoff"] == json.loads((chain / "pushoff" / "meta.json").read_text())
    assert (chain / "pushoff" / "model.zip").read_bytes() == before  # done: not retrained
    # judged again on another start set, from the runs already trained
    stamps = {s: (d / "model.zip").stat().st_mtime_ns for s, d in runs.items()}
    judged_elsewhere = dataclasses.replace(rob, handover_race=dataclasses.replace(race, seed=7))
    other = dataclasses.replace(p, robust=judged_elsewhere)
    third = train_robust_chain(other, RELEASE, chain, num_envs=10, resume=True)["pushoff"]
    assert third["handover_race"]["settings"]["seed"] == 7
    assert {s: (d / "model.zip").stat().st_mtime_ns for s, d in runs.items()} == stamps
    with pytest.raises(ConfigError, match="handover_timesteps_full"):
        RobustConfig(scale_max=1.5, handover_timesteps_full=-1)
    with pytest.raises(ConfigError, match="handover_race.seeds"):
        HandoverRaceConfig(seeds=0)


def test_each_handover_run_hands_on_its_best_on_the_chain_its_start_included(tmp_path):
    """``robust.handover_race.every``: each hand-over run is judged as the chain's push-off while it
    trains, the robust leg it starts from first, and the policy written is the best it passed: the
    race, judging the written expert again, finds the kept score. The option is in the leg's hash
    only when set, and off the race's record reads as before it existed."""
    import dataclasses

    from pipeline.config import HandoverRaceConfig, PhaseBudget, RobustConfig, load_params
    from pipeline.experts.train import params_hash, train_robust_chain
    from tests.conftest import RELEASE

    p = load_params(ROOT / "params.yaml")
    budget = PhaseBudget(pushoff=640, flight=640, landing=640)
    race = HandoverRaceConfig(seeds=1, episodes=8, cycles=2, every=1)
    rob = RobustConfig(
        scale_max=1.5,
        timesteps_smoke=budget,
        timesteps_full=budget,
        handover_timesteps_smoke=1280,
        handover_race=race,
    )
    p = dataclasses.replace(p, profile="smoke", robust=rob)
    chain = tmp_path / "chain"
    meta = train_robust_chain(p, RELEASE, chain, seed=p.seed, num_envs=10)["pushoff"]
    start = json.loads((chain / "pushoff" / "robust" / "meta.json").read_text())["timesteps"]
    sel = meta["selected"]
    history = sel["validation"]
    assert history[0][0] == start  # the start, before the first update
    assert len(history) == 4  # the start, after each of 2 rollouts, the last policy
    assert sel["validation_success"] == max(v for _, v in history)
    assert sel["every"] == 1 and sel["cycles"] == 2 and sel["seed"] == race.seed
    (run,) = meta["handover_race"]["runs"]
    assert run["score"] == pytest.approx(sel["validation_success"])  # the kept policy is the one written
    assert meta["handover_race"]["settings"]["every"] == 1
    off = dataclasses.replace(
        p, robust=dataclasses.replace(rob, handover_race=dataclasses.replace(race, every=None))
    )
    flags = {"repeat": True, "robust_leg": True, "handover": True}
    assert params_hash(off.robust_leg("pushoff"), "pushoff", **flags) != meta["params_hash"]
    assert params_hash(off.robust_leg("pushoff"), "pushoff", robust_leg=True) == params_hash(
        p.robust_leg("pushoff"), "pushoff", robust_leg=True
    )  # the robust legs before it keep their hashes
    with pytest.raises(ConfigError, match="handover_race.every"):
        HandoverRaceConfig(every=0)


def test_the_robust_flight_leg_explores_from_its_reset_log_std(tmp_path):
    """``robust.flight``: the robust chain's flight leg goes on from the nominal flight with its
    exploration reset to ``log_std`` (the released nominal flight's is ~-2.6) and its own settings in its
    hash; the push-off leg before it trains as without the knob."""
    import dataclasses

    from stable_baselines3 import PPO

    from pipeline.config import PhaseBudget, RobustConfig, load_params
    from pipeline.config.schema import RobustFlightConfig
    from pipeline.experts.train import params_hash, train_robust_chain
    from tests.conftest import RELEASE

    p = load_params(ROOT / "params.yaml")
    budget = PhaseBudget(pushoff=640, flight=640, landing=640)
    fl = RobustFlightConfig(
        omega_c=5.0, weight_c=1.0, posture_roll_pitch=3.0, max_tilt_deg=25.0, log_std=-1.5
    )
    rob = RobustConfig(scale_max=1.5, timesteps_smoke=budget, timesteps_full=budget, flight=fl)
    p = dataclasses.replace(p, profile="smoke", robust=rob)
    nominal = RELEASE / "nominal"  # what train_robust goes on from
    metas = train_robust_chain(p, nominal, tmp_path / "chain", num_envs=10)
    before = PPO.load(nominal / "flight" / "model.zip", device="cpu").policy.log_std.detach().numpy()
    after = (
        PPO.load(tmp_path / "chain" / "flight" / "model.zip", device="cpu").policy.log_std.detach().numpy()
    )
    assert before.max() < -2.0 and np.allclose(after, -1.5, atol=0.05)  # one PPO update after the reset
    assert metas["flight"]["params_hash"] == params_hash(p.robust_leg("flight"), "flight", robust_leg=True)
    off = dataclasses.replace(p, robust=dataclasses.replace(rob, flight=None))
    assert metas["pushoff"]["params_hash"] == params_hash(
        off.robust_leg("pushoff"), "pushoff", robust_leg=True
    )
    assert metas["flight"]["params_hash"] != params_hash(off.robust_leg("flight"), "flight", robust_leg=True)


def _outcomes(n: int = 300, *, won: int = 150, gained: int = 0, lost: int = 0) -> np.ndarray:
    """(n,) scripted validation outcomes: the start completes episodes [0, won); a later policy
    ``gained`` episodes after those and ``lost`` of the start's first ones."""
    o = np.zeros(n)
    o[: won + gained] = 1
    o[:lost] = 0
    return o


@pytest.mark.parametrize(
    ("min_gain_se", "later", "kept"),
    [
        (0.0, _outcomes(gained=10, lost=5), 100),  # +0.017: the highest score, so kept without the gate
        (2.0, _outcomes(gained=10, lost=5), 0),  # ... and within 2 paired SE (0.013) of the start: not
        (2.0, _outcomes(gained=30), 100),  # +0.10, 2 SE 0.035: beyond the noise, kept
        (2.0, _outcomes(gained=20, lost=20), 0),  # a tie: the start stays
    ],
)
def test_select_keeps_a_policy_only_beyond_the_paired_noise_of_its_start(min_gain_se, later, kept):
    """``corrector.rl.select.min_gain_se``: a policy replaces the run's start (the BC corrector) only where
    it completes more validation episodes than the start by more than that many paired standard errors
    on the same episodes; 0 keeps the highest score. The start's outcomes survive a checkpoint, so a
    resumed run is gated against the same start."""
    import tempfile
    from types import SimpleNamespace

    from pipeline.experts.ppo import KeepBest

    script = {0: _outcomes(), 100: later, 200: _outcomes(lost=40)}

    class Scripted(KeepBest):
        def evaluate(self):
            return float(script[self.num_timesteps].mean()), script[self.num_timesteps]

    def selection() -> Scripted:
        sel = Scripted(1, min_gain_se=min_gain_se)
        sel.model = SimpleNamespace(get_env=lambda: None, policy=SimpleNamespace(state_dict=lambda: {}))
        return sel

    sel = selection()
    sel.num_timesteps = 0
    sel.check()
    with tempfile.TemporaryDirectory() as d:
        sel.save_state(Path(d))
        sel = selection()
        sel.load_state(Path(d))
    for t in (100, 200):
        sel.num_timesteps = t
        sel.check()
    assert [t for t, _ in sel.history] == [0, 100, 200]
    assert sel.best["timesteps"] == kept
