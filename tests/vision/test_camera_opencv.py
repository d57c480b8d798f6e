"""`evbots drive --camera` on the real OpenCV (docs/vision.md; dissertation 4.3-4.4).

The frames are rendered by `evbots vision render`, written to a lossless FFV1 video with
the real ``cv2.VideoWriter``, and read back by the real ``cv2.VideoCapture`` through the
``--camera`` path (the capture is opened on the video file in place of camera index 0).
FFV1 is lossless, so the decoded range data and the wheel commands must equal those of
`evbots drive --images` on the PNG frames exactly.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import typer
from PIL import Image
from typer.testing import CliRunner

cv2 = pytest.importorskip("cv2")

import evbots  # noqa: E402
from evbots.cli.drive_cmd import drive  # noqa: E402
from evbots.cli.vision_cmd import app as vision_app  # noqa: E402
from evbots.networks import random_network  # noqa: E402
from evbots.networks.files import save_network_json  # noqa: E402
from evbots.vision.decode import decode_image, load_image  # noqa: E402
from evbots.vision.drive import camera_frames  # noqa: E402

N_FRAMES = 6
ABSENT_CAMERA = 63  # no /dev/video63 on a test machine


def _drive_app() -> typer.Typer:
    app = typer.Typer()
    app.command()(drive)
    return app


def _scene(i: int) -> dict:
    """The observer turns 20 degrees a frame among two other robots and two goals."""
    return {
        "world": "test2",
        "observer": 0,
        "robots": [
            {"team": "red", "x": 20 + i, "y": 30, "heading_deg": 20 * i},
            {"team": "green", "x": 40, "y": 52, "heading_deg": 0},
            {"team": "red", "x": 52, "y": 40, "heading_deg": 90},
        ],
        "goals": [{"team": "green", "x": 60, "y": 70}, {"team": "red", "x": 35, "y": 62}],
    }


@pytest.fixture(scope="module")
def frames_and_video(tmp_path_factory):
    """PNG frames from `evbots vision render` and the FFV1 video of the same frames."""
    root = tmp_path_factory.mktemp("camera")
    folder = root / "frames"
    folder.mkdir()
    for i in range(N_FRAMES):
        scene = root / f"scene_{i}.json"
        scene.write_text(json.dumps(_scene(i)))
        res = CliRunner().invoke(
            vision_app, ["render", str(scene), "--png", str(folder / f"frame_{i:03d}.png")]
        )
        assert res.exit_code == 0, res.output
    video = root / "frames.avi"
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"FFV1"), 10, (160, 120))
    assert writer.isOpened(), "this OpenCV cannot write FFV1"
    for p in sorted(folder.iterdir()):
        writer.write(cv2.cvtColor(np.asarray(Image.open(p).convert("RGB")), cv2.COLOR_RGB2BGR))
    writer.release()
    return folder, video


@pytest.fixture()
def video_as_camera_0(frames_and_video, monkeypatch):
    """``cv2.VideoCapture(0)`` opens the video file with the real OpenCV capture."""
    _, video = frames_and_video
    real = cv2.VideoCapture
    monkeypatch.setattr(
        cv2, "VideoCapture", lambda index: real(str(video)) if index == 0 else real(index)
    )


def test_the_ffv1_video_decodes_to_the_pixels_and_range_data_of_the_png_frames(
    frames_and_video, video_as_camera_0
):
    folder, _ = frames_and_video
    pngs = sorted(folder.iterdir())
    got = list(camera_frames(0))
    assert [name for name, _ in got] == [f"camera0:{i}" for i in range(N_FRAMES)]
    for p, (_, img) in zip(pngs, got, strict=True):
        want = load_image(p)
        assert img.shape == (120, 160, 3) and img.dtype == np.uint8
        assert np.array_equal(img, want)  # FFV1 is lossless: not one pixel differs
        a, b = decode_image(img), decode_image(want)
        assert np.array_equal(a.rays, b.rays) and np.array_equal(a.inputs, b.inputs)
    seen = sum(int((decode_image(img).rays < 60).sum()) for _, img in got)
    assert seen > 200  # the frames show walls, robots and goals


@pytest.mark.parametrize("ctrl", ["kb", "network"])
def test_drive_camera_on_real_opencv_gives_the_commands_of_drive_images(
    ctrl, frames_and_video, video_as_camera_0, tmp_path
):
    folder, _ = frames_and_video
    if ctrl == "network":  # feedback and delays: its memory must run across the frames
        net = random_network(np.random.default_rng(5), 150, 12, feedback_p=0.5, delay_p=0.5)
        ctrl = str(tmp_path / "net.json")
        save_network_json(ctrl, net)
    runner = CliRunner()
    from_images = runner.invoke(_drive_app(), [ctrl, "--images", str(folder), "--seed", "4"])
    from_camera = runner.invoke(_drive_app(), [ctrl, "--camera", "0", "--seed", "4"])
    assert from_images.exit_code == 0 and from_camera.exit_code == 0, from_camera.output
    img_recs = [json.loads(s) for s in from_images.stdout.splitlines()]
    cam_recs = [json.loads(s) for s in from_camera.stdout.splitlines()]
    assert len(cam_recs) == N_FRAMES
    for a, b in zip(img_recs, cam_recs, strict=True):
        assert b["source"] == f"camera0:{a['frame']}"
        assert {k: v for k, v in a.items() if k != "source"} == {
            k: v for k, v in b.items() if k != "source"
        }
    assert len({(r["left"], r["right"]) for r in cam_recs}) > 1  # the commands vary


def test_drive_camera_frames_limits_the_real_capture(frames_and_video, video_as_camera_0):
    res = CliRunner().invoke(_drive_app(), ["idle", "--camera", "0", "--frames", "2"])
    assert res.exit_code == 0
    assert [json.loads(s)["source"] for s in res.stdout.splitlines()] == ["camera0:0", "camera0:1"]


def test_a_camera_index_that_does_not_open_is_one_line_and_exit_2():
    env = dict(os.environ, PYTHONPATH=str(Path(evbots.__file__).resolve().parents[1]))
    res = subprocess.run(
        [
            sys.executable,
            "-c",
            "from evbots.cli.main import main; main()",
            "drive",
            "kb",
            "--camera",
            str(ABSENT_CAMERA),
        ],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert res.returncode == 2
    assert res.stdout == ""
    assert res.stderr.splitlines() == [
        f"error: camera {ABSENT_CAMERA}: cannot be opened (no such camera, or it is in use)"
    ]
