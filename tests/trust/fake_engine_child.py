"""``evbots ARGS`` with the fake game engine of tests/evolution/evo_fakes.py, slowed by
``EVBOTS_FAKE_ENGINE_SLEEP`` seconds a batch (for the SIGTERM test of test_sigterm.py).

usage: python fake_engine_child.py ARGS...
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[1] / "evolution"))

from evo_fakes import fake_play  # noqa: E402

import evbots.game.engine  # noqa: E402

evbots.game.engine.play_games = fake_play

from evbots.cli.main import main  # noqa: E402

if __name__ == "__main__":
    sys.argv = ["evbots", *sys.argv[1:]]
    main()
