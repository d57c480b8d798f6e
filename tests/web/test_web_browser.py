"""What a person sees, in Debian's Chromium driven by Playwright: the runs page draws the
curves, a replay animates, a short human game played with key presses leaves its
demonstration file, an exported RL policy given with --controller replays to the end.
Skipped (with how to install it) where /usr/bin/chromium is missing."""

from __future__ import annotations

import json

import pytest
from web_helpers import CHROMIUM

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not CHROMIUM.exists(),
                       reason=f"browser tests need Chromium at {CHROMIUM}: install it with "
                              "`apt-get install chromium` (Debian/Ubuntu)"),
]

#: Canvas pixels that are not plain white (drawn on), counted in the page.
INK = """(id) => { const c = document.getElementById(id);
  const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let n = 0; for (let i = 0; i < d.length; i += 4)
    if (d[i] < 250 || d[i + 1] < 250 || d[i + 2] < 250) n++;
  return n; }"""


def test_runs_page_draws_the_training_curves(page):
    page.wait_for_selector("#run-list tbody tr")
    assert page.inner_text("#run-list tbody tr td") == "run"
    page.wait_for_function("document.getElementById('panels').dataset.generations === '3'")
    # three series of three generations in the fitness panel, and more in the others
    assert int(page.get_attribute("#panels", "data-points")) >= 9
    blank = page.evaluate("""() => { const c = document.createElement('canvas');
        c.id = 'blank'; c.width = 440; c.height = 220; document.body.appendChild(c);
        lineChart(c, 'empty', [], []); return 0; }""")
    assert blank == 0
    assert page.evaluate(INK, "panel-fitness") > page.evaluate(INK, "blank") + 500


def test_runs_page_grows_while_the_run_evolves(browser, tmp_path):
    from web_helpers import make_run, serving

    from evbots.evolution.run import resume
    from evbots.game.engine import play_games
    from evbots.web import create_app

    run = make_run(tmp_path / "live", generations=1)
    with serving(create_app([run], tmp_path / "demos")) as url:
        pg = browser.new_page()
        pg.goto(url)
        pg.wait_for_function("document.getElementById('panels').dataset.generations === '1'")
        resume(run, play_games, generations=2, quiet=True)
        pg.wait_for_function("document.getElementById('panels').dataset.generations === '2'",
                             timeout=30000)
        # the list refreshes too (every 5 s): generations done, of the target
        pg.wait_for_function("document.querySelector('#run-list tbody tr td:nth-child(2)')"
                             ".textContent.startsWith('2/')", timeout=30000)
        pg.close()


def test_replay_canvas_changes_as_the_game_plays(page):
    page.click("nav button[data-tab=replay]")
    # wanderer against kb in test3 from seed 0: a 60-step draw (so there is a game to watch)
    page.select_option("#replay-red", "wanderer")
    page.select_option("#replay-green", "kb")
    page.fill("#replay-steps", "60")
    page.select_option("#rp-speed", "10")
    page.click("#replay-load")
    frame = "Number(document.getElementById('replay-canvas').dataset.frame)"
    page.wait_for_function(f"{frame} >= 2", timeout=60000)
    assert page.evaluate("Replay.game.steps") == 60
    f1, first = page.evaluate(f"[{frame}, document.getElementById('replay-canvas').toDataURL()]")
    page.wait_for_function(f"{frame} >= {f1 + 3}")
    f2, later = page.evaluate(f"[{frame}, document.getElementById('replay-canvas').toDataURL()]")
    assert f2 > f1 and first != later
    page.click("#rp-pause")
    frame = page.get_attribute("#replay-canvas", "data-frame")
    page.click("#rp-back")
    assert int(page.get_attribute("#replay-canvas", "data-frame")) == int(frame) - 1
    page.click("#rp-step")
    assert int(page.get_attribute("#replay-canvas", "data-frame")) == int(frame)
    assert page.evaluate(INK, "replay-strip") > 1000


