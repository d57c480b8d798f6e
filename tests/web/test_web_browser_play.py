"""Human play in Chromium (issue 26, defects 3 and 5): the drive keys steer the robot
whatever has focus (the seed field after Enter, the robot's-eye box, the pace menu), and
a game pauses, recording why in its demonstration, when the person leaves it (another
tab of the app, the browser tab hidden, the window's focus lost). Skipped where
/usr/bin/chromium is missing, as test_web_browser.py."""

from __future__ import annotations

import json

import pytest
from web_helpers import CHROMIUM

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not CHROMIUM.exists(), reason=f"browser tests need Chromium at {CHROMIUM}"),
]

STEPS = "Number(document.getElementById('play-info').dataset.steps)"
DONE = "document.getElementById('play-info').dataset.done === 'true'"


def _setup(page, steps=24, rate="10"):
    page.click("nav button[data-tab=play]")
    page.select_option("#play-opp", "idle")
    page.select_option("#play-mate", "idle")
    page.fill("#play-steps", str(steps))
    page.select_option("#play-rate", rate)


def _demo(demos):
    (path,) = demos.glob("demo-*.jsonl")
    return [json.loads(x) for x in path.read_text().splitlines()]


def _commands(demos):
    return [x["command"] for x in _demo(demos) if x["type"] == "step"]


def _driven_from_first_press_on(commands, expected):
    """Every command from the first non-zero one on is ``expected`` (the key held)."""
    first = next(k for k, c in enumerate(commands) if c != [0.0, 0.0])
    return all(c == expected for c in commands[first:])


def _hold_until_done(page, key):
    page.wait_for_function(f"{STEPS} >= 2", timeout=60000)
    page.keyboard.down(key)
    page.wait_for_function(DONE, timeout=60000)
    page.keyboard.up(key)


def test_keys_drive_after_enter_in_the_seed_field(page, demos):
    _setup(page)
    page.fill("#play-seed", "5")
    page.press("#play-seed", "Enter")  # starts the game from the seed field
    _hold_until_done(page, "ArrowUp")
    assert page.input_value("#play-seed") == "5"  # the arrows did not change the seed
    commands = _commands(demos)
    assert len(commands) == 24 and _driven_from_first_press_on(commands, [1.0, 1.0])
    assert _demo(demos)[0]["seed"] == 5


def test_keys_drive_after_ticking_the_robots_eye(page, demos):
    _setup(page)
    page.click("#play-start")
    page.wait_for_function(f"{STEPS} >= 1", timeout=60000)
    page.click("#play-eye")  # the box has focus now
    assert page.is_checked("#play-eye")
    _hold_until_done(page, "KeyW")
    commands = _commands(demos)
    assert len(commands) == 24 and _driven_from_first_press_on(commands, [1.0, 1.0])


def test_keys_drive_after_changing_the_pace(page, demos):
    _setup(page, rate="6")
    page.click("#play-start")
    page.wait_for_function(f"{STEPS} >= 1", timeout=60000)
    page.select_option("#play-rate", "10")  # the menu has focus now
    page.focus("#play-rate")
    _hold_until_done(page, "ArrowLeft")
    assert page.input_value("#play-rate") == "10"  # the arrow did not change the pace
    commands = _commands(demos)
    turned = [c for c in commands if c != [0.0, 0.0]]
    assert turned and all(c[0] < c[1] for c in turned)  # left: the right wheel faster
    assert _driven_from_first_press_on(commands, turned[0])


def _paused_then_resumed(page, demos, leave, reason):
    _setup(page, steps=200, rate="10")
    page.click("#play-start")
    page.wait_for_function(f"{STEPS} >= 2", timeout=60000)
    leave()
    page.wait_for_function(f"document.getElementById('play-paused').dataset.paused === '{reason}'")
    at = page.evaluate(STEPS)
    page.wait_for_timeout(800)  # eight steps at 10 /s, were the game going on
    lines = _demo(demos)
    steps = [x for x in lines if x["type"] == "step"]
    assert page.evaluate(STEPS) == at and len(steps) == at  # it stood still
    assert lines[-1] == {"type": "pause", "t": at, "reason": reason}
    return at


def test_another_tab_of_the_app_pauses_the_game_and_resume_goes_on(page, demos):
    at = _paused_then_resumed(page, demos, lambda: page.click("nav button[data-tab=runs]"), "tab")
    page.click("nav button[data-tab=play]")
    page.click("#play-pause")  # "resume"
    page.wait_for_function(f"{STEPS} >= {at + 3}", timeout=30000)
    kinds = [x["type"] for x in _demo(demos)]
    assert kinds[at + 1 : at + 4] == ["pause", "resume", "step"]


def test_a_hidden_browser_tab_pauses_the_game(page, demos):
    def hide():
        page.evaluate("""() => { Object.defineProperty(document, 'hidden',
            { value: true, configurable: true });
            document.dispatchEvent(new Event('visibilitychange')); }""")

    _paused_then_resumed(page, demos, hide, "hidden")


def test_the_window_losing_focus_pauses_the_game(page, demos):
    _paused_then_resumed(
        page, demos, lambda: page.evaluate("window.dispatchEvent(new Event('blur'))"), "blur"
    )
