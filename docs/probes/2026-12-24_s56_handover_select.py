"""Session 56 probe: the hand-over leg's runs judged on the chain while they train
(``robust.handover_race.every``), from the release's robust chain.

Copies models/release's flight, landing and push-off robust leg (``pushoff/robust``) into OUT, then
trains the hand-over leg's race (params.yaml's, ``seed``'s env seeds 8 / 1008 / 2008) with ``every``
updates between judgements; prints each run's history (timesteps, score = five nominal cycles +
one Table 2 cycle on seed 6000 x 100), its pick, and the race. Resumable (re-run to go on).

    python docs/probes/2026-12-24_s56_handover_select.py OUT [EVERY]
"""

from __future__ import annotations

import dataclasses
import json
import shutil
import sys
from pathlib import Path

from pipeline.config import load_params
from pipeline.experts.train import HANDOVER_BASE, _train_handover_leg, handover_seeds

out = Path(sys.argv[1])
every = int(sys.argv[2]) if len(sys.argv) > 2 else 10
rel = Path("models/release")
for src, dst in ((rel / "flight", out / "flight"), (rel / "landing", out / "landing"),
                 (rel / "pushoff" / HANDOVER_BASE, out / "pushoff" / HANDOVER_BASE)):  # fmt: skip
    if not dst.exists():
        shutil.copytree(src, dst)
p = load_params(Path("params.yaml"))
race = dataclasses.replace(p.robust.handover_race, every=every)
p = dataclasses.replace(p, robust=dataclasses.replace(p.robust, handover_race=race))
meta = _train_handover_leg(p, out, p.handover_budget(), p.seed, True, None, None)
for s in handover_seeds(p, p.seed):
    m = json.loads((out / "pushoff" / "handover" / f"seed_{s}" / "meta.json").read_text())
    sel = m["selected"]
    print(f"seed {s}: kept {sel['timesteps']} score {sel['validation_success']:.2f}; history",
          " ".join(f"{t // 1000}k:{v:.2f}" for t, v in sel["validation"]))  # fmt: skip
print(json.dumps(meta["handover_race"]["runs"]), "winner", meta["handover_race"]["winner"])
