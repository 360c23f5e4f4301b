"""Offscreen rendering: the robot is in view, the camera follows it, filmstrip and mp4 read back."""

import imageio.v3 as iio
import mujoco
import numpy as np
import pytest

from pipeline.errors import JumpError
from pipeline.reporting.render import filmstrip, is_blank, render_frames, write_video
from pipeline.robot.model import load_model, squat_pose

pytestmark = pytest.mark.integration


W, H = 160, 120


def _poses() -> np.ndarray:
    """(4, 13): standing on the floor, a squat with the foot flat on the floor, standing 1 m up,
    and standing 1 m up 3 m further along x."""
    m = load_model()
    stand = m.qpos0.copy()  # the MJCF's pose: extended, sole on the floor
    phi = 0.7
    squat = stand.copy()
    squat[7:13] = squat_pose(phi)
    squat[2] -= 0.9 * (1 - np.cos(phi))  # hip stays over the ankle, 2 x 0.45 m legs fold
    up = stand.copy()
    up[2] += 1.0
    far = up.copy()
    far[0] += 3.0
    return np.stack([stand, squat, up, far])


def _robot_mask(img: np.ndarray) -> np.ndarray:
    """Pixels of the robot's tan colour (rgba 0.75 0.6 0.45): red well above blue; floor and sky
    are grey-blue or blue."""
    img = img.astype(int)
    return (img[..., 0] - img[..., 2] > 40) & (img[..., 0] > 90)


@pytest.fixture(scope="module")
def frames() -> np.ndarray:
    return render_frames(_poses(), width=W, height=H)


def test_poses_are_on_the_floor():
    m = load_model()
    d = mujoco.MjData(m)
    for q in _poses()[:2]:
        d.qpos[:] = q
        mujoco.mj_forward(m, d)
        assert abs(d.site("foot").xpos[2]) < 0.01


def test_robot_in_view_and_camera_follows(frames):
    assert frames.shape == (4, H, W, 3) and frames.dtype == np.uint8
    for img in frames:
        assert not is_blank(img)
        mask = _robot_mask(img)
        assert mask.sum() > 50
        cols = np.nonzero(mask.any(axis=0))[0]
        assert abs(cols.mean() - W / 2) < W / 8  # the robot stays near the middle column
    diff = np.abs(frames[2].astype(float) - frames[0].astype(float)).mean()
    assert diff > 2.0
    # 1 m up: the robot's pixels rise (image rows count down)
    rows0, rows2 = (np.nonzero(_robot_mask(f).any(axis=1))[0] for f in frames[[0, 2]])
    assert rows2.min() < rows0.min() - 10 and rows2.max() < rows0.max() - 10


def test_is_blank():
    assert is_blank(np.full((8, 8, 3), (200, 10, 30), dtype=np.uint8))
    noisy = np.random.default_rng(0).integers(0, 255, (8, 8, 3), dtype=np.uint8)
    assert not is_blank(noisy)


def test_wrong_shape_raises():
    with pytest.raises(JumpError, match=r"qpos must be \(T, 13\)"):
        render_frames(np.zeros((3, 12)))
    with pytest.raises(JumpError, match="qpos must be"):
        render_frames(np.zeros(13))


def test_filmstrip_png(frames, tmp_path):
    out = filmstrip({"push-off": frames[:3]}, [0.0, 0.2, 0.4], tmp_path / "strip.png", title="demo")
    assert out == tmp_path / "strip.png" and out.exists()
    assert [p.name for p in tmp_path.iterdir()] == ["strip.png"]  # no temp file left behind
    img = iio.imread(out)
    assert img.shape[1] > img.shape[0]
    assert not is_blank(img[..., :3])
    with pytest.raises(JumpError, match="expected 3"):
        filmstrip({"a": frames[:2]}, [0.0, 0.2, 0.4], tmp_path / "bad.png")


def test_mp4_tiles_rows_side_by_side(frames, tmp_path):
    a = np.repeat(frames[:2], 5, axis=0)  # 10 frames
    b = frames[2:3]  # 1 frame, held
    out = write_video({"hard": a, "corrected": b}, tmp_path / "clip.mp4", fps=25)
    assert [p.name for p in tmp_path.iterdir()] == ["clip.mp4"]
    video = iio.imread(out, index=None)
    assert video.ndim == 4 and video.shape[0] >= 9
    assert abs(video.shape[2] - 2 * W) <= 2 and video.shape[1] >= H
    assert not is_blank(video[0])
