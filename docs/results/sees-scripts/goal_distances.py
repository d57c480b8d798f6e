"""How far the opponent goal lies, around the walls, from the team that must capture it:
training placements against the evaluation's (issue 23; docs/results/evolution-that-sees.md,
"How far the goals lie").

    PYTHONPATH=src python docs/results/sees-scripts/goal_distances.py [DRAWS]

For each placement and team, the path distance (:mod:`evbots.worlds.paths`) from the
team's nearer robot to the opponent goal, in inches. Training: ``DRAWS`` (default 150)
``goal_unseen`` placements (the default design's training starts) in each training world,
from generator seed 5; evaluation: the 120 positions of the chapter-6 evaluation (seed 1)
and of the tuning positions (seed 7) in the test worlds. One markdown row per set: the
median, quartiles, and the share farther than 100 in.
"""

import sys

import numpy as np

from evbots.evaluation.tournament import evaluation_placements
from evbots.simulation.sight import goal_unseen_placement
from evbots.worlds import load_world
from evbots.worlds.paths import path_distances


def team_distances(world, robots, goals):
    """The nearer robot's path distance to the opponent goal, for each team."""
    c = world.cell_size
    out = []
    for team in (0, 1):
        d = path_distances(world, *goals[1 - team])
        out.append(min(d[min(int(y / c), d.shape[0] - 1), min(int(x / c), d.shape[1] - 1)]
                       for k, (x, y, _) in enumerate(robots) if k % 2 == team))
    return out


def row(label, xs):
    xs = np.asarray(xs, dtype=float)
    f = xs[np.isfinite(xs)]
    q1, med, q3 = np.quantile(f, [0.25, 0.5, 0.75])
    return (f"| {label} | {xs.size} | {med:.0f} | {q1:.0f}-{q3:.0f} | {np.mean(f > 100):.2f} "
            f"| {int(np.sum(~np.isfinite(xs)))} |")


def main(draws: int) -> None:
    print("| placements | team-placements | median (in) | quartiles | share > 100 in | "
          "unreachable |")
    print("| --- | --- | --- | --- | --- | --- |")
    for name in [f"train{k}" for k in range(1, 8)]:
        world, rng, xs = load_world(name), np.random.default_rng(5), []
        for _ in range(draws):
            p = goal_unseen_placement(world, rng)
            xs += team_distances(world, p.robots, p.goals)
        print(row(f"training, goal_unseen, {name}", xs))
    for name, seed in (("test1", 1), ("test2", 1), ("test3", 1), ("test3", 7)):
        world, xs = load_world(name), []
        for robots, goals in zip(*evaluation_placements(world, 120, seed), strict=True):
            xs += team_distances(world, robots, goals)
        print(row(f"evaluation, {name}, seed {seed}", xs))


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 150)
