"""Inputs for the tests of both Table 6.1 readings (``kb-table`` and
``kb-table-literal``): the 150 team-view inputs' offsets, an empty view, and a sequence
that reaches every behaviour."""

from __future__ import annotations

import numpy as np

WALL, OWN_ROBOT, OPP_ROBOT, OWN_GOAL, OPP_GOAL = 0, 30, 60, 90, 120


def blank() -> np.ndarray:
    return np.ones(150)


def crafted_sequence(rng: np.random.Generator, steps: int) -> np.ndarray:
    """Inputs reaching every behaviour: each frame held 1-5 steps (frozen views trigger
    behaviour 9)."""
    frames: list[np.ndarray] = []
    while len(frames) < steps:
        kind = int(rng.integers(9))
        x = blank()
        if kind == 1:
            x[OPP_GOAL + int(rng.integers(25)):][:5] = rng.uniform(0.1, 0.9)
        elif kind == 2:
            x[OWN_GOAL + 10:OWN_GOAL + 16] = rng.uniform(0.05, 0.6)
        elif kind == 3:
            x[OWN_ROBOT + 5:OWN_ROBOT + 9] = rng.uniform(0.05, 0.6)
        elif kind == 4:
            x[OPP_ROBOT + 12:OPP_ROBOT + 17] = rng.uniform(0.05, 0.8)
        elif kind == 5:
            x[WALL:WALL + 30] = rng.uniform(0.03, 0.3, 30)
        elif kind == 6:
            x[WALL:WALL + 30] = np.linspace(0.2, 0.9, 30)
        if kind in (1, 2, 3, 4) and rng.random() < 0.5:
            x[WALL:WALL + 30] = rng.uniform(0.05, 1.0, 30)
        frames.extend([x] * int(rng.integers(1, 6)))
    return np.array(frames[:steps])
