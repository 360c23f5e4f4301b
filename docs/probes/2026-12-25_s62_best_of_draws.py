"""Session 62 probe (issue 20, deliverable 4): what ``robust.draws: 3`` gives on several training seeds.

``robust.draws: N`` trains N whole robust chains, training seeds ``seed``, ``seed + draw_stride``, ...,
and keeps the one whose hand-over race winner scored best on the race's validation chains (seed 6000:
five nominal cycles + one Table 2 cycle, hard switching; ``pipeline.experts.train._train_draws``). A
draw of training seed ``s`` is exactly ``train_robust_chain(seed=s)`` with ``draws: 1``, which
``docs/probes/2026-12-25_s60_robust_seeds.py`` trains. This script takes the trained draws, reads each
one's race figures from its push-off meta (what the stage ranks them by), runs all of them with hard
switching on the same fresh starts (Table 2, five nominal jumps; ``pipeline.evaluation.compare``), and
prints, for each training seed ``t`` whose draws ``t, t + STRIDE, ..`` (``robust.draw_stride``) are all
there, the draw ``draws: N`` keeps and its fresh figures, beside those of a single draw. Stride 1: the
draw sets of training seeds 0, 1, 2 overlap; stride N: they are disjoint.

Usage: python docs/probes/2026-12-25_s62_best_of_draws.py N STRIDES EVAL_SEEDS SEED=FOLDER ...
e.g. ``3 1,3 3801,3802,3803 1=models/chain 0=/tmp/s60/chain_seed0_last ...``
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.evaluation.compare import Entry, compare

params = load_params(Path("params.yaml"))


def race_figures(folder: Path) -> dict[str, float]:
    """The hand-over race winner's validation figures (seed 6000): what ``_train_draws`` ranks draws by."""
    race = json.loads((folder / "pushoff" / "meta.json").read_text())["handover_race"]
    win = next(r for r in race["runs"] if r["seed"] == race["winner"])
    return {k: win[k] for k in ("nominal_cycles_success", "table2_success", "score")}


def main(n: int, strides: list[int], seeds: list[int], draws: dict[int, Path]) -> None:
    order = sorted(draws)
    race = {s: race_figures(draws[s]) for s in order}
    entries = [Entry(f"draw {s}", draws[s]) for s in order]
    fresh: dict[str, dict[int, float]] = {}
    for cond in ("disturbed", "nominal_5_cycles"):
        res = compare(entries, params, condition=cond, seeds=seeds, max_time=params.evaluate.max_time)
        fresh[cond] = {s: e["success"] for s, e in zip(order, res["entries"], strict=True)}
        per = {s: e["success_per_seed"] for s, e in zip(order, res["entries"], strict=True)}
        print(f"\nhard, {cond}, seeds {seeds} x {params.evaluate.episodes}:")
        for s in order:
            print(f"  draw {s}: {' / '.join(f'{x:.2f}' for x in per[s])} ({fresh[cond][s]:.3f})", flush=True)
    print("\n| draw | race: five cycles / Table 2 (score) | fresh: Table 2 | fresh: five jumps |")
    print("| --- | --- | --- | --- |")
    for s in order:
        r = race[s]
        print(
            f"| {s} | {r['nominal_cycles_success']:.2f} / {r['table2_success']:.2f} ({r['score']:.2f}) "
            f"| {fresh['disturbed'][s]:.3f} | {fresh['nominal_5_cycles'][s]:.3f} |"
        )
    t2 = np.array([fresh["disturbed"][s] for s in order])
    f5 = np.array([fresh["nominal_5_cycles"][s] for s in order])
    print(
        f"\none draw ({len(order)}): Table 2 mean {t2.mean():.3f} (min {t2.min():.3f}, max {t2.max():.3f}); "
        f"five jumps mean {f5.mean():.3f} (min {f5.min():.3f}, max {f5.max():.3f})"
    )
    for stride in strides:
        print(f"\n`draws: {n}`, `draw_stride: {stride}`:\n")
        print("| training seed | draws | kept (race score) | fresh: Table 2 | fresh: five jumps |")
        print("| --- | --- | --- | --- | --- |")
        for t in order:
            group = [t + k * stride for k in range(n)]
            if not all(g in draws for g in group):
                continue
            win = max(group, key=lambda g: (race[g]["score"], -group.index(g)))
            print(
                f"| {t} | {', '.join(map(str, group))} | {win} ({race[win]['score']:.2f}) "
                f"| {fresh['disturbed'][win]:.3f} | {fresh['nominal_5_cycles'][win]:.3f} |",
                flush=True,
            )


if __name__ == "__main__":
    specs = dict(a.split("=", 1) for a in sys.argv[4:])
    main(
        int(sys.argv[1]),
        [int(x) for x in sys.argv[2].split(",")],
        [int(x) for x in sys.argv[3].split(",")],
        {int(k): Path(v) for k, v in specs.items()},
    )
