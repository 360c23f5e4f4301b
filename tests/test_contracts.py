"""Contracts the rest of the pipeline leans on: a checkpoint made with other params is not resumed,
the matrix's cells are means over its seed sets, the release copies what it says, and the
corrector env pays the reward terms it documents."""

import dataclasses
import hashlib
import json

import numpy as np
import pytest

from pipeline.errors import JumpError
from pipeline.task.disturbance import NOMINAL, Disturbance
from tests.conftest import RELEASE

pytestmark = pytest.mark.integration


def _md5(p):
    return hashlib.md5(p.read_bytes()).hexdigest()


def test_a_checkpoint_of_other_params_is_stale(params, tmp_path):
    from pipeline.experts.train import params_hash, stale_checkpoint

    assert not stale_checkpoint(tmp_path, params, "flight")  # no checkpoint: nothing to distrust
    (tmp_path / "checkpoint").mkdir()
    meta = tmp_path / "checkpoint" / "meta.json"
    meta.write_text(json.dumps({"params_hash": params_hash(params.finetune_leg("flight"), "flight")}))
    assert not stale_checkpoint(tmp_path, params, "flight")
    ppo = dataclasses.replace(params.train.ppo, learning_rate=1e-4)
    other = dataclasses.replace(params, train=dataclasses.replace(params.train, ppo=ppo))
    assert stale_checkpoint(tmp_path, other, "flight")
    flight = params.phases.flight
    wider = dataclasses.replace(flight, omega={**flight.omega, "c": 20.0})
    assert stale_checkpoint(
        tmp_path,
        dataclasses.replace(params, phases=dataclasses.replace(params.phases, flight=wider)),
        "flight",
    )


def test_matrix_cells_are_means_over_the_seed_sets(params):
    from pipeline.evaluation.matrix import CONDITIONS, evaluate, evaluate_matrix

    ev = dataclasses.replace(params.evaluate, episodes=3, seeds=(1, 2), max_time=1.6)
    p = dataclasses.replace(params, evaluate=ev)
    m = evaluate_matrix(RELEASE, p, variants=("hard",))
    assert set(m["hard"]) == set(CONDITIONS)
    cell = m["hard"]["disturbed"]
    per_seed = [
        evaluate(
            RELEASE, p, variant="hard", disturbance=Disturbance.table2(1.0), episodes=3, seed=s, max_time=1.6
        )
        for s in (1, 2)
    ]
    assert cell["seeds"] == [1, 2] and cell["episodes"] == 6
    assert cell["success_rate_per_seed"] == [r["success_rate"] for r in per_seed]
    assert cell["success_rate"] == pytest.approx(np.mean([r["success_rate"] for r in per_seed]))
    assert cell["apex_m_mean"] == pytest.approx(np.nanmean([r["apex_m_mean"] for r in per_seed]))


def test_mean_cells_skips_labels_and_sums_counts():
    from pipeline.evaluation.matrix import _mean_cells

    a = {"seed": 1, "variant": "hard", "disturb": "none", "episodes": 4, "success_rate": 0.5, "landed": 3,
         "apex_m_mean": float("nan"), "per_cycle": [1.0, 0.0], "ok": True,
         "by": {"t31": [1.0, 2.0]}}  # fmt: skip
    b = {**a, "seed": 2, "success_rate": 1.0, "landed": 4, "apex_m_mean": 2.0, "per_cycle": [0.0, 1.0],
         "by": {"t31": [3.0, 4.0]}}  # fmt: skip
    m = _mean_cells([a, b])
    assert m["success_rate"] == 0.75 and m["success_rate_per_seed"] == [0.5, 1.0]
    assert m["landed"] == 7 and m["episodes"] == 8 and m["seeds"] == [1, 2]
    assert m["apex_m_mean"] == 2.0  # NaN (no episode reached it) ignored
    assert m["per_cycle"] == [0.5, 0.5] and m["by"] == {"t31": [2.0, 3.0]}
    assert "ok" not in m and "variant" not in m


def test_release_experts_copies_and_judges_each_phase(params, tmp_path):
    from pipeline.config import PHASES
    from pipeline.evaluation.release import release_experts

    dst = tmp_path / "rel"
    res = release_experts(RELEASE, dst, params, episodes=4, seeds=(0,))
    assert set(res) == set(PHASES)
    for name in (*PHASES, "pushoff_crouch"):
        for f in ("model.zip", "vecnormalize.pkl", "meta.json"):
            assert _md5(dst / name / f) == _md5(RELEASE / name / f), (name, f)
    assert json.loads((dst / "eval.json").read_text()).keys() == res.keys()
    card = (dst / "MODEL_CARD.md").read_text()
    assert all(f"**{ph}**" in card for ph in PHASES)
    with pytest.raises(JumpError, match="no trained expert"):
        release_experts(tmp_path / "nothing", tmp_path / "x", params)


