"""Kept camera images (ClosedLoopConfig.record_frames) and camera videos.

The kept images are checked against a second method (the images step_frame() hands out for the
same frames); the videos by reading them back (frame count, size, and the camera image inside).
"""
from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import snaphover as sh
from snaphover import _core


def _short(**overrides):
    return sh.scenarios.get("snapshot-2d", seed=5, overrides={"duration": 4.0, **overrides})


@pytest.fixture(scope="module")
def recorded():
    return _short(record_frames=5).run()


def test_every_nth_image_is_kept_and_equals_the_stepped_frames(recorded):
    # Catches: images kept at the wrong frames (off by one, the previous frame's buffer), at
    # the wrong times, or a frame's image overwritten by the next before it is copied.
    n_frames = len(recorded.t)
    np.testing.assert_array_equal(recorded.image_frame, np.arange(0, n_frames, 5))
    np.testing.assert_array_equal(recorded.image_t, recorded.t[recorded.image_frame])
    assert recorded.image_pixels.shape == (len(recorded.image_frame), 400, 400)
    assert recorded.image_pixels.dtype == np.uint8
    loop = _short(record_frames=5).build()
    stepped = {}
    while not loop.finished:
        k = loop.frame
        observation = loop.step_frame()
        if k % 5 == 0:
            stepped[k] = np.asarray(observation.image).copy()
    for row, k in enumerate(recorded.image_frame):
        np.testing.assert_array_equal(recorded.image_pixels[row], stepped[k], err_msg=f"frame {k}")


def test_keeping_images_changes_nothing_else_and_is_off_by_default(recorded):
    # Catches: recording that perturbs the run (a render or a copy on the loop's path that
    # changes timing-dependent state), and images kept although nobody asked.
    plain = _short().run()
    assert _core.ClosedLoopConfig().record_frames == 0
    assert not any(name.startswith("image_") for name in plain)
    assert sorted(set(recorded) - set(plain)) == ["image_frame", "image_pixels", "image_t"]
    for name in plain:
        np.testing.assert_array_equal(plain[name], recorded[name], err_msg=name)


def test_kept_images_survive_save_and_load(recorded, tmp_path):
    # Catches: the image_ arrays dropped by save() or load(), or their dtype changed.
    loaded = sh.SimResult.load(recorded.save(tmp_path / "run.npz"))
    for name in ("image_t", "image_frame", "image_pixels"):
        np.testing.assert_array_equal(loaded[name], recorded[name])
        assert loaded[name].dtype == recorded[name].dtype


def test_image_arrays_must_agree_in_length():
    with pytest.raises(ValueError, match="image_pixels"):
        sh.SimResult({"t": np.zeros(3), "image_t": np.zeros(2), "image_pixels": np.zeros((3, 4, 4), np.uint8)})


def test_bad_record_frames():
    with pytest.raises(ValueError, match="record_frames"):
        _short(record_frames=-1).run()


