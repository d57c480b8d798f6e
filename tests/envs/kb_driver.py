"""kb driven from outside an environment, robot by robot (its reference twin)."""

from __future__ import annotations

import numpy as np

from evbots.controllers.registry import CONTROLLERS


class KbFromOutside:
    """The kb controller of robots ``slots`` (move order) of the game with ``seed``: the
    same random numbers the engine would give them (derived from the game's seed)."""

    def __init__(self, seed: int, slots: tuple[int, ...], max_steps: int) -> None:
        self.kb = CONTROLLERS["kb"]
        rng = np.random.default_rng(seed)
        self.slots = slots
        self.draws = self.kb.predraw([rng], np.zeros(len(slots), dtype=np.int64),
                                     np.array(slots), max_steps)
        self.memory = np.zeros((len(slots), self.kb.memory_size))

    def act(self, i: int, obs: np.ndarray, t: int) -> np.ndarray:
        """Commands of the i-th robot of ``slots`` at step ``t`` from its observation."""
        return np.array(self.kb.act_reference(obs, self.memory[i], self.draws[i, t]))
