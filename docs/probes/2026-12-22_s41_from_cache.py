"""Restore a DVC directory output from the local cache by its hash (the `.dir` manifest in dvc.lock) into DST,
without touching the workspace: python docs/probes/2026-12-22_s41_from_cache.py HASH DST (session 41 restored
the robust-budget-2x candidate chain this way)."""
import json, os, shutil, sys
h, dst = sys.argv[1], sys.argv[2]
c = ".dvc/cache/files/md5"
for e in json.load(open(f"{c}/{h[:2]}/{h[2:]}.dir")):
    p = os.path.join(dst, e["relpath"]); os.makedirs(os.path.dirname(p), exist_ok=True)
    shutil.copyfile(f"{c}/{e['md5'][:2]}/{e['md5'][2:]}", p)
