"""Carry the code-dependency hashes of a smoke workspace's dvc.lock into the full profile's.

Usage: .venv/bin/python docs/probes/merge_code_hashes.py SMOKE_WORK_DIR/dvc.lock dvc.lock [params.yaml]
       .venv/bin/python docs/probes/merge_code_hashes.py --tree dvc.lock [params.yaml]

After a change that `docs/probes/smoke_hashes.py` proved leaves every output the same, the full
profile's stages are up to date except for the hashes of their code: this rewrites, in each stage
of the committed lock, the md5 (and size, nfiles) of every dep that is a git-tracked code path
(`pipeline/...`, `stages/...`), taken from the smoke lock, which DVC computed over the same files.
Outs are left alone. With PARAMS (the full profile's params.yaml), each stage's recorded params
values are read again from it, for the keys its dvc.yaml entry lists: for a knob added with a neutral
value (the same smoke proof), that is the only change. Together, what `dvc commit -f` records, on that proof.

With --tree (session 45) the code hashes are computed here from the working tree's files that git tracks
or would (not ignored), as DVC hashes a directory dep (md5 of the sorted [{"md5", "relpath"}] manifest;
`.dvcignore` drops only bytecode): checked to rewrite the committed lock of e0720be byte for byte. For a
change proved not to move any output some other way (session 45: every expert's params hash the same,
the new code not called at the neutral value)."""

import copy
import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path

import yaml


def tree_dep(path: str) -> dict:
    """md5 / size / nfiles of a code dep as DVC records it, from the files under it git tracks or would."""
    files = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard", path], capture_output=True, text=True, check=True
    ).stdout.split()
    if files == [path]:  # a file
        raw = Path(path).read_bytes()
        return {"md5": hashlib.md5(raw).hexdigest(), "size": len(raw)}
    entries = [
        {"md5": hashlib.md5(Path(f).read_bytes()).hexdigest(), "relpath": os.path.relpath(f, path)}
        for f in files
    ]
    entries.sort(key=lambda e: e["relpath"])
    md5 = hashlib.md5(json.dumps(entries, sort_keys=True).encode()).hexdigest() + ".dir"
    return {"md5": md5, "size": sum(Path(f).stat().st_size for f in files), "nfiles": len(files)}


if sys.argv[1] == "--tree":
    smoke = None
    sys.argv.pop(1)
    sys.argv.insert(1, "")
else:
    smoke = yaml.safe_load(Path(sys.argv[1]).read_text())["stages"]
path = Path(sys.argv[2])
lock = yaml.safe_load(path.read_text())
changed = 0
for name, st in lock["stages"].items():
    if smoke is None:
        new = {
            d["path"]: {"path": d["path"], **tree_dep(d["path"])}
            for d in st.get("deps", [])
            if d["path"].startswith(("pipeline", "stages"))
        }
    else:
        new = {d["path"]: d for d in smoke.get(name, {}).get("deps", [])}
    for d in st.get("deps", []):
        if d["path"].startswith(("pipeline", "stages")) and d["path"] in new:
            for k in ("md5", "size", "nfiles"):
                if k in new[d["path"]] and d.get(k) != new[d["path"]][k]:
                    d[k] = new[d["path"]][k]
                    changed += 1
if len(sys.argv) > 3:
    full = yaml.safe_load(Path(sys.argv[3]).read_text())

    def at(key: str):
        v = full
        for part in key.split("."):
            v = v[part]
        return v

    # the params each stage lists in dvc.yaml (a knob added to a stage's list is recorded too), read
    # again from PARAMS, keys sorted as DVC writes them
    dvc_yaml = yaml.safe_load((path.parent / "dvc.yaml").read_text())["stages"]
    for name, st in lock["stages"].items():
        keys = [k for k in dvc_yaml[name].get("params", []) if isinstance(k, str)]
        if not keys:
            continue
        vals = {k: copy.deepcopy(at(k)) for k in sorted(keys)}
        if st.get("params", {}).get("params.yaml") != vals:
            st.setdefault("params", {})["params.yaml"] = vals
            changed += 1
# written the way dvc writes its lock (ruamel: a null value is left empty), so that a later `dvc commit`
# rewrites the same bytes (tests/test_restore_nominal.py); PyYAML would write `null`
from dvc.utils.serialize import dump_yaml  # noqa: E402

dump_yaml(path, lock)
print(f"{changed} code-dep fields updated in {path}")
