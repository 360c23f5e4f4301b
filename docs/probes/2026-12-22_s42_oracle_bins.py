"""Session 42: the oracle probe's per-env outcomes (``--save`` npz files) by the first touchdown's
capture-point error |CoM + v sqrt(z/g) - foot|_xy and CoM - foot offset.

Usage: python docs/probes/2026-12-22_s42_oracle_bins.py PREFIX SEED [SEED ...]
"""
import sys

import numpy as np

prefix, seeds = sys.argv[1], sys.argv[2:]
d = [np.load(f"{prefix}_{s}.npz") for s in seeds]
base = np.concatenate([x["base"] for x in d])
best = np.concatenate([x["best"] for x in d]) | base
cp = np.linalg.norm(np.concatenate([x["cp"] for x in d]), axis=1)
off = np.linalg.norm(np.concatenate([x["offset"] for x in d]), axis=1)
vel = np.linalg.norm(np.concatenate([x["vel"] for x in d]), axis=1)
print(f"{len(base)} episodes: chain {base.mean():.3f}, chain or search {best.mean():.3f}; "
      f"no touchdown {np.isnan(cp).sum()}")
for name, x, edges in (("capture-point error", cp, (0, 0.05, 0.1, 0.15, 0.2, 0.3, 9)),
                       ("CoM-foot offset", off, (0, 0.04, 0.08, 0.12, 0.16, 0.24, 9)),
                       ("touchdown |v_xy|", vel, (0, 0.1, 0.2, 0.4, 0.6, 9))):
    print(f"{name} (m or m/s): bin: n, chain, chain or search")
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (x >= lo) & (x < hi)
        if m.any():
            print(f"  [{lo:.2f}, {hi:.2f}): {m.sum():3d}  {base[m].mean():.2f}  {best[m].mean():.2f}")
