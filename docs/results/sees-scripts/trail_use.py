"""Do the evolved bests of task ``ctf-trail`` use the trail memory? (issue 23;
docs/results/evolution-that-sees.md, "Round 28: results").

    PYTHONPATH=src python docs/results/sees-scripts/trail_use.py CTRL [CTRL ...]

Each best plays ``kb`` in test3, the 240 evaluation games of the studies (evaluation seed
7, 120 positions played twice with the colours swapped, 400 steps, task ``ctf-trail``),
twice: as it evolved, and with every connection from its three trail inputs removed (so a
weighted-sum unit reads them as 0.0, "no ground remembered", in every step). One JSON line
per best: its connections from the trail inputs (and from the stall input, for scale),
its wins, losses, draws both ways, and the share of games whose winner changed.
"""

import json
import sys

import numpy as np

from evbots.evaluation.tournament import evaluation_games, resolve
from evbots.game.engine import play_matches
from evbots.game.types import GameOptions
from evbots.tasks import get_task
from evbots.worlds import load_world

WORLD, SEED, PAIRS, STEPS, TASK = "test3", 7, 120, 400, "ctf-trail"


def outcomes(net, kb, world) -> np.ndarray:
    robots, goals, seeds, focal_team = evaluation_games(world, WORLD, PAIRS, SEED)
    out = play_matches(world, robots, goals, [net, kb], focal_team, 1 - focal_team, STEPS,
                       seeds, options=GameOptions(task=TASK))
    w = out.results.winner
    return np.where(w < 0, 0, np.where(w == focal_team, 1, -1))  # +1 win, -1 loss, 0 draw


def main(argv: list[str]) -> int:
    if not argv:
        print("usage: trail_use.py CTRL [CTRL ...]", file=sys.stderr)
        return 2
    task = get_task(TASK)
    t0 = task.trail_index()
    world = load_world(WORLD)
    kb, _ = resolve("kb", n_inputs=task.n_inputs())
    for spec in argv:
        net, _ = resolve(spec, n_inputs=task.n_inputs())
        mask = net.mask.copy()
        mask[:, t0:t0 + 3] = False
        cut = net.replace(mask=mask, weights=np.where(mask, net.weights, 0.0))
        a, b = outcomes(net, kb, world), outcomes(cut, kb, world)
        row = {"run": spec,
               "trail_connections": int(net.mask[:, t0:t0 + 3].sum()),
               "stall_connections": int(net.mask[:, task.stall_index()].sum()),
               "wld": [int((a == 1).sum()), int((a == -1).sum()), int((a == 0).sum())],
               "wld_trail_cut": [int((b == 1).sum()), int((b == -1).sum()), int((b == 0).sum())],
               "changed_share": float(np.mean(a != b))}
        print(json.dumps(row), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
