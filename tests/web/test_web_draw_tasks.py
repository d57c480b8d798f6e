"""The browser app draws every task (docs/web.md "Tasks", docs/tasks.md): eaten food items
hollow, the strip's and the robot's eye's extra inputs (the food block, the four sound
readings) labelled, and a Capture the Flag canvas pixel for pixel the canvas of before
(the drawing code of main at e5b0814, kept in tests/web/fixtures/draw_before_tasks.js).
The API cases need no browser; the canvas cases drive Debian's Chromium."""

from __future__ import annotations

from pathlib import Path

import pytest
from web_helpers import CHROMIUM, local_client

from evbots.web.replay import SOUND_LABELS, TRAIL_LABELS, extra_inputs_json, task_json

BEFORE = Path(__file__).parent / "fixtures" / "draw_before_tasks.js"
TYPES = ["wall", "own robots", "opponent robots", "own goal", "opponent goal"]


def in_chromium(test):
    """A canvas case: marked slow, skipped (saying how to install it) without Chromium."""
    skip = pytest.mark.skipif(not CHROMIUM.exists(),
                              reason=f"browser tests need Chromium at {CHROMIUM}: install "
                                     "it with `apt-get install chromium` (Debian/Ubuntu)")
    return pytest.mark.slow(skip(test))


def test_the_task_json_gives_the_extra_inputs_layout_and_ctf_gives_nothing():
    assert task_json("ctf") == {} and extra_inputs_json("ctf") is None
    assert task_json("sound") == {
        "task": "sound", "sound_rings": [12.0, 24.0, 48.0],
        "extra_inputs": {"kind": "sound", "start": 150, "labels": list(SOUND_LABELS)}}
    assert task_json("forage") == {
        "task": "forage", "food_radius": 1.0,
        "extra_inputs": {"kind": "food", "start": 150, "labels": ["food"]}}
    assert task_json("ctf-stall") == {
        "task": "ctf-stall",
        "extra_inputs": {"kind": "stall", "start": 150, "labels": ["stall"]}}
    assert task_json("ctf-trail") == {
        "task": "ctf-trail",
        "extra_inputs": {"kind": "trail", "start": 150, "labels": list(TRAIL_LABELS),
                         "stall": 153}}


def test_a_forage_human_games_state_carries_every_item_and_when_it_was_eaten(web_run, demos):
    from evbots.web import create_app

    client = local_client(create_app([web_run], demos))
    game = client.post("/api/human/new", json={"task": "forage", "world": "test1",
                                               "teammate": "forager", "opponent": "forager",
                                               "seed": 2, "max_steps": 200}).json()
    assert game["extra_inputs"]["kind"] == "food" and game["food_radius"] == 1.0
    assert len(game["food"]) == 10 and game["food_eaten_at"] == [0] * 10
    state = game
    while not state["done"] and not any(state["food_eaten_at"]):
        state = client.post(f"/api/human/{game['game']}/step",
                            json={"left": 0.0, "right": 0.0}).json()
    assert len(state["food"]) == 10 and state["food"] == game["food"]  # eaten ones stay
    eaten = [s for s in state["food_eaten_at"] if s > 0]
    assert eaten and set(eaten) == {state["steps"]}  # eaten in the step just played
    ctf = client.post("/api/human/new", json={"world": "test1", "opponent": "kb",
                                              "seed": 2, "max_steps": 30}).json()
    assert not {"food", "food_eaten_at", "extra_inputs", "food_radius"} & set(ctf)


def _load(page, query: str, task: str) -> None:
    page.wait_for_function("document.querySelectorAll('#replay-red option').length > 0")
    page.evaluate(f"location.hash = '#replay?{query}'")
    page.wait_for_function(f"Replay.game && (Replay.game.task || 'ctf') === '{task}'",
                           timeout=60000)
    page.evaluate("Replay.pause()")


