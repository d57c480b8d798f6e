"""The environments' frames draw every task (docs/rl.md, docs/tasks.md): a foraging game's
food filled until eaten and hollow after, a sound game's rings round the goals at the
documented radii, and a Capture the Flag frame byte for byte the frame of before tasks."""

from __future__ import annotations

import hashlib

import matplotlib.colors
import numpy as np
import pytest

from evbots.envs import CaptureTheFlagEnv, parallel_env
from evbots.envs.render import (
    _FOOD,
    _FOOD_EATEN,
    _GATHER,
    _RING,
    _ROBOT,
    FrameRenderer,
    faint,
)
from evbots.figures.game import FOOD_COLOUR
from evbots.figures.style import TEAM_COLOURS
from evbots.simulation.params import ROBOT_RADIUS
from evbots.worlds import load_world

#: sha256 of frames rendered by the code of before this change (main at e5b0814).
CTF_PARALLEL = {("test3", 0): "c8accbeff00b316362ce8742199fb1774e883a67f139e36a5434b750d84771d1",
                ("test1", 5): "fbda4f5705c37ddc60bc1f542d68e906f1ba0777d3b58eae4514fee5484d23dc"}
CTF_GYM = "e2dceed3cf257dc2a1391e19a83d5894f3932fac56263f858903808c803ceda3"


def _rgb(hex_colour: str) -> tuple[int, int, int]:
    return tuple(round(255 * c) for c in matplotlib.colors.to_rgb(hex_colour))


def _pixel(frame: np.ndarray, height: float, x: float, y: float, scale: float = 3.0):
    return tuple(int(v) for v in frame[int((height - y) * scale), int(x * scale)])


def _hash(frames) -> str:
    m = hashlib.sha256()
    for f in frames:
        m.update(f.tobytes())
    return m.hexdigest()


@pytest.mark.parametrize(("world", "seed"), sorted(CTF_PARALLEL))
def test_capture_the_flag_frames_are_the_frames_of_before(world, seed):
    e = parallel_env(world=world, max_steps=30, render_mode="rgb_array")
    e.reset(seed=seed)
    frames = [e.render()]
    for t in range(30):
        e.step({a: np.array([0.8, 0.6 if i % 2 else -0.3]) for i, a in enumerate(e.agents)})
        if t % 10 == 9:
            frames.append(e.render())
    assert len(frames) == 4
    assert _hash(frames) == CTF_PARALLEL[(world, seed)]


def test_capture_the_flag_gym_frames_are_the_frames_of_before():
    e = CaptureTheFlagEnv(world="test1", max_steps=20, render_mode="rgb_array",
                          render_scale=2.0)
    e.reset(seed=7)
    frames = [e.render()]
    for _ in range(20):
        _, _, done, cut, _ = e.step(np.array([[0.9, 0.4], [0.2, 1.0]]))
        if done or cut:
            break
    frames.append(e.render())
    assert _hash(frames) == CTF_GYM


def test_the_frames_colours_are_the_figures_colours():
    assert _ROBOT == (_rgb(TEAM_COLOURS["red"]), _rgb(TEAM_COLOURS["green"]))
    assert _FOOD == _rgb(FOOD_COLOUR)
    assert _RING == (faint(_ROBOT[0], 0.35), faint(_ROBOT[1], 0.35)) == (
        (241, 179, 180), (181, 222, 181))
    assert _FOOD_EATEN == (186, 154, 147)


def test_a_forage_frame_draws_every_uneaten_item_as_a_filled_disc():
    e = parallel_env(world="test1", max_steps=30, task="forage", render_mode="rgb_array")
    e.reset(seed=1)
    frame = e.render()
    st = e._match.stepper
    assert st.food.shape == (1, 10, 2) and not st.eaten.any()
    robots = st.poses[0, :, :2]
    for x, y in st.food[0]:
        if np.hypot(*(robots - (x, y)).T).min() > ROBOT_RADIUS + 1.0:  # not under a robot
            assert _pixel(frame, e.world.height, x, y) == _FOOD
            assert _pixel(frame, e.world.height, x + 0.6, y) == _FOOD  # inside its 1 in
            assert _pixel(frame, e.world.height, x + 1.7, y) != _FOOD  # outside
    assert (frame == _FOOD).all(axis=2).sum() > 0


def test_an_item_eaten_in_the_game_is_drawn_hollow():
    """Robot red_0 put beside item 0 (touching it, its centre off the robot) eats it in
    the next step; the frame then shows a ring where the disc was."""
    e = parallel_env(world="test1", max_steps=30, task="forage", render_mode="rgb_array")
    e.reset(seed=1)
    st = e._match.stepper
    x, y = st.food[0, 0]
    st.poses[0, 0, :2] = (x - (ROBOT_RADIUS + 0.7), y)  # test1 is open there (x 111)
    before = e.render()
    assert _pixel(before, e.world.height, x, y) == _FOOD
    e.step({a: np.zeros(2) for a in e.agents})
    assert st.eaten[0, 0] == 1 and st.eaten[0, 1:].sum() == 0
    frame = e.render()
    h = e.world.height
    assert _pixel(frame, h, x, y) == (255, 255, 255)      # hollow: its centre is white
    assert _pixel(frame, h, x, y + 1.0) == _FOOD_EATEN    # its rim, 1 in out
    assert _pixel(frame, h, x + 1.0, y) == _FOOD_EATEN
    for fx, fy in st.food[0, 1:]:                         # the others still filled
        if np.hypot(*(st.poses[0, :, :2] - (fx, fy)).T).min() > ROBOT_RADIUS + 1.0:
            assert _pixel(frame, h, fx, fy) == _FOOD


