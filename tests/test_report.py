"""`jump report`: the quick look from the released models, and the README's generated results."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from pipeline.reporting.readme import README_BEGIN, README_END, readme_results, update_readme
from pipeline.reporting.report import FIGURE_NAMES
from pipeline.reporting.tables import experts_table, results_table
from tests.conftest import RELEASE, ROOT

pytestmark = pytest.mark.integration


JUMP = str(Path(sys.executable).with_name("jump"))


def jump(*args, check=True):
    return subprocess.run([JUMP, *args], cwd=ROOT, capture_output=True, text=True, check=check)


def test_readme_results_are_the_pipelines_own():
    """The README's results block is what the report stage wrote (reports/results.md), and that is
    the table of the committed matrix (reports/metrics.json)."""
    from pipeline.config import CHAIN_DIR, load_params
    from pipeline.reporting.report import results_markdown

    written = (ROOT / "reports/results.md").read_text()
    assert readme_results(ROOT / "README.md") == written
    metrics = json.loads((ROOT / "reports/metrics.json").read_text())
    assert written.startswith(results_table(metrics))
    ablation = json.loads((ROOT / "reports/ablation.json").read_text())
    params = load_params(ROOT / "params.yaml")
    assert results_markdown(Path(CHAIN_DIR), metrics, ablation, params) == written


def test_update_readme_replaces_only_the_block(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text(f"# t\n\nbefore\n{README_BEGIN}\nold\n{README_END}\nafter\n")
    assert update_readme(readme, "| new |\n")
    assert readme.read_text() == f"# t\n\nbefore\n{README_BEGIN}\n| new |\n{README_END}\nafter\n"
    assert not update_readme(readme, "| new |\n")  # idempotent


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    """`jump report` on the released models with tiny trajectory and render budgets (the release
    holds no recorded trajectories, so the evaluation records them first)."""
    tmp = tmp_path_factory.mktemp("report")
    raw = yaml.safe_load((ROOT / "params.yaml").read_text())
    raw["evaluate"].update(record_envs=2, max_time=1.0)
    raw["report"]["render"].update(width=96, height=72, filmstrip_times=[0.0, 0.4, 0.8])
    params = tmp / "params.yaml"
    params.write_text(yaml.safe_dump(raw, sort_keys=False))
    out = tmp / "out"
    jump("report", "--controller", str(RELEASE), "--out", str(out), "--params", str(params))
    return out


def test_quick_report_from_the_release(quick):
    import imageio.v3 as iio
    import matplotlib.image as mpimg

    from pipeline.reporting.render import is_blank

    md = (quick / "report.md").read_text()
    release = json.loads((RELEASE / "corrector/eval.json").read_text())
    assert results_table(release) in md  # the stored matrix of the released models
    for name in FIGURE_NAMES:
        img = mpimg.imread(quick / "figures" / f"{name}.png")
        assert not is_blank((img[..., :3] * 255).astype(np.uint8)), name
    frames = iio.imread(quick / "figures/jump.mp4", index=None)
    assert frames.shape[0] >= 20 and frames.shape[2] >= 2 * 96  # >= 0.4 s at 50 fps, two tiles
    assert not is_blank(frames[0])
    # the released experts' bars, one column per seed set of their eval.json
    experts = json.loads((RELEASE / "eval.json").read_text())
    assert experts_table(experts) in md
    for s in experts["pushoff"]["seeds"]:
        assert f"seed {s}" in md


def test_experts_table_has_one_column_per_seed_set():
    def run(seed, x):
        return {"seed": seed, "success_rate": x, "apex_m_mean": 2.4, "apex_within_5pct_rate": x}

    def phase(chain):
        runs = [run(s, 0.5 + i / 10) for i, s in enumerate((1000, 2000, 3000))]
        for r in runs if chain else []:
            r["chain"] = {**r, "success_rate": 0.11}
        return {**runs[0], "seeds": [1000, 2000, 3000], "per_seed": runs}

    table = experts_table({"pushoff": phase(True), "flight": phase(False), "landing": phase(True)})
    rows = table.splitlines()
    assert rows[0].endswith("| seed 1000 | seed 2000 | seed 3000 |")
    assert "from the 3 → 1 hand-overs" in table
    flight = next(r for r in rows if r.startswith("| flight"))
    assert flight.endswith("| 0.50 | 0.60 | 0.70 |")
    landing = next(r for r in rows if r.startswith("| landing"))
    assert landing.endswith(  # judged on the chain's touchdowns, and its training starts beside
        "| 0.11 (training starts 0.50) | 0.11 (training starts 0.60) | 0.11 (training starts 0.70) |"
    )


def test_report_refuses_a_missing_matrix(tmp_path):
    r = jump("report", "--metrics", str(tmp_path / "none.json"), "--out", str(tmp_path), check=False)
    assert r.returncode == 2 and "evaluation matrix not found" in r.stderr and "Traceback" not in r.stderr


def test_a_figure_over_no_episodes_is_null_in_json_and_na_in_the_report(tmp_path):
    """The apex of a cycle no env reached is NaN: written as JSON null (strict JSON), read back as
    NaN, printed n/a and skipped by the plots (a null once crashed the cycles plot)."""
    from pipeline.io import write_json
    from pipeline.reporting.plots import plot_cycles
    from pipeline.reporting.report import _null_to_nan
    from pipeline.reporting.tables import cycles_table

    cell = json.loads((ROOT / "reports/metrics.json").read_text())["hard"]["nominal_5_cycles"]
    cell = {**cell, "apex_m_mean_per_cycle": [2.3, 2.0, float("nan"), float("nan"), float("nan")],
            "apex_m_std_per_cycle": [0.02, 0.05, float("nan"), float("nan"), float("nan")]}  # fmt: skip
    write_json(tmp_path / "m.json", {"hard": {"nominal_5_cycles": cell}})
    raw = (tmp_path / "m.json").read_text()
    assert "NaN" not in raw and "null" in raw
    metrics = _null_to_nan(json.loads(raw))
    assert "n/a" in cycles_table(metrics, "nominal_5_cycles")
    png = plot_cycles(metrics, "nominal_5_cycles", tmp_path / "cycles.png")
    assert png.stat().st_size > 1000


def test_the_report_shows_the_evaluations_records_and_simulates_nothing(tmp_path, params, monkeypatch):
    """The plots and the text come from the recorded file; a report that stepped a controller fails."""
    import dataclasses

    from pipeline.control import composed
    from pipeline.evaluation.matrix import record_trajectories, save_trajectories
    from pipeline.reporting.report import build_report

    ev = dataclasses.replace(params.evaluate, seeds=(7,), max_time=1.0, record_envs=2)
    p = dataclasses.replace(params, evaluate=ev)
    traj = save_trajectories(tmp_path / "t.npz", record_trajectories(RELEASE, p, variants=["hard"]))

    def no_sim(*a, **k):
        raise AssertionError("the report simulated")

    monkeypatch.setattr(composed.ComposedController, "__init__", no_sim)
    md = build_report(controller=RELEASE, correctors={}, metrics_path=RELEASE / "corrector/eval.json",
                      sweep_path=None, trajectories_path=traj, out=tmp_path / "out", params=p,
                      render=False).read_text()  # fmt: skip
    assert "the first 2 envs of evaluation seed 7" in md
    assert (tmp_path / "out/figures/height.png").stat().st_size > 1000


def test_the_ablation_evaluates_the_nominal_chain_beside_this_one(tmp_path, params_file):
    """`python -m stages.evaluate ablation` runs the matrix on `params.ablation`'s chain (its experts
    and its own correctors), and the report sets its rows beside this chain's."""
    import dataclasses
    import os

    from pipeline.config import load_params
    from pipeline.evaluation.matrix import load_trajectories
    from pipeline.reporting.report import build_report

    raw = yaml.safe_load(params_file.read_text())
    raw["evaluate"].update(episodes=3, seeds=[11, 12], max_time=1.5, record_envs=2)
    raw["ablation"] = {"controller": str(RELEASE / "nominal"), "variants": ["hard", "rl"]}
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    argv = [sys.executable, "-m", "stages.evaluate", "ablation", "models/experts", "models/corrector", path]
    subprocess.run(argv, cwd=tmp_path, env=env, check=True, capture_output=True, text=True)
    ab = json.loads((tmp_path / "reports/ablation.json").read_text())
    assert list(ab) == ["hard", "rl"]
    for v in ab:
        assert set(ab[v]) == {"nominal", "disturbed", "disturbed_2x", "nominal_5_cycles"}
        assert all(len(c["success_rate_per_seed"]) == 2 and c["episodes"] == 6 for c in ab[v].values())
    # the rl rows ran the nominal chain's corrector (it corrects); hard switching corrects nothing
    assert max(max(j) for j in ab["rl"]["disturbed"]["correction_abs_mean_per_joint"].values()) > 0
    assert max(max(j) for j in ab["hard"]["disturbed"]["correction_abs_mean_per_joint"].values()) == 0

    params = load_params(path)
    traj = tmp_path / "t.npz"
    from pipeline.evaluation.matrix import record_trajectories, save_trajectories

    p = dataclasses.replace(params, evaluate=dataclasses.replace(params.evaluate, seeds=(7,)))
    save_trajectories(traj, record_trajectories(RELEASE, p, variants=["hard"]))
    assert ("hard", "disturbed") in load_trajectories(traj)
    build_report(controller=RELEASE, correctors={}, metrics_path=RELEASE / "corrector/eval.json",
                 sweep_path=None, trajectories_path=traj, out=tmp_path / "out", params=params,
                 ablation_path=tmp_path / "reports/ablation.json", render=False)  # fmt: skip
    results = (tmp_path / "out/results.md").read_text()
    rows = [r for r in results.splitlines() if r.startswith(f"| `{RELEASE}")]
    assert [r.split(" | ")[1] for r in rows] == ["hard", "rl", "hard", "rl"]  # the ablation's, then ours
    shown = " / ".join(f"{x:.2f}" for x in ab["rl"]["disturbed"]["success_rate_per_seed"])
    assert f"({shown})" in rows[1]
    assert "### The chains side by side" in (tmp_path / "out/report.md").read_text()


def test_the_ablation_needs_its_block(tmp_path, params_file):
    """Without `ablation` in params.yaml the stage stops with one line naming the block; a variant
    that does not exist is refused when the params load."""
    import os

    from pipeline.config import parse_params
    from pipeline.errors import ConfigError

    raw = yaml.safe_load(params_file.read_text())
    raw.pop("ablation", None)
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    argv = [sys.executable, "-m", "stages.evaluate", "ablation", "models/experts", "models/corrector", path]
    r = subprocess.run(argv, cwd=tmp_path, env=env, capture_output=True, text=True)
    assert r.returncode != 0 and "no 'ablation' block" in r.stderr
    raw["ablation"] = {"controller": "x", "variants": ["hard", "fancy"]}
    with pytest.raises(ConfigError, match="ablation.variants"):
        parse_params(raw)
