"""Session 56 probe: r_v scoring the CoM beside the base (``phases.pushoff.velocity_com``) in the robust
chain's push-off legs only, the nominal experts the release's.

``train_robust_chain`` from ``models/release/nominal`` (the release's nominal push-off, flight and
landing: what ``dvc repro`` restores and goes on from) into OUT with params.yaml and
``phases.pushoff.velocity_com`` K (the robust push-off leg, then the flight and landing legs on its
takeoffs, then the hand-over leg's race). Session 55 put K in every push-off leg, the nominal ones too
(a full ``dvc repro``): the drift halved and the later jumps were lost. With K 0 this is the release's
recipe (this machine rewrites the release's race to the same figures, session 56). Resumable.

    python docs/probes/2026-12-24_s56_robust_vcom.py OUT [K]
"""

from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path

from pipeline.config import load_params
from pipeline.experts.train import train_robust_chain

out = Path(sys.argv[1])
k = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
p = load_params(Path("params.yaml"))
p = p._with_phase("pushoff", dataclasses.replace(p.phase("pushoff"), velocity_com=k))
metas = train_robust_chain(p, Path("models/release/nominal"), out, seed=p.seed, resume=True)
print(json.dumps(metas["pushoff"].get("handover_race"), indent=1))
for ph, m in metas.items():
    print(ph, m["timesteps"], m.get("selected", {}).get("validation_success"))