#: Per food item at frame t: [eaten by t, the real canvas's centre pixel differs from a
#: drawing without any food, pixels around the item that differ]; items under a robot
#: are left out (null).
_ITEMS = """(t) => {
  const g = Replay.game, k = Replay.selected;
  Replay.t = t; Replay.show();
  const c = document.getElementById("replay-canvas"), W = c.width, H = c.height;
  const real = c.getContext("2d").getImageData(0, 0, W, H).data;
  const ref = document.createElement("canvas"); ref.width = W; ref.height = H;
  const inputs = g.steps ? g.inputs[Math.min(t, g.steps - 1)][k] : null;
  drawScene(ref, g.world, g.goals, g.poses, t,
            { selected: k, inputs, soundRings: g.sound_rings, extra: g.extra_inputs });
  const bare = ref.getContext("2d").getImageData(0, 0, W, H).data, v = Replay.view;
  const px = (d, x, y) => {
    const i = 4 * (Math.round(y) * W + Math.round(x)); return [d[i], d[i + 1], d[i + 2]];
  };
  const near = (f) => g.poses[t].some((p) => Math.hypot(p[0] - f[0], p[1] - f[1])
                                       < g.world.robot_radius + g.food_radius + 1);
  const same = (a, b) => a[0] === b[0] && a[1] === b[1] && a[2] === b[2];
  const rr = (g.food_radius + 1) * v.s + 3;
  return g.food.map((f, i) => {
    const cx = v.X(f[0]), cy = v.Y(f[1]);
    if (near(f)) return null;
    let around = 0;
    for (let y = Math.floor(cy - rr); y <= cy + rr; y++)
      for (let x = Math.floor(cx - rr); x <= cx + rr; x++)
        if (!same(px(real, x, y), px(bare, x, y))) around++;
    const eaten = g.food_eaten_at[i] > 0 && g.food_eaten_at[i] <= t;
    return [eaten, !same(px(real, cx, cy), px(bare, cx, cy)), around];
  });
}"""


@in_chromium
def test_a_forage_replay_draws_items_filled_until_eaten_then_hollow(page):
    _load(page, "red=forager&green=kb&world=test1&seed=5&max_steps=300&task=forage", "forage")
    steps = page.evaluate("Replay.game.steps")
    first = [x for x in page.evaluate(_ITEMS, 0) if x is not None]
    assert first and all(not eaten and centre for eaten, centre, _ in first)  # all filled
    last = [x for x in page.evaluate(_ITEMS, steps) if x is not None]
    eaten = [x for x in last if x[0]]
    uneaten = [x for x in last if not x[0]]
    assert eaten and uneaten
    assert all(centre for _, centre, _ in uneaten)          # filled: the centre is brown
    for _, centre, around in eaten:                         # hollow: a ring, not the centre
        assert not centre and around >= 12


#: The strip's cell (row, group) colour, and its rows' names.
_CELL = """([row, g]) => {
  const c = document.getElementById("replay-strip"), rows = JSON.parse(c.dataset.rows);
  const L = 110, G = Replay.game.world.n_groups;
  const cw = (c.width - L) / G, ch = c.height / rows.length;
  const d = c.getContext("2d").getImageData(Math.floor(L + g * cw + cw / 2),
                                            Math.floor(row * ch + ch / 2), 1, 1).data;
  return [d[0], d[1], d[2]];
}"""
EMPTY_CELL = [236, 239, 241]  # #eceff1
_ROWS = "JSON.parse(document.getElementById('replay-strip').dataset.rows)"


@in_chromium
def test_a_forage_strip_has_a_labelled_food_row_lit_where_food_is_seen(page):
    _load(page, "red=forager&green=kb&world=test1&seed=5&max_steps=300&task=forage", "forage")
    # the first frame where a robot sees food, the robot and a group it sees food in
    t, k, g = page.evaluate("""(() => { const inp = Replay.game.inputs;
      for (let t = 0; t < inp.length; t++) for (let k = 0; k < 4; k++)
        for (let g = 0; g < 30; g++) if (inp[t][k][150 + g] < 0.6) return [t, k, g];
      return [-1, -1, -1]; })()""")
    assert t >= 0
    page.evaluate(f"Replay.selected = {k}; Replay.t = {t}; Replay.show()")
    assert page.evaluate(_ROWS) == TYPES + ["food"]
    assert page.evaluate(_CELL, [5, g]) != EMPTY_CELL
    unseen = page.evaluate(f"Replay.game.inputs[{t}][{k}].slice(150).findIndex((r) => r === 1)")
    assert page.evaluate(_CELL, [5, unseen]) == EMPTY_CELL


@in_chromium
def test_a_sound_strip_has_a_labelled_row_of_the_four_readings(page):
    _load(page, "red=sound-homer&green=random&world=test1&seed=3&max_steps=40&task=sound",
          "sound")
    page.evaluate("Replay.selected = 0; Replay.t = 0; Replay.show()")
    assert page.evaluate(_ROWS) == TYPES + ["sound"]
    assert page.evaluate("JSON.parse(document.getElementById('replay-strip').dataset.sound)") \
        == list(SOUND_LABELS)
    loud = page.evaluate("Replay.game.inputs[0][0].slice(150)")
    assert len(loud) == 4 and max(loud) > 0.1
    # each cell filled from its bottom as loud as its reading: the bottom pixel of a loud
    # cell is its goal's colour (own goal for the left two, robot 0 is red)
    bottom = """(i) => { const c = document.getElementById("replay-strip"), ch = c.height / 6;
      const cw = (c.width - 110) / 4, d = c.getContext("2d").getImageData(
        Math.floor(110 + i * cw + cw - 6), Math.floor(6 * ch - 3), 1, 1).data;
      return [d[0], d[1], d[2]]; }"""
    goal = {0: [239, 154, 154], 1: [165, 214, 167]}  # GOAL_COLOURS, red then green
    for i, a in enumerate(loud):
        colour = goal[0 if i < 2 else 1]
        assert (page.evaluate(bottom, i) == colour) == (a * 23 >= 3), (i, a)


