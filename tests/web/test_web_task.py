"""The browser app plays a task (docs/tasks.md, docs/web.md): the sound task's controllers,
replays and human games; Capture the Flag's answers unchanged."""

from __future__ import annotations

import json

import numpy as np
import pytest
from web_helpers import local_client, make_run


@pytest.fixture(scope="module")
def sound_run(tmp_path_factory):
    """A finished 2-generation run of the sound task (154-input networks)."""
    return make_run(tmp_path_factory.mktemp("web") / "sound_run", 2, task="sound")


@pytest.fixture
def app_client(web_run, sound_run, demos):
    from evbots.web import create_app

    return local_client(create_app([web_run, sound_run], demos))


def _error(r, status):
    assert r.status_code == status, r.text
    body = r.json()
    assert set(body) == {"error"} and "\n" not in body["error"]
    return body["error"]


def _names(src):
    return [c["name"] for c in src["controllers"]]


def test_the_controllers_offered_depend_on_the_task(app_client):
    ctf = app_client.get("/api/sources").json()
    sound = app_client.get("/api/sources", params={"task": "sound"}).json()
    assert ctf["tasks"] == ["ctf", "sound", "forage", "flock", "ctf-stall", "ctf-trail"]
    assert ctf["task"] == "ctf"
    assert "sound-homer" not in _names(ctf) and "run:0" in _names(ctf)
    assert "run:1" not in _names(ctf)  # the sound run plays only the sound task
    assert "sound-homer" in _names(sound) and "run:1" in _names(sound)
    assert "run:0" not in _names(sound) and "kb" in _names(sound)
    assert [r["id"] for r in sound["runs"]] == ["0", "1"]  # every run is listed
    assert sound["runs"][1]["task"] == "sound" and "task" not in sound["runs"][0]
    flock = app_client.get("/api/sources", params={"task": "flock"}).json()
    assert "flocker" in _names(flock) and "run:0" not in _names(flock)
    assert "unknown task 'swarm'" in _error(
        app_client.get("/api/sources", params={"task": "swarm"}), 400)


def test_a_sound_replay_plays_the_sound_game_with_154_inputs(app_client, sound_run):
    from evbots.controllers import CONTROLLERS
    from evbots.evaluation.controller_spec import parse_controller
    from evbots.game.engine import play_matches
    from evbots.game.types import GameOptions
    from evbots.worlds import load_world, random_placement

    r = app_client.get("/api/replay", params={"red": "sound-homer", "green": "run:1",
                                              "world": "test1", "seed": "5",
                                              "max_steps": "120", "task": "sound"})
    assert r.status_code == 200, r.text
    rec = r.json()
    assert rec["task"] == "sound" and rec["green"] == "run:1@1"
    assert rec["sound_rings"] == [12.0, 24.0, 48.0]  # drawn round the goals (80/50/20 %)
    assert {len(row[0]) for row in rec["inputs"]} == {154}
    world = load_world("test1")
    p = random_placement(world, np.random.default_rng(5))
    net = parse_controller(f"{sound_run}@1:fittest").resolve(n_inputs=154)
    out = play_matches(world, p.robots[None], p.goals[None], [CONTROLLERS["sound-homer"], net],
                       np.array([0]), np.array([1]), 120, np.array([5], dtype=np.uint64),
                       GameOptions(task="sound")).results
    assert rec["steps"] == int(out.steps[0])
    assert rec["winner"] == ({0: "red", 1: "green"}.get(int(out.winner[0])))


