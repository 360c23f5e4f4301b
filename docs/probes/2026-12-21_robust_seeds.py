"""Issue 20, deliverable 4 (session 37): the robust leg (`train_robust`) on training seeds 1 and 2.

Each goes on from the same nominal chain (models/experts, `dvc repro`'s, training seed 0) with the
params of params.yaml and `seed` = 1 or 2 (the robust legs' PPO seeds: seed + 4 / 5 / 6; the
seed-0 leg is models/chain), then the experts' bars (eval_experts: seeds 1000 / 2000 / 3000) and
the chain with hard switching on probe seeds 201 / 202 / 203 (Table 2, nominal, five jumps).

usage: python docs/probes/2026-12-21_robust_seeds.py OUT [SEED ...]   (0: models/chain, evaluation only)
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

from pipeline.config import EXPERTS_DIR, load_params
from pipeline.experts.train import train_robust_chain

out = Path(sys.argv[1])
seeds = [int(s) for s in sys.argv[2:]] or [1, 2]
params = load_params("params.yaml")
for s in seeds:
    d = out / f"robust_s{s}" if s else Path("models/chain")  # seed 0: dvc repro's own leg
    if s:
        t0 = time.time()
        train_robust_chain(params, Path(EXPERTS_DIR), d, seed=s, resume=True)
        print(f"seed {s}: robust leg {time.time() - t0:.0f} s", flush=True)
        subprocess.run([sys.executable, "-m", "stages.eval_experts", str(d), str(out / f"experts_s{s}.json")],
                       check=True)
    for ev in (201, 202, 203):
        for name, extra in (("t2", ["--disturb", "table2"]), ("nom", []), ("5c", ["--cycles", "5"])):
            subprocess.run(
                ["jump", "evaluate", "--controller", str(d), "--variant", "hard", "--episodes", "100",
                 "--seed", str(ev), "--out", str(out / f"ev_s{s}_{name}_{ev}.json"), *extra],
                check=True, stdout=subprocess.DEVNULL,
            )
    for name in ("t2", "nom", "5c"):
        r = [json.loads((out / f"ev_s{s}_{name}_{ev}.json").read_text()) for ev in (201, 202, 203)]
        print(f"seed {s} hard {name}:", [x["success_rate"] for x in r],
              "apex", [round(x.get("apex_m_mean", 0), 3) for x in r], flush=True)
