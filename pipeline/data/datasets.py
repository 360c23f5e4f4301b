"""Transition datasets in the LeRobot format (v3.0, lerobot 0.4.4): writing with LeRobot's own API
into a temporary folder that is moved into place only once finalised, a dataset card, and the
readers and the checker used by ``jump data info|show|verify``."""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pipeline.data import keys as K
from pipeline.errors import JumpError, read_json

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
    _sort_stats(tmp / "meta" / "stats.json")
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


#: columns of the episodes index (meta/episodes/*/*.parquet) that ``verify_dataset`` reads
_EPISODE_COLUMNS = (
    "episode_index",
    "length",
    "dataset_from_index",
    "dataset_to_index",
    "data/chunk_index",
    "data/file_index",
)


def _read_parquet(f: Path, columns: Sequence[str] | None = None):
    """Read a parquet file, any failure (truncated, not parquet, missing columns) a one-line
    :class:`JumpError` naming the file."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        return pq.read_table(f, columns=list(columns) if columns is not None else None)
    except (pa.ArrowException, OSError, ValueError) as exc:
        msg = " ".join(str(exc).replace(f"'{f}'", "").split())  # pyarrow repeats the path
        msg = msg.removeprefix("Could not open Parquet input source :").strip().split(". ")[0].rstrip(".")
        raise JumpError(f"{f}: not a readable parquet file ({msg})") from None


def _arrow_shape(tp) -> tuple[int | None, ...]:
    """The per-row shape a pyarrow type stores: () for a scalar, one entry per list level
    (None where the list has no fixed size)."""
    import pyarrow as pa

    shape: list[int | None] = []
    while pa.types.is_list(tp) or pa.types.is_large_list(tp) or pa.types.is_fixed_size_list(tp):
        shape.append(tp.list_size if pa.types.is_fixed_size_list(tp) else None)
        tp = tp.value_type
    return tuple(shape)


def _arrow_leaf(tp):
    import pyarrow as pa

    while pa.types.is_list(tp) or pa.types.is_large_list(tp) or pa.types.is_fixed_size_list(tp):
        tp = tp.value_type
    return tp


def _check_columns(f: Path, schema, features: dict[str, dict]) -> None:
    """Data columns against info.json's features: names, and shape and dtype where the parquet
    type tells them (fixed-size lists; a shape-(1,) feature is stored as a scalar)."""
    import pyarrow as pa

    stored = {k: ft for k, ft in features.items() if ft.get("dtype") != "video"}  # videos live in mp4s
    names = [n for n in schema.names if not n.startswith("__index_level_")]
    missing = [k for k in stored if k not in names]
    if missing:
        raise JumpError(f"{f}: column(s) {', '.join(missing)} of meta/info.json's features missing")
    extra = [n for n in names if n not in stored]
    if extra:
        raise JumpError(f"{f}: column(s) {', '.join(extra)} not among meta/info.json's features")
    for k, ft in stored.items():
        tp = schema.field(k).type
        want = tuple(ft.get("shape") or ())
        got = _arrow_shape(tp)
        if got == ():
            got = (1,) if want == (1,) else ()  # LeRobot stores shape-(1,) features as scalars
        if len(got) != len(want) or any(g is not None and g != w for g, w in zip(got, want, strict=False)):
            shown = tuple("?" if g is None else g for g in got)
            raise JumpError(f"{f}: column {k} has shape {shown}, meta/info.json says {want}")
        try:
            dtype = pa.from_numpy_dtype(np.dtype(ft["dtype"]))
        except (TypeError, KeyError, pa.ArrowException):
            continue  # image, string, ...: no numeric dtype to compare
        if _arrow_leaf(tp) != dtype:
            raise JumpError(f"{f}: column {k} holds {_arrow_leaf(tp)}, meta/info.json says {ft['dtype']}")


def _non_finite(obj: Any, key: str = "") -> str | None:
    """The first key path in a JSON value whose number is NaN or infinite, else None."""
    if isinstance(obj, dict):
        for k, v in obj.items():
            bad = _non_finite(v, f"{key}.{k}" if key else str(k))
            if bad:
                return bad
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            bad = _non_finite(v, f"{key}[{i}]")
            if bad:
                return bad
    elif isinstance(obj, float) and not np.isfinite(obj):
        return f"{key} = {obj}"
    return None


def _sort_stats(path: Path) -> None:
    """Rewrite LeRobot's ``meta/stats.json`` with its keys sorted: LeRobot writes the same numbers
    in an order that varies from run to run, so the folder's DVC hash changed on every harvest."""
    if path.exists():
        path.write_text(json.dumps(json.loads(path.read_text()), indent=4, sort_keys=True) + "\n")


