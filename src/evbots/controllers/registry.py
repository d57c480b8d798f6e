"""The named controllers and their kind codes (docs/controllers.md), as the game engine uses them.

=============  ====  ===========  ====================  =====================================
name           kind  memory       draws per robot-step  module
=============  ====  ===========  ====================  =====================================
(neural)       0     (history)    none                  :mod:`evbots.networks`
``kb``         1     19 float64   1 uniform [0, 1)      :mod:`~.knowledge_based` (Table 6.1+)
``random``     2     0            2 standard normals    :mod:`~.simple` (3.1.4)
``wanderer``   3     0            none                  :mod:`~.simple` (3.1.2, adapted)
``idle``       4     0            none                  :mod:`~.simple`
(python)       5     (object)     ``reset(rng)``        :mod:`~.user`
``kb-table-    6     93 float64   1 uniform [0, 1)      :mod:`~.knowledge_table` (Table 6.1,
literal``                                                the first, literal reading)
``kb-table``   7     94 float64   1 uniform [0, 1)      :mod:`~.knowledge_table_competent`
                                                         (Table 6.1, the competent reading)
``sound-       8     0            none                  :mod:`~.sound_homer` (the sound task's
homer``                                                  baseline, 7.3.3; 154 inputs)
``forager``    9     0            none                  :mod:`~.forager` (the foraging task's
                                                         baseline, 7.3.3; 180 inputs)
``flocker``    10    0            none                  :mod:`~.flocker` (the flocking task's
                                                         baseline, 7.3.3; 150 inputs)
=============  ====  ===========  ====================  =====================================

``kb-table-literal`` keeps kind 6, the kind ``kb-table`` had before it became the
competent reading, so its robots draw the same numbers and replay the games recorded
under the old name exactly.

A :class:`NamedController` is stateless and shared by every robot that uses it: the
engine (``evbots.game.thinking``) keeps one memory row per robot (zeros at game start) and
asks :meth:`NamedController.predraw` once per batch for every robot's random numbers for
the whole game, then calls :meth:`NamedController.act_batch` once per step for all robots
of that kind in all games.

**Randomness.** :meth:`~NamedController.predraw` does not consume the game's generator:
it derives, from the generator's seed sequence, an independent stream keyed by (kind,
robot slot), so a robot's draws depend only on the game's seed, its slot and the
controller kind, never on which other kinds take part or on the order in which the engine
asks them (docs/limits.md).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np

from evbots.controllers import flocker as flm
from evbots.controllers import forager as fgm
from evbots.controllers import knowledge_based as kbm
from evbots.controllers import knowledge_table as kbt
from evbots.controllers import knowledge_table_competent as kbc
from evbots.controllers import simple
from evbots.controllers import sound_homer as shm

__all__ = [
    "KIND_NEURAL",
    "KIND_KB",
    "KIND_RANDOM",
    "KIND_WANDERER",
    "KIND_IDLE",
    "KIND_PYTHON",
    "KIND_KB_TABLE",
    "KIND_KB_TABLE_LITERAL",
    "KIND_SOUND_HOMER",
    "KIND_FORAGER",
    "KIND_FLOCKER",
    "NamedController",
    "CONTROLLERS",
    "get_controller",
    "draw_stream",
]

KIND_NEURAL, KIND_KB, KIND_RANDOM, KIND_WANDERER, KIND_IDLE, KIND_PYTHON = 0, 1, 2, 3, 4, 5
KIND_KB_TABLE_LITERAL, KIND_KB_TABLE = 6, 7
KIND_SOUND_HOMER = 8
KIND_FORAGER = 9
KIND_FLOCKER = 10
#: Kinds whose batch kernel takes (inputs, memory, uniforms, mask, out).
_SENSING_KINDS = (KIND_KB, KIND_KB_TABLE, KIND_KB_TABLE_LITERAL)

DrawKind = Literal["none", "uniform", "normal"]


def draw_stream(rng: np.random.Generator, kind: int, slot: int) -> np.random.Generator:
    """An independent generator for robot ``slot``'s draws of controller ``kind``.

    Derived from ``rng``'s seed sequence (its entropy and spawn key), not from its state,
    so the same game seed gives the same stream whatever else used ``rng`` before.
    """
    seq = rng.bit_generator.seed_seq
    if not isinstance(seq, np.random.SeedSequence):  # pragma: no cover - exotic generators
        raise TypeError("controller draws need a Generator seeded from a SeedSequence")
    child = np.random.SeedSequence(entropy=seq.entropy,
                                   spawn_key=(*seq.spawn_key, 0x6B62, kind, slot))
    return np.random.Generator(np.random.PCG64(child))


@dataclass(frozen=True, eq=False)
class NamedController:
    """A compiled controller of docs/controllers.md, shared (stateless) by every robot that uses it.

    Attributes:
        name: the command-line name (``kb``, ``kb-table``, ``kb-table-literal``,
            ``random``, ``wanderer``, ``idle``).
        kind: the kind code the engine groups robots by (module table).
        memory_size: float64 numbers of memory per robot (zeros at game start).
        draws: ``"none"``, ``"uniform"`` (one per robot-step) or ``"normal"`` (two).
        description: one line for listings and reports.
        min_inputs: the inputs it reads (150 video inputs; 154 for ``sound-homer``, which
            plays only the sound task, 180 for ``forager``, the foraging task's,
            docs/tasks.md).
    """

    name: str
    kind: int
    memory_size: int
    draws: DrawKind
    description: str
    _batch: Callable[..., None]
    _reference: Callable[[np.ndarray, np.ndarray, np.ndarray], tuple[float, float]]
    min_inputs: int = 150

    @property
    def draw_shape(self) -> tuple[int, ...]:
        """Shape of one robot-step's draws: () uniform, (2,) normal, (0,) none."""
        return {"none": (0,), "uniform": (), "normal": (2,)}[self.draws]

    def predraw(self, rngs: list[np.random.Generator], games: np.ndarray, slots: np.ndarray,
                max_steps: int) -> np.ndarray:
        """Every listed robot's draws for a whole game: ``(n, max_steps, *draw_shape)``.

        Robot ``i`` is robot ``slots[i]`` (0-3, move order) of game ``games[i]``; its draws
        come from :func:`draw_stream` of that game's generator.
        """
        n = len(games)
        out = np.zeros((n, max_steps, *self.draw_shape))
        if self.draws == "none":
            return out
        for i, (g, s) in enumerate(zip(np.asarray(games).tolist(),
                                       np.asarray(slots).tolist(), strict=True)):
            stream = draw_stream(rngs[g], self.kind, s)
            if self.draws == "uniform":
                out[i] = stream.random(max_steps)
            else:
                out[i] = stream.standard_normal((max_steps, 2))
        return out

    def act_batch(self, inputs: np.ndarray, memory: np.ndarray, draws: np.ndarray,
                  mask: np.ndarray) -> np.ndarray:
        """Compiled: commands ``(n, 2)`` of the robots (rows) where ``mask``.

        Args:
            inputs: ``(n, 150)`` float64; memory: ``(n, memory_size)``, updated in place
            for the rows with ``mask``; draws: this step's ``(n, *draw_shape)``; mask:
            ``(n,)`` bool. Rows without ``mask`` are returned as zeros.
        """
        n = inputs.shape[0]
        if inputs.ndim != 2 or inputs.shape[1] < self.min_inputs:
            raise ValueError(f"controller {self.name}: needs {self.min_inputs} inputs a robot, "
                             f"got an array of shape {inputs.shape}")
        out = np.zeros((n, 2))
        mask = np.ascontiguousarray(mask, dtype=np.bool_)
        if self.kind in _SENSING_KINDS:
            self._batch(np.ascontiguousarray(inputs, dtype=np.float64), memory,
                        np.ascontiguousarray(draws, dtype=np.float64), mask, out)
        elif self.kind == KIND_RANDOM:
            self._batch(np.ascontiguousarray(draws, dtype=np.float64), mask, out)
        elif self.kind in (KIND_WANDERER, KIND_SOUND_HOMER, KIND_FORAGER, KIND_FLOCKER):
            self._batch(np.ascontiguousarray(inputs, dtype=np.float64), mask, out)
        else:
            self._batch(mask, out)
        return out

    def act_batch_reference(self, inputs: np.ndarray, memory: np.ndarray, draws: np.ndarray,
                            mask: np.ndarray) -> np.ndarray:
        """The plain Python twin of :meth:`act_batch` (the engine's reference backend)."""
        n = inputs.shape[0]
        out = np.zeros((n, 2))
        for i in range(n):
            if mask[i]:
                out[i] = self._reference(inputs[i], memory[i], draws[i])
        return out

    def act_reference(self, inputs: np.ndarray, memory: np.ndarray,
                      draw: np.ndarray | float = 0.0) -> tuple[float, float]:
        """One robot-step in plain Python (``memory`` updated in place)."""
        return self._reference(inputs, memory, np.asarray(draw, dtype=np.float64))