def test_a_forage_replay_plays_the_forage_game_with_its_food_and_180_inputs(app_client):
    from evbots.controllers import CONTROLLERS
    from evbots.game.engine import play_matches
    from evbots.game.types import GameOptions
    from evbots.worlds import load_world, random_placement

    forage = app_client.get("/api/sources", params={"task": "forage"}).json()
    assert "forager" in _names(forage) and "sound-homer" not in _names(forage)
    assert "kb" in _names(forage) and "run:0" not in _names(forage)
    r = app_client.get("/api/replay", params={"red": "forager", "green": "kb",
                                              "world": "test1", "seed": "5",
                                              "max_steps": "300", "task": "forage"})
    assert r.status_code == 200, r.text
    rec = r.json()
    assert rec["task"] == "forage" and {len(row[0]) for row in rec["inputs"]} == {180}
    assert "sound_rings" not in rec
    world = load_world("test1")
    p = random_placement(world, np.random.default_rng(5))
    out = play_matches(world, p.robots[None], p.goals[None],
                       [CONTROLLERS["forager"], CONTROLLERS["kb"]], np.array([0]),
                       np.array([1]), 300, np.array([5], dtype=np.uint64),
                       GameOptions(task="forage")).results
    assert rec["steps"] == int(out.steps[0])
    assert rec["food"] == np.round(out.food[0], 3).tolist() and len(rec["food"]) == 10
    assert rec["food_eaten_at"] == out.food_eaten_at[0].tolist()
    assert sum(1 for s in rec["food_eaten_at"] if s > 0) == int(out.food_eaten.sum()) > 0
    assert "forager" not in _names(app_client.get("/api/sources").json())


def test_a_stall_replay_plays_the_engines_game_with_151_inputs_the_last_the_stall(app_client):
    from evbots.controllers import CONTROLLERS
    from evbots.game.engine import play_matches
    from evbots.game.types import GameOptions
    from evbots.worlds import load_world, random_placement

    stall = app_client.get("/api/sources", params={"task": "ctf-stall"}).json()
    assert "kb" in _names(stall) and "run:0" not in _names(stall)  # 150-input networks
    r = app_client.get("/api/replay", params={"red": "kb", "green": "wanderer",
                                              "world": "test1", "seed": "5",
                                              "max_steps": "120", "task": "ctf-stall"})
    assert r.status_code == 200, r.text
    rec = r.json()
    assert rec["task"] == "ctf-stall"
    assert rec["extra_inputs"] == {"kind": "stall", "start": 150, "labels": ["stall"]}
    world = load_world("test1")
    p = random_placement(world, np.random.default_rng(5))
    out = play_matches(world, p.robots[None], p.goals[None],
                       [CONTROLLERS["kb"], CONTROLLERS["wanderer"]], np.array([0]),
                       np.array([1]), 120, np.array([5], dtype=np.uint64),
                       GameOptions(task="ctf-stall"), record=True, record_inputs=True)
    assert rec["steps"] == int(out.results.steps[0])
    steps = int(out.results.steps[0])
    np.testing.assert_allclose(np.array(rec["inputs"])[..., 150],
                               out.record.inputs[0, :steps, :, 150])


def test_a_ctf_replay_is_what_it_was_and_names_no_task(app_client):
    params = {"red": "kb", "green": "run:0", "world": "test1", "seed": "3",
              "max_steps": "60"}
    plain = app_client.get("/api/replay", params=params)
    named = app_client.get("/api/replay", params={**params, "task": "ctf"})
    assert plain.status_code == 200 and plain.content == named.content
    rec = plain.json()
    assert "task" not in rec and {len(row[0]) for row in rec["inputs"]} == {150}
    assert "sound_rings" not in rec


def test_a_controller_that_cannot_play_the_task_is_refused_in_one_line(app_client):
    base = {"world": "test1", "seed": "1", "max_steps": "20"}
    msg = _error(app_client.get("/api/replay", params={**base, "red": "run:0",
                                                       "task": "sound"}), 400)
    assert "takes 150 inputs, a robot has 154" in msg
    msg = _error(app_client.get("/api/replay", params={**base, "red": "run:1"}), 400)
    assert "takes 154 inputs, a robot has 150" in msg
    msg = _error(app_client.get("/api/replay", params={**base, "red": "sound-homer"}), 404)
    assert "unknown controller 'sound-homer'" in msg
    msg = _error(app_client.get("/api/replay", params={**base, "red": "run:1",
                                                       "task": "flock"}), 400)
    assert "takes 154 inputs, a robot has 150" in msg


