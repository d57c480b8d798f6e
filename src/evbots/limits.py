"""The sizes evbots accepts, in one place (docs/limits.md).

Every size a user can give (a config value, a command-line count, a file) is checked
against these before anything is allocated, so a small file or a typo cannot ask for
gigabytes. Each limit is far above what the dissertation's experiments use (population
40, 220-step training games, 400-step and 240-game evaluations, 1 tournament a
generation). File limits live beside their readers: :data:`evbots.networks.files.
MAX_FILE_BYTES`, ``MAX_DENSE_CELLS`` and :data:`evbots.worlds.format.MAX_WORLD_BYTES`,
``MAX_WORLD_CELLS``; :data:`MAX_NETWORKS` is here, for the command line's ``--count``.
"""

from __future__ import annotations

from typing import Any

__all__ = ["MAX_NEURONS", "MAX_SEED", "MAX_POPULATION", "MAX_GENERATIONS", "MAX_STEPS", "MAX_PAIRS",
           "MAX_TOURNAMENTS", "MAX_WINDOW", "NETWORK_INPUTS_AND_OUTPUTS", "MAX_NETWORKS",
           "MAX_WEIGHT_RANGE", "MAX_NOISE", "MAX_CONSTANT", "MAX_CELL_SIZE", "MAX_WORKERS",
           "MAX_RUNS_PER_CALL",
           "MAX_SCENES", "MAX_CAMERA_NOISE", "MAX_EPOCHS", "check_max_steps"]

#: Largest network (neurons) a network file may hold, and so a run may grow.
MAX_NEURONS = 4096
#: Largest seed (SQLite stores integers in 64 bits).
MAX_SEED = 2**63 - 1
#: Largest population (Table 5.2 uses 40).
MAX_POPULATION = 1000
#: Longest run in generations (the dissertation's are 450).
MAX_GENERATIONS = 100_000
#: Longest game in steps (220 in training, 400 in evaluation).
MAX_STEPS = 10_000
#: Most initial positions per world in an evaluation (120, i.e. 240 games).
MAX_PAIRS = 10_000
#: Most tournaments per generation, or in a best-individual selection (30).
MAX_TOURNAMENTS = 1000
#: Longest rolling window or minimum stay of the world schedule (generations).
MAX_WINDOW = MAX_GENERATIONS
#: Neurons of a network that are not internal: 150 inputs and 2 outputs (4.5).
NETWORK_INPUTS_AND_OUTPUTS = 152
#: Most networks one population file may hold (:mod:`evbots.networks.files`).
MAX_NETWORKS = 10_000
#: Largest initial or mutation weight range (Table 5.2: 1); a sigmoid is saturated long
#: before, and ``uniform(-r, r)`` overflows near 1e308.
MAX_WEIGHT_RANGE = 1000.0
#: Largest std of the multiplicative sensor or motor noise (1 is already 100 %).
MAX_NOISE = 10.0
#: Largest fitness constant, threshold or activity threshold of a config (Table 5.1 and
#: 5.2 use 0.01 to 18).
MAX_CONSTANT = 1e6
#: Largest world cell size (built-in worlds use 1): a world's size in cells times this
#: must stay a float a game can compute with.
MAX_CELL_SIZE = 1000.0
#: Most workers of a study's pool or Ray tasks at once (``--workers``).
MAX_WORKERS = 4096
#: Most runs a study's run unit advances together (``--runs-per-call``).
MAX_RUNS_PER_CALL = 64
#: Most scenes of ``evbots vision calibrate`` / ``fidelity`` (the defaults are 20, 50).
MAX_SCENES = 100_000
#: Largest camera noise level L (pixel noise 20·L: 13 already covers the 0..255 range).
MAX_CAMERA_NOISE = 100.0
#: Most training epochs of ``evbots imitate`` (3.2.2 uses 200).
MAX_EPOCHS = 100_000


def check_max_steps(value: Any) -> int:
    """A game's time limit ``max_steps`` as an int, checked where it enters: a whole number
    from 1 to :data:`MAX_STEPS` (docs/limits.md).

    The one check of the value: the public functions that take it from a caller
    (``evaluate``, ``diagnose``, ``search_diagnostics``, ``play_matches``), a
    ``GameBatch`` and the run configuration (``EvolutionConfig.max_steps``, whose field
    bounds say the same) call this, and the functions they call trust it; the command
    line checks it with its option ranges (the same limits).

    Raises:
        ValueError: not a whole number in range (one line naming the value).
    """
    try:
        ok = int(value) == value and 1 <= value <= MAX_STEPS
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok:
        raise ValueError(f"max_steps must be a whole number from 1 to {MAX_STEPS}, "
                         f"got {value!r}")
    return int(value)