def test_a_human_game_with_key_presses_leaves_its_demonstration(page, demos):
    page.click("nav button[data-tab=play]")
    page.select_option("#play-opp", "idle")
    page.select_option("#play-mate", "idle")
    page.fill("#play-steps", "12")
    page.select_option("#play-rate", "10")
    page.click("#play-start")
    page.wait_for_function("Number(document.getElementById('play-info').dataset.steps) >= 1",
                           timeout=60000)
    page.keyboard.down("ArrowUp")
    page.wait_for_function("document.getElementById('play-info').dataset.done === 'true'",
                           timeout=30000)
    page.keyboard.up("ArrowUp")
    files = sorted(demos.glob("demo-*.jsonl"))
    assert len(files) == 1
    lines = [json.loads(x) for x in files[0].read_text().splitlines()]
    assert lines[0]["type"] == "header" and lines[-1]["type"] == "outcome"
    steps = [x for x in lines if x["type"] == "step"]
    assert len(steps) == 12 and all(len(s["inputs"]) == 150 for s in steps)
    assert [1.0, 1.0] in [s["command"] for s in steps]  # the held key drove forward
    page.check("#play-eye")
    assert page.is_hidden("#play-canvas") and page.evaluate(INK, "play-eyeview") > 0
    page.click("nav button[data-tab=results]")
    page.wait_for_selector("#results-table tbody tr")
    assert page.inner_text("#results-table tbody tr td") == "idle"


def test_a_damaged_run_is_shown_with_its_error_and_the_rest_works(browser, tmp_path, web_run):
    import shutil

    from web_helpers import serving

    from evbots.web import create_app

    bad = tmp_path / "bad"
    shutil.copytree(web_run, bad)
    (bad / "run.sqlite").write_bytes(b"")
    with serving(create_app([bad, web_run], tmp_path / "demos")) as url:
        pg = browser.new_page()
        errors: list[str] = []
        pg.on("pageerror", lambda e: errors.append(str(e)))
        pg.goto(url)
        pg.wait_for_selector("#run-list tbody tr.damaged")
        rows = pg.locator("#run-list tbody tr")
        assert rows.count() == 2
        assert "run.sqlite is empty (0 bytes)" in pg.inner_text("#run-list tr.damaged")
        options = pg.eval_on_selector_all("#play-opp option", "os => os.map(o => o.value)")
        assert "kb" in options and "run:1" in options and "run:0" not in options
        pg.click("#run-list tbody tr:not(.damaged)")
        pg.wait_for_function("document.getElementById('panels').dataset.generations === '3'")
        pg.close()
        assert errors == []


def _round_steps(ticks):
    """Ticks equally spaced by 1, 2 or 5 times a power of ten."""
    import math

    steps = {round(b - a, 9) for a, b in zip(ticks, ticks[1:], strict=False)}
    if len(steps) != 1:
        return False
    (step,) = steps
    mantissa = step / 10 ** math.floor(math.log10(step) + 1e-9)
    return round(mantissa, 6) in (1.0, 2.0, 5.0)


def test_panels_are_readable(page):
    page.wait_for_function("document.getElementById('panels').dataset.generations === '3'")
    ids = page.eval_on_selector_all("#panels canvas", "cs => cs.map(c => c.id)")
    for cid in ids:
        ticks = json.loads(page.get_attribute(f"#{cid}", "data-yticks"))
        assert len(ticks) >= 2 and _round_steps(ticks), (cid, ticks)
        assert json.loads(page.get_attribute(f"#{cid}", "data-xticks")) == [0, 1, 2], cid
    world = json.loads(page.get_attribute("#panel-world", "data-yticks"))
    assert all(float(t).is_integer() for t in world)
    # constant and never-recorded columns are one line, not a panel each
    folded = page.inner_text("#panels-folded")
    assert "protected_children (diagnostic): never recorded" in folded
    assert "oor_share (diagnostic): constant at 0" in folded
    assert "panel-diag-protected_children" not in ids and "panel-diag-oor_share" not in ids
    assert "panel-fitness" in ids and "panel-diag-blocked_share" in ids
    # hover values, drag to zoom, double-click to zoom out
    box = page.locator("#panel-fitness").bounding_box()
    page.mouse.move(box["x"] + box["width"] - 14, box["y"] + box["height"] / 2)
    assert page.get_attribute("#panel-fitness", "data-hover").startswith("gen 2: best -0.6167")
    # the plot spans canvas x 58..428 for generations 0..2: drag from 0.2 to 0.9
    page.mouse.move(box["x"] + 1 + 58 + 185 * 0.2, box["y"] + 80)
    page.mouse.down()
    page.mouse.move(box["x"] + 1 + 58 + 185 * 0.9, box["y"] + 80)
    page.mouse.up()
    assert json.loads(page.get_attribute("#panel-fitness", "data-zoom")) == [0, 1]
    assert json.loads(page.get_attribute("#panel-fitness", "data-xticks")) == [0, 1]
    page.dblclick("#panel-fitness")
    assert page.get_attribute("#panel-fitness", "data-zoom") is None


