"""Who sees the goal first, and what follows: the race of an evolved best against ``kb``
(issue 23; docs/results/evolution-that-sees.md, round 20 onwards).

    PYTHONPATH=src python docs/results/sees-scripts/race_anatomy.py TASK RUN@GEN [RUN@GEN ...]

Each controller plays ``kb`` in test3: the 240 evaluation games of the studies (evaluation
seed 7, 120 positions played twice with the colours swapped, 400 steps; as
:func:`evbots.evaluation.search.search_diagnostics`), recorded with their inputs, in task
TASK (``ctf`` or ``ctf-stall``). One JSON line per controller:

``W``, ``L``, ``D``                    the controller's wins, losses, draws
``lost_never_saw``                     lost games in which its team never saw the opponent
                                       goal (first sight, :func:`first_sight`)
``lost_saw_first``, ``lost_saw_later`` lost games in which it saw the goal before / after
                                       ``kb``'s team first saw its own target
``lost_sight_to_capture_median``       in lost games with a sight: median steps from its
                                       first sight to ``kb``'s capture
``won_saw_first``                      won games in which it saw the goal first
``sees_ever``, ``sees_ever_kb``        games in which each team ever saw the goal it must
                                       capture
``sight_median``, ``sight_median_kb``  median step of that first sight, over those games
``kb_capture_median_in_losses``        median length of the lost games
"""

import json
import sys

import numpy as np

from evbots.evaluation.search import OPPONENT_GOAL, first_sight, recorded_chunks
from evbots.evaluation.tournament import evaluation_games, resolve
from evbots.game.types import GameOptions
from evbots.tasks import get_task
from evbots.worlds import load_world

WORLD, SEED, PAIRS, STEPS = "test3", 7, 120, 400


def race(task: str, spec: str) -> dict:
    n_in = get_task(task).n_inputs()
    focal, _ = resolve(spec, n_inputs=n_in)
    kb, _ = resolve("kb", n_inputs=n_in)
    world = load_world(WORLD)
    games = 2 * PAIRS
    robots, goals, seeds, focal_team = evaluation_games(world, WORLD, PAIRS, SEED)
    sight = np.zeros((games, 2), dtype=np.int64)  # (CTRL's, kb's) first sight, -1 never
    steps = np.zeros(games, dtype=np.int64)
    result = np.zeros(games, dtype=np.int64)  # 1 CTRL won, 0 kb won, -1 draw
    for a, b, out in recorded_chunks(world, robots, goals, seeds, focal_team, [focal, kb],
                                     STEPS, GameOptions(task=task)):
        played = out.results.steps
        seen = first_sight(out.record.inputs[..., :OPPONENT_GOAL.stop], played)
        for i, g in enumerate(range(a, b)):
            f = focal_team[g]
            sight[g] = seen[i, f], seen[i, 1 - f]
            steps[g] = played[i]
            w = out.results.winner[i]
            result[g] = -1 if w < 0 else int(w == f)
    lost, won = result == 0, result == 1
    saw = sight[:, 0] >= 0
    first = saw & ((sight[:, 1] < 0) | (sight[:, 0] < sight[:, 1]))

    def median(x: np.ndarray) -> float | None:
        return float(np.median(x)) if x.size else None

    return {"run": spec, "task": task, "W": int(won.sum()), "L": int(lost.sum()),
            "D": int((result < 0).sum()), "lost_never_saw": int((lost & ~saw).sum()),
            "lost_saw_first": int((lost & first).sum()),
            "lost_saw_later": int((lost & saw & ~first).sum()),
            "lost_sight_to_capture_median": median((steps - sight[:, 0])[lost & saw]),
            "won_saw_first": int((won & first).sum()),
            "sees_ever": int(saw.sum()), "sees_ever_kb": int((sight[:, 1] >= 0).sum()),
            "sight_median": median(sight[saw, 0]),
            "sight_median_kb": median(sight[sight[:, 1] >= 0, 1]),
            "kb_capture_median_in_losses": median(steps[lost])}


def main(argv: list[str]) -> int:
    if len(argv) < 2:
        print("usage: race_anatomy.py TASK RUN@GEN [RUN@GEN ...]", file=sys.stderr)
        return 2
    for spec in argv[1:]:
        print(json.dumps(race(argv[0], spec)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