def test_release_experts_takes_the_crouch_push_off_from_the_nominal_chain(params, tmp_path):
    """``release-experts --src models/chain --nominal models/experts``: the chain's three experts, the
    nominal ``pushoff_crouch`` beside them, and no file of the previous release left behind (the
    robust push-off has no 3 -> 1 bank; a stale one would be judged as its own)."""
    import shutil

    from pipeline.config import PHASES
    from pipeline.evaluation.release import release_experts

    chain, dst = tmp_path / "chain", tmp_path / "rel"
    for ph in PHASES:
        shutil.copytree(RELEASE / ph, chain / ph)
    (chain / "pushoff" / "start_bank.npz").unlink(missing_ok=True)
    shutil.copytree(RELEASE / "pushoff", dst / "pushoff")
    (dst / "pushoff" / "start_bank.npz").write_bytes(b"stale")
    release_experts(chain, dst, params, episodes=4, seeds=(0,), extra_src=RELEASE)
    assert not (dst / "pushoff" / "start_bank.npz").exists()
    assert _md5(dst / "pushoff_crouch" / "model.zip") == _md5(RELEASE / "pushoff_crouch" / "model.zip")
    assert (dst / "landing" / "start_bank.npz").is_file()


def test_release_corrector_copies_both_variants(tmp_path):
    from pipeline.evaluation.release import release_corrector

    release_corrector(RELEASE / "corrector", tmp_path / "c")
    for v in ("bc", "rl"):
        assert _md5(tmp_path / "c" / v / "model.zip") == _md5(RELEASE / "corrector" / v / "model.zip")
    card = (tmp_path / "c" / "MODEL_CARD.md").read_text()
    assert "correctors" in card
    gate = json.loads((RELEASE / "corrector" / "rl" / "meta.json").read_text())["selected"].get("min_gain_se")
    if gate:  # the card says the rl corrector was kept by the gate, not as the best score
        rl_line = next(line for line in card.splitlines() if line.startswith("- **rl**"))
        assert f"more than {gate:g} paired standard errors" in rl_line and "best of" not in rl_line
    with pytest.raises(JumpError, match="no trained corrector"):
        release_corrector(tmp_path / "none", tmp_path / "d")


def _rl(params, **kw):
    rl = dataclasses.replace(params.corrector.rl, **kw)
    return dataclasses.replace(params, corrector=dataclasses.replace(params.corrector, rl=rl))


def _rewards(params, steps, actions=0.0):
    from pipeline.corrector.env import CorrectorEnv
    from pipeline.experts.policy import load_experts

    env = CorrectorEnv(load_experts(RELEASE), params, num_envs=4, seed=3, disturbance=NOMINAL)
    env.reset()
    out = []
    for _ in range(steps):
        _, r, done, _ = env.step(np.full((4, 6), actions, np.float32))
        out.append(r.astype(np.float64))
        assert not done.any()
    return np.array(out)


def test_corrector_env_pays_imitation_and_the_touchdown_bonus(params):
    """R = R_phase + w exp(-|a_select - a_final|^2) (+ the touchdown bonus once per cycle)."""
    base = _rl(params, touchdown_bonus=0.0, imitation_weight=0.0)
    r0 = _rewards(base, 60)
    assert np.allclose(_rewards(_rl(base, imitation_weight=1.0), 60) - r0, 1.0, atol=1e-5)  # no correction
    corrected = _rewards(_rl(base, imitation_weight=1.0), 20, actions=0.5) - _rewards(base, 20, actions=0.5)
    assert (corrected < 1.0 - 1e-3).all()  # in the start's window (0.2 s) the correction costs imitation
    td = _rewards(_rl(base, touchdown_bonus=20.0), 120) - _rewards(base, 120)
    paid = np.abs(td) > 1e-5
    assert (paid.sum(axis=0) == 1).all()  # once per env: its first touchdown
    assert ((td[paid] > 0) & (td[paid] <= 20.0)).all()


@pytest.mark.parametrize("cycles", [1, 2])
def test_corrector_env_episodes_are_the_evaluations_k_cycles(params, cycles):
    """``corrector.rl.cycles``: with no correction an episode succeeds exactly where the evaluation's
    hard switching completes K cycles on the same starts, and it is paid the success bonus at every
    completed cycle (the touchdown bonus too, once per cycle)."""
    from pipeline.corrector.env import CorrectorEnv
    from pipeline.evaluation.matrix import evaluate
    from pipeline.experts.policy import load_experts

    n, seed = 12, 5
    p = _rl(params, cycles=cycles, success_bonus=1000.0, end_bonus=False, touchdown_bonus=500.0)
    env = CorrectorEnv(load_experts(RELEASE), p, num_envs=n, seed=seed, disturbance=NOMINAL)
    env.reset()
    success, ended = np.zeros(n, bool), np.zeros(n, bool)
    big, huge = np.zeros(n, np.int64), np.zeros(n, np.int64)
    for _ in range(env.max_steps):
        _, r, done, infos = env.step(np.zeros((n, 6), np.float32))
        live = ~ended
        big[live] += (r[live] > 5) & (r[live] < 900)  # a touchdown bonus (step rewards are < 3)
        huge[live] += r[live] > 900  # a completed cycle's success bonus
        for i in np.flatnonzero(done & live):
            success[i], ended[i] = infos[i]["is_success"], True
        if ended.all():
            break
    cell = evaluate(RELEASE, params, episodes=n, seed=seed, cycles=cycles)
    assert success.mean() == pytest.approx(cell["success_rate"])
    assert (huge[success] == cycles).all() and (big[success] == cycles).all()
    assert env.max_steps == cycles * params.corrector.rl.max_steps
