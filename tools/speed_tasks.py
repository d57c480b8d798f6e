"""The engine's speed per task (docs/tasks.md, "Speed"): 160 games of 220 steps between 40
initial networks in ``train7`` (a tournament's shape, 5.3.2), fused, after one call that
compiles; prints the best and the median of 5 calls. ``PYTHONPATH=src python
tools/speed_tasks.py [ctf|sound|forage]``."""

import sys
import time

import numpy as np

from evbots.game.engine import play_matches
from evbots.game.types import GameOptions
from evbots.networks.initial import initial_network
from evbots.tasks import get_task
from evbots.worlds import load_world, random_placement


def main(task: str) -> None:
    n_in = get_task(task).n_inputs()
    w = load_world("train7")
    rng = np.random.default_rng(0)
    nets = [initial_network(np.random.default_rng(i), n_inputs=n_in) for i in range(40)]
    g = 160
    pl = random_placement(w, rng)
    robots = np.broadcast_to(pl.robots, (g, 4, 3))
    goals = np.broadcast_to(pl.goals, (g, 2, 2))
    red = np.repeat(np.arange(40), 4)
    green = rng.integers(0, 40, g)
    seeds = np.arange(g, dtype=np.uint64)
    opts = GameOptions(task=task)
    play_matches(w, robots, goals, nets, red, green, 220, seeds, options=opts)  # compiles
    times = []
    for _ in range(5):
        t = time.perf_counter()
        play_matches(w, robots, goals, nets, red, green, 220, seeds, options=opts)
        times.append(time.perf_counter() - t)
    times.sort()
    print(f"{task}: best {times[0]:.3f} s, median {times[2]:.3f} s (160 games, 220 steps)")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "ctf")
