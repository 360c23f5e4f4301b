"""DVC stage `train_corrector_bc`: behaviour cloning on data/transitions -> models/corrector/bc/."""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

from pipeline.config import CHAIN_DIR, load_params
from pipeline.corrector.bc import dataset_roots, train_bc
from pipeline.experts.policy import load_experts


def main(params_path: str = "params.yaml") -> None:
    params = load_params(params_path)
    bc = params.corrector.bc
    out = Path("models/corrector/bc")
    meta = train_bc(
        dataset_roots(Path("data/transitions"), Path("data/search")),
        load_experts(Path(CHAIN_DIR)),
        params,
        out,
        epochs=params.profile_value(bc.epochs_smoke, bc.epochs_full),
        seed=params.seed,
    )
    Path("reports/curves").mkdir(parents=True, exist_ok=True)
    shutil.copy(out / "curve.csv", "reports/curves/corrector_bc.csv")
    keys = ("val_loss", "val_loss_per_transition", "val_loss_zero_per_transition", "train_loss", "epochs")
    Path("reports/corrector_bc.json").write_text(json.dumps({k: meta[k] for k in keys}, indent=2) + "\n")
    print(f"bc: validation loss {meta['val_loss']:.5f} {meta['val_loss_per_transition']}")


if __name__ == "__main__":
    main(*sys.argv[1:])