def _kb_ref(x: np.ndarray, m: np.ndarray, d: np.ndarray) -> tuple[float, float]:
    return kbm.kb_act_reference(x, m, float(d))


def _kb_table_ref(x: np.ndarray, m: np.ndarray, d: np.ndarray) -> tuple[float, float]:
    return kbc.kb_table_act_reference(x, m, float(d))


def _kb_table_literal_ref(x: np.ndarray, m: np.ndarray, d: np.ndarray) -> tuple[float, float]:
    return kbt.kb_table_act_reference(x, m, float(d))


def _random_ref(x: np.ndarray, m: np.ndarray, d: np.ndarray) -> tuple[float, float]:
    return simple.random_reference(d)


def _wanderer_ref(x: np.ndarray, m: np.ndarray, d: np.ndarray) -> tuple[float, float]:
    return simple.wanderer_reference(x)


def _idle_ref(x: np.ndarray, m: np.ndarray, d: np.ndarray) -> tuple[float, float]:
    return 0.0, 0.0


def _sound_homer_ref(x: np.ndarray, m: np.ndarray, d: np.ndarray) -> tuple[float, float]:
    return shm.sound_homer_reference(x)


def _forager_ref(x: np.ndarray, m: np.ndarray, d: np.ndarray) -> tuple[float, float]:
    return fgm.forager_reference(x)


