"""Session 62 probe (issue 20): can the hand-over leg take a weak draw's later jumps back?

Of seven draws of the robust chain (training seeds 0-6, params.yaml as it is), five lose the later
jumps (five jumps 0.20-0.83 against 0.96-0.99), and in the weakest draws all three runs of the hand-over
race do (seed 6000, five nominal cycles: draw 5 0.07 / 0.11 / 0.42, draw 6 0.08 / 0.21 / 0.20). This
probe retrains that leg on one draw's own push-off robust leg, flight and landing, with one setting
changed and one env seed (the race's first, ``seed + 7``), and judges it as the race does (seed 6000)
and on fresh starts (hard switching, five nominal jumps and Table 2).

Usage: python docs/probes/2026-12-25_s62_handover_leg.py DRAW SEED OUT SETTING=VALUE ... EVAL_SEED ...
settings: ``timesteps`` (the leg's budget, default robust.handover_timesteps_full), ``chain_fraction``
(repeat.chain_fraction), ``bank_cycles`` (repeat.bank_cycles). e.g.
``/tmp/s62/chain_seed6 6 /tmp/s62/ho6_4m5 timesteps=4500000 3901 3902 3903``
"""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

from pipeline.config import load_params
from pipeline.evaluation.compare import Entry, compare
from pipeline.experts.train import HANDOVER_BASE, _train_handover_leg


def main(draw: Path, seed: int, out: Path, settings: dict[str, str], seeds: list[int]) -> None:
    params = load_params(Path("params.yaml"))
    rob, rep = params.robust, params.repeat
    race = dataclasses.replace(rob.handover_race, seeds=1)
    rep = dataclasses.replace(
        rep,
        chain_fraction=float(settings.get("chain_fraction", rep.chain_fraction)),
        bank_cycles=int(settings.get("bank_cycles", rep.bank_cycles)),
    )
    timesteps = int(settings.get("timesteps", params.handover_budget()))
    params = dataclasses.replace(params, robust=dataclasses.replace(rob, handover_race=race), repeat=rep)
    (out / "pushoff").mkdir(parents=True, exist_ok=True)
    for src, dst in (
        (draw / "pushoff" / HANDOVER_BASE, out / "pushoff" / HANDOVER_BASE),
        (draw / "flight", out / "flight"),
        (draw / "landing", out / "landing"),
    ):
        if not dst.exists():
            dst.symlink_to(src.resolve())
    t0 = time.time()
    meta = _train_handover_leg(params, out, timesteps, seed, True, None, None)
    print(
        f"hand-over leg {settings}: {time.time() - t0:.0f} s; race {meta['handover_race']['runs']}",
        flush=True,
    )
    entries = [Entry("draw", draw), Entry(f"{settings}", out)]
    for cond in ("nominal_5_cycles", "disturbed"):
        res = compare(entries, params, condition=cond, seeds=seeds, max_time=params.evaluate.max_time)
        rows = [
            f"{e['label']} {' / '.join(f'{x:.2f}' for x in e['success_per_seed'])} ({e['success']:.3f})"
            + (f", {e['diff']:+.3f} +- {e['diff_se_paired']:.3f}" if e["label"] != res["baseline"] else "")
            for e in res["entries"]
        ]
        print(f"hard, {cond}: " + "; ".join(rows), flush=True)


if __name__ == "__main__":
    args = sys.argv[1:]
    kv = dict(a.split("=", 1) for a in args[3:] if "=" in a)
    main(Path(args[0]), int(args[1]), Path(args[2]), kv, [int(a) for a in args[3:] if "=" not in a])
