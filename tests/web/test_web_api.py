"""The browser app's API (FastAPI TestClient): runs and curves, replays, human games,
demonstrations, results, and the safety rules (404, 4xx one-line JSON, no writes to runs)."""

from __future__ import annotations

import json
import os
import sqlite3

import numpy as np
import pytest
from web_helpers import local_client, make_run, tree_digest

from evbots.evaluation.stats import wilson_interval


def _one_line_error(r, status):
    assert r.status_code == status, r.text
    body = r.json()
    assert set(body) == {"error"} and "\n" not in body["error"] and body["error"]
    assert "Traceback" not in r.text
    return body["error"]


def test_sources_list_the_run_and_the_study_runs_with_ids(client, web_run):
    src = client.get("/api/sources").json()
    ids = [r["id"] for r in src["runs"]]
    assert ids == ["0", "1/c/seed_0"]
    assert src["runs"][0]["generations_done"] == 3
    assert src["studies"] == [{"id": "1", "label": "study"}]
    names = [c["name"] for c in src["controllers"]]
    assert "kb" in names and "run:0" in names and "run:1/c/seed_0" in names
    assert "test3" in src["worlds"]


def test_curves_are_the_generations_table_and_since_gives_only_newer(client, web_run):
    d = client.get("/api/runs/curves", params={"run": "0"}).json()
    con = sqlite3.connect(web_run / "run.sqlite")
    rows = con.execute("SELECT generation, fitness_best, wins_rolling, world_index, "
                       "neurons_mean FROM generations ORDER BY generation").fetchall()
    nmax = con.execute("SELECT MAX(neurons) FROM individuals GROUP BY generation "
                       "ORDER BY generation").fetchall()
    con.close()
    c = d["columns"]
    assert c["generation"] == [r[0] for r in rows] == [0, 1, 2]
    assert c["fitness_best"] == [r[1] for r in rows]
    assert c["wins_rolling"] == [r[2] for r in rows]
    assert c["world_index"] == [r[3] for r in rows]
    assert c["neurons_mean"] == [r[4] for r in rows]
    assert c["neurons_max"] == [r[0] for r in nmax]
    # every column beyond the standard panels' is a diagnostic panel (7.3.1 diagnostics)
    from evbots.web.runs import STANDARD_COLUMNS

    con = sqlite3.connect(web_run / "run.sqlite")
    extra = [r[1] for r in con.execute("PRAGMA table_info(generations)")
             if r[1] not in STANDARD_COLUMNS]
    con.close()
    assert d["threshold"] == 18.0 and d["diagnostics"] == extra
    for name in extra:
        assert len(c[name]) == 3
    later = client.get("/api/runs/curves", params={"run": "0", "since": 1}).json()
    assert later["columns"]["generation"] == [2]


def test_extra_numeric_columns_are_shown_as_diagnostics(tmp_path, web_run, demos):
    import shutil

    from evbots.web import create_app
    run = tmp_path / "diag"
    shutil.copytree(web_run, run)
    con = sqlite3.connect(run / "run.sqlite")
    con.execute("ALTER TABLE generations ADD COLUMN sensor_use REAL")
    con.execute("UPDATE generations SET sensor_use = generation * 0.5")
    con.commit()
    con.close()
    d = local_client(create_app([run], demos)).get("/api/runs/curves", params={"run": "0"}).json()
    assert d["diagnostics"][-1] == "sensor_use"
    assert d["columns"]["sensor_use"] == [0.0, 0.5, 1.0]


def test_curves_follow_a_run_that_goes_on_evolving(tmp_path, demos):
    from evbots.evolution.run import resume
    from evbots.game.engine import play_games
    from evbots.web import create_app

    run = make_run(tmp_path / "live", generations=1)
    client = local_client(create_app([run], demos))
    first = client.get("/api/runs/curves", params={"run": "0"}).json()
    assert first["columns"]["generation"] == [0]
    assert client.get("/api/sources").json()["runs"][0]["generations_done"] == 1
    resume(run, play_games, generations=2, quiet=True)
    new = client.get("/api/runs/curves", params={"run": "0", "since": 0}).json()
    assert new["columns"]["generation"] == [1]
    assert client.get("/api/sources").json()["runs"][0]["generations_done"] == 2


