"""Put a DVC directory output that is already in the workspace into the local DVC cache, as
`dvc commit` would (the content-addressed files under .dvc/cache/files/md5/ plus the `.dir`
manifest), and print its directory hash to compare with dvc.lock's `md5: <hash>.dir`.

Usage (repo root, DVC 3): python docs/pending/cache_dir.py models/experts/flight

Used on 2026-12-21 to give `dvc repro` the nominal flight and push-off restored from
models/release/nominal (their hashes equal the lock's), so it did not retrain them."""

import hashlib, json, os, shutil, sys
root = sys.argv[1]
cache = ".dvc/cache/files/md5"
entries = []
for dp, _, fs in os.walk(root):
    for f in fs:
        p = os.path.join(dp, f)
        rel = os.path.relpath(p, root)
        md5 = hashlib.md5(open(p, "rb").read()).hexdigest()
        entries.append({"md5": md5, "relpath": rel})
        dst = os.path.join(cache, md5[:2], md5[2:])
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        if not os.path.exists(dst):
            shutil.copy2(p, dst); os.chmod(dst, 0o444)
entries.sort(key=lambda e: e["relpath"])
body = json.dumps(entries, sort_keys=True)
h = hashlib.md5(body.encode()).hexdigest()
dst = os.path.join(cache, h[:2], h[2:] + ".dir")
os.makedirs(os.path.dirname(dst), exist_ok=True)
open(dst, "w").write(body)
print(root, h)
