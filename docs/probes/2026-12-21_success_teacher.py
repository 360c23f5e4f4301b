"""Probe (session 38): a search teacher that scores its candidates by the cycle's success.

The search teacher (pipeline/corrector/search.py) labelled each start with the candidate of the
smallest CoM-foot offset at the first touchdown (``corrector.search.score: offset``); as an oracle it
completes Table 2 0.713 on the matrix (hard switching 0.507). The offset is a proxy of the landing.
With ``score: success`` the zero candidate and each start's ``top_k`` candidates of the smallest
offset also run the whole cycle, and the label is the completed one of the smallest offset (else the
smallest offset). Judged as the oracle teacher (search on the evaluated starts, ramps after the real
switches) on probe seeds 201 / 202 / 203 x 100, Table 2 and nominal (one cycle), per setting.
The first version (session 38) ran every candidate's cycle (top_k 25, in effect): Table 2 0.82 /
0.79 / 0.84 (0.817), at ~7x the offset search's time.

Usage (repo root): python docs/probes/2026-12-21_success_teacher.py SETTING...  (offset, or top_k)
"""
import sys
import time
from pathlib import Path

import numpy as np
import yaml

from pipeline.config.load import parse_params
from pipeline.evaluation.matrix import evaluate
from pipeline.task.disturbance import Disturbance

for setting in sys.argv[1:]:
    raw = yaml.safe_load(Path("params.yaml").read_text())
    sc = raw["corrector"]["search"]
    if setting == "offset":
        sc["score"] = "offset"
    else:
        sc["score"], sc["top_k"] = "success", int(setting)
    params = parse_params(raw)
    for name, kw in (("Table 2", {"disturbance": Disturbance.table2()}), ("nominal", {})):
        t0 = time.time()
        r = [evaluate(Path("models/chain"), params, variant="teacher", episodes=100, seed=s, max_time=6.0, **kw)
             ["success_rate"] for s in (201, 202, 203)]
        print(f"teacher {setting}: {name} per seed {r} mean {np.mean(r):.3f} ({time.time() - t0:.0f} s)", flush=True)
