"""Controllers on image streams: `evbots drive` over rendered frames (docs/vision.md; 4.3, 6.4)."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest
import typer
from PIL import Image
from typer.testing import CliRunner

from evbots.cli.drive_cmd import drive
from evbots.motion import step_pose
from evbots.networks import random_network
from evbots.networks.files import save_network_json
from evbots.networks.reference import new_history, step
from evbots.simulation.geometry import disc_overlaps_walls
from evbots.vision.camera import placement_objects, render
from evbots.vision.decode import NOISELESS_RANGE_BOUND, decode_image, load_image
from evbots.vision.drive import clip_command, resolve_controller
from evbots.worlds import load_world, random_placement

N_FRAMES = 8


def _app() -> typer.Typer:
    app = typer.Typer()
    app.command()(drive)
    return app


@pytest.fixture(scope="module")
def recording(tmp_path_factory, sim_readings):
    """A green robot driven along an arc in test3 (eq 4.2, no collisions on the way), one
    rendered frame per step, and the simulator's inputs at every pose."""
    world = load_world("test3")
    rng = np.random.default_rng(11)
    observer = 1
    for _ in range(200):
        p = random_placement(world, rng)
        robots = p.robots.copy()
        poses = [tuple(robots[observer])]
        for _ in range(N_FRAMES - 1):
            poses.append(step_pose(*poses[-1], 0.7, 0.9))
        others = [tuple(r) for j, r in enumerate(robots) if j != observer]
        clear = all(not disc_overlaps_walls(world.walls, 1.0, x, y, 3.0)
                    and all(np.hypot(x - ox, y - oy) >= 6 for ox, oy, _ in others)
                    and all(np.hypot(x - gx, y - gy) >= 7 for gx, gy in p.goals)
                    for x, y, _ in poses)
        if clear:
            break
    else:  # pragma: no cover - the seed above finds one
        pytest.fail("no collision-free path found")
    folder = tmp_path_factory.mktemp("frames")
    sim_inputs = []
    for i, pose in enumerate(poses):
        robots[observer] = pose
        img = render(world, *pose, *placement_objects(robots, p.goals, observer))
        Image.fromarray(img).save(folder / f"frame_{i:03d}.png")
        sim_inputs.append(sim_readings(world, robots, p.goals, observer)[1])
    net = random_network(np.random.default_rng(3), 150, 12, feedback_p=0.5, delay_p=0.5)
    ctrl = folder.parent / "controller.json"
    save_network_json(ctrl, net)
    return folder, ctrl, net, np.array(sim_inputs)


def test_drive_writes_the_commands_of_the_controller_on_the_decoded_inputs(recording,
                                                                          tmp_path):
    folder, ctrl, net, sim_inputs = recording
    out = tmp_path / "commands.jsonl"
    res = CliRunner().invoke(_app(), [str(ctrl), "--images", str(folder), "--team", "green",
                                      "--out", str(out)])
    assert res.exit_code == 0, res.output
    lines = [json.loads(s) for s in out.read_text().splitlines()]
    files = sorted(folder.iterdir())
    assert [r["frame"] for r in lines] == list(range(N_FRAMES))
    assert [r["source"] for r in lines] == [f.name for f in files]
    history = new_history(net)
    for rec, f, x_sim in zip(lines, files, sim_inputs, strict=True):
        x_cam = decode_image(load_image(f), "green").inputs
        # (1) the decoded inputs match the simulator's within the documented bound
        assert np.abs(x_cam - x_sim).max() <= NOISELESS_RANGE_BOUND / 60
        # (2) the commands are the network's on the decoded inputs, history carried over
        left, right = step(net, x_cam, history)
        assert rec["left"] == clip_command(float(left))
        assert rec["right"] == clip_command(float(right))


def test_the_network_keeps_its_history_across_frames(recording):
    folder, ctrl, net, _ = recording
    files = sorted(folder.iterdir())
    carried = resolve_controller(str(ctrl))
    outs, fresh = [], []
    for f in files:
        x = decode_image(load_image(f), "green").inputs
        outs.append(carried.step(x))
        fresh.append(tuple(step(net, x, new_history(net))))
    assert outs[0] == pytest.approx(fresh[0])
    assert any(a != pytest.approx(b) for a, b in zip(outs[1:], fresh[1:], strict=True))


def test_named_controllers_drive_from_images_deterministically(recording):
    folder, _, _, _ = recording
    a = CliRunner().invoke(_app(), ["kb", "--images", str(folder), "--seed", "4"])
    b = CliRunner().invoke(_app(), ["kb", "--images", str(folder), "--seed", "4"])
    assert a.exit_code == 0 and a.output == b.output
    recs = [json.loads(s) for s in a.output.splitlines()]
    assert len(recs) == N_FRAMES
    assert all(-1.0 <= r["left"] <= 1.0 and -1.0 <= r["right"] <= 1.0 for r in recs)
    two = CliRunner().invoke(_app(), ["wanderer", "--images", str(folder), "--frames", "2"])
    assert len(two.output.splitlines()) == 2


