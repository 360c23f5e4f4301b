"""DVC stage `search_teacher`: search-labelled cycle starts of the pipeline's experts -> data/search/start."""

from __future__ import annotations

import sys
from pathlib import Path

from pipeline.config import CHAIN_DIR, load_params
from pipeline.corrector.search import search_labels, write_search_dataset
from pipeline.experts.policy import load_experts


def main(params_path: str = "params.yaml") -> None:
    params = load_params(params_path)
    sc = params.corrector.search
    n = params.profile_value(sc.starts_smoke, sc.starts_full)
    eps, rep = search_labels(
        load_experts(Path(CHAIN_DIR)),
        params,
        starts=n,
        seed=sc.seed,
        num_envs=min(100, n),
        progress=lambda b, t: print(f"search batch {b}/{t}", flush=True),
    )
    write_search_dataset(Path("data/search"), eps, rep)
    print({k: v for k, v in rep.items() if k != "grid"})


if __name__ == "__main__":
    main(*sys.argv[1:])
