"""Session 53's rule (docs/experiments.md, written before its figures): the released rl corrector,
trained in all three windows, deployed with t23 masked (acting in ``start`` and ``t12`` only).

Usage: python docs/probes/2026-12-24_s53_deploy_windows.py OUT_DIR

Fresh seeds 1101-1103 and 1201-1203 x 100 (no earlier session drew them). The masked corrector is a
copy of models/release/corrector/rl whose meta.json lists the windows it acts in (the network is the
same file). The candidate is ``[start, t12]``, fixed before the data; ``[start]`` is measured beside it
and reported, not chosen on. The candidate is adopted only if all three hold (session 52's criteria):

1. its five jumps are not below hard switching's by more than one paired standard error;
2. its Table 2 is not below the released rl's (all windows) by more than one paired standard error;
3. its nominal one-cycle success is >= 0.97.

Writes OUT_DIR/outcomes.npz ((6, 100) bool per entry / condition) and prints the criteria.
"""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

import numpy as np

from pipeline.config import load_params
from pipeline.evaluation.compare import Entry, outcomes

SEEDS = (1101, 1102, 1103, 1201, 1202, 1203)
CONDITIONS = ("nominal_5_cycles", "disturbed", "nominal", "disturbed_2x")
RELEASE = Path("models/release")


def masked_copy(out: Path, windows: list[str]) -> Path:
    d = out / ("rl_" + "_".join(windows))
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(RELEASE / "corrector" / "rl", d)
    meta = json.loads((d / "meta.json").read_text())
    meta["windows"] = windows
    (d / "meta.json").write_text(json.dumps(meta, indent=2))
    return d


def paired(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    d = a.astype(int).ravel() - b.astype(int).ravel()
    return float(d.mean()), float(d.std(ddof=1) / np.sqrt(d.size))


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    params = load_params(Path("params.yaml"))
    entries = [
        Entry("hard", RELEASE, "hard"),
        Entry("rl_all", RELEASE, "rl", RELEASE / "corrector" / "rl"),
        Entry("rl_start_t12", RELEASE, "rl", masked_copy(out, ["start", "t12"])),
        Entry("rl_start", RELEASE, "rl", masked_copy(out, ["start"])),
    ]
    res: dict[str, np.ndarray] = {}
    for cond in CONDITIONS:
        for e in entries:
            w = np.stack([outcomes(e, params, condition=cond, seed=s, episodes=100) for s in SEEDS])
            res[f"{e.label}/{cond}"] = w
            per_seed = " / ".join(f"{x:.2f}" for x in w.mean(1))
            print(f"{e.label:13s} {cond:17s} {per_seed} ({w.mean():.3f})", flush=True)
        np.savez(out / "outcomes.npz", **res)
    for cand in ("rl_start_t12", "rl_start"):
        tag = "candidate" if cand == "rl_start_t12" else "reported only"
        g1, s1 = paired(res[f"{cand}/nominal_5_cycles"], res["hard/nominal_5_cycles"])
        g2, s2 = paired(res[f"{cand}/disturbed"], res["rl_all/disturbed"])
        g3, s3 = paired(res[f"{cand}/nominal_5_cycles"], res["rl_all/nominal_5_cycles"])
        nom = res[f"{cand}/nominal"].mean()
        print(f"{cand} ({tag}):")
        print(f"  1. five jumps vs hard {g1:+.3f} ± {s1:.3f}: {'pass' if g1 >= -s1 else 'FAIL'}")
        print(f"  2. Table 2 vs rl_all {g2:+.3f} ± {s2:.3f}: {'pass' if g2 >= -s2 else 'FAIL'}")
        print(f"  3. nominal {nom:.3f}: {'pass' if nom >= 0.97 else 'FAIL'}")
        print(f"  (five jumps vs rl_all {g3:+.3f} ± {s3:.3f})")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