def test_replay_is_the_engine_game_of_that_seed_and_is_cached(client, web_run):
    from evbots.controllers import CONTROLLERS
    from evbots.evolution.run import best_genome
    from evbots.game.single import play_one
    from evbots.worlds import load_world

    params = {"red": "run:0@1", "green": "kb", "world": "test2", "seed": 5, "max_steps": 80}
    r = client.get("/api/replay", params=params)
    assert r.status_code == 200
    g = r.json()
    _, net = best_genome(web_run, 1)
    ref = play_one(load_world("test2"), net, CONTROLLERS["kb"], seed=5, max_steps=80)
    assert g["steps"] == ref.steps
    assert g["winner"] == ref.summary()["winner"]
    np.testing.assert_allclose(np.array(g["poses"]), ref.record.poses[0], atol=1e-3)
    assert np.array(g["inputs"]).shape == (ref.steps, 4, 150)
    cache = client.app.state.cache
    before = cache.computed
    assert client.get("/api/replay", params=params).content == r.content
    assert cache.computed == before


def test_a_runs_current_best_is_pinned_to_its_last_generation(client):
    g = client.get("/api/replay", params={"red": "run:0", "green": "idle",
                                          "max_steps": 20}).json()
    assert g["red"] == "run:0@2" and g["green"] == "idle"


@pytest.mark.parametrize("url", [
    "/api/runs/curves?run=7",
    "/api/runs/curves?run=../../etc",
    "/api/replay?red=run:9&green=kb",
    "/api/replay?red=run:0@99&green=kb",
    "/api/replay?red=nonsense&green=kb",
    "/api/replay?red=spec:0&green=kb",
    "/api/replay?red=/etc/passwd&green=kb",
    "/api/replay?red=python:/tmp/x.py:C&green=kb",
    "/static/../../../../etc/passwd",
    "/static/%2e%2e/%2e%2e/etc/passwd",
    "/nothing",
])
def test_unknown_ids_paths_and_controllers_are_404(client, url):
    _one_line_error(client.get(url), 404)


@pytest.mark.parametrize("url,status", [
    ("/api/replay?red=kb&seed=abc", 400),
    ("/api/replay?red=kb&seed=1e23", 400),
    ("/api/replay?red=kb&seed=18446744073709551616", 400),
    ("/api/replay?red=kb&max_steps=1e3", 400),
    ("/api/replay?red=run:0@1e23&green=kb", 400),
    ("/api/replay?red=run:0@100000000000000000000000&green=kb", 400),
    ("/api/replay?red=spec:99999999999999999999999&green=kb", 400),
    ("/api/runs/curves?run=0&since=1e23", 400),
    ("/api/runs/curves?run=0&since=100000000000000000000000", 400),
    ("/api/replay?red=kb&seed=-1", 400),
    ("/api/replay?red=kb&max_steps=0", 400),
    ("/api/replay?red=kb&max_steps=100000", 400),
    ("/api/replay?red=kb&world=../../etc/passwd", 400),
    ("/api/replay?green=kb", 422),
    ("/api/runs/curves?run=0&since=x", 400),
])
def test_malformed_requests_get_a_one_line_json_error(client, url, status):
    _one_line_error(client.get(url), status)


def test_malformed_human_requests(client):
    assert client.post("/api/human/new", content="garbage",
                       headers={"content-type": "application/json"}).status_code == 400
    _one_line_error(client.post("/api/human/new", json={"world": "nowhere"}), 400)
    _one_line_error(client.post("/api/human/new", json={"team": "blue"}), 400)
    for seed in (2**64, 1e23, -1):
        _one_line_error(client.post("/api/human/new", json={"seed": seed}), 400)
    _one_line_error(client.post("/api/human/new", json={"max_steps": 10**30}), 400)
    _one_line_error(client.post("/api/human/new", json={"opponent": "run:5"}), 404)
    _one_line_error(client.post("/api/human/abc/step", json={"left": 0, "right": 0}), 404)
    game = client.post("/api/human/new", json={"max_steps": 5}).json()["game"]
    _one_line_error(client.post(f"/api/human/{game}/step", json={"left": "x", "right": 0}),
                    400)
    r = client.post(f"/api/human/{game}/step", content='{"left": NaN, "right": 0}',
                    headers={"content-type": "application/json"})
    _one_line_error(r, 400)


def _play(client, steps, command=(0.0, 0.0), **game):
    new = client.post("/api/human/new", json={"max_steps": steps, **game}).json()
    states = [new]
    while not states[-1]["done"]:
        states.append(client.post(f"/api/human/{new['game']}/step",
                                  json={"left": command[0], "right": command[1]}).json())
    return new, states