def test_camera_input_without_opencv_is_a_clear_error(monkeypatch):
    monkeypatch.setitem(sys.modules, "cv2", None)
    res = CliRunner().invoke(_app(), ["kb", "--camera", "0"])
    assert res.exit_code == 2
    assert res.stderr.strip().splitlines() == [
        "error: --camera needs OpenCV: pip install 'evbots[camera]' (opencv-python-headless)"]


@pytest.mark.parametrize("args,message", [
    (["kb"], "exactly one of --images DIR and --camera INDEX"),
    (["kb", "--images", "NOPE", "--camera", "0"], "exactly one of"),
    (["kb", "--images", "NOPE"], "NOPE: no such image folder"),
    (["nosuch", "--images", "."], "unknown controller 'nosuch'"),
    (["kb", "--images", ".", "--team", "blue"], "team must be red or green"),
])
def test_bad_drive_arguments_fail_with_one_line(args, message, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Image.new("RGB", (160, 120)).save(tmp_path / "a.png")
    res = CliRunner().invoke(_app(), args)
    assert res.exit_code == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0]
    assert "Traceback" not in res.output


def test_a_bad_frame_stops_the_drive_with_exit_2(tmp_path):
    Image.new("RGB", (160, 120)).save(tmp_path / "a.png")
    Image.new("RGB", (64, 48)).save(tmp_path / "b.png")
    res = CliRunner().invoke(_app(), ["idle", "--images", str(tmp_path)])
    assert res.exit_code == 2
    assert res.stdout.splitlines() == ['{"frame": 0, "source": "a.png", "left": 0.0, '
                                       '"right": 0.0}']
    assert "b.png: expected 160 x 120 pixels" in res.stderr


class _FakeCapture:
    """A stand-in for cv2.VideoCapture: three 640 x 480 BGR frames of a blank view."""

    def __init__(self, index: int) -> None:
        self.index, self.n, self.released = index, 0, False

    def isOpened(self) -> bool:  # noqa: N802 - OpenCV's name
        return self.index == 0

    def read(self):
        self.n += 1
        if self.n > 3:
            return False, None
        bgr = np.zeros((480, 640, 3), dtype=np.uint8)
        bgr[:240] = (195, 85, 55)  # the blue backdrop, in BGR
        bgr[240:] = 150
        bgr[240:300, 300:340] = (35, 35, 205)  # a red skirt just below the horizon
        return True, bgr

    def release(self) -> None:
        self.released = True


def _fake_cv2():
    import types

    def resize(img, size, interpolation=None):
        w, h = size
        ys = np.arange(h) * img.shape[0] // h
        xs = np.arange(w) * img.shape[1] // w
        return img[ys][:, xs]

    return types.SimpleNamespace(VideoCapture=_FakeCapture, COLOR_BGR2RGB=4, INTER_AREA=3,
                                 cvtColor=lambda img, code: img[:, :, ::-1].copy(),
                                 resize=resize)


def test_camera_frames_are_converted_to_rgb_and_resized(monkeypatch):
    monkeypatch.setitem(sys.modules, "cv2", _fake_cv2())
    res = CliRunner().invoke(_app(), ["idle", "--camera", "0", "--frames", "2"])
    assert res.exit_code == 0, res.output
    recs = [json.loads(s) for s in res.output.splitlines()]
    assert [r["source"] for r in recs] == ["camera0:0", "camera0:1"]
    from evbots.vision.drive import camera_frames

    frames = list(camera_frames(0))
    assert len(frames) == 3
    img = frames[0][1]
    assert img.shape == (120, 160, 3)
    assert tuple(img[0, 0]) == (55, 85, 195)
    rays = decode_image(img).rays
    assert (rays[1] < 60).sum() == 10 and (rays[[0, 2, 3, 4]] == 60).all()
    bad = CliRunner().invoke(_app(), ["idle", "--camera", "1"])
    assert bad.exit_code == 2 and "camera 1: cannot be opened" in bad.stderr


def test_user_python_controllers_drive_from_images(recording, tmp_path):
    folder, _, _, _ = recording
    src = tmp_path / "mine.py"
    src.write_text(
        "from evbots.controllers.user import Controller\n"
        "class Nearest(Controller):\n"
        "    def reset(self, rng):\n"
        "        self.t = 0\n"
        "    def act(self, inputs):\n"
        "        self.t += 1\n"
        "        return float(inputs[:30].min()), self.t / 10\n")
    res = CliRunner().invoke(_app(), [f"python:{src}:Nearest", "--images", str(folder)])
    assert res.exit_code == 0, res.output
    recs = [json.loads(s) for s in res.output.splitlines()]
    assert [r["right"] for r in recs] == pytest.approx([(i + 1) / 10 for i in range(N_FRAMES)])
    walls = [decode_image(load_image(f), "red").inputs[:30].min()
             for f in sorted(folder.iterdir())]
    assert [r["left"] for r in recs] == pytest.approx(walls)


