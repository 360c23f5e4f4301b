"""Session 60 probe: is the robust chain's landing under-trained?

The release's landing leg (``models/chain/landing``, 4M robust steps on the flight's touchdowns, 12M -> 16M) kept
its last validation point: 0.57 at its start, 0.70-0.75 over its last 1M steps, still rising. Every Table 2 fall is
in the landing. Here PPO goes on from that expert for STEPS more with the same leg params
(``params.robust_leg("landing")``), the same start bank and validation bank (its ``start_bank.npz``), a fresh env seed
(SEED; no leg of dvc repro draws it) and the same selection (``train.select``). The chain with that landing (the
release's push-off and flight) is then judged against the release's chain, hard switching and the pipeline's rl (=
bc) corrector, on fresh seeds x 100: Table 2, nominal, five jumps, paired.

Usage: python docs/probes/2026-12-25_s60_landing_longer.py OUT STEPS SEED EVAL_SEED ...
(session 60: /tmp/s60/landing8 4000000 60 3701 3702 3703)
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from pipeline.config import load_params
from pipeline.envs.bank import load_bank
from pipeline.evaluation.compare import Entry, compare
from pipeline.experts.train import _train_leg, copy_expert

sys.path.insert(0, str(Path(__file__).parent))
robust_seeds = __import__("2026-12-25_s60_robust_seeds")
report = robust_seeds.report

params = load_params(Path("params.yaml"))
CHAIN = Path("models/chain")
CONDITIONS = ("disturbed", "nominal", "nominal_5_cycles")  # Table 2, nominal, five jumps


def train(out: Path, steps: int, seed: int) -> None:
    dst = out / "landing"
    if (dst / "model.zip").exists() and not (dst / "checkpoint").exists():
        return
    for ph in ("pushoff", "flight"):
        if not (out / ph / "model.zip").exists():
            copy_expert(CHAIN / ph, out / ph)
    src = CHAIN / "landing"
    bank = load_bank(src)
    dst.mkdir(parents=True, exist_ok=True)
    bank.save(dst)
    done = int(json.loads((src / "meta.json").read_text())["timesteps"])
    t0 = time.time()
    m = _train_leg(
        "landing",
        params.robust_leg("landing"),
        dst,
        done + steps,
        seed,
        True,
        None,
        None,
        bank.states,
        src,
        robust_leg=True,
        val_bank=bank.chain_states if bank.chain_states is not None else bank.states,
        extra_meta={"robust_from": str(src)},
    )
    sel = m.get("selected") or {}
    print(
        f"landing +{steps:,}: {time.time() - t0:.0f} s; kept step {sel.get('timesteps')}, validation "
        f"{sel.get('validation_success')}; history {[v for _, v in sel.get('validation', [])][-12:]}",
        flush=True,
    )


def judge(out: Path, seeds: list[int]) -> None:
    rl = Path("models/corrector/rl")
    for v, corr in (("hard", None), ("rl", rl)):
        entries = [Entry(f"release {v}", CHAIN, v, corr), Entry(f"longer {v}", out, v, corr)]
        for cond in CONDITIONS:
            res = compare(entries, params, condition=cond, seeds=seeds, max_time=params.evaluate.max_time)
            report(res, cond)


if __name__ == "__main__":
    out, steps, seed = Path(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
    train(out, steps, seed)
    judge(out, [int(a) for a in sys.argv[4:]])
