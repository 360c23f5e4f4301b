import dataclasses
import os
from pathlib import Path

import numpy as np
import pytest
import yaml

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("HF_DATASETS_OFFLINE", "1")
os.environ.setdefault("MUJOCO_GL", "egl")

ROOT = Path(__file__).resolve().parents[1]
RELEASE = ROOT / "models" / "release"
#: flight and landing start where the previous expert hands over; params.yaml points at the
#: pipeline's own experts (DVC outputs, absent on a fresh clone), the tests at the released ones
CHAIN = {"flight": RELEASE / "pushoff_crouch", "landing": RELEASE / "flight"}


def release_chained(params):
    phases = params.phases
    for ph, src in CHAIN.items():
        cfg = getattr(phases, ph)
        cfg = dataclasses.replace(cfg, init=dataclasses.replace(cfg.init, from_expert=str(src)))
        phases = dataclasses.replace(phases, **{ph: cfg})
    return dataclasses.replace(params, phases=phases)


def copy_as_clone(dst: Path) -> Path:
    """Copy the tree into ``dst`` as a fresh clone has it: tracked files plus untracked ones git
    does not ignore (``git ls-files --cached --others --exclude-standard``); no DVC outputs."""
    import shutil
    import subprocess

    files = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split("\0")
    for rel in filter(None, files):
        src = ROOT / rel
        if not src.exists() and not src.is_symlink():
            continue  # tracked but deleted in the working tree
        (dst / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dst / rel, follow_symlinks=False)
    return dst


@pytest.fixture(scope="session")
def params():
    from pipeline.config import load_params

    return release_chained(load_params(ROOT / "params.yaml"))


@pytest.fixture(scope="session")
def params_file(tmp_path_factory):
    """A params.yaml for CLI tests: the repo's, chained to the released experts."""
    raw = yaml.safe_load((ROOT / "params.yaml").read_text())
    for ph, src in CHAIN.items():
        raw["phases"][ph]["init"]["from_expert"] = str(src)
    path = tmp_path_factory.mktemp("params") / "params.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    return path


def turned(states: np.ndarray, angle: float) -> np.ndarray:
    """The same physical states (N, 22) seen after turning the world by ``angle`` about the
    vertical: (vx, vy) rotated by ``angle``, yaw increased by it (wrapped to (-pi, pi])."""
    from pipeline.robot import state as S

    t = np.array(states, dtype=np.float64)
    c, s = np.cos(angle), np.sin(angle)
    t[:, 1], t[:, 2] = c * states[:, 1] - s * states[:, 2], s * states[:, 1] + c * states[:, 2]
    t[:, S.YAW] = np.angle(np.exp(1j * (states[:, S.YAW] + angle)))
    return t


def kill_after_checkpoint(argv, meta, min_timesteps, timeout=120.0):
    """Start ``argv`` (a training command), SIGKILL it once its checkpoint ``meta`` (meta.json) records
    at least ``min_timesteps``; return the timesteps the checkpoint holds."""
    import json
    import signal
    import subprocess
    import time

    proc = subprocess.Popen(argv, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.time()
    while time.time() - t0 < timeout:
        if meta.exists() and json.loads(meta.read_text())["timesteps"] >= min_timesteps:
            break
        time.sleep(0.2)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    return json.loads(meta.read_text())["timesteps"]


TIERS = ("unit", "integration", "e2e")


def pytest_collection_modifyitems(config, items):
    """Every test carries exactly one tier marker (``pytestmark`` of its module)."""
    for item in items:
        tiers = [t for t in TIERS if item.get_closest_marker(t)]
        if len(tiers) != 1:
            raise pytest.UsageError(f"{item.nodeid}: needs exactly one of the markers {TIERS}, has {tiers}")
