"""DVC stage `train_robust`: the chain the corrector and the evaluation use -> models/chain/<phase>/.

With ``robust.scale_max`` > 0 the robust chain, a curriculum on the nominal one in models/experts
(``pipeline.experts.train.train_robust_chain``); with 0 the nominal experts, copied. Curves ->
reports/curves/chain_<phase>.csv.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

from pipeline.config import CHAIN_DIR, EXPERTS_DIR, PHASES, load_params
from pipeline.experts.train import train_robust_chain
from stages.train_expert import progress_printer

NOMINAL = Path(EXPERTS_DIR)
CHAIN = Path(CHAIN_DIR)


def main(params_path: str = "params.yaml") -> None:
    params = load_params(params_path)
    metas = train_robust_chain(
        params,
        NOMINAL,
        CHAIN,
        seed=params.seed,
        resume=True,
        progress=lambda phase: progress_printer(f"chain {phase}"),
    )
    curves = Path("reports/curves")
    curves.mkdir(parents=True, exist_ok=True)
    for phase in PHASES:
        shutil.copy(CHAIN / phase / "curve.csv", curves / f"chain_{phase}.csv")
    k = params.robust.scale_max if params.robust is not None else 0.0
    if k > 0:
        for phase, m in metas.items():
            print(f"chain {phase}: robust leg to {m['timesteps']:,} steps (Table 2 x U(0, {k:g}))")
        draws = metas["pushoff"].get("chain_draws")
        if draws is not None:  # robust.draws > 1
            for r in draws["draws"]:
                print(
                    f"chain draw seed {r['seed']}: five nominal cycles {r['nominal_cycles_success']:.2f}, "
                    f"Table 2 {r['table2_success']:.2f} (validation, hard switching)"
                )
            print(f"chain: draw seed {draws['winner']} kept (models/chain/draws/seed_*/ hold them all)")
    else:
        print(f"chain: the nominal experts of {NOMINAL} (robust.scale_max 0)")


if __name__ == "__main__":
    main(*sys.argv[1:])
