"""Every test of ``pettingzoo.test`` passes unmodified, and the conventions they check
(``max_cycles``, ``render_mode="human"``, ``state()`` / ``state_space``) do what docs/rl.md
says."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import textwrap
import time
import types
import warnings

import numpy as np
import pytest
from pettingzoo.test import (
    api_test,
    max_cycles_test,
    parallel_api_test,
    parallel_seed_test,
    performance_benchmark,
    render_test,
    seed_test,
)
from pettingzoo.test.state_test import test_state as state_test

from evbots.envs import env, parallel_env
from evbots.envs.core import STATE_SIZE, global_state


@pytest.fixture
def headless(monkeypatch):
    """No display, whatever the machine has."""
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)


def test_max_cycles_test_passes_with_max_cycles_as_the_time_limit():
    module = types.SimpleNamespace(parallel_env=parallel_env, env=env)
    max_cycles_test(module)


def test_max_cycles_and_max_steps_are_one_limit_and_must_agree():
    e = parallel_env(max_cycles=7)
    assert e.max_steps == 7
    assert parallel_env(max_steps=7, max_cycles=7).max_steps == 7
    with pytest.raises(ValueError, match="max_cycles .* and max_steps .* same limit"):
        parallel_env(max_steps=400, max_cycles=7)
    assert parallel_env().max_steps == 400


def test_render_test_passes_in_both_modes_headless(headless):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        render_test(env)


def test_human_mode_without_a_display_warns_once_and_returns_none(headless):
    e = parallel_env(render_mode="human")
    e.reset(seed=3)
    with pytest.warns(UserWarning, match="no display"):
        assert e.render() is None
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert e.render() is None          # the warning came once
    e.close()


def test_state_test_passes_and_state_is_the_world_frame_game():
    state_test(env(), 200)
    e = parallel_env(world="test3", max_steps=50)
    e.reset(seed=11)
    st = e._match.stepper
    s = e.state()
    assert s.shape == (STATE_SIZE,) and e.state_space.contains(s)
    w = e.world
    np.testing.assert_allclose(s[0:2], st.poses[0, 0, :2] / [w.width, w.height])
    np.testing.assert_allclose(s[2:4], [np.cos(st.poses[0, 0, 2]), np.sin(st.poses[0, 0, 2])])
    np.testing.assert_allclose(s[16:18], st.goals[0, 0] / [w.width, w.height])
    assert s[20] == 0.0
    for _ in range(5):
        e.step({a: np.array([1.0, 1.0]) for a in e.agents})
    assert e.state()[20] == pytest.approx(5 / 50)
    assert not np.array_equal(e.state()[:16], s[:16])     # the robots moved


def test_global_state_stays_in_its_box_for_every_game_of_a_batch():
    from evbots.envs.core import Match
    from evbots.worlds import load_world

    m = Match(load_world("test3"), 16, 30)
    m.reset(list(range(16)))
    rng = np.random.default_rng(0)
    for _ in range(30):
        m.step(rng.uniform(-1, 1, (16, 4, 2)))
        s = global_state(m.stepper)
        assert s.shape == (16, STATE_SIZE)
        assert (s >= -1).all() and (s <= 1).all()


def test_the_remaining_pettingzoo_tests_pass():
    api_test(env(), num_cycles=200)
    parallel_api_test(parallel_env(), num_cycles=200)
    seed_test(env, num_cycles=50)
    parallel_seed_test(parallel_env, num_cycles=50)
    performance_benchmark(env())


def test_float32_spaces_give_float32_observations_actions_and_state():
    e = parallel_env(dtype="float32")
    obs, _ = e.reset(seed=1)
    assert all(o.dtype == np.float32 for o in obs.values())
    assert e.action_space("red_0").dtype == np.float32
    assert e.state().dtype == np.float32 and e.state_space.dtype == np.float32
    obs2, *_ = e.step({a: e.action_space(a).sample() for a in e.agents})
    assert all(o.dtype == np.float32 for o in obs2.values())
    with pytest.raises(ValueError, match="dtype: expected float64 or float32"):
        parallel_env(dtype="int8")


@pytest.mark.skipif(sys.platform != "linux", reason="X display check is for Linux")
def test_display_check_reads_display_and_wayland(monkeypatch):
    from evbots.envs.render import display_available

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert not display_available()
    monkeypatch.setenv("DISPLAY", ":99")
    assert display_available()


@pytest.mark.skipif(shutil.which("Xvfb") is None, reason="needs Xvfb for a display")
def test_human_mode_opens_a_real_window_showing_the_rgb_frame(tmp_path):
    """On a display (a virtual X server here) the window shows exactly the rgb_array frame."""
    script = tmp_path / "window.py"
    script.write_text(textwrap.dedent("""
        import matplotlib
        matplotlib.use("TkAgg")
        import matplotlib.pyplot as plt
        import numpy as np
        from evbots.envs import parallel_env
        human = parallel_env(world="test3", render_mode="human")
        frames = parallel_env(world="test3", render_mode="rgb_array")
        human.reset(seed=5); frames.reset(seed=5)
        for _ in range(3):
            act = {a: np.array([0.9, 0.4]) for a in human.agents}
            human.step(act); frames.step(act)
        assert human.render() is None
        fig = plt.gcf()
        shown = fig.axes[0].images[0].get_array()
        assert matplotlib.get_backend().lower() == "tkagg"
        assert np.array_equal(np.asarray(shown), frames.render())
        human.close()
        assert not plt.get_fignums()
        print("window ok")
    """))
    display = f":{90 + os.getpid() % 9}"
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "640x480x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        time.sleep(1.0)
        run = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                             env={**os.environ, "DISPLAY": display}, timeout=300)
    finally:
        xvfb.terminate()
        xvfb.wait()
    assert run.returncode == 0, run.stderr[-2000:]
    assert "window ok" in run.stdout