@pytest.fixture(scope="module")
def game_recording(tmp_path_factory, sim_readings):
    """The red robot 0's view at every step of a recorded kb-vs-kb game in test2."""
    from evbots.controllers.registry import CONTROLLERS
    from evbots.game.single import play_one

    world = load_world("test2")
    game = play_one(world, CONTROLLERS["kb"], CONTROLLERS["kb"], seed=3, max_steps=N_FRAMES)
    poses, goals = game.record.poses[0], game.record.goals[0]
    folder = tmp_path_factory.mktemp("game")
    sim_inputs = []
    for t in range(poses.shape[0]):
        robots = poses[t]
        img = render(world, *robots[0], *placement_objects(robots, goals, 0))
        Image.fromarray(img).save(folder / f"step_{t:04d}.png")
        sim_inputs.append(sim_readings(world, robots, goals, 0)[1])
    assert len({tuple(p) for p in poses[:, 0]}) > 2  # the robot did move
    return folder, np.array(sim_inputs)


def test_drive_over_a_recorded_game_matches_simulator_and_python_api(game_recording,
                                                                    recording, tmp_path):
    folder, sim_inputs = game_recording
    _, ctrl, net, _ = recording
    res = CliRunner().invoke(_app(), [str(ctrl), "--images", str(folder)])
    assert res.exit_code == 0, res.output
    lines = [json.loads(s) for s in res.output.splitlines()]
    files = sorted(folder.iterdir())
    assert len(lines) == len(files) == len(sim_inputs)
    history = new_history(net)
    for rec, f, x_sim in zip(lines, files, sim_inputs, strict=True):
        x_cam = decode_image(load_image(f), "red").inputs
        assert np.abs(x_cam - x_sim).max() <= NOISELESS_RANGE_BOUND / 60
        left, right = step(net, x_cam, history)
        assert (rec["left"], rec["right"]) == (clip_command(float(left)),
                                               clip_command(float(right)))


def test_population_files_drive_the_chosen_network(recording, tmp_path):
    from evbots.networks.files import save_population

    folder, _, net, _ = recording
    other = random_network(np.random.default_rng(8), 150, 6)
    pop = tmp_path / "pop.evnet"
    save_population(pop, [other, net])
    by_index = CliRunner().invoke(_app(), [f"{pop}#1", "--images", str(folder)])
    as_json = CliRunner().invoke(_app(), [str(recording[1]), "--images", str(folder)])
    first = CliRunner().invoke(_app(), [str(pop), "--images", str(folder)])
    assert by_index.exit_code == as_json.exit_code == first.exit_code == 0
    assert by_index.output == as_json.output
    assert first.output != by_index.output
    missing = CliRunner().invoke(_app(), [f"{pop}#5", "--images", str(folder)])
    assert missing.exit_code == 2 and "no #5" in missing.stderr


def test_a_network_without_150_inputs_is_refused(recording, tmp_path):
    folder = recording[0]
    small = tmp_path / "small.json"
    save_network_json(small, random_network(np.random.default_rng(1), 10, 3))
    res = CliRunner().invoke(_app(), [str(small), "--images", str(folder)])
    assert res.exit_code == 2
    assert "small.json: takes 10 inputs, a robot has 150" in res.stderr
    assert res.stdout == ""


@pytest.mark.parametrize(("body", "what"), [
    ("        if self.t == 3:\n            raise ZeroDivisionError('oops')\n",
     "raised ZeroDivisionError: oops"),
    ("        if self.t == 3:\n            sys.exit(0)\n", "called sys.exit(0)"),
], ids=["raises", "exits"])
def test_a_user_controller_failing_in_act_stops_the_drive_in_one_line_naming_the_frame(
        recording, tmp_path, body, what):
    folder, _, _, _ = recording
    src = tmp_path / "mine.py"
    src.write_text(
        "import sys\n"
        "from evbots.controllers.user import Controller\n"
        "class Bad(Controller):\n"
        "    def reset(self, rng):\n"
        "        self.t = 0\n"
        "    def act(self, inputs):\n"
        "        self.t += 1\n" + body +
        "        return 0.5, 0.5\n")
    res = CliRunner().invoke(_app(), [f"python:{src}:Bad", "--images", str(folder)])
    assert res.exit_code == 2, res.output
    assert res.stderr.strip().splitlines()[-1] == (
        f"error: {src}: user controller Bad: act at frame 2 {what}")
    assert "Traceback" not in res.output
    assert len(res.stdout.strip().splitlines()) == 2  # the frames before the failure
