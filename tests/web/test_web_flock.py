"""The browser app replays and plays the flocking task (dissertation 7.3.3; docs/web.md
"Tasks", docs/tasks.md "Flocking"): all eight robots, no goals, the gathering radius in the
JSON; a human drives one robot of a team of four; the canvas draws and names every robot
and a circle of the gathering radius round each team's centroid. The API cases need no
browser; the canvas case drives Debian's Chromium."""

from __future__ import annotations

import json

import numpy as np
import pytest
from web_helpers import CHROMIUM, local_client

from evbots.tasks import get_task
from evbots.web.human import robot_controllers
from evbots.web.replay import task_json

R = get_task("flock").robots_per_team
RADIUS = get_task("flock").gather_radius


@pytest.fixture
def app_client(web_run, demos):
    from evbots.web import create_app

    return local_client(create_app([web_run], demos))


def test_the_flock_task_json_names_its_team_size_radius_and_no_goals():
    assert (R, RADIUS) == (4, 12.0)
    assert task_json("flock") == {"task": "flock", "extra_inputs": None,
                                  "robots_per_team": R, "gather_radius": RADIUS,
                                  "no_goals": True}
    assert "no_goals" not in task_json("forage") and "gather_radius" not in task_json("sound")


def test_the_person_drives_one_robot_and_its_team_and_the_other_run_controllers():
    assert robot_controllers(4, 0).tolist() == [[0, 2, 1, 2]]  # as before flocking
    assert robot_controllers(4, 1).tolist() == [[2, 0, 2, 1]]
    assert robot_controllers(8, 0).tolist() == [[0, 2, 1, 2, 1, 2, 1, 2]]
    assert robot_controllers(8, 1).tolist() == [[2, 0, 2, 1, 2, 1, 2, 1]]


def test_a_flock_replay_carries_eight_robots_no_goals_and_the_radius(app_client):
    from evbots.controllers import CONTROLLERS
    from evbots.game.engine import play_matches
    from evbots.game.types import GameOptions
    from evbots.worlds import load_world, random_placement

    assert "flock" in app_client.get("/api/sources").json()["tasks"]
    r = app_client.get("/api/replay", params={"red": "flocker", "green": "kb",
                                              "world": "test1", "seed": "4",
                                              "max_steps": "60", "task": "flock"})
    assert r.status_code == 200, r.text
    rec = r.json()
    assert rec["task"] == "flock" and rec["no_goals"] is True and rec["goals"] == []
    assert rec["gather_radius"] == RADIUS and rec["robots_per_team"] == R
    assert {len(frame) for frame in rec["poses"]} == {2 * R}
    assert {len(step) for step in rec["inputs"]} == {2 * R}
    assert {len(step) for step in rec["commands"]} == {2 * R}
    world = load_world("test1")
    p = random_placement(world, np.random.default_rng(4))
    out = play_matches(world, p.robots[None], p.goals[None],
                       [CONTROLLERS["flocker"], CONTROLLERS["kb"]], np.array([0]),
                       np.array([1]), 60, np.array([4], dtype=np.uint64),
                       GameOptions(task="flock"), record=True)
    assert rec["steps"] == int(out.results.steps[0])
    assert rec["poses"][-1] == np.round(out.record.poses[0, rec["steps"]], 3).tolist()


def test_a_human_flock_game_steps_and_ends(app_client, demos):
    r = app_client.post("/api/human/new", json={"task": "flock", "world": "test1",
                                                "team": "green", "teammate": "flocker",
                                                "opponent": "flocker", "seed": 2,
                                                "max_steps": 6})
    assert r.status_code == 200, r.text
    game = r.json()
    assert game["task"] == "flock" and game["goals"] == [] and game["robot"] == 1
    assert game["gather_radius"] == RADIUS and len(game["poses"]) == 2 * R
    assert len(game["inputs"]) == 150
    state, first = game, game["poses"]
    while not state["done"]:
        state = app_client.post(f"/api/human/{game['game']}/step",
                                json={"left": 0.0, "right": 0.0}).json()
        assert len(state["poses"]) == 2 * R
    assert state["steps"] <= 6 and state["finished"]["type"] == "outcome"
    assert state["poses"][1][:2] == pytest.approx(first[1][:2], abs=1e-3)  # the person idled
    assert any(a[:2] != b[:2] for a, b in zip(state["poses"], first, strict=True))
    lines = (demos / game["demo"]).read_text().splitlines()
    assert json.loads(lines[0])["task"] == "flock"
    assert json.loads(lines[-1])["type"] == "outcome"
    assert sum(json.loads(x)["type"] == "step" for x in lines) == state["steps"]