def _blocks(image: np.ndarray, n: int = 16) -> np.ndarray:
    """Means of n x n blocks (a scale at which resampling and compression agree)."""
    h, w = image.shape[0] // n * n, image.shape[1] // n * n
    return image[:h, :w].reshape(n, h // n, n, w // n).mean(axis=(1, 3))


@pytest.mark.parametrize("suffix", [".mp4", ".gif"])
def test_camera_video_writes_every_kept_image_with_the_camera_view(recorded, tmp_path, suffix):
    # Catches: frames dropped or repeated, the wrong image in a frame, an image flipped or
    # transposed (the gray pattern then does not correlate), a partial file left behind.
    imageio = pytest.importorskip("imageio.v3")
    path = sh.plotting.camera_video(recorded, tmp_path / f"run{suffix}", width_px=320)
    assert path == tmp_path / f"run{suffix}"
    if suffix == ".gif":
        frames = imageio.imread(path, index=None, plugin="pillow", mode="RGB")
    else:
        frames = np.stack(list(imageio.imiter(path, plugin="FFMPEG")))
    assert frames.shape[0] == len(recorded.image_pixels)
    assert frames.shape[2] == 320
    assert not (tmp_path / f"run.partial{suffix}").exists()
    # The top of each frame is the camera image (square, the video's width). Below the text
    # boxes (the top 15 %), every video frame matches its own kept image best (the neighbours,
    # 0.5 s apart, have moved on), and at the scale of 16 x 16 blocks closely (resampling and
    # compression change only the fine texture).
    for i in (0, len(frames) // 2, len(frames) - 1):
        top = _blocks(frames[i][48:320, :, :3].astype(float).mean(axis=2)).ravel()
        r = [np.corrcoef(top, _blocks(image[60:].astype(float)).ravel())[0, 1] for image in recorded.image_pixels]
        assert int(np.argmax(r)) == i
        assert r[i] > 0.85


def test_overlays_appear_only_once_they_are_measured(recorded):
    # Catches: overlays drawn from invalid (NaN or stale) measurements, or not at all. The
    # snapshot is taken at 3 s: before, overlay=("snapshot",) draws nothing in the image (the
    # legend box in the top right aside); after, it does; flow is measured from the 2nd frame.
    plain = list(sh.plotting.camera_frames(recorded, overlay=()))
    snap = list(sh.plotting.camera_frames(recorded, overlay=("snapshot",)))
    flow = list(sh.plotting.camera_frames(recorded, overlay=("flow",)))
    before = int(np.searchsorted(recorded.image_t, 2.5))
    after = int(np.searchsorted(recorded.image_t, 3.5))
    assert not recorded.snapshot_valid[recorded.image_frame[before]]
    assert recorded.snapshot_valid[recorded.image_frame[after]]
    below_legend = np.s_[60:, :]
    np.testing.assert_array_equal(plain[before][below_legend], snap[before][below_legend])
    assert np.any(plain[after][below_legend] != snap[after][below_legend])
    assert not recorded.flow_valid[0] and recorded.flow_valid[recorded.image_frame[before]]
    np.testing.assert_array_equal(plain[0][below_legend], flow[0][below_legend])
    assert np.any(plain[before][below_legend] != flow[before][below_legend])


@pytest.mark.parametrize("name, words", [
    ("run.avi", "must end in one of .mp4, .gif"), ("run", "no extension"),
    ("missing_folder/run.mp4", "does not exist"),
])
def test_bad_video_paths_raise_before_anything_is_drawn(recorded, tmp_path, name, words):
    with pytest.raises(ValueError, match=words):
        sh.plotting.camera_video(recorded, tmp_path / name)
    assert list(tmp_path.iterdir()) == []


def test_bad_video_arguments(recorded, tmp_path):
    with pytest.raises(ValueError, match="overlay"):
        sh.plotting.camera_video(recorded, tmp_path / "a.gif", overlay=("flow", "wind"))
    with pytest.raises(ValueError, match="record_frames"):
        sh.plotting.camera_video(_short(duration=0.2).run(), tmp_path / "a.gif")
    existing = tmp_path / "mine.gif"
    existing.write_bytes(b"the user's file")
    with pytest.raises(FileExistsError, match="overwrite=True"):
        sh.plotting.camera_video(recorded, existing)
    assert existing.read_bytes() == b"the user's file"


def test_import_snaphover_does_not_import_the_video_extra():
    code = "import sys, snaphover, snaphover.plotting\nprint(sorted(m for m in ('imageio', 'imageio_ffmpeg') if m in sys.modules))"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"


def test_cli_run_video_writes_dir_camera_mp4(tmp_path):
    # Catches: --video not keeping images (camera_video would refuse), the video not written or
    # written elsewhere, the kept images not saved with the telemetry.
    pytest.importorskip("imageio_ffmpeg")
    out = tmp_path / "out"
    result = subprocess.run([sys.executable, "-m", "snaphover.cli", "run", "snapshot-2d", "--set", "duration=1",
                             "--no-figures", "--quiet", "--video", "--out", str(out)],
                            capture_output=True, text=True, timeout=300, env=dict(os.environ))
    assert result.returncode == 0, result.stderr
    assert (out / "camera.mp4").stat().st_size > 1000
    saved = sh.SimResult.load(out / "telemetry.npz")
    assert len(saved.image_frame) == 25  # 50 frames, every 2nd kept
