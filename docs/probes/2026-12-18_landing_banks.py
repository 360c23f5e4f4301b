"""Issue 20, session 29: the landing's start banks of two repros side by side, restored from the
DVC cache by their dvc.lock hashes (session 28's, d8ffc00; session 29's, heading frame). Figures:
horizontal speed, vertical speed, |roll|, |pitch|, joint angles at the 2 -> 3 hand-over.
Run from the repo root: .venv/bin/python docs/probes/2026-12-18_landing_banks.py"""

import json

import numpy as np

from pipeline.robot import state as S

CACHE = ".dvc/cache/files/md5"
BANKS = {
    "session 28": "e2d8608d377ef1d83ee5e97f59068546.dir",
    "session 29": "72e9e0971325f1618e7f1b041e79420c.dir",
}


def cached(md5dir: str, rel: str) -> str:
    for e in json.load(open(f"{CACHE}/{md5dir[:2]}/{md5dir[2:]}")):
        if e["relpath"] == rel:
            return f"{CACHE}/{e['md5'][:2]}/{e['md5'][2:]}"
    raise FileNotFoundError(rel)


for name, h in BANKS.items():
    z = np.load(cached(h, "start_bank.npz"))
    for k in ("states", "chain_states"):
        x = z[k]
        v = np.hypot(x[:, 1], x[:, 2])
        rp = np.abs(x[:, S.RPY]).mean(0)[:2]
        print(
            f"{name} {k}: n {len(x)}, |v_xy| mean {v.mean():.3f} p90 {np.percentile(v, 90):.3f} m/s, "
            f"vz {x[:, 3].mean():.2f} m/s, |roll| |pitch| {rp.round(3)} rad, q {x[:, 10:16].mean(0).round(3)}"
        )
