"""One damaged run is listed with its one-line error and everything else is served
(issue 26, defect 4); serving reads run folders without changing a byte of them, also
after ``evbots play`` has read the run (defect 7)."""

from __future__ import annotations

import shutil
import sqlite3

import pytest
from web_helpers import local_client, tree_digest


def _one_line(r, status: int) -> str:
    assert r.status_code == status, r.text
    body = r.json()
    assert set(body) == {"error"} and "\n" not in body["error"]
    return body["error"]


def _damage_db(run):
    (run / "run.sqlite").write_bytes(b"")


def _damage_config(run):
    (run / "config.json").write_text("{not json")


def _garbage_db(run):
    (run / "run.sqlite").write_bytes(b"SQLite format 3\x00" + b"\x17" * 4000)


@pytest.fixture
def study_with_a_damaged_run(tmp_path, web_run):
    """A study of two runs: ``c/seed_0`` intact, ``c/seed_1`` to be damaged."""
    root = tmp_path / "study"
    (root / "runs" / "c").mkdir(parents=True)
    (root / "design.toml").write_text('name = "t"\n')
    for seed in (0, 1):
        shutil.copytree(web_run, root / "runs" / "c" / f"seed_{seed}")
    return root


@pytest.mark.parametrize("damage", [_damage_db, _damage_config, _garbage_db])
def test_a_damaged_run_is_listed_with_its_error_and_the_rest_is_served(
    study_with_a_damaged_run, web_run, demos, damage
):
    from evbots.web import create_app

    damage(study_with_a_damaged_run / "runs" / "c" / "seed_1")
    c = local_client(create_app([web_run, study_with_a_damaged_run], demos))
    r = c.get("/api/sources")
    assert r.status_code == 200, r.text
    runs = {x["id"]: x for x in r.json()["runs"]}
    assert set(runs) == {"0", "1/c/seed_0", "1/c/seed_1"}
    bad = runs["1/c/seed_1"]
    assert "error" in bad and "seed_1" in bad["error"] and "\n" not in bad["error"]
    assert runs["1/c/seed_0"]["generations_done"] == 3 and "error" not in runs["0"]
    names = [x["name"] for x in r.json()["controllers"]]
    assert "kb" in names and "run:0" in names and "run:1/c/seed_0" in names
    assert "run:1/c/seed_1" not in names  # nothing to play
    # the damaged run answers 409 with its error; the others play as before
    _one_line(c.get("/api/runs/curves", params={"run": "1/c/seed_1"}), 409)
    _one_line(c.get("/api/replay", params={"red": "run:1/c/seed_1", "max_steps": 5}), 409)
    _one_line(c.get("/api/replay", params={"red": "run:1/c/seed_1@1", "max_steps": 5}), 409)
    assert c.get("/api/runs/curves", params={"run": "1/c/seed_0"}).status_code == 200
    g = c.get("/api/replay", params={"red": "run:1/c/seed_0", "max_steps": 5})
    assert g.status_code == 200 and g.json()["steps"] == 5


def _leftovers_of_an_old_reader(run):
    """What a plain ``mode=ro`` reader (``evbots play`` before this change) left beside a
    finished run: a 0-byte ``-wal`` and a ``-shm`` index."""
    con = sqlite3.connect(f"{(run / 'run.sqlite').resolve().as_uri()}?mode=ro", uri=True)
    con.execute("SELECT COUNT(*) FROM generations").fetchone()
    # keep a second connection open while the first closes, as a long `play` did
    other = sqlite3.connect(f"{(run / 'run.sqlite').resolve().as_uri()}?mode=ro", uri=True)
    other.execute("SELECT COUNT(*) FROM generations").fetchone()
    con.close()
    return other


def _mtimes(folder):
    return {str(p): p.stat().st_mtime_ns for p in folder.rglob("*") if p.is_file()}


def test_serving_changes_no_byte_of_a_run_an_old_reader_left_a_wal_beside(tmp_path, web_run, demos):
    from evbots.web import create_app

    run = tmp_path / "run"
    shutil.copytree(web_run, run)
    other = _leftovers_of_an_old_reader(run)
    try:
        assert (run / "run.sqlite-wal").is_file() and (run / "run.sqlite-shm").is_file()
        assert (run / "run.sqlite-wal").stat().st_size == 0
        before, stamps = tree_digest(run), _mtimes(run)
        c = local_client(create_app([run], demos))
        for _ in range(3):
            assert c.get("/api/sources").status_code == 200
            assert c.get("/api/runs/curves", params={"run": "0"}).status_code == 200
        assert c.get("/api/replay", params={"red": "run:0", "max_steps": 5}).status_code == 200
        assert tree_digest(run) == before
        assert _mtimes(run) == stamps  # not even the -shm index is touched
    finally:
        other.close()


def test_reading_a_finished_run_as_play_does_leaves_no_wal_or_shm(tmp_path, web_run):
    """``evbots play --green RUN@GEN:fittest`` reads the run with :class:`RunDB`."""
    from evbots.evaluation.controller_spec import load_controller

    run = tmp_path / "run"
    shutil.copytree(web_run, run)
    before = tree_digest(run)
    load_controller(f"{run}@1:fittest")
    assert tree_digest(run) == before
