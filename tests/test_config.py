"""params.yaml validation: bad keys fail at load time with the key's name."""

import copy

import pytest
import yaml

from pipeline.config import load_params, load_raw, parse_params
from pipeline.errors import ConfigError
from tests.conftest import ROOT

pytestmark = pytest.mark.unit


@pytest.fixture()
def raw():
    return copy.deepcopy(load_raw(ROOT / "params.yaml"))


def test_loads(params):
    assert params.env.num_envs == 100
    assert params.phase("pushoff").targets.top_height == 2.5


@pytest.mark.parametrize(
    "mutate, msg",
    [
        (lambda r: r["phases"]["flight"]["omega"].pop("h"), "missing key 'phases.flight.omega.h'"),
        (lambda r: r["env"].pop("num_envs"), "missing key 'env.num_envs'"),
        (lambda r: r["env"].__setitem__("num_env", 3), "unknown key 'env.num_env'"),
        (lambda r: r["env"].__setitem__("num_envs", "many"), "'env.num_envs' must be a number"),
        (
            lambda r: r["phases"]["landing"]["targets"].__setitem__("joint_angles", [0, 1]),
            "must have 6 numbers",
        ),
        (lambda r: r["phases"]["pushoff"]["omega"].__setitem__("z", 1.0), "unknown key"),
        (
            lambda r: r["corrector"]["search"].__setitem__("score", "apex"),
            "'corrector.search.score' must be one of offset, success, success_zero, got 'apex'",
        ),
        (lambda r: r["corrector"]["search"].__setitem__("top_k", 0), "'corrector.search.top_k' must be >= 1"),
        (
            lambda r: r["corrector"]["rl"].__setitem__("select", {"every": 0}),
            "'corrector.rl.select.every' and 'episodes' must be >= 1",
        ),
        (
            lambda r: r["corrector"]["rl"].__setitem__("select", {"episodes": 30, "seeds": 4}),
            "unknown key 'corrector.rl.select.seeds'",
        ),
        (
            lambda r: r["ablation"].__setitem__("corrector_windows", ["start", "start"]),
            "'ablation.corrector_windows' must be null or distinct names",
        ),
    ],
)
def test_bad_params_name_the_key(raw, mutate, msg):
    mutate(raw)
    with pytest.raises(ConfigError, match=msg.replace("(", r"\(")):
        parse_params(raw)


def test_missing_file(tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        load_params(tmp_path / "nope.yaml")


def test_bad_yaml(tmp_path):
    p = tmp_path / "p.yaml"
    p.write_text("seed: [1,\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_params(p)
    p.write_text(yaml.safe_dump({"seed": 0}))
    with pytest.raises(ConfigError, match="missing key"):
        load_params(p)


@pytest.mark.parametrize(
    "mutate, msg",
    [
        (lambda r: r["env"].pop("num_envs"), "missing key 'env.num_envs'"),
        (lambda r: r["env"].__setitem__("num_env", 3), "unknown key 'env.num_env'"),
        (lambda r: r.__setitem__("seed", "zero"), "'seed' must be"),
    ],
)
def test_errors_name_the_file_read(raw, tmp_path, mutate, msg):
    """--params other.yaml: the message names other.yaml, not params.yaml (library and CLI)."""
    from typer.testing import CliRunner

    from pipeline.cli import app

    mutate(raw)
    other = tmp_path / "other.yaml"
    other.write_text(yaml.safe_dump(raw, sort_keys=False))
    with pytest.raises(ConfigError) as exc:
        load_params(other)
    assert str(exc.value).startswith(f"{other}: {msg}")
    assert "params.yaml" not in str(exc.value)
    r = CliRunner().invoke(app, ["bench", "env", "--params", str(other)])
    assert r.exit_code == 2 and r.stderr.strip().startswith(f"error: {other}: {msg}"), r.output


def test_the_ablation_is_evaluated_with_its_own_corrector_windows(raw):
    """``evaluate_ablation`` runs the matrix's settings except where its correctors act:
    ``ablation.corrector_windows`` (null: all of their own) in place of ``evaluate.corrector_windows``."""
    import dataclasses

    raw["evaluate"]["corrector_windows"] = ["start", "t12"]
    raw["ablation"]["corrector_windows"] = None
    p = parse_params(raw)
    ab = p.ablation_params()
    assert p.evaluate.corrector_windows == ("start", "t12") and ab.evaluate.corrector_windows is None
    assert dataclasses.replace(ab.evaluate, corrector_windows=("start", "t12")) == p.evaluate
    assert ab.ablation == p.ablation and ab.phases == p.phases
    raw.pop("ablation")
    with pytest.raises(ConfigError, match="no 'ablation' block"):
        parse_params(raw).ablation_params()
