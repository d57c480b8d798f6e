"""A spy on the engine calls of ``play_batches`` (evbots.game.types), shared by the tests
that count how many calls several runs' generations take."""

from __future__ import annotations

from evbots.game import types as game_types


def count_engine_calls(monkeypatch) -> list[int]:
    """Patch ``evbots.game.types.play_batch`` to record each engine call's game count;
    the list it returns fills as games are played."""
    calls: list[int] = []
    real = game_types.play_batch

    def counting(play_fn, networks, batch):
        calls.append(batch.n_games)
        return real(play_fn, networks, batch)

    monkeypatch.setattr(game_types, "play_batch", counting)
    return calls
