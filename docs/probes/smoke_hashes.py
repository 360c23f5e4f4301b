"""Smoke-profile dvc repro of a source tree; prints the md5 of every stage output (dvc.lock).

Usage: .venv/bin/python docs/probes/smoke_hashes.py SRC_TREE WORK_DIR > hashes.txt; run it on the
code before and after a refactor and diff the two lists (bench outputs are timings: they differ)."""
import os, shutil, subprocess, sys, yaml
from pathlib import Path
REPO = Path(__file__).resolve().parents[2]
src, dst = Path(sys.argv[1]), Path(sys.argv[2])
sys.path.insert(0, str(REPO))
from tests.test_pipeline_smoke import SMOKE, merge
shutil.rmtree(dst, ignore_errors=True)
files = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"], cwd=src,
                       capture_output=True, text=True, check=True).stdout.split("\0")
for rel in filter(None, files):
    if (src / rel).exists():
        (dst / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src / rel, dst / rel)
raw = yaml.safe_load((dst / "params.yaml").read_text())
(dst / "params.yaml").write_text(yaml.safe_dump(merge(raw, SMOKE), sort_keys=False))
env = {**os.environ, "GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@t", "GIT_COMMITTER_NAME": "t",
       "GIT_COMMITTER_EMAIL": "t@t", "PATH": str(REPO / ".venv" / "bin") + ":" + os.environ["PATH"],
       "HF_HUB_OFFLINE": "1", "MUJOCO_GL": "egl"}
for cmd in (["git", "init", "-q"], ["git", "add", "-A"], ["git", "commit", "-qm", "s", "--no-gpg-sign"]):
    subprocess.run(cmd, cwd=dst, check=True, capture_output=True, env=env)
r = subprocess.run(["dvc", "repro", "--force"], cwd=dst, env=env, capture_output=True, text=True)
assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-2000:]
lock = yaml.safe_load((dst / "dvc.lock").read_text())
for st, spec in sorted(lock["stages"].items()):
    for o in spec.get("outs", []):
        print(st, o["path"], o.get("md5"))
