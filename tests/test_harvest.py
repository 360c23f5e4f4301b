"""Harvest into LeRobot datasets from the released experts: exact counts, three loaders, cards,
determinism, no half-written data, no silent overwrite; `jump data info|show`."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pipeline.data import keys as K
from pipeline.errors import JumpError
from tests.conftest import RELEASE, ROOT

pytestmark = pytest.mark.integration


JUMP = str(Path(sys.executable).with_name("jump"))
WINDOWS = 4
FRAMES = {"t31": 20, "t12": 50, "t23": 100}


def jump(*args, check=True):
    return subprocess.run([JUMP, *args], cwd=ROOT, capture_output=True, text=True, check=check)


@pytest.fixture(scope="module")
def harvested(tmp_path_factory):
    out = tmp_path_factory.mktemp("harvest") / "transitions"
    r = jump(
        "harvest", "--controller", str(RELEASE), "--out", str(out), "--windows", str(WINDOWS), "--envs", "20"
    )
    assert "t23" in r.stdout
    return out


@pytest.mark.parametrize("t", ["t31", "t12", "t23"])
def test_exact_counts_and_three_loaders(harvested, t):
    import pyarrow.parquet as pq
    from datasets import load_dataset
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    root = harvested / t
    ds = LeRobotDataset(f"onelegjump/{t}", root=root)
    assert ds.meta.total_episodes == WINDOWS and ds.meta.total_frames == WINDOWS * FRAMES[t]
    item = ds[0]
    assert tuple(item[K.STATE].shape) == (22,) and tuple(item[K.S_SWITCH].shape) == (22,)
    for k in (K.A_OUT, K.A_IN, K.A_DIFF, K.A_SELECT, K.TEACHER, K.ACTION):
        assert tuple(item[k].shape) == (6,)
    files = sorted(str(p) for p in (root / "data").glob("*/*.parquet"))
    hf = load_dataset("parquet", data_files=files, split="train")
    assert len(hf) == WINDOWS * FRAMES[t]
    table = pq.read_table(files[0])
    assert set(K.FEATURES) <= set(table.column_names)
    tid = np.array(table.column(K.TRANSITION_ID).to_pylist()).ravel()
    assert (tid == ["t31", "t12", "t23"].index(t)).all()
    # a_diff = a_out - a_in; the teacher is a ramp (1 - k/R) a_diff over the first R - 1 frames, then
    # 0 (R = corrector.teacher.ramp_steps); done on the last frame
    a_out = np.array(table.column(K.A_OUT).to_pylist())
    a_in = np.array(table.column(K.A_IN).to_pylist())
    np.testing.assert_allclose(np.array(table.column(K.A_DIFF).to_pylist()), a_out - a_in, atol=1e-6)
    teach = np.array(table.column(K.TEACHER).to_pylist())
    ep = np.array(table.column("episode_index").to_pylist())
    first = np.flatnonzero(np.r_[True, ep[1:] != ep[:-1]])
    last = np.r_[first[1:] - 1, len(ep) - 1]
    np.testing.assert_allclose(teach[last], 0.0, atol=1e-6)
    from pipeline.config import load_params

    ramp = int(load_params(ROOT / "params.yaml").corrector.teacher.ramp_steps[t])
    a_diff = a_out - a_in
    k = np.arange(len(ep)) - first[np.searchsorted(first, np.arange(len(ep)), side="right") - 1] + 1
    w = np.where(k < ramp, 1.0 - k / max(ramp, 1), 0.0)
    np.testing.assert_allclose(teach, w[:, None] * a_diff, atol=1e-5)
    done = np.array(table.column(K.DONE).to_pylist()).ravel()
    assert done[last].all() and done.sum() == WINDOWS
    card = (root / "README.md").read_text()
    assert "replaced" in card and "teacher" in card and "seed" in card


def test_same_seed_byte_identical_parquet(harvested, tmp_path):
    again = tmp_path / "transitions"
    jump(
        "harvest",
        "--controller",
        str(RELEASE),
        "--out",
        str(again),
        "--windows",
        str(WINDOWS),
        "--envs",
        "20",
    )
    for t in FRAMES:
        a = sorted((harvested / t / "data").glob("*/*.parquet"))
        b = sorted((again / t / "data").glob("*/*.parquet"))
        assert [p.read_bytes() for p in a] == [p.read_bytes() for p in b]


def test_no_silent_overwrite(harvested):
    r = jump("harvest", "--controller", str(RELEASE), "--out", str(harvested), "--windows", "1", check=False)
    assert r.returncode == 2 and "--replace" in r.stderr


def test_crash_leaves_no_half_dataset(tmp_path, monkeypatch):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    from pipeline.data.datasets import write_dataset

    calls = {"n": 0}
    real = LeRobotDataset.save_episode

    def boom(self, *a, **kw):
        calls["n"] += 1
        if calls["n"] == 2:
            raise KeyboardInterrupt  # as if the harvest were killed mid-write
        return real(self, *a, **kw)

    monkeypatch.setattr(LeRobotDataset, "save_episode", boom)
    ep = {k: np.zeros((3, *f["shape"]), dtype=f["dtype"]) for k, f in K.FEATURES.items()}
    with pytest.raises(KeyboardInterrupt):
        write_dataset(tmp_path, "t12", [ep, ep, ep], task="x", description="x")
    assert list(tmp_path.iterdir()) == []
    monkeypatch.setattr(LeRobotDataset, "save_episode", real)
    write_dataset(tmp_path, "t12", [ep], task="x", description="x")
    with pytest.raises(JumpError, match="--replace"):
        write_dataset(tmp_path, "t12", [ep], task="x", description="x")


def test_data_info_and_show(harvested, tmp_path):
    r = jump("data", "info", str(harvested / "t23"))
    assert f"{WINDOWS} episodes, {WINDOWS * 100} frames" in r.stdout
    png = tmp_path / "w.png"
    r = jump("data", "show", str(harvested / "t12"), "--episode", "1", "--plot", str(png))
    assert "50 frames" in r.stdout and png.stat().st_size > 1000
    r = jump("data", "info", str(tmp_path / "nope"), check=False)
    assert r.returncode == 2 and "not a LeRobot dataset" in r.stderr
    info = json.loads((harvested / "t31" / "harvest.json").read_text())
    assert info["windows"]["t31"] == WINDOWS


def _snapshot(root: Path) -> dict[str, bytes]:
    return {str(f.relative_to(root)): f.read_bytes() for f in sorted(root.rglob("*")) if f.is_file()}


def test_replace_killed_mid_write_keeps_the_old_set(harvested, tmp_path, monkeypatch):
    """``--replace`` killed while the second dataset is written: all three old datasets are
    untouched, and nothing is left beside them that a later run trips on."""
    import shutil

    import pipeline.data.harvest as H
    from pipeline.config import load_params

    root = tmp_path / "transitions"
    shutil.copytree(harvested, root)
    before = _snapshot(root)
    real = H.write_dataset
    calls = {"n": 0}

    def killed(*a, **kw):
        calls["n"] += 1
        if calls["n"] == 2:
            raise KeyboardInterrupt
        return real(*a, **kw)

    monkeypatch.setattr(H, "write_dataset", killed)
    params = load_params(ROOT / "params.yaml")
    with pytest.raises(KeyboardInterrupt):
        H.harvest(RELEASE, root, params, windows=1, num_envs=20, seed=11, replace=True)
    assert _snapshot(root) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["transitions"]
    monkeypatch.setattr(H, "write_dataset", real)
    rep = H.harvest(RELEASE, root, params, windows=1, num_envs=20, seed=11, replace=True)
    assert rep["windows"] == {"t31": 1, "t12": 1, "t23": 1}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["transitions"]
    for t in ("t31", "t12", "t23"):
        assert json.loads((root / t / "meta" / "info.json").read_text())["total_episodes"] == 1


@pytest.mark.parametrize("kill_at", [0, 1, 2, 3])
def test_a_kill_during_the_swap_leaves_one_whole_set(harvested, tmp_path, monkeypatch, kill_at):
    """The swap is three renames and a delete; killed before rename 0, 1, 2 or the delete (3), the next run's
    :func:`recover_harvest` finds either the whole old set or the whole new one, and no leftovers.
    The old root's other files survive either way."""
    import shutil

    import pipeline.data.harvest as H

    root = tmp_path / "transitions"
    shutil.copytree(harvested, root)
    (root / "notes.txt").write_text("mine")
    old = _snapshot(root)
    new = H._aside(root, "new")
    shutil.copytree(harvested, new)
    (new / "t31" / "harvest.json").write_text('{"new": true}')
    want_new = {**_snapshot(new), "notes.txt": b"mine"}
    real = Path.rename
    done = {"n": 0}

    def rename(self, target):
        if done["n"] == kill_at:
            raise KeyboardInterrupt
        done["n"] += 1
        return real(self, target)

    def rmtree(*a, **kw):
        raise KeyboardInterrupt

    monkeypatch.setattr(Path, "rename", rename)
    monkeypatch.setattr(H.shutil, "rmtree", rmtree)
    with pytest.raises(KeyboardInterrupt):
        H._swap_in(new, root)
    assert done["n"] == kill_at
    monkeypatch.undo()
    H.recover_harvest(root)
    assert _snapshot(root) in (old, want_new)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["transitions"]
