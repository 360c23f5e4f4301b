"""Session 57's rule (docs/experiments.md, written and committed before its dvc repro): the teacher
without the takeoff ramp (``corrector.teacher.ramp_steps.t12: 0``) and four times the search-labelled starts
(``corrector.search.starts_full: 4000``); the released chain unchanged, so ``dvc repro`` starts at
``harvest`` / ``search_teacher``: bc and rl retrain on the new labels.

Usage: python docs/probes/2026-12-24_s57_rule_starts.py OUT_DIR [CANDIDATE_CHAIN CANDIDATE_RL]
(default: models/chain models/corrector/rl, the workspace after that dvc repro)

Fresh seeds 2701-2703 and 2801-2803 x 100 (no earlier session drew them); each controller as deployed
(the params' evaluate.corrector_windows). The candidate rl is released only if all three hold:

1. Table 2, rl: the candidate not below the release by more than two paired standard errors;
2. five jumps: its rl >= 0.90 and not below the release's rl by more than two paired standard errors;
3. nominal one cycle: its rl >= 0.97.

Hard switching is the same chain in both (a check that the chain is the release's: equal outcomes).
Writes OUT_DIR/outcomes.npz ((6, 100) bool per entry / condition) and OUT_DIR/drift.json."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

# session 56's t12 rule, run as written with this rule's seeds (the criteria and entries are the same)
_here = Path(__file__).with_name("2026-12-24_s56_rule_t12.py")
_spec = importlib.util.spec_from_file_location("rule_t12", _here)
rule = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(rule)
rule.SEEDS = (2701, 2702, 2703, 2801, 2802, 2803)

if __name__ == "__main__":
    a = sys.argv[1:]
    rule.main(
        Path(a[0]),
        Path(a[1]) if len(a) > 1 else Path("models/chain"),
        Path(a[2]) if len(a) > 2 else Path("models/corrector/rl"),
    )
