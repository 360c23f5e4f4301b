"""Training artifacts on disk: folders written whole or not at all, SB3 zips saved byte for byte
the same for the same run (no clock, no memory addresses), the wall-time file, and the curve CSV.
The experts and the corrector write through these."""

from __future__ import annotations

import csv
import io
import json
import shutil
import zipfile
from pathlib import Path
from typing import Any


def atomic_dir_write(dst: Path, write: Any) -> None:
    """Write a folder via ``write(tmp_dir)`` and move it into place only when complete."""
    tmp = dst.with_name(dst.name + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    write(tmp)
    old = dst.with_name(dst.name + ".old")
    shutil.rmtree(old, ignore_errors=True)
    if dst.exists():
        dst.rename(old)
    tmp.rename(dst)
    shutil.rmtree(old, ignore_errors=True)


def write_into(out_dir: Path, write: Any) -> None:
    """Write files via ``write(tmp)`` into a temporary folder inside ``out_dir``, then move each into
    ``out_dir`` (a crash leaves the previous files or none, never half of one)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    tmp = out_dir / "final.tmp"
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir()
    write(tmp)
    for f in tmp.iterdir():
        f.replace(out_dir / f.name)
    tmp.rmdir()


#: what SB3 saves that depends on the clock (episode wall times, the start time): left out
_CLOCK_ATTRS = ["ep_info_buffer", "ep_success_buffer", "start_time"]


TIMING_FILE = "timing.json"


def _stable_data(raw: bytes) -> bytes:
    """SB3's ``data`` entry with only the pickled form of each serialised object: the readable
    extras beside it print memory addresses (``<function ... at 0x7f...>``) that differ per run."""
    data = json.loads(raw)
    for k, v in data.items():
        if isinstance(v, dict) and ":serialized:" in v:
            data[k] = {key: v[key] for key in (":type:", ":serialized:") if key in v}
    return json.dumps(data, indent=4).encode()


def _stable_system_info(raw: bytes) -> bytes:
    """SB3's ``system_info.txt`` without its OS line, which names the machine's kernel build: the
    library versions it keeps are pinned by ``requirements.lock``, so the bytes do not depend on
    the machine that trained."""
    lines = raw.decode().splitlines(keepends=True)
    return "".join(ln for ln in lines if not ln.startswith("- OS:")).encode()


def save_model(model: Any, path: Path) -> None:
    """``model.save`` with the same bytes for the same weights: no clock-dependent attributes
    (SB3 sets them again when learning starts), no memory addresses, no kernel build, fixed zip
    timestamps."""
    buf = io.BytesIO()
    model.save(buf, exclude=_CLOCK_ATTRS)
    tmp = path.with_name(path.name + ".tmp")
    with zipfile.ZipFile(buf) as src, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as dst:
        for info in src.infolist():
            zi = zipfile.ZipInfo(info.filename, date_time=(1980, 1, 1, 0, 0, 0))
            zi.compress_type = zipfile.ZIP_DEFLATED
            zi.external_attr = info.external_attr
            body = src.read(info.filename)
            if info.filename == "data":
                body = _stable_data(body)
            elif info.filename == "system_info.txt":
                body = _stable_system_info(body)
            dst.writestr(zi, body)
    tmp.replace(path)


def read_wall_s(d: Path) -> float:
    """Wall time recorded in an expert folder (``timing.json``; older folders: ``meta.json``)."""
    for name, key in ((TIMING_FILE, "wall_s"), ("meta.json", "wall_s")):
        if (d / name).exists():
            v = json.loads((d / name).read_text()).get(key)
            if v is not None:
                return float(v)
    return 0.0


def write_curve(path: Path, rows: list[dict[str, Any]], fields: tuple[str, ...]) -> None:
    """One CSV row per update with the columns ``fields`` (floats to 6 significant digits)."""
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def read_curve(path: Path) -> list[dict[str, Any]]:
    """:func:`write_curve`'s rows back (``[]`` when there is no file). An empty cell is a column the
    run that wrote the row did not log (a reward term added since, in the rows of an expert trained
    before it and fine-tuned now): it is left out of that row, and written back empty."""
    if not path.exists():
        return []
    with path.open() as f:
        return [
            {
                k: float(v) if k not in ("update", "timesteps", "episodes", "blowups") else int(float(v))
                for k, v in r.items()
                if v != ""
            }
            for r in csv.DictReader(f)
        ]


#: the files of a finished PPO run (an expert or the RL corrector) besides the extra ones it keeps
RUN_FILES = ("model.zip", "vecnormalize.pkl", "meta.json", "curve.csv", TIMING_FILE)


def save_run(
    d: Path,
    model: Any,
    meta: dict[str, Any],
    rows: list[dict[str, Any]],
    wall_s: float,
    fields: tuple[str, ...],
) -> None:
    """A PPO run's files into the existing folder ``d``: ``model.zip`` (byte-stable), the env's
    ``vecnormalize.pkl`` when it normalises, ``meta.json``, ``curve.csv`` (columns ``fields``, one row
    per update) and ``timing.json`` (wall time, steps/s and, when the rows time each update, those)."""
    from stable_baselines3.common.vec_env import VecNormalize

    save_model(model, d / "model.zip")
    venv = model.get_env()
    if isinstance(venv, VecNormalize):
        venv.save(str(d / "vecnormalize.pkl"))
    (d / "meta.json").write_text(json.dumps(meta, indent=2) + "\n")
    write_curve(d / "curve.csv", rows, fields)
    timing = {
        "wall_s": round(wall_s, 2),
        "timesteps": int(meta["timesteps"]),
        "steps_per_s": round(meta["timesteps"] / max(wall_s, 1e-9), 1),
        "updates": [[r["update"], r["timesteps"], r["wall_s"], r["sps"]] for r in rows if "sps" in r],
    }
    (d / TIMING_FILE).write_text(json.dumps(timing) + "\n")


def resume_run(ckpt: Path, venv: Any) -> tuple[Any, Any, list[dict[str, Any]], float, int]:
    """Load the checkpoint folder ``ckpt`` onto ``venv`` (its observation/return statistics too):
    ``(model, venv, curve rows, wall time so far, timesteps done)``."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    if isinstance(venv, VecNormalize) and (ckpt / "vecnormalize.pkl").exists():
        venv = VecNormalize.load(str(ckpt / "vecnormalize.pkl"), venv.venv)
    model = PPO.load(ckpt / "model.zip", env=venv, device="cpu")
    done = int(json.loads((ckpt / "meta.json").read_text())["timesteps"])
    return model, venv, read_curve(ckpt / "curve.csv"), read_wall_s(ckpt), done


def finish_run(out_dir: Path, write: Any) -> None:
    """Replace a run's files in ``out_dir`` by what ``write(tmp)`` writes (each file moved into place
    whole) and drop its resume checkpoint."""
    for name in RUN_FILES:
        (out_dir / name).unlink(missing_ok=True)
    write_into(out_dir, write)
    shutil.rmtree(out_dir / "checkpoint", ignore_errors=True)