def _flocker_ref(x: np.ndarray, m: np.ndarray, d: np.ndarray) -> tuple[float, float]:
    return flm.flocker_reference(x)


#: The named controllers (docs/controllers.md), by command-line name.
CONTROLLERS: dict[str, NamedController] = {
    "kb": NamedController("kb", KIND_KB, kbm.MEMORY_SIZE, "uniform",
                          "knowledge-based Capture the Flag player (Table 6.1)",
                          kbm.kb_act_batch, _kb_ref),
    "kb-table": NamedController("kb-table", KIND_KB_TABLE, kbc.MEMORY_SIZE, "uniform",
                                "Table 6.1's nine rules, read to find the goal",
                                kbc.kb_table_act_batch, _kb_table_ref),
    "kb-table-literal": NamedController(
        "kb-table-literal", KIND_KB_TABLE_LITERAL, kbt.MEMORY_SIZE, "uniform",
        "Table 6.1 read literally (one threshold per behaviour; kb-table before issue 23)",
        kbt.kb_table_act_batch, _kb_table_literal_ref),
    "random": NamedController("random", KIND_RANDOM, 0, "normal",
                              "random wheel commands around the wanderer's mean (3.1.4)",
                              simple.random_act_batch, _random_ref),
    "wanderer": NamedController("wanderer", KIND_WANDERER, 0, "none",
                                "rule-based wall-avoiding wanderer (3.1.2, adapted)",
                                simple.wanderer_act_batch, _wanderer_ref),
    "idle": NamedController("idle", KIND_IDLE, 0, "none", "never moves (0, 0)",
                            simple.idle_act_batch, _idle_ref),
    "sound-homer": NamedController(
        "sound-homer", KIND_SOUND_HOMER, 0, "none",
        "homes on the opponent goal's sound, avoiding walls (the sound task, 7.3.3)",
        shm.sound_homer_act_batch, _sound_homer_ref, min_inputs=shm.N_INPUTS),
    "forager": NamedController(
        "forager", KIND_FORAGER, 0, "none",
        "eats the nearest food it sees, else wanders avoiding walls (the foraging task, 7.3.3)",
        fgm.forager_act_batch, _forager_ref, min_inputs=fgm.N_INPUTS),
    "flocker": NamedController(
        "flocker", KIND_FLOCKER, 0, "none",
        "steers to the nearest teammate it sees, stops beside it (the flocking task, 7.3.3)",
        flm.flocker_act_batch, _flocker_ref),
}


def get_controller(name: str) -> NamedController:
    """The named controller ``name``; :class:`KeyError` naming the known ones otherwise."""
    try:
        return CONTROLLERS[name]
    except KeyError:
        raise KeyError(f"unknown controller {name!r}; known: {', '.join(CONTROLLERS)}") \
            from None