def test_a_rebound_name_and_another_origin_can_neither_read_nor_write(browser, tmp_path,
                                                                       web_run):
    """DNS rebinding for real: Chromium resolves evil.example to 127.0.0.1, so a page from
    http://evil.example:PORT/ reaches the server, which refuses its Host; a page of
    another loopback port (another origin) cannot start a game either."""
    from web_helpers import serving

    from evbots.web import create_app

    demos = tmp_path / "demos"
    app = create_app([web_run], demos)
    with serving(app) as url, serving(create_app([web_run], tmp_path / "other")) as other:
        port = url.rsplit(":", 1)[1]
        # a Chromium of its own, launched by the module's Playwright, whose resolver
        # maps evil.example to 127.0.0.1
        b = browser.browser_type.launch(executable_path=str(CHROMIUM), args=[
            "--no-sandbox", "--host-resolver-rules=MAP evil.example 127.0.0.1"])
        try:
            pg = b.new_page()
            r = pg.goto(f"http://evil.example:{port}/")
            assert r.status == 400 and "is not served" in r.text()
            r = pg.goto(f"http://evil.example:{port}/api/sources")
            assert r.status == 400 and str(web_run) not in r.text()  # no path leaked
            # a page of another origin posts a simple (no-preflight) request
            pg.goto(other)
            out = pg.evaluate("""async (u) => {
                const r = await fetch(u + '/api/human/new', {method: 'POST', mode: 'no-cors',
                    headers: {'Content-Type': 'text/plain'}, body: '{"max_steps": 3}'});
                let read = 'no';
                try { await (await fetch(u + '/api/sources')).json(); read = 'yes'; }
                catch (e) { read = 'refused'; }
                return [r.type, read]; }""", url)
            assert out == ["opaque", "refused"]
        finally:
            b.close()
    assert not demos.exists()  # no game was started, nothing written


def test_an_exported_policy_is_offered_and_its_replay_plays_to_the_end(browser, web_run,
                                                                        tmp_path):
    from web_helpers import export_policy, serving

    from evbots.web import create_app

    spec = export_policy(tmp_path / "ppo", "ppo")
    app = create_app([web_run], tmp_path / "demos", [spec])
    with serving(app) as url:
        pg = browser.new_page(viewport={"width": 1400, "height": 900})
        errors: list[str] = []
        pg.on("pageerror", lambda e: errors.append(str(e)))
        pg.goto(f"{url}/?token={app.state.token}")
        pg.click("nav button[data-tab=replay]")
        pg.wait_for_selector("#replay-green option[value='spec:0']", state="attached")
        assert pg.inner_text("#replay-green option[value='spec:0']") == spec
        pg.select_option("#replay-red", "kb")
        pg.select_option("#replay-green", "spec:0")
        pg.fill("#replay-steps", "40")
        pg.select_option("#rp-speed", "10")
        pg.click("#replay-load")
        pg.wait_for_function("Replay.game && Replay.game.green === 'spec:0'",
                             timeout=60000)
        steps = pg.evaluate("Replay.game.steps")
        frame = "Number(document.getElementById('replay-canvas').dataset.frame)"
        pg.wait_for_function(f"{frame} >= {steps}", timeout=60000)
        pg.close()
    assert 0 < steps <= 40 and errors == []
