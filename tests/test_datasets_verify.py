"""`jump data verify` on a tiny harvested dataset, good and corrupted in each way it checks, and
LeRobot's own viewer (`lerobot-dataset-viz`) writing a Rerun recording of it headless."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from pipeline.cli import app
from pipeline.data.datasets import repo_id
from tests.conftest import RELEASE, ROOT

pytestmark = pytest.mark.integration

BIN = Path(sys.executable).parent
WINDOWS = 2
NAME = "t31"  # the shortest windows (20 frames)
FRAMES = WINDOWS * 20
DATA = "data/chunk-000/file-000.parquet"


@pytest.fixture(scope="module")
def dataset(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("verify") / "transitions"
    r = subprocess.run(
        [str(BIN / "jump"), "harvest", "--controller", str(RELEASE), "--out", str(out)]
        + ["--windows", str(WINDOWS), "--envs", "20"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    )
    assert NAME in r.stdout
    return out / NAME


def truncate(root: Path) -> str:
    f = root / DATA
    f.write_bytes(f.read_bytes()[: f.stat().st_size // 2])
    return f"{f}: not a readable parquet file"


def delete(root: Path) -> str:
    (root / DATA).unlink()
    return f"{root / DATA}: missing"


def total_frames(root: Path) -> str:
    f = root / "meta" / "info.json"
    info = json.loads(f.read_text())
    info["total_frames"] += 1
    f.write_text(json.dumps(info, indent=4))
    return f"{f}: total_frames {FRAMES + 1} but the data files hold {FRAMES} rows"


def drop_row(root: Path) -> str:
    import pyarrow.parquet as pq

    f = root / DATA
    table = pq.read_table(f)
    pq.write_table(table.slice(0, table.num_rows - 1), f)
    return f"{f}: episode {WINDOWS - 1} has 19 rows, the episodes index"


def drop_column(root: Path) -> str:
    import pyarrow.parquet as pq

    f = root / DATA
    pq.write_table(pq.read_table(f).drop_columns(["action.diff"]), f)
    return f"{f}: column(s) action.diff of meta/info.json's features missing"


def wrong_shape(root: Path) -> str:
    f = root / "meta" / "info.json"
    info = json.loads(f.read_text())
    info["features"]["action"]["shape"] = [7]
    f.write_text(json.dumps(info, indent=4))
    return f"{root / DATA}: column action has shape (6,), meta/info.json says (7,)"


def truncate_episodes_index(root: Path) -> str:
    f = root / "meta" / "episodes" / "chunk-000" / "file-000.parquet"
    f.write_bytes(f.read_bytes()[:100])
    return f"{f}: not a readable parquet file"


def nan_stats(root: Path) -> str:
    f = root / "meta" / "stats.json"
    stats = json.loads(f.read_text())
    stats["action"]["mean"][2] = float("nan")
    f.write_text(json.dumps(stats))
    return f"{f}: not finite: action.mean[2] = nan"


def _poison(root: Path, column: str, row: int, value: float) -> str:
    """Write ``value`` into one number of ``column`` at ``row`` of the data file."""
    import numpy as np
    import pyarrow as pa
    import pyarrow.parquet as pq

    f = root / DATA
    table = pq.read_table(f)
    col = table.column(column).combine_chunks()
    x = np.array(col.to_pylist(), dtype=np.float32)
    x.reshape(len(x), -1)[row, -1] = value
    arr = pa.array(list(x), type=col.type) if x.ndim > 1 else pa.array(x, type=col.type)
    pq.write_table(table.set_column(table.column_names.index(column), column, arr), f)
    episode = row // 20
    return f"{f}: column {column} is not finite (episode {episode}, row {row}: {value})"


def nan_state(root: Path) -> str:
    return _poison(root, "observation.state", 3, float("nan"))


def inf_action(root: Path) -> str:
    return _poison(root, "action", 25, float("inf"))


def nan_reward(root: Path) -> str:  # a shape-(1,) feature, stored as a scalar column
    return _poison(root, "next.reward", 39, float("-inf"))


def invoke(*args: str):
    return CliRunner().invoke(app, list(args))


def test_good_dataset_is_ok(dataset):
    r = invoke("data", "verify", str(dataset))
    assert r.exit_code == 0, r.output
    assert r.stdout.strip() == f"OK {dataset}: {WINDOWS} episodes, {FRAMES} frames"


@pytest.mark.parametrize(
    "corrupt",
    [truncate, delete, total_frames, drop_row, drop_column, wrong_shape, truncate_episodes_index, nan_stats]
    + [nan_state, inf_action, nan_reward],
)
@pytest.mark.parametrize("command", ["verify", "info"])
def test_corrupt_dataset_is_one_line_naming_the_file(dataset, tmp_path, corrupt, command):
    root = tmp_path / NAME
    shutil.copytree(dataset, root)
    msg = corrupt(root)
    r = invoke("data", command, str(root))
    assert r.exit_code == 2, r.output
    assert r.stdout == ""  # data info fails before printing anything
    err = r.stderr.strip()
    assert err.count("\n") == 0 and err.startswith("error: ") and msg in err, err


def test_stats_json_is_written_with_sorted_keys(dataset):
    """LeRobot writes stats.json in a run-dependent key order; ours is sorted, so two harvests of
    the same frames give the same bytes (and the same DVC hash)."""
    text = (dataset / "meta" / "stats.json").read_text()
    stats = json.loads(text)
    assert list(stats) == sorted(stats)
    assert text == json.dumps(stats, indent=4, sort_keys=True) + "\n"


def test_missing_dataset(tmp_path):
    r = invoke("data", "verify", str(tmp_path / "nope"))
    assert r.exit_code == 2 and "not a LeRobot dataset" in r.stderr


def test_lerobot_dataset_viz_writes_a_rerun_recording(dataset, tmp_path):
    """LeRobot's own viewer reads the dataset and saves a .rrd headless (no viewer spawned)."""
    out = tmp_path / "rrd"
    env = {**os.environ, "HF_HUB_OFFLINE": "1", "HF_DATASETS_OFFLINE": "1"}
    cmd = [str(BIN / "lerobot-dataset-viz"), "--repo-id", repo_id(NAME), "--root", str(dataset)]
    cmd += ["--episode-index", "0", "--save", "1", "--output-dir", str(out), "--num-workers", "0"]
    r = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    rrd = list(out.glob("*.rrd"))
    assert [p.name for p in rrd] == [f"{repo_id(NAME).replace('/', '_')}_episode_0.rrd"]
    assert rrd[0].stat().st_size > 0
    rerun = BIN / "rerun"
    if rerun.exists():  # the rerun CLI ships with rerun-sdk: the recording loads and holds the action
        v = subprocess.run([str(rerun), "rrd", "verify", str(rrd[0])], capture_output=True, text=True)
        assert v.returncode == 0, v.stderr
        p = subprocess.run([str(rerun), "rrd", "print", str(rrd[0])], capture_output=True, text=True)
        assert "/action/0" in p.stdout and "/state/0" in p.stdout