#: Per robot at frame t: [its name in the canvas' dataset, whether the pixel half a radius
#: behind its centre has its team's colour]; and each team's gathering circle: [radius in
#: pixels, pixels on the circle that differ from a drawing without it, of 72].
_FRAME = """(t) => {
  const g = Replay.game, k = Replay.selected;
  Replay.t = t; Replay.show();
  const c = document.getElementById("replay-canvas"), W = c.width, H = c.height, v = Replay.view;
  const real = c.getContext("2d").getImageData(0, 0, W, H).data;
  const ref = document.createElement("canvas"); ref.width = W; ref.height = H;
  const inputs = g.inputs[Math.min(t, g.steps - 1)][k];
  drawScene(ref, g.world, g.goals, g.poses, t, { selected: k, inputs, extra: g.extra_inputs });
  const bare = ref.getContext("2d").getImageData(0, 0, W, H).data;
  const px = (d, x, y) => {
    const i = 4 * (Math.round(y) * W + Math.round(x)); return [d[i], d[i + 1], d[i + 2]];
  };
  const colours = [[0xd3, 0x2f, 0x2f], [0x2e, 0x7d, 0x32]];
  const names = JSON.parse(c.dataset.robots);
  const robots = g.poses[t].map((p, r) => {
    const b = 0.5 * g.world.robot_radius;
    const q = px(real, v.X(p[0] - b * Math.cos(p[2])), v.Y(p[1] - b * Math.sin(p[2])));
    return [names[r], q.every((x, i) => x === colours[r % 2][i])];
  });
  const circles = JSON.parse(c.dataset.gathering).map(([cx, cy, rad]) => {
    let differ = 0;
    for (let a = 0; a < 72; a++) {
      const x = cx + rad * Math.cos(a * Math.PI / 36), y = cy + rad * Math.sin(a * Math.PI / 36);
      if (x < 0 || y < 0 || x >= W || y >= H) continue;
      const p = px(real, x, y), q = px(bare, x, y);
      if (p.some((u, i) => u !== q[i])) differ++;
    }
    return [rad / v.s, differ];
  });
  return { robots, circles, options: document.getElementById("rp-robot").options.length };
}"""


@pytest.mark.slow
@pytest.mark.skipif(not CHROMIUM.exists(), reason=f"browser tests need Chromium at {CHROMIUM}")
def test_a_flock_replay_draws_eight_named_robots_and_two_gathering_circles(page):
    page.wait_for_function("document.querySelectorAll('#replay-red option').length > 0")
    page.evaluate("location.hash = "
                  "'#replay?red=flocker&green=flocker&world=test1&seed=4&max_steps=40&task=flock'")
    page.wait_for_function("Replay.game && Replay.game.task === 'flock'", timeout=120000)
    page.evaluate("Replay.pause()")
    frame = page.evaluate(_FRAME, 0)
    names = [f"{team}{i}" for i in range(R) for team in ("red", "green")]
    assert [name for name, _ in frame["robots"]] == names
    assert all(coloured for _, coloured in frame["robots"])
    assert frame["options"] == 2 * R
    assert [rad for rad, _ in frame["circles"]] == pytest.approx([RADIUS, RADIUS])
    assert all(differ >= 20 for _, differ in frame["circles"])  # a dashed ring is drawn
    page.select_option("#rp-robot", "7")
    assert page.evaluate("Replay.selected") == 7


@pytest.mark.parametrize("team", ["red", "green"])
def test_a_human_standing_still_in_a_flock_game_plays_the_engines_game_of_idle(app_client,
                                                                              team):
    """The person's zero commands beside idle teammates are the flock game play_matches
    plays between idle and flocker: all eight robots, one set of rules."""
    from evbots.controllers import CONTROLLERS
    from evbots.game.single import play_one
    from evbots.game.types import GameOptions
    from evbots.worlds import load_world

    new = app_client.post("/api/human/new", json={"task": "flock", "world": "test1",
                                                  "team": team, "teammate": "idle",
                                                  "opponent": "flocker", "seed": 3,
                                                  "max_steps": 40}).json()
    states = [new]
    while not states[-1]["done"]:
        states.append(app_client.post(f"/api/human/{new['game']}/step",
                                      json={"left": 0.0, "right": 0.0}).json())
    teams = [CONTROLLERS["idle"], CONTROLLERS["flocker"]]
    if team == "green":
        teams.reverse()
    ref = play_one(load_world("test1"), *teams, seed=3, max_steps=40,
                   options=GameOptions(task="flock"))
    poses = np.array([s["poses"] for s in states])
    assert poses.shape[1] == 2 * R and len(states) - 1 == ref.steps
    np.testing.assert_allclose(poses, ref.record.poses[0, : ref.steps + 1], atol=1e-3)


@pytest.mark.slow
@pytest.mark.skipif(not CHROMIUM.exists(), reason=f"browser tests need Chromium at {CHROMIUM}")
def test_the_play_page_plays_a_flock_game_drawing_eight_robots_and_the_circles(page):
    page.click("nav button[data-tab=play]")
    page.wait_for_function("document.querySelectorAll('#play-opp option').length > 0")
    page.select_option("#play-task", "flock")
    page.wait_for_function("[...document.querySelectorAll('#play-opp option')]"
                           ".some(o => o.value === 'flocker')")
    page.select_option("#play-mate", "flocker")
    page.select_option("#play-opp", "flocker")
    page.select_option("#play-world", "test1")
    page.fill("#play-steps", "5")
    page.click("#play-start")
    page.wait_for_function("document.getElementById('play-info').dataset.done === 'true'",
                           timeout=60000)
    assert page.evaluate("Play.game.task") == "flock" and page.evaluate("Play.game.goals") == []
    canvas = "document.getElementById('play-canvas').dataset"
    assert len(page.evaluate(f"JSON.parse({canvas}.robots)")) == 2 * R
    assert len(page.evaluate(f"JSON.parse({canvas}.gathering)")) == 2
    assert "Game over" in page.inner_text("#play-info")
