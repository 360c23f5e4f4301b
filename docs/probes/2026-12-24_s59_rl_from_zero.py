"""Probe (session 59): PPO fine-tuning from session 58's `success_zero` BC corrector, with params overrides.

Session 58's PPO from that BC (validation 0.813 at the start) fell steadily on its validation chains
(0.757 at 1.28M steps, 0.74-0.76 at the end), while the release's PPO climbed from its BC's 0.59 to 0.84.
This asks which part of PPO's objective pulls it away, by the validation curve only (seed 8000, no
evaluation seed is drawn): e.g. `corrector.rl.touchdown_bonus=0` (the touchdown-offset bonus is the
`offset` proxy that `success_zero` labels leave out).

Ran (docs/experiments.md, session 59): corrector.rl.touchdown_bonus=0; corrector.net.log_std_init=-3.0;
corrector.rl.critic_warmup_updates=100 corrector.rl.lr_ramp_updates=200. Each fell as session 58's run did.

Usage (repo root):
    python docs/probes/2026-12-24_s59_rl_from_zero.py BC_DIR OUT_DIR TOTAL [dotted.key=yaml ...]
"""

import sys
import tempfile
from pathlib import Path

import yaml

from pipeline.config import load_params
from pipeline.corrector.rl import selection_line, train_rl
from pipeline.experts.policy import load_experts

bc, out, total = Path(sys.argv[1]), Path(sys.argv[2]), int(sys.argv[3])
raw = yaml.safe_load(Path("params.yaml").read_text())
for kv in sys.argv[4:]:
    key, val = kv.split("=", 1)
    *path, last = key.split(".")
    d = raw
    for p in path:
        d = d[p]
    if last not in d:
        raise SystemExit(f"no such key: {key}")
    d[last] = yaml.safe_load(val)
with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
    yaml.safe_dump(raw, f, sort_keys=False)
params = load_params(Path(f.name))
out.mkdir(parents=True, exist_ok=True)
r = train_rl(bc, load_experts(Path("models/chain")), params, out, total_timesteps=total, resume=True)
print({k: r[k] for k in ("timesteps", "wall_s", "steps_per_s")})
print(selection_line(r))
print("validation:", r["selected"]["validation"])
