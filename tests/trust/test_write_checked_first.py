"""Writes are checked before the work (issue 25): ``evbots best`` on a run whose folder
cannot be written, and ``evbots play --png`` or ``--video`` into such a folder, fail in one
line before a game is played (docs/limits.md)."""

from __future__ import annotations

from pathlib import Path

import pytest
from test_one_line_errors import invoke, one_line

import evbots.cli.errors as errors


@pytest.fixture
def read_only(monkeypatch):
    """Folders this process cannot write, as a read-only medium (root writes anywhere)."""
    folders: set[Path] = set()
    real = errors._can_write
    monkeypatch.setattr(
        errors, "_can_write", lambda folder: Path(folder).absolute() not in folders and real(folder)
    )
    return folders


@pytest.fixture
def no_games(monkeypatch):
    import evbots.evaluation.best
    import evbots.game.single

    def played(*args, **kwargs):
        raise AssertionError("a game was played before the write was checked")

    monkeypatch.setattr(evbots.evaluation.best, "best_of_run", played)
    monkeypatch.setattr(evbots.game.single, "play_one", played)


def test_best_on_a_read_only_run_fails_before_its_tournaments(
    tmp_path, tiny, fake_engine, read_only, monkeypatch
):
    run = tmp_path / "run"
    assert (
        invoke("evolve", "--config", tiny, "--out", run, "--quiet", "--generations", 1).exit_code
        == 0
    )
    read_only.add(run.absolute())
    import evbots.evaluation.best

    monkeypatch.setattr(
        evbots.evaluation.best,
        "best_of_run",
        lambda *a, **k: pytest.fail("tournaments before the write check"),
    )
    line = one_line(invoke("best", run, "--quiet"))
    assert line == (
        f"error: RUN/best {run / 'best' / 'best.evb'}: cannot write into {run} "
        "(read-only or no permission); nothing was done"
    )


@pytest.mark.parametrize("flag", ["--png", "--video"])
def test_play_into_a_read_only_folder_fails_before_the_game(tmp_path, read_only, no_games, flag):
    folder = tmp_path / "figs"
    folder.mkdir()
    read_only.add(folder.absolute())
    out = folder / ("game.png" if flag == "--png" else "game.mp4")
    line = one_line(invoke("play", "--red", "kb", "--green", "kb", "--max-steps", 3, flag, out))
    assert line == (
        f"error: {flag} {out}: cannot write into {folder} (read-only or no "
        "permission); nothing was done"
    )


def test_play_png_into_a_missing_folder_is_checked_at_its_nearest_existing_parent(
    tmp_path, read_only, no_games
):
    read_only.add(tmp_path.absolute())
    out = tmp_path / "new" / "game.png"
    line = one_line(invoke("play", "--red", "kb", "--green", "kb", "--png", out))
    assert f"cannot write into {tmp_path}" in line
