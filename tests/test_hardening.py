"""Hostile input, class by class: every bad number, count, seed, params value or output location is
one red line, exit code 2, no traceback, and nothing written (issue 21)."""

import copy
import json
import math
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from pipeline.cli import app
from pipeline.config import load_raw, parse_params
from pipeline.errors import ConfigError, JumpError
from pipeline.io import write_json
from tests.conftest import RELEASE, ROOT

pytestmark = pytest.mark.integration


def invoke(*args: str):
    return CliRunner().invoke(app, [str(a) for a in args])


def assert_one_line_error(r, *fragments: str) -> None:
    assert r.exit_code == 2, r.output
    err = r.stderr.strip()
    assert "Traceback" not in r.output and err.count("\n") == 0 and err.startswith("error: "), err
    for f in fragments:
        assert f in err, err


EVAL = ("evaluate", "--controller", RELEASE, "--variant", "hard", "--episodes", "2")


@pytest.mark.parametrize(
    "args, msg",
    [
        ((*EVAL, "--disturb", "table2", "--scale", "nan"), "--scale must be a finite number, got nan"),
        ((*EVAL, "--disturb", "table2", "--scale", "inf"), "--scale must be a finite number, got inf"),
        ((*EVAL, "--seed", "-1"), "--seed must be in 0 .."),
        ((*EVAL, "--seed", str(2**40)), "--seed must be in 0 .."),
        (
            ("evaluate", "--controller", RELEASE, "--episodes", "1000000000000"),
            "--episodes 1,000,000,000,000",
        ),
        (("eval-expert", "flight", "--model", RELEASE / "flight", "--seed", "-3"), "--seed must be in"),
        (("eval-expert", "flight", "--model", RELEASE / "flight", "--episodes", "10000000"), "--episodes"),
        (("harvest", "--controller", RELEASE, "--envs", "99999999"), "--envs 99,999,999 is more"),
        (("rollout", "--controller", RELEASE, "--seconds", "-inf"), "--seconds must be a finite number"),
    ],
)
def test_numbers_are_numbers(args, msg):
    assert_one_line_error(invoke(*args), msg)


@pytest.mark.parametrize(
    "where",
    ["file_as_folder", "read_only_fs"],
)
@pytest.mark.parametrize(
    "cmd",
    [
        ("evaluate", "--controller", RELEASE, "--episodes", "2"),
        ("harvest", "--controller", RELEASE, "--windows", "1"),
        ("train-corrector", "bc", "--controller", RELEASE, "--epochs", "1"),
    ],
)
def test_an_unwritable_out_fails_before_the_run(tmp_path, where, cmd):
    if where == "file_as_folder":
        blocker = tmp_path / "a_file"
        blocker.write_text("x")
        out = blocker / "sub" / "out.json"
        frag = "is not a folder"
    else:
        out = Path("/proc/sys/onelegjump_out")  # read-only for everyone, root included
        frag = "is not writable"
    r = invoke(*cmd, "--out", out)
    assert_one_line_error(r, str(out), frag)
    assert not out.exists()


def test_os_errors_are_one_line(tmp_path):
    """A folder where a file is read (IsADirectoryError) is an OSError: one line, exit 2."""
    r = invoke("evaluate", "--controller", RELEASE, "--episodes", "2", "--params", tmp_path)
    assert_one_line_error(r)


@pytest.fixture()
def raw():
    return copy.deepcopy(load_raw(ROOT / "params.yaml"))


@pytest.mark.parametrize(
    "mutate, msg",
    [
        (lambda r: r["env"]["fall"].__setitem__("min_top_height", math.inf), "'env.fall.min_top_height'"),
        (lambda r: r["env"].__setitem__("control_dt", math.nan), "'env.control_dt' must be a finite"),
        (lambda r: r["phases"]["flight"]["omega"].__setitem__("h", math.nan), "'phases.flight.omega.h'"),
        (lambda r: r["phases"]["landing"]["targets"].__setitem__("top_height", -math.inf), "top_height"),
        (lambda r: r["disturbance"].__setitem__("velocity_mps", [0.46, math.nan]), "velocity_mps[1]"),
        (
            lambda r: r["transitions"]["windows"].__setitem__("t12", 0.0),
            "'transitions.windows.t12' must be > 0",
        ),
        (
            lambda r: r["transitions"]["windows"].__setitem__("t23", -1.0),
            "'transitions.windows.t23' must be > 0",
        ),
    ],
)
def test_params_numbers_are_finite_and_in_range(raw, mutate, msg):
    mutate(raw)
    with pytest.raises(ConfigError, match=msg.replace("(", r"\(").replace("[", r"\[")):
        parse_params(raw)


