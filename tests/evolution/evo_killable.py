"""A small run driven from the command line, for the SIGKILL test (test_evo_kill.py).

usage: python evo_killable.py evolve|resume DIR GENERATIONS

With ``EVBOTS_TEST_KILL_AFTER=rows:G`` the process SIGKILLs itself right after committing
generation G's rows; with ``checkpoint:G`` right after writing the checkpoint that
continues from generation G (the two moments of the background writer, reporters.py).
"""

from __future__ import annotations

import os
import signal
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from evo_fakes import FakeOps, fake_play, small_config  # noqa: E402

from evbots.evolution import evolve, resume  # noqa: E402

KILL_ENV = "EVBOTS_TEST_KILL_AFTER"


def _kill_after(spec: str) -> None:
    import evbots.evolution.reporters as reporters
    from evbots.evolution.rundb import RunDB

    what, at = spec.split(":")
    real_rows, real_ckpt = RunDB.write_generation, reporters.write_checkpoint

    def rows(self, row, individuals, best):
        real_rows(self, row, individuals, best)
        if what == "rows" and row["generation"] == int(at):
            os.kill(os.getpid(), signal.SIGKILL)

    def ckpt(run_dir, state, *args, **kwargs):
        real_ckpt(run_dir, state, *args, **kwargs)
        if what == "checkpoint" and state.generation == int(at):
            os.kill(os.getpid(), signal.SIGKILL)

    RunDB.write_generation = rows  # type: ignore[method-assign]
    reporters.write_checkpoint = ckpt


def main() -> None:
    if os.environ.get(KILL_ENV):
        _kill_after(os.environ[KILL_ENV])
    mode, out, generations = sys.argv[1], sys.argv[2], int(sys.argv[3])
    if mode == "evolve":
        evolve(small_config(), out, fake_play, generations, quiet=True, genome_ops=FakeOps())
    else:
        resume(out, fake_play, generations, quiet=True, genome_ops=FakeOps())


if __name__ == "__main__":
    main()
