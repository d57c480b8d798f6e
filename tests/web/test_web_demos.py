"""What human games write (issue 26): controller keys that pool whatever the server's
working directory (defect 10), a demonstrations quota with a clear message (defect 11),
and pauses recorded in the demonstration, with no step played while paused (defect 3)."""

from __future__ import annotations

import json
import os
import shutil

import pytest
from web_helpers import local_client

NEW = {"max_steps": 6, "teammate": "idle", "opponent": "idle"}


def _play(c, steps=None, **game):
    new = c.post("/api/human/new", json={**NEW, **game}).json()
    assert "game" in new, new
    s = new
    while not s["done"] and (steps is None or s["steps"] < steps):
        s = c.post(f"/api/human/{new['game']}/step", json={"left": 1, "right": 1}).json()
    return new


@pytest.fixture
def elsewhere(tmp_path, web_run):
    """A run copied under ``tmp_path/a/run``, and two working directories."""
    run = tmp_path / "a" / "run"
    shutil.copytree(web_run, run)
    (tmp_path / "b").mkdir()
    cwd = os.getcwd()
    yield run
    os.chdir(cwd)


def test_a_run_opponent_has_the_same_key_from_any_working_directory(elsewhere, tmp_path):
    from evbots.evaluation.controller_spec import load_controller
    from evbots.web import create_app

    demos = tmp_path / "demos"
    keys = []
    for cwd, folder in ((tmp_path / "a", "run"), (tmp_path / "b", "../a/run")):
        os.chdir(cwd)
        c = local_client(create_app([folder], demos))
        keys.append(_play(c, opponent="run:0")["opponent"])
    assert keys[0] == keys[1] == f"{elsewhere.resolve()}@2:fittest"
    rows = local_client(create_app([elsewhere], demos)).get("/api/human/results").json()
    assert [(r["opponent"], r["games"]) for r in rows["rows"]] == [(keys[0], 2)]
    os.chdir(tmp_path)
    assert load_controller(keys[0]) is not None  # the key resolves from anywhere


def test_a_controller_file_given_relative_is_recorded_absolute(elsewhere, tmp_path):
    from evbots.evolution.run import best_genome
    from evbots.networks.files import save_network_json
    from evbots.web import create_app

    save_network_json(tmp_path / "b" / "net.json", best_genome(elsewhere, 0)[1])
    os.chdir(tmp_path / "b")
    c = local_client(create_app([elsewhere], tmp_path / "demos", ["net.json"]))
    new = _play(c, opponent="spec:0", teammate="kb")
    assert new["opponent"] == str((tmp_path / "b" / "net.json").resolve())
    assert new["teammate"] == "kb"


def test_new_games_stop_at_the_file_quota_with_a_clear_message(web_run, demos):
    from evbots.web import create_app
    from evbots.web.human import Quota

    c = local_client(create_app([web_run], demos, quota=Quota(files=2, megabytes=100)))
    _play(c)
    _play(c)
    r = c.post("/api/human/new", json=NEW)
    assert r.status_code == 507
    err = r.json()["error"]
    assert err.startswith("demonstrations quota reached: 2 files") and "--demos-quota" in err
    assert len(list(demos.glob("demo-*.jsonl"))) == 2


def test_new_games_stop_at_the_byte_quota(web_run, demos):
    from evbots.web import create_app
    from evbots.web.human import Quota

    c = local_client(create_app([web_run], demos, quota=Quota(files=100, megabytes=0.005)))
    _play(c)  # six steps of 150 inputs: more than 5 kB
    assert (demos.glob("demo-*.jsonl").__next__()).stat().st_size > 5000
    r = c.post("/api/human/new", json=NEW)
    assert r.status_code == 507 and "at most 100 files, 0.005 MB" in r.json()["error"]


def _lines(demos):
    (path,) = demos.glob("demo-*.jsonl")
    return [json.loads(x) for x in path.read_text().splitlines()]


def test_a_pause_is_recorded_and_no_step_is_played_until_resume(client, demos):
    from evbots.experiments.demonstrations import read_demo

    new = _play(client, steps=2)
    game = new["game"]
    step = f"/api/human/{game}/step"
    pause = f"/api/human/{game}/pause"
    s = client.post(pause, json={"paused": True, "reason": "hidden"}).json()
    assert s["paused"] == "hidden" and s["steps"] == 2
    # a second pause (blur after hidden) writes nothing more
    assert client.post(pause, json={"paused": True, "reason": "blur"}).json()["paused"] == "hidden"
    r = client.post(step, json={"left": 1, "right": 1})
    assert r.status_code == 409 and "paused (hidden); resume it first" in r.json()["error"]
    assert client.post(pause, json={"paused": False}).json()["paused"] is None
    assert client.post(step, json={"left": 0, "right": 0}).json()["steps"] == 3
    kinds = [(x["type"], x.get("t"), x.get("reason")) for x in _lines(demos)]
    assert kinds[:5] == [
        ("header", None, None),
        ("step", 0, None),
        ("step", 1, None),
        ("pause", 2, "hidden"),
        ("resume", 2, None),
    ]
    assert kinds[5] == ("step", 2, None)
    demo = read_demo(next(demos.glob("demo-*.jsonl")))
    assert demo.inputs.shape[0] == 3  # the pause gives no example to imitate


@pytest.mark.parametrize(
    "body,status", [({"paused": True, "reason": "nap"}, 400), ({"paused": "maybe"}, 400)]
)
def test_a_malformed_pause_is_400(client, body, status):
    game = _play(client, steps=0)["game"]
    r = client.post(f"/api/human/{game}/pause", json=body)
    assert r.status_code == status and "\n" not in r.json()["error"]