@pytest.mark.parametrize("team", ["red", "green"])
def test_a_human_standing_still_plays_the_engines_game_of_idle(client, team):
    """The person's zero commands beside an idle teammate are the game play_matches plays
    between idle and kb: one set of rules (the step API)."""
    from evbots.controllers import CONTROLLERS
    from evbots.game.single import play_one
    from evbots.worlds import load_world

    new, states = _play(client, 60, teammate="idle", opponent="kb", world="test1", seed=3,
                        team=team)
    assert new["robot"] == ("red", "green").index(team)
    teams = [CONTROLLERS["idle"], CONTROLLERS["kb"]]
    if team == "green":
        teams.reverse()
    ref = play_one(load_world("test1"), *teams, seed=3, max_steps=60)
    poses = np.array([s["poses"] for s in states])
    assert len(states) - 1 == ref.steps
    np.testing.assert_allclose(poses, ref.record.poses[0], atol=1e-3)


def test_every_human_game_is_a_demonstration_file_and_a_result(client, demos):
    from evbots.experiments.demonstrations import read_demo

    new, states = _play(client, 8, command=(1.0, 0.4), opponent="idle", teammate="idle")
    demo = read_demo(demos / new["demo"])
    assert demo.header["opponent"] == "idle" and demo.header["robot"] == 0
    assert demo.inputs.shape == (8, 150) and demo.commands.tolist() == [[1.0, 0.4]] * 8
    np.testing.assert_allclose(demo.inputs[0], new["inputs"], atol=1e-4)
    np.testing.assert_allclose(demo.inputs[3], states[3]["inputs"], atol=1e-4)
    assert demo.outcome == {"type": "outcome", "winner": None, "steps": 8, "result": "draw"}
    # commands beyond [-1, 1] are clipped before they are played and recorded
    new2, _ = _play(client, 2, command=(5.0, -3.0))
    assert read_demo(demos / new2["demo"]).commands.tolist() == [[1.0, -1.0]] * 2
    rows = client.get("/api/human/results").json()["rows"]
    assert [(r["opponent"], r["games"], r["draws"]) for r in rows] == [("idle", 1, 1),
                                                                       ("kb", 1, 1)]
    assert rows[0]["draws_ci95"] == list(wilson_interval(1, 1))


def test_results_table_counts_wins_losses_draws_per_opponent(client, demos):
    demos.mkdir(parents=True, exist_ok=True)
    lines = [{"opponent": "kb", "result": r} for r in ["win", "loss", "loss", "draw"]]
    lines += [{"opponent": "run:0@2", "result": "win"}]
    (demos / "results.jsonl").write_text("".join(json.dumps(x) + "\n" for x in lines)
                                         + '{"opponent": "kb", "res')  # torn last line
    rows = {r["opponent"]: r for r in client.get("/api/human/results").json()["rows"]}
    kb = rows["kb"]
    assert (kb["games"], kb["wins"], kb["losses"], kb["draws"]) == (4, 1, 2, 1)
    assert kb["losses_ci95"] == list(wilson_interval(2, 4))
    assert rows["run:0@2"]["wins_ci95"] == list(wilson_interval(1, 1))


def test_serving_never_writes_into_run_folders(client, web_run, web_study):
    before = tree_digest(web_run), tree_digest(web_study)
    client.get("/api/sources")
    client.get("/api/runs/curves", params={"run": "1/c/seed_0"})
    client.get("/api/replay", params={"red": "run:1/c/seed_0@0", "green": "run:0",
                                      "max_steps": 10})
    _play(client, 3, opponent="run:0", teammate="run:1/c/seed_0")
    assert (tree_digest(web_run), tree_digest(web_study)) == before


def test_demonstrations_are_refused_inside_a_run_folder(web_run):
    from evbots.web import create_app

    with pytest.raises(ValueError, match="inside the run folder"):
        create_app([web_run], web_run / "demos")


def test_a_study_run_linked_from_outside_is_not_served(tmp_path, web_run, demos):
    from evbots.web import create_app

    study = tmp_path / "s"
    (study / "runs" / "c").mkdir(parents=True)
    (study / "design.toml").write_text("")
    os.symlink(web_run, study / "runs" / "c" / "seed_0")
    client = local_client(create_app([study], demos))
    assert client.get("/api/sources").json()["runs"] == []
    _one_line_error(client.get("/api/runs/curves", params={"run": "0/c/seed_0"}), 404)


def test_a_folder_that_is_neither_run_nor_study_is_refused(tmp_path, demos):
    from evbots.web import create_app

    with pytest.raises(ValueError, match="neither a run"):
        create_app([tmp_path], demos)


