"""Restore the four nominal expert stages' outputs from git (`models/release/nominal`) into the workspace
and the local DVC cache, so that `dvc repro` on a fresh machine skips `train_pushoff_crouch`,
`train_flight`, `train_landing` and `train_pushoff` (~41 min + ~25 min here) when the lock says they are
these. Each folder and curve is checked against dvc.lock's hash first; a mismatch is reported and left alone.

Usage (repo root): python docs/probes/2026-12-23_s45_restore_nominal.py

Session 45 rebuilt what the release lacked (the landing's race runs, the crouch push-off's base leg;
`docs/probes/2026-12-23_s45_nominal_records.py`); with them all four hash to the lock of 8c275b7.
"""

import hashlib
import json
import os
import shutil
from pathlib import Path

import yaml

STAGES = {
    "train_pushoff_crouch": "pushoff_crouch",
    "train_flight": "flight",
    "train_landing": "landing",
    "train_pushoff": "pushoff",
}
CACHE = Path(".dvc/cache/files/md5")
lock = yaml.safe_load(Path("dvc.lock").read_text())["stages"]


def files(root: Path) -> list[Path]:
    """The files DVC hashes under root (.dvcignore: timing.json, sb3_log/, bytecode)."""
    out = []
    for dp, dirs, fs in os.walk(root):
        dirs[:] = [d for d in dirs if d not in ("sb3_log", "__pycache__", "checkpoint")]
        out += [Path(dp) / f for f in fs if f != "timing.json" and not f.endswith(".pyc")]
    return sorted(out)


def md5(p: Path) -> str:
    return hashlib.md5(p.read_bytes()).hexdigest()


def cache_file(p: Path, h: str) -> None:
    dst = CACHE / h[:2] / h[2:]
    if not dst.exists():
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(p, dst)
        dst.chmod(0o444)


for stage, name in STAGES.items():
    src = Path("models/release/nominal") / name
    outs = {o["path"]: o["md5"] for o in lock[stage]["outs"]}
    entries = [{"md5": md5(f), "relpath": str(f.relative_to(src))} for f in files(src)]
    entries.sort(key=lambda e: e["relpath"])
    body = json.dumps(entries, sort_keys=True)
    h = hashlib.md5(body.encode()).hexdigest()
    curve = src / "curve.csv"
    want_dir, want_curve = outs[f"models/experts/{name}"], outs[f"reports/curves/{name}.csv"]
    if h + ".dir" != want_dir or md5(curve) != want_curve:
        print(f"{stage}: {src} hashes {h}.dir, the lock wants {want_dir}: not restored")
        continue
    dst = Path("models/experts") / name
    shutil.rmtree(dst, ignore_errors=True)
    shutil.copytree(src, dst, ignore=shutil.ignore_patterns("timing.json"))
    Path("reports/curves").mkdir(parents=True, exist_ok=True)
    shutil.copy2(curve, Path("reports/curves") / f"{name}.csv")
    for f, e in zip(files(src), entries, strict=True):
        cache_file(f, e["md5"])
    cache_file(curve, want_curve)
    man = CACHE / h[:2] / (h[2:] + ".dir")
    man.parent.mkdir(parents=True, exist_ok=True)
    man.write_text(body)
    print(f"{stage}: restored {dst} ({h}.dir) and reports/curves/{name}.csv")