def test_a_human_game_of_the_sound_task_senses_sound_and_records_its_task(app_client, demos):
    r = app_client.post("/api/human/new", json={"task": "sound", "world": "test1",
                                                "teammate": "idle",
                                                "opponent": "sound-homer", "seed": 2,
                                                "max_steps": 30})
    assert r.status_code == 200, r.text
    game = r.json()
    assert game["task"] == "sound" and len(game["inputs"]) == 154
    assert game["sound_rings"] == [12.0, 24.0, 48.0]
    assert 0.0 < max(game["inputs"][150:]) <= 1.0  # the goals are heard
    step = app_client.post(f"/api/human/{game['game']}/step",
                           json={"left": 1.0, "right": 1.0}).json()
    assert step["steps"] == 1 and len(step["inputs"]) == 154
    header = json.loads((demos / game["demo"]).read_text().splitlines()[0])
    assert header["task"] == "sound" and header["opponent"] == "sound-homer"
    ctf = app_client.post("/api/human/new", json={"world": "test1", "opponent": "kb",
                                                  "seed": 2, "max_steps": 30}).json()
    assert "task" not in ctf and len(ctf["inputs"]) == 150 and "sound_rings" not in ctf
    assert "task" not in json.loads((demos / ctf["demo"]).read_text().splitlines()[0])
    forage = app_client.post("/api/human/new", json={"task": "forage", "world": "test1",
                                                     "teammate": "forager",
                                                     "opponent": "forager", "seed": 2,
                                                     "max_steps": 30}).json()
    assert forage["task"] == "forage" and len(forage["inputs"]) == 180
    assert "sound_rings" not in forage
    assert len(forage["food"]) == 10 and "food" not in ctf  # every item, drawn
    assert forage["food_eaten_at"] == [0] * 10  # none eaten yet: all drawn filled


def _options(page, select):
    return page.evaluate(f"[...document.querySelectorAll('{select} option')].map(o => o.value)")


#: Pixels of the replay canvas that change when its frame is drawn without the sound rings.
_RINGS_DIFFER = """(() => {
  const c = document.getElementById("replay-canvas"), ctx = c.getContext("2d");
  const grab = () => ctx.getImageData(0, 0, c.width, c.height).data;
  Replay.show(); const withRings = grab(), rings = Replay.game.sound_rings;
  delete Replay.game.sound_rings; Replay.show(); const without = grab();
  Replay.game.sound_rings = rings; Replay.show();
  let n = 0;
  for (let i = 0; i < withRings.length; i += 4) if (withRings[i] !== without[i]) n++;
  return n;
})()"""


@pytest.mark.slow
def test_the_pages_task_selector_offers_the_tasks_controllers_and_plays_it(page):
    page.click("nav button[data-tab=replay]")
    page.wait_for_function("document.querySelectorAll('#replay-red option').length > 0")
    assert _options(page, "#replay-task") == ["ctf", "sound", "forage", "flock", "ctf-stall",
                                              "ctf-trail"]
    assert "sound-homer" not in _options(page, "#replay-red")
    page.select_option("#replay-task", "sound")
    page.wait_for_function("[...document.querySelectorAll('#replay-red option')]"
                           ".some(o => o.value === 'sound-homer')")
    assert "run:0" not in _options(page, "#replay-red")  # the served run is a ctf run
    page.select_option("#replay-red", "sound-homer")
    page.select_option("#replay-green", "random")
    page.select_option("#replay-world", "test1")
    page.fill("#replay-steps", "40")
    page.click("#replay-load")
    page.wait_for_function("Replay.game && Replay.game.task === 'sound'", timeout=60000)
    assert page.evaluate("Replay.game.inputs[0][0].length") == 154
    # the canvas rings the sounding goals: drawn without them, the frame differs
    assert page.evaluate(_RINGS_DIFFER) > 500
    assert "task=sound" in page.evaluate("location.hash")
    page.click("nav button[data-tab=play]")
    assert "sound-homer" not in _options(page, "#play-opp")  # each form has its own task
    page.select_option("#play-task", "sound")
    page.wait_for_function("[...document.querySelectorAll('#play-opp option')]"
                           ".some(o => o.value === 'sound-homer')")
