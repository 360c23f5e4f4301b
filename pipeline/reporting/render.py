"""Offscreen rendering of jump trajectories: frames, a PNG filmstrip and a tiled mp4.

Headless via ``MUJOCO_GL=egl`` (set by ``pipeline/__init__.py`` before mujoco is imported). The
camera is a free camera looking from -y at the x-z plane (side view, +x to the right) whose lookat
follows the base's x, y at a fixed height, so the floor stays put and the jump height stays visible.
"""

from __future__ import annotations

import copy
import os
import uuid
from collections.abc import Sequence
from pathlib import Path

import mujoco
import numpy as np

from pipeline.errors import JumpError

#: height of the label strip above each video tile, px
LABEL_HEIGHT = 20


def render_frames(
    qpos: np.ndarray,
    *,
    width: int = 320,
    height: int = 240,
    model: mujoco.MjModel | None = None,
    distance: float = 4.0,
    elevation: float = -5.0,
    azimuth: float = 90.0,
    lookat_z: float = 1.4,
) -> np.ndarray:
    """Render each row of ``qpos`` (T, nq) -> (T, height, width, 3) uint8.

    A free camera at ``distance`` m, ``elevation`` / ``azimuth`` degrees (azimuth 90: looking along
    +y) looks at (base x, base y, ``lookat_z``): it follows the robot sideways, not up. The defaults
    show about z = -0.25 .. 3.05 m in the robot's plane: the feet on the floor and the top at a 2.4 m
    apex both in view, the robot about half the frame's height.
    """
    if model is None:
        from pipeline.robot.model import load_model

        model = load_model()
    qpos = np.asarray(qpos, dtype=np.float64)
    if qpos.ndim != 2 or qpos.shape[1] != model.nq:
        raise JumpError(f"qpos must be (T, {model.nq}), got shape {qpos.shape}")
    if not np.isfinite(qpos).all():
        raise JumpError("qpos contains non-finite values")
    if width < 1 or height < 1:
        raise JumpError(f"width and height must be positive, got {width} x {height}")
    frames = np.empty((len(qpos), height, width, 3), dtype=np.uint8)
    if len(qpos) == 0:
        return frames
    if width > model.vis.global_.offwidth or height > model.vis.global_.offheight:
        model = copy.copy(model)
        model.vis.global_.offwidth = max(width, model.vis.global_.offwidth)
        model.vis.global_.offheight = max(height, model.vis.global_.offheight)
    data = mujoco.MjData(model)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.distance, cam.elevation, cam.azimuth = distance, elevation, azimuth
    renderer = mujoco.Renderer(model, height, width)
    try:
        for i, row in enumerate(qpos):
            data.qpos[:] = row
            mujoco.mj_forward(model, data)
            cam.lookat[:] = (row[0], row[1], lookat_z)
            renderer.update_scene(data, camera=cam)
            frames[i] = renderer.render()
    finally:
        renderer.close()
    return frames


def _check_frames(frames: np.ndarray, label: str) -> np.ndarray:
    frames = np.asarray(frames)
    if frames.ndim != 4 or frames.shape[-1] != 3 or len(frames) == 0:
        raise JumpError(f"frames of {label!r} must be (n >= 1, H, W, 3), got shape {frames.shape}")
    return frames.astype(np.uint8, copy=False)


