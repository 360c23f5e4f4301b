"""``jump compare``: controllers on the same starts, each one's difference from the first with its
paired standard error (pipeline/evaluation/compare.py)."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pipeline.config import CORRECTOR_WINDOWS
from pipeline.errors import JumpError
from pipeline.evaluation.compare import Entry, compare, outcomes, parse_entry
from pipeline.evaluation.matrix import CONDITIONS

from .conftest import RELEASE, ROOT

pytestmark = pytest.mark.integration

JUMP = [str(Path(sys.executable).with_name("jump"))]
NOMINAL = RELEASE / "nominal"  # the paper's chain, released beside the robust one


@pytest.mark.parametrize(
    ("spec", "label", "variant", "corrector"),
    [
        (str(RELEASE), str(RELEASE), "hard", None),
        (f"r={RELEASE}", "r", "hard", None),
        (f"r={RELEASE}:rl", "r", "rl", None),
        (f"r={RELEASE}:bc:{RELEASE / 'corrector' / 'bc'}", "r", "bc", RELEASE / "corrector" / "bc"),
    ],
)
def test_an_entry_names_its_chain_variant_and_corrector(spec, label, variant, corrector):
    e = parse_entry(spec)
    assert (e.label, e.controller, e.variant, e.corrector) == (label, RELEASE, variant, corrector)
    assert e.windows is None  # the params' evaluate.corrector_windows


@pytest.mark.parametrize(
    ("windows", "want"), [("start+t12", ("start", "t12")), ("t23", ("t23",)), ("all", CORRECTOR_WINDOWS)]
)
def test_an_entry_names_where_its_corrector_acts(windows, want):
    e = parse_entry(f"r={RELEASE}:rl::{windows}")
    assert (e.variant, e.corrector, e.windows) == ("rl", None, want)


def test_each_entry_acts_in_its_own_windows(params):
    """An entry's windows replace ``evaluate.corrector_windows`` for it alone: the params' own list
    given explicitly changes nothing, ``all`` is the corrector acting in every window it was trained in."""
    from pipeline.evaluation.matrix import evaluate

    entries = [
        Entry("params", RELEASE, "rl"),
        Entry("same", RELEASE, "rl", windows=params.evaluate.corrector_windows),
        Entry("all", RELEASE, "rl", windows=CORRECTOR_WINDOWS),
    ]
    res = compare(entries, params, condition="disturbed", seeds=[21], episodes=16)
    rows = {r["label"]: r for r in res["entries"]}
    assert rows["same"]["success_per_seed"] == rows["params"]["success_per_seed"]
    assert (
        rows["all"]["corrector_windows"] == list(CORRECTOR_WINDOWS)
        and rows["params"]["corrector_windows"] is None
    )
    full = evaluate(RELEASE, params.with_corrector_windows(None), variant="rl", episodes=16, seed=21,
                    disturbance=CONDITIONS["disturbed"][0])  # fmt: skip
    assert rows["all"]["success_per_seed"] == [full["success_rate"]]


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("r=/no/such/chain", "no controller folder"),
        (f"r={RELEASE}:nope", "unknown variant"),
        (f"r={RELEASE}:bc:/no/such/corrector", "no corrector folder"),
        (f"r={RELEASE}:bc:x:y:z", "expected [LABEL=]CONTROLLER"),
        (f"r={RELEASE}:rl::start+t99", "corrector windows 'start"),
        (f"r={RELEASE}:rl::t12+t12", "distinct names"),
        (f"r={RELEASE}:hard::all", "for a trained corrector"),
        ("r=", "expected [LABEL=]CONTROLLER"),
    ],
)
def test_a_bad_entry_is_named(spec, message):
    with pytest.raises(JumpError, match=message.replace("[", r"\[")):
        parse_entry(spec)


def test_a_chain_against_itself_changes_nothing(params):
    """The same starts for every entry: the same controller twice gives the same outcome on each."""
    res = compare(
        [Entry("a", RELEASE), Entry("b", RELEASE)], params, condition="disturbed", seeds=[1, 2], episodes=12
    )
    a, b = res["entries"]
    assert a["success_per_seed"] == b["success_per_seed"]
    assert (b["diff"], b["diff_se_paired"], b["gained"], b["lost"]) == (0.0, 0.0, 0, 0)


def test_the_difference_pairs_the_outcomes_start_by_start(params):
    """Robust against nominal chain under Table 2: the figures are those of the per-start outcomes."""
    seeds, n = [1, 2], 16
    entries = [Entry("nominal", NOMINAL), Entry("robust", RELEASE)]
    res = compare(entries, params, condition="disturbed", seeds=seeds, episodes=n)
    won = {
        e.label: np.stack([outcomes(e, params, condition="disturbed", seed=s, episodes=n) for s in seeds])
        for e in entries
    }
    base, rob = res["entries"]
    assert res["baseline"] == "nominal"
    assert rob["gained"] + rob["lost"] > 0  # the two chains differ on some of these starts
    assert rob["success_per_seed"] == pytest.approx(won["robust"].mean(axis=1).tolist())
    assert rob["success"] == pytest.approx(won["robust"].mean())
    d = won["robust"].astype(int) - won["nominal"].astype(int)
    assert rob["diff"] == pytest.approx(rob["success"] - base["success"])
    assert (rob["gained"], rob["lost"]) == (int((d > 0).sum()), int((d < 0).sum()))
    assert rob["gained"] - rob["lost"] == round(rob["diff"] * len(seeds) * n)
    assert rob["diff_se_paired"] == pytest.approx(d.std(ddof=1) / np.sqrt(d.size))
    p = rob["success"]
    assert rob["success_se"] == pytest.approx(np.sqrt(p * (1 - p) / d.size))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"condition": "windy"}, "unknown condition"),
        ({"seeds": [1, 1]}, "distinct"),
        ({"seeds": []}, "distinct"),
        ({"episodes": 0}, "episodes"),
    ],
)
def test_a_bad_comparison_is_refused_before_it_runs(params, kwargs, message):
    args = {"condition": "nominal", "seeds": [1], "episodes": 2, **kwargs}
    with pytest.raises(JumpError, match=message):
        compare([Entry("a", RELEASE)], params, **args)


def test_labels_must_differ(params):
    with pytest.raises(JumpError, match="labels must differ"):
        compare([Entry("a", RELEASE), Entry("a", NOMINAL)], params, seeds=[1], episodes=2)


def test_the_command_prints_the_table_and_writes_the_json(tmp_path, params_file):
    out = tmp_path / "cmp.json"
    r = subprocess.run(
        [*JUMP, "compare", f"old={NOMINAL}", f"new={RELEASE}", "--seeds", "1,2", "--episodes", "4",
         "--condition", "nominal", "--out", str(out), "--params", str(params_file)],
        cwd=ROOT, capture_output=True, text=True, check=True,
    )  # fmt: skip
    assert "vs old" in r.stdout and "new" in r.stdout
    res = json.loads(out.read_text())
    assert [e["label"] for e in res["entries"]] == ["old", "new"]
    assert res["seeds"] == [1, 2] and res["episodes_per_seed"] == 4


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["a=/no/such/chain"], "no controller folder"),
        ([f"a={RELEASE}", "--seeds", "1,x"], "comma-separated integers"),
        ([f"a={RELEASE}", "--seeds=-3"], "--seeds must be in"),
    ],
)
def test_the_command_says_what_is_wrong_in_one_line(args, message):
    r = subprocess.run([*JUMP, "compare", *args], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 2
    assert message in r.stderr and len(r.stderr.strip().splitlines()) == 1