_EYE = """([n, set, extra]) => {
  const c = document.getElementById("play-eyeview"), inputs = new Array(n).fill(1);
  if (n === 154) inputs.fill(0, 150);  // silence
  for (const [i, v] of set) inputs[i] = v;
  drawEye(c, inputs, 0, 30, extra);
  const at = (x, y) => {
    const d = c.getContext("2d").getImageData(x, y, 1, 1).data; return [d[0], d[1], d[2]];
  };
  const meter = c.height - 4 - c.height / 4 + 5;  // near the top of the sound meters
  return { labels: JSON.parse(c.dataset.extra),
           at: [at(Math.floor(10.5 * c.width / 30), c.height / 2), at(13, meter), at(31, meter)] };
}"""


@in_chromium
def test_the_robots_eye_draws_the_food_as_a_sixth_bar_and_the_sound_as_meters(page):
    page.wait_for_function("typeof drawEye === 'function'")
    food = page.evaluate(_EYE, [180, [[160, 0.2]], task_json("forage")["extra_inputs"]])
    assert food["labels"] == ["food"] and food["at"][0] == [141, 110, 99]  # FOOD_COLOUR
    ctf = page.evaluate(_EYE, [150, [], None])
    assert ctf["labels"] == [] and ctf["at"][0] == [215, 204, 200]  # the ground, no bar
    sound = page.evaluate(_EYE, [154, [[150, 1.0], [151, 0.5]], task_json("sound")["extra_inputs"]])
    assert sound["labels"] == list(SOUND_LABELS)
    assert sound["at"][1] == [239, 154, 154]   # own goal, left mic: full, the own goal's colour
    assert sound["at"][2] == [215, 204, 200]   # opponent goal, left mic: silent, empty


@in_chromium
def test_a_stall_strip_and_eye_show_when_the_last_move_was_blocked(page):
    # kb driven by wanderer's shoves: the first frame where robot 0's stall input is 1.0
    _load(page, "red=wanderer&green=kb&world=test1&seed=5&max_steps=200&task=ctf-stall",
          "ctf-stall")
    t = page.evaluate("""Replay.game.inputs.findIndex((step) => step[0][150] === 1)""")
    free = page.evaluate("""Replay.game.inputs.findIndex((step) => step[0][150] === 0)""")
    assert t >= 0 and free >= 0
    stall_cell = """(t) => { Replay.selected = 0; Replay.t = t; Replay.show();
      const c = document.getElementById("replay-strip"), ch = c.height / 6;
      const d = c.getContext("2d").getImageData(c.width - 20, Math.floor(5.5 * ch), 1, 1).data;
      return [d[0], d[1], d[2]]; }"""
    assert page.evaluate(_ROWS) == TYPES + ["stall"]
    assert page.evaluate(stall_cell, t) == [198, 40, 40]      # STALL_COLOUR: blocked
    assert page.evaluate(stall_cell, free) == EMPTY_CELL     # not blocked
    frame = """(v) => { const c = document.getElementById("play-eyeview");
      const inputs = new Array(151).fill(1); inputs[150] = v;
      drawEye(c, inputs, 0, 30, {kind: "stall", start: 150, labels: ["stall"]});
      const d = c.getContext("2d").getImageData(3, Math.floor(c.height / 4), 1, 1).data;
      return { labels: JSON.parse(c.dataset.extra), at: [d[0], d[1], d[2]] }; }"""
    assert page.evaluate(frame, 1.0) == {"labels": ["stall"], "at": [198, 40, 40]}
    assert page.evaluate(frame, 0.0)["at"] == [255, 253, 231]  # the sky, no frame


