"""Transition datasets in the LeRobot format (v3.0, lerobot 0.4.4): writing with LeRobot's own API
into a temporary folder that is moved into place only once finalised, a dataset card, and the
readers used by ``jump data info|show``."""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pipeline import keys as K
from pipeline.errors import JumpError

FPS = 100
ROBOT_TYPE = "onelegjump"
REPO_PREFIX = "onelegjump"


def repo_id(name: str) -> str:
    return f"{REPO_PREFIX}/{name}"


def _quiet_datasets() -> None:
    import datasets

    datasets.disable_progress_bars()
    datasets.logging.set_verbosity_error()


def write_dataset(
    root: Path,
    name: str,
    episodes: Sequence[dict[str, np.ndarray]],
    *,
    task: str,
    description: str,
    replace: bool = False,
    extra_files: dict[str, str] | None = None,
    progress: Callable[[int], None] | None = None,
) -> Path:
    """Write ``episodes`` (each a dict feature key -> (T, ...) array) as the LeRobot dataset
    ``root/name``. Written into ``root/.name.tmp`` and renamed when finalised, so a crash never
    leaves half a dataset; an existing dataset is replaced only with ``replace``."""
    _quiet_datasets()
    dst = root / name
    if dst.exists() and not replace:
        raise JumpError(f"dataset exists: {dst} (pass --replace to overwrite it)")
    tmp = root / f".{name}.tmp"
    shutil.rmtree(tmp, ignore_errors=True)
    root.mkdir(parents=True, exist_ok=True)
    try:
        _write(tmp, name, episodes, task, description, extra_files, progress)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)  # nothing half-written is left behind
        raise
    if dst.exists():
        shutil.rmtree(dst)
    tmp.rename(dst)
    return dst


def _write(
    tmp: Path,
    name: str,
    episodes: Sequence[dict[str, np.ndarray]],
    task: str,
    description: str,
    extra_files: dict[str, str] | None,
    progress: Callable[[int], None] | None,
) -> None:
    from lerobot.datasets.lerobot_dataset import LeRobotDataset
    from lerobot.datasets.utils import create_lerobot_dataset_card

    ds = LeRobotDataset.create(
        repo_id=repo_id(name), fps=FPS, features=K.FEATURES, root=tmp, robot_type=ROBOT_TYPE, use_videos=False
    )
    try:
        for i, ep in enumerate(episodes):
            n = len(ep[K.STATE])
            for t in range(n):
                frame = {
                    k: np.asarray(ep[k][t], dtype=f["dtype"]).reshape(f["shape"])
                    for k, f in K.FEATURES.items()
                }
                frame["task"] = task
                ds.add_frame(frame)
            ds.save_episode()
            if progress is not None:
                progress(i + 1)
    finally:
        ds.finalize()  # closes LeRobot's parquet writers, also on the way out of an error
    card = create_lerobot_dataset_card(
        tags=["onelegjump", "skill-transition", "mujoco"],
        dataset_info=ds.meta.info,
        license="apache-2.0",
        repo_id=repo_id(name),
        dataset_description=description,
    )
    card.save(str(tmp / "README.md"))
    for fname, text in (extra_files or {}).items():
        (tmp / fname).write_text(text)


def feature_table() -> str:
    rows = ["| feature | dtype | shape | meaning |", "| --- | --- | --- | --- |"]
    for k, f in K.FEATURES.items():
        rows.append(f"| `{k}` | {f['dtype']} | {tuple(f['shape'])} | {K.DESCRIPTIONS[k]} |")
    return "\n".join(rows)


def load_lerobot(path: Path):
    """Open a finished dataset with LeRobot, offline."""
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    path = Path(path)
    if not (path / "meta" / "info.json").exists():
        raise JumpError(f"not a LeRobot dataset: {path} (meta/info.json missing)")
    return LeRobotDataset(repo_id(path.name), root=path)


def read_table(path: Path):
    """All frames as a pyarrow Table (no LeRobot needed)."""
    import pyarrow.parquet as pq

    files = sorted((Path(path) / "data").glob("*/*.parquet"))
    if not files:
        raise JumpError(f"no parquet data under {path}/data")
    import pyarrow as pa

    return pa.concat_tables([pq.read_table(f) for f in files])


def dataset_info(path: Path) -> dict[str, Any]:
    """Counts, card summary and per-feature stats of a dataset (for ``jump data info``)."""
    path = Path(path)
    info_f = path / "meta" / "info.json"
    if not info_f.exists():
        raise JumpError(f"not a LeRobot dataset: {path} (meta/info.json missing)")
    info = json.loads(info_f.read_text())

    def read(f: Path) -> dict:
        return json.loads(f.read_text()) if f.exists() else {}

    stats = read(path / "meta" / "stats.json")
    harvest = read(path / "harvest.json")
    feats = {}
    for k in K.FEATURES:
        st = stats.get(k, {})
        feats[k] = {s: st[s] for s in ("mean", "std", "min", "max") if s in st}
    return {
        "path": str(path),
        "repo_id": repo_id(path.name),
        "codebase_version": info.get("codebase_version"),
        "fps": info.get("fps"),
        "total_episodes": info.get("total_episodes"),
        "total_frames": info.get("total_frames"),
        "harvest": harvest,
        "features": feats,
    }