def test_a_nan_params_file_is_one_line_on_the_cli(raw, tmp_path):
    raw["env"]["fall"]["max_tilt_deg"] = math.nan
    f = tmp_path / "params.yaml"
    f.write_text(yaml.safe_dump(raw))
    assert ".nan" in f.read_text()
    r = invoke("evaluate", "--controller", RELEASE, "--episodes", "2", "--params", f)
    assert_one_line_error(r, "'env.fall.max_tilt_deg' must be a finite number")


@pytest.mark.parametrize("bad", [math.inf, -math.inf])
def test_json_is_written_strictly(tmp_path, bad):
    out = tmp_path / "m.json"
    with pytest.raises(JumpError, match="refusing to write an infinite number"):
        write_json(out, {"success_rate": 1.0, "apex_m": [2.4, bad]})
    assert not out.exists() and not list(tmp_path.iterdir())
    write_json(out, {"success_rate": 1.0, "apex_m_mean_per_cycle": [2.3, math.nan], "x": {"y": math.nan}})
    text = out.read_text()
    assert "NaN" not in text
    assert json.loads(text) == {"success_rate": 1.0, "apex_m_mean_per_cycle": [2.3, None], "x": {"y": None}}


def _controller(tmp_path: Path) -> Path:
    """A copy of the released controller (experts only)."""
    import shutil

    c = tmp_path / "controller"
    for d in ("pushoff", "flight", "landing"):
        shutil.copytree(RELEASE / d, c / d)
    return c


