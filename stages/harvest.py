"""DVC stage `harvest`: transition windows of the pipeline's experts -> data/transitions/{t31,t12,t23}."""

from __future__ import annotations

import sys
from pathlib import Path

from pipeline.config import CHAIN_DIR, load_params
from pipeline.data.harvest import harvest


def main(
    controller: str = CHAIN_DIR, out: str = "data/transitions", params_path: str = "params.yaml"
) -> None:
    params = load_params(params_path)
    windows = params.profile_value(params.harvest.windows_smoke, params.harvest.windows_full)
    rep = harvest(Path(controller), Path(out), params, seed=params.seed, windows=windows, replace=True)
    for t in rep["windows"]:
        w, f, r = rep["windows"][t], rep["frames"][t], rep["replaced_windows"][t]
        print(f"{t}: {w} windows, {f} frames, {r} replaced")
    print(f"collect {rep['collect_s']:.1f} s, LeRobot write {rep['write_s']:.1f} s")


if __name__ == "__main__":
    main(*sys.argv[1:])