def _temp_path(path: Path, suffix: str) -> Path:
    """A fresh name next to ``path`` (not created, so the writer gives it the usual permissions)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    return path.with_name(f".{path.stem}.{os.getpid()}.{uuid.uuid4().hex[:8]}.tmp{suffix}")


def filmstrip(
    rows: dict[str, np.ndarray], times_s: Sequence[float], path: Path, *, title: str | None = None
) -> Path:
    """One PNG grid: a row per label (``rows``: label -> frames (n, H, W, 3), n = len(times_s)),
    a column per time (``t = 0.40 s`` above it), the label at the row's start. Written atomically."""
    from matplotlib.figure import Figure

    path = Path(path)
    if not rows:
        raise JumpError("filmstrip needs at least one row")
    rows = {k: _check_frames(v, k) for k, v in rows.items()}
    n = len(times_s)
    for label, frames in rows.items():
        if len(frames) != n:
            raise JumpError(f"row {label!r} has {len(frames)} frames, expected {n} (one per time)")
    h, w = next(iter(rows.values())).shape[1:3]
    cell_w = 2.4
    cell_h = cell_w * h / w
    fig = Figure(figsize=(0.4 + n * cell_w, 0.3 + len(rows) * (cell_h + 0.25) + (0.3 if title else 0)))
    axes = fig.subplots(len(rows), n, squeeze=False)
    for r, (label, frames) in enumerate(rows.items()):
        for c in range(n):
            ax = axes[r, c]
            ax.imshow(frames[c])
            ax.set_xticks([])
            ax.set_yticks([])
            for spine in ax.spines.values():
                spine.set_visible(False)
            if r == 0:
                ax.set_title(f"t = {times_s[c]:.2f} s", fontsize=9)
        axes[r, 0].set_ylabel(label, fontsize=9)
    if title:
        fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    tmp = _temp_path(path, ".png")
    try:
        fig.savefig(tmp, format="png", dpi=100)
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def _label_strip(label: str, width: int) -> np.ndarray:
    """A (LABEL_HEIGHT, width, 3) uint8 strip with ``label`` in white on dark grey."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width / 100, LABEL_HEIGHT / 100), dpi=100, facecolor=(0.12, 0.12, 0.12))
    fig.text(0.5, 0.5, label, color="white", fontsize=9, ha="center", va="center")
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    img = np.asarray(canvas.buffer_rgba())[..., :3]
    out = np.full((LABEL_HEIGHT, width, 3), 31, dtype=np.uint8)  # guard against rounding of the size
    hh, ww = min(LABEL_HEIGHT, img.shape[0]), min(width, img.shape[1])
    out[:hh, :ww] = img[:hh, :ww]
    return out


def write_video(rows: dict[str, np.ndarray], path: Path, *, fps: int = 50) -> Path:
    """An H.264 mp4 of the ``rows`` (label -> frames (T_label, H, W, 3), the same H, W for all) tiled
    side by side, each under a label strip; shorter rows hold their last frame. Written atomically.
    Frames are (max T_label, LABEL_HEIGHT + H, sum W, 3), padded by a pixel to even sizes."""
    import imageio

    path = Path(path)
    if not rows:
        raise JumpError("write_video needs at least one row")
    rows = {k: _check_frames(v, k) for k, v in rows.items()}
    shapes = {v.shape[1:] for v in rows.values()}
    if len(shapes) != 1:
        raise JumpError(f"all rows must have the same frame size, got {sorted(shapes)}")
    w = next(iter(shapes))[1]
    strips = np.concatenate([_label_strip(label, w) for label in rows], axis=1)
    n = max(len(v) for v in rows.values())
    tmp = _temp_path(path, ".mp4")
    try:
        writer = imageio.get_writer(
            tmp, format="FFMPEG", fps=fps, codec="libx264", quality=7, macro_block_size=1
        )
        try:
            for t in range(n):
                tiles = np.concatenate([v[min(t, len(v) - 1)] for v in rows.values()], axis=1)
                frame = np.concatenate([strips, tiles], axis=0)
                pad = ((0, frame.shape[0] % 2), (0, frame.shape[1] % 2), (0, 0))
                writer.append_data(np.pad(frame, pad, mode="edge"))
        finally:
            writer.close()
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def is_blank(img: np.ndarray, *, min_std: float = 5.0) -> bool:
    """True when an image (H, W, 3) uint8 is (nearly) one colour: every channel's pixel std < min_std."""
    img = np.asarray(img, dtype=np.float64)
    return bool(img.reshape(-1, img.shape[-1]).std(axis=0).max() < min_std)