def test_curves_see_generations_a_live_writer_has_not_checkpointed(tmp_path, web_run, demos):
    import shutil

    from evbots.web import create_app

    run = tmp_path / "live"
    shutil.copytree(web_run, run)
    writer = sqlite3.connect(run / "run.sqlite", isolation_level=None)
    writer.execute("PRAGMA journal_mode=WAL")
    writer.execute("PRAGMA wal_autocheckpoint=0")
    cur = writer.execute("SELECT * FROM generations WHERE generation = 2")
    names = [d[0] for d in cur.description]
    row = dict(zip(names, cur.fetchone(), strict=True))
    row["generation"] = 3
    writer.execute(f"INSERT INTO generations ({', '.join(names)}) VALUES "
                   f"({', '.join('?' * len(names))})", [row[n] for n in names])
    assert (run / "run.sqlite-wal").exists()
    try:
        d = local_client(create_app([run], demos)).get("/api/runs/curves",
                                                     params={"run": "0"}).json()
        assert d["columns"]["generation"] == [0, 1, 2, 3]
    finally:
        writer.close()


def test_the_listing_rereads_a_run_only_when_its_files_change(tmp_path, web_run, demos):
    import shutil

    from evbots.web import create_app

    run = tmp_path / "live"
    shutil.copytree(web_run, run)
    client = local_client(create_app([run, web_run], demos))
    listing = client.app.state.listing
    for _ in range(3):
        runs = client.get("/api/sources").json()["runs"]
        assert [r["generations_done"] for r in runs] == [3, 3]
    assert listing.reads == 2  # one read per run, then stat calls only
    writer = sqlite3.connect(run / "run.sqlite", isolation_level=None)
    writer.execute("PRAGMA journal_mode=WAL")
    writer.execute("PRAGMA wal_autocheckpoint=0")
    cur = writer.execute("SELECT * FROM generations WHERE generation = 2")
    names = [d[0] for d in cur.description]
    row = dict(zip(names, cur.fetchone(), strict=True))
    row["generation"] = 3
    try:
        writer.execute(f"INSERT INTO generations ({', '.join(names)}) VALUES "
                       f"({', '.join('?' * len(names))})", [row[n] for n in names])
        runs = client.get("/api/sources").json()["runs"]
        assert [r["generations_done"] for r in runs] == [4, 3]  # seen in the live log
        assert listing.reads == 3  # the changed run only
    finally:
        writer.close()


def test_results_name_a_run_opponent_by_its_folder_and_generation(client, web_run, demos):
    from evbots.evaluation.controller_spec import load_controller
    from evbots.evolution.run import best_genome

    new, _ = _play(client, 2, opponent="run:0")
    spec = f"{web_run}@2:fittest"
    assert new["opponent"] == spec
    rows = client.get("/api/human/results").json()["rows"]
    assert [r["opponent"] for r in rows] == [spec]
    # the recorded spec is an ordinary controller spec naming the same network
    assert load_controller(spec).equals(best_genome(web_run, 2)[1])


def test_controllers_given_on_the_command_line_are_offered_as_spec_k(tmp_path, web_run,
                                                                     demos):
    from evbots.evolution.run import best_genome
    from evbots.networks.files import save_network_json
    from evbots.web import create_app

    net = best_genome(web_run, 0)[1]
    save_network_json(tmp_path / "net.json", net)
    client = local_client(create_app([web_run], demos, [str(tmp_path / "net.json")]))
    options = client.get("/api/sources").json()["controllers"]
    assert {"name": "spec:0", "label": str(tmp_path / "net.json")} in options
    a = client.get("/api/replay", params={"red": "spec:0", "max_steps": 30}).json()
    b = client.get("/api/replay", params={"red": "run:0@0", "max_steps": 30}).json()
    assert a["poses"] == b["poses"] and a["red"] == "spec:0"
    _one_line_error(client.get("/api/replay", params={"red": "spec:1"}), 404)


def test_replay_cache_keeps_the_most_recent_games_only():
    from evbots.web.replay import ReplayCache

    cache = ReplayCache(size=2)
    for k in (1, 2, 3):
        cache.put((k,), str(k).encode())
    assert cache.peek((1,)) is None and cache.peek((2,)) == b"2"  # (2,) now most recent
    cache.put((4,), b"4")
    assert cache.peek((3,)) is None and cache.peek((2,)) == b"2" and cache.peek((4,)) == b"4"
    assert cache.computed == 4 and cache.bytes == 2