def test_the_renderer_draws_food_filled_or_hollow_by_the_step_eaten_at():
    r = FrameRenderer(load_world("test3"), 3.0, "forage")
    poses = np.array([[20.0, 20.0, 0.0]] * 4)
    goals = np.array([[-1e5, -1e5], [-1e5, -2e5]])
    food = np.array([[60.0, 60.0], [90.0, 90.0]])
    frame = r.frame(poses, goals, food, np.array([0, 12]))
    assert _pixel(frame, 144, 60, 60) == _FOOD
    assert _pixel(frame, 144, 90, 90) == (255, 255, 255)
    assert _pixel(frame, 144, 90, 91) == _FOOD_EATEN


def _ring_distances(frame, colour, centre, height, scale=3.0):
    rows, cols = np.nonzero((frame == colour).all(axis=2))
    x = (cols + 0.5) / scale
    y = height - (rows + 0.5) / scale
    return np.hypot(x - centre[0], y - centre[1])


def test_a_sound_frame_rings_each_goal_at_12_24_and_48_inches():
    e = parallel_env(world="test1", max_steps=30, task="sound", render_mode="rgb_array")
    e.reset(seed=3)
    frame = e.render()
    st = e._match.stepper
    assert e._renderer.rings == pytest.approx((12.0, 24.0, 48.0))
    for k in range(2):
        d = _ring_distances(frame, _RING[k], st.goals[0, k], e.world.height)
        near = np.abs(d[:, None] - np.array([12.0, 24.0, 48.0])[None, :]).min(axis=1)
        assert near.max() <= 0.5 / 3.0 + 1e-9           # every ring pixel on a ring
        for radius in (12.0, 24.0):                       # drawn most of the way round
            on = np.count_nonzero(np.abs(d - radius) <= 0.5 / 3.0)
            assert on > 0.5 * 2 * np.pi * radius * 3.0
        assert np.count_nonzero(np.abs(d - 48.0) <= 0.5 / 3.0) > 50
    ctf = parallel_env(world="test1", max_steps=30, render_mode="rgb_array")
    ctf.reset(seed=3)
    assert not (ctf.render() == _RING[0]).all(axis=2).any()


def test_sound_rings_are_drawn_under_the_walls():
    e = parallel_env(world="test1", max_steps=30, task="sound", render_mode="rgb_array")
    e.reset(seed=3)
    frame = e.render()
    walls = (frame == (68, 68, 68)).all(axis=2)
    assert np.array_equal(walls, (e._renderer.background == (68, 68, 68)).all(axis=2))


def test_the_gym_human_window_names_its_task():
    ctf = CaptureTheFlagEnv(world="test1", render_mode="human")
    forage = CaptureTheFlagEnv(world="test1", render_mode="human", task="forage",
                               opponent="forager")
    assert ctf._window.title == "evbots capture the flag"
    assert forage._window.title == "evbots group foraging"
    assert forage._renderer.task == "forage" and forage._renderer.food_radius == 1.0


def test_a_flock_frame_circles_each_teams_centroid_at_the_gathering_radius():
    e = parallel_env(world="test1", max_steps=30, task="flock", render_mode="rgb_array")
    e.reset(seed=3)
    st = e._match.stepper
    assert st.poses.shape[1] == 8 and e._renderer.gather_radius == 12.0
    for _ in range(3):
        e.step({a: np.array([0.8, 0.5 if i % 2 else -0.2]) for i, a in enumerate(e.agents)})
    frame = e.render()
    for k in range(2):
        centre = st.poses[0, k::2, :2].mean(axis=0)
        d = _ring_distances(frame, _GATHER[k], centre, e.world.height)
        assert d.size > 0 and np.abs(d - 12.0).max() <= 0.5 / 3.0 + 1e-9  # all on the circle
        assert d.size > 0.5 * 2 * np.pi * 12.0 * 3.0  # drawn most of the way round
    assert _GATHER == (faint(_ROBOT[0], 0.5), faint(_ROBOT[1], 0.5))


def test_frames_of_the_other_tasks_have_no_gathering_circle():
    for task in ("ctf", "sound", "forage"):
        e = parallel_env(world="test1", max_steps=30, task=task, render_mode="rgb_array")
        e.reset(seed=3)
        assert e._renderer.gather_radius == 0.0
        frame = e.render()
        assert not any((frame == c).all(axis=2).any() for c in _GATHER), task
