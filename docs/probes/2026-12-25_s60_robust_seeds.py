"""Session 60 probe (issue 20, deliverable 4): does the robust chain's recipe hold on training seeds 0 and 2?

The release's chain (``models/chain``) is ``train_robust`` with ``seed: 1`` (params.yaml) on the nominal experts of
``models/experts`` (also seed 1). Its recipe has not been run on another seed since session 51's (an older one:
then seed 0 Table 2 hard 0.497, seed 1 0.753, seed 2 0.697). Here :func:`train_robust_chain` runs the same params'
robust legs (push-off, flight, landing, the raced hand-over leg) with training seed SEED from the same nominal
experts into OUT, exactly as the stage does (``resume``: a finished leg is kept). Then the expert bars
(``stages.eval_experts``: seeds 1000 / 2000 / 3000 x 100) and the chain with hard switching on fresh seeds x 100:
nominal, Table 2, 2x Table 2, five jumps, paired against the release's chain on the same starts.

Usage: python docs/probes/2026-12-25_s60_robust_seeds.py OUT SEED EVAL_SEED ...
(session 60: /tmp/s60/chain_seed0 0 3801 3802 3803, then /tmp/s60/chain_seed2 2 3801 3802 3803; then with
PARAMS=/tmp/s60/params_flight_last.yaml, params.yaml with train.select.phases [landing]: /tmp/s60/chain_seed0_last 0 ...)
"""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

from pipeline.config import EXPERTS_DIR, load_params
from pipeline.evaluation.compare import Entry, compare
from pipeline.evaluation.matrix import CONDITIONS
from pipeline.experts.train import train_robust_chain

import os  # noqa: E402

#: env PARAMS=FILE: another params file (session 60: the flight leg without its validation selection)
PARAMS = Path(os.environ.get("PARAMS", "params.yaml"))
params = load_params(PARAMS)


def main(out: Path, seed: int, seeds: list[int]) -> None:
    t0 = time.time()
    metas = train_robust_chain(params, Path(EXPERTS_DIR), out, seed=seed, resume=True)
    print(f"robust chain, training seed {seed}: {time.time() - t0:.0f} s", flush=True)
    for ph, m in metas.items():
        sel = m.get("selected") or {}
        print(
            f"  {ph}: {m['timesteps']:,} steps, kept {sel.get('timesteps')} ({sel.get('validation_success')})"
        )
        if "handover_race" in m:
            print(f"  hand-over race: {m['handover_race']}", flush=True)
    if not (out / "experts.json").exists():
        subprocess.run(
            [sys.executable, "-m", "stages.eval_experts", str(out), str(out / "experts.json"), str(PARAMS)],
            check=True,
        )
    entries = [Entry("release", Path("models/chain")), Entry(f"seed {seed}", out)]
    for cond in CONDITIONS:
        report(
            compare(entries, params, condition=cond, seeds=seeds, max_time=params.evaluate.max_time),
            f"hard, {cond}",
        )


def report(res: dict, title: str) -> None:
    """One line: each entry's success per seed (mean) and its paired difference from the first."""
    rows = [
        f"{e['label']} {' / '.join(f'{x:.2f}' for x in e['success_per_seed'])} ({e['success']:.3f})"
        + (f", {e['diff']:+.3f} +- {e['diff_se_paired']:.3f}" if e["label"] != res["baseline"] else "")
        for e in res["entries"]
    ]
    print(f"{title}: " + "; ".join(rows), flush=True)


if __name__ == "__main__":
    main(Path(sys.argv[1]), int(sys.argv[2]), [int(a) for a in sys.argv[3:]])
