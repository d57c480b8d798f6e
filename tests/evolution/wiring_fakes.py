"""A scripted fake engine and a recording play function for the wiring tests."""

from __future__ import annotations

import numpy as np

from evbots.evolution.run import Evolution
from evbots.game.types import GameOptions, GameResults


def scripted_play(networks, world, placement, red_net, green_net, max_steps, seeds, *,
                  options=GameOptions()):
    """A fake engine drawing every result from the game's own seed: a draw half of the
    time, otherwise a win for either side; displacements over [0, 1.2 D]; immobilised in a
    quarter of the team-games; out-of-range fractions over [0, 1]."""
    g = len(red_net)
    half = world.greatest_dimension / 2.0
    winner = np.empty(g, dtype=np.int8)
    disp, imm, oor = np.empty((g, 2)), np.empty((g, 2), dtype=bool), np.empty((g, 2))
    for k in range(g):
        rng = np.random.default_rng(int(seeds[k]))
        winner[k] = rng.choice([-1, -1, 0, 1])
        disp[k] = rng.uniform(0.0, 1.2 * half, 2)
        imm[k] = rng.random(2) < 0.25
        oor[k] = rng.random(2)
    steps = np.where(winner < 0, max_steps, max_steps // 2).astype(np.int32)
    return GameResults(winner=winner, steps=steps, displacement=disp, immobilised=imm,
                       out_of_range=oor)


class Recorder:
    """A play function that plays with ``inner`` and keeps every batch and its results."""

    def __init__(self, inner=scripted_play):
        self.inner = inner
        self.calls: list[dict] = []

    def __call__(self, networks, world, placement, red_net, green_net, max_steps, seeds, *,
                 options=GameOptions(), **kw):
        res = self.inner(networks, world, placement, red_net, green_net, max_steps, seeds,
                         options=options, **kw)
        self.calls.append({"world": world.name, "placement": placement,
                           "red": np.array(red_net), "green": np.array(green_net),
                           "max_steps": max_steps, "results": res})
        return res


def step_run(config, generations, play, ops=None, state=None):
    """Drive the ask/tell loop ``generations`` times; the records of every generation
    (``ops`` defaults to the fake genomes of :mod:`evo_fakes`)."""
    if ops is None:
        from evo_fakes import FakeOps

        ops = FakeOps()
    evo = Evolution(config, ops, state or Evolution.initial_state(config, ops))
    return [evo.step(play) for _ in range(generations)]