@in_chromium
def test_a_trail_strip_and_eye_show_where_the_team_has_been_and_the_stall(page):
    # the first frame where robot 0's probe ahead reads ground its team has covered (1.0)
    _load(page, "red=wanderer&green=kb&world=test1&seed=5&max_steps=200&task=ctf-trail",
          "ctf-trail")
    t = page.evaluate("""Replay.game.inputs.findIndex((step) => step[0][151] === 1)""")
    fresh = page.evaluate("""Replay.game.inputs.findIndex((step) => step[0][151] === 0)""")
    assert t >= 0 and fresh >= 0
    cell = """([t, i]) => { Replay.selected = 0; Replay.t = t; Replay.show();
      const c = document.getElementById("replay-strip"), ch = c.height / 6;
      const L = 110, cw = (c.width - L) / 4;
      const d = c.getContext("2d").getImageData(Math.floor(L + i * cw + cw - 8),
                                                Math.floor(5.5 * ch), 1, 1).data;
      return [d[0], d[1], d[2]]; }"""
    assert page.evaluate(_ROWS) == TYPES + ["trail"]
    assert page.evaluate("JSON.parse(document.getElementById('replay-strip').dataset.trail)") \
        == list(TRAIL_LABELS) + ["stall"]
    assert page.evaluate(cell, [t, 1]) == [94, 53, 177]  # TRAIL_COLOUR: the team has been
    assert page.evaluate(cell, [fresh, 1]) == EMPTY_CELL  # new ground ahead
    mark = """([ahead, stall]) => { const c = document.getElementById("play-eyeview");
      const inputs = new Array(154).fill(1); inputs.fill(0, 150);
      inputs[151] = ahead; inputs[153] = stall;
      drawEye(c, inputs, 0, 30, {kind: "trail", start: 150, labels: ["l", "a", "r"], stall: 153});
      const at = (x, y) => { const d = c.getContext("2d").getImageData(x, y, 1, 1).data;
                             return [d[0], d[1], d[2]]; };
      return { labels: JSON.parse(c.dataset.extra), ahead: at(c.width / 2, c.height - 17),
               left: at(17, c.height - 17), frame: at(3, Math.floor(c.height / 4)) }; }"""
    on = page.evaluate(mark, [1.0, 1.0])
    assert on["labels"] == ["l", "a", "r"] and on["ahead"] == [94, 53, 177]
    assert on["left"] == [215, 204, 200]  # the ground inside an empty mark
    assert on["frame"] == [198, 40, 40]  # stalled: the red frame
    off = page.evaluate(mark, [0.0, 0.0])
    assert off["ahead"] == [215, 204, 200] and off["frame"] == [255, 253, 231]


#: The page's drawing of a ctf replay frame and of its strip and eye, against the drawing
#: code of before tasks run in the same page: equal pixel for pixel.
_SAME_AS_BEFORE = """([src, t]) => {
  const old = new Function(src + "\\nreturn { drawScene, drawStrip, drawEye };")();
  const g = Replay.game, k = Replay.selected;
  Replay.t = t; Replay.show();
  const grab = (c) => Array.from(c.getContext("2d").getImageData(0, 0, c.width, c.height).data);
  const canvas = document.getElementById("replay-canvas");
  const strip = document.getElementById("replay-strip");
  const now = [grab(canvas), grab(strip)];
  const inputs = g.steps ? g.inputs[Math.min(t, g.steps - 1)][k] : null;
  const c2 = document.createElement("canvas"); c2.width = canvas.width; c2.height = canvas.height;
  old.drawScene(c2, g.world, g.goals, g.poses, t,
                { selected: k, inputs, food: undefined, soundRings: g.sound_rings });
  const s2 = document.createElement("canvas"); s2.width = strip.width; s2.height = strip.height;
  old.drawStrip(s2, inputs, k % 2, g.world.n_groups);
  const e1 = document.createElement("canvas"), e2 = document.createElement("canvas");
  e1.width = e2.width = 640; e1.height = e2.height = 240;
  drawEye(e1, inputs, k % 2, g.world.n_groups, g.extra_inputs);
  old.drawEye(e2, inputs, k % 2, g.world.n_groups);
  const eq = (a, b) => a.length === b.length && a.every((x, i) => x === b[i]);
  return [eq(now[0], grab(c2)), eq(now[1], grab(s2)), eq(grab(e1), grab(e2)),
          now[1].some((x) => x < 200)];
}"""


@in_chromium
def test_a_ctf_replays_canvas_strip_and_eye_are_the_drawings_of_before(page):
    _load(page, "red=kb&green=wanderer&world=test1&seed=3&max_steps=60", "ctf")
    src = BEFORE.read_text()
    steps = page.evaluate("Replay.game.steps")
    assert steps > 17
    for t in (0, 17, steps):
        page.evaluate(f"Replay.selected = {t % 4}")
        assert page.evaluate(_SAME_AS_BEFORE, [src, t]) == [True, True, True, True]
