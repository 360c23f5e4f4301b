"""Session 58's rule (docs/experiments.md, written and committed before its dvc repro): search labels that keep
the zero correction wherever it completes the cycle (``corrector.search.score: success_zero``), with the
teacher without its takeoff ramp (``corrector.teacher.ramp_steps.t12: 0``) and 4000 searched starts
(``corrector.search.starts_full``); the released chain unchanged, so ``dvc repro`` starts at ``harvest`` /
``search_teacher``: bc and rl retrain on the new labels.

Usage: python docs/probes/2026-12-24_s58_rule_zero.py OUT_DIR [CANDIDATE_CHAIN CANDIDATE_RL]
(default: models/chain models/corrector/rl, the workspace after that dvc repro)

Session 56's t12 rule, run as written (the same three criteria against the release's rl, the same entries)
with fresh seeds 3001-3003 and 3101-3103 x 100 (no earlier session drew them). After it, for the record and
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
rule.SEEDS = (3001, 3002, 3003, 3101, 3102, 3103)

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
