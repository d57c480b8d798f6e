"""A small run driven from the command line, for the SIGKILL test (test_evo_kill.py).

usage: python evo_killable.py evolve|resume DIR GENERATIONS
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from evo_fakes import FakeOps, fake_play, small_config  # noqa: E402

from evbots.evolution import evolve, resume  # noqa: E402


def main() -> None:
    mode, out, generations = sys.argv[1], sys.argv[2], int(sys.argv[3])
    if mode == "evolve":
        evolve(small_config(), out, fake_play, generations, quiet=True, genome_ops=FakeOps())
    else:
        resume(out, fake_play, generations, quiet=True, genome_ops=FakeOps())


if __name__ == "__main__":
    main()