def _first_non_finite(f: Path, table, ep_idx: np.ndarray) -> str | None:
    """The first numeric column of a data table with a NaN or infinite value, named with the
    episode and frame that hold it, else None."""
    import pyarrow as pa

    for name in table.column_names:
        col = table.column(name)
        if not pa.types.is_floating(_arrow_leaf(col.type)):
            continue
        values = col.combine_chunks()
        while _arrow_shape(values.type):  # list levels, down to the numbers
            values = values.flatten()
        x = values.to_numpy(zero_copy_only=False).reshape(table.num_rows, -1)
        bad = ~np.isfinite(x).all(axis=1)
        if bad.any():
            row = int(np.argmax(bad))
            return (
                f"{f}: column {name} is not finite (episode {int(ep_idx[row])}, row {row}: "
                f"{x[row][~np.isfinite(x[row])][0]})"
            )
    return None


def verify_dataset(root: Path) -> dict[str, Any]:
    """Check a LeRobot v3 dataset on disk without LeRobot: every parquet file under ``data/`` and
    ``meta/`` opens and decodes; the data columns match ``meta/info.json``'s features; the rows
    per episode match the episodes index (``length``, ``dataset_from_index``/``dataset_to_index``,
    the data file it names) and the totals match ``info.json`` (``total_episodes``,
    ``total_frames``); every numeric frame column and ``meta/stats.json`` hold only finite numbers
    (NaN or inf: the first bad column, episode and row are named). Raises :class:`JumpError`
    (one line, naming the bad file) at the first problem; returns the counts otherwise."""
    root = Path(root)
    info_f = root / "meta" / "info.json"
    if not info_f.exists():
        raise JumpError(f"not a LeRobot dataset: {root} (meta/info.json missing)")
    info = read_json(info_f)
    for k in ("total_episodes", "total_frames", "features", "data_path"):
        if k not in info:
            raise JumpError(f"{info_f}: key {k!r} missing")
    n_eps, n_frames, features = info["total_episodes"], info["total_frames"], info["features"]

    # the episodes index
    ep_files = sorted((root / "meta" / "episodes").glob("*/*.parquet"))
    if not ep_files:
        raise JumpError(f"{root / 'meta' / 'episodes'}: no episodes index (*/*.parquet)")
    episodes: dict[int, dict[str, Any]] = {}
    for f in ep_files:
        table = _read_parquet(f)
        missing = [c for c in _EPISODE_COLUMNS if c not in table.column_names]
        if missing:
            raise JumpError(f"{f}: episodes index column(s) {', '.join(missing)} missing")
        for row in table.select(list(_EPISODE_COLUMNS)).to_pylist():
            e = row["episode_index"]
            if e in episodes:
                raise JumpError(f"{f}: episode {e} listed twice in the episodes index")
            if row["length"] != row["dataset_to_index"] - row["dataset_from_index"]:
                raise JumpError(
                    f"{f}: episode {e} length {row['length']} but dataset_from_index "
                    f"{row['dataset_from_index']} .. dataset_to_index {row['dataset_to_index']}"
                )
            episodes[e] = {**row, "index_file": f}
    if len(episodes) != n_eps or sorted(episodes) != list(range(n_eps)):
        raise JumpError(
            f"{info_f}: total_episodes {n_eps} but the episodes index lists {len(episodes)} "
            f"(episodes {_ranges(sorted(episodes))})"
        )
    start = 0
    for e in range(n_eps):
        ep = episodes[e]
        if ep["dataset_from_index"] != start:
            raise JumpError(
                f"{ep['index_file']}: episode {e} starts at dataset_from_index "
                f"{ep['dataset_from_index']}, expected {start} (the previous episode's end)"
            )
        start = ep["dataset_to_index"]
        ep["data_file"] = root / info["data_path"].format(
            chunk_index=ep["data/chunk_index"], file_index=ep["data/file_index"]
        )
    for e in range(n_eps):
        if not episodes[e]["data_file"].exists():
            raise JumpError(
                f"{episodes[e]['data_file']}: missing (the episodes index puts episode {e} in it)"
            )

    # the data files
    data_files = sorted((root / "data").glob("**/*.parquet"))
    if not data_files:
        raise JumpError(f"no parquet data under {root / 'data'}")
    rows: dict[int, list[tuple[Path, np.ndarray]]] = {}
    total = 0
    for f in data_files:
        table = _read_parquet(f)
        _check_columns(f, table.schema, features)
        ep_idx = np.asarray(table.column("episode_index").to_numpy()).ravel()
        index = np.asarray(table.column("index").to_numpy()).ravel()
        bad = _first_non_finite(f, table, ep_idx)
        if bad:
            raise JumpError(bad)
        total += table.num_rows
        for e in np.unique(ep_idx):
            e = int(e)
            if e not in episodes:
                raise JumpError(f"{f}: rows of episode {e}, which the episodes index does not list")
            rows.setdefault(e, []).append((f, index[ep_idx == e]))
    for e in range(n_eps):
        ep = episodes[e]
        parts = rows.get(e, [])
        where = [f for f, _ in parts]
        if ep["data_file"] not in where:
            shown = ", ".join(map(str, where)) or "no data file"
            raise JumpError(f"{ep['data_file']}: holds no rows of episode {e} (found in {shown})")
        if len(where) > 1:
            shown = ", ".join(str(f) for f in where if f != ep["data_file"])
            raise JumpError(
                f"{shown}: rows of episode {e}, which the episodes index puts in {ep['data_file']}"
            )
        idx = next(i for f, i in parts if f == ep["data_file"])
        if len(idx) != ep["length"]:
            raise JumpError(
                f"{ep['data_file']}: episode {e} has {len(idx)} rows, the episodes index "
                f"({ep['index_file']}) says {ep['length']}"
            )
        if len(idx) and (idx.min() != ep["dataset_from_index"] or idx.max() != ep["dataset_to_index"] - 1):
            raise JumpError(
                f"{ep['data_file']}: episode {e} rows have index {idx.min()} .. {idx.max()}, the episodes "
                f"index says {ep['dataset_from_index']} .. {ep['dataset_to_index'] - 1}"
            )
    if total != n_frames:
        raise JumpError(f"{info_f}: total_frames {n_frames} but the data files hold {total} rows")

    # the rest of meta/
    for f in sorted((root / "meta").glob("*.parquet")):
        _read_parquet(f)  # tasks.parquet
    stats_f = root / "meta" / "stats.json"
    if not stats_f.exists():
        raise JumpError(f"{stats_f}: missing")
    stats = read_json(stats_f)
    bad = _non_finite(stats)
    if bad:
        raise JumpError(f"{stats_f}: not finite: {bad}")
    return {
        "path": str(root),
        "episodes": n_eps,
        "frames": n_frames,
        "data_files": len(data_files),
        "episode_index_files": len(ep_files),
    }


def _ranges(xs: Sequence[int]) -> str:
    """``[0, 1, 2, 5]`` -> ``'0-2, 5'``."""
    spans: list[list[int]] = []
    for x in xs:
        if spans and x == spans[-1][1] + 1:
            spans[-1][1] = x
        else:
            spans.append([x, x])
    return ", ".join(str(a) if a == b else f"{a}-{b}" for a, b in spans) or "none"