def _truncate(f: Path) -> None:
    f.write_bytes(f.read_bytes()[: f.stat().st_size // 3])


def _garbage(f: Path) -> None:
    f.write_bytes(b"\x80\x04not a pickle at all" * 7)


@pytest.mark.parametrize(
    "damage, frag",
    [
        (lambda c: None, None),
        (lambda c: _controller_swap(c, "pushoff", "flight"), "a flight expert, expected the pushoff expert"),
        (lambda c: _controller_swap(c, "landing", "flight"), "a landing expert, expected the flight expert"),
        (lambda c: _truncate(c / "flight" / "model.zip"), "model.zip: not a readable SB3 PPO model"),
        (lambda c: _garbage(c / "landing" / "model.zip"), "model.zip: not a readable SB3 PPO model"),
        (lambda c: _garbage(c / "pushoff" / "vecnormalize.pkl"), "vecnormalize.pkl: not a readable SB3"),
        (lambda c: _truncate(c / "flight" / "vecnormalize.pkl"), "vecnormalize.pkl: not a readable SB3"),
        (lambda c: (c / "landing" / "meta.json").write_text("{oops"), "meta.json: not valid JSON"),
    ],
)
def test_every_model_is_checked_for_what_it_is(tmp_path, damage, frag):
    c = _controller(tmp_path)
    damage(c)
    r = invoke("evaluate", "--controller", c, "--episodes", "2", "--cycles", "1", "--seed", "5")
    if frag is None:
        assert r.exit_code == 0, r.output
    else:
        assert_one_line_error(r, frag)


def _controller_swap(c: Path, a: str, b: str) -> None:
    (c / a).rename(c / "tmp")
    (c / b).rename(c / a)
    (c / "tmp").rename(c / b)


def test_a_corrector_is_not_an_expert_and_back(tmp_path):
    r = invoke("eval-expert", "flight", "--model", RELEASE / "corrector" / "rl", "--episodes", "2")
    assert_one_line_error(r, "a corrector, not a phase expert")
    r = invoke("evaluate", "--controller", RELEASE, "--variant", "rl", "--corrector", RELEASE / "flight",
               "--episodes", "2")  # fmt: skip
    assert_one_line_error(r, "a flight expert, expected a corrector folder")


@pytest.mark.parametrize("damage", ["truncate", "empty", "nan"])
def test_a_damaged_start_bank_is_one_line(tmp_path, damage):
    import shutil

    import numpy as np

    from pipeline.envs.bank import load_bank

    model = tmp_path / "landing"
    shutil.copytree(RELEASE / "landing", model)
    f = model / "start_bank.npz"
    if damage == "truncate":
        f.write_bytes(f.read_bytes()[:5000])
        frag = "is unreadable"
    else:
        states = load_bank(f).states.copy()
        states = states[:0] if damage == "empty" else states
        if damage == "nan":
            states[3, 4] = np.nan
        np.savez(f, states=states)
        frag = "no states" if damage == "empty" else "must be finite"
    with pytest.raises(JumpError, match=frag):
        load_bank(f)
    r = invoke("eval-expert", "landing", "--model", model, "--episodes", "2")
    assert_one_line_error(r, str(f), frag)


def test_a_nan_action_is_refused(tmp_path):
    """A controller whose expert answers NaN stops the evaluation with one line, not a success 0."""
    import numpy as np

    from pipeline.config import load_params
    from pipeline.control.composed import ComposedController
    from pipeline.experts.policy import load_experts

    experts = load_experts(RELEASE)

    class Broken:
        def act(self, states):
            return np.full((len(states), 6), np.nan)

    experts[1] = Broken()
    ctl = ComposedController(experts, load_params(ROOT / "params.yaml"), num_envs=3, seed=0)
    with pytest.raises(JumpError, match="an expert gave a NaN or infinite action"):
        ctl.step()


def test_a_curve_from_before_a_new_reward_term_fine_tunes(tmp_path):
    """An expert trained before a reward term existed (the nominal release, with ``train.warm_start``)
    has no column for it; fine-tuned now, its old rows come back without it and are written back empty."""
    from pipeline.experts.train import curve_fields
    from pipeline.io.artifacts import read_curve, write_curve

    rows = read_curve(RELEASE / "nominal" / "landing" / "curve.csv")  # today's: it has r_k
    before = tmp_path / "before.csv"  # as a landing trained before r_k existed wrote it
    write_curve(before, [{k: v for k, v in r.items() if k != "reward/k"} for r in rows],
                [f for f in curve_fields() if f != "reward/k"])  # fmt: skip
    old = read_curve(before)
    assert old and "reward/k" in rows[0] and "reward/k" not in old[0]
    new = {**old[-1], "update": old[-1]["update"] + 1, "reward/k": 0.5}
    path = tmp_path / "curve.csv"
    write_curve(path, [*old, new], curve_fields())
    back = read_curve(path)
    assert "reward/k" not in back[0] and back[-1]["reward/k"] == 0.5
    assert back[0]["reward/h"] == pytest.approx(old[0]["reward/h"], rel=1e-5)
    write_curve(path, back, curve_fields())  # and round again, as a resumed run does
    assert read_curve(path) == back


def test_release_corrector_carries_the_matrix_of_the_same_models(tmp_path):
    """``jump release-corrector`` puts the evaluate and sweep stages' JSON beside the correctors, and
    the card's evaluation section is written from it; without the matrix it stops before writing."""
    src = RELEASE / "corrector"
    metrics = json.loads((src / "eval.json").read_text())
    metrics["hard"]["nominal"]["success_rate"] = 0.123  # a matrix the card can only have read from here
    m = tmp_path / "metrics.json"
    m.write_text(json.dumps(metrics))
    dst = tmp_path / "release"
    r = invoke("release-corrector", "--src", src, "--dst", dst, "--metrics", m, "--sweep", src / "sweep.json")
    assert r.exit_code == 0, r.output
    assert json.loads((dst / "eval.json").read_text()) == metrics
    assert (dst / "sweep.json").read_bytes() == (src / "sweep.json").read_bytes()
    assert (dst / "rl" / "model.zip").exists() and "0.123" in (dst / "MODEL_CARD.md").read_text()
    r = invoke(
        "release-corrector", "--src", src, "--dst", tmp_path / "b", "--metrics", tmp_path / "none.json"
    )
    assert_one_line_error(r, "none.json not found")
    assert not (tmp_path / "b").exists()
