"""The sensor probe's cost (docs/speed.md, fourth round), for ``population1``:

1. one thread: the tournament's thread CPU with and without recording the commands, and
   the probe's, playing the fittest's games again or reading their commands from the
   tournament (medians of 9), with a check that both probes give the same value;
2. Numba on 2 threads: a generation's wall time (``Evolution.step``) with and without the
   probe, 8 of each alternated.

``NUMBA_NUM_THREADS=2 PYTHONPATH=src python tools/speed_probe.py``
"""

import time

import numba
import numpy as np

from evbots.evolution.config import preset
from evbots.evolution.diagnostics import fittest_sensor_dependence, sensor_probe_for, with_commands
from evbots.evolution.run import Evolution, genome_ops_for
from evbots.game.engine import play_games
from evbots.game.types import play_batch

cfg = preset("population1-sees")
ops = genome_ops_for(cfg)
evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
for _ in range(3):
    evo.step(play_games)
probe = sensor_probe_for(play_games)


def median_ms(fn, n=9):
    ts = []
    for _ in range(n):
        t = time.thread_time()
        fn()
        ts.append(time.thread_time() - t)
    return round(float(np.median(ts)) * 1000, 2)


threads = numba.get_num_threads()
numba.set_num_threads(1)
genomes = evo.state.population.genomes
plain = evo.ask()
asked = with_commands(play_games, probe, list(plain))
res = [play_batch(play_games, genomes, b) for b in asked]
best = evo.tell(plain, res).best_index
again = fittest_sensor_dependence(probe, genomes, plain, best)
read = fittest_sensor_dependence(probe, genomes, asked, best, res)
print(f"one thread: the same value {again == read} ({read})")
print("  tournament", median_ms(lambda: [play_batch(play_games, genomes, b) for b in plain]),
      "ms; with the commands recorded",
      median_ms(lambda: [play_batch(play_games, genomes, b) for b in asked]), "ms")
print("  probe playing the games again",
      median_ms(lambda: fittest_sensor_dependence(probe, genomes, plain, best)),
      "ms; reading the tournament's commands",
      median_ms(lambda: fittest_sensor_dependence(probe, genomes, asked, best, res)), "ms")
numba.set_num_threads(threads)


def no_probe(*args, **kw):  # the same engine without a sensor probe
    return play_games(*args, **kw)


wall = {"no probe": [], "with the probe": []}
for _ in range(8):
    wall["no probe"].append(evo.step(no_probe).seconds)
    wall["with the probe"].append(evo.step(play_games).seconds)
print(f"{threads} threads: a generation's wall time, median of 8")
for k, v in wall.items():
    print(f"  {k}: {float(np.median(v)):.4f} s")
