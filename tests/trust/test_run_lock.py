"""One writer per run directory (issue 12): a second ``evolve`` or ``resume`` into a run
being written gets one line and exit 2; readers keep working."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.evolution.lock import LOCK_NAME, LockError, is_locked, write_lock

runner = CliRunner()


def invoke(*args):
    return runner.invoke(app, [str(a) for a in args])


def _listing(d):
    return sorted((p.name, p.stat().st_size) for p in d.iterdir() if p.name != LOCK_NAME)


def test_second_writer_into_a_locked_new_directory_is_refused_and_writes_nothing(
        tmp_path, tiny, fake_engine):
    out = tmp_path / "run"
    out.mkdir()
    with write_lock(out):
        assert is_locked(out)
        r = invoke("evolve", "--config", tiny, "--out", out, "--quiet")
        assert r.exit_code == 2, r.output
        assert "another evbots process is writing this run" in r.output
        assert len(r.output.strip().splitlines()) == 1
        assert _listing(out) == []  # no config.json of the refused writer
    assert not is_locked(out)
    r = invoke("evolve", "--config", tiny, "--out", out, "--quiet", "--generations", 2)
    assert r.exit_code == 0, r.output


def test_resume_of_a_run_being_written_is_refused_but_readers_work(tmp_path, tiny,
                                                                  fake_engine):
    out = tmp_path / "run"
    assert invoke("evolve", "--config", tiny, "--out", out, "--quiet",
                  "--generations", 2).exit_code == 0
    before = _listing(out)
    with write_lock(out):
        r = invoke("resume", out, "--quiet")
        assert r.exit_code == 2 and "another evbots process" in r.output, r.output
        assert _listing(out) == before
        shown = invoke("runs", "show", out, "--json")
        assert shown.exit_code == 0, shown.output
        assert [x["generation"] for x in json.loads(shown.output)] == [0, 1]


def test_lock_is_exclusive_and_released_after_the_block(tmp_path):
    with write_lock(tmp_path, "study"):
        try:
            with write_lock(tmp_path, "study"):
                raise AssertionError("second lock taken")
        except LockError as exc:
            assert "writing this study" in str(exc) and str(tmp_path) in str(exc)
    with write_lock(tmp_path, "study"):
        pass


def test_ctrl_c_during_evolve_says_how_to_resume(tmp_path, tiny, monkeypatch):
    import evbots.game.engine

    calls = []

    def interrupted(*args, **kwargs):
        from evo_fakes import fake_play

        calls.append(1)
        if len(calls) > 1:  # the second generation
            raise KeyboardInterrupt
        return fake_play(*args, **kwargs)

    monkeypatch.setattr(evbots.game.engine, "play_games", interrupted)
    out = tmp_path / "run"
    r = invoke("evolve", "--config", tiny, "--out", out, "--quiet")
    assert r.exit_code == 130, r.output
    assert f"Continue with: evbots resume {out}" in r.output
    assert "Traceback" not in r.output


def test_evolve_generations_is_the_length_resume_continues_to(tmp_path, tiny, fake_engine):
    out = tmp_path / "run"
    assert invoke("evolve", "--config", tiny, "--out", out, "--quiet",
                  "--generations", 2).exit_code == 0
    assert json.loads((out / "config.json").read_text())["generations"] == 2
    assert invoke("resume", out, "--quiet").exit_code == 0
    shown = json.loads(invoke("runs", "show", out, "--json").output)
    assert [x["generation"] for x in shown] == [0, 1]
