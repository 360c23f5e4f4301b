"""Carry the code-dependency hashes of a smoke workspace's dvc.lock into the full profile's.

Usage: .venv/bin/python docs/probes/merge_code_hashes.py SMOKE_WORK_DIR/dvc.lock dvc.lock [params.yaml]

After a change that `docs/probes/smoke_hashes.py` proved leaves every output the same, the full
profile's stages are up to date except for the hashes of their code: this rewrites, in each stage
of the committed lock, the md5 (and size, nfiles) of every dep that is a git-tracked code path
(`pipeline/...`, `stages/...`), taken from the smoke lock, which DVC computed over the same files.
Outs are left alone. With PARAMS (the full profile's params.yaml), each stage's recorded params
values are read again from it, for the keys its dvc.yaml entry lists: for a knob added with a neutral
value (the same smoke proof), that is the only change. Together, what `dvc commit -f` records, on that proof."""

import copy
import sys
from pathlib import Path

import yaml

smoke = yaml.safe_load(Path(sys.argv[1]).read_text())["stages"]
path = Path(sys.argv[2])
lock = yaml.safe_load(path.read_text())
changed = 0
for name, st in lock["stages"].items():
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
path.write_text(yaml.safe_dump(lock, sort_keys=False))
print(f"{changed} code-dep fields updated in {path}")
