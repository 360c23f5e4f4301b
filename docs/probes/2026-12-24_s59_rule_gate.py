"""Session 59's rule (docs/experiments.md, written and committed before its dvc repro): session 58's candidate
(``corrector.search.score: success_zero``, ``corrector.teacher.ramp_steps.t12: 0``, 4000 searched starts) with
the PPO corrector gated on its BC start (``corrector.rl.select.min_gain_se: 2.0``: a PPO checkpoint is kept only
where it completes more validation chains than the BC start by more than two paired standard errors). Session
58's PPO from that BC fell on its validation (0.813 -> 0.757), and so did three session-59 probes of it
(touchdown bonus 0, exploration log_std -3, critic warm-up + lr ramp); the BC corrector itself was at or above
hard switching on three seed sets. The released chain unchanged: ``dvc repro`` reruns ``train_corrector_rl``
onwards (search, harvest and bc are session 58's outputs under the same params; the code change is neutral
for them).

Usage: python docs/probes/2026-12-24_s59_rule_gate.py OUT_DIR [CANDIDATE_CHAIN CANDIDATE_RL]
(default: models/chain models/corrector/rl, the workspace after that dvc repro)

Session 56's t12 rule, run as written (the same three criteria against the release's rl, the same entries)
with fresh seeds 3201-3203 and 3301-3303 x 100 (no earlier session drew them). After it, for the record and
not a criterion: the candidate rl against the release's hard switching, per condition.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np

_here = Path(__file__).with_name("2026-12-24_s56_rule_t12.py")
_spec = importlib.util.spec_from_file_location("rule_t12", _here)
rule = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(rule)
rule.SEEDS = (3201, 3202, 3203, 3301, 3302, 3303)

if __name__ == "__main__":
    a = sys.argv[1:]
    out = Path(a[0])
    rule.main(
        out,
        Path(a[1]) if len(a) > 1 else Path("models/chain"),
        Path(a[2]) if len(a) > 2 else Path("models/corrector/rl"),
    )
    res = np.load(out / "outcomes.npz")
    for cond in rule.CONDITIONS:
        g, s = rule.paired(res[f"cand_rl/{cond}"], res[f"release_hard/{cond}"])
        print(f"  (rl {cond}: cand vs release hard {g:+.3f} ± {s:.3f})")
