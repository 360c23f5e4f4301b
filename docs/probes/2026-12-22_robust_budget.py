"""Probe (session 40, issue 20): the robust leg (`train_robust`) as `dvc repro` would run it with a
larger budget, going on from the nominal chain (models/release/nominal = `dvc repro`'s models/experts,
training seed 0), every other param as params.yaml; then hard switching and the released rl
corrector (not retrained) on probe seeds 201 / 202 / 203 x 100 (Table 2, nominal, five jumps).

usage: python docs/probes/2026-12-22_robust_budget.py OUT FLIGHT_STEPS LANDING_STEPS [PUSHOFF_STEPS]
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import yaml

from pipeline.config import load_params
from pipeline.experts.train import train_robust_chain

out = Path(sys.argv[1])
budget = {"flight": int(sys.argv[2]), "landing": int(sys.argv[3]),
          "pushoff": int(sys.argv[4]) if len(sys.argv) > 4 else 1_500_000}
raw = yaml.safe_load(Path("params.yaml").read_text())
raw["robust"]["timesteps_full"] = budget
out.mkdir(parents=True, exist_ok=True)
pf = out / "params.yaml"
pf.write_text(yaml.safe_dump(raw, sort_keys=False))
params = load_params(pf)
t0 = time.time()
metas = train_robust_chain(params, Path("models/release/nominal"), out, seed=0, resume=True)
print(f"robust leg {time.time() - t0:.0f} s", {p: m.get("selected", {}).get("timesteps") for p, m in metas.items()},
      flush=True)
subprocess.run([sys.executable, "-m", "stages.eval_experts", str(out), str(out / "experts.json"), str(pf)], check=True)
rl = ["--corrector", "models/release/corrector/rl"]
cells = {"hard_t2": ["hard", "--disturb", "table2"], "hard_nom": ["hard"], "hard_5c": ["hard", "--cycles", "5"],
         "rl_t2": ["rl", *rl, "--disturb", "table2"], "rl_nom": ["rl", *rl], "rl_5c": ["rl", *rl, "--cycles", "5"]}
for name, (variant, *extra) in cells.items():
    for ev in (201, 202, 203):
        subprocess.run(
            ["jump", "evaluate", "--controller", str(out), "--variant", variant, "--episodes", "100",
             "--seed", str(ev), "--out", str(out / f"ev_{name}_{ev}.json"), *extra],
            check=True, stdout=subprocess.DEVNULL,
        )
    r = [json.loads((out / f"ev_{name}_{ev}.json").read_text()) for ev in (201, 202, 203)]
    print(name, [x["success_rate"] for x in r], "mean", round(sum(x["success_rate"] for x in r) / 3, 3),
          "apex", [round(x.get("apex_m_mean", 0), 3) for x in r], flush=True)
